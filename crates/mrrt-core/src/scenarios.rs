//! Built-in, seeded scenarios: the paper's §4 setups (the paper leaves obstacle radii, start and
//! goal open; the choices are documented in `docs/scenarios.md`).

use crate::geometry::{Point, Real};
use crate::sampling::Rng;
use crate::world::{NodeSet, ObstacleSpec, RobotSpec, Scenario, DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS, SCENARIO_FORMAT};

/// Start of the paper scenarios, metres.
pub const PAPER_START: Point = Point::new(5.0, 5.0);
/// Goal of the paper scenarios, metres.
pub const PAPER_GOAL: Point = Point::new(95.0, 95.0);

/// How a paper-style map is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperMap {
    /// Number of circular obstacles.
    pub obstacles: usize,
    /// Smallest and largest obstacle radius, metres (uniform).
    pub radius: (Real, Real),
    /// Static sensor nodes (the paper: 120, r = 0.1).
    pub static_nodes: usize,
    /// Other mobile nodes (the paper: 5 mobile nodes, one of them the robot).
    pub mobile_nodes: usize,
    /// Side of the square workspace, metres (the paper: 100).
    pub side: Real,
}

impl PaperMap {
    /// The low-density map of Figs 15–16: 20 obstacles of radius 1.5–4 m.
    pub const LOW_DENSITY: PaperMap = PaperMap { obstacles: 20, radius: (1.5, 4.0), static_nodes: 120, mobile_nodes: 4, side: 100.0 };
    /// The 100-obstacle map of Figs 17–18: radius 1–3 m.
    pub const HUNDRED: PaperMap = PaperMap { obstacles: 100, radius: (1.0, 3.0), static_nodes: 120, mobile_nodes: 4, side: 100.0 };

    /// The five maps of Figs 19–20: 20, 40, 60, 80 and 100 obstacles of radius 1–3 m.
    pub fn series(i: usize) -> PaperMap {
        PaperMap { obstacles: 20 * (i + 1), ..Self::HUNDRED }
    }

    /// Draw the map with `seed`. Obstacles and nodes are uniform in the workspace, redrawn
    /// while they would cover the start or the goal (with 1 m to spare), so every map is a
    /// valid problem; the start and goal sit 5 m in from opposite corners (scaled with `side`).
    pub fn generate(&self, seed: u64) -> Scenario {
        let mut rng = Rng::new(seed ^ 0x6d72_7274_5f6d_6170);
        let s = self.side;
        let start = PAPER_START * (s / 100.0);
        let goal = PAPER_GOAL * (s / 100.0);
        let rr = DEFAULT_MOBILE_RADIUS;
        let clear = |c: Point, r: Real| c.dist(start) > r + rr + 1.0 && c.dist(goal) > r + rr + 1.0;
        let mut obstacles = Vec::with_capacity(self.obstacles);
        while obstacles.len() < self.obstacles {
            let r = rng.range(self.radius.0, self.radius.1);
            let c = Point::new(rng.range(0.0, s), rng.range(0.0, s));
            if clear(c, r) {
                obstacles.push(ObstacleSpec::Circle { center: c, radius: r });
            }
        }
        let mut nodes = |n: usize, r: Real| {
            let mut v = Vec::with_capacity(n);
            while v.len() < n {
                let c = Point::new(rng.range(0.0, s), rng.range(0.0, s));
                if clear(c, r) {
                    v.push(c);
                }
            }
            v
        };
        let statics = nodes(self.static_nodes, DEFAULT_STATIC_RADIUS);
        let mobiles = nodes(self.mobile_nodes, DEFAULT_MOBILE_RADIUS);
        Scenario {
            format: SCENARIO_FORMAT.to_string(),
            name: Some(format!("paper-{}obs-seed{seed}", self.obstacles)),
            bounds: [0.0, 0.0, s, s],
            robot: Some(RobotSpec { radius: rr, speed: Some(1.0), max_angular_speed: None, min_turn_radius: None }),
            obstacles,
            static_nodes: Some(NodeSet { radius: DEFAULT_STATIC_RADIUS, positions: statics }),
            mobile_nodes: Some(NodeSet { radius: DEFAULT_MOBILE_RADIUS, positions: mobiles }),
            start,
            goal,
        }
    }
}

/// The default scenario: the paper's low-density §4 map with seed 0.
pub fn default_scenario() -> Scenario {
    PaperMap::LOW_DENSITY.generate(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    #[test]
    fn paper_maps_are_valid_and_seeded() {
        for i in 0..5 {
            let a = PaperMap::series(i).generate(7);
            assert_eq!(a, PaperMap::series(i).generate(7));
            assert_ne!(a, PaperMap::series(i).generate(8));
            let w = World::new(a).expect("a generated map is valid");
            assert!(w.coverage_density() > 0.0 && w.coverage_density() < 0.5);
        }
        assert!(World::new(default_scenario()).is_ok());
    }
}
