//! Values across the boundary. Into the core: a scenario dict, a seed, a parameter dict, a
//! path of `[x, y]` pairs, each checked here and named in its error. Out of the core: every
//! structured value (records, scenarios, parameter specs) becomes plain Python values shaped
//! exactly like the JSON files, so that a non-finite number is `None` here as it is `null`
//! in a file: through the core's own JSON text (`Json`), which keeps the file's key order, or,
//! for the small summary of a plan read on every call, through `serde_json::Value`
//! (`to_py_sorted`: keys sorted, measured twice as fast as parsing text).

use crate::errors::{guarded, internal_error, ParameterError, ScenarioError};
use mrrt_core::{Point, Scenario};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyString};
use serde::Serialize;
use serde_json::{Map, Value};

/// A core value as JSON text: the one form in which structured values leave the core. Made
/// where the work is done (the GIL may be released), turned into Python values by `into_py`.
pub(crate) struct Json(String);

impl Json {
    /// The JSON text of `value`.
    pub(crate) fn of(value: &impl Serialize) -> PyResult<Json> {
        serde_json::to_string(value)
            .map(Json)
            .map_err(|e| internal_error(format!("a core value did not serialise: {e}")))
    }

    /// The value as plain Python values (`json.loads`: dicts, lists, floats, `None`).
    pub(crate) fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
        py.import("json")?.getattr("loads")?.call1((self.0,))
    }
}

/// A core value as plain Python values through `serde_json::Value` (keys in sorted order):
/// 8.7 µs instead of 19.5 µs through text for the default plan's summary.
pub(crate) fn to_py_sorted<'py>(
    py: Python<'py>,
    value: &impl Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| internal_error(format!("a core value did not convert: {e}")))?;
    pythonize::pythonize(py, &v)
        .map_err(|e| internal_error(format!("a core value did not convert: {e}")))
}

/// A scenario dict to the core's `Scenario`, naming the field path of any error.
pub(crate) fn scenario_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    guarded("reading the scenario", || {
        let mut de = pythonize::Depythonizer::from_object(obj);
        serde_path_to_error::deserialize(&mut de).map_err(named_scenario_error)
    })
}

/// A mission's scenario dict: as [`scenario_from_py`], except that the fields a mission never
/// reads may be left out (`mrrt_core::wsn::fill_unused_fields`); also returns their names.
pub(crate) fn mission_scenario_from_py(
    obj: &Bound<'_, PyAny>,
) -> PyResult<(Scenario, Vec<&'static str>)> {
    guarded("reading the scenario", || {
        let mut value: Value = pythonize::depythonize(obj)
            .map_err(|e| ScenarioError::new_err(format!("scenario: {e}")))?;
        let filled = mrrt_core::wsn::fill_unused_fields(&mut value);
        let scenario = serde_path_to_error::deserialize(value).map_err(named_scenario_error)?;
        Ok((scenario, filled))
    })
}

fn named_scenario_error<E: std::fmt::Display>(e: serde_path_to_error::Error<E>) -> PyErr {
    let path = e.path().to_string();
    // `.` is the root, `?` a key that is not a string.
    let root = path == "." || path == "?";
    let message = e.into_inner().to_string();
    // serde says "missing field `start`" of the object holding it: name the field itself.
    if let Some(name) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        let field = if root {
            name.to_string()
        } else {
            format!("{path}.{name}")
        };
        return ScenarioError::new_err(format!("{field}: is required"));
    }
    let field = if root { "scenario".to_string() } else { path };
    ScenarioError::new_err(format!("{field}: {message}"))
}

pub(crate) fn seed_from_py(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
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
pub(crate) fn params_from_py(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Map<String, Value>> {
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
pub(crate) fn path_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Point>> {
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
