//! Closed-loop runs on the dynamic scenarios: outcomes and replan latency (median, p99).
//!
//! `cargo run --release -p mrrt-core --example sim_sweep -- [SEEDS] [MAP]` (default 10 seeds,
//! `low_density`), for 5, 20 and 50 moving obstacles up to the node's speed, M-RRT and RRT.

use mrrt_core::dynamic::SimOutcome;
use mrrt_core::registry::simulate;
use mrrt_core::scenarios::dynamic_scenario;
use serde_json::Map;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let map = args.get(2).cloned().unwrap_or_else(|| "low_density".into());
    for n in [5, 20, 50] {
        for planner in ["mrrt", "rrt"] {
            let mut lat = Vec::new();
            let mut slowest: Option<(f64, String)> = None;
            let mut counts = [0usize; 4];
            let (mut unavoidable, mut time, mut replans) = (0, 0.0, 0);
            for seed in 0..seeds {
                let s = dynamic_scenario(&map, n, 1.0, seed).expect("a built-in map");
                let log = simulate(&s, planner, seed, &Map::new()).expect("a valid run");
                counts[match log.outcome {
                    SimOutcome::Reached => 0,
                    SimOutcome::Collision => 1,
                    SimOutcome::Timeout | SimOutcome::WallTime => 2,
                    SimOutcome::Stuck => 3,
                }] += 1;
                if log.outcome != SimOutcome::Reached {
                    eprintln!("{map} n={n} {planner} seed {seed}: {:?}", log.outcome);
                }
                unavoidable += log.contacts.iter().filter(|c| c.unavoidable).count();
                time += log.time_to_goal.unwrap_or(0.0);
                replans += log.replans.len();
                lat.extend(log.replans.iter().map(|r| r.latency_s));
                for r in &log.replans {
                    if slowest.as_ref().is_none_or(|(l, _)| r.latency_s > *l) {
                        let what = format!(
                            "seed {seed} t {:.1}: {:.2} ms, {} planner calls ({:.2} ms in the planner), {} rounds, {}",
                            r.t, r.latency_s * 1e3, r.planner_calls, r.planner_s * 1e3, r.rounds, r.result
                        );
                        slowest = Some((r.latency_s, what));
                    }
                }
            }
            lat.sort_by(f64::total_cmp);
            let q = |f: f64| {
                lat.get(((lat.len() as f64 - 1.0) * f).round() as usize)
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            println!(
                "{map} moving={n:2} {planner:4}: reached {} collision {} timeout {} stuck {} | unavoidable contacts {unavoidable} | mean time to goal {:.1} s | replans {replans} | latency median {:.2} ms p99 {:.2} ms max {:.2} ms",
                counts[0], counts[1], counts[2], counts[3],
                time / counts[0].max(1) as f64,
                q(0.5) * 1e3, q(0.99) * 1e3, lat.last().copied().unwrap_or(f64::NAN) * 1e3
            );
            if let Some((_, what)) = slowest {
                println!("    slowest replan: {what}");
            }
        }
    }
}
