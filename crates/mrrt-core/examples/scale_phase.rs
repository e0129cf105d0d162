//! Phases of one default M-RRT plan on `scaled<N>` worlds.
//!
//! `cargo run --release -p mrrt-core --example scale_phase [N] [SEEDS]`
use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::World;
use serde_json::Map;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let seeds: u64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let map = Builtin::by_name(&format!("scaled{n}")).expect("a scaled map");
    for seed in 0..seeds {
        let world = World::new(map.generate(seed)).expect("valid");
        registry::prepare(&world, "mrrt", &Map::new()).expect("valid params");
        let extra: Map<String, serde_json::Value> = std::env::args()
            .nth(3)
            .map(|s| serde_json::from_str(&s).expect("JSON"))
            .unwrap_or_default();
        let r = registry::plan(&world, "mrrt", seed, &extra).expect("valid params");
        println!(
            "seed {seed}: total {:.2} ms (search {:.2}, prune+tighten {:.2}, smooth {:.2}), length {:.1} m, {} vertices, {} rounds, {} iterations",
            r.timing.total * 1e3,
            r.timing.search * 1e3,
            r.timing.prune * 1e3,
            r.timing.smooth * 1e3,
            r.path.length,
            r.path.polyline.len(),
            r.stats.rounds,
            r.stats.iterations
        );
    }
}
