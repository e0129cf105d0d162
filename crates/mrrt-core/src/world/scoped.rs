//! A checker answering from a [`CornerScope`] where it can: the many local queries of one
//! post-processing stage (tightening, smoothing) all fall inside the hull of the path they
//! work on.

use super::checker::{CollisionChecker, Interval};
use super::relax::CornerScope;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};

/// `checker`, with the queries that lie inside the hull of a path answered from the checker's
/// [`CornerScope`] of that path (exactly as `checker` would answer them). A checker without
/// scopes is used as it is.
pub struct Scoped<'a, C: CollisionChecker + ?Sized> {
    checker: &'a C,
    scope: Option<CornerScope<'a>>,
}

impl<'a, C: CollisionChecker + ?Sized> Scoped<'a, C> {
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

    fn ask<T>(&self, local: impl FnOnce(&CornerScope<'a>) -> Option<T>) -> Option<T> {
        self.scope.as_ref().and_then(local)
    }
}

impl<C: CollisionChecker + ?Sized> CollisionChecker for Scoped<'_, C> {
    fn bounds(&self) -> Aabb {
        self.checker.bounds()
    }
    fn point_free(&self, p: Point) -> bool {
        self.checker.point_free(p)
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.ask(|s| s.segment_free(a, b))
            .unwrap_or_else(|| self.checker.segment_free(a, b))
    }
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.ask(|s| s.bezier_free(q))
            .unwrap_or_else(|| self.checker.bezier_free(q))
    }
    fn arc_free(&self, arc: &CircleArc) -> bool {
        self.checker.arc_free(arc)
    }
    fn clearance(&self, p: Point) -> Real {
        self.checker.clearance(p)
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        self.checker.crossing_extents(a, b, merge_touching)
    }
    fn obstacle_area(&self) -> Real {
        self.checker.obstacle_area()
    }
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        self.checker.chamfer_limit(v, a, b)
    }
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        self.ask(|s| s.corner_cut_limit(apex, u_in, u_out, max_cut))
            .unwrap_or_else(|| self.checker.corner_cut_limit(apex, u_in, u_out, max_cut))
    }
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        self.ask(|s| s.relax_corner(a, v, b))
            .unwrap_or_else(|| self.checker.relax_corner(a, v, b))
    }
    fn relaxes_corners(&self) -> bool {
        self.checker.relaxes_corners()
    }
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        // The new legs may leave the hull: judged through `self` (scope or checker).
        self.ask(|s| s.flip_chain(a, vs, b, |p, q| self.segment_free(p, q)))
            .unwrap_or_else(|| self.checker.flip_chain(a, vs, b))
    }
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        self.checker.corner_scope(pts)
    }
}
