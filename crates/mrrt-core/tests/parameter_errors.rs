//! The one-line messages a bad planner name, preset, parameter or path gives, word for word
//! (the CLI prints them and Python raises them), and the variant and field each carries.

use mrrt_core::dynamic::SimError;
use mrrt_core::params::ParameterError;
use mrrt_core::registry;
use mrrt_core::scenarios::{dynamic_scenario, Builtin};
use mrrt_core::wsn::WsnError;
use mrrt_core::World;
use serde_json::{json, Map, Value};

fn params(v: Value) -> Map<String, Value> {
    v.as_object().expect("an object").clone()
}

#[test]
fn plan_parameters_are_reported_by_field() {
    let world = World::new(Builtin::by_name("low_density").unwrap().generate(0)).unwrap();
    let cases = [
        ("rrt*", json!({}), "planner", "planner: unknown planner \"rrt*\"; known: rrt, mrrt, rrt_connect, rrt_star, informed_rrt_star, visibility"),
        ("rrt", json!({"d_free_init": 5.0}), "d_free_init", "d_free_init: unknown parameter for rrt; known: step, goal_bias, connect, max_iterations, time_limit, prune, tighten, escape, smoothing, repair, turn_margin, clearance, preferred_clearance, clearance_weight, goal_radius, goal_yaw_tolerance, min_turn_radius"),
        ("visibility", json!({"prune": true}), "prune", "prune: unknown parameter for visibility; known: time_limit, clearance, goal_radius, min_turn_radius"),
        ("mrrt", json!({"step": -1.0}), "step", "step: must be in [0.000001, 1000000000], got -1"),
        ("mrrt", json!({"max_iterations": 1.5}), "max_iterations", "max_iterations: expected a whole number >= 0, got 1.5"),
        ("mrrt", json!({"time_limit": "1e400"}), "time_limit", "time_limit: must be a finite number, got inf"),
        ("mrrt", json!({"smoothing": "spline"}), "smoothing", "smoothing: expected one of: none paper optimal, got \"spline\""),
        ("mrrt", json!({"d_free_init": "wide"}), "d_free_init", "d_free_init: expected float (metres) or \"density\", got \"wide\""),
        ("mrrt", json!({"preset": "fastest"}), "preset", "preset: unknown preset \"fastest\"; known: default, paper"),
        ("mrrt", json!({"preset": 3}), "preset", "preset: expected a preset name, got 3"),
        ("rrt", json!({"preset": "paper"}), "preset", "preset: rrt has no presets"),
    ];
    for (planner, p, field, message) in cases {
        let e = registry::plan(&world, planner, 0, &params(p)).unwrap_err();
        assert_eq!(e.to_string(), message);
        assert_eq!(e.name(), field, "{message}");
    }
    let s = world.scenario();
    let e = registry::smooth_path(&world, &[s.start, s.goal], &params(json!({"step": 3.0})));
    assert_eq!(
        e.unwrap_err().to_string(),
        "step: unknown parameter; known: prune, tighten, escape, smoothing, repair, turn_margin, clearance, preferred_clearance, clearance_weight, goal_radius, goal_yaw_tolerance, min_turn_radius"
    );
    let e = registry::smooth_path(&world, &[s.start], &Map::new()).unwrap_err();
    assert_eq!(
        e,
        ParameterError::InvalidPath {
            problem: "needs at least two points, all finite"
        }
    );
    assert_eq!(e.to_string(), "path: needs at least two points, all finite");
}

#[test]
fn tool_parameters_name_the_tool_and_its_own() {
    let wsn = Builtin::by_name("wsn").unwrap().generate(0);
    match registry::wsn_mission(&wsn, &params(json!({"foo": 1}))) {
        Err(WsnError::Parameter(e)) => assert_eq!(
            e.to_string(),
            "foo: unknown parameter for wsn; known: candidate_spacing, raster_cell, turn_weight, speed, time_step, wall_time_s, wall_time_per_number_us, max_trajectory_numbers, extra_margin, priority, seed and the M-RRT parameters ('mrrt params mrrt')"
        ),
        other => panic!("{other:?}"),
    }
    let moving = dynamic_scenario("low_density", 3, 1.0, 0).unwrap();
    match registry::simulate(&moving, "rrt_connect", 1, &params(json!({"foo": 1}))) {
        Err(SimError::Parameter(e)) => {
            let text = e.to_string();
            assert!(text.starts_with("foo: unknown parameter for rrt_connect; known: step, max_iterations, time_limit, steering, prune, tighten, escape, smoothing, repair, turn_margin, clearance, preferred_clearance, clearance_weight, goal_radius, goal_yaw_tolerance, min_turn_radius; simulation: control_hz, horizon_s, "), "{text}");
        }
        other => panic!("{other:?}"),
    }
    match registry::simulate(&moving, "visibility", 1, &Map::new()) {
        Err(SimError::Parameter(e)) => assert_eq!(
            e.to_string(),
            "planner: simulate replans with a sampling planner: mrrt or rrt (or rrt_connect, rrt_star)"
        ),
        other => panic!("{other:?}"),
    }
}
