//! The closed loop of issue 4: tracking, replanning among moving obstacles, and an
//! independent brute-force judge of every logged run.

use mrrt_core::api;
use mrrt_core::dynamic::{simulate, tracker, PathTable, SimLog, SimOutcome, Tracker};
use mrrt_core::geometry::{Point, Real};
use mrrt_core::scenarios::PaperMap;
use mrrt_core::world::{MovingObstacleSpec, ObstacleSpec, RobotSpec, SCENARIO_FORMAT};
use mrrt_core::{Scenario, World};
use proptest::prelude::*;
use serde_json::{json, Map, Value};

/// The cross-track tolerance the tracker meets on curvature-feasible plans (smoothed with
/// R_min · 1.25, the simulation's default headroom), at 10 Hz and v = 1 m/s.
const TRACK_TOLERANCE: Real = 0.05;

fn params(v: Value) -> Map<String, Value> {
    v.as_object().cloned().unwrap_or_default()
}

fn scenario(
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
    }
}

fn bouncing(c: (Real, Real), v: (Real, Real), r: Real) -> MovingObstacleSpec {
    MovingObstacleSpec {
        radius: r,
        center: Some(Point::new(c.0, c.1)),
        velocity: Some(Point::new(v.0, v.1)),
        waypoints: None,
        speed: None,
    }
}

#[test]
fn tracker_stays_within_tolerance_and_u_max_on_feasible_paper_plans() {
    let mut checked = 0;
    let mut worst: Real = 0.0;
    for (map, seeds) in [(PaperMap::LOW_DENSITY, 0..8), (PaperMap::HUNDRED, 0..8)] {
        for seed in seeds {
            let s = map.generate(seed);
            let world = World::new(s.clone()).unwrap();
            let r_min = s.min_turn_radius();
            let res = api::plan(
                &world,
                "mrrt",
                seed,
                &params(json!({"min_turn_radius": r_min * 1.25})),
            )
            .unwrap();
            if !res.curvature_ok {
                continue;
            }
            let u_max = 1.0 / r_min;
            let tr = Tracker {
                speed: 1.0,
                max_angular_speed: u_max,
                dt: 0.1,
                gain: 1.5,
            };
            let table = PathTable::new(&res.pieces, 0.05);
            let f = tracker::follow(&table, &tr, 1000.0);
            assert!(
                f.samples.iter().all(|x| x.u.abs() <= u_max),
                "U_max exceeded"
            );
            // The control steps and, between them, the exact arcs: measure the distance to the
            // path densely (10 points per step).
            let mut dense: Real = 0.0;
            for w in f.samples.windows(2) {
                let pose = tracker::Pose {
                    p: Point::new(w[0].x, w[0].y),
                    theta: w[0].theta,
                };
                for i in 0..10 {
                    let q = pose.step(1.0, w[0].u, 0.01 * i as Real).p;
                    let d = table
                        .p
                        .windows(2)
                        .map(|sgm| mrrt_core::Segment::new(sgm[0], sgm[1]).dist_to_point(q));
                    dense = dense.max(d.fold(Real::INFINITY, Real::min));
                }
            }
            assert!(
                dense <= TRACK_TOLERANCE,
                "map {} seed {seed}: off the path by {dense}",
                map.obstacles
            );
            let last = f.samples.last().unwrap();
            assert!(Point::new(last.x, last.y).dist(s.goal) < 0.3);
            worst = worst.max(dense);
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} feasible plans");
    eprintln!("worst cross-track {worst:.4} m over {checked} plans");
}

#[test]
fn with_still_obstacles_the_static_plan_is_driven_without_replanning() {
    let moving = vec![
        bouncing((12.0, 10.2), (0.0, 0.0), 1.0),
        bouncing((22.0, 9.5), (0.0, 0.0), 0.8),
        bouncing((30.0, 14.0), (0.0, 0.0), 1.5),
    ];
    let s = scenario(
        [0.0, 0.0, 40.0, 20.0],
        Point::new(2.0, 10.0),
        Point::new(38.0, 10.0),
        vec![(Point::new(6.0, 6.0), 1.0)],
        moving,
    );
    let log = simulate(&s, "mrrt", 3, &Map::new()).unwrap();
    assert_eq!(log.outcome, SimOutcome::Reached);
    assert!(log.replans.is_empty(), "{:?}", log.replans);
    assert_eq!(log.plans.len(), 1);
    assert!(log.contacts.is_empty() && log.min_clearance > 0.0);
    // It drove that plan: every sample near it.
    let table = PathTable::new(&log.plans[0].pieces, 0.05);
    for x in &log.samples {
        let q = Point::new(x.x, x.y);
        let pr = table.project(q, 0.0, table.length());
        assert!(
            pr.point.dist(q) <= TRACK_TOLERANCE + 1e-9,
            "off the plan at t = {}",
            x.t
        );
    }
}

#[test]
fn a_crossing_obstacle_causes_a_replan_before_contact() {
    // The node drives y = 10 from x = 2 at 1 m/s and is at x = 20 at t = 18; the obstacle
    // crosses x = 20 upward at 0.5 m/s, reaching y = 10 at t = 18.
    let moving = vec![bouncing((20.0, 1.0), (0.0, 0.5), 0.6)];
    let s = scenario(
        [0.0, 0.0, 40.0, 20.0],
        Point::new(2.0, 10.0),
        Point::new(38.0, 10.0),
        vec![],
        moving,
    );
    let log = simulate(&s, "mrrt", 1, &Map::new()).unwrap();
    // Without replanning the straight plan would touch it: check the first plan alone.
    let table = PathTable::new(&log.plans[0].pieces, 0.05);
    let obs = mrrt_core::dynamic::MovingObstacle::all(&s);
    let first_touch = (0..4000)
        .map(|i| i as Real * 0.01)
        .find(|&t| table.at(t).dist(obs[0].position(t)) < 0.2 + 0.6);
    let touch = first_touch.expect("the scripted obstacle meets the straight plan");
    assert!(!log.replans.is_empty());
    assert!(
        log.replans[0].t < touch,
        "replanned at {} after contact at {touch}",
        log.replans[0].t
    );
    assert_eq!(log.outcome, SimOutcome::Reached, "{:?}", log.replans);
    assert!(judge(&s, &log).is_empty());
    assert!(
        plans_join_the_state(&log).is_empty(),
        "{:?}",
        plans_join_the_state(&log)
    );
    assert!(log.plans.len() >= 2 && log.contacts.is_empty());
    assert!(log.replans.iter().all(|r| r.latency_s < 0.1));
}

/// The independent judge: obstacle centres recomputed by stepping their motion (1 ms steps,
/// flipping the velocity at the walls), the node's positions from the log, and between two
/// samples the conservative lower bound on the clearance `(d_k + d_{k+1} - (v + v_j) dt) / 2
/// - (r + r_j)`. Returns the avoidable collisions: intervals with a possible contact while
/// the node moved (static obstacles too, with `v` alone).
fn judge(s: &Scenario, log: &SimLog) -> Vec<String> {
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
fn plans_join_the_state(log: &SimLog) -> Vec<String> {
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

fn zero_latency(mut log: SimLog) -> SimLog {
    for r in &mut log.replans {
        r.latency_s = 0.0;
    }
    log.initial_plan_latency_s = 0.0;
    log
}

#[test]
fn same_seed_same_log() {
    let moving = vec![
        bouncing((20.0, 1.0), (0.3, 0.5), 0.6),
        bouncing((30.0, 15.0), (-0.7, -0.2), 0.8),
    ];
    let s = scenario(
        [0.0, 0.0, 40.0, 20.0],
        Point::new(2.0, 10.0),
        Point::new(38.0, 10.0),
        vec![(Point::new(10.0, 10.0), 1.5)],
        moving,
    );
    let a = zero_latency(simulate(&s, "mrrt", 9, &Map::new()).unwrap());
    let b = zero_latency(simulate(&s, "mrrt", 9, &Map::new()).unwrap());
    assert_eq!(a.to_json(), b.to_json());
    let c = zero_latency(simulate(&s, "rrt", 9, &Map::new()).unwrap());
    assert_eq!(
        c.to_json(),
        zero_latency(simulate(&s, "rrt", 9, &Map::new()).unwrap()).to_json()
    );
}

fn small_world() -> impl Strategy<Value = Scenario> {
    let disk = (4.0..26.0f64, 2.0..18.0f64, 0.3..1.5f64);
    let mover = (
        1.0..29.0f64,
        1.0..19.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
        0.3..0.8f64,
        any::<bool>(),
    );
    (
        prop::collection::vec(disk, 0..6),
        prop::collection::vec(mover, 1..7),
    )
        .prop_filter_map("start or goal blocked", |(disks, movers)| {
            let start = Point::new(1.5, 10.0);
            let goal = Point::new(28.5, 10.0);
            let moving = movers
                .into_iter()
                .map(|(x, y, vx, vy, r, looped)| {
                    let c = Point::new(x.clamp(r, 30.0 - r), y.clamp(r, 20.0 - r));
                    if looped {
                        MovingObstacleSpec {
                            radius: r,
                            center: None,
                            velocity: None,
                            waypoints: Some(vec![
                                c,
                                Point::new(
                                    (c.x + 8.0 * vx).clamp(r, 30.0 - r),
                                    (c.y + 8.0 * vy).clamp(r, 20.0 - r),
                                ),
                                Point::new(15.0, (c.y + 5.0).clamp(r, 20.0 - r)),
                            ]),
                            speed: Some(0.2 + vx.abs() * 0.8),
                        }
                    } else {
                        bouncing((c.x, c.y), (vx, vy), r)
                    }
                })
                .filter(|m| {
                    // Nothing starts on the node.
                    let c = m.center.unwrap_or_else(|| m.waypoints.as_ref().unwrap()[0]);
                    c.dist(start) > m.radius + 2.0
                })
                .collect::<Vec<_>>();
            let s = scenario(
                [0.0, 0.0, 30.0, 20.0],
                start,
                goal,
                disks
                    .into_iter()
                    .map(|(x, y, r)| (Point::new(x, y), r))
                    .collect(),
                moving,
            );
            (World::new(s.clone()).is_ok()
                && s.moving_obstacles.iter().all(|m| {
                    m.waypoints
                        .as_ref()
                        .is_none_or(|w| w.iter().any(|p| *p != w[0]))
                }))
            .then_some(s)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn no_avoidable_collision_in_random_dynamic_worlds(s in small_world(), seed in 0u64..1000, rrt in any::<bool>()) {
        let planner = if rrt { "rrt" } else { "mrrt" };
        let log = simulate(&s, planner, seed, &params(json!({"t_max": 120.0}))).unwrap();
        let bad = judge(&s, &log);
        prop_assert!(bad.is_empty(), "{planner} seed {seed}: {:?}; replans {:?}", bad, log.replans);
        let joins = plans_join_the_state(&log);
        prop_assert!(joins.is_empty(), "{planner} seed {seed}: {:?}", joins);
        prop_assert!(log.outcome != SimOutcome::Collision || log.contacts.iter().all(|c| c.unavoidable));
        prop_assert!(log.samples.iter().all(|x| x.u.abs() <= log.max_angular_speed + 1e-12));
    }
}

#[test]
fn bad_moving_obstacles_name_the_field() {
    let base = r#"{"format": "mrrt-scenario/1", "bounds": [0, 0, 20, 10], "start": [1, 1], "goal": [19, 9], "moving_obstacles": [{"center": [5, 5], "radius": 1, "velocity": [1, 0]}, MO]}"#;
    let cases = [
        (
            r#"{"radius": 0.5, "waypoints": [[3, 3], [6, 3]], "speed": 0}"#,
            "moving_obstacles[1].speed: must be > 0",
        ),
        (
            r#"{"radius": 0.5, "waypoints": [[3, 3]], "speed": 1}"#,
            "moving_obstacles[1].waypoints: needs at least 2",
        ),
        (
            r#"{"radius": 0, "center": [3, 3], "velocity": [0, 0]}"#,
            "moving_obstacles[1].radius: must be > 0",
        ),
        (
            r#"{"radius": 1, "center": [0.5, 3], "velocity": [0, 0]}"#,
            "moving_obstacles[1].center: (0.5, 3)",
        ),
        (
            r#"{"radius": 1, "waypoints": [[3, 3], [25, 3]], "speed": 1}"#,
            "moving_obstacles[1].waypoints[1]",
        ),
        (
            r#"{"radius": 1, "center": [3, 3], "speed": 1}"#,
            "moving_obstacles[1]: give either center and velocity",
        ),
        (
            r#"{"radius": 1, "center": [3, 3], "velocity": [1, 0], "colour": "red"}"#,
            "moving_obstacles[1]",
        ),
        (
            r#"{"radius": 0.5, "waypoints": [[3, 3], [3, 3]], "speed": 1}"#,
            "moving_obstacles[1].waypoints: are all the same point",
        ),
    ];
    for (mo, want) in cases {
        let err = Scenario::from_json_str(&base.replace("MO", mo))
            .unwrap_err()
            .to_string();
        assert!(err.starts_with(want), "{mo}: {err}");
    }
    let ok = Scenario::from_json_str(&base.replace(
        "MO",
        r#"{"radius": 0.5, "waypoints": [[3, 3], [6, 3]], "speed": 2}"#,
    ))
    .unwrap();
    // Round trip: the file reads back as it was written, without keys of the other kind.
    let text = serde_json::to_string(&ok).unwrap();
    assert!(!text.contains("null"));
    assert_eq!(Scenario::from_json_str(&text).unwrap(), ok);
    // A moving obstacle on the start at t = 0 is refused by simulate, by name.
    let on_start = Scenario::from_json_str(&base.replace(
        "MO",
        r#"{"radius": 0.5, "center": [1.2, 1.2], "velocity": [1, 0]}"#,
    ))
    .unwrap();
    let e = simulate(&on_start, "mrrt", 0, &Map::new())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("moving_obstacles[1]: overlaps the robot"),
        "{e}"
    );
    let e = simulate(&ok, "mrrt", 0, &params(json!({"horizon_s": -1})))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("horizon_s: must be in"), "{e}");
    let e = simulate(&ok, "visibility", 0, &Map::new())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("planner:"), "{e}");
    let e = simulate(&ok, "mrrt", 0, &params(json!({"bogus": 1})))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bogus: unknown parameter"), "{e}");
}
