//! Moving obstacles and the closed-loop simulation (`mrrt simulate`): a scenario with moving
//! obstacles drawn, the simulation run, and its declared parameters.

use crate::convert::{params_from_py, scenario_from_py, seed_from_py, Json};
use crate::errors::{detached, guarded, scenario_error, sim_error, ParameterError};
use mrrt_core::scenarios;
use mrrt_core::{dynamic, registry};
use pyo3::prelude::*;

/// Simulate the node among the scenario's moving obstacles (track, predict, replan with
/// `planner`, stop when no plan is safe); returns the `mrrt-sim/1` log. `params` holds
/// simulation parameters (see `sim_param_specs`) and planner parameters together. The GIL is
/// released while it runs.
#[pyfunction]
#[pyo3(signature = (scenario, planner, seed, params=None))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    planner: String,
    seed: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let seed = seed_from_py(seed)?;
    let params = params_from_py(params)?;
    detached(py, "simulating", move || {
        scenario.validate().map_err(scenario_error)?;
        let log = registry::simulate(&scenario, &planner, seed, &params).map_err(sim_error)?;
        if mrrt_core::cancel::requested() {
            // Interrupted: the log is dropped unread (`detached` raises KeyboardInterrupt).
            return Json::of(&());
        }
        Json::of(&log)
    })?
    .into_py(py)
}

/// The declared simulation parameters: a list of dicts like `param_specs`.
#[pyfunction]
fn sim_param_specs<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    guarded("listing simulation parameters", || {
        Json::of(&dynamic::sim_param_specs())
    })?
    .into_py(py)
}

/// A built-in map (`low_density`, `hundred`, ... as `paper_scenario`) plus `n_moving` moving
/// obstacles of speed up to `max_speed` m/s, drawn with `seed`, as a scenario dict.
#[pyfunction]
fn dynamic_scenario<'py>(
    py: Python<'py>,
    map: String,
    n_moving: usize,
    max_speed: f64,
    seed: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let seed = seed_from_py(seed)?;
    detached(py, "drawing a dynamic scenario", move || {
        let s = scenarios::dynamic_scenario(&map, n_moving, max_speed, seed)
            .map_err(ParameterError::new_err)?;
        Json::of(&s)
    })?
    .into_py(py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim_param_specs, m)?)?;
    m.add_function(wrap_pyfunction!(dynamic_scenario, m)?)?;
    Ok(())
}
