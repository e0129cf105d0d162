//! Plans one planner (M-RRT, default preset, unless named) on the five paper maps over and
//! over: a steady load for a profiler (`perf record`, `valgrind --tool=callgrind`).
//!
//! `cargo run --release -p mrrt-core --example plan_loop [SEEDS] [LOOPS] [PLANNER] [MAPS]`
//!
//! MAPS: one paper map (1..5), or built-in families by name, comma-separated (`walls,gaps`),
//! or scenario files (`*.json`, as `mrrt` writes them; a file naming a map file reads that
//! map), each planned with seeds 0..SEEDS.

use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::{Scenario, World};
use serde_json::Map;
use std::time::Instant;

fn main() {
    let arg = |i: usize, d: u64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (seeds, loops) = (arg(1, 20), arg(2, 20));
    let planner = std::env::args().nth(3).unwrap_or_else(|| "mrrt".into());
    // PLAN_LOOP_PARAMS='{"step": 8}' sets planner parameters (JSON object).
    let params: Map<String, serde_json::Value> = std::env::var("PLAN_LOOP_PARAMS")
        .ok()
        .map(|s| serde_json::from_str(&s).expect("PLAN_LOOP_PARAMS: a JSON object"))
        .unwrap_or_default();
    let maps: Vec<String> = match std::env::args().nth(4) {
        None => (1..=5).map(|i| format!("series{i}")).collect(),
        Some(m) if m.parse::<u8>().is_ok() => vec![format!("series{m}")],
        Some(m) => m.split(',').map(str::to_owned).collect(),
    };
    let scenario = |m: &str, s: u64| -> Scenario {
        if m.ends_with(".json") {
            let text = std::fs::read_to_string(m).expect("MAPS: a readable scenario file");
            Scenario::from_json_str(&text).expect("MAPS: a valid scenario file")
        } else {
            Builtin::by_name(m)
                .expect("MAPS: built-in family names or scenario files")
                .generate(s)
        }
    };
    let worlds: Vec<(u64, World)> = maps
        .iter()
        .flat_map(|m| (0..seeds).map(move |s| (s, m)))
        .map(|(s, m)| {
            let w = World::new(scenario(m, s)).expect("valid");
            registry::prepare(&w, &planner, &params).expect("known planner");
            (s, w)
        })
        .collect();
    let t = Instant::now();
    let mut length = 0.0;
    for _ in 0..loops {
        for (s, w) in &worlds {
            let r = registry::plan(w, &planner, *s, &params).expect("valid");
            if std::env::var_os("PLAN_LOOP_EACH").is_some() {
                println!("{s} {:.9}", r.path.length);
            }
            length += r.path.length;
        }
    }
    let n = loops * worlds.len() as u64;
    println!(
        "{n} plans, mean {:.4} ms, sum of lengths {length:.3}",
        t.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}
