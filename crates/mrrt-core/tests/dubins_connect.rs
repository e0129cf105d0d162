//! Dubins RRT-Connect in disk worlds: every path found starts at the start pose and ends at
//! the goal pose, its pieces join with a common tangent, its arcs turn at exactly the turning
//! radius, and an independent collision check (points every 5 mm against the inflated disks)
//! finds it free.

use mrrt_core::geometry::{dubins_shortest, Aabb, Disk, Point, Pose, Real};
use mrrt_core::path::{pieces_length, Piece};
use mrrt_core::planners::{dubins_connect, DubinsConnectConfig, DubinsOutcome, Status};
use mrrt_core::scenarios::Builtin;
use mrrt_core::{CollisionChecker, DiskWorld, Rng, World};
use std::f64::consts::{FRAC_PI_4, PI};

const TOL: Real = 1e-9;

/// The scene of a built-in map: its world (inflated disks, deflated bounds), start and goal.
fn builtin(name: &str, seed: u64) -> (World, Point, Point) {
    let scenario = Builtin::by_name(name).unwrap().generate(seed);
    let (s, g) = (scenario.start, scenario.goal);
    (World::new(scenario).unwrap(), s, g)
}

/// A wall of disks across the middle with a gap near the top.
fn wall() -> DiskWorld {
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
    let disks = (0..27)
        .map(|i| Disk::new(Point::new(50.0, 3.0 * i as Real), 2.0))
        .collect();
    DiskWorld::new(bounds, disks, 0.0)
}

/// The checks every path found must pass, the collision check an independent one: points
/// every 5 mm along each piece, none inside an inflated disk or outside the bounds.
fn check(w: &DiskWorld, out: &DubinsOutcome, start: Pose, goal: Pose, radius: Real) {
    assert_eq!(
        out.status,
        Status::Exact,
        "{} iterations, {} nodes",
        out.iterations,
        out.tree_nodes
    );
    let pieces = &out.pieces;
    let (first, last) = (pieces[0], *pieces.last().unwrap());
    assert!(first.start().dist(start.p) < TOL);
    assert!(first.start_tangent().unwrap().dist(start.heading()) < TOL);
    assert!(
        last.end().dist(goal.p) < TOL,
        "{:?} vs {goal:?}",
        last.end()
    );
    assert!(last.end_tangent().unwrap().dist(goal.heading()) < TOL);
    for pair in pieces.windows(2) {
        assert!(pair[0].end().dist(pair[1].start()) < TOL, "{pair:?}");
        let (t0, t1) = (pair[0].end_tangent(), pair[1].start_tangent());
        assert!(t0.unwrap().dist(t1.unwrap()) < TOL, "{pair:?}");
    }
    let (first_pose, last_pose) = (out.poses[0], *out.poses.last().unwrap());
    assert!(first_pose == start && last_pose.p.dist(goal.p) < TOL);
    assert!((out.length - pieces_length(pieces)).abs() < TOL);
    assert!(out.length >= start.p.dist(goal.p) - TOL);
    let b = w.bounds();
    for piece in pieces {
        match piece {
            Piece::Arc { radius: r, .. } => assert_eq!(*r, radius),
            Piece::Line { .. } => {}
            Piece::QuadBezier(_) => panic!("a Bézier piece"),
        }
        let n = (piece.length() / 0.005).ceil().max(1.0) as usize;
        for k in 0..=n {
            let p = piece.eval(k as Real / n as Real);
            assert!(
                p.x >= b.min.x - TOL
                    && p.y >= b.min.y - TOL
                    && p.x <= b.max.x + TOL
                    && p.y <= b.max.y + TOL,
                "{p:?} out of bounds"
            );
            for d in w.disks() {
                assert!(p.dist(d.center) >= d.radius - TOL, "{p:?} inside {d:?}");
            }
        }
    }
}

#[test]
fn paths_in_the_paper_maps_are_free_g1_and_turn_at_the_radius() {
    for (name, seed) in [("low_density", 0), ("low_density", 3), ("hundred", 1)] {
        let (world, s, g) = builtin(name, seed);
        let w = world.disks();
        // Headings along the diagonal from corner to corner: every approach is open.
        let (start, goal) = (
            Pose {
                p: s,
                yaw: FRAC_PI_4,
            },
            Pose {
                p: g,
                yaw: FRAC_PI_4,
            },
        );
        for radius in [0.5, 2.0] {
            let cfg = DubinsConnectConfig {
                radius,
                ..Default::default()
            };
            for rng_seed in 0..3 {
                let out = dubins_connect(w, start, goal, &cfg, &mut Rng::new(rng_seed));
                check(w, &out, start, goal, radius);
            }
        }
    }
}

#[test]
fn shortcuts_shorten_the_raw_path_and_keep_it_valid() {
    let w = wall();
    let (start, goal) = (Pose::new(10.0, 50.0, 0.0), Pose::new(90.0, 50.0, PI));
    for seed in 0..8 {
        let run = |simplify| {
            let cfg = DubinsConnectConfig {
                radius: 3.0,
                simplify,
                ..Default::default()
            };
            dubins_connect(&w, start, goal, &cfg, &mut Rng::new(seed))
        };
        let (raw, short) = (run(false), run(true));
        check(&w, &raw, start, goal, 3.0);
        check(&w, &short, start, goal, 3.0);
        // The search is the same; shortcuts only take away.
        assert_eq!(raw.iterations, short.iterations);
        assert!(short.length <= raw.length + TOL);
        assert!(short.poses.len() <= raw.poses.len());
    }
}

#[test]
fn the_same_seed_gives_the_same_path() {
    let (world, s, g) = builtin("hundred", 2);
    let w = world.disks();
    let (start, goal) = (Pose { p: s, yaw: 0.0 }, Pose { p: g, yaw: 0.0 });
    let cfg = DubinsConnectConfig::default();
    let a = dubins_connect(w, start, goal, &cfg, &mut Rng::new(9));
    let b = dubins_connect(w, start, goal, &cfg, &mut Rng::new(9));
    assert_eq!(a.pieces, b.pieces);
    assert_eq!((a.iterations, a.tree_nodes), (b.iterations, b.tree_nodes));
}

#[test]
fn an_open_world_is_crossed_by_one_shortest_dubins_path() {
    let bounds = Aabb::new(Point::new(-50.0, -50.0), Point::new(50.0, 50.0));
    let w = DiskWorld::new(bounds, Vec::new(), 0.0);
    let (start, goal) = (Pose::new(-10.0, 0.0, 1.0), Pose::new(12.0, 5.0, -2.0));
    let best = dubins_shortest(start, goal, 2.0).unwrap();
    let cfg = DubinsConnectConfig {
        radius: 2.0,
        ..Default::default()
    };
    let out = dubins_connect(&w, start, goal, &cfg, &mut Rng::new(4));
    check(&w, &out, start, goal, 2.0);
    assert!(
        (out.length - best.length()).abs() < 1e-6,
        "{} vs {}",
        out.length,
        best.length()
    );
}
