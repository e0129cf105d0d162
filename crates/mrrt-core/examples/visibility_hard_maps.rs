//! Time the exact shortest path (`visibility`) on the hard families and print, per family over
//! the seeds: disks (inflated obstacles and nodes), the optimum over the straight line (min and
//! max), the median and 95th percentile of the search time (one run per seed), and the
//! medians of the search's counters (passes, disks reached, nodes expanded, segment checks).
//!
//! `cargo run --release -p mrrt-core --example visibility_hard_maps [SEEDS] [FAMILY ...]`

use mrrt_core::planners::Status;
use mrrt_core::reference::shortest_path;
use mrrt_core::scenarios::HardMap;
use mrrt_core::World;

/// The value below which a fraction `q` of the sorted `v` lies (nearest rank).
fn quantile(v: &[f64], q: f64) -> f64 {
    let i = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[i - 1]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args
        .next()
        .map_or(20, |s| s.parse().expect("SEEDS is a number"));
    let only: Vec<String> = args.collect();
    println!(
        "family      disks  ratio_min ratio_max  med_ms   p95_ms   max_ms  not_exact passes reached expanded checks"
    );
    for map in HardMap::ALL {
        if !only.is_empty() && !only.contains(&map.name()) {
            continue;
        }
        let (mut ms, mut ratio, mut disks, mut bad) = (vec![], vec![], 0, 0);
        let mut counts: [Vec<f64>; 4] = Default::default();
        for seed in 0..seeds {
            let world = World::new(map.generate(seed)).expect("a generated map is valid");
            disks = world.inflated_disks().len();
            let s = world.scenario();
            let p = shortest_path(world.disks(), s.start, s.goal);
            ms.push(p.seconds * 1e3);
            let st = p.stats;
            for (v, x) in counts.iter_mut().zip([
                st.passes as u64,
                st.disks_reached,
                st.expanded,
                st.segment_checks,
            ]) {
                v.push(x as f64);
            }
            if p.status == Status::Exact {
                ratio.push(p.length / s.start.dist(s.goal));
            } else {
                bad += 1;
            }
        }
        ms.sort_by(f64::total_cmp);
        ratio.sort_by(f64::total_cmp);
        let med: Vec<f64> = counts
            .iter_mut()
            .map(|v| {
                v.sort_by(f64::total_cmp);
                quantile(v, 0.5)
            })
            .collect();
        println!(
            "{:<10} {:>6} {:>10.3} {:>9.3} {:>7.2} {:>8.2} {:>8.2} {:>10} {:>6} {:>7} {:>8} {:>6}",
            map.name(),
            disks,
            ratio.first().copied().unwrap_or(f64::NAN),
            ratio.last().copied().unwrap_or(f64::NAN),
            quantile(&ms, 0.5),
            quantile(&ms, 0.95),
            ms[ms.len() - 1],
            bad,
            med[0],
            med[1],
            med[2],
            med[3]
        );
    }
}
