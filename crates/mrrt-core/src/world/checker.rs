use super::raster::Raster;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};
use crate::path::Piece;
use std::sync::Arc;

/// The queries every world answers: where the robot may be, and whether a point, a segment or
/// a curve is free. Every planner and post-processing step asks these.
///
/// The robot has already been shrunk to a point (obstacles are inflated by its radius, and the
/// workspace is deflated by it), so every query is about a point, a segment or a curve. Free
/// means "touches no obstacle interior and stays inside [`bounds`](Self::bounds)": touching an
/// inflated boundary is allowed, as a tangent path must be. A new kind of obstacle (polygons,
/// an occupancy grid) is a new implementation of this trait (plus
/// [`CoverageQueries`] for M-RRT, and an empty
/// [`CornerQueries`](crate::postprocess::CornerQueries) impl for post-processing); the planners
/// do not change.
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
    /// (the free disk of that radius holds the next step), so an arc that touches an obstacle
    /// is reported as not free. Implementations should answer exactly, as
    /// [`DiskWorld`](super::DiskWorld) does in O(disks near the arc).
    fn arc_free(&self, arc: &CircleArc) -> bool {
        arc_free_by_clearance(self, arc)
    }
    /// Distance from `p` to the nearest obstacle boundary or workspace edge (negative inside an
    /// obstacle or outside the bounds).
    fn clearance(&self, p: Point) -> Real;
    /// Distance from `p` to the nearest obstacle boundary, the workspace edges not counted
    /// (infinite with no obstacle; negative inside one). By default [`Self::clearance`], a
    /// lower bound.
    fn obstacle_clearance(&self, p: Point) -> Real {
        self.clearance(p)
    }

    /// Whether a path piece is free: the segment, curve or arc query of its kind.
    fn piece_free(&self, piece: &Piece) -> bool {
        match piece {
            Piece::Line { a, b } => self.segment_free(*a, *b),
            Piece::QuadBezier(q) => self.bezier_free(q),
            Piece::Arc { .. } => piece.as_arc().is_some_and(|a| self.arc_free(&a)),
        }
    }
}

/// The default [`CollisionChecker::arc_free`], judged by clearance alone. Cost: one clearance
/// query per step, more where the arc passes close to an obstacle.
pub(super) fn arc_free_by_clearance<C: CollisionChecker + ?Sized>(c: &C, arc: &CircleArc) -> bool {
    let len = arc.length();
    let mut s = 0.0;
    loop {
        let cl = c.clearance(arc.eval(if len > 0.0 { s / len } else { 0.0 }));
        if cl <= 1e-9 * len.max(1.0) {
            return false;
        }
        s += cl;
        if s >= len {
            return true;
        }
    }
}

/// A closed interval `[lo, hi]` of signed offsets across a line, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: Real,
    /// Upper end.
    pub hi: Real,
}

impl Interval {
    /// The offsets along the unit `normal` from `a` that the points `pts` span, widened by
    /// `r` on both sides (a convex shape grown by `r` spans the same offsets).
    pub(crate) fn across(pts: &[Point], a: Point, normal: Point, r: Real) -> Interval {
        let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
        for p in pts {
            let v = (*p - a).dot(normal);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        Interval {
            lo: lo - r,
            hi: hi + r,
        }
    }
}

/// What M-RRT's corridor (Eqs. 1–8) asks of a world beyond [`CollisionChecker`]: how much of
/// it the obstacles cover, and which obstacles a line crosses, how far to either side.
pub trait CoverageQueries: CollisionChecker {
    /// The area the obstacles cover, square metres, as Eq. 1 counts it (each obstacle once).
    fn obstacle_area(&self) -> Real;
    /// The obstacles that meet the segment `a`–`b`, each as the interval of signed offsets it
    /// covers across the line `a`→`b` (positive to the left). With `merge_touching`, obstacles
    /// that overlap each other are merged first, so a wall of overlapping disks counts as one.
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval>;
    /// A coarse raster of the free space for M-RRT's guide: about `cells` cells along the
    /// longer side of the bounds (a grid world's own cells where the grid is not much finer),
    /// each blocked when its centre is near a grown obstacle. `None`, this default, when the
    /// world has no raster (the guide is then skipped).
    fn guide_raster(&self, cells: usize) -> Option<Arc<Raster>> {
        let _ = cells;
        None
    }
    /// Whether M-RRT's guide goes before the corridor's first round: in a map of walls and
    /// rooms (a grid world) the first path the corridor holds often goes round the wrong side
    /// of a wall. `false`, this default: the guide comes after a round that found nothing.
    fn guide_first(&self) -> bool {
        false
    }
}
