//! `mrrt._core`: the Python binding of `mrrt-core`.
//!
//! Conversions, error mapping and releasing the GIL; no algorithm lives here. Every function
//! takes plain Python values (a scenario as a dict, points as lists of `[x, y]`, parameters as a
//! dict of name to value) and returns plain values shaped exactly like the JSON files, because
//! each result crosses as the core's own JSON text (so an unbounded number is `None` here just
//! as it is `null` in a result file).
//!
//! Errors: a bad scenario raises `ScenarioError`, a bad planner name, parameter, seed or path
//! raises `ParameterError`; both subclass `ValueError` and read `field: what is wrong and what
//! is allowed`. A panic in the core is caught and raised as `RuntimeError` saying it is a bug,
//! never as pyo3's `PanicException`.
#![forbid(unsafe_code)]

use mrrt_core::params::ParameterError as CoreParameterError;
use mrrt_core::scenarios::Builtin;
use mrrt_core::{pipeline, registry};
use mrrt_core::{Point, Scenario, ScenarioError as CoreScenarioError, World};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyString};
use serde::Serialize;
use serde_json::{Map, Value};
use std::panic::{catch_unwind, AssertUnwindSafe};

mod handle;

create_exception!(
    mrrt,
    ScenarioError,
    PyValueError,
    "A scenario is invalid. The message reads `field: what is wrong and what is allowed`."
);
create_exception!(
    mrrt,
    ParameterError,
    PyValueError,
    "A planner name, parameter, seed or path is invalid. The message reads `name: what is wrong and what is allowed`."
);

fn scenario_error(e: CoreScenarioError) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

fn parameter_error(e: CoreParameterError) -> PyErr {
    ParameterError::new_err(e.to_string())
}

/// Run `f`, turning a panic into a `RuntimeError` that names it a bug: a panic must never
/// reach Python as `PanicException` (a `BaseException` that `except Exception` misses).
fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        Err(PyRuntimeError::new_err(format!(
            "internal error in mrrt-core while {what}: {msg} (this is a bug in mrrt; please report it with the scenario, planner, seed and parameters)"
        )))
    })
}

/// Run `f` with the GIL released (other Python threads go on meanwhile), panics guarded.
fn detached<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce() -> PyResult<T> + Send,
) -> PyResult<T> {
    py.detach(|| guarded(what, f))
}

/// JSON text from the core to Python values (`json.loads`).
fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.getattr("loads")?.call1((text,))
}

fn to_json(value: &impl Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| {
        PyRuntimeError::new_err(format!(
            "internal error in mrrt: a core value did not serialise: {e}"
        ))
    })
}

/// A scenario dict to the core's `Scenario`, naming the field path of any error.
fn scenario_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    guarded("reading the scenario", || {
        let mut de = pythonize::Depythonizer::from_object(obj);
        serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            // `.` is the root, `?` a key that is not a string.
            let field = if path == "." || path == "?" {
                "scenario".to_string()
            } else {
                path
            };
            ScenarioError::new_err(format!("{field}: {}", e.into_inner()))
        })
    })
}

fn seed_from_py(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    obj.extract::<u64>().map_err(|_| {
        let shown = obj
            .repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string());
        ParameterError::new_err(format!(
            "seed: must be an integer in [0, {}], got {shown}",
            u64::MAX
        ))
    })
}

/// A dict of parameters to JSON values. A non-finite float would become `null` on the way,
/// so it is refused here, by name.
fn params_from_py(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Map<String, Value>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Map::new());
    };
    let dict = obj.cast::<PyDict>().map_err(|_| {
        ParameterError::new_err("params: must be a dict of parameter name to value")
    })?;
    for (k, v) in dict.iter() {
        let name = k.cast::<PyString>().map_err(|_| {
            ParameterError::new_err(format!("params: names must be strings, got {k}"))
        })?;
        if let Ok(f) = v.cast::<PyFloat>() {
            let x = f.value();
            if !x.is_finite() {
                return Err(ParameterError::new_err(format!(
                    "{name}: must be a finite number, got {x}"
                )));
            }
        }
    }
    guarded("reading the parameters", || {
        pythonize::depythonize::<Map<String, Value>>(dict)
            .map_err(|e| ParameterError::new_err(format!("params: {e}")))
    })
}

/// A sequence of `[x, y]` pairs to points, all finite.
fn path_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Point>> {
    let pairs: Vec<[f64; 2]> = obj.extract().map_err(|_| {
        ParameterError::new_err("path: must be a sequence of [x, y] pairs of numbers")
    })?;
    for (i, p) in pairs.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(ParameterError::new_err(format!(
                "path[{i}]: must be finite numbers, got [{}, {}]",
                p[0], p[1]
            )));
        }
    }
    Ok(pairs.into_iter().map(Point::from).collect())
}

/// The planner names, e.g. `["rrt", "mrrt"]`.
#[pyfunction]
fn planner_names() -> Vec<&'static str> {
    registry::planner_names()
}

/// The declared parameters of `planner`: a list of dicts with `name`, `kind`, `default`,
/// `min`, `max`, `unit`, `doc`.
#[pyfunction]
fn param_specs<'py>(py: Python<'py>, planner: String) -> PyResult<Bound<'py, PyAny>> {
    let text = guarded("listing parameters", || {
        to_json(&registry::param_specs(&planner).map_err(parameter_error)?)
    })?;
    from_json(py, &text)
}

/// Validate a scenario dict (start and goal must be free) and return it normalised: defaults
/// filled in, numbers as floats.
#[pyfunction]
fn validate_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let text = detached(py, "validating the scenario", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        to_json(world.scenario())
    })?;
    from_json(py, &text)
}

/// What the planner sees of a scenario: `rho`, `robot_radius`, `min_turn_radius`,
/// `free_bounds` and the inflated `disks` with their origin.
#[pyfunction]
fn world_info<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let text = detached(py, "describing the world", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        to_json(&registry::world_info(&world))
    })?;
    from_json(py, &text)
}

/// Plan from the scenario's start to its goal; returns the `mrrt-result/1` record as a dict.
/// The GIL is released while the world is built and the planner runs.
#[pyfunction]
#[pyo3(signature = (scenario, planner, seed, params=None))]
fn plan<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    planner: String,
    seed: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let seed = seed_from_py(seed)?;
    let params = params_from_py(params)?;
    let text = detached(py, "planning", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        let result = registry::plan(&world, &planner, seed, &params).map_err(parameter_error)?;
        Ok(result.to_json())
    })?;
    from_json(py, &text)
}

/// Greedy node deletion (§3.4) of a free polyline; returns the kept points.
#[pyfunction]
fn prune<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let path = path_from_py(path)?;
    let text = detached(py, "pruning", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        to_json(&pipeline::prune_path(&world, &path))
    })?;
    from_json(py, &text)
}

/// Tighten a free polyline toward the locally shortest path; returns the new points.
#[pyfunction]
fn tighten<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let path = path_from_py(path)?;
    let text = detached(py, "tightening", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        to_json(&pipeline::tighten_path(&world, &path))
    })?;
    from_json(py, &text)
}

/// Smooth a free polyline with quadratic Béziers (§3.5); `params` takes the post-processing
/// parameters. Returns `pieces`, `length`, `max_curvature`, `min_turn_radius`,
/// `curvature_ok`, `corners`, `repair` and the `polyline` that was smoothed.
#[pyfunction]
#[pyo3(signature = (scenario, path, params=None))]
fn smooth<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from_py(scenario)?;
    let path = path_from_py(path)?;
    let params = params_from_py(params)?;
    let text = detached(py, "smoothing", move || {
        let world = World::new(scenario).map_err(scenario_error)?;
        to_json(&registry::smooth_path(&world, &path, &params).map_err(parameter_error)?)
    })?;
    from_json(py, &text)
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
    let text = detached(py, "drawing a built-in scenario", move || {
        to_json(&map.generate(seed))
    })?;
    from_json(py, &text)
}

// --- Sensor-network missions (mrrt wsn) ------------------------------------------------------

/// Run a sensor-network mission on a scenario dict (static nodes with a `sensing_radius`,
/// mobile nodes, optional `failures`); returns the `mrrt-wsn/1` report as JSON text. `params`
/// holds the mission's parameters and any M-RRT parameter. The GIL is released meanwhile.
#[pyfunction]
#[pyo3(signature = (scenario, params=None))]
fn wsn(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let scenario = scenario_from_py(scenario)?;
    let params = params_from_py(params)?;
    detached(py, "running a sensor-network mission", move || {
        let report = registry::wsn_mission(&scenario, &params).map_err(|e| match e {
            mrrt_core::wsn::WsnError::Scenario(e) => scenario_error(e),
            mrrt_core::wsn::WsnError::Parameter(e) => parameter_error(e),
        })?;
        Ok(report.to_json())
    })
}

/// The fraction of `bounds` (`[xmin, ymin, xmax, ymax]`) covered by the union of `discs`
/// (a sequence of `[x, y, r]`), exact up to round-off.
#[pyfunction]
fn coverage(py: Python<'_>, discs: &Bound<'_, PyAny>, bounds: &Bound<'_, PyAny>) -> PyResult<f64> {
    let discs: Vec<[f64; 3]> = discs.extract().map_err(|_| {
        ParameterError::new_err("discs: must be a sequence of [x, y, r] triples of numbers")
    })?;
    let b: [f64; 4] = bounds
        .extract()
        .map_err(|_| ParameterError::new_err("bounds: must be [xmin, ymin, xmax, ymax]"))?;
    if !b.iter().all(|v| v.is_finite()) || b[2] <= b[0] || b[3] <= b[1] {
        return Err(ParameterError::new_err(format!(
            "bounds: must be finite with xmin < xmax and ymin < ymax, got {b:?}"
        )));
    }
    for (i, d) in discs.iter().enumerate() {
        if !d.iter().all(|v| v.is_finite()) || d[2] < 0.0 {
            return Err(ParameterError::new_err(format!(
                "discs[{i}]: must be finite with r >= 0, got {d:?}"
            )));
        }
    }
    detached(py, "computing coverage", move || {
        let discs: Vec<mrrt_core::Disk> = discs
            .iter()
            .map(|d| mrrt_core::Disk::new(Point::new(d[0], d[1]), d[2]))
            .collect();
        let rect = mrrt_core::Aabb::new(Point::new(b[0], b[1]), Point::new(b[2], b[3]));
        Ok(mrrt_core::wsn::coverage_fraction(&discs, rect))
    })
}

/// Minimum-cost assignment of the rows of `cost` (a list of rows; `None` or `inf` marks an
/// infeasible pair) to distinct columns: for each row its column, or `None`.
#[pyfunction]
fn assign(py: Python<'_>, cost: &Bound<'_, PyAny>) -> PyResult<Vec<Option<usize>>> {
    let rows: Vec<Vec<Option<f64>>> = cost.extract().map_err(|_| {
        ParameterError::new_err("cost: must be a list of rows of numbers (None for no pair)")
    })?;
    for (i, row) in rows.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            if c.is_some_and(f64::is_nan) {
                return Err(ParameterError::new_err(format!(
                    "cost[{i}][{j}]: must not be NaN"
                )));
            }
        }
    }
    detached(py, "assigning", move || Ok(mrrt_core::wsn::assign(&rows)))
}

/// The declared parameters of a mission (its own, then the M-RRT planner's), as
/// `param_specs` lists them.
#[pyfunction]
fn wsn_param_specs<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let text = guarded("listing parameters", || {
        to_json(&registry::wsn_param_specs())
    })?;
    from_json(py, &text)
}

fn add_wsn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wsn, m)?)?;
    m.add_function(wrap_pyfunction!(coverage, m)?)?;
    m.add_function(wrap_pyfunction!(assign, m)?)?;
    m.add_function(wrap_pyfunction!(wsn_param_specs, m)?)?;
    Ok(())
}

// --- Moving obstacles and the closed-loop simulation (issue 4, branch dyn-core) ---

/// Simulate the node among the scenario's moving obstacles (track, predict, replan with
/// `planner`, stop when no plan is safe); returns the `mrrt-sim/1` log as JSON text. `params`
/// holds simulation parameters (see `sim_param_specs`) and planner parameters together. The
/// GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (scenario, planner, seed, params=None))]
fn simulate(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    planner: String,
    seed: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let scenario = scenario_from_py(scenario)?;
    let seed = seed_from_py(seed)?;
    let params = params_from_py(params)?;
    detached(py, "simulating", move || {
        scenario.validate().map_err(scenario_error)?;
        match registry::simulate(&scenario, &planner, seed, &params) {
            Ok(log) => Ok(log.to_json()),
            Err(mrrt_core::dynamic::SimError::Scenario(e)) => Err(scenario_error(e)),
            Err(mrrt_core::dynamic::SimError::Parameter(e)) => Err(parameter_error(e)),
        }
    })
}

/// The declared simulation parameters: a list of dicts like `param_specs`.
#[pyfunction]
fn sim_param_specs<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let text = guarded("listing simulation parameters", || {
        to_json(&mrrt_core::dynamic::sim_param_specs())
    })?;
    from_json(py, &text)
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
    let text = detached(py, "drawing a dynamic scenario", move || {
        let s = mrrt_core::scenarios::dynamic_scenario(&map, n_moving, max_speed, seed)
            .map_err(ParameterError::new_err)?;
        to_json(&s)
    })?;
    from_json(py, &text)
}

fn add_dynamic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim_param_specs, m)?)?;
    m.add_function(wrap_pyfunction!(dynamic_scenario, m)?)?;
    Ok(())
}

// --- end of the issue 4 dyn-core block ---

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add_function(wrap_pyfunction!(planner_names, m)?)?;
    m.add_function(wrap_pyfunction!(param_specs, m)?)?;
    m.add_function(wrap_pyfunction!(paper_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(world_info, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(prune, m)?)?;
    m.add_function(wrap_pyfunction!(tighten, m)?)?;
    m.add_function(wrap_pyfunction!(smooth, m)?)?;
    m.add_class::<handle::PyWorld>()?;
    m.add_class::<handle::PyPlan>()?;
    add_wsn(m)?;
    add_dynamic(m)?;
    Ok(())
}
