//! Post-processing of a given polyline in a built world: greedy deletion, tightening and
//! smoothing, each the core's own step, the GIL released while it runs. Each step assumes a
//! free polyline, so one with a blocked leg is refused first, by the world's exact segment
//! query, naming the leg.

use crate::convert::{params_from_py, path_from_py, Json};
use crate::errors::{detached, parameter_error, ParameterError};
use mrrt_core::{pipeline, registry};
use mrrt_core::{CollisionChecker, Point, World};
use pyo3::prelude::*;

/// A post-processing step from polyline to polyline.
#[derive(Clone, Copy)]
pub(crate) enum PolylineStep {
    /// Greedy node deletion (§3.4): the kept points.
    Prune,
    /// Pulled toward the locally shortest path: the new points.
    Tighten,
}

/// `step` run on the free polyline `path` in `world`.
pub(crate) fn polyline<'py>(
    py: Python<'py>,
    world: &World,
    path: &Bound<'py, PyAny>,
    step: PolylineStep,
) -> PyResult<Bound<'py, PyAny>> {
    let path = path_from_py(path)?;
    let what = match step {
        PolylineStep::Prune => "pruning",
        PolylineStep::Tighten => "tightening",
    };
    detached(py, what, || {
        require_free_legs(world, &path)?;
        let out: Vec<Point> = match step {
            PolylineStep::Prune => pipeline::prune_path(world, &path),
            PolylineStep::Tighten => pipeline::tighten_path(world, &path),
        };
        Json::of(&out)
    })?
    .into_py(py)
}

/// A free polyline smoothed with quadratic Béziers (§3.5) under the post-processing
/// parameters in `params`.
pub(crate) fn smooth<'py>(
    py: Python<'py>,
    world: &World,
    path: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let path = path_from_py(path)?;
    let params = params_from_py(params)?;
    detached(py, "smoothing", || {
        require_free_legs(world, &path)?;
        Json::of(&registry::smooth_path(world, &path, &params).map_err(parameter_error)?)
    })?
    .into_py(py)
}

/// `Ok` when every leg of `path` is free in `world` (exact, robot radius and bounds included),
/// else a `ParameterError` naming the first blocked leg, its index and its ends. Cost: one
/// segment query per leg.
fn require_free_legs(world: &World, path: &[Point]) -> PyResult<()> {
    let checker = world.checker();
    match path
        .windows(2)
        .position(|leg| !checker.segment_free(leg[0], leg[1]))
    {
        None => Ok(()),
        Some(i) => {
            let (a, b) = (path[i], path[i + 1]);
            Err(ParameterError::new_err(format!(
                "path: leg {i} from [{}, {}] to [{}, {}] is not free (it enters an obstacle or \
                 node grown by the robot radius, or leaves the bounds); give a collision-free \
                 polyline",
                a.x, a.y, b.x, b.y
            )))
        }
    }
}
