//! A polyanya navigation mesh of an occupancy grid's free space: one rectangle per maximal
//! horizontal run of free cells.
//!
//! Rectangles are convex, and a run meets the runs of the rows above and below along shared
//! pieces of its top and bottom sides. Polyanya finds the polygon across an edge as the one
//! that both of the edge's ends list, so every end of a run in the row above or below that
//! falls inside a rectangle's side is a vertex of that side too (collinear vertices split the
//! side into the pieces each neighbour shares).
//!
//! Coordinates are in cells counted from the grid's origin ([`Frame::Cells`]: integers, exact
//! in `f32` whatever the map's origin and resolution), or in metres ([`Frame::Metres`]: as a
//! user with a map in metres would build it, rounded to `f32`).

use glam::Vec2;
use mrrt_core::world::OccupancyGrid;
use mrrt_core::{Point, Real};
use polyanya::{Mesh, MeshError, Polygon, Vertex};

/// Polygon index of a cell outside the mesh (polyanya's own marker).
const OUTSIDE: u32 = u32::MAX;

/// The coordinates of the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Frame {
    /// Cells from the grid's origin.
    #[default]
    Cells,
    /// The map's own metres.
    Metres,
}

impl Frame {
    /// Metres a unit of the mesh, and where its zero is (metres).
    fn unit(self, g: &OccupancyGrid) -> (Real, Point) {
        match self {
            Frame::Cells => (g.resolution(), g.origin()),
            Frame::Metres => (1.0, Point::new(0.0, 0.0)),
        }
    }
    /// Point `p` (metres) in the mesh's coordinates.
    pub fn to_mesh(self, g: &OccupancyGrid, p: Point) -> Vec2 {
        let (s, o) = self.unit(g);
        Vec2::new(((p.x - o.x) / s) as f32, ((p.y - o.y) / s) as f32)
    }
    /// Point `v` of the mesh in metres.
    pub fn to_metres(self, g: &OccupancyGrid, v: Vec2) -> Point {
        let (s, o) = self.unit(g);
        Point::new(o.x + v.x as Real * s, o.y + v.y as Real * s)
    }
    /// Lattice point `(i, j)`, the lower-left corner of cell `(i, j)`, in the mesh's
    /// coordinates.
    fn lattice(self, g: &OccupancyGrid, i: usize, j: usize) -> Vec2 {
        match self {
            Frame::Cells => Vec2::new(i as f32, j as f32),
            Frame::Metres => {
                let p = g.origin() + Point::new(i as Real, j as Real) * g.resolution();
                self.to_mesh(g, p)
            }
        }
    }
    /// Metres a unit of the mesh's coordinates.
    pub fn scale(self, g: &OccupancyGrid) -> Real {
        self.unit(g).0
    }
}

/// A maximal run of free cells in one row: columns `c0..c1` of row `row`.
#[derive(Clone, Copy, Debug)]
struct Run {
    row: usize,
    c0: usize,
    c1: usize,
}

/// The mesh and what it is made of.
pub struct GridMesh {
    /// The polyanya mesh, in cell coordinates.
    pub mesh: Mesh,
    /// Number of polygons (rectangles).
    pub polygons: usize,
    /// Number of vertices.
    pub vertices: usize,
}

/// The runs of each row, left to right.
fn runs_by_row(g: &OccupancyGrid) -> Vec<Vec<Run>> {
    (0..g.height())
        .map(|row| {
            let mut runs = Vec::new();
            let mut c = 0;
            while c < g.width() {
                if g.is_blocked(c, row) {
                    c += 1;
                    continue;
                }
                let c0 = c;
                while c < g.width() && !g.is_blocked(c, row) {
                    c += 1;
                }
                runs.push(Run { row, c0, c1: c });
            }
            runs
        })
        .collect()
}

/// The ends of `runs` strictly between columns `lo` and `hi`, ascending.
fn ends_between(runs: &[Run], lo: usize, hi: usize) -> Vec<usize> {
    let first = runs.partition_point(|r| r.c1 <= lo);
    let mut out = Vec::new();
    for r in &runs[first..] {
        if r.c0 >= hi {
            break;
        }
        out.extend([r.c0, r.c1].into_iter().filter(|&x| lo < x && x < hi));
    }
    out
}

/// Builds the rectangle mesh of `g`'s free cells in coordinates `frame` (a point moves between
/// two free cells that share a side; cells that touch only at a corner are not joined). Cost:
/// O(width × height).
pub fn grid_mesh(g: &OccupancyGrid, frame: Frame) -> Result<GridMesh, MeshError> {
    let (w, h) = (g.width(), g.height());
    let rows = runs_by_row(g);
    let runs: Vec<Run> = rows.iter().flatten().copied().collect();

    // Polygon of every cell.
    let mut cell_poly = vec![OUTSIDE; w * h];
    for (k, r) in runs.iter().enumerate() {
        cell_poly[r.row * w + r.c0..r.row * w + r.c1].fill(k as u32);
    }
    let poly_at = |c: isize, r: isize| -> u32 {
        if c < 0 || r < 0 || c as usize >= w || r as usize >= h {
            OUTSIDE
        } else {
            cell_poly[r as usize * w + c as usize]
        }
    };

    // Vertices, created as the rectangles name them: lattice point (i, j) is corner (i, j).
    let mut vertex_of = vec![u32::MAX; (w + 1) * (h + 1)];
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut vertex = |i: usize, j: usize| -> u32 {
        let slot = &mut vertex_of[j * (w + 1) + i];
        if *slot == u32::MAX {
            *slot = vertices.len() as u32;
            let (ci, cj) = (i as isize, j as isize);
            // The four cells around the point, counter-clockwise from the north-east one.
            let mut around = vec![
                poly_at(ci, cj),
                poly_at(ci - 1, cj),
                poly_at(ci - 1, cj - 1),
                poly_at(ci, cj - 1),
            ];
            around.dedup();
            if around.len() > 1 && around.first() == around.last() {
                around.pop();
            }
            vertices.push(Vertex::new(frame.lattice(g, i, j), around));
        }
        *slot
    };

    let mut polygons = Vec::with_capacity(runs.len());
    for r in &runs {
        let below = if r.row > 0 { &rows[r.row - 1][..] } else { &[] };
        let above = rows.get(r.row + 1).map_or(&[][..], |v| &v[..]);
        let (y0, y1) = (r.row, r.row + 1);
        // Counter-clockwise: the bottom side left to right, then the top side right to left.
        let mut ring = vec![vertex(r.c0, y0)];
        for x in ends_between(below, r.c0, r.c1) {
            ring.push(vertex(x, y0));
        }
        ring.push(vertex(r.c1, y0));
        ring.push(vertex(r.c1, y1));
        for x in ends_between(above, r.c0, r.c1).into_iter().rev() {
            ring.push(vertex(x, y1));
        }
        ring.push(vertex(r.c0, y1));
        // A rectangle entered from its only neighbour is a dead end unless the goal is in it.
        let overlaps = |rs: &[Run]| rs.iter().filter(|o| o.c0 < r.c1 && r.c0 < o.c1).count();
        let one_way = overlaps(below) + overlaps(above) == 1;
        polygons.push(Polygon::new(ring, one_way));
    }

    let (np, nv) = (polygons.len(), vertices.len());
    let mesh = Mesh::new(vertices, polygons)?;
    Ok(GridMesh {
        mesh,
        polygons: np,
        vertices: nv,
    })
}
