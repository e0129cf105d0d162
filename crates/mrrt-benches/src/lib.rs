//! Fixtures shared by the benchmarks: seeded worlds and query sets (rstar-benches' habit:
//! fixed seeds, so two runs measure the same work).

pub mod anchor;

use mrrt_core::scenarios::PaperMap;
use mrrt_core::{Point, Rng, World};

/// The five paper maps (20..100 obstacles), seed 0.
pub fn paper_worlds() -> Vec<World> {
    (0..5)
        .map(|i| World::new(PaperMap::series(i).generate(0)).expect("built-in maps are valid"))
        .collect()
}

/// The paper's 100-obstacle density on a square holding `n` obstacles (`PaperMap::scaled`).
pub fn scaled_world(n: usize, seed: u64) -> World {
    World::new(PaperMap::scaled(n).generate(seed)).expect("generated maps are valid")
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
