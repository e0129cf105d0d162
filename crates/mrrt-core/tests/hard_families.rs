//! The hard families: every map seeded and deterministic, valid, solvable (the exact planner
//! finds a path, checked by dense sampling on some seeds), each family as its doc describes it.

mod common;

use common::check_path;
use mrrt_core::planners::Status;
use mrrt_core::reference::shortest_path;
use mrrt_core::scenarios::{Builtin, HardMap};
use mrrt_core::world::{CollisionChecker, ObstacleSpec};
use mrrt_core::World;

const SEEDS: u64 = 30;

#[test]
fn every_hard_map_is_seeded_valid_and_solvable() {
    for map in HardMap::ALL {
        let name = map.name();
        assert_eq!(Builtin::by_name(&name), Ok(Builtin::Hard(map)));
        for seed in 0..SEEDS {
            let s = map.generate(seed);
            assert_eq!(s, map.generate(seed), "{name} seed {seed}");
            assert_ne!(s, map.generate(seed + SEEDS), "{name} seed {seed}");
            let w = World::new(s.clone()).unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            let p = shortest_path(w.disks(), s.start, s.goal);
            assert_eq!(p.status, Status::Exact, "{name} seed {seed}");
            if seed % 10 == 0 {
                check_path(w.disks().bounds(), w.inflated_disks(), &p, s.start, s.goal)
                    .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            }
            let ratio = p.length / s.start.dist(s.goal);
            let blocked = !w.checker().segment_free(s.start, s.goal);
            match map {
                HardMap::Gaps | HardMap::Walls500 => assert!(
                    (1.17..=1.41).contains(&ratio),
                    "{name} seed {seed}: optimum {ratio} x the straight line"
                ),
                HardMap::Nested | HardMap::Corridors | HardMap::Walls | HardMap::Trap => {
                    assert!(blocked, "{name} seed {seed}")
                }
                _ => {}
            }
            if map == HardMap::Walls500 {
                assert!(
                    (450..=510).contains(&s.obstacles.len()),
                    "{name} seed {seed}: {} disks",
                    s.obstacles.len()
                );
            }
        }
    }
}

#[test]
fn scatter_maps_vary_size_start_and_goal() {
    let maps: Vec<_> = (0..SEEDS).map(|s| HardMap::Scatter.generate(s)).collect();
    let sizes: Vec<usize> = maps.iter().map(|m| m.obstacles.len()).collect();
    assert!(sizes.iter().all(|n| (20..=100).contains(n)), "{sizes:?}");
    assert!(sizes.iter().min() < Some(&40) && sizes.iter().max() > Some(&80));
    let mid_edge = maps
        .iter()
        .filter(|m| {
            [m.start.x, m.start.y]
                .iter()
                .any(|&c| c == 5.0 || c == 95.0)
        })
        .filter(|m| {
            ![m.start.x, m.start.y]
                .iter()
                .all(|&c| c == 5.0 || c == 95.0)
        })
        .count();
    assert!(
        mid_edge > 0 && mid_edge < maps.len(),
        "{mid_edge} starts on edges"
    );
    for m in &maps {
        assert!(m.start.dist(m.goal) > 50.0, "{:?} {:?}", m.start, m.goal);
        for o in &m.obstacles {
            let ObstacleSpec::Circle { radius, .. } = o;
            assert!((1.0..3.0).contains(radius));
        }
    }
}
