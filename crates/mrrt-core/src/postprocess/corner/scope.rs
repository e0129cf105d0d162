//! A local index for the many corner queries of one post-processing stage (tightening,
//! smoothing), which all fall inside the hull of the path they work on, and the layer that
//! routes those queries to it.

use super::cut::disk_cut_limit;
use super::relax::{flip_chain, relax_corner, DiskSource};
use super::{CornerAnswer, CornerLayer, CornerQueries, CornerQuery};
use crate::geometry::{convex_hull, Aabb, Disk, Point, QuadBezier, Real};
use crate::world::{curve_meets, Answer, CollisionChecker, Grid, Layer, Query, SegmentHit};
use std::cell::Cell;
use std::ops::ControlFlow;

/// The disks that can matter to corner queries inside one convex region, the hull of a path
/// being tightened (where relaxing keeps every corner): gathered from the grid once, then
/// scanned as a short list, which costs a fraction of a grid query over a wide triangle (its
/// many cells, most of them empty, and the repeats of disks listed in several). It answers
/// only queries inside the region (`None` otherwise: ask the world); each answer counts as
/// one query on the counter it carries, a [`Counting`](crate::world::Counting) wrapper's.
pub struct CornerScope<'c> {
    /// Counter-clockwise, no three points on a line: each vertex and the edge from it.
    hull: Vec<(Point, Point)>,
    bounds: Aabb,
    /// In increasing order of `keys`, their centres' positions along `axis`.
    disks: Vec<Disk>,
    axis: Point,
    keys: Vec<Real>,
    /// The largest radius.
    reach: Real,
    counter: Option<&'c Cell<u64>>,
}

/// A scope is built only over at most this many grid cells (about as many disks).
const MAX_SCOPE_CELLS: usize = 1024;

impl<'c> CornerScope<'c> {
    /// The scope of the hull of `pts` (`None` when the points are on one line, or when the
    /// hull spans more than [`MAX_SCOPE_CELLS`] cells of the grid).
    pub(super) fn new(
        world_disks: &[Disk],
        grid: &Grid,
        bounds: Aabb,
        pts: &[Point],
    ) -> Option<Self> {
        let hull = convex_hull(pts);
        if hull.len() < 3 {
            return None;
        }
        let bx = Aabb::from_points(&hull).expect("three points");
        let (x0, y0, x1, y1) = grid.cell_range(&bx);
        let cells = (x1 - x0 + 1) * (y1 - y0 + 1);
        if cells > MAX_SCOPE_CELLS {
            // A long path across a large world: its corners' queries are local and the grid
            // answers them well; gathering and sorting thousands of disks would cost more.
            return None;
        }
        // Each edge's inward unit normal and offset: a disk whose centre is more than its
        // radius outside one edge's line misses the hull. The rest (a superset near the
        // vertices, which is harmless: queries test exactly) is kept.
        let n = hull.len();
        let lines: Vec<(Point, Real)> = (0..n)
            .map(|k| {
                let (u, w) = (hull[k], hull[(k + 1) % n]);
                let e = w - u;
                let normal = Point::new(-e.y, e.x) / e.norm();
                (normal, normal.dot(u))
            })
            .collect();
        let meets = |d: &Disk| {
            lines
                .iter()
                .all(|&(nrm, off)| nrm.dot(d.center) - off >= -d.radius)
        };
        let mut disks: Vec<Disk> = if cells >= world_disks.len() {
            // A hull over more cells than there are disks: every disk once beats the cells.
            world_disks.iter().filter(|d| meets(d)).copied().collect()
        } else {
            let mut ids = Vec::new();
            let _ = grid.visit_polygon(&hull, |id| {
                if meets(&world_disks[id as usize]) {
                    ids.push(id);
                }
                ControlFlow::Continue(())
            });
            ids.sort_unstable();
            ids.dedup();
            ids.into_iter().map(|id| world_disks[id as usize]).collect()
        };
        // Sorted along the path's general direction (first point to last): a query then scans
        // only the disks whose span along it meets the query's.
        let axis = (pts[pts.len() - 1] - pts[0])
            .normalized()
            .unwrap_or(Point::new(1.0, 0.0));
        disks.sort_by(|p, q| axis.dot(p.center).total_cmp(&axis.dot(q.center)));
        let keys = disks.iter().map(|d| axis.dot(d.center)).collect();
        let reach = disks.iter().map(|d| d.radius).fold(0.0, Real::max);
        let hull = (0..n)
            .map(|k| (hull[k], hull[(k + 1) % n] - hull[k]))
            .collect();
        Some(Self {
            hull,
            bounds,
            disks,
            axis,
            keys,
            reach,
            counter: None,
        })
    }

    /// The disks whose span along the axis meets that of `pts` (a superset of those that
    /// meet the points' hull).
    #[inline]
    fn along(&self, pts: &[Point]) -> &[Disk] {
        let (lo, hi) = pts
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &p| {
                let s = self.axis.dot(p);
                (l.min(s), h.max(s))
            });
        let i = self.keys.partition_point(|&k| k < lo - self.reach);
        let j = self.keys.partition_point(|&k| k <= hi + self.reach);
        &self.disks[i..j.max(i)]
    }

    /// The same scope, counting its answers on `counter`.
    pub(crate) fn counted(self, counter: &'c Cell<u64>) -> Self {
        Self {
            counter: Some(counter),
            ..self
        }
    }

    fn bump(&self) {
        if let Some(c) = self.counter {
            c.set(c.get() + 1);
        }
    }

    /// Whether every point lies in the region (then so does any polygon on them).
    pub fn covers(&self, pts: &[Point]) -> bool {
        pts.iter()
            .all(|&p| self.hull.iter().all(|&(u, e)| e.cross(p - u) >= 0.0))
    }

    /// [`CollisionChecker::segment_free`](crate::world::CollisionChecker::segment_free), for a
    /// segment in the region.
    pub fn segment_free(&self, a: Point, b: Point) -> Option<bool> {
        if !self.covers(&[a, b]) {
            return None;
        }
        self.bump();
        if !(self.bounds.contains(a) && self.bounds.contains(b)) {
            return Some(false);
        }
        let hit = SegmentHit::new(a, b);
        let bx = Aabb::new(a, a).include(b);
        Some(
            !self
                .along(&[a, b])
                .iter()
                .any(|d| near_box(d, &bx) && hit.meets(d)),
        )
    }

    /// [`CollisionChecker::bezier_free`](crate::world::CollisionChecker::bezier_free), for a curve
    /// whose control points are in the region (the curve lies in their triangle).
    pub fn bezier_free(&self, q: &QuadBezier) -> Option<bool> {
        if !self.covers(&[q.p0, q.p1, q.p2]) {
            return None;
        }
        self.bump();
        let bx = q.aabb();
        if !(self.bounds.contains(bx.min) && self.bounds.contains(bx.max)) {
            return Some(false);
        }
        Some(
            !self
                .along(&[q.p0, q.p1, q.p2])
                .iter()
                .any(|d| curve_meets(q, &bx, d)),
        )
    }

    /// [`CollisionChecker::corner_cut_limit`](super::CornerQueries::corner_cut_limit), for
    /// a corner whose legs up to `max_cut` are in the region.
    pub fn corner_cut_limit(
        &self,
        apex: Point,
        u_in: Point,
        u_out: Point,
        max_cut: Real,
    ) -> Option<Real> {
        if !(max_cut.is_finite()
            && self.covers(&[apex, apex + u_in * max_cut, apex + u_out * max_cut]))
        {
            return None;
        }
        self.bump();
        Some(disk_cut_limit(
            &self.bounds,
            self,
            apex,
            u_in,
            u_out,
            max_cut,
        ))
    }

    /// [`CollisionChecker::relax_corner`](super::CornerQueries::relax_corner), for a corner
    /// in the region (its new legs lie in the old triangle, so in the region too).
    pub fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Option<Point>> {
        if !self.covers(&[a, v, b]) {
            return None;
        }
        self.bump();
        let Some(x) = relax_corner(self, a, v, b) else {
            return Some(None);
        };
        // The legs lie in the triangle; should rounding put one a hair outside the region,
        // the world answers instead.
        match (self.segment_free(a, x)?, self.segment_free(x, b)?) {
            (true, true) => Some(Some(x)),
            _ => Some(None),
        }
    }

    /// [`CollisionChecker::flip_chain`](super::CornerQueries::flip_chain), for a chain in the
    /// region; the new legs may leave it, so `legs_free` judges them.
    pub fn flip_chain(
        &self,
        a: Point,
        vs: &[Point],
        b: Point,
        legs_free: impl Fn(Point, Point) -> bool,
    ) -> Option<Option<Point>> {
        if !(self.covers(&[a, b]) && self.covers(vs)) {
            return None;
        }
        self.bump();
        Some(flip_chain(self, a, vs, b).filter(|&x| legs_free(a, x) && legs_free(x, b)))
    }
}

impl DiskSource for CornerScope<'_> {
    #[inline]
    fn each(&self, poly: &[Point], mut f: impl FnMut(&Disk) -> ControlFlow<()>) {
        let Some(bx) = Aabb::from_points(poly) else {
            return;
        };
        for d in self.along(poly) {
            if near_box(d, &bx) && f(d).is_break() {
                return;
            }
        }
    }
}

/// Whether the disk's bounding box meets `b`.
#[inline]
fn near_box(d: &Disk, b: &Aabb) -> bool {
    let (p, r) = (d.center, d.radius);
    p.x + r >= b.min.x && p.x - r <= b.max.x && p.y + r >= b.min.y && p.y - r <= b.max.y
}

/// `checker`, with the queries that lie inside the hull of a path answered from the checker's
/// [`CornerScope`] of that path (exactly as `checker` would answer them): segments, curves, cut
/// limits, relaxations and flips. A checker without scopes is used as it is.
pub struct Scoped<'a, C: ?Sized> {
    checker: &'a C,
    scope: Option<CornerScope<'a>>,
}

impl<'a, C: CornerQueries + ?Sized> Scoped<'a, C> {
    /// The scope of the hull of `path`.
    pub fn new(checker: &'a C, path: &[Point]) -> Self {
        Self {
            checker,
            scope: checker.corner_scope(path),
        }
    }

    /// Keep the scope while it covers `path`, else take the scope of `path`.
    pub fn refresh(&mut self, path: &[Point]) {
        if !self.scope.as_ref().is_some_and(|s| s.covers(path)) {
            self.scope = self.checker.corner_scope(path);
        }
    }
}

impl<C: ?Sized> Layer for Scoped<'_, C> {
    type Inner = C;
    #[inline]
    fn inner(&self) -> &C {
        self.checker
    }
    #[inline]
    fn hook(&self, q: Query<'_>) -> Option<Answer> {
        let scope = self.scope.as_ref()?;
        match q {
            Query::Segment(a, b) => scope.segment_free(a, b),
            Query::Bezier(q) => scope.bezier_free(q),
            _ => None,
        }
        .map(Answer::Free)
    }
}

impl<C: CornerQueries + ?Sized> CornerLayer for Scoped<'_, C> {
    #[inline]
    fn corner_hook(&self, q: CornerQuery<'_>) -> Option<CornerAnswer<'_>> {
        let scope = self.scope.as_ref()?;
        match q {
            CornerQuery::CornerCut {
                apex,
                u_in,
                u_out,
                max_cut,
            } => scope
                .corner_cut_limit(apex, u_in, u_out, max_cut)
                .map(CornerAnswer::Limit),
            CornerQuery::Relax { a, v, b } => scope.relax_corner(a, v, b).map(CornerAnswer::Corner),
            // The new legs may leave the hull: judged through `self` (scope or checker).
            CornerQuery::Flip { a, vs, b } => scope
                .flip_chain(a, vs, b, |p, q| self.segment_free(p, q))
                .map(CornerAnswer::Corner),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use crate::world::DiskWorld;

    #[test]
    fn a_scope_answers_as_the_world_does() {
        // Random worlds and random paths; every corner query among the path's points (and
        // points of the hull between them) asked of the scope and of the world: the same
        // answers, and `None` for queries the hull does not cover.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(60.0, 60.0));
        let mut rng = Rng::new(5);
        let (mut asked, mut answered, mut relaxed, mut flipped, mut outside) = (0, 0, 0, 0, 0);
        let (mut curves, mut cuts) = (0, 0);
        for _ in 0..400 {
            let n = 1 + (rng.range(0.0, 60.0) as usize);
            let disks = rng.disks(
                n,
                Aabb::new(Point::new(0.0, 0.0), Point::new(60.0, 60.0)),
                (0.3, 4.0),
            );
            let w = DiskWorld::new(bounds, disks, 0.0);
            let path: Vec<Point> = (0..6)
                .map(|_| Point::new(rng.range(1.0, 59.0), rng.range(1.0, 59.0)))
                .collect();
            let Some(scope) = w.corner_scope(&path) else {
                continue;
            };
            let pick = |rng: &mut Rng| path[(rng.range(0.0, 6.0) as usize).min(5)];
            for _ in 0..40 {
                let (a, v, b) = (pick(&mut rng), pick(&mut rng), pick(&mut rng));
                // A point between two path points: inside the hull.
                let m = pick(&mut rng).lerp(pick(&mut rng), rng.range(0.0, 1.0));
                asked += 1;
                // (A point on the hull's edge may round outside it: then no answer.)
                if let Some(got) = scope.segment_free(a, m) {
                    assert_eq!(got, w.segment_free(a, m));
                    answered += 1;
                }
                if let Some(got) = scope.relax_corner(a, v, b) {
                    let want = w.relax_corner(a, v, b);
                    relaxed += want.is_some() as usize;
                    assert_eq!(got, want, "relax {a:?} {v:?} {b:?}");
                }
                if let Some(got) = scope.flip_chain(a, &[v, m], b, |p, q| w.segment_free(p, q)) {
                    let want = w.flip_chain(a, &[v, m], b);
                    flipped += want.is_some() as usize;
                    assert_eq!(got, want, "flip {a:?} {v:?} {m:?} {b:?}");
                }
                // The smoother's queries: a curve on three path points, and the cut limit of
                // the corner at v with legs toward a and b (up to the shorter one).
                let q = QuadBezier::new(a, v, b);
                if let Some(got) = scope.bezier_free(&q) {
                    curves += 1;
                    assert_eq!(got, w.bezier_free(&q), "curve {q:?}");
                }
                if let (Some(u_in), Some(u_out)) = ((a - v).normalized(), (b - v).normalized()) {
                    let cap = (a - v).norm().min((b - v).norm());
                    if let Some(got) = scope.corner_cut_limit(v, u_in, u_out, cap) {
                        cuts += 1;
                        assert_eq!(got, w.corner_cut_limit(v, u_in, u_out, cap), "cut at {v:?}");
                    }
                }
                // A point well outside every path point's hull: not answered.
                let far = Point::new(-30.0, -30.0);
                if scope.relax_corner(a, far, b).is_none() {
                    outside += 1;
                }
            }
        }
        assert!(
            answered > asked * 3 / 4
                && relaxed > 500
                && flipped > 50
                && curves > asked / 2
                && cuts > asked / 2,
            "{asked} {answered} {relaxed} {flipped} {curves} {cuts}"
        );
        assert_eq!(outside, asked, "a query outside the hull was answered");
    }
}
