//! Corner queries of the world a scenario builds: the disks' exact answers when it has no
//! grid and no polygons; with cells and no polygons, the same constructions over the disks and
//! the circles at the blocked region's corners, checked by the exact collision queries; with
//! polygons, answers built on those queries alone (corner cuts bisected over their region,
//! corners slid until their legs are tangent).

use super::cut::disk_cut_limit;
use super::relax::{relax_corner, DiskSource, Indexed};
use super::{CornerQueries, CornerScope};
use crate::geometry::{bisect, Disk, Point, QuadBezier, Real};
use crate::world::{in_triangle, CellWorld, CollisionChecker, MapWorld, RequiredOnly};
use std::ops::ControlFlow;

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

/// The corner `v` of the free legs `a`–`v`–`b` slid as far as the obstacles let it: toward the
/// side `a`–`b`, then along each leg's line toward the far end, each move bisected on
/// [`swept_free`] (monotone: the triangle `a v' b` shrinks as `v'` moves); `None` when that is
/// no shorter.
fn slide_corner(world: &MapWorld, a: Point, v: Point, b: Point) -> Option<Point> {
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
            swept_free(world, a, from, b, w)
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

/// The circles a tangent in a world of grown cells and disks can touch: the disks, and the
/// circles of the cells' radius about the corners of the blocked region (each grown cell is
/// the hull of its corners' circles: see [`CellWorld::visit_corners_near_convex`]).
struct CellCorners<'a> {
    world: &'a MapWorld,
    cells: &'a CellWorld,
}

impl DiskSource for CellCorners<'_> {
    fn each(&self, poly: &[Point], mut f: impl FnMut(&Disk) -> ControlFlow<()>) {
        let disks = self.world.disks();
        let mut stopped = false;
        Indexed {
            disks: disks.disks(),
            grid: disks.grid(),
        }
        .each(poly, |d| {
            let flow = f(d);
            stopped = flow.is_break();
            flow
        });
        if stopped {
            return;
        }
        let r = self.cells.radius();
        let _ = self
            .cells
            .visit_corners_near_convex(poly, r, |p| f(&Disk::new(p, r)));
    }
}

impl CornerQueries for MapWorld {
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        if self.has_map() {
            RequiredOnly(self).chamfer_limit(v, a, b)
        } else {
            self.disks().chamfer_limit(v, a, b)
        }
    }
    /// Without cells or polygons, the disks' exact answer. With them, the disks' limit (with
    /// cells and no polygons, that of the disks and the cells' corner circles), then
    /// within it the largest cut whose region they leave free
    /// ([`MapWorld::map_corner_region_free`], bisected: freedom is monotone in the cut), inside
    /// the bounds.
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        if !self.has_map() {
            return self.disks().corner_cut_limit(apex, u_in, u_out, max_cut);
        }
        let bounds = self.bounds();
        let limit = match (self.cells(), self.polygons()) {
            // The first contact with a disk or a corner's circle: exact unless a flat side of
            // a grown cell is met first, which the check below finds.
            (Some(cells), None) => disk_cut_limit(
                &bounds,
                &CellCorners { world: self, cells },
                apex,
                u_in,
                u_out,
                max_cut,
            ),
            _ => self.disks().corner_cut_limit(apex, u_in, u_out, max_cut),
        };
        if limit.is_nan() || limit <= 0.0 || u_in.cross(u_out) == 0.0 {
            return 0.0;
        }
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
    /// Without cells or polygons, the disks' exact answer; with cells and no polygons, the same
    /// construction over the disks and the cells' corner circles, its legs checked. With
    /// polygons (or when rounding makes a leg touch), `slide_corner`.
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        if !self.has_map() {
            return self.disks().relax_corner(a, v, b);
        }
        if let (Some(cells), None) = (self.cells(), self.polygons()) {
            // Exact, as among disks: the grown cells are hulls of their corners' circles, so
            // the extreme tangents over those circles are the extreme tangents over the cells.
            let x = relax_corner(&CellCorners { world: self, cells }, a, v, b)?;
            if self.segment_free(a, x) && self.segment_free(x, b) {
                return Some(x);
            }
            // Rounding at a tangency: the slide.
        }
        slide_corner(self, a, v, b)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk, Segment};
    use crate::sampling::Rng;
    use crate::world::{DiskWorld, OccupancyGrid};
    use std::sync::Arc;

    /// Distance from the segment to the closed box: 0 when the segment meets the box (clipped
    /// by `geometry::clip_segment`, which the cell world does not use), else the least of its
    /// ends' distances to the box and the box's corners' distances to the segment.
    fn segment_box_distance(a: Point, b: Point, bx: &Aabb) -> Real {
        if crate::geometry::clip_segment(a, b, bx).is_some() {
            return 0.0;
        }
        let to_box = |p: Point| {
            let c = Point::new(p.x.clamp(bx.min.x, bx.max.x), p.y.clamp(bx.min.y, bx.max.y));
            p.dist(c)
        };
        let s = Segment::new(a, b);
        let corners = [
            bx.min,
            bx.max,
            Point::new(bx.min.x, bx.max.y),
            Point::new(bx.max.x, bx.min.y),
        ];
        corners
            .iter()
            .map(|&c| s.dist_to_point(c))
            .fold(to_box(a).min(to_box(b)), Real::min)
    }

    /// The segment's clearance over every blocked cell (less the radius) and every disk.
    fn clearance(g: &OccupancyGrid, rho: Real, disks: &[Disk], a: Point, b: Point) -> Real {
        let mut best = Real::INFINITY;
        for r in 0..g.height() {
            for c in 0..g.width() {
                if g.is_blocked(c, r) {
                    best = best.min(segment_box_distance(a, b, &g.cell_box(c, r)) - rho);
                }
            }
        }
        let s = Segment::new(a, b);
        for d in disks {
            best = best.min(s.dist_to_point(d.center) - d.radius);
        }
        best
    }

    #[test]
    fn a_grid_corner_relaxes_to_tangency_no_worse_than_sliding() {
        let mut rng = Rng::new(29);
        let (mut tried, mut relaxed, mut tangent) = (0, 0, 0);
        let (mut slid, mut as_short, mut missed) = (0, 0, 0);
        for _ in 0..1200 {
            let res = rng.range(0.05, 1.0);
            let (w, h) = (
                4 + rng.range(0.0, 20.0) as usize,
                4 + rng.range(0.0, 20.0) as usize,
            );
            let mut g = OccupancyGrid::new(w, h, res, Point::new(rng.range(-3.0, 3.0), 0.0));
            let fill = rng.range(0.02, 0.3);
            for r in 0..h {
                for c in 0..w {
                    if rng.unit() < fill {
                        g.set(c, r, true);
                    }
                }
            }
            let rho = rng.range(0.0, 0.5) * res;
            let ext = g.extent();
            let disks: Vec<Disk> = (0..rng.range(0.0, 3.0) as usize)
                .map(|_| Disk::new(rng.point_in(ext), rng.range(0.1, 1.0) * res))
                .collect();
            let cells = CellWorld::new(Arc::new(g.clone()), rho, ext);
            let rho = cells.radius();
            let world = MapWorld::new(DiskWorld::new(ext, disks.clone(), 0.0), Some(cells));
            let clear = |p: Point, q: Point| clearance(&g, rho, &disks, p, q);
            for _ in 0..100 {
                // Legs of up to eight cells, so that most are free.
                let v = rng.point_in(ext);
                let near = Aabb::new(
                    Point::new(
                        (v.x - 8.0 * res).max(ext.min.x),
                        (v.y - 8.0 * res).max(ext.min.y),
                    ),
                    Point::new(
                        (v.x + 8.0 * res).min(ext.max.x),
                        (v.y + 8.0 * res).min(ext.max.y),
                    ),
                );
                let (a, b) = (rng.point_in(near), rng.point_in(near));
                if clear(a, v) <= 1e-9 || clear(v, b) <= 1e-9 {
                    continue;
                }
                tried += 1;
                let old = a.dist(v) + v.dist(b);
                let scale = 1e-7 * old;
                let slide = slide_corner(&world, a, v, b);
                let exact = world.relax_corner(a, v, b);
                if let Some(x) = exact {
                    relaxed += 1;
                    let len = a.dist(x) + x.dist(b);
                    assert!(len < old, "{a:?} {v:?} {b:?} -> {x:?}");
                    let (ca, cb) = (clear(a, x), clear(x, b));
                    assert!(ca >= -1e-9 && cb >= -1e-9, "a leg enters: {ca} {cb}");
                    // No obstacle between the old corner and the new one: none meets a leg,
                    // so one there would have its cell's centre (or its centre) inside.
                    let between =
                        |p: Point| in_triangle(p, &[a, v, x]) || in_triangle(p, &[v, b, x]);
                    for r in 0..g.height() {
                        for c in 0..g.width() {
                            let bx = g.cell_box(c, r);
                            assert!(!(g.is_blocked(c, r) && between(bx.min.lerp(bx.max, 0.5))));
                        }
                    }
                    assert!(!disks.iter().any(|d| between(d.center)));
                    tangent += usize::from(ca.max(cb) <= 1e-6 * (1.0 + old));
                }
                // A slide onto an end deletes the corner, as `None` asks of the caller when
                // nothing blocks `a`–`b`.
                let deletes = |y: Point| y.dist(a).min(y.dist(b)) <= scale;
                if let Some(y) = slide.filter(|&y| !deletes(y) && clear(a, b) <= 0.0) {
                    slid += 1;
                    let gain = old - (a.dist(y) + y.dist(b));
                    let exact_gain = exact.map_or(0.0, |x| old - (a.dist(x) + x.dist(b)));
                    as_short += usize::from(exact_gain >= gain - scale);
                    missed += usize::from(exact.is_none() && gain > 1e-6 * old);
                }
            }
        }
        assert!(
            tried > 10_000 && relaxed > 2000,
            "{tried} tried, {relaxed} relaxed"
        );
        // Both legs end touching what they go round (rounding aside, where the slide answers).
        assert!(
            tangent * 100 >= relaxed * 99,
            "{tangent} of {relaxed} tangent"
        );
        assert!(
            as_short * 100 >= slid * 99,
            "{as_short} of {slid} as short as sliding"
        );
        assert!(missed * 200 <= slid, "{missed} of {slid} missed");
    }
}
