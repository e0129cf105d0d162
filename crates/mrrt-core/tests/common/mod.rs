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
            let s = Scenario {
                format: SCENARIO_FORMAT.into(),
                name: None,
                bounds: [0.0, 0.0, 60.0, 40.0],
                robot: Some(RobotSpec {
                    radius: rr,
                    speed: None,
                    max_angular_speed: None,
                    min_turn_radius: None,
                }),
                obstacles: disks
                    .into_iter()
                    .map(|(x, y, r)| ObstacleSpec::Circle {
                        center: Point::new(x, y),
                        radius: r,
                    })
                    .collect(),
                static_nodes: None,
                mobile_nodes: None,
                moving_obstacles: Vec::new(),
                grid: None,
                polygons: None,
                start: Point::new(1.0 + sx * 58.0, 1.0 + sy * 38.0),
                goal: Point::new(1.0 + gx * 58.0, 1.0 + gy * 38.0),
                failures: None,
                start_yaw: None,
                goal_yaw: None,
            };
            World::new(s.clone()).ok().map(|_| s)
        })
}
