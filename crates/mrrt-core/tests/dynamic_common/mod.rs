//! Helpers of the closed-loop tests: small scenarios and the independent judge of a log.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use mrrt_core::dynamic::SimLog;
use mrrt_core::geometry::{Point, Real};
use mrrt_core::world::{MovingObstacleSpec, ObstacleSpec, RobotSpec, SCENARIO_FORMAT};
use mrrt_core::{Scenario, World};
use serde_json::{Map, Value};

pub fn params(v: Value) -> Map<String, Value> {
    v.as_object().cloned().unwrap_or_default()
}

pub fn scenario(
    bounds: [Real; 4],
    start: Point,
    goal: Point,
    obstacles: Vec<(Point, Real)>,
    moving: Vec<MovingObstacleSpec>,
) -> Scenario {
    Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds,
        robot: Some(RobotSpec {
            radius: 0.2,
            speed: Some(1.0),
            max_angular_speed: None,
            min_turn_radius: None,
        }),
        obstacles: obstacles
            .into_iter()
            .map(|(center, radius)| ObstacleSpec::Circle { center, radius })
            .collect(),
        static_nodes: None,
        mobile_nodes: None,
        start,
        goal,
        moving_obstacles: moving,
        grid: None,
        polygons: None,
        failures: None,
        start_yaw: None,
        goal_yaw: None,
    }
}

pub fn bouncing(c: (Real, Real), v: (Real, Real), r: Real) -> MovingObstacleSpec {
    MovingObstacleSpec {
        radius: r,
        center: Some(Point::new(c.0, c.1)),
        velocity: Some(Point::new(v.0, v.1)),
        waypoints: None,
        speed: None,
    }
}

/// The independent judge: obstacle centres recomputed by stepping their motion (1 ms steps,
/// flipping the velocity at the walls), the node's positions from the log, and between two
/// samples the conservative lower bound on the clearance `(d_k + d_{k+1} - (v + v_j) dt) / 2
/// - (r + r_j)`. Returns the avoidable collisions: intervals with a possible contact while
/// the node moved (static obstacles too, with `v` alone).
pub fn judge(s: &Scenario, log: &SimLog) -> Vec<String> {
    let rr = s.robot_radius();
    let [x0, y0, x1, y1] = s.bounds;
    let mut bad = Vec::new();
    let stepped = |m: &MovingObstacleSpec, t: Real| -> Point {
        if let Some(w) = &m.waypoints {
            // Walk the loop leg by leg.
            let mut pts = w.clone();
            pts.push(w[0]);
            let total: Real = pts.windows(2).map(|p| p[0].dist(p[1])).sum();
            let mut d = (m.speed.unwrap() * t) % total;
            for p in pts.windows(2) {
                let l = p[0].dist(p[1]);
                if d <= l {
                    return p[0] + (p[1] - p[0]) * (if l > 0.0 { d / l } else { 0.0 });
                }
                d -= l;
            }
            return w[0];
        }
        let (mut p, mut v) = (m.center.unwrap(), m.velocity.unwrap());
        let r = m.radius;
        let n = (t / 1e-3).round() as usize;
        let h = if n > 0 { t / n as Real } else { 0.0 };
        for _ in 0..n {
            p += v * h;
            for (c, vc, lo, hi) in [
                (&mut p.x, &mut v.x, x0 + r, x1 - r),
                (&mut p.y, &mut v.y, y0 + r, y1 - r),
            ] {
                if *c < lo {
                    *c = 2.0 * lo - *c;
                    *vc = -*vc;
                }
                if *c > hi {
                    *c = 2.0 * hi - *c;
                    *vc = -*vc;
                }
            }
        }
        p
    };
    let v = log.speed;
    let static_disks: Vec<(Point, Real)> = World::new(s.clone())
        .unwrap()
        .inflated_disks()
        .iter()
        .map(|d| (d.center, d.radius))
        .collect();
    let pos: Vec<Point> = log.samples.iter().map(|x| Point::new(x.x, x.y)).collect();
    for (j, m) in s.moving_obstacles.iter().enumerate() {
        let vj = m.max_speed();
        let op: Vec<Point> = log.samples.iter().map(|x| stepped(m, x.t)).collect();
        for k in 0..pos.len().saturating_sub(1) {
            let dt = log.samples[k + 1].t - log.samples[k].t;
            let moved = pos[k] != pos[k + 1];
            let lb = (pos[k].dist(op[k]) + pos[k + 1].dist(op[k + 1]) - (v + vj) * dt) / 2.0
                - (rr + m.radius);
            if lb < 0.0 && moved {
                bad.push(format!(
                    "moving_obstacles[{j}] at t = {}: bound {lb}",
                    log.samples[k].t
                ));
            }
        }
    }
    for k in 0..pos.len().saturating_sub(1) {
        let dt = log.samples[k + 1].t - log.samples[k].t;
        for &(c, r) in &static_disks {
            let lb = (pos[k].dist(c) + pos[k + 1].dist(c) - v * dt) / 2.0 - r;
            if lb < -1e-9 {
                bad.push(format!(
                    "static disk at {c:?} at t = {}: bound {lb}",
                    log.samples[k].t
                ));
            }
        }
        for p in [pos[k], pos[k + 1]] {
            if p.x < x0 + rr || p.x > x1 - rr || p.y < y0 + rr || p.y > y1 - rr {
                bad.push(format!("outside the bounds at t = {}", log.samples[k].t));
            }
        }
    }
    bad
}

/// Every plan in force leaves from the node's state at its time (same point, tangent to the
/// heading) and bends no tighter than R_min (exact piece curvatures, not the planner's word).
pub fn plans_join_the_state(log: &SimLog) -> Vec<String> {
    let mut bad = Vec::new();
    for p in &log.plans {
        let k = (p.t / log.dt).round() as usize;
        let x = &log.samples[k];
        let first = &p.pieces[0];
        let tan = first.start_tangent().unwrap();
        let dth = (tan.y.atan2(tan.x) - x.theta + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        if first.start().dist(Point::new(x.x, x.y)) > 1e-9 || dth.abs() > 1e-6 {
            bad.push(format!(
                "plan at t = {} does not leave from the state (heading off by {dth})",
                p.t
            ));
        }
        for w in p.pieces.windows(2) {
            if w[0].end().dist(w[1].start()) > 1e-9 {
                bad.push(format!("plan at t = {}: pieces do not join", p.t));
            }
        }
        let kmax = p
            .pieces
            .iter()
            .map(|q| q.max_curvature())
            .fold(0.0, Real::max);
        if kmax > (1.0 + 1e-9) / log.min_turn_radius {
            bad.push(format!("plan at t = {}: curvature {kmax} > 1/R_min", p.t));
        }
    }
    bad
}

pub fn zero_latency(mut log: SimLog) -> SimLog {
    for r in &mut log.replans {
        r.latency_s = 0.0;
        r.planner_s = 0.0;
    }
    log.initial_plan_latency_s = 0.0;
    log
}
