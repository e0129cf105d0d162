//! The bodies of the fuzz targets: each takes arbitrary bytes, must never panic, hang or
//! abort, and checks every path a planner returns against the obstacles by dense sampling
//! and a linear scan (nothing of the planners' own indexes or predicates).
//!
//! `cargo fuzz run <target>` (in this folder) drives them with libFuzzer; the core's test
//! `fuzz_corpus` replays the committed corpus through the same functions on stable Rust.

use mrrt_core::geometry::{Point, Real};
use mrrt_core::registry;
use mrrt_core::world::maps::{nav2_from_image_bytes, parse_movingai, parse_nav2_yaml, Unknown};
use mrrt_core::world::{
    GridSpec, ObstacleSpec, OccupancyGrid, RobotSpec, Scenario, World, SCENARIO_FORMAT,
};
use mrrt_core::{Piece, PlanResult};
use serde_json::{json, Map, Value};
use std::path::Path;

/// The distance the planners may leave between a path and an obstacle's rim, metres.
const TOL: Real = 1e-9;

/// A small iteration budget for every sampling planner, so that one input runs in
/// milliseconds.
fn budget() -> Map<String, Value> {
    json!({"max_iterations": 400, "time_limit": 0.5})
        .as_object()
        .cloned()
        .unwrap_or_default()
}

/// The blocked squares of a grid and the robot radius they are grown by.
struct Cells {
    squares: Vec<(Point, Point)>,
    grow: Real,
}

impl Cells {
    fn of(grid: &OccupancyGrid, grow: Real) -> Cells {
        let (o, res) = (grid.origin(), grid.resolution());
        let mut squares = Vec::new();
        for r in 0..grid.height() {
            for c in 0..grid.width() {
                // Row r counts from the bottom.
                if grid.is_blocked(c, r) {
                    let lo = Point::new(o.x + c as Real * res, o.y + r as Real * res);
                    squares.push((lo, Point::new(lo.x + res, lo.y + res)));
                }
            }
        }
        Cells { squares, grow }
    }

    fn free(&self, p: Point) -> bool {
        self.squares.iter().all(|(lo, hi)| {
            let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
            let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
            let inside = p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y;
            !inside && (dx * dx + dy * dy).sqrt() >= self.grow - TOL
        })
    }
}

/// Every inflated disk of the scenario, read from the scenario itself.
fn inflated(s: &Scenario) -> Vec<(Point, Real)> {
    let rr = s.robot_radius();
    let mut v: Vec<(Point, Real)> = s
        .obstacles
        .iter()
        .map(|o| match o {
            ObstacleSpec::Circle { center, radius } => (*center, radius + rr),
        })
        .collect();
    for (set, default) in [(&s.static_nodes, 0.1), (&s.mobile_nodes, 0.2)] {
        if let Some(set) = set {
            let r = set.radius.unwrap_or(default);
            v.extend(set.positions.iter().map(|p| (*p, r + rr)));
        }
    }
    v
}

/// A returned path runs from start to goal without gaps, inside the bounds shrunk by the
/// robot radius, outside every inflated disk and grown cell. Panics (a finding) otherwise.
fn check(s: &Scenario, cells: Option<&Cells>, r: &PlanResult, what: &str) {
    if !r.ok() {
        return;
    }
    let pieces = &r.path.pieces;
    let (Some(first), Some(last)) = (pieces.first(), pieces.last()) else {
        panic!("{what}: ok without pieces");
    };
    assert!(
        first.start().dist(s.start) <= TOL && last.end().dist(s.goal) <= TOL,
        "{what}: runs from {:?} to {:?}",
        first.start(),
        last.end()
    );
    for w in pieces.windows(2) {
        assert!(w[0].end().dist(w[1].start()) <= 1e-9, "{what}: gap");
    }
    let disks = inflated(s);
    let rr = s.robot_radius();
    let [x0, y0, x1, y1] = s.bounds;
    for (i, p) in pieces.iter().enumerate() {
        let n = ((p.length() / 0.01).ceil() as usize).clamp(8, 4000);
        for k in 0..=n {
            let q = p.eval(k as Real / n as Real);
            assert!(
                q.x >= x0 + rr - TOL
                    && q.x <= x1 - rr + TOL
                    && q.y >= y0 + rr - TOL
                    && q.y <= y1 - rr + TOL,
                "{what}: piece {i} leaves the bounds at {q:?}"
            );
            if let Some((c, rad)) = disks.iter().find(|(c, rad)| q.dist(*c) < rad - TOL) {
                panic!("{what}: piece {i} {p:?} enters the disk at {c:?} (r {rad}) at {q:?}");
            }
            if let Some(cells) = cells {
                assert!(
                    cells.free(q),
                    "{what}: piece {i} {p:?} enters a grown cell at {q:?}"
                );
            }
        }
        if let (Piece::QuadBezier(_), true) = (p, r.path.curvature_ok) {
            assert!(
                p.length().is_finite(),
                "{what}: piece {i} of infinite length"
            );
        }
    }
}

/// Every planner (the paper's preset too) on the world, each path checked.
fn plan_all(s: &Scenario, cells: Option<&Cells>) {
    let Ok(world) = World::new(s.clone()) else {
        return;
    };
    let lim = budget();
    for name in registry::planner_names() {
        let params = if name == "visibility" {
            Map::new()
        } else {
            lim.clone()
        };
        if let Ok(r) = registry::plan(&world, name, 7, &params) {
            check(s, cells, &r, name);
        }
    }
    let mut paper = lim;
    paper.insert("preset".into(), "paper".into());
    if let Ok(r) = registry::plan(&world, "mrrt", 7, &paper) {
        check(s, cells, &r, "mrrt paper");
    }
}

/// A scenario file's text: read and validated; a valid one that names no map file (a fuzzer
/// must not read the machine's files) and has few obstacles is planned on.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Scenario::from_json_str(text) else {
        return;
    };
    let small = s.obstacles.len() <= 64
        && s.grid
            .as_ref()
            .is_none_or(|g| g.file.is_none() && g.rows.as_ref().is_some_and(|r| r.len() <= 64));
    if small && s.moving_obstacles.is_empty() {
        let cells = s.grid.as_ref().and_then(|g| g.load().ok());
        let cells = cells.map(|g| Cells::of(&g, s.robot_radius()));
        plan_all(&s, cells.as_ref());
    }
}

/// A MovingAI `.map` text: parsed; a small one is planned on between its first and last
/// free cells with a robot of radius 0.05 cells.
pub fn movingai(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(grid) = parse_movingai(text, Path::new("fuzz.map")) else {
        return;
    };
    if grid.width() * grid.height() > 64 * 64 {
        return;
    }
    plan_on_grid(&grid, 0.05);
}

/// A Nav2 map: the bytes up to the first NUL are the YAML, the rest the image.
pub fn nav2(data: &[u8]) {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let Ok(text) = std::str::from_utf8(&data[..split]) else {
        return;
    };
    let yaml = Path::new("fuzz.yaml");
    let Ok(meta) = parse_nav2_yaml(text, yaml) else {
        return;
    };
    let image = data.get(split + 1..).unwrap_or(&[]);
    for unknown in [Unknown::Blocked, Unknown::Free] {
        if let Ok(grid) = nav2_from_image_bytes(image, &meta, unknown, yaml) {
            if grid.width() * grid.height() <= 64 * 64 {
                plan_on_grid(&grid, 0.2 * grid.resolution());
            }
        }
    }
}

/// Plan on `grid` (as inline rows) between its first and its last free cell centres.
fn plan_on_grid(grid: &OccupancyGrid, radius: Real) {
    let (w, h) = (grid.width(), grid.height());
    // Inline rows are written top row first; the grid counts rows from the bottom.
    let rows: Vec<String> = (0..h)
        .rev()
        .map(|r| {
            (0..w)
                .map(|c| if grid.is_blocked(c, r) { '#' } else { '.' })
                .collect()
        })
        .collect();
    let (o, res) = (grid.origin(), grid.resolution());
    let centre = |c: usize, r: usize| {
        Point::new(o.x + (c as Real + 0.5) * res, o.y + (r as Real + 0.5) * res)
    };
    let mut free = (0..h).flat_map(|r| (0..w).map(move |c| (c, r)));
    let Some(a) = free.clone().find(|&(c, r)| !grid.is_blocked(c, r)) else {
        return;
    };
    let Some(b) = free.rfind(|&(c, r)| !grid.is_blocked(c, r)) else {
        return;
    };
    let e = grid.extent();
    let s = Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds: [e.min.x, e.min.y, e.max.x, e.max.y],
        robot: Some(RobotSpec {
            radius,
            speed: None,
            max_angular_speed: None,
            min_turn_radius: None,
        }),
        obstacles: Vec::new(),
        static_nodes: None,
        mobile_nodes: None,
        moving_obstacles: Vec::new(),
        grid: Some(GridSpec {
            file: None,
            rows: Some(rows),
            resolution: Some(res),
            origin: Some(o),
            unknown: None,
        }),
        polygons: None,
        start: centre(a.0, a.1),
        goal: centre(b.0, b.1),
        failures: None,
        start_yaw: None,
        goal_yaw: None,
    };
    if s.validate().is_err() {
        return;
    }
    plan_all(&s, Some(&Cells::of(grid, radius)));
}

/// Bytes read as numbers in [0, 1), two bytes each (zero once they run out).
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn unit(&mut self) -> Real {
        let (a, b) = match self.0 {
            [a, b, rest @ ..] => {
                let v = (*a, *b);
                self.0 = rest;
                v
            }
            _ => (0, 0),
        };
        Real::from(u16::from_le_bytes([a, b])) / 65536.0
    }
}

/// A random world from the bytes: up to 40 disks on a field of 1 to 100 m, a robot radius
/// up to 0.5 m, a turning radius, start and goal anywhere; every planner on it.
pub fn plan(data: &[u8]) {
    let mut r = Reader(data);
    let side = 1.0 + 99.0 * r.unit();
    let (w, h) = (side, side * (0.3 + 1.4 * r.unit()));
    let rr = 0.5 * r.unit() * side.min(h) / 4.0;
    let n = (r.unit() * 41.0) as usize;
    let obstacles = (0..n)
        .map(|_| ObstacleSpec::Circle {
            center: Point::new(r.unit() * w, r.unit() * h),
            radius: 1e-3 + r.unit() * side / 5.0,
        })
        .collect();
    let at = |r: &mut Reader| {
        Point::new(
            rr + (w - 2.0 * rr) * r.unit(),
            rr + (h - 2.0 * rr) * r.unit(),
        )
    };
    let start = at(&mut r);
    let goal = at(&mut r);
    let turn = 1e-3 + r.unit() * side / 4.0;
    let s = Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds: [0.0, 0.0, w, h],
        robot: Some(RobotSpec {
            radius: rr,
            speed: None,
            max_angular_speed: None,
            min_turn_radius: Some(turn),
        }),
        obstacles,
        static_nodes: None,
        mobile_nodes: None,
        moving_obstacles: Vec::new(),
        grid: None,
        polygons: None,
        start,
        goal,
        failures: None,
        start_yaw: None,
        goal_yaw: None,
    };
    plan_all(&s, None);
}
