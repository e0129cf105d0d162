//! The closed loop (`dynamic::simulate`): tracking within tolerance, still obstacles, a scripted
//! encounter, bad input.

mod dynamic_common;

use dynamic_common::{bouncing, judge, params, plans_join_the_state, scenario};

use mrrt_core::dynamic::{tracker, PathTable, SimOutcome, Tracker};
use mrrt_core::geometry::{Point, Real};
use mrrt_core::registry;
use mrrt_core::registry::simulate;
use mrrt_core::scenarios::PaperMap;
use mrrt_core::{Scenario, World};
use serde_json::{json, Map};

// The cross-track tolerance the tracker meets on curvature-feasible plans (smoothed with
// R_min · 1.25, the simulation's default headroom), at 10 Hz and v = 1 m/s.
use mrrt_core::dynamic::TRACK_TOLERANCE;

#[test]
fn tracker_stays_within_tolerance_and_u_max_on_feasible_paper_plans() {
    let mut checked = 0;
    let mut worst: Real = 0.0;
    for (map, seeds) in [(PaperMap::LOW_DENSITY, 0..8), (PaperMap::HUNDRED, 0..8)] {
        for seed in seeds {
            let s = map.generate(seed);
            let world = World::new(s.clone()).unwrap();
            let r_min = s.min_turn_radius();
            let res = registry::plan(
                &world,
                "mrrt",
                seed,
                &params(json!({"min_turn_radius": r_min * 1.25})),
            )
            .unwrap();
            if !res.path.curvature_ok {
                continue;
            }
            let u_max = 1.0 / r_min;
            let tr = Tracker {
                speed: 1.0,
                max_angular_speed: u_max,
                dt: 0.1,
                gain: 1.5,
            };
            let table = PathTable::new(&res.path.pieces, 0.05);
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
    // At a slower control rate the margin grows with the motion between steps: still no
    // possible contact between samples.
    for hz in [4.0, 2.0] {
        let slow = simulate(&s, "mrrt", 1, &params(json!({"control_hz": hz}))).unwrap();
        assert_eq!(slow.outcome, SimOutcome::Reached);
        assert!(
            judge(&s, &slow).is_empty(),
            "{hz} Hz: {:?}",
            judge(&s, &slow)
        );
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

#[test]
fn an_obstacle_ramming_a_stopped_node_is_unavoidable_not_a_collision() {
    // A corridor 4 m high and a disk of radius 1.5 coming head-on along it: no way round, so the
    // node stops (it may not back up) and is rammed.
    let moving = vec![bouncing((25.0, 2.0), (-1.0, 0.0), 1.5)];
    let s = scenario(
        [0.0, 0.0, 40.0, 4.0],
        Point::new(2.0, 2.0),
        Point::new(38.0, 2.0),
        vec![],
        moving,
    );
    let log = simulate(&s, "mrrt", 2, &params(json!({"t_max": 40.0}))).unwrap();
    assert_ne!(log.outcome, SimOutcome::Collision, "{:?}", log.contacts);
    assert!(!log.contacts.is_empty() && log.contacts.iter().all(|c| c.unavoidable));
    assert!(!log.stops.is_empty());
    // Each contact falls inside a stop.
    for c in &log.contacts {
        assert!(
            log.stops.iter().any(|st| st[0] <= c.t && c.t <= st[1]),
            "contact at {} outside every stop {:?}",
            c.t,
            log.stops
        );
    }
    assert!(judge(&s, &log).is_empty(), "{:?}", judge(&s, &log));
}
