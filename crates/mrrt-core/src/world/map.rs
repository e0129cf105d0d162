//! The world a scenario builds: its disks (obstacles and sensor nodes) and, when it names an
//! occupancy grid, the grid's cells, each grown by the robot radius. A point, segment or curve
//! is free when it is free of both.

use super::cells::CellWorld;
use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::disks::DiskWorld;
use super::layer::RequiredOnly;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};
use crate::postprocess::{CornerQueries, CornerScope};

/// Disks, and the grown cells of an occupancy grid when there is one. Without cells every
/// query is the disk world's own (its exact corner queries included); with cells the corner
/// queries are the generic, sound defaults built on the collision queries of both.
pub struct MapWorld {
    disks: DiskWorld,
    cells: Option<CellWorld>,
}

impl MapWorld {
    /// The disk world and, optionally, grown cells (confined to the same bounds).
    pub fn new(disks: DiskWorld, cells: Option<CellWorld>) -> Self {
        MapWorld { disks, cells }
    }
    /// The disks.
    pub fn disks(&self) -> &DiskWorld {
        &self.disks
    }
    /// The grown cells, when the world has a grid.
    pub fn cells(&self) -> Option<&CellWorld> {
        self.cells.as_ref()
    }
    /// Build the clusters of overlapping disks now (M-RRT asks for them on its first plan).
    pub fn prepare_clusters(&self) {
        self.disks.prepare_clusters();
        if let Some(c) = &self.cells {
            c.prepare_components();
        }
    }
    /// The same world with every disk and cell grown by `margin` more (the bounds unchanged).
    pub fn grown(&self, margin: Real) -> MapWorld {
        let disks = self
            .disks
            .disks()
            .iter()
            .map(|d| crate::geometry::Disk::new(d.center, d.radius + margin))
            .collect();
        MapWorld {
            disks: DiskWorld::new(self.disks.bounds(), disks, self.disks.obstacle_area()),
            cells: self.cells.as_ref().map(|c| c.grown(margin)),
        }
    }
}

impl MapWorld {
    /// Whether moving the corner `v` of the free legs `a`–`v`–`b` to `w` (inside the triangle
    /// `a v b`) sweeps only free space: the new legs are free and no obstacle lies inside the
    /// region between the two corners (a grown cell or disk there that meets neither leg lies
    /// wholly inside, its centre too).
    fn swept_free(&self, a: Point, v: Point, b: Point, w: Point) -> bool {
        if !(self.segment_free(a, w) && self.segment_free(w, b)) {
            return false;
        }
        let tris = [[a, v, w], [v, b, w]];
        let inside = |p: Point| tris.iter().any(|t| in_triangle(p, t));
        let cells_clear = self.cells.as_ref().is_none_or(|c| {
            tris.iter().all(|t| c.no_cell_centre_in(t))
        });
        cells_clear && !self.disks.disks().iter().any(|d| inside(d.center))
    }
}

/// Whether `p` is in the closed triangle `t` (either orientation).
pub(crate) fn in_triangle(p: Point, t: &[Point; 3]) -> bool {
    let side = |a: Point, b: Point| (b - a).cross(p - a);
    let (s0, s1, s2) = (side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0]));
    (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0)
}

impl CollisionChecker for MapWorld {
    #[inline]
    fn bounds(&self) -> Aabb {
        self.disks.bounds()
    }
    #[inline]
    fn point_free(&self, p: Point) -> bool {
        self.disks.point_free(p) && self.cells.as_ref().is_none_or(|c| !c.point_hits(p))
    }
    #[inline]
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.disks.segment_free(a, b) && self.cells.as_ref().is_none_or(|c| !c.segment_hits(a, b))
    }
    #[inline]
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.disks.bezier_free(q) && self.cells.as_ref().is_none_or(|c| !c.curve_hits(q))
    }
    #[inline]
    fn arc_free(&self, arc: &CircleArc) -> bool {
        match &self.cells {
            None => self.disks.arc_free(arc),
            Some(c) => self.disks.arc_free(arc) && c.arc_free(arc),
        }
    }
    #[inline]
    fn clearance(&self, p: Point) -> Real {
        let d = self.disks.clearance(p);
        match &self.cells {
            None => d,
            Some(c) => d.min(c.clearance(p)),
        }
    }
}

impl CoverageQueries for MapWorld {
    fn obstacle_area(&self) -> Real {
        self.disks.obstacle_area() + self.cells.as_ref().map_or(0.0, |c| c.obstacle_area())
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let mut out = self.disks.crossing_extents(a, b, merge_touching);
        if let Some(c) = &self.cells {
            out.extend(c.crossing_extents(a, b, merge_touching));
        }
        out
    }
}

impl CornerQueries for MapWorld {
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        match &self.cells {
            None => self.disks.chamfer_limit(v, a, b),
            Some(_) => RequiredOnly(self).chamfer_limit(v, a, b),
        }
    }
    /// Without cells, the disks' exact answer. With cells, the disks' limit, then within it
    /// the largest cut whose region the cells leave free ([`CellWorld::corner_region_free`],
    /// bisected: freedom is monotone in the cut), inside the bounds.
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        let Some(cells) = &self.cells else {
            return self.disks.corner_cut_limit(apex, u_in, u_out, max_cut);
        };
        let limit = self.disks.corner_cut_limit(apex, u_in, u_out, max_cut);
        if limit.is_nan() || limit <= 0.0 || u_in.cross(u_out) == 0.0 {
            return 0.0;
        }
        let bounds = self.bounds();
        let free = |d: Real| {
            let q = QuadBezier::new(apex + u_in * d, apex, apex + u_out * d);
            d <= 0.0
                || (bounds.contains(q.p0)
                    && bounds.contains(q.p2)
                    && bounds.contains(apex)
                    && cells.corner_region_free(&q))
        };
        if free(limit) {
            return limit;
        }
        crate::geometry::bisect(limit, 50, free)
    }
    /// Without cells, the disks' exact answer. With cells, the corner slides as far as the
    /// obstacles let it: toward the side `a`–`b`, then along each leg's line toward the far
    /// end, each move bisected on the freedom of the region it sweeps (monotone: the triangle
    /// `a v' b` shrinks as `v'` moves), so the legs end tangent to what they go around.
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        if self.cells.is_none() {
            return self.disks.relax_corner(a, v, b);
        }
        let (la, lb) = (a.dist(v), v.dist(b));
        if la + lb <= 0.0 || (v - a).cross(b - v) == 0.0 {
            return None;
        }
        let m = a.lerp(b, la / (la + lb));
        let mut cur = v;
        for target in [m, a, b] {
            let from = cur;
            let reach = |s: Real| {
                let w = from.lerp(target, s);
                self.swept_free(a, from, b, w)
            };
            let s = if reach(1.0) {
                1.0
            } else {
                crate::geometry::bisect(1.0, 40, reach)
            };
            if s > 0.0 {
                cur = from.lerp(target, s);
            }
        }
        let shorter = a.dist(cur) + cur.dist(b) < la + lb - 1e-12 * (la + lb);
        (shorter && cur != a && cur != b).then_some(cur)
    }
    fn relaxes_corners(&self) -> bool {
        match &self.cells {
            None => self.disks.relaxes_corners(),
            Some(_) => true,
        }
    }
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        match &self.cells {
            None => self.disks.flip_chain(a, vs, b),
            Some(_) => None,
        }
    }
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        match &self.cells {
            None => self.disks.corner_scope(pts),
            Some(_) => None,
        }
    }
}
