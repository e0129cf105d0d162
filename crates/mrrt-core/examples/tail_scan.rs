//! M-RRT's default plan over the exact optimum (`visibility`) on built-in families, world by
//! world: the length ratio's median, p95 and worst (with its seed), the median plan time in
//! ms (the first plan on each world, so the guide's raster is built in it), and every seed
//! whose ratio passes 1.05, to look at.
//!
//! `cargo run --release -p mrrt-core --example tail_scan nested,dense400 200 0` (the
//! families, N seeds, the first seed).

use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::World;
use serde_json::Map;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args[2].parse().unwrap();
    let first: u64 = args.get(3).map_or(0, |s| s.parse().unwrap());
    for fam in args[1].split(',') {
        let mut r = vec![];
        for seed in first..first + n {
            let world = World::new(Builtin::by_name(fam).unwrap().generate(seed)).unwrap();
            let v = registry::plan(&world, "visibility", 0, &Map::new()).unwrap();
            let m = registry::plan(&world, "mrrt", seed, &Map::new()).unwrap();
            r.push((m.path.length / v.path.length, seed, m.timing.total * 1e3));
        }
        let mut s = r.clone();
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
        let k = s.len();
        let over: Vec<_> = s
            .iter()
            .filter(|x| x.0 > 1.05)
            .map(|x| format!("{}:{:.4}", x.1, x.0))
            .collect();
        let mut t: Vec<f64> = r.iter().map(|x| x.2).collect();
        t.sort_by(|a, b| a.total_cmp(b));
        println!(
            "{fam:10} med {:.4} p95 {:.4} max {:.4} (seed {}) t med {:.3} | >1.05: {}",
            s[k / 2].0,
            s[(k * 95 / 100).min(k - 1)].0,
            s[k - 1].0,
            s[k - 1].1,
            t[k / 2],
            over.join(" ")
        );
    }
}
