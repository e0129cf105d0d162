//! Corner queries of the world a scenario builds: the disks' exact answers when it has no
//! grid and no polygons; with either, answers built on the exact collision queries of all
//! (corner cuts bisected over their region, corners slid until their legs are tangent).

use super::{CornerQueries, CornerScope};
use crate::geometry::{bisect, Point, QuadBezier, Real};
use crate::world::{in_triangle, CollisionChecker, MapWorld, RequiredOnly};

/// Bisection steps of a corner's slide (a 2⁻ⁿ fraction of the move is left: 15 µm of a
/// 1 m move).
const RELAX_STEPS: u32 = 16;
/// Bisection steps of a corner cut's depth.
const CUT_STEPS: u32 = 20;

/// Whether moving the corner `v` of the free legs `a`–`v`–`b` to `w` (inside the triangle
/// `a v b`) sweeps only free space: the new legs are free and no obstacle lies inside the
/// region between the two corners (a grown cell, polygon or disk there that meets neither leg
/// lies wholly inside, its centre or vertices too).
fn swept_free(world: &MapWorld, a: Point, v: Point, b: Point, w: Point) -> bool {
    if !(world.segment_free(a, w) && world.segment_free(w, b)) {
        return false;
    }
    let tris = [[a, v, w], [v, b, w]];
    let inside = |p: Point| tris.iter().any(|t| in_triangle(p, t));
    let map_clear = tris.iter().all(|t| world.map_clear_inside(t));
    map_clear && !world.disks().disks().iter().any(|d| inside(d.center))
}

impl CornerQueries for MapWorld {
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        if self.has_map() {
            RequiredOnly(self).chamfer_limit(v, a, b)
        } else {
            self.disks().chamfer_limit(v, a, b)
        }
    }
    /// Without cells or polygons, the disks' exact answer. With them, the disks' limit, then
    /// within it the largest cut whose region they leave free
    /// ([`MapWorld::map_corner_region_free`], bisected: freedom is monotone in the cut), inside
    /// the bounds.
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        if !self.has_map() {
            return self.disks().corner_cut_limit(apex, u_in, u_out, max_cut);
        }
        let limit = self.disks().corner_cut_limit(apex, u_in, u_out, max_cut);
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
                    && self.map_corner_region_free(&q))
        };
        if free(limit) {
            return limit;
        }
        bisect(limit, CUT_STEPS, free)
    }
    /// Without cells or polygons, the disks' exact answer. With them, the corner slides as far as the
    /// obstacles let it: toward the side `a`–`b`, then along each leg's line toward the far
    /// end, each move bisected on the freedom of the region it sweeps (monotone: the triangle
    /// `a v' b` shrinks as `v'` moves), so the legs end tangent to what they go around.
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        if !self.has_map() {
            return self.disks().relax_corner(a, v, b);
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
                swept_free(self, a, from, b, w)
            };
            let s = if reach(1.0) {
                1.0
            } else {
                bisect(1.0, RELAX_STEPS, reach)
            };
            if s > 0.0 {
                cur = from.lerp(target, s);
            }
        }
        let shorter = a.dist(cur) + cur.dist(b) < la + lb - 1e-12 * (la + lb);
        (shorter && cur != a && cur != b).then_some(cur)
    }
    fn relaxes_corners(&self) -> bool {
        self.has_map() || self.disks().relaxes_corners()
    }
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        if self.has_map() {
            None
        } else {
            self.disks().flip_chain(a, vs, b)
        }
    }
    fn detours(&self, p: Point, q: Point) -> Option<[Option<Point>; 2]> {
        match self.cells() {
            None => self.disks().detours(p, q),
            Some(_) => None,
        }
    }
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        if self.has_map() {
            None
        } else {
            self.disks().corner_scope(pts)
        }
    }
}
