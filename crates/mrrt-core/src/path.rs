//! Paths as the planners return them: a polyline, or a chain of pieces (lines, quadratic
//! Béziers and circular arcs) joined end to end.

use crate::geometry::{CircleArc, DubinsPart, DubinsPath, Point, QuadBezier, Real};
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
    /// A circular arc (the exact shortest path wraps the inflated disks): the points
    /// `center + radius (cos θ, sin θ)` for θ from `start_angle` to `end_angle`, radians,
    /// counter-clockwise positive (so `end_angle < start_angle` runs clockwise).
    Arc {
        /// Centre, metres.
        center: Point,
        /// Radius, metres.
        radius: Real,
        /// Angle of the first point, radians.
        start_angle: Real,
        /// Angle of the last point, radians.
        end_angle: Real,
    },
}

impl Piece {
    /// The piece's `type` in result files (`line`, `quad_bezier`, `arc`).
    pub fn kind(&self) -> &'static str {
        match self {
            Piece::Line { .. } => "line",
            Piece::QuadBezier(_) => "quad_bezier",
            Piece::Arc { .. } => "arc",
        }
    }

    /// The arc as a geometry value (`None` unless the piece is an [`Piece::Arc`]).
    pub fn as_arc(&self) -> Option<CircleArc> {
        match *self {
            Piece::Arc {
                center,
                radius,
                start_angle,
                end_angle,
            } => Some(CircleArc::new(center, radius, start_angle, end_angle)),
            _ => None,
        }
    }
    /// First point.
    pub fn start(&self) -> Point {
        match self {
            Piece::Line { a, .. } => *a,
            Piece::QuadBezier(q) => q.p0,
            Piece::Arc { .. } => self.arc().start(),
        }
    }
    /// Last point.
    pub fn end(&self) -> Point {
        match self {
            Piece::Line { b, .. } => *b,
            Piece::QuadBezier(q) => q.p2,
            Piece::Arc { .. } => self.arc().end(),
        }
    }
    /// Exact arc length.
    pub fn length(&self) -> Real {
        match self {
            Piece::Line { a, b } => a.dist(*b),
            Piece::QuadBezier(q) => q.length(),
            Piece::Arc { .. } => self.arc().length(),
        }
    }
    /// Largest unsigned curvature (0 on a line, `1 / radius` on an arc).
    pub fn max_curvature(&self) -> Real {
        match self {
            Piece::Line { .. } => 0.0,
            Piece::QuadBezier(q) => q.max_curvature(),
            Piece::Arc { radius, .. } => 1.0 / radius,
        }
    }
    /// Unit tangent at the start (`None` for a degenerate piece).
    pub fn start_tangent(&self) -> Option<Point> {
        match self {
            Piece::Line { a, b } => (*b - *a).normalized(),
            Piece::QuadBezier(q) => (q.p1 - q.p0)
                .normalized()
                .or_else(|| (q.p2 - q.p0).normalized()),
            Piece::Arc { start_angle, .. } => self.arc().tangent_at(*start_angle),
        }
    }
    /// Unit tangent at the end (`None` for a degenerate piece).
    pub fn end_tangent(&self) -> Option<Point> {
        match self {
            Piece::Line { a, b } => (*b - *a).normalized(),
            Piece::QuadBezier(q) => (q.p2 - q.p1)
                .normalized()
                .or_else(|| (q.p2 - q.p0).normalized()),
            Piece::Arc { end_angle, .. } => self.arc().tangent_at(*end_angle),
        }
    }
    /// The point at parameter `t ∈ [0, 1]` (arc-length parametrised on lines and arcs, not on
    /// Béziers).
    pub fn eval(&self, t: Real) -> Point {
        match self {
            Piece::Line { a, b } => a.lerp(*b, t),
            Piece::QuadBezier(q) => q.eval(t),
            Piece::Arc { .. } => self.arc().eval(t),
        }
    }
    fn arc(&self) -> CircleArc {
        self.as_arc().expect("called on an arc")
    }
}

impl From<DubinsPart> for Piece {
    fn from(part: DubinsPart) -> Self {
        match part {
            DubinsPart::Line(s) => Piece::Line { a: s.a, b: s.b },
            DubinsPart::Arc(arc) => Piece::Arc {
                center: arc.center,
                radius: arc.radius,
                start_angle: arc.start_angle,
                end_angle: arc.end_angle,
            },
        }
    }
}

impl DubinsPath {
    /// The path as pieces: [`DubinsPath::parts`], arcs as [`Piece::Arc`] and the straight
    /// piece as [`Piece::Line`].
    pub fn pieces(&self) -> Vec<Piece> {
        self.parts().into_iter().map(Piece::from).collect()
    }
}

impl serde::Serialize for Piece {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Piece::Line { a, b } => {
                let mut st = s.serialize_struct("Piece", 2)?;
                st.serialize_field("type", self.kind())?;
                st.serialize_field("points", &[a, b])?;
                st.end()
            }
            Piece::QuadBezier(q) => {
                let mut st = s.serialize_struct("Piece", 2)?;
                st.serialize_field("type", self.kind())?;
                st.serialize_field("points", &[q.p0, q.p1, q.p2])?;
                st.end()
            }
            Piece::Arc {
                center,
                radius,
                start_angle,
                end_angle,
            } => {
                let mut st = s.serialize_struct("Piece", 5)?;
                st.serialize_field("type", self.kind())?;
                st.serialize_field("center", center)?;
                st.serialize_field("radius", radius)?;
                st.serialize_field("start_angle", start_angle)?;
                st.serialize_field("end_angle", end_angle)?;
                st.end()
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn an_arc_piece_is_measured_and_serialised() {
        let arc = Piece::Arc {
            center: Point::new(1.0, 2.0),
            radius: 2.0,
            start_angle: PI / 2.0,
            end_angle: -PI / 2.0,
        };
        assert!(
            arc.start().dist(Point::new(1.0, 4.0)) < 1e-12
                && arc.end().dist(Point::new(1.0, 0.0)) < 1e-12
        );
        assert!((arc.length() - 2.0 * PI).abs() < 1e-12);
        assert_eq!(arc.max_curvature(), 0.5);
        // Clockwise from the top: heading +x at the start, -x at the end; the midpoint is the right.
        assert!(arc.start_tangent().unwrap().dist(Point::new(1.0, 0.0)) < 1e-12);
        assert!(arc.end_tangent().unwrap().dist(Point::new(-1.0, 0.0)) < 1e-12);
        assert!(arc.eval(0.5).dist(Point::new(3.0, 2.0)) < 1e-12);
        let json = serde_json::to_value(arc).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"type": "arc", "center": [1.0, 2.0], "radius": 2.0, "start_angle": PI / 2.0, "end_angle": -PI / 2.0})
        );
    }

    #[test]
    fn dubins_pieces_join_with_a_common_tangent_and_keep_the_length() {
        use crate::geometry::{dubins_paths, Pose};
        let mut rng = crate::Rng::new(5);
        for _ in 0..2000 {
            let mut pose = || {
                Pose::new(
                    rng.range(-20.0, 20.0),
                    rng.range(-20.0, 20.0),
                    rng.range(-4.0, 4.0),
                )
            };
            let (a, b) = (pose(), pose());
            let r = rng.range(0.1, 8.0);
            for path in dubins_paths(a, b, r) {
                let pieces = path.pieces();
                assert_eq!(pieces.len(), path.parts().len());
                assert!((pieces_length(&pieces) - path.length()).abs() < 1e-9);
                let (first, last) = (pieces[0], *pieces.last().unwrap());
                assert!(first.start().dist(a.p) < 1e-9 && last.end().dist(b.p) < 1e-9);
                assert!(first.start_tangent().unwrap().dist(a.heading()) < 1e-9);
                assert!(last.end_tangent().unwrap().dist(b.heading()) < 1e-9);
                for w in pieces.windows(2) {
                    assert!(w[0].end().dist(w[1].start()) < 1e-9, "{w:?}");
                    let (t0, t1) = (w[0].end_tangent().unwrap(), w[1].start_tangent().unwrap());
                    assert!(t0.dist(t1) < 1e-9, "{w:?}");
                }
                for p in &pieces {
                    assert!(p.max_curvature() == 0.0 || p.max_curvature() == 1.0 / r);
                }
            }
        }
    }
}
