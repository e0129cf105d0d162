//! Fixtures shared by the benchmarks: seeded worlds and query sets (rstar-benches' habit:
//! fixed seeds, so two runs measure the same work).

use mrrt_core::scenarios::PaperMap;
use mrrt_core::{Point, Rng, World};

/// The five paper maps (20..100 obstacles), seed 0.
pub fn paper_worlds() -> Vec<World> {
    (0..5)
        .map(|i| World::new(PaperMap::series(i).generate(0)).expect("built-in maps are valid"))
        .collect()
}

/// A square world of side `side` with `n` obstacles at the paper's 100-obstacle density.
pub fn scaled_world(n: usize, seed: u64) -> World {
    let side = 100.0 * (n as f64 / 100.0).sqrt();
    let map = PaperMap {
        obstacles: n,
        static_nodes: (120.0 * n as f64 / 100.0) as usize,
        mobile_nodes: 4,
        side,
        ..PaperMap::HUNDRED
    };
    World::new(map.generate(seed)).expect("generated maps are valid")
}

/// `n` random segments of length up to `len` inside `[0, side]²`.
pub fn segments(n: usize, side: f64, len: f64, seed: u64) -> Vec<(Point, Point)> {
    let mut r = Rng::new(seed);
    (0..n)
        .map(|_| {
            let a = Point::new(r.range(0.0, side), r.range(0.0, side));
            let t = r.range(0.0, std::f64::consts::TAU);
            let b = a + Point::new(t.cos(), t.sin()) * r.range(0.0, len);
            (a, Point::new(b.x.clamp(0.0, side), b.y.clamp(0.0, side)))
        })
        .collect()
}
