use super::{Aabb, Point, Real};
use std::f64::consts::{FRAC_PI_2, TAU};

/// A circular arc: the points `center + radius (cos θ, sin θ)` for θ running from
/// `start_angle` to `end_angle` (radians). It runs counter-clockwise when
/// `end_angle > start_angle` and clockwise when `end_angle < start_angle`; a sweep of 2π or
/// more covers the whole circle.
///
/// ```
/// use mrrt_core::geometry::{CircleArc, Point};
/// let quarter = CircleArc::new(Point::new(0.0, 0.0), 2.0, 0.0, std::f64::consts::FRAC_PI_2);
/// assert!((quarter.length() - std::f64::consts::PI).abs() < 1e-12);
/// assert!((quarter.dist_to_point(Point::new(-3.0, 0.0)) - 13f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleArc {
    /// Centre, metres.
    pub center: Point,
    /// Radius, metres (≥ 0).
    pub radius: Real,
    /// Angle of the first point, radians.
    pub start_angle: Real,
    /// Angle of the last point, radians.
    pub end_angle: Real,
}

impl CircleArc {
    /// An arc from its circle and its two angles.
    pub const fn new(center: Point, radius: Real, start_angle: Real, end_angle: Real) -> Self {
        Self {
            center,
            radius,
            start_angle,
            end_angle,
        }
    }
    /// Signed sweep `end_angle − start_angle` (positive counter-clockwise), radians.
    pub fn sweep(&self) -> Real {
        self.end_angle - self.start_angle
    }
    /// Length, metres.
    pub fn length(&self) -> Real {
        self.radius * self.sweep().abs()
    }
    /// The point of the circle at angle `theta`.
    pub fn point_at_angle(&self, theta: Real) -> Point {
        self.center + Point::new(theta.cos(), theta.sin()) * self.radius
    }
    /// First point.
    pub fn start(&self) -> Point {
        self.point_at_angle(self.start_angle)
    }
    /// Last point.
    pub fn end(&self) -> Point {
        self.point_at_angle(self.end_angle)
    }
    /// The point at parameter `t ∈ [0, 1]` (arc-length parametrised).
    pub fn eval(&self, t: Real) -> Point {
        self.point_at_angle(self.start_angle + t * self.sweep())
    }
    /// Unit direction of travel at angle `theta` (`None` for a degenerate arc).
    pub fn tangent_at(&self, theta: Real) -> Option<Point> {
        let s = self.sweep();
        (s != 0.0 && self.radius > 0.0).then(|| Point::new(-theta.sin(), theta.cos()) * s.signum())
    }
    /// Whether the direction `theta` is among the directions the arc sweeps (its ends
    /// included).
    pub fn contains_angle(&self, theta: Real) -> bool {
        let (lo, hi) = if self.start_angle <= self.end_angle {
            (self.start_angle, self.end_angle)
        } else {
            (self.end_angle, self.start_angle)
        };
        hi - lo >= TAU || lo + (theta - lo).rem_euclid(TAU) <= hi
    }
    /// The exact bounding box: the two ends and every axis extreme the arc passes. O(1).
    pub fn aabb(&self) -> Aabb {
        let mut b = Aabb::new(self.start(), self.start()).include(self.end());
        for k in 0..4 {
            let theta = k as Real * FRAC_PI_2;
            if self.contains_angle(theta) {
                let u = [
                    Point::new(1.0, 0.0),
                    Point::new(0.0, 1.0),
                    Point::new(-1.0, 0.0),
                    Point::new(0.0, -1.0),
                ][k];
                b = b.include(self.center + u * self.radius);
            }
        }
        b
    }
    /// Distance from `p` to the arc, exactly, in O(1): the distance to a point of the circle
    /// grows with its angular distance from the direction of `p`, so the nearest point is the
    /// circle point in that direction when the arc sweeps it, and otherwise the nearer end.
    pub fn dist_to_point(&self, p: Point) -> Real {
        let v = p - self.center;
        let d = v.norm();
        if d == 0.0 {
            return self.radius;
        }
        if self.contains_angle(v.y.atan2(v.x)) {
            (d - self.radius).abs()
        } else {
            p.dist(self.start()).min(p.dist(self.end()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn box_and_distance_match_dense_sampling() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as Real / (1u64 << 53) as Real
        };
        for _ in 0..500 {
            let a0 = (next() - 0.5) * 4.0 * PI;
            let a1 = a0 + (next() - 0.5) * 3.0 * PI;
            let arc = CircleArc::new(
                Point::new(next() * 10.0, next() * 10.0),
                0.1 + next() * 5.0,
                a0,
                a1,
            );
            let p = Point::new(next() * 20.0 - 5.0, next() * 20.0 - 5.0);
            let n = 20_000;
            let pts: Vec<Point> = (0..=n).map(|k| arc.eval(k as Real / n as Real)).collect();
            let dense = pts
                .iter()
                .map(|q| q.dist(p))
                .fold(Real::INFINITY, Real::min);
            let exact = arc.dist_to_point(p);
            assert!(
                exact <= dense + 1e-12 && dense - exact < 1e-6 * (1.0 + arc.radius),
                "{arc:?} {p:?}: {exact} vs {dense}"
            );
            let b = arc.aabb();
            let s = Aabb::from_points(&pts).unwrap();
            for (x, y) in [
                (b.min.x, s.min.x),
                (b.min.y, s.min.y),
                (b.max.x, s.max.x),
                (b.max.y, s.max.y),
            ] {
                assert!(
                    (x - y).abs() < 1e-6 * (1.0 + arc.radius),
                    "{arc:?}: box {b:?} vs sampled {s:?}"
                );
            }
        }
    }

    #[test]
    fn direction_and_length_follow_the_sign_of_the_sweep() {
        let cw = CircleArc::new(Point::new(1.0, 1.0), 2.0, PI, FRAC_PI_2);
        assert!((cw.length() - PI).abs() < 1e-12);
        let t = cw.tangent_at(PI).unwrap();
        assert!(
            t.dist(Point::new(0.0, 1.0)) < 1e-12,
            "clockwise at the left point goes up: {t:?}"
        );
        assert!(cw.end().dist(Point::new(1.0, 3.0)) < 1e-12);
        assert!(
            cw.contains_angle(0.75 * PI)
                && cw.contains_angle(FRAC_PI_2 + TAU)
                && !cw.contains_angle(0.0)
        );
        assert!(CircleArc::new(Point::default(), 1.0, 0.0, 0.0)
            .tangent_at(0.0)
            .is_none());
    }
}
