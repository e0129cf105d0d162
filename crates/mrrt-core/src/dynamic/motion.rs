//! Where a moving obstacle is at time t, in closed form (no time stepping).

use crate::geometry::{Aabb, Point, Real};
use crate::world::MovingObstacleSpec;

/// One axis of a constant-velocity motion reflecting between `lo` and `hi`: a triangle wave.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bounce {
    lo: Real,
    hi: Real,
    x0: Real,
    v: Real,
}

impl Bounce {
    fn at(&self, t: Real) -> Real {
        let len = self.hi - self.lo;
        if len <= 0.0 || self.v == 0.0 {
            return self.x0.clamp(self.lo, self.hi);
        }
        // Unfold the reflections: the free motion u = x0 - lo + v t, folded with period 2 len.
        let m = (self.x0 - self.lo + self.v * t).rem_euclid(2.0 * len);
        self.lo + if m <= len { m } else { 2.0 * len - m }
    }
}

/// A moving obstacle's motion, compiled from its scenario entry.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Constant velocity, reflecting at the walls (the disk stays inside the bounds).
    Bouncing {
        /// x axis.
        x: BounceAxis,
        /// y axis.
        y: BounceAxis,
    },
    /// A closed loop at constant speed.
    Loop {
        /// Vertices, the first repeated at the end.
        points: Vec<Point>,
        /// Arc length at each vertex (0 first, the loop length last).
        cumulative: Vec<Real>,
        /// Speed, m/s.
        speed: Real,
    },
}

/// One axis of a bouncing motion (opaque: use [`MovingObstacle::position`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BounceAxis(Bounce);

/// A moving obstacle: its radius, its motion and its speed bound.
#[derive(Clone, Debug, PartialEq)]
pub struct MovingObstacle {
    /// Radius, metres.
    pub radius: Real,
    /// The largest speed it moves at, m/s (the bound every conservative check uses).
    pub max_speed: Real,
    /// The motion.
    pub motion: Motion,
}

impl MovingObstacle {
    /// Compile a (validated) scenario entry; `workspace` is the scenario's bounds.
    pub fn new(spec: &MovingObstacleSpec, workspace: Aabb) -> MovingObstacle {
        let r = spec.radius;
        let motion = match (&spec.waypoints, spec.center) {
            (Some(w), _) => {
                let mut points = w.clone();
                points.push(w[0]);
                let mut cumulative = vec![0.0];
                for p in points.windows(2) {
                    let last = *cumulative.last().expect("starts with 0");
                    cumulative.push(last + p[0].dist(p[1]));
                }
                Motion::Loop {
                    points,
                    cumulative,
                    speed: spec.speed.unwrap_or(0.0),
                }
            }
            (None, c) => {
                let c = c.unwrap_or_default();
                let v = spec.velocity.unwrap_or_default();
                let axis = |lo: Real, hi: Real, x0: Real, v: Real| {
                    BounceAxis(Bounce {
                        lo: lo + r,
                        hi: hi - r,
                        x0,
                        v,
                    })
                };
                Motion::Bouncing {
                    x: axis(workspace.min.x, workspace.max.x, c.x, v.x),
                    y: axis(workspace.min.y, workspace.max.y, c.y, v.y),
                }
            }
        };
        MovingObstacle {
            radius: r,
            max_speed: spec.max_speed(),
            motion,
        }
    }

    /// Every moving obstacle of a scenario, in order.
    pub fn all(scenario: &crate::Scenario) -> Vec<MovingObstacle> {
        let ws = scenario.workspace();
        scenario
            .moving_obstacles
            .iter()
            .map(|m| MovingObstacle::new(m, ws))
            .collect()
    }

    /// The centre at time `t`, seconds (exact; O(1) for a bouncing obstacle, O(log n) for a
    /// loop of n waypoints).
    pub fn position(&self, t: Real) -> Point {
        match &self.motion {
            Motion::Bouncing { x, y } => Point::new(x.0.at(t), y.0.at(t)),
            Motion::Loop {
                points,
                cumulative,
                speed,
            } => {
                let total = *cumulative.last().expect("a loop has vertices");
                let s = (speed * t).rem_euclid(total);
                // The last vertex whose arc length is <= s.
                let k = cumulative
                    .partition_point(|&c| c <= s)
                    .saturating_sub(1)
                    .min(points.len() - 2);
                let seg = cumulative[k + 1] - cumulative[k];
                let f = if seg > 0.0 {
                    ((s - cumulative[k]) / seg).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                points[k].lerp(points[k + 1], f)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec_bouncing(c: Point, v: Point, r: Real) -> MovingObstacleSpec {
        MovingObstacleSpec {
            radius: r,
            center: Some(c),
            velocity: Some(v),
            waypoints: None,
            speed: None,
        }
    }

    /// Brute force: step the motion in tiny steps, flipping the velocity at each wall.
    fn stepped(c: Point, v: Point, r: Real, ws: Aabb, t: Real, n: usize) -> Point {
        let (mut p, mut v) = (c, v);
        let dt = t / n as Real;
        for _ in 0..n {
            p += v * dt;
            if p.x < ws.min.x + r {
                p.x = 2.0 * (ws.min.x + r) - p.x;
                v.x = -v.x;
            }
            if p.x > ws.max.x - r {
                p.x = 2.0 * (ws.max.x - r) - p.x;
                v.x = -v.x;
            }
            if p.y < ws.min.y + r {
                p.y = 2.0 * (ws.min.y + r) - p.y;
                v.y = -v.y;
            }
            if p.y > ws.max.y - r {
                p.y = 2.0 * (ws.max.y - r) - p.y;
                v.y = -v.y;
            }
        }
        p
    }

    #[test]
    fn reflection_matches_time_stepping_and_stays_inside() {
        let ws = Aabb::new(Point::new(-3.0, 1.0), Point::new(17.0, 9.0));
        let mut rng = crate::Rng::new(5);
        for _ in 0..40 {
            let r = rng.range(0.2, 2.0);
            let c = Point::new(rng.range(-3.0 + r, 17.0 - r), rng.range(1.0 + r, 9.0 - r));
            let v = Point::new(rng.range(-4.0, 4.0), rng.range(-4.0, 4.0));
            let o = MovingObstacle::new(&spec_bouncing(c, v, r), ws);
            for t in [0.0, 0.37, 3.0, 11.1, 40.0] {
                let exact = o.position(t);
                let brute = stepped(c, v, r, ws, t, 200_000);
                assert!(exact.dist(brute) < 1e-6, "t {t}: {exact:?} vs {brute:?}");
                assert!(ws.inflate(-r + 1e-9).contains(exact));
            }
        }
    }

    #[test]
    fn a_loop_runs_its_waypoints_at_its_speed() {
        let spec = MovingObstacleSpec {
            radius: 0.5,
            center: None,
            velocity: None,
            waypoints: Some(vec![
                Point::new(1.0, 1.0),
                Point::new(4.0, 1.0),
                Point::new(4.0, 5.0),
            ]),
            speed: Some(2.0),
        };
        let o = MovingObstacle::new(
            &spec,
            Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0)),
        );
        // Legs 3, 4, 5: total 12 m, 6 s per lap.
        let cases = [
            (0.0, (1.0, 1.0)),
            (1.0, (3.0, 1.0)),
            (2.5, (4.0, 3.0)),
            (4.75, (2.5, 3.0)),
            (6.0, (1.0, 1.0)),
            (7.0, (3.0, 1.0)),
        ];
        for (t, (x, y)) in cases {
            assert!(
                o.position(t).dist(Point::new(x, y)) < 1e-12,
                "t {t}: {:?}",
                o.position(t)
            );
        }
        // Never faster than the stated speed.
        let mut t = 0.0;
        while t < 13.0 {
            assert!(o.position(t).dist(o.position(t + 0.01)) <= 2.0 * 0.01 + 1e-12);
            t += 0.01;
        }
    }
}
