//! `mrrt._core`: the Python binding of `mrrt-core`.
//!
//! Conversions, error mapping and releasing the GIL; no algorithm lives here. Every function
//! takes plain Python values (a scenario as a dict, points as lists of `[x, y]`, parameters as a
//! dict of name to value) and returns plain values shaped exactly like the JSON files (an
//! unbounded number is `None` here just as it is `null` in a result file): `convert` says how.
//! A scenario built once (`World`) keeps its indexed obstacles for every plan and
//! post-processing step on it; a finished plan (`Plan`) stays in the core until read.
//!
//! One module per concept: `world` (scenarios and built worlds), `plan` (planners, plans),
//! `postprocess` (prune, tighten, smooth), `simulation` (moving obstacles), `missions`
//! (sensor networks), `curves` (Dubins curves), `errors` (exceptions and panics),
//! `convert` (values both ways) and `filetext` (a record's file text, spelled as Python spells
//! it).
#![forbid(unsafe_code)]

use pyo3::prelude::*;

mod convert;
mod curves;
mod errors;
mod filetext;
mod interrupt;
mod missions;
mod plan;
mod postprocess;
mod simulation;
mod world;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    world::register(m)?;
    plan::register(m)?;
    missions::register(m)?;
    curves::register(m)?;
    simulation::register(m)?;
    interrupt::register(m)?;
    filetext::register(m)?;
    Ok(())
}
