use super::relax::CornerScope;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};
use crate::path::Piece;
use std::cell::Cell;

/// A closed interval `[lo, hi]` of signed offsets across a line, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: Real,
    /// Upper end.
    pub hi: Real,
}

/// The one collision interface of the planners and of post-processing.
///
/// The robot has already been shrunk to a point (obstacles are inflated by its radius, and the
/// workspace is deflated by it), so every query is about a point, a segment or a curve. Free
/// means "touches no obstacle interior and stays inside [`bounds`](Self::bounds)": touching an
/// inflated boundary is allowed, as a tangent path must be. A new kind of obstacle (polygons,
/// an occupancy grid) is a new implementation of this trait; the planners do not change.
pub trait CollisionChecker {
    /// Where the point robot may be: the workspace deflated by the robot radius.
    fn bounds(&self) -> Aabb;
    /// Whether `p` is free.
    fn point_free(&self, p: Point) -> bool;
    /// Whether the whole segment `a`–`b` is free (exact, not sampled).
    fn segment_free(&self, a: Point, b: Point) -> bool;
    /// Whether the whole quadratic Bézier piece is free (exact closest distance, not sampled).
    fn bezier_free(&self, q: &QuadBezier) -> bool;
    /// Whether the whole circular arc is free. This default is sound for any checker but
    /// conservative: it walks the arc in steps no longer than the clearance where it stands
    /// (the free disk of that radius holds the next step), so an arc that touches an obstacle is
    /// reported as not free. Implementations should answer exactly, as
    /// [`DiskWorld`](super::DiskWorld) does in O(disks near the arc).
    fn arc_free(&self, arc: &CircleArc) -> bool {
        let len = arc.length();
        let mut s = 0.0;
        loop {
            let c = self.clearance(arc.eval(if len > 0.0 { s / len } else { 0.0 }));
            if c <= 1e-9 * len.max(1.0) {
                return false;
            }
            s += c;
            if s >= len {
                return true;
            }
        }
    }
    /// Distance from `p` to the nearest obstacle boundary or workspace edge (negative inside an
    /// obstacle or outside the bounds).
    fn clearance(&self, p: Point) -> Real;
    /// The obstacles that meet the segment `a`–`b`, each as the interval of signed offsets it
    /// covers across the line `a`→`b` (positive to the left). With `merge_touching`, obstacles
    /// that overlap each other are merged first, so a wall of overlapping disks counts as one.
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval>;
    /// The area the obstacles cover, square metres, as Eq. 1 counts it (each obstacle once).
    fn obstacle_area(&self) -> Real;

    /// The largest `s` in `[0, 1]` for which the chamfer `v + s (a − v)` – `v + s (b − v)` is
    /// free, given free legs `v`–`a` and `v`–`b`. The triangle the chamfer sweeps grows with
    /// `s`, so freedom is monotone in `s`; this default bisects to 2⁻³⁰ with segment queries,
    /// and implementations may answer exactly. The result is backed off by a millionth of
    /// itself so that sub-segments of the chamfer stay free under rounding.
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        let free = |s: Real| self.segment_free(v.lerp(a, s), v.lerp(b, s));
        if free(1.0) {
            return 1.0;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if free(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo * (1.0 - 1e-6)
    }

    /// The largest cut `d` in `[0, max_cut]` for which the corner region at `apex` is free:
    /// the closed region bounded by the legs `apex`–`apex + d·u_in`, `apex`–`apex + d·u_out`
    /// and the corner curve `QuadBezier(apex + u_in·d, apex, apex + u_out·d)` (unit `u_in`,
    /// `u_out`, not parallel; 0 otherwise). The region is the union of the corner curves of all
    /// smaller cuts, so freedom is monotone in `d`, and every smaller cut's curve is free too.
    /// This default is sound for any checker and conservative (exact legs and curve, the region
    /// between them covered by clearance disks); implementations may answer exactly.
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        super::corner::generic_cut_limit(self, apex, u_in, u_out, max_cut)
    }

    /// A better corner between `a` and `b` for the free legs `a`–`v`–`b`: a point `v'` in the
    /// triangle `a v b`, with free legs `a`–`v'`–`b`, shorter, and leaving every obstacle on
    /// the side it was (the region between the two corners is free), as close to `a`–`b` as the
    /// obstacles allow (the legs tangent to them). `None` when there is none to offer; this
    /// default offers none, and implementations may answer exactly.
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        let _ = (a, v, b);
        None
    }

    /// Whether [`relax_corner`](Self::relax_corner) and [`flip_chain`](Self::flip_chain) answer
    /// exactly (the tightening then relaxes; otherwise it cuts corners). This default: no.
    fn relaxes_corners(&self) -> bool {
        false
    }

    /// One corner replacing the chain `a`–`vs`–`b` that passes the obstacles inside the chain's
    /// polygon on the other side, when that is shorter and its legs are free (a change of
    /// homotopy class that [`relax_corner`](Self::relax_corner) never makes). This default
    /// offers none.
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        let _ = (a, vs, b);
        None
    }

    /// A short list of the obstacles that matter to the segment, curve, cut-limit, relaxation
    /// and flip queries inside the convex hull of `pts`, answering those exactly as this
    /// checker would (an optional speed-up for the many local queries of one tightening or
    /// smoothing; [`Scoped`](super::Scoped) routes them). This default offers none.
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        let _ = pts;
        None
    }

    /// Whether a path piece is free.
    fn piece_free(&self, piece: &Piece) -> bool {
        match piece {
            Piece::Line { a, b } => self.segment_free(*a, *b),
            Piece::QuadBezier(q) => self.bezier_free(q),
            Piece::Arc { .. } => piece.as_arc().is_some_and(|a| self.arc_free(&a)),
        }
    }
}

impl<C: CollisionChecker + ?Sized> CollisionChecker for &C {
    fn bounds(&self) -> Aabb {
        (**self).bounds()
    }
    fn point_free(&self, p: Point) -> bool {
        (**self).point_free(p)
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        (**self).segment_free(a, b)
    }
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        (**self).bezier_free(q)
    }
    fn arc_free(&self, arc: &CircleArc) -> bool {
        (**self).arc_free(arc)
    }
    fn clearance(&self, p: Point) -> Real {
        (**self).clearance(p)
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        (**self).crossing_extents(a, b, merge_touching)
    }
    fn obstacle_area(&self) -> Real {
        (**self).obstacle_area()
    }
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        (**self).chamfer_limit(v, a, b)
    }
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        (**self).corner_cut_limit(apex, u_in, u_out, max_cut)
    }
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        (**self).relax_corner(a, v, b)
    }
    fn relaxes_corners(&self) -> bool {
        (**self).relaxes_corners()
    }
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        (**self).flip_chain(a, vs, b)
    }
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        (**self).corner_scope(pts)
    }
}

/// A checker that forwards only the required queries to `C`, so that every optional one
/// ([`arc_free`](CollisionChecker::arc_free), [`chamfer_limit`](CollisionChecker::chamfer_limit),
/// [`corner_cut_limit`](CollisionChecker::corner_cut_limit), corner relaxation) takes the trait's
/// generic default: for checking an exact implementation against the defaults, and for seeing
/// what a new checker gets before it answers them itself.
#[derive(Clone, Copy, Debug)]
pub struct RequiredOnly<C>(pub C);

impl<C: CollisionChecker> CollisionChecker for RequiredOnly<C> {
    fn bounds(&self) -> Aabb {
        self.0.bounds()
    }
    fn point_free(&self, p: Point) -> bool {
        self.0.point_free(p)
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.0.segment_free(a, b)
    }
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.0.bezier_free(q)
    }
    fn clearance(&self, p: Point) -> Real {
        self.0.clearance(p)
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        self.0.crossing_extents(a, b, merge_touching)
    }
    fn obstacle_area(&self) -> Real {
        self.0.obstacle_area()
    }
}

/// A checker that counts the queries made through it (the `collision_checks` statistic).
pub struct Counting<C> {
    inner: C,
    count: Cell<u64>,
}

impl<C: CollisionChecker> Counting<C> {
    /// Wrap `inner`, starting the count at zero.
    pub fn new(inner: C) -> Self {
        Self {
            inner,
            count: Cell::new(0),
        }
    }
    /// The number of point, segment and curve queries so far.
    pub fn count(&self) -> u64 {
        self.count.get()
    }
    fn bump(&self) {
        self.count.set(self.count.get() + 1);
    }
}

impl<C: CollisionChecker> CollisionChecker for Counting<C> {
    fn bounds(&self) -> Aabb {
        self.inner.bounds()
    }
    fn point_free(&self, p: Point) -> bool {
        self.bump();
        self.inner.point_free(p)
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.bump();
        self.inner.segment_free(a, b)
    }
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.bump();
        self.inner.bezier_free(q)
    }
    fn arc_free(&self, arc: &CircleArc) -> bool {
        self.bump();
        self.inner.arc_free(arc)
    }
    fn clearance(&self, p: Point) -> Real {
        self.inner.clearance(p)
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        self.inner.crossing_extents(a, b, merge_touching)
    }
    fn obstacle_area(&self) -> Real {
        self.inner.obstacle_area()
    }
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        self.bump();
        self.inner.chamfer_limit(v, a, b)
    }
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        self.bump();
        self.inner.corner_cut_limit(apex, u_in, u_out, max_cut)
    }
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        self.bump();
        self.inner.relax_corner(a, v, b)
    }
    fn relaxes_corners(&self) -> bool {
        self.inner.relaxes_corners()
    }
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        self.bump();
        self.inner.flip_chain(a, vs, b)
    }
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        self.inner.corner_scope(pts).map(|s| s.counted(&self.count))
    }
}
