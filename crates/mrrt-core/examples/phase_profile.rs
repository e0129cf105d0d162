//! Per-phase medians of one configuration on built-in families (the five paper maps, series
//! 1..5, unless FAMILIES names others, comma-separated).
//!
//! `cargo run --release -p mrrt-core --example phase_profile [REPS] [PARAMS_JSON] [FAMILIES]`

use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::World;
use serde_json::{Map, Value};
use std::time::Instant;

fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let reps: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let params: Map<String, Value> = std::env::args()
        .nth(2)
        .map(|s| serde_json::from_str(&s).expect("PARAMS_JSON: a JSON object"))
        .unwrap_or_default();
    let families: Vec<String> = std::env::args().nth(3).map_or_else(
        || (1..=5).map(|i| format!("series{i}")).collect(),
        |s| s.split(',').map(str::to_owned).collect(),
    );
    let (mut build, mut total, mut search, mut prune, mut smooth) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut ratio = vec![];
    let mut wall = vec![];
    let (mut cok, mut n, mut repaired) = (0, 0, 0);
    for family in &families {
        let map = Builtin::by_name(family).expect("FAMILIES: built-in family names");
        for seed in 0..reps {
            let scenario = map.generate(seed);
            let tb = Instant::now();
            let world = World::new(scenario).expect("valid");
            build.push(tb.elapsed().as_secs_f64() * 1e3);
            // warm the margin cache once, as a persistent handle would
            let _ = registry::plan(&world, "mrrt", seed + 1000, &params).unwrap();
            let tw = Instant::now();
            let r = registry::plan(&world, "mrrt", seed, &params).unwrap();
            wall.push(tw.elapsed().as_secs_f64() * 1e3);
            n += 1;
            let opt = registry::plan(&world, "visibility", 0, &Map::new()).unwrap();
            if r.ok() && opt.ok() {
                ratio.push(r.path.length / opt.path.length);
            }
            cok += r.path.curvature_ok as usize;
            repaired += r.path.repair.needed as usize;
            total.push(r.timing.total * 1e3);
            search.push(r.timing.search * 1e3);
            prune.push(r.timing.prune * 1e3);
            smooth.push(r.timing.smooth * 1e3);
        }
    }
    for (name, v) in [
        ("world build", &mut build),
        ("registry::plan wall", &mut wall),
        ("total", &mut total),
        ("search", &mut search),
        ("prune+tighten", &mut prune),
        ("smooth+repair", &mut smooth),
    ] {
        println!(
            "{name:<14} median {:8.4} ms  p95 {:8.4} ms  mean {:8.4} ms",
            quantile(v, 0.5),
            quantile(v, 0.95),
            v.iter().sum::<f64>() / v.len() as f64
        );
    }
    println!("curvature_ok {cok}/{n}, repair needed {repaired}");
    println!(
        "length/opt median {:.5}  p95 {:.5}  max {:.5}",
        quantile(&mut ratio, 0.5),
        quantile(&mut ratio, 0.95),
        quantile(&mut ratio, 1.0)
    );
}
