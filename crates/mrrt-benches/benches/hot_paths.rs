//! `cargo bench -p mrrt-benches`: collision queries, nearest neighbour, one M-RRT plan, and
//! post-processing, on fixed seeds.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use mrrt_benches::{paper_worlds, scaled_world, segments};
use mrrt_core::planners::Tree;
use mrrt_core::{pipeline, registry};
use mrrt_core::{CollisionChecker, Point, Rng};
use serde_json::{json, Map, Value};

fn collision(c: &mut Criterion) {
    let mut g = c.benchmark_group("segment_free");
    for n in [100usize, 10_000, 100_000] {
        let w = scaled_world(n, 1);
        let side = w.scenario().bounds[2];
        let segs = segments(1024, side, 3.0, 2);
        g.bench_with_input(BenchmarkId::new("step_3m", n), &segs, |b, segs| {
            b.iter(|| {
                segs.iter()
                    .filter(|(p, q)| w.checker().segment_free(*p, *q))
                    .count()
            })
        });
    }
    g.finish();
}

fn nearest(c: &mut Criterion) {
    let mut g = c.benchmark_group("tree_nearest");
    for n in [100usize, 1000, 10_000] {
        let mut r = Rng::new(5);
        let mut t = Tree::new(Point::new(0.0, 0.0));
        for i in 0..n {
            // an RRT-like sweep: each point a step from a random earlier one
            let base = t.points()[(r.unit() * t.len() as f64) as usize];
            let p = base + Point::new(r.range(0.0, 3.0), r.range(-1.5, 1.5));
            t.add(p, i);
        }
        let qs: Vec<Point> = (0..1024)
            .map(|_| Point::new(r.range(0.0, 100.0), r.range(-20.0, 20.0)))
            .collect();
        g.bench_with_input(BenchmarkId::from_parameter(n), &qs, |b, qs| {
            b.iter(|| qs.iter().map(|q| t.nearest(*q)).sum::<usize>())
        });
    }
    g.finish();
}

fn plans(c: &mut Criterion) {
    let worlds = paper_worlds();
    let mut g = c.benchmark_group("plan");
    let configs: [(&str, &str, Value); 3] = [
        ("mrrt", "mrrt_default", json!({})),
        ("mrrt", "mrrt_paper", json!({"preset": "paper"})),
        (
            "mrrt",
            "mrrt_search_only",
            json!({"prune": false, "tighten": false, "smoothing": "none", "repair": false}),
        ),
    ];
    for (planner, label, p) in configs {
        let p: Map<String, Value> = p.as_object().cloned().unwrap_or_default();
        for (i, w) in worlds.iter().enumerate() {
            let mut seed = 0u64;
            g.bench_function(BenchmarkId::new(label, 20 * (i + 1)), |b| {
                b.iter(|| {
                    seed += 1;
                    black_box(
                        registry::plan(w, planner, seed, &p)
                            .expect("valid parameters")
                            .path
                            .length,
                    )
                })
            });
        }
    }
    g.finish();
}

fn post(c: &mut Criterion) {
    let worlds = paper_worlds();
    let raw: Vec<Vec<Point>> = worlds
        .iter()
        .map(|w| {
            let p = json!({"prune": false, "tighten": false, "smoothing": "none", "repair": false});
            registry::plan(w, "rrt", 3, p.as_object().expect("an object"))
                .expect("valid parameters")
                .raw_path
        })
        .collect();
    let mut g = c.benchmark_group("postprocess");
    for (i, (w, path)) in worlds.iter().zip(&raw).enumerate() {
        g.bench_function(BenchmarkId::new("prune", 20 * (i + 1)), |b| {
            b.iter(|| pipeline::prune_path(w, path).len())
        });
        let pruned = pipeline::prune_path(w, path);
        g.bench_function(BenchmarkId::new("tighten", 20 * (i + 1)), |b| {
            b.iter(|| pipeline::tighten_path(w, &pruned).len())
        });
        let tight = pipeline::tighten_path(w, &pruned);
        let opt = json!({"smoothing": "optimal", "repair": false});
        g.bench_function(BenchmarkId::new("smooth_optimal", 20 * (i + 1)), |b| {
            b.iter(|| {
                registry::smooth_path(w, &tight, opt.as_object().expect("an object"))
                    .expect("valid")
                    .length
            })
        });
    }
    g.finish();
}

criterion_group!(benches, collision, nearest, plans, post);
criterion_main!(benches);
