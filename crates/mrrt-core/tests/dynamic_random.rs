//! Closed-loop runs on random small dynamic worlds, judged by the independent brute-force
//! check of `dynamic_common` (not the simulation's own fast path); determinism.

mod dynamic_common;

use dynamic_common::{bouncing, judge, params, plans_join_the_state, scenario, zero_latency};
use mrrt_core::dynamic::SimOutcome;
use mrrt_core::geometry::Point;
use mrrt_core::registry::simulate;
use mrrt_core::world::MovingObstacleSpec;
use mrrt_core::Scenario;
use mrrt_core::World;
use proptest::prelude::*;
use serde_json::{json, Map};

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
