//! Post-processing of a given polyline in a built world: greedy deletion, tightening and
//! smoothing, each the core's own step, the GIL released while it runs.

use crate::convert::{params_from_py, path_from_py, Json};
use crate::errors::{detached, parameter_error};
use mrrt_core::{pipeline, registry};
use mrrt_core::{Point, World};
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
        Json::of(&registry::smooth_path(world, &path, &params).map_err(parameter_error)?)
    })?
    .into_py(py)
}
