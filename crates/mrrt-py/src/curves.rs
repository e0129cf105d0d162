//! Dubins curves: the shortest forward paths of bounded curvature between two poses.

use crate::errors::ParameterError;
use mrrt_core::geometry::{dubins_paths as paths_between, DubinsPath, Pose};
use pyo3::prelude::*;

/// One Dubins path as Python sees it: `(word, length, [l1, l2, l3])`, the piece lengths in
/// metres.
type PathTuple = (&'static str, f64, [f64; 3]);

fn as_tuple(p: &DubinsPath) -> PathTuple {
    (p.word.name(), p.length(), p.lengths)
}

/// A pose from `(x, y, yaw)`; `name` is the argument in the error message.
fn pose(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Pose> {
    let [x, y, yaw]: [f64; 3] = v.extract().map_err(|_| {
        ParameterError::new_err(format!("{name}: must be (x, y, yaw), three numbers"))
    })?;
    let pose = Pose::new(x, y, yaw);
    if !pose.is_finite() {
        return Err(ParameterError::new_err(format!(
            "{name}: must be finite, got ({x}, {y}, {yaw})"
        )));
    }
    Ok(pose)
}

/// Every Dubins word joining the two poses, shortest first.
fn all(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, radius: f64) -> PyResult<Vec<PathTuple>> {
    let (a, b) = (pose("start", start)?, pose("goal", goal)?);
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(ParameterError::new_err(format!(
            "radius: must be a finite number > 0, got {radius}"
        )));
    }
    Ok(paths_between(a, b, radius).iter().map(as_tuple).collect())
}

/// The shortest Dubins path from `start` to `goal` (each `(x, y, yaw)`, metres and radians)
/// turning at radius `radius` (metres): `(word, length, [l1, l2, l3])`.
#[pyfunction]
fn dubins_shortest(
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    radius: f64,
) -> PyResult<PathTuple> {
    let paths = all(start, goal, radius)?;
    Ok(paths[0])
}

/// Every Dubins word that joins `start` to `goal` at radius `radius`, shortest first, each as
/// `(word, length, [l1, l2, l3])`.
#[pyfunction]
fn dubins_paths(
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    radius: f64,
) -> PyResult<Vec<PathTuple>> {
    all(start, goal, radius)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dubins_shortest, m)?)?;
    m.add_function(wrap_pyfunction!(dubins_paths, m)?)?;
    Ok(())
}
