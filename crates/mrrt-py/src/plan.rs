//! Planning: the planner names and their declared parameters, a plan in a built world, and
//! `Plan`, a finished plan held by the core whose scalars and paths are read one getter at a
//! time and whose bulk (the tree, the search areas) crosses to Python only when asked.

use crate::convert::{params_from_py, seed_from_py, to_py_sorted, Json};
use crate::errors::{detached, guarded, parameter_error};
use mrrt_core::path::Piece;
use mrrt_core::registry;
use mrrt_core::PlanResult;
use mrrt_core::World;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// Build ahead what a plan with these parameters would build on its first call.
pub(crate) fn prepare(
    py: Python<'_>,
    world: &World,
    planner: String,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let params = params_from_py(params)?;
    detached(py, "preparing", || {
        registry::prepare(world, &planner, &params).map_err(parameter_error)
    })
}

/// Plan in `world` from its start to its goal, the GIL released while the core plans.
pub(crate) fn plan(
    py: Python<'_>,
    world: &World,
    planner: String,
    seed: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyPlan> {
    let seed = seed_from_py(seed)?;
    let params = params_from_py(params)?;
    let result = detached(py, "planning", || {
        registry::plan(world, &planner, seed, &params).map_err(parameter_error)
    })?;
    Ok(PyPlan { result })
}

/// Points flat: `[x0, y0, x1, y1, ...]`.
fn flat(points: &[mrrt_core::geometry::Point]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y]).collect()
}

/// One finished plan, held by the core.
#[pyclass(frozen, module = "mrrt._core", name = "Plan")]
pub(crate) struct PyPlan {
    result: PlanResult,
}

#[pymethods]
impl PyPlan {
    /// The record without `raw_path`, `tree`, `areas`, `params` and `corners`, as plain Python
    /// values shaped like the result file (keys sorted).
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guarded("converting a result", || {
            to_py_sorted(py, &self.result.summary())
        })
    }

    /// The whole `mrrt-result/1` record as plain Python values, keys in the file's order.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guarded("converting a result", || Json::of(&self.result))?.into_py(py)
    }

    /// The whole `mrrt-result/1` record as the text of its file (compact JSON, keys in the
    /// file's order, spelled as Python's `json.dumps` spells it: `filetext`), written straight
    /// from the core: a large tree is never turned into Python values and back to be saved.
    fn record_json<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let text = guarded("converting a result", || {
            crate::filetext::file_text(&self.result)
        })?;
        Ok(PyBytes::new(py, text.as_bytes()))
    }

    /// How the search ended (`exact`, `timeout`, ...).
    #[getter]
    fn status(&self) -> &'static str {
        self.result.status.as_str()
    }

    /// Length of the smoothed path, metres (`inf` when there is none).
    #[getter]
    fn length(&self) -> f64 {
        self.result.path.length
    }

    /// Largest curvature along the smoothed path, 1/m (`inf` when unbounded or no path).
    #[getter]
    fn max_curvature(&self) -> f64 {
        self.result.path.max_curvature
    }

    /// R_min used, metres.
    #[getter]
    fn min_turn_radius(&self) -> f64 {
        self.result.path.min_turn_radius
    }

    /// Whether every corner meets R_min and is collision-free.
    #[getter]
    fn curvature_ok(&self) -> bool {
        self.result.path.curvature_ok
    }

    /// The planner's name.
    #[getter]
    fn planner(&self) -> &'static str {
        self.result.planner
    }

    /// The seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.result.seed
    }

    /// rho, the obstacle coverage density of Eq. 1.
    #[getter]
    fn rho(&self) -> f64 {
        self.result.rho
    }

    /// The path the post-processing started from (the tree's or the guide's), flat:
    /// `[x0, y0, x1, y1, ...]`.
    #[getter]
    fn raw_xy(&self) -> Vec<f64> {
        flat(&self.result.raw_path)
    }

    /// The pruned (and tightened) polyline, flat: `[x0, y0, x1, y1, ...]`.
    #[getter]
    fn pruned_xy(&self) -> Vec<f64> {
        flat(&self.result.path.polyline)
    }

    /// The smoothed path's pieces, flat: their kinds (`line`, `quad_bezier`, `arc`), all their
    /// points `[x, y, ...]` one piece after another (2, 3 and 2 points: an arc's two ends), and
    /// each arc's `(cx, cy, radius, start_angle, end_angle)`, flat, in order.
    #[getter]
    fn pieces_flat(&self) -> (Vec<&'static str>, Vec<f64>, Vec<f64>) {
        let n = self.result.path.pieces.len();
        let (mut kinds, mut xy, mut arcs) =
            (Vec::with_capacity(n), Vec::with_capacity(6 * n), vec![]);
        for piece in &self.result.path.pieces {
            kinds.push(piece.kind());
            match *piece {
                Piece::Line { a, b } => xy.extend([a.x, a.y, b.x, b.y]),
                Piece::QuadBezier(q) => xy.extend([q.p0.x, q.p0.y, q.p1.x, q.p1.y, q.p2.x, q.p2.y]),
                Piece::Arc {
                    center,
                    radius,
                    start_angle,
                    end_angle,
                } => {
                    let (s, e) = (piece.start(), piece.end());
                    xy.extend([s.x, s.y, e.x, e.y]);
                    arcs.extend([center.x, center.y, radius, start_angle, end_angle]);
                }
            }
        }
        (kinds, xy, arcs)
    }

    /// Start and goal, flat: `[sx, sy, gx, gy]`.
    #[getter]
    fn ends_xy(&self) -> [f64; 4] {
        let (s, g) = (self.result.start, self.result.goal);
        [s.x, s.y, g.x, g.y]
    }

    /// Seconds per phase, as `(name, seconds)` pairs in the record's order (`search`,
    /// `prune`, `smooth`, `total`).
    #[getter]
    fn timing(&self) -> [(&'static str, f64); 4] {
        self.result.timing.named()
    }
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
    guarded("listing parameters", || {
        Json::of(&registry::param_specs(&planner).map_err(parameter_error)?)
    })?
    .into_py(py)
}

/// Every status a plan can end with, as the result file names it (`exact` first: the one with
/// a path).
#[pyfunction]
fn statuses() -> Vec<&'static str> {
    mrrt_core::planners::Status::ALL
        .iter()
        .map(|s| s.as_str())
        .collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlan>()?;
    m.add_function(wrap_pyfunction!(planner_names, m)?)?;
    m.add_function(wrap_pyfunction!(statuses, m)?)?;
    m.add_function(wrap_pyfunction!(param_specs, m)?)?;
    Ok(())
}
