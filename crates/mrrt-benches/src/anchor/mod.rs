//! The polyanya anchor: our exact any-angle planner on a grid (`grid_shortest_path`, the
//! `visibility` planner's grid search) beside the `polyanya` crate on a rectangle mesh of the
//! same free cells, on the same far-apart queries.
//!
//! Both plan for a point, or nearly: polyanya's mesh is the free cells themselves, and our
//! cells are grown by [`RADIUS_CELLS`] of a cell. Both forbid passing between two blocked
//! cells that touch at a corner.

pub mod check;
pub mod mesh;

use std::sync::Arc;
use std::time::Instant;

use mrrt_core::planners::Status;
use mrrt_core::reference::grid_shortest_path;
use mrrt_core::world::{CellWorld, OccupancyGrid};
use mrrt_core::{Aabb, Point, Real};

pub use check::penetration;
pub use mesh::{grid_mesh, Frame, GridMesh};

/// The polyanya release pinned in this crate's `Cargo.toml`.
pub const POLYANYA_VERSION: &str = "0.16.1";
/// Depth (metres) past which a point counts as inside a blocked cell.
pub const DEPTH_TOLERANCE: Real = 1e-9;
/// Our robot's radius, in cells, unless told otherwise: ten times the least growth a
/// `CellWorld` gives its cells (a billionth of a cell). At that least growth itself (radius 0
/// asked) the exact search's check of its tangents, which shrinks the cells by a hair, is held
/// at the same growth, and tangents that touch their own corner count as blocked: its paths
/// come out too long, or not at all.
pub const RADIUS_CELLS: Real = 1e-8;
/// Wall-clock limit of one search of ours, seconds.
pub const TIME_LIMIT: Real = 60.0;
/// Least distance between a query's ends, as a fraction of the free space's bounding-box
/// diagonal.
pub const MIN_SPREAD: Real = 0.4;

/// Knuth's MMIX linear congruential generator: a fixed stream of query picks for a seed.
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) % n as u64) as usize
    }
}

/// The 4-connected regions of free cells (a point passes between free cells through a shared
/// side only): a label per cell, `u32::MAX` on blocked cells.
fn free_regions(g: &OccupancyGrid) -> Vec<u32> {
    let (w, h) = (g.width(), g.height());
    let mut label = vec![u32::MAX; w * h];
    let mut next = 0;
    let mut stack = Vec::new();
    for seed in 0..w * h {
        if label[seed] != u32::MAX || g.is_blocked(seed % w, seed / w) {
            continue;
        }
        label[seed] = next;
        stack.push(seed);
        while let Some(k) = stack.pop() {
            let (c, r) = (k % w, k / w);
            let around = [
                (c > 0).then(|| k - 1),
                (c + 1 < w).then(|| k + 1),
                (r > 0).then(|| k - w),
                (r + 1 < h).then(|| k + w),
            ];
            for n in around.into_iter().flatten() {
                if label[n] == u32::MAX && !g.is_blocked(n % w, n / w) {
                    label[n] = next;
                    stack.push(n);
                }
            }
        }
        next += 1;
    }
    label
}

/// Up to `n` queries between centres of free cells in one free region, at least
/// [`MIN_SPREAD`] of the free cells' bounding-box diagonal apart, drawn from `seed` (as
/// `(column, row)` pairs, rows from the bottom). Gives up after `1000 n` draws.
pub fn far_pairs(g: &OccupancyGrid, n: usize, seed: u64) -> Vec<[(usize, usize); 2]> {
    let w = g.width();
    let label = free_regions(g);
    let free: Vec<usize> = (0..label.len()).filter(|&k| label[k] != u32::MAX).collect();
    let Some(bounds) = Aabb::from_points(
        &free
            .iter()
            .flat_map(|&k| {
                let b = g.cell_box(k % w, k / w);
                [b.min, b.max]
            })
            .collect::<Vec<_>>(),
    ) else {
        return Vec::new();
    };
    let spread = MIN_SPREAD * bounds.diagonal();
    let centre = |k: usize| {
        let b = g.cell_box(k % w, k / w);
        (b.min + b.max) * 0.5
    };
    let mut rng = Lcg(seed);
    let mut out = Vec::new();
    for _ in 0..1000 * n {
        if out.len() == n {
            break;
        }
        let (a, b) = (free[rng.below(free.len())], free[rng.below(free.len())]);
        if label[a] == label[b] && centre(a).dist(centre(b)) >= spread {
            out.push([(a % w, a / w), (b % w, b / w)]);
        }
    }
    out
}

/// One query, both planners.
#[derive(Clone, Debug)]
pub struct QueryRecord {
    /// Start and goal, metres.
    pub ends: [Point; 2],
    /// Our status.
    pub ours_status: Status,
    /// Our wall-clock time, milliseconds.
    pub ours_ms: Real,
    /// Our exact length (lines and arcs), metres.
    pub ours_length: Real,
    /// Our polyline (start, tangent points, goal), metres.
    pub ours_path: Vec<Point>,
    /// Deepest point of our polyline in a blocked cell, metres.
    pub ours_depth: Real,
    /// Polyanya's wall-clock time, milliseconds.
    pub theirs_ms: Real,
    /// Polyanya's path (start first), metres; `None` when it found none.
    pub theirs_path: Option<Vec<Point>>,
    /// Length of polyanya's path summed in `f64`, metres (infinite without a path).
    pub theirs_length: Real,
    /// The length polyanya reports (`f32`, in the mesh's units), in metres.
    pub theirs_reported: Real,
    /// Deepest point of polyanya's path in a blocked cell, metres.
    pub theirs_depth: Real,
}

impl QueryRecord {
    /// Polyanya's length over ours.
    pub fn ratio(&self) -> Real {
        self.theirs_length / self.ours_length
    }
    /// Whether both found a path.
    pub fn both(&self) -> bool {
        self.ours_status == Status::Exact && self.theirs_path.is_some()
    }
}

/// One map: the mesh and every query.
#[derive(Clone, Debug)]
pub struct MapRecord {
    /// The map's file name.
    pub name: String,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Metres a cell.
    pub resolution: Real,
    /// Building polyanya's mesh (runs, vertices, `Mesh::new` with its baking), milliseconds.
    pub mesh_ms: Real,
    /// Polygons of the mesh.
    pub polygons: usize,
    /// Vertices of the mesh.
    pub vertices: usize,
    /// Building our `CellWorld` (the rim of the blocked cells), milliseconds.
    pub world_ms: Real,
    /// The queries.
    pub queries: Vec<QueryRecord>,
}

fn ms(t: Instant) -> Real {
    t.elapsed().as_secs_f64() * 1e3
}

/// What [`run_map`] runs.
#[derive(Clone, Copy, Debug)]
pub struct AnchorConfig {
    /// Queries a map.
    pub queries: usize,
    /// Seed of the query draws.
    pub seed: u64,
    /// Our robot's radius, in cells.
    pub radius_cells: Real,
    /// The coordinates of polyanya's mesh.
    pub frame: Frame,
}

impl Default for AnchorConfig {
    fn default() -> Self {
        AnchorConfig {
            queries: 10,
            seed: 2024,
            radius_cells: RADIUS_CELLS,
            frame: Frame::Cells,
        }
    }
}

/// Builds both planners' worlds of `grid` and runs the queries of `cfg` on both.
pub fn run_map(
    name: &str,
    grid: OccupancyGrid,
    cfg: &AnchorConfig,
) -> Result<MapRecord, polyanya::MeshError> {
    let grid = Arc::new(grid);
    let res = grid.resolution();
    let t = Instant::now();
    let built = grid_mesh(&grid, cfg.frame)?;
    let mesh_ms = ms(t);
    let t = Instant::now();
    let radius = cfg.radius_cells * res;
    let world = CellWorld::new(grid.clone(), radius, grid.extent().inflate(-radius));
    let world_ms = ms(t);

    let centre = |c: usize, r: usize| {
        let b = grid.cell_box(c, r);
        (b.min + b.max) * 0.5
    };
    let queries = far_pairs(&grid, cfg.queries, cfg.seed)
        .into_iter()
        .map(|[(c0, r0), (c1, r1)]| {
            let (start, goal) = (centre(c0, r0), centre(c1, r1));
            let (a, b) = (
                cfg.frame.to_mesh(&grid, start),
                cfg.frame.to_mesh(&grid, goal),
            );

            let t = Instant::now();
            let ours = grid_shortest_path(&world, start, goal, TIME_LIMIT);
            let ours_ms = ms(t);

            let t = Instant::now();
            let theirs = built.mesh.path(a, b);
            let theirs_ms = ms(t);

            let theirs_reported = theirs.as_ref().map_or(Real::INFINITY, |p| {
                p.length as Real * cfg.frame.scale(&grid)
            });
            let theirs_path = theirs.map(|p| {
                let mut pts = vec![start];
                pts.extend(p.path.iter().map(|&v| cfg.frame.to_metres(&grid, v)));
                pts
            });
            let theirs_length = theirs_path
                .as_deref()
                .map_or(Real::INFINITY, mrrt_core::path::polyline_length);
            QueryRecord {
                ends: [start, goal],
                ours_status: ours.status,
                ours_ms,
                ours_length: ours.length,
                ours_depth: penetration(&grid, &ours.polyline),
                ours_path: ours.polyline,
                theirs_ms,
                theirs_depth: theirs_path
                    .as_deref()
                    .map_or(0.0, |p| penetration(&grid, p)),
                theirs_path,
                theirs_length,
                theirs_reported,
            }
        })
        .collect();
    Ok(MapRecord {
        name: name.to_string(),
        width: grid.width(),
        height: grid.height(),
        resolution: res,
        mesh_ms,
        polygons: built.polygons,
        vertices: built.vertices,
        world_ms,
        queries,
    })
}

/// The median of `v` (NaN when empty).
pub fn median(mut v: Vec<Real>) -> Real {
    if v.is_empty() {
        return Real::NAN;
    }
    v.sort_by(Real::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// One row of the summary, over the queries `qs` (with the mesh times `mesh_ms`).
fn summary_row(name: &str, qs: &[&QueryRecord], mesh_ms: &[Real]) -> String {
    let both: Vec<&&QueryRecord> = qs.iter().filter(|q| q.both()).collect();
    let free = |d: Real| d <= DEPTH_TOLERANCE;
    format!(
        "| {} | {} | {:.3} | {:.3} | {:.3} | {:.2e} | {:.12} | {} / {} | {} / {} |",
        name,
        qs.len(),
        median(qs.iter().map(|q| q.ours_ms).collect()),
        median(qs.iter().map(|q| q.theirs_ms).collect()),
        median(mesh_ms.to_vec()),
        median(both.iter().map(|q| (q.ratio() - 1.0).abs()).collect()),
        both.iter().map(|q| q.ratio()).fold(Real::NAN, Real::max),
        qs.iter()
            .filter(|q| q.theirs_path.is_some() && free(q.theirs_depth))
            .count(),
        qs.iter().filter(|q| q.theirs_path.is_some()).count(),
        qs.iter()
            .filter(|q| q.ours_status == Status::Exact && free(q.ours_depth))
            .count(),
        qs.iter().filter(|q| q.ours_status == Status::Exact).count(),
    )
}

/// The summary as a markdown table: a row a map and one over all queries (its mesh time the
/// median over maps).
pub fn summary_table(maps: &[MapRecord]) -> String {
    let mut out = String::from(
        "| map | queries | visibility median ms | polyanya median ms | polyanya mesh ms \
         | median \\|length ratio - 1\\| | max length ratio | polyanya paths checked free / total \
         | visibility paths checked free / total |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for m in maps {
        let qs: Vec<&QueryRecord> = m.queries.iter().collect();
        out += &summary_row(&m.name, &qs, &[m.mesh_ms]);
        out.push('\n');
    }
    let all: Vec<&QueryRecord> = maps.iter().flat_map(|m| &m.queries).collect();
    let mesh: Vec<Real> = maps.iter().map(|m| m.mesh_ms).collect();
    out += &summary_row("**all**", &all, &mesh);
    out.push('\n');
    out
}

/// How far (metres) polyanya's length may honestly differ from ours on a path of `vertices`
/// points: a hundredth of a cell a vertex and one more. Polyanya searches in `f32` and may
/// cut a corner by a few thousandths of a cell.
pub fn length_tolerance(resolution: Real, vertices: usize) -> Real {
    1e-2 * resolution * (vertices as Real + 1.0)
}
