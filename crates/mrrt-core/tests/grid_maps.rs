//! Planning on the shipped real maps (Nav2 map_server and MovingAI), every path checked by
//! dense sampling against the cells themselves (read back from the file by this test, not
//! through the planner's grid).

use mrrt_core::geometry::{Point, Real};
use mrrt_core::registry;
use mrrt_core::world::{maps, GridSpec, ObstacleSpec, RobotSpec, Scenario, World, SCENARIO_FORMAT};
use std::path::{Path, PathBuf};

fn map_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/maps")
        .join(rel)
}

/// Blocked squares of the map, read by this test: (x0, y0, side).
fn squares(path: &Path) -> (Vec<(Real, Real)>, Real, Point, usize, usize) {
    let g = maps::load_map(path, maps::Unknown::Blocked).unwrap();
    let mut out = Vec::new();
    for r in 0..g.height() {
        for c in 0..g.width() {
            if g.is_blocked(c, r) {
                out.push((
                    g.origin().x + c as Real * g.resolution(),
                    g.origin().y + r as Real * g.resolution(),
                ));
            }
        }
    }
    (out, g.resolution(), g.origin(), g.width(), g.height())
}

/// Free cells far from every blocked cell, spread over the map, deterministically.
fn free_points(
    sq: &[(Real, Real)],
    res: Real,
    origin: Point,
    w: usize,
    h: usize,
    need: Real,
) -> Vec<Point> {
    let mut out = Vec::new();
    let step = (w.max(h) / 12).max(1);
    for r in (step / 2..h).step_by(step) {
        for c in (step / 2..w).step_by(step) {
            let p = Point::new(
                origin.x + (c as Real + 0.5) * res,
                origin.y + (r as Real + 0.5) * res,
            );
            let d = sq
                .iter()
                .map(|&(x, y)| {
                    let dx = (x - p.x).max(0.0).max(p.x - x - res);
                    let dy = (y - p.y).max(0.0).max(p.y - y - res);
                    (dx * dx + dy * dy).sqrt()
                })
                .fold(Real::INFINITY, Real::min);
            if d > need {
                out.push(p);
            }
        }
    }
    out
}

fn min_distance(sq: &[(Real, Real)], res: Real, p: Point) -> Real {
    sq.iter()
        .map(|&(x, y)| {
            let dx = (x - p.x).max(0.0).max(p.x - x - res);
            let dy = (y - p.y).max(0.0).max(p.y - y - res);
            (dx * dx + dy * dy).sqrt()
        })
        .fold(Real::INFINITY, Real::min)
}

fn scenario(file: &Path, radius: Real, start: Point, goal: Point, ext: [Real; 4]) -> Scenario {
    Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds: ext,
        robot: Some(RobotSpec {
            radius,
            speed: None,
            max_angular_speed: None,
            min_turn_radius: Some(radius.max(0.05)),
        }),
        obstacles: Vec::new(),
        static_nodes: None,
        mobile_nodes: None,
        start,
        goal,
        failures: None,
        start_yaw: None,
        goal_yaw: None,
        moving_obstacles: Vec::new(),
        grid: Some(GridSpec {
            file: Some(file.to_string_lossy().into_owned()),
            rows: None,
            resolution: None,
            origin: None,
            unknown: None,
        }),
        polygons: None,
    }
}

#[test]
fn every_planner_finds_free_paths_on_real_maps() {
    for (rel, radius) in [
        ("movingai/room-64-64-8.map", 0.05),
        ("movingai/maze-32-32-2.map", 0.05),
        ("movingai/den312d.map", 0.05),
        ("ros/tb3_sandbox.yaml", 0.2),
    ] {
        let path = map_path(rel);
        let (sq, res, origin, w, h) = squares(&path);
        let ext = [
            origin.x,
            origin.y,
            origin.x + w as Real * res,
            origin.y + h as Real * res,
        ];
        let pts = free_points(&sq, res, origin, w, h, radius + 0.01);
        assert!(pts.len() >= 4, "{rel}: {} free points", pts.len());
        let (mut planned, mut found) = (0, 0);
        for k in 0..4 {
            let (s, g) = (
                pts[k * 7 % pts.len()],
                pts[(k * 13 + pts.len() / 2) % pts.len()],
            );
            if s == g {
                continue;
            }
            let world = World::new(scenario(&path, radius, s, g, ext)).unwrap();
            for planner in ["mrrt", "rrt_connect", "rrt"] {
                let mut params = serde_json::Map::new();
                params.insert("max_iterations".into(), 20000.into());
                let r = registry::plan(&world, planner, k as u64, &params).unwrap();
                planned += 1;
                if !r.ok() {
                    continue;
                }
                found += 1;
                // Dense sampling of every piece against every blocked square; the reported
                // clearance is a distance reached on the path (within 1e-4 m of the least),
                // so it lies between the samples' least and that less half a sample's step.
                let (mut sampled, mut step) = (Real::INFINITY, 0.0 as Real);
                for piece in &r.path.pieces {
                    let n = ((piece.length() / (res * 0.05)).ceil() as usize).clamp(4, 200_000);
                    step = step.max(piece.length() / n as Real);
                    for i in 0..=n {
                        let q = piece.eval(i as Real / n as Real);
                        let d = min_distance(&sq, res, q);
                        sampled = sampled.min(d - radius);
                        assert!(
                            d >= radius - 1e-9,
                            "{rel} {planner}: {q:?} is {d} from a cell"
                        );
                        assert!(q.x >= ext[0] + radius - 1e-9 && q.x <= ext[2] - radius + 1e-9);
                        assert!(q.y >= ext[1] + radius - 1e-9 && q.y <= ext[3] - radius + 1e-9);
                    }
                }
                let reported = r.path.min_clearance;
                assert!(
                    reported <= sampled + 1e-4 + 1e-9 && reported >= sampled - 0.5 * step - 1e-9,
                    "{rel} {planner}: clearance {reported}, sampled {sampled} (step {step})"
                );
            }
        }
        assert!(found * 2 >= planned, "{rel}: {found} of {planned} found");
    }
}

#[test]
fn a_start_in_a_blocked_cell_is_refused_naming_it() {
    let path = map_path("movingai/maze-32-32-2.map");
    let (sq, ..) = squares(&path);
    let (x, y) = sq[0];
    let s = scenario(
        &path,
        0.05,
        Point::new(x + 0.5, y + 0.5),
        Point::new(1.5, 1.5),
        [0.0, 0.0, 32.0, 32.0],
    );
    let e = World::new(s).err().unwrap().to_string();
    assert!(
        e.starts_with("start: ") && e.contains("blocked cell"),
        "{e}"
    );
}

#[test]
fn the_exact_planner_on_a_real_map_with_disks_goes_round_them_and_is_shortest() {
    // Disks dropped on the map's own exact path: the exact path among cells and disks keeps
    // its clearance from both (checked here against the squares and the disks themselves),
    // is never shorter than the path among the cells alone, and never longer than any
    // sampling planner's free path.
    let path = map_path("movingai/room-64-64-8.map");
    let (sq, res, origin, w, h) = squares(&path);
    let radius = 0.05;
    let ext = [
        origin.x,
        origin.y,
        origin.x + w as Real * res,
        origin.y + h as Real * res,
    ];
    let pts = free_points(&sq, res, origin, w, h, 1.0);
    let (mut compared, mut detoured) = (0, 0);
    for k in 0..6 {
        let (s, g) = (
            pts[k * 5 % pts.len()],
            pts[(k * 11 + pts.len() / 2) % pts.len()],
        );
        if s.dist(g) < 20.0 {
            continue;
        }
        let base = scenario(&path, radius, s, g, ext);
        let alone = registry::plan(
            &World::new(base.clone()).unwrap(),
            "visibility",
            0,
            &Default::default(),
        )
        .unwrap();
        assert!(alone.ok());
        // Disks of radius 0.3 at a third and two thirds of the path, moved off it a little.
        let mut with = base;
        let mut disks = Vec::new();
        for f in [0.33, 0.67] {
            let total = alone.path.length;
            let mut run = 0.0;
            for piece in &alone.path.pieces {
                if run + piece.length() >= f * total {
                    let q = piece.eval((f * total - run) / piece.length());
                    let c = Point::new(q.x + 0.1, q.y - 0.05);
                    if min_distance(&sq, res, c) > 0.6 && c.dist(s) > 1.0 && c.dist(g) > 1.0 {
                        disks.push((c, 0.3));
                    }
                    break;
                }
                run += piece.length();
            }
        }
        if disks.is_empty() {
            continue;
        }
        for &(center, r) in &disks {
            with.obstacles
                .push(ObstacleSpec::Circle { center, radius: r });
        }
        let world = World::new(with).unwrap();
        let exact = registry::plan(&world, "visibility", 0, &Default::default()).unwrap();
        assert!(exact.ok(), "{:?}", exact.status);
        assert!(exact.path.length >= alone.path.length - 1e-9);
        detoured += (exact.path.length > alone.path.length + 1e-3) as usize;
        for piece in &exact.path.pieces {
            let n = ((piece.length() / (res * 0.02)).ceil() as usize).clamp(4, 200_000);
            for i in 0..=n {
                let q = piece.eval(i as Real / n as Real);
                assert!(
                    min_distance(&sq, res, q) >= radius - 1e-7,
                    "{q:?} near a cell"
                );
                for &(c, r) in &disks {
                    assert!(q.dist(c) >= r + radius - 1e-7, "{q:?} in the disk at {c:?}");
                }
            }
        }
        for planner in ["mrrt", "rrt_connect"] {
            let r = registry::plan(&world, planner, k as u64, &Default::default()).unwrap();
            if r.ok() {
                assert!(
                    exact.path.length <= r.path.length + 1e-9,
                    "{planner} shorter"
                );
            }
        }
        compared += 1;
    }
    assert!(
        compared >= 3 && detoured >= 2,
        "{compared} compared, {detoured} detoured"
    );
}
