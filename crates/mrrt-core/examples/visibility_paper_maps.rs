//! Time the exact shortest path (`visibility`) on the paper's five maps, then on larger maps of
//! the same density, and print medians over seeds: `med_ms` and `p90_ms` of one run each,
//! `best_ms` of the fastest of four runs (robust to other load on the machine).
//!
//! `cargo run --release -p mrrt-core --example visibility_paper_maps [REPS]`

use mrrt_core::reference::shortest_path;
use mrrt_core::scenarios::PaperMap;
use mrrt_core::World;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn run(label: &str, map: PaperMap, reps: u64) {
    let (mut ms, mut best, mut len, mut disks, mut expanded) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut ok = 0;
    let mut n = 0;
    for seed in 0..reps {
        let world = World::new(map.generate(seed)).expect("a generated map is valid");
        n = world.inflated_disks().len();
        let s = world.scenario();
        let p = shortest_path(world.disks(), s.start, s.goal);
        ms.push(p.seconds * 1e3);
        // The fastest of three more runs: robust to other load on the machine.
        let again = (0..3)
            .map(|_| shortest_path(world.disks(), s.start, s.goal).seconds)
            .fold(p.seconds, f64::min);
        best.push(again * 1e3);
        disks.push(p.stats.disks_reached as f64);
        expanded.push(p.stats.expanded as f64);
        if p.ok() {
            ok += 1;
            len.push(p.length);
        }
    }
    let p90 = {
        let mut v = ms.clone();
        v.sort_by(|a, b| a.total_cmp(b));
        v[(v.len() * 9 / 10).min(v.len() - 1)]
    };
    println!(
        "{label:<18} {n:>6} {ok:>4}/{reps:<4} {:>9.3} {p90:>9.3} {:>9.3} {:>9.2} {:>8.0} {:>9.0}",
        median(&mut ms),
        median(&mut best),
        median(&mut len),
        median(&mut disks),
        median(&mut expanded)
    );
}

fn main() {
    let reps: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    println!(
        "{:<18} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9}",
        "map", "disks", "found", "med_ms", "p90_ms", "best_ms", "len_med", "reached", "expanded"
    );
    for i in 0..5 {
        let map = PaperMap::series(i);
        run(&format!("paper {} obs", map.obstacles), map, reps);
    }
    // The same density on larger squares: thousands of disks.
    for (side, k) in [(300.0, 9), (600.0, 36)] {
        let map = PaperMap {
            obstacles: 60 * k,
            static_nodes: 120 * k,
            mobile_nodes: 4 * k,
            side,
            ..PaperMap::series(2)
        };
        run(
            &format!("{side} m, {} obs", map.obstacles),
            map,
            reps.div_ceil(10),
        );
    }
}
