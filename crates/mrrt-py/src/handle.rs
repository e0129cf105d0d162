//! Handles that stay on the Rust side between calls: a built world (`World`), planned in as
//! often as wanted without converting and indexing the scenario again, and a finished plan
//! (`Plan`), whose bulk (the tree, the search areas) crosses to Python only when asked.

use crate::{detached, from_json, guarded, parameter_error, params_from_py, scenario_error};
use crate::{scenario_from_py, seed_from_py};
use mrrt_core::path::Piece;
use mrrt_core::registry;
use mrrt_core::PlanResult;
use mrrt_core::World;
use pyo3::prelude::*;
use std::sync::Arc;

/// A scenario built for planning: obstacles and nodes inflated and indexed once. Immutable;
/// safe to plan in from several threads at once.
#[pyclass(frozen, module = "mrrt._core", name = "World")]
pub struct PyWorld {
    world: Arc<World>,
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
        Ok(PyWorld {
            world: Arc::new(world),
        })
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
        let params = params_from_py(params)?;
        let world = Arc::clone(&self.world);
        detached(py, "preparing", move || {
            registry::prepare(&world, &planner, &params).map_err(parameter_error)
        })
    }

    /// Plan from the scenario's start to its goal; the GIL is released while the core plans.
    #[pyo3(signature = (planner, seed, params=None))]
    fn plan(
        &self,
        py: Python<'_>,
        planner: String,
        seed: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyPlan> {
        let seed = seed_from_py(seed)?;
        let params = params_from_py(params)?;
        let world = Arc::clone(&self.world);
        let result = detached(py, "planning", move || {
            registry::plan(&world, &planner, seed, &params).map_err(parameter_error)
        })?;
        Ok(PyPlan { result })
    }
}

/// One finished plan, held by the core.
#[pyclass(frozen, module = "mrrt._core", name = "Plan")]
pub struct PyPlan {
    result: PlanResult,
}

#[pymethods]
impl PyPlan {
    /// The record without `raw_path`, `tree`, `areas`, `params` and `corners`, as plain Python
    /// values shaped like the result file.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guarded("converting a result", || to_py(py, &self.result.summary()))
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

    /// The pruned (and tightened) polyline, flat: `[x0, y0, x1, y1, ...]`.
    #[getter]
    fn pruned_xy(&self) -> Vec<f64> {
        self.result
            .path
            .polyline
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect()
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

    /// The whole `mrrt-result/1` record as plain Python values, keys in the file's order.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = guarded("converting a result", || Ok(self.result.to_json()))?;
        from_json(py, &text)
    }
}

/// A core value to Python values through `serde_json::Value`, so that a non-finite number
/// becomes `None` exactly as it becomes `null` in a result file (keys in sorted order).
fn to_py<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!(
            "internal error in mrrt: a core value did not convert: {e}"
        ))
    })?;
    pythonize::pythonize(py, &v).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!(
            "internal error in mrrt: a core value did not convert: {e}"
        ))
    })
}
