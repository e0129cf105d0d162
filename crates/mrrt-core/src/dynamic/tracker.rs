//! Driving a path with the unicycle of Eq. 9: `x' = v cos θ`, `y' = v sin θ`, `θ' = u`,
//! `|u| <= U_max` (so the turning radius is at least `R_min = v / U_max`, Eq. 10).
//!
//! Control law (path following, one control per fixed step, held constant over it):
//! `u = v κ(s* + v Δt / 2) − 2ω e_θ − (ω² / v) e_y`, clipped to `±U_max`: curvature
//! feed-forward (taken half a step ahead, the mean over the step) plus feedback on the heading
//! error `e_θ` and the cross-track error `e_y`, which for small errors is a critically damped
//! second-order system of natural frequency `ω`. The unicycle is integrated exactly over the
//! step (a circular arc of radius `v / u`, or a straight line).

use super::path_table::{PathTable, Projection};
use crate::geometry::{Point, Real};
use serde::Serialize;

/// The node's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position, metres.
    pub p: Point,
    /// Heading, radians.
    pub theta: Real,
}

impl Pose {
    /// The exact motion of the unicycle over `dt` seconds at speed `v` and angular speed `u`.
    pub fn step(&self, v: Real, u: Real, dt: Real) -> Pose {
        let th1 = self.theta + u * dt;
        let d = if (u * dt).abs() > 1e-9 {
            let r = v / u;
            Point::new(
                r * (th1.sin() - self.theta.sin()),
                -r * (th1.cos() - self.theta.cos()),
            )
        } else {
            // Second order in u dt: the chord of the (almost straight) arc.
            let mid = self.theta + 0.5 * u * dt;
            Point::new(mid.cos(), mid.sin()) * (v * dt)
        };
        Pose {
            p: self.p + d,
            theta: th1,
        }
    }
}

/// One recorded control step: the state at `t` and the angular speed applied from `t`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Time, seconds.
    pub t: Real,
    /// x, metres.
    pub x: Real,
    /// y, metres.
    pub y: Real,
    /// Heading, radians.
    pub theta: Real,
    /// Angular speed applied over the next step, rad/s.
    pub u: Real,
}

/// The path-following controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracker {
    /// Forward speed v, m/s.
    pub speed: Real,
    /// U_max, rad/s.
    pub max_angular_speed: Real,
    /// Control period, seconds.
    pub dt: Real,
    /// Natural frequency ω of the error dynamics, rad/s.
    pub gain: Real,
}

fn wrap(a: Real) -> Real {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

impl Tracker {
    /// The control for `pose` on `table`, looking for the closest point within a window
    /// around the arc length `s_hint` reached before; returns `u` and the projection.
    pub fn control(&self, table: &PathTable, pose: &Pose, s_hint: Real) -> (Real, Projection) {
        let v = self.speed;
        let reach = 2.0 * v * self.dt + 0.5;
        let pr = table.project(pose.p, s_hint - 0.5, s_hint + reach);
        let kappa = table.curvature_at(pr.s + 0.5 * v * self.dt);
        let e_theta = wrap(pose.theta - pr.heading);
        let w = self.gain;
        let u = v * kappa - 2.0 * w * e_theta - (w * w / v.max(1e-9)) * pr.cross_track;
        let u_max = self.max_angular_speed;
        (u.clamp(-u_max, u_max), pr)
    }
}

/// What [`follow`] returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Followed {
    /// The trajectory, one sample per control step.
    pub samples: Vec<Sample>,
    /// Largest |cross-track error| seen at a control step, metres.
    pub max_cross_track: Real,
}

/// Drive `table` from its start with the path's initial heading until the end (within
/// `2 v dt` of the last point, or past it), at most `t_max` seconds.
pub fn follow(table: &PathTable, tracker: &Tracker, t_max: Real) -> Followed {
    let mut pose = Pose {
        p: table.p[0],
        theta: table.heading[0],
    };
    let (mut t, mut s, mut worst) = (0.0, 0.0, 0.0_f64);
    let mut samples = Vec::new();
    let end = table.length();
    while t <= t_max {
        let (u, pr) = tracker.control(table, &pose, s);
        s = pr.s;
        worst = worst.max(pr.cross_track.abs());
        samples.push(Sample {
            t,
            x: pose.p.x,
            y: pose.p.y,
            theta: pose.theta,
            u,
        });
        if end - s <= 2.0 * tracker.speed * tracker.dt {
            break;
        }
        pose = pose.step(tracker.speed, u, tracker.dt);
        t += tracker.dt;
    }
    Followed {
        samples,
        max_cross_track: worst,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_the_exact_arc() {
        let p = Pose {
            p: Point::new(0.0, 0.0),
            theta: 0.0,
        };
        // A quarter circle of radius 2 at v = 1: u = 0.5, t = π.
        let q = p.step(1.0, 0.5, std::f64::consts::PI);
        assert!(q.p.dist(Point::new(2.0, 2.0)) < 1e-12, "{q:?}");
        // Many small steps land on the same point.
        let mut r = p;
        for _ in 0..1000 {
            r = r.step(1.0, 0.5, std::f64::consts::PI / 1000.0);
        }
        assert!(r.p.dist(q.p) < 1e-9);
    }
}
