//! Scenarios and built worlds: a scenario validated and normalised, a built-in one drawn, and
//! `World`, a scenario built for planning (obstacles and nodes inflated and indexed once) that
//! stays on the Rust side so that every plan and every post-processing step on it reuses it.

use crate::convert::{scenario_from_py, seed_from_py, Json};
use crate::errors::{detached, scenario_error, ParameterError};
use crate::plan;
use crate::postprocess::{self, PolylineStep};
use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::world::maps::{self, Unknown};
use mrrt_core::world::polygons::load;
use mrrt_core::world::{OccupancyGrid, Polygon};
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

    /// The occupancy grid, when the scenario has one: `width`, `height`, `resolution`,
    /// `origin` and `cells` (bytes, 1 blocked, row by row from the top); `None` otherwise.
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(cells) = self.world.checker().cells() else {
            return Ok(None);
        };
        grid_dict(py, cells.grid(), true).map(Some)
    }

    /// The polygon obstacles, when the scenario has some: `shapes` (each polygon a list of
    /// rings, the shell first, each ring a list of `(x, y)`, open) and `radius` (how far they
    /// are grown); `None` otherwise.
    fn polygons<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(p) = self.world.checker().polygons() else {
            return Ok(None);
        };
        let d = pyo3::types::PyDict::new(py);
        d.set_item("shapes", shapes(p.map().polygons()))?;
        d.set_item("radius", p.radius())?;
        Ok(Some(d.into_any()))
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

fn grid_dict<'py>(
    py: Python<'py>,
    g: &OccupancyGrid,
    with_cells: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let d = pyo3::types::PyDict::new(py);
    d.set_item("width", g.width())?;
    d.set_item("height", g.height())?;
    d.set_item("resolution", g.resolution())?;
    d.set_item("origin", (g.origin().x, g.origin().y))?;
    let e = g.extent();
    d.set_item("bounds", (e.min.x, e.min.y, e.max.x, e.max.y))?;
    d.set_item("blocked", g.blocked_count())?;
    if with_cells {
        let bytes = py.detach(|| g.to_bytes_top_down());
        d.set_item("cells", pyo3::types::PyBytes::new(py, &bytes))?;
    }
    Ok(d.into_any())
}

/// Read a map file (a Nav2 map_server YAML or a MovingAI `.map`) and describe it: `width`,
/// `height`, `resolution`, `origin`, `bounds` (its extent), `blocked` (cells), and with
/// `cells=True` the cells themselves (bytes, 1 blocked, row by row from the top). `unknown` is
/// `"blocked"` (default) or `"free"`. Raises `ScenarioError` naming the file and field.
#[pyfunction]
#[pyo3(signature = (path, unknown=None, cells=false))]
fn read_map<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    unknown: Option<String>,
    cells: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let unknown = match unknown.as_deref() {
        None | Some("blocked") => Unknown::Blocked,
        Some("free") => Unknown::Free,
        Some(other) => {
            return Err(crate::errors::ScenarioError::new_err(format!(
                "unknown: must be \"blocked\" or \"free\", got {other:?}"
            )))
        }
    };
    let grid = detached(py, "reading a map", move || {
        maps::load_map(&path, unknown).map_err(scenario_error)
    })?;
    grid_dict(py, &grid, cells)
}

type Shapes = Vec<Vec<Vec<(f64, f64)>>>;

fn shapes(polygons: &[Polygon]) -> Shapes {
    polygons
        .iter()
        .map(|p| {
            p.rings()
                .map(|r| r.iter().map(|q| (q.x, q.y)).collect())
                .collect()
        })
        .collect()
}

/// Read a polygon file (GeoJSON `.geojson`/`.json`, or WKT `.wkt`): `shapes` (as
/// `World.polygons`) and `bounds`, the file's own (a GeoJSON `bbox`) or `None`. Raises
/// `ScenarioError` naming the file and field.
#[pyfunction]
fn read_polygons<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let file = detached(py, "reading polygons", move || {
        load::load_polygons(&path).map_err(scenario_error)
    })?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("shapes", shapes(&file.polygons))?;
    d.set_item("bounds", file.bounds)?;
    Ok(d.into_any())
}

/// The bounds of a scenario made from polygons that give none (`shapes` as `World.polygons`,
/// each ring checked): their bounding box grown on every side by 5 % of its larger side plus
/// the robot's diameter.
#[pyfunction]
fn padded_bounds(shapes: Vec<Vec<Vec<[f64; 2]>>>, robot_radius: f64) -> PyResult<[f64; 4]> {
    let mut polys = Vec::with_capacity(shapes.len());
    for (i, rings) in shapes.into_iter().enumerate() {
        polys.push(load::check_polygon(rings).map_err(|(k, m)| {
            crate::errors::ScenarioError::new_err(format!("polygons.shapes[{i}][{k}]: {m}"))
        })?);
    }
    Ok(load::padded_bounds(&polys, robot_radius))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_function(wrap_pyfunction!(read_map, m)?)?;
    m.add_function(wrap_pyfunction!(read_polygons, m)?)?;
    m.add_function(wrap_pyfunction!(padded_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(paper_scenario, m)?)?;
    Ok(())
}
