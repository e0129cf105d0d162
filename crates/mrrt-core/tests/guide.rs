//! M-RRT's guide on random worlds: every polyline it returns runs from start to goal and is
//! free by dense sampling against the obstacles as this test grows them itself (disks from
//! the scenario spec; the blocked squares of a random occupancy grid), never through the
//! planner's own queries; on walls worlds it finds a way in most worlds that have one.

mod common;

use common::{disk_scenario, walls_strategy, world_strategy, Lcg};
use mrrt_core::geometry::{Aabb, Point, Real};
use mrrt_core::planners::guide::{guide_path, guide_path_refining};
use mrrt_core::reference::shortest_path;
use mrrt_core::world::{CellWorld, ObstacleSpec, OccupancyGrid, Scenario, World};
use proptest::prelude::*;
use std::sync::Arc;

/// The scenario's disks grown by the robot radius, and the bounds shrunk by it.
fn grown(s: &Scenario) -> (Vec<(Point, Real)>, Aabb) {
    let rr = s.robot.as_ref().map_or(0.0, |r| r.radius);
    let disks = s
        .obstacles
        .iter()
        .map(|o| match o {
            ObstacleSpec::Circle { center, radius } => (*center, radius + rr),
        })
        .collect();
    let [x0, y0, x1, y1] = s.bounds;
    let b = Aabb::new(Point::new(x0 + rr, y0 + rr), Point::new(x1 - rr, y1 - rr));
    (disks, b)
}

/// Dense samples (every 5 mm) of every segment of `path`, each handed to `hits`.
fn first_hit(path: &[Point], hits: impl Fn(Point) -> bool) -> Option<Point> {
    path.windows(2).find_map(|w| {
        let n = ((w[0].dist(w[1]) / 0.005).ceil() as usize).max(1);
        (0..=n)
            .map(|k| w[0] + (w[1] - w[0]) * (k as Real / n as Real))
            .find(|&q| hits(q))
    })
}

fn check_disks(s: &Scenario, path: &[Point]) -> Result<(), TestCaseError> {
    let (disks, b) = grown(s);
    prop_assert_eq!((path[0], *path.last().unwrap()), (s.start, s.goal));
    let bad = first_hit(path, |q| {
        !b.inflate(1e-9).contains(q) || disks.iter().any(|&(c, r)| q.dist(c) < r - 1e-9)
    });
    prop_assert!(
        bad.is_none(),
        "the guide's path meets an obstacle at {:?}",
        bad
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn guide_paths_are_free_in_random_disk_worlds(s in world_strategy()) {
        let w = World::new(s.clone()).unwrap();
        if let Some(path) = guide_path(w.checker(), s.start, s.goal, None) {
            check_disks(&s, &path)?;
        }
    }

    #[test]
    fn guide_paths_are_free_in_walls_worlds(s in walls_strategy()) {
        let w = World::new(s.clone()).unwrap();
        let coarse = guide_path(w.checker(), s.start, s.goal, None);
        let refined = guide_path_refining(w.checker(), s.start, s.goal, None);
        let exact = shortest_path(w.disks(), s.start, s.goal);
        for path in [&coarse, &refined].into_iter().flatten() {
            check_disks(&s, path)?;
            // Never better than the exact optimum (it is a free path).
            let len: Real = path.windows(2).map(|p| p[0].dist(p[1])).sum();
            prop_assert!(len >= exact.length - 1e-6, "{len} < optimum {}", exact.length);
        }
        prop_assert!(refined.is_none() || exact.ok());
        // Refining only adds ways: where the coarse raster has one, it is the one taken.
        if coarse.is_some() {
            prop_assert_eq!(coarse, refined);
        }
    }
}

/// On walls worlds the guide misses only gaps narrower than its cells (about 1 m; the gaps
/// are 1.5-8 m before the robot's growth): it finds a way in most worlds the exact planner
/// finds one in.
#[test]
fn the_guide_finds_most_ways_through_walls() {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut ways, mut found) = (0, 0);
    for _ in 0..200 {
        let s = walls_strategy().new_tree(&mut runner).unwrap().current();
        let w = World::new(s.clone()).unwrap();
        if shortest_path(w.disks(), s.start, s.goal).ok() {
            ways += 1;
            found += guide_path(w.checker(), s.start, s.goal, None).is_some() as usize;
        }
    }
    assert!(ways > 100 && found * 10 >= ways * 9, "{found} of {ways}");
}

/// A wall of overlapping disks across a 100 m square, open only by a band 0.25 m wide along
/// the top edge once grown by the robot, between rows of the guide's coarse raster: no cell
/// centre falls in it (and a gap against the bounds gets no point of its own), so the coarse
/// raster has no chain; a finer one does, and its way through the band is free by dense
/// sampling.
#[test]
fn a_gap_narrower_than_a_cell_is_found_on_a_finer_raster() {
    let obstacles: Vec<(Real, Real, Real)> = (0..39)
        .map(|i| 1.25 + 2.5 * i as Real)
        .chain([97.75])
        .map(|y| (50.0, y, 1.6))
        .collect();
    let s = disk_scenario(100.0, 100.0, None, &obstacles, (10.0, 60.0), (90.0, 60.0));
    let w = World::new(s.clone()).unwrap();
    assert!(shortest_path(w.disks(), s.start, s.goal).ok());
    assert_eq!(guide_path(w.checker(), s.start, s.goal, None), None);
    let path = guide_path_refining(w.checker(), s.start, s.goal, None).expect("a way");
    check_disks(&s, &path).unwrap();
    assert!(path
        .iter()
        .any(|p| (p.x - 50.0).abs() < 2.0 && (99.55..99.8).contains(&p.y)));
}

/// Two large disks 0.4 m apart in a wall across a 100 m square, no cell centre of the coarse
/// raster between them: the cell across the gap gets a free point of its own, and the coarse
/// raster's way goes through the gap, free by dense sampling.
#[test]
fn a_gap_between_two_disks_is_open_on_the_coarse_raster() {
    let mut obstacles = vec![(50.0, 40.05, 10.0), (50.0, 60.45, 10.0)];
    obstacles.extend((0..12).map(|i| (50.0, 1.25 + 2.5 * i as Real, 1.6)));
    obstacles.extend((0..12).map(|i| (50.0, 98.75 - 2.5 * i as Real, 1.6)));
    let s = disk_scenario(
        100.0,
        100.0,
        Some(0.0),
        &obstacles,
        (10.0, 50.0),
        (90.0, 50.0),
    );
    let w = World::new(s.clone()).unwrap();
    let exact = shortest_path(w.disks(), s.start, s.goal);
    assert!(exact.ok() && exact.length < 81.0, "{}", exact.length);
    let path = guide_path(w.checker(), s.start, s.goal, None).expect("the gap");
    check_disks(&s, &path).unwrap();
    assert!(path
        .iter()
        .any(|p| (p.x - 50.0).abs() < 1.0 && (50.05..50.45).contains(&p.y)));
}

/// A wall of small disks through the middle of the map at `angle` to the x axis, with a gap
/// `gap` wide between two large disks at its middle: the only way from one side to the other.
fn tilted_gap(angle: Real, gap: Real) -> Scenario {
    let (c, dir) = (Point::new(50.0, 50.0), Point::new(angle.cos(), angle.sin()));
    let big = 6.0;
    let at = |t: Real| c + dir * t;
    let mut disks = vec![];
    for side in [-1.0, 1.0] {
        let p = at(side * (big + gap / 2.0));
        disks.push((p.x, p.y, big));
        // Small disks on to past the bounds, overlapping one another and the large disk.
        let mut t = big * 2.0 + gap / 2.0 - 0.5;
        while t < 80.0 {
            let p = at(side * t);
            disks.push((p.x, p.y, 1.6));
            t += 2.5;
        }
    }
    let n = dir.perp() * 30.0;
    let (s, g) = (c + n + dir * 8.0, c - n - dir * 5.0);
    disk_scenario(100.0, 100.0, Some(0.0), &disks, (s.x, s.y), (g.x, g.y))
}

#[test]
fn a_gap_narrower_than_a_cell_is_found_at_any_angle() {
    // Where the gap runs diagonally across the cells, its cells touch only at corners, each
    // with two blocked side neighbours; where it holds a free centre, that centre may be too
    // near a disk for the steps on either side of it.
    for k in 0..24 {
        let angle = k as Real * std::f64::consts::PI / 24.0;
        for gap in [0.08, 0.3] {
            let s = tilted_gap(angle, gap);
            let w = World::new(s.clone()).unwrap();
            let exact = shortest_path(w.disks(), s.start, s.goal);
            assert!(exact.ok(), "angle {angle}, gap {gap}");
            let path = guide_path(w.checker(), s.start, s.goal, None);
            let path = path.unwrap_or_else(|| panic!("angle {angle}, gap {gap}: no way"));
            check_disks(&s, &path).unwrap();
            assert!(
                path.iter().any(|p| p.dist(Point::new(50.0, 50.0)) < 1.0),
                "angle {angle}, gap {gap}: {path:?}"
            );
        }
    }
}

/// A random grid of `w × h` cells of side `res` at `origin`, about `fill` of them blocked in
/// clumps (random rectangles).
fn random_grid(rng: &mut Lcg, w: usize, h: usize, res: Real, fill: Real) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, res, Point::new(-3.0, 2.0));
    while (g.blocked_count() as Real) < fill * (w * h) as Real {
        let (c, r) = (
            (rng.next() * w as Real) as usize,
            (rng.next() * h as Real) as usize,
        );
        let (cw, ch) = (
            1 + (rng.next() * 6.0) as usize,
            1 + (rng.next() * 6.0) as usize,
        );
        for y in r..(r + ch).min(h) {
            for x in c..(c + cw).min(w) {
                g.set(x, y, true);
            }
        }
    }
    g
}

#[test]
fn guide_paths_are_free_on_random_grids() {
    let mut rng = Lcg(7);
    let mut found = 0;
    for case in 0..300 {
        let (w, h) = (20 + case % 60, 15 + (case * 7) % 50);
        let res = [0.05, 1.0, 0.3][case % 3];
        let fill = 0.1 + 0.3 * rng.next();
        let g = Arc::new(random_grid(&mut rng, w, h, res, fill));
        let radius = res * [0.05, 0.5, 2.0, 4.0][case % 4];
        let ext = g.extent();
        let b = Aabb::new(
            Point::new(ext.min.x + radius, ext.min.y + radius),
            Point::new(ext.max.x - radius, ext.max.y - radius),
        );
        let world = CellWorld::new(g.clone(), radius, b);
        // Squares of the blocked cells, read back by this test.
        let mut squares = Vec::new();
        for r in 0..h {
            for c in 0..w {
                if g.is_blocked(c, r) {
                    squares.push(g.cell_box(c, r));
                }
            }
        }
        let clear = |q: Point| {
            squares.iter().all(|s| {
                let dx = (s.min.x - q.x).max(q.x - s.max.x).max(0.0);
                let dy = (s.min.y - q.y).max(q.y - s.max.y).max(0.0);
                (dx * dx + dy * dy).sqrt() >= radius - 1e-9
            })
        };
        let mut pick = || {
            (0..200)
                .map(|_| {
                    Point::new(
                        b.min.x + rng.next() * b.width(),
                        b.min.y + rng.next() * b.height(),
                    )
                })
                .find(|&p| clear(p) && b.contains(p))
        };
        let (Some(s), Some(t)) = (pick(), pick()) else {
            continue;
        };
        if let Some(path) = guide_path(&world, s, t, None) {
            found += 1;
            assert_eq!((path[0], *path.last().unwrap()), (s, t));
            let bad = first_hit(&path, |q| !b.inflate(1e-9).contains(q) || !clear(q));
            assert!(
                bad.is_none(),
                "case {case}: the guide's path meets a cell at {bad:?}"
            );
        }
    }
    assert!(found > 100, "the guide found only {found} paths");
}
