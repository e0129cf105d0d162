//! Paths as the planners return them: a polyline, or a chain of pieces (lines and quadratic
//! Béziers) joined end to end.

use crate::geometry::{Point, QuadBezier, Real};
use serde::ser::SerializeStruct;

/// One piece of a smoothed path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A straight segment from `a` to `b`.
    Line {
        /// Start.
        a: Point,
        /// End.
        b: Point,
    },
    /// A quadratic Bézier corner.
    QuadBezier(QuadBezier),
}

impl Piece {
    /// First point.
    pub fn start(&self) -> Point {
        match self {
            Piece::Line { a, .. } => *a,
            Piece::QuadBezier(q) => q.p0,
        }
    }
    /// Last point.
    pub fn end(&self) -> Point {
        match self {
            Piece::Line { b, .. } => *b,
            Piece::QuadBezier(q) => q.p2,
        }
    }
    /// Exact arc length.
    pub fn length(&self) -> Real {
        match self {
            Piece::Line { a, b } => a.dist(*b),
            Piece::QuadBezier(q) => q.length(),
        }
    }
    /// Largest unsigned curvature (0 on a line).
    pub fn max_curvature(&self) -> Real {
        match self {
            Piece::Line { .. } => 0.0,
            Piece::QuadBezier(q) => q.max_curvature(),
        }
    }
    /// Unit tangent at the start (`None` for a degenerate piece).
    pub fn start_tangent(&self) -> Option<Point> {
        match self {
            Piece::Line { a, b } => (*b - *a).normalized(),
            Piece::QuadBezier(q) => (q.p1 - q.p0).normalized().or_else(|| (q.p2 - q.p0).normalized()),
        }
    }
    /// Unit tangent at the end (`None` for a degenerate piece).
    pub fn end_tangent(&self) -> Option<Point> {
        match self {
            Piece::Line { a, b } => (*b - *a).normalized(),
            Piece::QuadBezier(q) => (q.p2 - q.p1).normalized().or_else(|| (q.p2 - q.p0).normalized()),
        }
    }
    /// The point at parameter `t ∈ [0, 1]` (not arc-length parametrised for curves).
    pub fn eval(&self, t: Real) -> Point {
        match self {
            Piece::Line { a, b } => a.lerp(*b, t),
            Piece::QuadBezier(q) => q.eval(t),
        }
    }
}

impl serde::Serialize for Piece {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut st = s.serialize_struct("Piece", 2)?;
        match self {
            Piece::Line { a, b } => {
                st.serialize_field("type", "line")?;
                st.serialize_field("points", &[a, b])?;
            }
            Piece::QuadBezier(q) => {
                st.serialize_field("type", "quad_bezier")?;
                st.serialize_field("points", &[q.p0, q.p1, q.p2])?;
            }
        }
        st.end()
    }
}

/// Length of a polyline.
pub fn polyline_length(points: &[Point]) -> Real {
    points.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// Total exact length of a chain of pieces.
pub fn pieces_length(pieces: &[Piece]) -> Real {
    pieces.iter().map(Piece::length).sum()
}
