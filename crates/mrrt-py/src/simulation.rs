//! Moving obstacles and the closed-loop simulation (`mrrt simulate`): a scenario with moving
//! obstacles drawn, the simulation run, and its declared parameters.

use crate::convert::{
    f64_at, params_from_py, scenario_from_py, seed_from_py, write_number, write_rows, Json,
};
use crate::errors::{detached, guarded, scenario_error, sim_error, ParameterError};
use mrrt_core::scenarios;
use mrrt_core::{dynamic, registry};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};

/// Simulate the node among the scenario's moving obstacles (track, predict, replan with
/// `planner`, stop when no plan is safe); returns the `mrrt-sim/1` log as a tuple `(record,
/// samples, obstacle_positions, k)`: the record without its two long fields, the samples as
/// the bytes of an (n, 5) array of native-endian f64 (`t, x, y, theta, u`) and the obstacle
/// centres as those of an (n, k, 2) array. A long run's samples cost 8 bytes a number this
/// way, not a Python float in a dict each. `params` holds simulation parameters (see
/// `sim_param_specs`) and planner parameters together. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (scenario, planner, seed, params=None))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    planner: String,
    seed: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let scenario = scenario_from_py(scenario)?;
    let seed = seed_from_py(seed)?;
    let params = params_from_py(params)?;
    let (record, samples, positions, k) = detached(py, "simulating", move || {
        scenario.validate().map_err(scenario_error)?;
        let mut log = registry::simulate(&scenario, &planner, seed, &params).map_err(sim_error)?;
        if mrrt_core::cancel::requested() {
            // Interrupted: the log is dropped unread (`detached` raises KeyboardInterrupt).
            return Ok((Json::of(&())?, Vec::new(), Vec::new(), 0));
        }
        let samples = std::mem::take(&mut log.samples);
        let positions = std::mem::take(&mut log.obstacle_positions);
        let k = positions.first().map_or(0, Vec::len);
        let mut sample_bytes = Vec::with_capacity(samples.len() * 5 * 8);
        for s in &samples {
            for v in [s.t, s.x, s.y, s.theta, s.u] {
                sample_bytes.extend_from_slice(&v.to_ne_bytes());
            }
        }
        let mut position_bytes = Vec::with_capacity(positions.len() * k * 2 * 8);
        for row in &positions {
            if row.len() != k {
                return Err(crate::errors::internal_error(format!(
                    "a log sample holds {} obstacle centres, the first {k}",
                    row.len()
                )));
            }
            for p in row {
                position_bytes.extend_from_slice(&p.x.to_ne_bytes());
                position_bytes.extend_from_slice(&p.y.to_ne_bytes());
            }
        }
        Ok((Json::of(&log)?, sample_bytes, position_bytes, k))
    })?;
    PyTuple::new(
        py,
        [
            record.into_py(py)?,
            PyBytes::new(py, &samples).into_any(),
            PyBytes::new(py, &positions).into_any(),
            k.into_pyobject(py)?.into_any(),
        ],
    )
}

/// The JSON text, as UTF-8 bytes, of a log's `samples` (a list of `{t, x, y, theta, u}`) and
/// `obstacle_positions` (one list of `[x, y]` per sample) from the bytes of the (n, 5) and
/// (n, k, 2) native-endian f64 arrays `simulate` returns: the long part of a log file,
/// written at the speed of the number formatting. A non-finite number is an error (the file
/// format has none).
#[pyfunction]
fn log_arrays_json<'py>(
    py: Python<'py>,
    samples: &[u8],
    positions: &[u8],
    k: usize,
) -> PyResult<(Bound<'py, PyBytes>, Bound<'py, PyBytes>)> {
    let (out, pos) = detached(py, "writing a log", move || {
        let rows = samples.len() / 40;
        if samples.len() % 40 != 0 || positions.len() != rows * k * 16 {
            return Err(ParameterError::new_err(format!(
                "log arrays: {} bytes of samples and {} of obstacle centres do not make (n, 5) and (n, {k}, 2) arrays of f64",
                samples.len(),
                positions.len()
            )));
        }
        let mut out = Vec::with_capacity(rows * 5 * 24);
        out.push(b'[');
        for i in 0..rows {
            if i > 0 {
                out.push(b',');
            }
            for (j, key) in ["t", "x", "y", "theta", "u"].iter().enumerate() {
                out.extend_from_slice(if j == 0 { b"{\"" } else { b",\"" });
                out.extend_from_slice(key.as_bytes());
                out.extend_from_slice(b"\":");
                write_number(&mut out, f64_at(samples, i * 5 + j))?;
            }
            out.push(b'}');
        }
        out.push(b']');
        let mut pos = Vec::with_capacity(rows * k * 2 * 20 + rows * 3);
        pos.push(b'[');
        for i in 0..rows {
            if i > 0 {
                pos.push(b',');
            }
            write_rows(&mut pos, &positions[i * k * 16..(i + 1) * k * 16], 2)?;
        }
        pos.push(b']');
        Ok((out, pos))
    })?;
    Ok((PyBytes::new(py, &out), PyBytes::new(py, &pos)))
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
    m.add_function(wrap_pyfunction!(log_arrays_json, m)?)?;
    m.add_function(wrap_pyfunction!(dynamic_scenario, m)?)?;
    Ok(())
}
