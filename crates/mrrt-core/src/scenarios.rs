//! Built-in, seeded scenarios: the paper's §4 setups (the paper leaves obstacle radii, start and
//! goal open; the choices are documented in `docs/scenarios.md`).

mod dynamic;
mod families;

pub use dynamic::{dynamic_scenario, DynamicMap, MAX_MOVING};

use crate::geometry::{Point, Real};
use crate::sampling::Rng;
use crate::world::{
    NodeSet, ObstacleSpec, RobotSpec, Scenario, DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS,
    SCENARIO_FORMAT,
};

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
    pub const LOW_DENSITY: PaperMap = PaperMap {
        obstacles: 20,
        radius: (1.5, 4.0),
        static_nodes: 120,
        mobile_nodes: 4,
        side: 100.0,
    };
    /// The 100-obstacle map of Figs 17–18: radius 1–3 m.
    pub const HUNDRED: PaperMap = PaperMap {
        obstacles: 100,
        radius: (1.0, 3.0),
        static_nodes: 120,
        mobile_nodes: 4,
        side: 100.0,
    };

    /// The five maps of Figs 19–20: 20, 40, 60, 80 and 100 obstacles of radius 1–3 m.
    pub fn series(i: usize) -> PaperMap {
        PaperMap {
            obstacles: 20 * (i + 1),
            ..Self::HUNDRED
        }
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
                obstacles.push(ObstacleSpec::Circle {
                    center: c,
                    radius: r,
                });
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
        assemble(
            format!("paper-{}obs-seed{seed}", self.obstacles),
            s,
            obstacles,
            statics,
            mobiles,
            start,
            goal,
        )
    }
}

/// Hard map families of our own, beside the paper's (start (10, 50), goal (90, 50) in
/// [0, 100]², 120 static nodes, 4 other mobile nodes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HardMap {
    /// Two walls of overlapping disks across the start–goal line, each with one gap far from
    /// it (near the top for the first wall, near the bottom for the second).
    Walls,
    /// A dense field of `n` small obstacles (radius 0.5–1.5 m), 200–400 in the benchmark.
    Dense(usize),
    /// A C-shaped trap of overlapping disks around the start, open away from the goal: the
    /// corridor must widen many times before the tree can leave through the back.
    Trap,
    /// 3–6 walls of overlapping disks across the start–goal line, each with one or two narrow
    /// gaps at varying heights, drawn so that the optimum is about 1.2–1.4 times the straight
    /// line (start (5, 50), goal (95, 50)).
    Gaps,
    /// Nested C-shaped traps (2 or 3 concentric rings, openings facing varying ways) around
    /// the start, the goal or both (start (20, 50), goal (80, 50)).
    Nested,
    /// A maze of 8 × 8 cells whose walls are rows of overlapping disks, with a few loops;
    /// start and goal in cells of the left and right columns.
    Maze,
    /// 4–7 walls each with gaps symmetric about the start–goal line: 2^walls nearly equal
    /// corridors.
    Corridors,
    /// Five walls of about 500 disks in all, one or two gaps each, as [`HardMap::Gaps`].
    Walls500,
    /// Paper-style maps drawn independently: 20–100 disks of radius 1–3 m, start and goal at
    /// corners or edge middles (moved along their edge) across the map from each other.
    Scatter,
}

impl HardMap {
    /// Every hard family, by the names [`Builtin::by_name`] knows.
    pub const ALL: [HardMap; 10] = [
        HardMap::Walls,
        HardMap::Dense(200),
        HardMap::Dense(400),
        HardMap::Trap,
        HardMap::Gaps,
        HardMap::Nested,
        HardMap::Maze,
        HardMap::Corridors,
        HardMap::Walls500,
        HardMap::Scatter,
    ];

    /// Short name (`walls`, `dense200`, `trap`, `gaps`, `walls500`, ...).
    pub fn name(&self) -> String {
        match self {
            HardMap::Walls => "walls".into(),
            HardMap::Dense(n) => format!("dense{n}"),
            HardMap::Trap => "trap".into(),
            HardMap::Gaps => "gaps".into(),
            HardMap::Nested => "nested".into(),
            HardMap::Maze => "maze".into(),
            HardMap::Corridors => "corridors".into(),
            HardMap::Walls500 => "walls500".into(),
            HardMap::Scatter => "scatter".into(),
        }
    }

    /// Draw the map with `seed` (the gaps, the field and the nodes move with the seed).
    pub fn generate(&self, seed: u64) -> Scenario {
        let mut rng = Rng::new(seed ^ 0x6861_7264_5f6d_6170);
        let (start, goal) = (Point::new(10.0, 50.0), Point::new(90.0, 50.0));
        let rr = DEFAULT_MOBILE_RADIUS;
        let mut obstacles: Vec<ObstacleSpec> = Vec::new();
        let mut circle = |c: Point, r: Real| {
            obstacles.push(ObstacleSpec::Circle {
                center: c,
                radius: r,
            })
        };
        match self {
            HardMap::Walls => {
                for (x, gap_at) in [(35.0, rng.range(78.0, 92.0)), (65.0, rng.range(8.0, 22.0))] {
                    let mut y = 0.0;
                    while y <= 100.0 {
                        if (y - gap_at).abs() > 4.0 {
                            circle(Point::new(x, y), 1.5);
                        }
                        y += 2.0;
                    }
                }
            }
            HardMap::Dense(n) => {
                let mut k = 0;
                while k < *n {
                    let r = rng.range(0.5, 1.5);
                    let c = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
                    if c.dist(start) > r + rr + 1.0 && c.dist(goal) > r + rr + 1.0 {
                        circle(c, r);
                        k += 1;
                    }
                }
            }
            HardMap::Trap => {
                let radius = 12.0;
                let open = rng.range(50.0, 70.0).to_radians(); // half-angle of the opening
                let mut a = -std::f64::consts::PI + open;
                while a <= std::f64::consts::PI - open + 1e-9 {
                    circle(start + Point::new(a.cos(), a.sin()) * radius, 1.5);
                    a += 2.0 / radius; // 2 m apart along the arc: overlapping disks
                }
            }
            // The later families draw from streams of their own.
            HardMap::Gaps => return families::drawn(self, seed, families::gaps),
            HardMap::Nested => return families::drawn(self, seed, families::nested),
            HardMap::Maze => return families::drawn(self, seed, families::maze),
            HardMap::Corridors => return families::drawn(self, seed, families::corridors),
            HardMap::Walls500 => return families::drawn(self, seed, families::walls500),
            HardMap::Scatter => return families::scatter(seed),
        }
        let blocked = |c: Point, r: Real, obs: &[ObstacleSpec]| {
            c.dist(start) <= r + rr + 1.0
                || c.dist(goal) <= r + rr + 1.0
                || obs.iter().any(|o| match o {
                    ObstacleSpec::Circle { center, radius } => c.dist(*center) < radius + r,
                })
        };
        let mut nodes = |n: usize, r: Real| {
            let mut v = Vec::with_capacity(n);
            while v.len() < n {
                let c = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
                if !blocked(c, r, &obstacles) {
                    v.push(c);
                }
            }
            v
        };
        let statics = nodes(120, DEFAULT_STATIC_RADIUS);
        let mobiles = nodes(4, DEFAULT_MOBILE_RADIUS);
        assemble(
            format!("{}-seed{seed}", self.name()),
            100.0,
            obstacles,
            statics,
            mobiles,
            start,
            goal,
        )
    }
}

/// A built-in map, by the name tools use: one of the paper's, or one of our hard families.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Builtin {
    /// A paper-style map.
    Paper(PaperMap),
    /// A hard family.
    Hard(HardMap),
    /// The sensor-network mission of `mrrt wsn` ([`wsn_scenario`]).
    Wsn,
    /// A paper map plus moving obstacles ([`DynamicMap`]).
    Dynamic(PaperMap, DynamicMap),
}

/// The largest obstacle count of a `scaled<N>` map.
pub const MAX_SCALED_OBSTACLES: usize = 1_000_000;

impl PaperMap {
    /// `scaled<N>`: the 100-obstacle map of Figs 17–18 grown to `n` obstacles at the same
    /// density: the side grows as 100 m · sqrt(n / 100) and the static nodes with the area;
    /// the other mobile nodes stay 4; start and goal stay 5% in from opposite corners.
    pub fn scaled(n: usize) -> PaperMap {
        let area_factor = n as Real / PaperMap::HUNDRED.obstacles as Real;
        PaperMap {
            obstacles: n,
            side: PaperMap::HUNDRED.side * area_factor.sqrt(),
            static_nodes: (PaperMap::HUNDRED.static_nodes as Real * area_factor).round() as usize,
            ..PaperMap::HUNDRED
        }
    }
}

impl Builtin {
    /// `low_density` (Figs 15–16), `hundred` (Figs 17–18), `series1` .. `series5` (Figs
    /// 19–20), `walls`, `dense200`, `dense400`, `trap`, `gaps`, `nested`, `maze`,
    /// `corridors`, `walls500`, `scatter` (hard families), `dynamic` and
    /// `dynamic_hundred` (those maps plus 10 moving obstacles), `scaled<N>`.
    pub fn by_name(name: &str) -> Result<Builtin, String> {
        let series = |i: usize| Builtin::Paper(PaperMap::series(i));
        match name {
            "low_density" => Ok(Builtin::Paper(PaperMap::LOW_DENSITY)),
            "hundred" => Ok(Builtin::Paper(PaperMap::HUNDRED)),
            "series1" => Ok(series(0)),
            "series2" => Ok(series(1)),
            "series3" => Ok(series(2)),
            "series4" => Ok(series(3)),
            "series5" => Ok(series(4)),
            "wsn" => Ok(Builtin::Wsn),
            "dynamic" => Ok(Builtin::Dynamic(PaperMap::LOW_DENSITY, DynamicMap::DEFAULT)),
            "dynamic_hundred" => Ok(Builtin::Dynamic(PaperMap::HUNDRED, DynamicMap::DEFAULT)),
            other => {
                if let Some(hard) = HardMap::ALL.iter().find(|m| m.name() == other) {
                    return Ok(Builtin::Hard(*hard));
                }
                if let Some(n) = other
                    .strip_prefix("scaled")
                    .and_then(|d| d.parse::<usize>().ok())
                {
                    if (1..=MAX_SCALED_OBSTACLES).contains(&n) {
                        return Ok(Builtin::Paper(PaperMap::scaled(n)));
                    }
                }
                Err(format!(
                    "unknown map {other:?}; known: low_density (Figs 15-16), hundred (Figs 17-18), series1 .. series5 (Figs 19-20), \
                     walls, dense200, dense400, trap, gaps, nested, maze, corridors, walls500, scatter (hard families), wsn (the sensor-network mission), dynamic, dynamic_hundred (low_density / hundred plus 10 moving obstacles), scaled<N> (the hundred map's density with N obstacles, 1 <= N <= {MAX_SCALED_OBSTACLES})"
                ))
            }
        }
    }

    /// Draw the map with `seed`.
    pub fn generate(&self, seed: u64) -> Scenario {
        match self {
            Builtin::Paper(m) => m.generate(seed),
            Builtin::Hard(m) => m.generate(seed),
            Builtin::Wsn => wsn_scenario(seed),
            Builtin::Dynamic(base, d) => d.add_to(base.generate(seed), seed),
        }
    }
}

/// Sensing radius of the static nodes in [`wsn_scenario`], metres.
pub const WSN_SENSING_RADIUS: Real = 8.0;
/// Number of static nodes that fail in [`wsn_scenario`].
pub const WSN_FAILURES: usize = 20;

/// The sensor-network mission of `mrrt wsn`: the paper's low-density §4 map drawn with
/// `seed` (20 obstacles, 120 static nodes) with a sensing radius of 8 m on the static nodes,
/// 5 redundant mobile nodes (R = 0.2 m, 1 m/s) drawn in free space at least 1 m clear of
/// every obstacle and node, and 20 static nodes failing (drawn with the same seed).
pub fn wsn_scenario(seed: u64) -> Scenario {
    let mut s = PaperMap::LOW_DENSITY.generate(seed);
    let mut rng = Rng::new(seed ^ 0x7773_6e5f_6d6f_6269);
    let side = PaperMap::LOW_DENSITY.side;
    let statics = s
        .static_nodes
        .as_ref()
        .map_or(Vec::new(), |n| n.positions.clone());
    let clear = |c: Point, placed: &[Point]| {
        let margin = DEFAULT_MOBILE_RADIUS + 1.0;
        s.obstacles.iter().all(|o| match o {
            ObstacleSpec::Circle { center, radius } => c.dist(*center) > radius + margin,
        }) && statics
            .iter()
            .all(|p| c.dist(*p) > DEFAULT_STATIC_RADIUS + margin)
            && placed
                .iter()
                .all(|p| c.dist(*p) > DEFAULT_MOBILE_RADIUS + margin)
    };
    let mut mobiles: Vec<Point> = Vec::with_capacity(5);
    while mobiles.len() < 5 {
        let c = Point::new(rng.range(2.0, side - 2.0), rng.range(2.0, side - 2.0));
        if clear(c, &mobiles) {
            mobiles.push(c);
        }
    }
    if let Some(n) = s.static_nodes.as_mut() {
        n.sensing_radius = Some(WSN_SENSING_RADIUS);
    }
    s.mobile_nodes = Some(NodeSet {
        radius: Some(DEFAULT_MOBILE_RADIUS),
        positions: mobiles,
        sensing_radius: None,
    });
    s.failures = Some(crate::world::Failures {
        nodes: None,
        count: Some(WSN_FAILURES),
        seed: Some(seed),
    });
    s.name = Some(format!("wsn-seed{seed}"));
    s
}

/// A built-in scenario on `[0, side]²` with the paper's robot and node radii.
fn assemble(
    name: String,
    side: Real,
    obstacles: Vec<ObstacleSpec>,
    statics: Vec<Point>,
    mobiles: Vec<Point>,
    start: Point,
    goal: Point,
) -> Scenario {
    Scenario {
        format: SCENARIO_FORMAT.to_string(),
        name: Some(name),
        bounds: [0.0, 0.0, side, side],
        robot: Some(RobotSpec {
            radius: DEFAULT_MOBILE_RADIUS,
            speed: Some(1.0),
            max_angular_speed: None,
            min_turn_radius: None,
        }),
        obstacles,
        static_nodes: Some(NodeSet {
            radius: Some(DEFAULT_STATIC_RADIUS),
            positions: statics,
            sensing_radius: None,
        }),
        mobile_nodes: Some(NodeSet {
            radius: Some(DEFAULT_MOBILE_RADIUS),
            positions: mobiles,
            sensing_radius: None,
        }),
        start,
        goal,
        start_yaw: None,
        goal_yaw: None,
        failures: None,
        moving_obstacles: Vec::new(),
        grid: None,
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

    // Regression: a mobile_nodes entry without a radius took the static nodes' 0.1 m default.
    #[test]
    fn node_radius_defaults_follow_the_kind() {
        let text = r#"{"format": "mrrt-scenario/1", "bounds": [0, 0, 10, 10], "start": [1, 1], "goal": [9, 9],
            "static_nodes": {"positions": [[5, 5]]}, "mobile_nodes": {"positions": [[2, 8]]}}"#;
        let w = World::new(Scenario::from_json_str(text).unwrap()).unwrap();
        let r: Vec<f64> = w.inflated_disks().iter().map(|d| d.radius).collect();
        assert!(
            (r[0] - 0.3).abs() < 1e-12 && (r[1] - 0.4).abs() < 1e-12,
            "{r:?}"
        );
    }

    #[test]
    fn hard_maps_block_the_straight_line_and_are_valid() {
        use crate::world::CollisionChecker;
        for m in [
            HardMap::Walls,
            HardMap::Dense(200),
            HardMap::Dense(400),
            HardMap::Trap,
        ] {
            for seed in 0..5 {
                let s = m.generate(seed);
                assert_eq!(s, m.generate(seed));
                let w = World::new(s.clone()).expect("a generated map is valid");
                if m != HardMap::Dense(200) {
                    assert!(
                        !w.checker().segment_free(s.start, s.goal),
                        "{} seed {seed}",
                        m.name()
                    );
                }
            }
        }
    }
}
