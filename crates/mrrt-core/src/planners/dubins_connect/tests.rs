use super::*;
use crate::geometry::{Aabb, Disk, DubinsWord, Point};
use crate::world::DiskWorld;

#[test]
fn shortcut_joins_a_detour_into_one_path() {
    let bounds = Aabb::new(Point::new(-50.0, -50.0), Point::new(50.0, 50.0));
    let w = DiskWorld::new(bounds, Vec::new(), 0.0);
    let poses = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(10.0, 10.0, 2.0),
        Pose::new(-5.0, 20.0, -1.0),
        Pose::new(20.0, 0.0, 0.5),
    ];
    let chain: Vec<DubinsPath> = poses
        .windows(2)
        .map(|p| dubins_shortest(p[0], p[1], 1.0).unwrap())
        .collect();
    let (short, changed) = shortcut(&w, &chain, &mut Rng::new(0));
    let best = dubins_shortest(poses[0], poses[3], 1.0).unwrap();
    assert!(changed);
    assert_eq!(short.len(), 1);
    assert!((short[0].length() - best.length()).abs() < 1e-12);
    assert_eq!(short[0].word, best.word);
    // Nothing to shorten: unchanged.
    let (again, changed) = shortcut(&w, &short, &mut Rng::new(0));
    assert!(!changed && again == short);
    assert_eq!(DubinsWord::from_name(best.word.name()), Some(best.word));
}

#[test]
fn ends_inside_obstacles_are_refused_and_a_walled_goal_times_out() {
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(50.0, 50.0));
    // A ring of touching disks around (40, 40).
    let ring: Vec<Disk> = (0..24)
        .map(|i| {
            let a = i as Real * std::f64::consts::TAU / 24.0;
            Disk::new(Point::new(40.0 + 6.0 * a.cos(), 40.0 + 6.0 * a.sin()), 1.0)
        })
        .chain([Disk::new(Point::new(10.0, 10.0), 2.0)])
        .collect();
    let w = DiskWorld::new(bounds, ring, 0.0);
    let cfg = DubinsConnectConfig {
        max_iterations: 300,
        ..Default::default()
    };
    let free = Pose::new(5.0, 30.0, 0.0);
    let run = |a, b| dubins_connect(&w, a, b, &cfg, &mut Rng::new(1)).status;
    assert_eq!(run(Pose::new(10.0, 10.0, 0.0), free), Status::InvalidStart);
    assert_eq!(run(free, Pose::new(11.0, 10.0, 0.0)), Status::InvalidGoal);
    assert_eq!(run(free, Pose::new(40.0, 40.0, 0.0)), Status::Timeout);
    let out = dubins_connect(&w, free, Pose::new(40.0, 40.0, 0.0), &cfg, &mut Rng::new(1));
    assert_eq!(out.iterations, 300);
    assert!(out.pieces.is_empty() && out.length.is_infinite() && out.tree_nodes > 2);
}

#[test]
fn the_config_declares_its_parameters() {
    let cfg = DubinsConnectConfig::default();
    assert!(cfg.validate().is_ok());
    let names: Vec<_> = DubinsConnectConfig::specs()
        .iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(
        names,
        [
            "radius",
            "range",
            "max_iterations",
            "time_limit",
            "simplify"
        ]
    );
    let bad = DubinsConnectConfig { radius: 0.0, ..cfg };
    assert!(bad.validate().is_err());
}
