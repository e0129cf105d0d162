//! Sensor-network missions (`mrrt wsn`): a mission run, its declared parameters, and the two
//! computations it is built on that Python also uses on their own (the covered fraction of a
//! rectangle, the minimum-cost assignment).

use crate::convert::{mission_scenario_from_py, params_from_py, write_rows, Json};
use crate::errors::{detached, guarded, internal_error, wsn_error, ParameterError};
use mrrt_core::registry;
use mrrt_core::wsn::{assign as assign_rows, coverage_fraction};
use mrrt_core::{Aabb, Disk, Point};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde_json::Value;

/// Run a sensor-network mission on a scenario dict (static nodes with a `sensing_radius`,
/// mobile nodes, optional `failures`); returns the `mrrt-wsn/1` report as `(record,
/// trajectories)`: the record without its `trajectories`, which come apart as the bytes of
/// one (n, 3) native-endian f64 array of `[t, x, y]` per mobile node (8 bytes a number, not a
/// Python float in a list each). `params` holds the mission's parameters and any M-RRT
/// parameter. The scenario's `start` and `goal` may be left out (a mission never reads them);
/// the report's scenario then leaves them out too. The GIL is released meanwhile.
#[pyfunction]
#[pyo3(signature = (scenario, params=None))]
fn wsn<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Vec<Bound<'py, PyBytes>>)> {
    let (scenario, filled) = mission_scenario_from_py(scenario)?;
    let params = params_from_py(params)?;
    let (record, tracks) = detached(py, "running a sensor-network mission", move || {
        let mut report = registry::wsn_mission(&scenario, &params).map_err(wsn_error)?;
        let tracks: Vec<Vec<u8>> = std::mem::take(&mut report.trajectories)
            .iter()
            .map(|track| {
                track
                    .iter()
                    .flatten()
                    .flat_map(|v| v.to_ne_bytes())
                    .collect()
            })
            .collect();
        if filled.is_empty() {
            return Ok((Json::of(&report)?, tracks));
        }
        let mut value = serde_json::to_value(&report)
            .map_err(|e| internal_error(format!("a core value did not serialise: {e}")))?;
        if let Some(s) = value.get_mut("scenario").and_then(Value::as_object_mut) {
            for name in &filled {
                s.remove(*name);
            }
        }
        Ok((Json::of(&value)?, tracks))
    })?;
    let tracks = tracks.iter().map(|b| PyBytes::new(py, b)).collect();
    Ok((record.into_py(py)?, tracks))
}

/// The JSON text, as UTF-8 bytes, of the rows of an (n, `width`) native-endian f64 array
/// given as its bytes: `[[a, b, ...], ...]`, written at the speed of the number formatting.
/// A non-finite number is an error (the file formats hold none).
#[pyfunction]
fn rows_json<'py>(py: Python<'py>, data: &[u8], width: usize) -> PyResult<Bound<'py, PyBytes>> {
    let out = detached(py, "writing rows of numbers", move || {
        if width == 0 || data.len() % (8 * width) != 0 {
            return Err(ParameterError::new_err(format!(
                "rows: {} bytes do not make rows of {width} f64",
                data.len()
            )));
        }
        let mut out = Vec::with_capacity(data.len() * 3);
        write_rows(&mut out, data, width)?;
        Ok(out)
    })?;
    Ok(PyBytes::new(py, &out))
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
        let discs: Vec<Disk> = discs
            .iter()
            .map(|d| Disk::new(Point::new(d[0], d[1]), d[2]))
            .collect();
        let rect = Aabb::new(Point::new(b[0], b[1]), Point::new(b[2], b[3]));
        Ok(coverage_fraction(&discs, rect))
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
    detached(py, "assigning", move || Ok(assign_rows(&rows)))
}

/// The declared parameters of a mission (its own, then the M-RRT planner's), as
/// `param_specs` lists them.
#[pyfunction]
fn wsn_param_specs<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    guarded("listing parameters", || {
        Json::of(&registry::wsn_param_specs())
    })?
    .into_py(py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wsn, m)?)?;
    m.add_function(wrap_pyfunction!(rows_json, m)?)?;
    m.add_function(wrap_pyfunction!(coverage, m)?)?;
    m.add_function(wrap_pyfunction!(assign, m)?)?;
    m.add_function(wrap_pyfunction!(wsn_param_specs, m)?)?;
    Ok(())
}
