//! Lead-ins of a replan: how the new path leaves the node's current pose (straight along the
//! heading, a right-angle turn, or an arc at the planning radius) before the planner's path.

use super::tracker::Pose;
use crate::geometry::{Point, Real};
use crate::path::Piece;

fn rot(v: Point, a: Real) -> Point {
    let (s, c) = a.sin_cos();
    Point::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// A lead-in: pieces driven first (an arc at the planning radius, or nothing), then the start
/// of the polyline that is smoothed with the plan (its first leg along `heading`).
pub(super) struct Lead {
    /// Pieces driven before the smoothed part (an arc, or none).
    pub prefix: Vec<Piece>,
    /// The start of the polyline smoothed with the plan.
    pub poly: Vec<Point>,
    /// Heading at `poly[0]`, radians.
    pub heading: Real,
}

impl Lead {
    /// Straight ahead for `l` metres.
    pub fn straight(pose: &Pose, l: Real) -> Lead {
        let h = Point::new(pose.theta.cos(), pose.theta.sin());
        Lead {
            prefix: Vec::new(),
            poly: vec![pose.p, pose.p + h * l],
            heading: pose.theta,
        }
    }
    /// Ahead `l`, then a right-angle corner to side `sgn` (+1 left) and `l` more.
    pub fn turn(pose: &Pose, l: Real, sgn: Real) -> Lead {
        let h = Point::new(pose.theta.cos(), pose.theta.sin());
        let p1 = pose.p + h * l;
        Lead {
            prefix: Vec::new(),
            poly: vec![
                pose.p,
                p1,
                p1 + rot(h, sgn * std::f64::consts::FRAC_PI_2) * l,
            ],
            heading: pose.theta,
        }
    }
    /// An arc of radius `r` turning `angle` to side `sgn` (+1 left), then `2 r` straight.
    pub fn arc(pose: &Pose, r: Real, sgn: Real, angle: Real) -> Lead {
        let h = Point::new(pose.theta.cos(), pose.theta.sin());
        let center = pose.p + h.perp() * (sgn * r);
        let a0 = (pose.p - center).y.atan2((pose.p - center).x);
        let arc = Piece::Arc {
            center,
            radius: r,
            start_angle: a0,
            end_angle: a0 + sgn * angle,
        };
        let q = arc.end();
        let heading = pose.theta + sgn * angle;
        Lead {
            prefix: vec![arc],
            poly: vec![q, q + Point::new(heading.cos(), heading.sin()) * (2.0 * r)],
            heading,
        }
    }
}
