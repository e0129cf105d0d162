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
    let value = scenario_value(obj)?;
    guarded("reading the scenario", || {
        Scenario::from_value(value).map_err(scenario_err)
    })
}

/// A scenario dict as JSON, an error naming the field.
fn scenario_value(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    value_from_py(obj, "scenario", &mut String::new(), 0)
        .map_err(|(field, m)| scenario_err(format!("{field}: {m}")))
}

/// A scenario error on one line: a key may hold a newline or another control character,
/// which is escaped.
fn scenario_err(message: impl std::fmt::Display) -> PyErr {
    let text = message.to_string();
    let one_line: String = text
        .chars()
        .flat_map(|c| {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect();
    ScenarioError::new_err(one_line)
}

/// A mission's scenario dict: as [`scenario_from_py`], except that the fields a mission never
/// reads may be left out (`mrrt_core::wsn::fill_unused_fields`); also returns their names.
pub(crate) fn mission_scenario_from_py(
    obj: &Bound<'_, PyAny>,
) -> PyResult<(Scenario, Vec<&'static str>)> {
    let mut value = scenario_value(obj)?;
    guarded("reading the scenario", || {
        let filled = mrrt_core::wsn::fill_unused_fields(&mut value);
        let scenario = Scenario::from_value(value).map_err(scenario_err)?;
        Ok((scenario, filled))
    })
}

/// Deepest nesting of lists and dicts read from Python.
const MAX_DEPTH: usize = 64;

/// A Python value (dicts, lists, tuples, strings, numbers, booleans, `None`) as JSON, so
/// that the core's reader sees exactly what a file would hold: a boolean stays a boolean
/// (refused where a number is meant) and a non-finite float, which JSON cannot hold, is
/// refused here. An error is `(field path, message)`; `path` is the path so far (empty at
/// the root, named `root`).
fn value_from_py(
    obj: &Bound<'_, PyAny>,
    root: &str,
    path: &mut String,
    depth: usize,
) -> Result<Value, (String, String)> {
    use pyo3::types::{PyBool, PyInt, PyList, PyTuple};
    let here = |path: &String| {
        if path.is_empty() {
            root.to_string()
        } else {
            path.clone()
        }
    };
    if depth > MAX_DEPTH {
        return Err((here(path), format!("nested deeper than {MAX_DEPTH} levels")));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if let Ok(i) = obj.cast::<PyInt>() {
        if let Ok(v) = i.extract::<i64>() {
            return Ok(Value::from(v));
        }
        if let Ok(v) = i.extract::<u64>() {
            return Ok(Value::from(v));
        }
        return Err((here(path), format!("the integer {i} is out of range")));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        let x = f.value();
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| (here(path), format!("must be a finite number, got {x}")));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return s
            .to_cow()
            .map(|s| Value::String(s.into_owned()))
            .map_err(|_| (here(path), "is not valid text (UTF-8)".to_string()));
    }
    let len = path.len();
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let Ok(key) = k.cast::<PyString>().map(|k| k.to_string()) else {
                return Err((here(path), format!("keys must be strings, got {k}")));
            };
            if !path.is_empty() {
                path.push('.');
            }
            // A key with a line break or other control character is named quoted and escaped,
            // so that an error stays on one line.
            if key.chars().any(char::is_control) {
                path.push_str(&format!("{key:?}"));
            } else {
                path.push_str(&key);
            }
            let v = value_from_py(&v, root, path, depth + 1)?;
            path.truncate(len);
            map.insert(key, v);
        }
        return Ok(Value::Object(map));
    }
    let items: Vec<Bound<'_, PyAny>> = if let Ok(l) = obj.cast::<PyList>() {
        l.iter().collect()
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        t.iter().collect()
    } else if let Some(item) = obj
        .hasattr("dtype")
        .unwrap_or(false)
        .then(|| obj.call_method0("item").ok())
        .flatten()
    {
        // A numpy scalar: its Python value.
        return value_from_py(&item, root, path, depth + 1);
    } else {
        let kind = obj
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        return Err((
            here(path),
            format!("must be a number, a string, a list or a mapping, got a {kind}"),
        ));
    };
    let mut out = Vec::with_capacity(items.len());
    for (i, v) in items.iter().enumerate() {
        path.push_str(&format!("[{i}]"));
        out.push(value_from_py(v, root, path, depth + 1)?);
        path.truncate(len);
    }
    Ok(Value::Array(out))
}

pub(crate) fn seed_from_py(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    let not_bool = if obj.is_instance_of::<pyo3::types::PyBool>() {
        Err(())
    } else {
        Ok(obj)
    };
    not_bool
        .and_then(|o| o.extract::<u64>().map_err(|_| ()))
        .map_err(|_| {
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
    let mut out = Map::new();
    for (k, v) in dict.iter() {
        let name = k
            .cast::<PyString>()
            .map_err(|_| {
                ParameterError::new_err(format!("params: names must be strings, got {k}"))
            })?
            .to_string();
        let value = value_from_py(&v, &name, &mut String::new(), 0)
            .map_err(|(field, m)| ParameterError::new_err(format!("{field}: {m}")))?;
        out.insert(name, value);
    }
    Ok(out)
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

/// The `i`th native-endian f64 of `bytes` (the buffer of a float64 array).
pub(crate) fn f64_at(bytes: &[u8], i: usize) -> f64 {
    f64::from_ne_bytes(bytes[i * 8..i * 8 + 8].try_into().expect("8 bytes"))
}

/// Append `v` to `out` as a JSON number; a non-finite number is an error (the file formats
/// hold none).
pub(crate) fn write_number(out: &mut Vec<u8>, v: f64) -> PyResult<()> {
    if !v.is_finite() {
        return Err(ParameterError::new_err(format!(
            "a file holds finite numbers only, got {v}"
        )));
    }
    serde_json::to_writer(&mut *out, &v).expect("a finite number writes");
    Ok(())
}

/// Append the rows of the (n, `width`) f64 array whose bytes are `data` to `out` as JSON,
/// `[[a, b, ...], ...]` (`width` > 0 and `data` whole rows: the caller checks).
pub(crate) fn write_rows(out: &mut Vec<u8>, data: &[u8], width: usize) -> PyResult<()> {
    out.push(b'[');
    for i in 0..data.len() / (8 * width) {
        out.extend_from_slice(if i == 0 { b"[" } else { b",[" });
        for j in 0..width {
            if j > 0 {
                out.push(b',');
            }
            write_number(out, f64_at(data, i * width + j))?;
        }
        out.push(b']');
    }
    out.push(b']');
    Ok(())
}
