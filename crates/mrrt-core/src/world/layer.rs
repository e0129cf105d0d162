//! Wrappers around a checker as layers: a layer names the checker inside it and may hook the
//! queries on their way in (to observe them, or to answer them itself); one blanket impl per
//! query trait forwards every query of every layer, so no wrapper restates a method, and none
//! can forget one. Everything is generic: a stack of layers monomorphises and inlines into
//! direct calls of the innermost world.

use super::checker::{arc_free_by_clearance, CollisionChecker, CoverageQueries, Interval};
use super::raster::Raster;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};
use std::cell::Cell;
use std::sync::Arc;

/// A query of [`CollisionChecker`], as the value a layer's [`hook`](Layer::hook) sees.
#[derive(Clone, Copy, Debug)]
pub enum Query<'q> {
    /// [`CollisionChecker::bounds`].
    Bounds,
    /// [`CollisionChecker::point_free`].
    Point(Point),
    /// [`CollisionChecker::segment_free`].
    Segment(Point, Point),
    /// [`CollisionChecker::bezier_free`].
    Bezier(&'q QuadBezier),
    /// [`CollisionChecker::arc_free`].
    Arc(&'q CircleArc),
    /// [`CollisionChecker::clearance`].
    Clearance(Point),
}

impl Query<'_> {
    /// Whether the query counts as a collision check (the `collision_checks` statistic): the
    /// point, segment and curve queries; not the bounds, nor clearance.
    pub fn counted(&self) -> bool {
        match self {
            Query::Point(_) | Query::Segment(..) | Query::Bezier(_) | Query::Arc(_) => true,
            Query::Bounds | Query::Clearance(_) => false,
        }
    }

    /// The trait's generic answer, asked of `c`, for a query that has one (`None` for the
    /// queries every checker must answer itself).
    pub fn by_default<C: CollisionChecker + ?Sized>(&self, c: &C) -> Option<Answer> {
        match *self {
            Query::Arc(arc) => Some(Answer::Free(arc_free_by_clearance(c, arc))),
            Query::Bounds
            | Query::Point(_)
            | Query::Segment(..)
            | Query::Bezier(_)
            | Query::Clearance(_) => None,
        }
    }
}

/// A hook's answer to a [`Query`]: of the kind the query asks for (an answer of another kind
/// is ignored, and the query goes on to the inner checker).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Answer {
    /// To [`Query::Bounds`].
    Bounds(Aabb),
    /// To the point, segment and curve queries.
    Free(bool),
    /// To [`Query::Clearance`].
    Clearance(Real),
}

impl Answer {
    fn bounds(self) -> Option<Aabb> {
        match self {
            Answer::Bounds(b) => Some(b),
            _ => None,
        }
    }
    fn free(self) -> Option<bool> {
        match self {
            Answer::Free(f) => Some(f),
            _ => None,
        }
    }
    fn clearance(self) -> Option<Real> {
        match self {
            Answer::Clearance(c) => Some(c),
            _ => None,
        }
    }
}

/// A wrapper around a checker. A layer is a [`CollisionChecker`] (and a [`CoverageQueries`],
/// and on the post-processing side a [`CornerQueries`](crate::postprocess::CornerQueries))
/// whenever its inner checker is: each query goes to [`hook`](Self::hook) first, and on to the
/// inner checker unless the hook answers it. The queries of [`CoverageQueries`] pass through
/// unhooked.
pub trait Layer {
    /// The checker inside.
    type Inner: ?Sized;
    /// The checker inside.
    fn inner(&self) -> &Self::Inner;
    /// Sees each query before the inner checker does; `Some` answers it instead. This default
    /// only passes queries on.
    #[inline]
    fn hook(&self, q: Query<'_>) -> Option<Answer> {
        let _ = q;
        None
    }
}

impl<L: Layer> CollisionChecker for L
where
    L::Inner: CollisionChecker,
{
    #[inline]
    fn bounds(&self) -> Aabb {
        self.hook(Query::Bounds)
            .and_then(Answer::bounds)
            .unwrap_or_else(|| self.inner().bounds())
    }
    #[inline]
    fn point_free(&self, p: Point) -> bool {
        self.hook(Query::Point(p))
            .and_then(Answer::free)
            .unwrap_or_else(|| self.inner().point_free(p))
    }
    #[inline]
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.hook(Query::Segment(a, b))
            .and_then(Answer::free)
            .unwrap_or_else(|| self.inner().segment_free(a, b))
    }
    #[inline]
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.hook(Query::Bezier(q))
            .and_then(Answer::free)
            .unwrap_or_else(|| self.inner().bezier_free(q))
    }
    #[inline]
    fn arc_free(&self, arc: &CircleArc) -> bool {
        self.hook(Query::Arc(arc))
            .and_then(Answer::free)
            .unwrap_or_else(|| self.inner().arc_free(arc))
    }
    #[inline]
    fn clearance(&self, p: Point) -> Real {
        self.hook(Query::Clearance(p))
            .and_then(Answer::clearance)
            .unwrap_or_else(|| self.inner().clearance(p))
    }
    #[inline]
    fn obstacle_clearance(&self, p: Point) -> Real {
        self.inner().obstacle_clearance(p)
    }
}

impl<L: Layer> CoverageQueries for L
where
    L::Inner: CoverageQueries,
{
    #[inline]
    fn obstacle_area(&self) -> Real {
        self.inner().obstacle_area()
    }
    #[inline]
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        self.inner().crossing_extents(a, b, merge_touching)
    }
    #[inline]
    fn guide_raster(&self, cells: usize) -> Option<Arc<Raster>> {
        self.inner().guide_raster(cells)
    }
    #[inline]
    fn guide_first(&self) -> bool {
        self.inner().guide_first()
    }
}

/// A borrowed checker answers as the checker does.
impl<C: ?Sized> Layer for &C {
    type Inner = C;
    #[inline]
    fn inner(&self) -> &C {
        self
    }
}

/// A checker that answers only the required queries from `C`, and every optional one
/// ([`arc_free`](CollisionChecker::arc_free), and on the post-processing side every corner
/// query) by the trait's generic default: for checking an exact implementation against the
/// defaults, and for seeing what a new checker gets before it answers them itself.
#[derive(Clone, Copy, Debug)]
pub struct RequiredOnly<C>(pub C);

impl<C: CollisionChecker> Layer for RequiredOnly<C> {
    type Inner = C;
    #[inline]
    fn inner(&self) -> &C {
        &self.0
    }
    #[inline]
    fn hook(&self, q: Query<'_>) -> Option<Answer> {
        q.by_default(self)
    }
}

/// A checker that counts the queries made through it (the `collision_checks` statistic): the
/// point, segment and curve queries ([`Query::counted`]) and, on the post-processing side, the
/// corner queries, including those a corner scope answers.
pub struct Counting<C> {
    inner: C,
    count: Cell<u64>,
}

impl<C> Counting<C> {
    /// Wrap `inner`, starting the count at zero.
    pub fn new(inner: C) -> Self {
        Self {
            inner,
            count: Cell::new(0),
        }
    }
    /// The number of counted queries so far.
    pub fn count(&self) -> u64 {
        self.count.get()
    }
    /// The counter itself, for answers given on this checker's behalf.
    pub(crate) fn counter(&self) -> &Cell<u64> {
        &self.count
    }
    /// Count one query.
    #[inline]
    pub(crate) fn bump(&self) {
        self.count.set(self.count.get() + 1);
    }
}

impl<C> Layer for Counting<C> {
    type Inner = C;
    #[inline]
    fn inner(&self) -> &C {
        &self.inner
    }
    #[inline]
    fn hook(&self, q: Query<'_>) -> Option<Answer> {
        if q.counted() {
            self.bump();
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Piece;
    use crate::sampling::Rng;
    use crate::world::DiskWorld;

    fn world() -> DiskWorld {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 40.0));
        DiskWorld::new(bounds, Rng::new(8).disks(30, bounds, (0.5, 3.0)), 12.0)
    }

    // Every query once through the counter: the point, segment and curve queries count (a
    // piece through the query of its kind), the bounds, clearance and coverage queries do not,
    // and every answer is the world's.
    #[test]
    fn counting_counts_the_point_segment_and_curve_queries_and_answers_as_the_world() {
        let w = world();
        let c = Counting::new(&w);
        let mut rng = Rng::new(9);
        for _ in 0..200 {
            let mut pick = || Point::new(rng.range(0.0, 40.0), rng.range(0.0, 40.0));
            let (a, b, m) = (pick(), pick(), pick());
            let q = QuadBezier::new(a, m, b);
            let arc = CircleArc {
                center: m,
                radius: 1.0 + a.x / 10.0,
                start_angle: a.y,
                end_angle: a.y + b.x / 10.0,
            };
            let before = c.count();
            assert_eq!(c.bounds(), w.bounds());
            assert_eq!(c.clearance(a), w.clearance(a));
            assert_eq!(c.obstacle_area(), w.obstacle_area());
            assert_eq!(
                c.crossing_extents(a, b, true),
                w.crossing_extents(a, b, true)
            );
            assert_eq!(c.count(), before);
            assert_eq!(c.point_free(a), w.point_free(a));
            assert_eq!(c.segment_free(a, b), w.segment_free(a, b));
            assert_eq!(c.bezier_free(&q), w.bezier_free(&q));
            assert_eq!(c.arc_free(&arc), w.arc_free(&arc));
            assert_eq!(c.piece_free(&Piece::Line { a, b }), w.segment_free(a, b));
            assert_eq!(c.count(), before + 5);
        }
    }

    // The required queries are the world's; the arc query is the clearance walk, which never
    // calls an arc free that the world's exact answer does not.
    #[test]
    fn required_only_answers_the_optional_queries_by_default() {
        let w = world();
        let r = RequiredOnly(&w);
        let mut rng = Rng::new(10);
        let mut free = 0;
        for _ in 0..500 {
            let mut pick = || Point::new(rng.range(0.0, 40.0), rng.range(0.0, 40.0));
            let (a, b) = (pick(), pick());
            assert_eq!(r.segment_free(a, b), w.segment_free(a, b));
            assert_eq!(r.clearance(a), w.clearance(a));
            let arc = CircleArc {
                center: a,
                radius: 0.5 + b.x / 20.0,
                start_angle: b.y,
                end_angle: b.y + 1.0,
            };
            let walked = r.arc_free(&arc);
            assert_eq!(walked, arc_free_by_clearance(&w, &arc));
            assert!(!walked || w.arc_free(&arc));
            free += walked as usize;
        }
        assert!(free > 50, "only {free} arcs free");
    }
}
