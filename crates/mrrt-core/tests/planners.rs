//! Every path a planner returns, checked over thousands of random worlds by checks that share
//! nothing with the planner's fast path: a linear scan over every disk (no spatial index) with
//! exact point–segment distances for polylines and dense sampling for curves.

mod common;

use common::world_strategy;
use mrrt_core::geometry::{Point, Real, Segment};
use mrrt_core::registry;
use mrrt_core::world::{ObstacleSpec, RobotSpec, Scenario, World, SCENARIO_FORMAT};
use mrrt_core::Piece;
use mrrt_core::PlanResult;
use proptest::prelude::*;
use serde_json::{json, Map, Value};

/// Inflated disks straight from the scenario, without the world's index.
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

const TOL: Real = 1e-9;

fn point_ok(s: &Scenario, disks: &[(Point, Real)], p: Point) -> bool {
    let rr = s.robot_radius();
    let [x0, y0, x1, y1] = s.bounds;
    p.x >= x0 + rr - TOL
        && p.x <= x1 - rr + TOL
        && p.y >= y0 + rr - TOL
        && p.y <= y1 - rr + TOL
        && disks.iter().all(|&(c, r)| p.dist(c) >= r - TOL)
}

fn polyline_ok(s: &Scenario, disks: &[(Point, Real)], path: &[Point]) -> Result<(), String> {
    for (i, w) in path.windows(2).enumerate() {
        let seg = Segment::new(w[0], w[1]);
        if !point_ok(s, disks, w[0]) || !point_ok(s, disks, w[1]) {
            return Err(format!("vertex of segment {i} not free: {:?}", w));
        }
        if let Some(&(c, r)) = disks.iter().find(|&&(c, r)| seg.dist_to_point(c) < r - TOL) {
            return Err(format!("segment {i} {:?} hits disk at {c:?} r {r}", w));
        }
    }
    Ok(())
}

fn pieces_ok(
    s: &Scenario,
    disks: &[(Point, Real)],
    pieces: &[Piece],
    r_min: Real,
    curvature_ok: bool,
) -> Result<(), String> {
    for (i, p) in pieces.iter().enumerate() {
        let n = ((p.length() / 0.005).ceil() as usize).clamp(16, 20_000);
        for k in 0..=n {
            let q = p.eval(k as Real / n as Real);
            if !point_ok(s, disks, q) {
                return Err(format!("piece {i} {p:?} leaves free space at {q:?}"));
            }
        }
        if let Piece::QuadBezier(b) = p {
            if curvature_ok {
                for k in 0..=200 {
                    let kappa = b.curvature(k as Real / 200.0).abs();
                    if kappa > (1.0 + 1e-9) / r_min {
                        return Err(format!(
                            "piece {i}: curvature {kappa} > 1/R_min = {}",
                            1.0 / r_min
                        ));
                    }
                }
            }
        }
    }
    for (i, w) in pieces.windows(2).enumerate() {
        let gap = w[0].end().dist(w[1].start());
        if gap > 1e-9 {
            return Err(format!("gap of {gap} between pieces {i} and {}", i + 1));
        }
        if let (Some(a), Some(b)) = (w[0].end_tangent(), w[1].start_tangent()) {
            if curvature_ok && a.dist(b) > 1e-7 {
                return Err(format!("not G1 at joint {i}: {a:?} vs {b:?}"));
            }
        }
    }
    Ok(())
}

fn length(path: &[Point]) -> Real {
    path.windows(2).map(|w| w[0].dist(w[1])).sum()
}

fn check_result(s: &Scenario, r: &PlanResult) -> Result<(), String> {
    if !r.ok() {
        return Ok(());
    }
    let disks = inflated(s);
    for path in [&r.raw_path, &r.path.polyline] {
        if path.first() != Some(&s.start) || path.last() != Some(&s.goal) {
            return Err("polyline does not run from start to goal".into());
        }
        polyline_ok(s, &disks, path)?;
    }
    let first = r.path.pieces.first().ok_or("no pieces")?;
    if first.start() != s.start || r.path.pieces.last().unwrap().end() != s.goal {
        return Err("pieces do not run from start to goal".into());
    }
    pieces_ok(
        s,
        &disks,
        &r.path.pieces,
        r.path.min_turn_radius,
        r.path.curvature_ok,
    )?;
    let (lr, lp) = (length(&r.raw_path), length(&r.path.polyline));
    // A repaired polyline may be longer: feasibility of the turns comes first.
    if lp > lr + 1e-9 && !r.path.repair.needed {
        return Err(format!("pruning lengthened the path: {lr} -> {lp}"));
    }
    let exact: Real = r.path.pieces.iter().map(Piece::length).sum();
    if (exact - r.path.length).abs() > 1e-9 * exact.max(1.0) {
        return Err(format!(
            "reported length {} but pieces sum to {exact}",
            r.path.length
        ));
    }
    if !r.path.repair.needed && r.path.length > lp + 1e-9 {
        return Err(format!(
            "smoothing lengthened the path: {lp} -> {}",
            r.path.length
        ));
    }
    Ok(())
}

fn params(v: Value) -> Map<String, Value> {
    v.as_object().unwrap().clone()
}

fn configs() -> Vec<(&'static str, Map<String, Value>)> {
    let lim = json!({"max_iterations": 20000, "time_limit": 60.0});
    let mut paper = params(lim.clone());
    paper.insert("preset".into(), "paper".into());
    let mut rrt_full = params(lim.clone());
    for (k, v) in [
        ("prune", json!(true)),
        ("tighten", json!(true)),
        ("smoothing", json!("optimal")),
        ("repair", json!(true)),
    ] {
        rrt_full.insert(k.into(), v);
    }
    vec![
        ("rrt", params(lim.clone())),
        ("rrt", rrt_full),
        ("rrt_connect", params(lim.clone())),
        (
            "informed_rrt_star",
            params(json!({"max_iterations": 300, "step": 5.0})),
        ),
        ("mrrt", params(lim)),
        ("mrrt", paper),
    ]
}

proptest! {
    // 2 properties x 300 worlds x 6 planner configurations; PROPTEST_CASES raises it.
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300), ..ProptestConfig::default() })]

    #[test]
    fn every_returned_path_is_valid(s in world_strategy(), seed in 0u64..1000) {
        let world = World::new(s.clone()).unwrap();
        for (name, p) in configs() {
            let r = registry::plan(&world, name, seed, &p).unwrap();
            if let Err(e) = check_result(&s, &r) {
                return Err(TestCaseError::fail(format!("{name} {:?}: {e}", p.get("preset"))));
            }
        }
    }

    #[test]
    fn same_seed_same_result_bit_for_bit(s in world_strategy(), seed in 0u64..1000) {
        let world = World::new(s).unwrap();
        for (name, p) in configs() {
            let a = registry::plan(&world, name, seed, &p).unwrap();
            let b = registry::plan(&world, name, seed, &p).unwrap();
            let bits = |r: &PlanResult| -> Vec<u64> {
                r.raw_path.iter().chain(&r.path.polyline).chain(&r.tree.points).flat_map(|p| [p.x.to_bits(), p.y.to_bits()]).chain([r.path.length.to_bits()]).collect()
            };
            prop_assert_eq!(bits(&a), bits(&b));
            prop_assert_eq!(&a.path.pieces, &b.path.pieces);
            prop_assert_eq!(a.stats.iterations, b.stats.iterations);
        }
    }
}

#[test]
fn mrrt_finds_paths_on_the_paper_maps() {
    for i in 0..5 {
        for seed in 0..10 {
            let s = mrrt_core::scenarios::PaperMap::series(i).generate(seed);
            let world = World::new(s.clone()).unwrap();
            for (name, mut p) in configs() {
                if name == "informed_rrt_star" {
                    p.insert("max_iterations".into(), json!(3000));
                }
                let r = registry::plan(&world, name, seed, &p).unwrap();
                assert!(r.ok(), "map {i} seed {seed} {name}: {:?}", r.status);
                check_result(&s, &r).unwrap();
            }
        }
    }
}

#[test]
fn blocked_start_and_goal_are_reported_as_statuses() {
    let s = mrrt_core::scenarios::default_scenario();
    let world = World::build(s.clone()).unwrap();
    let inside = match &s.obstacles[0] {
        ObstacleSpec::Circle { center, .. } => *center,
    };
    for name in registry::planner_names() {
        let r = registry::plan_between(&world, inside, s.goal, name, 0, &Map::new()).unwrap();
        assert_eq!(r.status.as_str(), "invalid_start");
        let r = registry::plan_between(&world, s.start, inside, name, 0, &Map::new()).unwrap();
        assert_eq!(r.status.as_str(), "invalid_goal");
        assert!(r.path.pieces.is_empty() && r.path.length.is_infinite());
    }
}

#[test]
fn a_walled_off_goal_times_out_within_budget() {
    // The goal is enclosed by a ring of overlapping disks: no path exists.
    let mut obstacles = Vec::new();
    for k in 0..40 {
        let a = k as Real * std::f64::consts::TAU / 40.0;
        obstacles.push(ObstacleSpec::Circle {
            center: Point::new(30.0 + 6.0 * a.cos(), 20.0 + 6.0 * a.sin()),
            radius: 1.0,
        });
    }
    let s = Scenario {
        format: SCENARIO_FORMAT.into(),
        name: None,
        bounds: [0.0, 0.0, 60.0, 40.0],
        robot: None,
        obstacles,
        static_nodes: None,
        mobile_nodes: None,
        moving_obstacles: Vec::new(),
        grid: None,
        polygons: None,
        start: Point::new(2.0, 2.0),
        goal: Point::new(30.0, 20.0),
        failures: None,
        start_yaw: None,
        goal_yaw: None,
    };
    let world = World::new(s).unwrap();
    // The exact planner proves that no path exists instead of spending a budget.
    assert_eq!(
        registry::plan(&world, "visibility", 1, &Map::new())
            .unwrap()
            .status
            .as_str(),
        "no_path"
    );
    for name in registry::planner_names()
        .into_iter()
        .filter(|&n| n != "visibility")
    {
        let r = registry::plan(&world, name, 1, &params(json!({"max_iterations": 5000}))).unwrap();
        assert_eq!(r.status.as_str(), "timeout");
        assert_eq!(r.stats.iterations, 5000);
    }
}

/// `s` scaled by `k` about the origin, then shifted by `(dx, dy)`: every coordinate, radius
/// and turning radius, so that the same problem appears at another magnitude.
fn moved(s: &Scenario, k: Real, dx: Real, dy: Real) -> Scenario {
    let at = |p: Point| Point::new(p.x * k + dx, p.y * k + dy);
    let mut out = s.clone();
    let [x0, y0, x1, y1] = s.bounds;
    out.bounds = [x0 * k + dx, y0 * k + dy, x1 * k + dx, y1 * k + dy];
    out.start = at(s.start);
    out.goal = at(s.goal);
    out.robot = Some(RobotSpec {
        radius: s.robot_radius() * k,
        speed: None,
        max_angular_speed: None,
        min_turn_radius: Some(s.min_turn_radius() * k),
    });
    out.obstacles = s
        .obstacles
        .iter()
        .map(|o| match o {
            ObstacleSpec::Circle { center, radius } => ObstacleSpec::Circle {
                center: at(*center),
                radius: radius * k,
            },
        })
        .collect();
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64), ..ProptestConfig::default() })]

    /// The same worlds from 6 mm to 600 km across, near the origin and near the largest
    /// coordinate a scenario allows: every path any planner returns is still free.
    #[test]
    fn paths_are_valid_at_every_allowed_magnitude(
        s in world_strategy(),
        seed in 0u64..1000,
        e in -4i32..=4,
        side in 0.0..1.0f64,
    ) {
        let k = 10f64.powi(e);
        // Shift as far from the origin as the largest magnitude allows.
        let room = mrrt_core::world::MAX_MAGNITUDE - 60.0 * k;
        let (dx, dy) = if side < 0.5 { (0.0, 0.0) } else { (room, -room) };
        let m = moved(&s, k, dx, dy);
        let Ok(world) = World::new(m.clone()) else {
            // Rounding the move may put an end on a disk's rim: nothing to plan.
            return Ok(());
        };
        for name in ["rrt", "rrt_connect", "mrrt", "visibility"] {
            let lim = if name == "visibility" { Map::new() } else { params(json!({"max_iterations": 3000})) };
            let r = registry::plan(&world, name, seed, &lim).unwrap();
            let checked = if name == "visibility" {
                // Its polyline joins the ends of its arcs by chords: the pieces are the path.
                pieces_ok(&m, &inflated(&m), &r.path.pieces, r.path.min_turn_radius, false)
            } else {
                check_result(&m, &r)
            };
            if let Err(err) = checked {
                return Err(TestCaseError::fail(format!("{name} at scale {k}, shift {dx}: {err}")));
            }
        }
    }
}

#[test]
fn magnitudes_beyond_the_allowed_range_are_refused_by_name() {
    let base = mrrt_core::scenarios::default_scenario();
    for (k, dx, field) in [
        (1.0, 2e6, "bounds[0]"),
        (1e5, 0.0, "bounds[2]"),
        (1e-6, 0.0, "bounds"),
    ] {
        let err = Scenario::validate(&moved(&base, k, dx, 0.0)).unwrap_err();
        assert_eq!(err.field, field, "{err}");
    }
    let mut huge = base.clone();
    huge.obstacles[0] = ObstacleSpec::Circle {
        center: Point::new(5.0, 5.0),
        radius: 1e153,
    };
    let err = huge.validate().unwrap_err();
    assert_eq!(err.field, "obstacles[0].radius", "{err}");
    assert!(err.message.contains("1e153 is out of range"), "{err}");
}

proptest! {
    // 150 walls worlds; PROPTEST_CASES raises it.
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(150), ..ProptestConfig::default() })]

    /// M-RRT's default pipeline on walls worlds, where the escape from the search's homotopy
    /// class rebuilds much of the path: every path is free by the linear scan, the same seed
    /// gives the same path bit for bit, and escaping never lengthens the polyline (with no
    /// room to turn, so that one polyline is simplified: with it, whether the polyline is
    /// pulled tight against the obstacles depends on how much the escaped one turns).
    #[test]
    fn mrrt_default_on_walls_is_free_deterministic_and_no_longer_for_escaping(
        s in common::walls_strategy(),
        seed in 0u64..1000,
    ) {
        let world = World::new(s.clone()).unwrap();
        let on = registry::plan(&world, "mrrt", seed, &Map::new()).unwrap();
        if let Err(e) = check_result(&s, &on) {
            return Err(TestCaseError::fail(format!("mrrt default: {e}")));
        }
        let again = registry::plan(&world, "mrrt", seed, &Map::new()).unwrap();
        let bits = |r: &PlanResult| -> Vec<u64> {
            r.path.polyline.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits()]).chain([r.path.length.to_bits()]).collect()
        };
        prop_assert_eq!(bits(&on), bits(&again));
        prop_assert_eq!(&on.path.pieces, &again.path.pieces);
        let on = registry::plan(&world, "mrrt", seed, &params(json!({"turn_margin": 0.0}))).unwrap();
        let off = registry::plan(&world, "mrrt", seed, &params(json!({"escape": false, "turn_margin": 0.0}))).unwrap();
        prop_assert_eq!(on.status, off.status);
        // A repaired polyline may be longer: feasibility of the turns comes first. Two ways
        // tightened to the same shortest path differ by rounding (a tree's, a guide's).
        if on.ok() && !on.path.repair.needed && !off.path.repair.needed {
            prop_assert!(length(&on.path.polyline) <= length(&off.path.polyline) + 1e-7);
        }
    }
}

/// Three walls from alternate sides, their disks' rims bending less tightly than R_min: the
/// way turns round every end, and M-RRT's default plan, which keeps room to turn while it
/// searches and prunes, ends pulled tight round the ends, within 0.3 % of the exact optimum
/// and nearer the disks than that room.
#[test]
fn mrrt_default_pulls_its_path_tight_round_wall_ends() {
    let mut disks = vec![];
    for (x, y0, y1) in [(20.0, -1.0, 22.0), (40.0, 8.0, 31.0), (60.0, -1.0, 22.0)] {
        let n = ((y1 - y0) / 0.8) as usize;
        disks.extend((0..=n).map(|k| (x, y0 + (y1 - y0) * k as Real / n as Real, 1.0)));
    }
    let s = common::disk_scenario(80.0, 30.0, Some(0.2), &disks, (5.0, 5.0), (75.0, 5.0));
    let world = World::new(s.clone()).unwrap();
    let exact = mrrt_core::reference::shortest_path(world.disks(), s.start, s.goal);
    assert!(exact.ok());
    let turn = params(json!({"min_turn_radius": 0.5}));
    for seed in 0..10 {
        let r = registry::plan(&world, "mrrt", seed, &turn).unwrap();
        check_result(&s, &r).unwrap();
        assert!(r.path.curvature_ok, "seed {seed}");
        assert!(
            r.path.length < exact.length * 1.003,
            "seed {seed}: {} against {}",
            r.path.length,
            exact.length
        );
        // The room to turn is 0.25 R_min = 0.125 m.
        let nearest = r
            .path
            .polyline
            .windows(2)
            .flat_map(|w| {
                inflated(&s)
                    .into_iter()
                    .map(move |(c, rad)| Segment::new(w[0], w[1]).dist_to_point(c) - rad)
            })
            .fold(Real::INFINITY, Real::min);
        assert!(nearest < 0.05, "seed {seed}: {nearest}");
    }
}
