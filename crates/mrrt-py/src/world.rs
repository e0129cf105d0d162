//! Scenarios and built worlds: a scenario validated and normalised, a built-in one drawn, and
//! `World`, a scenario built for planning (obstacles and nodes inflated and indexed once) that
//! stays on the Rust side so that every plan and every post-processing step on it reuses it.

use crate::convert::{scenario_from_py, seed_from_py, Json};
use crate::errors::{detached, scenario_error, ParameterError};
use crate::plan;
use crate::postprocess::{self, PolylineStep};
use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::World;
use pyo3::prelude::*;

/// A scenario built for planning: obstacles and nodes inflated and indexed once. Immutable;
/// safe to plan in from several threads at once.
#[pyclass(frozen, module = "mrrt._core", name = "World")]
pub(crate) struct PyWorld {
    world: World,
}

#[pymethods]
impl PyWorld {
    /// Validate and build the world of a scenario dict (raises `ScenarioError`).
    #[new]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<Self> {
        let scenario = scenario_from_py(scenario)?;
        let world = detached(py, "building the world", move || {
            World::new(scenario).map_err(scenario_error)
        })?;
        Ok(PyWorld { world })
    }

    /// What the planner sees: `rho`, `robot_radius`, `min_turn_radius`, `free_bounds` and the
    /// inflated `disks` with their origin.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        detached(py, "describing the world", || {
            Json::of(&registry::world_info(&self.world))
        })?
        .into_py(py)
    }

    /// Build now what a plan with these parameters would build on its first call (the world
    /// grown by the clearance margin), so that timed plans measure planning only.
    #[pyo3(signature = (planner, params=None))]
    fn prepare(
        &self,
        py: Python<'_>,
        planner: String,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        plan::prepare(py, &self.world, planner, params)
    }

    /// Plan from the scenario's start to its goal; the GIL is released while the core plans.
    #[pyo3(signature = (planner, seed, params=None))]
    fn plan(
        &self,
        py: Python<'_>,
        planner: String,
        seed: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<plan::PyPlan> {
        plan::plan(py, &self.world, planner, seed, params)
    }

    /// Greedy node deletion (§3.4) of a free polyline; returns the kept points.
    fn prune<'py>(&self, py: Python<'py>, path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        postprocess::polyline(py, &self.world, path, PolylineStep::Prune)
    }

    /// Tighten a free polyline toward the locally shortest path; returns the new points.
    fn tighten<'py>(
        &self,
        py: Python<'py>,
        path: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        postprocess::polyline(py, &self.world, path, PolylineStep::Tighten)
    }

    /// Smooth a free polyline with quadratic Béziers (§3.5); `params` takes the
    /// post-processing parameters. Returns `pieces`, `length`, `max_curvature`,
    /// `min_turn_radius`, `curvature_ok`, `corners`, `repair` and the `polyline` that was
    /// smoothed.
    #[pyo3(signature = (path, params=None))]
    fn smooth<'py>(
        &self,
        py: Python<'py>,
        path: &Bound<'py, PyAny>,
        params: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        postprocess::smooth(py, &self.world, path, params)
    }
}

/// Validate a scenario dict (start and goal must be free) and return it normalised: defaults
/// filled in, numbers as floats.
#[pyfunction]
fn validate_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    detached(py, "validating the scenario", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        Json::of(world.scenario())
    })?
    .into_py(py)
}

/// A built-in scenario drawn with `seed`, as a scenario dict. `map` is one of the paper's
/// section 4 worlds: `low_density` (Figs 15-16, the default), `hundred` (Figs 17-18) or
/// `series1` .. `series5` (the 20 to 100 obstacle maps of Figs 19-20); one of the hard
/// families `walls`, `dense200`, `dense400`, `trap`; `wsn` (the sensor-network mission of
/// `mrrt wsn`); or `scaled<N>` (e.g. `scaled10000`): the
/// `hundred` map's density of obstacles and static nodes on a square holding N obstacles
/// (side 100 m * sqrt(N / 100)), for scale studies.
#[pyfunction]
#[pyo3(signature = (seed, map=None))]
fn paper_scenario<'py>(
    py: Python<'py>,
    seed: &Bound<'py, PyAny>,
    map: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let seed = seed_from_py(seed)?;
    let map = Builtin::by_name(map.as_deref().unwrap_or("low_density"))
        .map_err(|e| ParameterError::new_err(format!("map: {e}")))?;
    detached(py, "drawing a built-in scenario", move || {
        Json::of(&map.generate(seed))
    })?
    .into_py(py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_function(wrap_pyfunction!(validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(paper_scenario, m)?)?;
    Ok(())
}
