//! M-RRT's default pipeline with one of its steps off and on (a boolean parameter: `escape`,
//! `guide`, ...), over the exact optimum, on built-in families: length ratio (median, p95,
//! max) and plan time (the fastest of REPS runs per world, median, p95, max), in ms.
//!
//! `REPS=5 cargo run --release -p mrrt-core --example param_gain guide walls,gaps,nested 50 100`
//! (the parameter, the families, N seeds, the first seed: seeds 100..149 here; 0 by default).

use mrrt_core::registry;
use mrrt_core::scenarios::Builtin;
use mrrt_core::World;
use serde_json::{json, Map};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let param = args[1].as_str();
    let n: u64 = args[3].parse().unwrap();
    let first: u64 = args.get(4).map_or(0, |s| s.parse().unwrap());
    let reps: usize = std::env::var("REPS").map_or(5, |r| r.parse().unwrap());
    for fam in args[2].split(',') {
        let (mut t0, mut t1, mut r0, mut r1) = (vec![], vec![], vec![], vec![]);
        for seed in first..first + n {
            let world = World::new(Builtin::by_name(fam).unwrap().generate(seed)).unwrap();
            let v = registry::plan(&world, "visibility", 0, &Map::new()).unwrap();
            let off = json!({ param: false }).as_object().unwrap().clone();
            let on = Map::new();
            let best = |p: &Map<String, serde_json::Value>| {
                let mut t = f64::INFINITY;
                let mut len = 0.0;
                for _ in 0..reps {
                    let r = registry::plan(&world, "mrrt", seed, p).unwrap();
                    t = t.min(r.timing.total * 1e3);
                    len = r.path.length;
                }
                (t, len)
            };
            let (ta, la) = best(&off);
            let (tb, lb) = best(&on);
            t0.push(ta);
            t1.push(tb);
            r0.push(la / v.path.length);
            r1.push(lb / v.path.length);
        }
        let q = |v: &mut Vec<f64>| {
            v.sort_by(|a, b| a.total_cmp(b));
            let k = v.len();
            format!(
                "med {:.4} p95 {:.4} max {:.4}",
                v[k / 2],
                v[((k as f64 * 0.95) as usize).min(k - 1)],
                v[k - 1]
            )
        };
        println!("{fam:10} off ratio {} | t {}", q(&mut r0), q(&mut t0));
        println!("{fam:10} on  ratio {} | t {}", q(&mut r1), q(&mut t1));
    }
}
