//! Plan on the paper's five maps with RRT and M-RRT and print medians.
//!
//! `cargo run --release -p mrrt-core --example plan_paper_maps [REPS]`

use mrrt_core::registry;
use mrrt_core::scenarios::PaperMap;
use mrrt_core::World;
use serde_json::{json, Map, Value};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn main() {
    let reps: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let configs: Vec<(&str, Map<String, Value>)> = vec![
        ("rrt", Map::new()),
        (
            "mrrt",
            json!({"preset": "paper"}).as_object().unwrap().clone(),
        ),
        ("mrrt", Map::new()),
    ];
    println!(
        "{:<6} {:<12} {:>8} {:>10} {:>10} {:>10} {:>8} {:>7}",
        "map", "planner", "ok", "t_med_ms", "search_ms", "post_ms", "len_med", "curv_ok"
    );
    for i in 0..5 {
        let map = PaperMap::series(i);
        for (name, params) in &configs {
            let (mut t, mut ts, mut tp, mut len) = (vec![], vec![], vec![], vec![]);
            let (mut ok, mut cok) = (0, 0);
            for seed in 0..reps {
                let world = World::new(map.generate(seed)).unwrap();
                let r = registry::plan(&world, name, seed, params).unwrap();
                t.push(r.timing.total * 1e3);
                ts.push(r.timing.search * 1e3);
                tp.push((r.timing.prune + r.timing.smooth) * 1e3);
                if r.ok() {
                    ok += 1;
                    len.push(r.path.length);
                    cok += r.path.curvature_ok as u32;
                }
            }
            let label = format!(
                "{name}{}",
                if params.contains_key("preset") {
                    "-paper"
                } else {
                    ""
                }
            );
            println!(
                "{:<6} {:<12} {:>8} {:>10.3} {:>10.3} {:>10.3} {:>8.2} {:>7}",
                map.obstacles,
                label,
                ok,
                median(&mut t),
                median(&mut ts),
                median(&mut tp),
                median(&mut len),
                cok
            );
        }
    }
}
