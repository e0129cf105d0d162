//! Collision queries in time: the node's disk at time t against each moving obstacle's disk at
//! the same t (never against the area an obstacle sweeps).

use super::motion::MovingObstacle;
use super::path_table::PathTable;
use crate::geometry::{Point, Real};

/// A gap below this counts as a conflict (it also bounds the number of steps the
/// conservative advancement of [`first_conflict`] takes).
pub const GAP_EPS: Real = 1e-3;

/// A path driven in time: the node waits at arc length `s0` until `depart`, then drives the
/// sampled path at `speed` to its end, where it arrives (and the run ends).
#[derive(Clone, Copy, Debug)]
pub struct TimedPath<'a> {
    /// The path.
    pub table: &'a PathTable,
    /// Arc length at `depart`, metres.
    pub s0: Real,
    /// When the node leaves `s0`, seconds.
    pub depart: Real,
    /// Speed, m/s.
    pub speed: Real,
}

impl TimedPath<'_> {
    /// Where the node is at time `t` (on the sampled polyline, which is within
    /// `table.slack` of the exact path).
    pub fn position(&self, t: Real) -> Point {
        let s = self.s0 + self.speed * (t - self.depart).max(0.0);
        self.table.at(s)
    }
}

/// How the margin kept around a predicted obstacle grows with prediction time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// Margin at prediction time 0, metres.
    pub base: Real,
    /// Growth, metres per second of prediction.
    pub growth: Real,
}

impl Margin {
    /// The margin `dt` seconds ahead.
    pub fn at(&self, dt: Real) -> Real {
        self.base + self.growth * dt.max(0.0)
    }
}

/// A predicted conflict.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conflict {
    /// Index of the moving obstacle.
    pub obstacle: usize,
    /// When, seconds.
    pub t: Real,
    /// Where the node would be then.
    pub at: Point,
}

/// Clearance between the node's disk at `p` and obstacle `o`'s disk at time `t` (negative when
/// they overlap), metres.
pub fn clearance(p: Point, robot_radius: Real, o: &MovingObstacle, t: Real) -> Real {
    p.dist(o.position(t)) - robot_radius - o.radius
}

/// The obstacles whose disks overlap the node's disk at `p` at time `t`.
pub fn overlapping(
    p: Point,
    robot_radius: Real,
    obstacles: &[MovingObstacle],
    t: Real,
) -> Vec<usize> {
    (0..obstacles.len())
        .filter(|&j| clearance(p, robot_radius, &obstacles[j], t) < 0.0)
        .collect()
}

/// The first time in `[now, now + horizon]` (for an obstacle that does not move: any time), and
/// before the node reaches the end of the path (where the run ends), at which the node driving `path` comes within the
/// margin of a moving obstacle (clearance at most `margin.at(t - now)` plus the table's chord
/// slack), if any.
///
/// Conservative advancement, exact up to [`GAP_EPS`]: the gap
/// `g(t) = |P(t) − O_j(t)| − (r + r_j + slack + margin(t − now))` changes at most at rate
/// `v + v_j + growth` (the node moves at most v, the obstacle at most its `max_speed`, the
/// margin grows at `growth`), so no conflict can start within `g / rate` of a time with gap
/// `g`; the query steps by exactly that, and reports a conflict where the gap is `<= GAP_EPS`.
/// Each obstacle takes O(log) steps when it stays far and at most
/// `horizon · rate / GAP_EPS` when it glides along the margin.
pub fn first_conflict(
    path: &TimedPath<'_>,
    robot_radius: Real,
    obstacles: &[MovingObstacle],
    now: Real,
    horizon: Real,
    margin: Margin,
) -> Option<Conflict> {
    let arrive = if path.speed > 0.0 {
        path.depart.max(now) + (path.table.length() - path.s0).max(0.0) / path.speed
    } else {
        Real::INFINITY
    };
    let mut first: Option<Conflict> = None;
    for (j, o) in obstacles.iter().enumerate() {
        // An obstacle that does not move is predicted exactly: the whole rest of the path, and
        // no growth of the margin.
        // The run ends on arrival: nothing after it counts.
        let (end, growth) = if o.max_speed == 0.0 {
            (arrive.min(now + 1e7), 0.0)
        } else {
            ((now + horizon).min(arrive), margin.growth)
        };
        let m = Margin {
            base: margin.base,
            growth,
        };
        let rate = path.speed + o.max_speed + growth;
        let radii = robot_radius + o.radius + path.table.slack;
        let stop = first.map_or(end, |c| c.t.min(end));
        let mut t = now;
        loop {
            let p = path.position(t);
            let gap = p.dist(o.position(t)) - radii - m.at(t - now);
            if gap <= GAP_EPS {
                first = Some(Conflict {
                    obstacle: j,
                    t,
                    at: p,
                });
                break;
            }
            if rate <= 0.0 {
                break;
            }
            // No conflict before t + (gap - GAP_EPS) / rate; stepping there is still safe.
            let step = (gap - GAP_EPS * 0.5) / rate;
            if t >= stop {
                break;
            }
            t = (t + step).min(stop);
        }
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Piece;
    use crate::world::MovingObstacleSpec;
    use crate::{Aabb, QuadBezier};

    fn world() -> Aabb {
        Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0))
    }

    #[test]
    fn in_time_check_agrees_with_dense_sampling() {
        let mut rng = crate::Rng::new(11);
        let pieces = vec![
            Piece::Line {
                a: Point::new(1.0, 1.0),
                b: Point::new(8.0, 1.0),
            },
            Piece::QuadBezier(QuadBezier::new(
                Point::new(8.0, 1.0),
                Point::new(10.0, 1.0),
                Point::new(10.0, 3.0),
            )),
            Piece::Line {
                a: Point::new(10.0, 3.0),
                b: Point::new(10.0, 15.0),
            },
        ];
        let table = PathTable::new(&pieces, 0.05);
        let margin = Margin {
            base: 0.2,
            growth: 0.1,
        };
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..300 {
            let r = rng.range(0.2, 1.0);
            let path = TimedPath {
                table: &table,
                s0: rng.range(0.0, 5.0),
                depart: rng.range(0.0, 1.0),
                speed: 1.0,
            };
            let now = 0.3;
            let horizon = 4.0;
            let v = Point::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
            // Half the obstacles aimed near where the node will be at a random time.
            let c = if rng.unit() < 0.5 {
                let tau = rng.range(now, now + horizon);
                path.position(tau) - v * tau
                    + Point::new(rng.range(-1.5, 1.5), rng.range(-1.5, 1.5))
            } else {
                Point::new(rng.range(0.0, 20.0), rng.range(0.0, 20.0))
            };
            let spec = MovingObstacleSpec {
                radius: r,
                center: Some(Point::new(c.x.clamp(r, 20.0 - r), c.y.clamp(r, 20.0 - r))),
                velocity: Some(v),
                waypoints: None,
                speed: None,
            };
            let obs = vec![MovingObstacle::new(&spec, world())];
            let got = first_conflict(&path, 0.2, &obs, now, horizon, margin);
            // Brute force: 1 ms steps, the same gap without the conservative step.
            let mut brute = None;
            let mut t = now;
            while t <= now + horizon {
                let g = path.position(t).dist(obs[0].position(t))
                    - (0.2 + r + table.slack + margin.at(t - now));
                if g <= 0.0 {
                    brute = Some(t);
                    break;
                }
                t += 1e-3;
            }
            match (got, brute) {
                (Some(c), Some(b)) => {
                    hits += 1;
                    // Reported no later than the true first contact, and not much earlier
                    // (the GAP_EPS band is crossed in at most GAP_EPS / (relative speed)).
                    assert!(c.t <= b + 1e-9, "late: {} vs {b}", c.t);
                    let g = path.position(c.t).dist(obs[0].position(c.t))
                        - (0.2 + r + table.slack + margin.at(c.t - now));
                    assert!(g <= GAP_EPS, "reported a conflict with gap {g}");
                }
                (None, None) => misses += 1,
                (None, Some(b)) => panic!("missed the conflict at {b}"),
                (Some(c), None) => {
                    // Only inside the GAP_EPS band.
                    let g = path.position(c.t).dist(obs[0].position(c.t))
                        - (0.2 + r + table.slack + margin.at(c.t - now));
                    assert!(g <= GAP_EPS && g > -1e-9, "spurious conflict, gap {g}");
                }
            }
        }
        assert!(hits > 50 && misses > 50, "hits {hits} misses {misses}");
    }
}
