//! Helpers shared by the integration tests.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use mrrt_core::geometry::{Aabb, Disk, Point, Real};
use mrrt_core::reference::ShortestPath;
use mrrt_core::world::{ObstacleSpec, RobotSpec, Scenario, World, SCENARIO_FORMAT};
use mrrt_core::Piece;
use proptest::prelude::*;

/// A small deterministic generator (no dependency on the crate's own).
pub struct Lcg(pub u64);
impl Lcg {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as Real / (1u64 << 53) as Real
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * self.next()
    }
}

/// Continuity, ends, length, and freedom: dense sampling (every 2 mm) of every piece against
/// every disk and the bounds, with the same 10⁻⁹ m the planner allows for touching.
pub fn check_path(
    b: Aabb,
    disks: &[Disk],
    p: &ShortestPath,
    s: Point,
    g: Point,
) -> Result<(), String> {
    let (first, last) = (
        p.pieces.first().ok_or("no pieces")?,
        p.pieces.last().unwrap(),
    );
    if first.start() != s || last.end() != g {
        return Err(format!("runs from {:?} to {:?}", first.start(), last.end()));
    }
    for (i, w) in p.pieces.windows(2).enumerate() {
        if w[0].end().dist(w[1].start()) > 1e-9 {
            return Err(format!("gap after piece {i}"));
        }
    }
    let sum: Real = p.pieces.iter().map(Piece::length).sum();
    if (sum - p.length).abs() > 1e-9 * sum.max(1.0) {
        return Err(format!("length {} but pieces sum to {sum}", p.length));
    }
    let grown = b.inflate(1e-9);
    for (i, piece) in p.pieces.iter().enumerate() {
        let n = ((piece.length() / 0.002).ceil() as usize).clamp(8, 100_000);
        for k in 0..=n {
            let q = piece.eval(k as Real / n as Real);
            if !grown.contains(q) {
                return Err(format!("piece {i} leaves the bounds at {q:?}"));
            }
            if let Some(d) = disks.iter().find(|d| q.dist(d.center) < d.radius - 1e-9) {
                return Err(format!("piece {i} {piece:?} enters {d:?} at {q:?}"));
            }
        }
    }
    Ok(())
}

/// A scenario of disks `(x, y, radius)` on `[0, w] x [0, h]` from `start` to `goal`, with a
/// robot of radius `robot` (`None`: the default mobile node) and nothing else.
pub fn disk_scenario(
    w: Real,
    h: Real,
    robot: Option<Real>,
    disks: &[(Real, Real, Real)],
    start: (Real, Real),
    goal: (Real, Real),
) -> Scenario {
    Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds: [0.0, 0.0, w, h],
        robot: robot.map(|radius| RobotSpec {
            radius,
            speed: None,
            max_angular_speed: None,
            min_turn_radius: None,
        }),
        obstacles: disks
            .iter()
            .map(|&(x, y, r)| ObstacleSpec::Circle {
                center: Point::new(x, y),
                radius: r,
            })
            .collect(),
        static_nodes: None,
        mobile_nodes: None,
        moving_obstacles: Vec::new(),
        grid: None,
        polygons: None,
        start: Point::new(start.0, start.1),
        goal: Point::new(goal.0, goal.1),
        failures: None,
        start_yaw: None,
        goal_yaw: None,
    }
}

/// Random worlds of 0-40 disks on 60 x 40 m, a robot radius up to 0.4 m, start and goal
/// anywhere free (worlds where either is blocked are filtered out).
pub fn world_strategy() -> impl Strategy<Value = Scenario> {
    let disk = (0.0..60.0f64, 0.0..40.0f64, 0.3..4.0f64);
    (
        prop::collection::vec(disk, 0..40),
        0.0..1.0f64,
        0.0..1.0f64,
        0.0..1.0f64,
        0.0..1.0f64,
        0.0..0.4f64,
    )
        .prop_filter_map("start or goal blocked", |(disks, sx, sy, gx, gy, rr)| {
            let start = (1.0 + sx * 58.0, 1.0 + sy * 38.0);
            let goal = (1.0 + gx * 58.0, 1.0 + gy * 38.0);
            let s = disk_scenario(60.0, 40.0, Some(rr), &disks, start, goal);
            World::new(s.clone()).ok().map(|_| s)
        })
}

/// Random walls worlds on 100 x 60 m: 2-5 walls of overlapping disks (radius 1.2-2 m, 1.6
/// radii apart) across the width, each at a random place and slant with one or two gaps of
/// 1.5-8 m, 0-30 small posts anywhere, start on the left and goal on the right (worlds where
/// either is blocked are filtered out). The homotopy class is the choice of gap in each wall
/// and of side of each post.
pub fn walls_strategy() -> impl Strategy<Value = Scenario> {
    let wall = (
        0.0..1.0f64,                                                // place across the width
        -0.35..0.35f64,                                             // slant, radians from vertical
        1.2..2.0f64,                                                // disk radius
        prop::collection::vec((0.05..0.95f64, 1.5..8.0f64), 1..=2), // gaps: centre, width
    );
    let post = (0.0..100.0f64, 0.0..60.0f64, 0.2..0.8f64);
    (
        prop::collection::vec(wall, 2..=5),
        prop::collection::vec(post, 0..30),
        0.05..0.95f64,
        0.05..0.95f64,
    )
        .prop_filter_map("start or goal blocked", |(walls, posts, sy, gy)| {
            let n = walls.len() as Real;
            let mut obstacles = Vec::new();
            for (k, (place, slant, r, gaps)) in walls.iter().enumerate() {
                let x0 = 15.0 + 70.0 * (k as Real + 0.2 + 0.6 * place) / n;
                let (dx, dy) = (slant.sin(), slant.cos());
                let mut t = -5.0;
                while t < 65.0 {
                    let y = t * dy;
                    let open = gaps
                        .iter()
                        .any(|&(c, w)| (y - 60.0 * c).abs() < w / 2.0 + r);
                    if !open {
                        obstacles.push((x0 + (t - 30.0) * dx, y, *r));
                    }
                    t += 1.6 * r;
                }
            }
            obstacles.extend(posts.iter().copied());
            let (start, goal) = ((3.0, 60.0 * sy), (97.0, 60.0 * gy));
            let s = disk_scenario(100.0, 60.0, Some(0.2), &obstacles, start, goal);
            World::new(s.clone()).ok().map(|_| s)
        })
}
