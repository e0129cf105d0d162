//! Behaviour pinned by a golden file: every planner's status, length, piece count and search
//! statistics on the built-in scenarios (the paper's maps, the hard families, the default
//! world), and the closed-loop and sensor-network defaults, for seeds 0-19. Any change to what
//! a plan returns fails this test until the file is regenerated on purpose:
//!
//! `MRRT_BLESS=1 cargo test -p mrrt-core --test golden`
//!
//! Lengths are compared to 1e-12 (relative); counts and statuses exactly.

use mrrt_core::registry;
use mrrt_core::registry::simulate;
use mrrt_core::scenarios::{default_scenario, Builtin};
use mrrt_core::world::{Scenario, World};
use serde_json::{json, Map, Value};
use std::path::PathBuf;

const SEEDS: u64 = 20;

const MAPS: [&str; 11] = [
    "low_density",
    "hundred",
    "series1",
    "series2",
    "series3",
    "series4",
    "series5",
    "walls",
    "dense200",
    "dense400",
    "trap",
];

/// Planner name and parameters (the presets a user reaches first).
fn planners() -> Vec<(&'static str, &'static str, Map<String, Value>)> {
    let params = |v: Value| v.as_object().cloned().unwrap_or_default();
    vec![
        ("rrt", "rrt", Map::new()),
        ("mrrt", "mrrt", Map::new()),
        ("mrrt_paper", "mrrt", params(json!({"preset": "paper"}))),
        ("rrt_connect", "rrt_connect", Map::new()),
        (
            "rrt_star",
            "rrt_star",
            params(json!({"max_iterations": 1500})),
        ),
        (
            "informed_rrt_star",
            "informed_rrt_star",
            params(json!({"max_iterations": 1500})),
        ),
        ("visibility", "visibility", Map::new()),
    ]
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn plan_row(world: &World, label: &str, planner: &str, seed: u64, p: &Map<String, Value>) -> Value {
    let r = registry::plan(world, planner, seed, p).expect("valid parameters");
    json!({
        "planner": label,
        "status": serde_json::to_value(r.status).expect("status"),
        "length": num(r.path.length),
        "pieces": r.path.pieces.len(),
        "raw_points": r.raw_path.len(),
        "pruned_points": r.path.polyline.len(),
        "iterations": r.stats.iterations,
        "tree_nodes": r.stats.tree_nodes,
        "rounds": r.stats.rounds,
        "collision_checks": r.stats.collision_checks,
        "curvature_ok": r.path.curvature_ok,
    })
}

fn plans_on(name: &str, scenario: Scenario, seed: u64) -> Vec<Value> {
    let world = World::new(scenario).expect("a built-in scenario is valid");
    planners()
        .iter()
        .map(|(label, planner, p)| {
            let mut row = plan_row(&world, label, planner, seed, p);
            row["map"] = json!(name);
            row["seed"] = json!(seed);
            row
        })
        .collect()
}

fn compute() -> Value {
    let mut plans = Vec::new();
    for seed in 0..SEEDS {
        plans.extend(plans_on("default", default_scenario(), seed));
        for name in MAPS {
            let b = Builtin::by_name(name).expect("a built-in map");
            plans.extend(plans_on(name, b.generate(seed), seed));
        }
    }
    let dynamic: Vec<Value> = (0..SEEDS)
        .map(|seed| {
            let s = Builtin::by_name("dynamic").expect("map").generate(seed);
            let log = simulate(&s, "mrrt", seed, &Map::new()).expect("valid");
            json!({
                "seed": seed,
                "outcome": serde_json::to_value(log.outcome).expect("outcome"),
                "driven_length": num(log.driven_length),
                "time_to_goal": log.time_to_goal.map_or(Value::Null, num),
                "replans": log.replans.len(),
                "samples": log.samples.len(),
                "contacts": log.contacts.len(),
                "stops": log.stops.len(),
                "min_clearance": num(log.min_clearance),
            })
        })
        .collect();
    let wsn: Vec<Value> = (0..SEEDS)
        .map(|seed| {
            let s = Builtin::by_name("wsn").expect("map").generate(seed);
            let r = registry::wsn_mission(&s, &Map::new()).expect("valid");
            json!({
                "seed": seed,
                "coverage_after_failure": num(r.coverage_after_failure),
                "coverage_after_repair": num(r.coverage_after_repair),
                "assignment": r.assignment,
                "total_length": num(r.total_length),
                "total_energy": num(r.total_energy),
                "makespan": num(r.makespan),
                "trajectory_points": r.trajectories.iter().map(Vec::len).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({"plans": plans, "dynamic": dynamic, "wsn": wsn})
}

fn golden_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden.json")
}

/// Where `got` and `want` differ: numbers beyond 1e-12 relative, anything else exactly.
fn differences(path: &str, got: &Value, want: &Value, out: &mut Vec<String>) {
    match (got, want) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if (a - b).abs() > 1e-12 * a.abs().max(b.abs()).max(1.0) {
                out.push(format!("{path}: {a} != golden {b}"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                differences(&format!("{path}[{i}]"), x, y, out);
            }
        }
        (Value::Object(a), Value::Object(b)) if a.len() == b.len() => {
            for (k, x) in a {
                match b.get(k) {
                    Some(y) => differences(&format!("{path}.{k}"), x, y, out),
                    None => out.push(format!("{path}.{k}: not in the golden file")),
                }
            }
        }
        _ if got == want => {}
        _ => out.push(format!("{path}: {got} != golden {want}")),
    }
}

/// Names a row by its map, planner and seed where it has them.
fn label(row: &Value) -> String {
    ["map", "planner", "seed"]
        .iter()
        .filter_map(|k| row.get(*k).map(|v| format!("{k}={v}")))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn results_match_the_golden_file() {
    let got = compute();
    let path = golden_path();
    if std::env::var_os("MRRT_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("a folder")).expect("create tests/data");
        let text = serde_json::to_string_pretty(&got).expect("serialises");
        std::fs::write(&path, text + "\n").expect("write the golden file");
        return;
    }
    let text = std::fs::read_to_string(&path).expect("tests/data/golden.json (MRRT_BLESS=1)");
    let want: Value = serde_json::from_str(&text).expect("golden file is JSON");
    let mut diffs = Vec::new();
    for section in ["plans", "dynamic", "wsn"] {
        let (g, w) = (got[section].as_array(), want[section].as_array());
        let (g, w) = (g.expect("computed"), w.expect("golden section"));
        assert_eq!(g.len(), w.len(), "{section}: number of rows");
        for (row, (a, b)) in g.iter().zip(w).enumerate() {
            let mut d = Vec::new();
            differences("", a, b, &mut d);
            for m in d {
                diffs.push(format!("{section}[{row}] ({}){m}", label(b)));
            }
        }
    }
    assert!(
        diffs.is_empty(),
        "{} differences from the golden file, first ones:\n{}",
        diffs.len(),
        diffs
            .iter()
            .take(30)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
