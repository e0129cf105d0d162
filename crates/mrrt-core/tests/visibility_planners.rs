//! The exact planner `visibility` through the facade: valid, never longer than the straight
//! line or any sampling planner's path, and the record the tools read.

mod common;

use common::{check_path, world_strategy};
use mrrt_core::geometry::{Aabb, Disk, Point, Real, Segment};
use mrrt_core::params::ParameterError;
use mrrt_core::planners::Status;
use mrrt_core::reference::ShortestPath;
use mrrt_core::registry;
use mrrt_core::world::{
    ObstacleSpec, Scenario, World, DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS,
};
use mrrt_core::Piece;
use mrrt_core::PlanResult;
use proptest::prelude::*;
use serde_json::{json, Map, Value};

fn inflated(s: &Scenario) -> (Aabb, Vec<Disk>) {
    let rr = s.robot_radius();
    let mut v: Vec<Disk> = s
        .obstacles
        .iter()
        .map(|o| match o {
            ObstacleSpec::Circle { center, radius } => Disk::new(*center, radius + rr),
        })
        .collect();
    for (set, default) in [
        (&s.static_nodes, DEFAULT_STATIC_RADIUS),
        (&s.mobile_nodes, DEFAULT_MOBILE_RADIUS),
    ] {
        if let Some(set) = set {
            let r = set.radius.unwrap_or(default);
            v.extend(set.positions.iter().map(|p| Disk::new(*p, r + rr)));
        }
    }
    (s.workspace().inflate(-rr), v)
}

fn polyline_length(p: &[Point]) -> Real {
    p.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// The exact record is valid and no longer than anything another planner returned.
fn compare(s: &Scenario, exact: &PlanResult, others: &[PlanResult]) -> Result<(), String> {
    let (b, disks) = inflated(s);
    let p = ShortestPath {
        status: exact.status,
        pieces: exact.path.pieces.clone(),
        length: exact.path.length,
        polyline: exact.path.polyline.clone(),
        stats: Default::default(),
        seconds: 0.0,
    };
    let straight = s.start.dist(s.goal);
    if exact.ok() {
        check_path(b, &disks, &p, s.start, s.goal)?;
        if exact.path.length < straight - 1e-9 {
            return Err(format!(
                "shorter than the straight line: {} < {straight}",
                exact.path.length
            ));
        }
        let seg = Segment::new(s.start, s.goal);
        if disks
            .iter()
            .all(|d| seg.dist_to_point(d.center) >= d.radius)
            && (exact.path.length - straight).abs() > 1e-9 * straight
        {
            return Err(format!(
                "the straight line is free but the path is {} long",
                exact.path.length
            ));
        }
    } else if exact.status != Status::NoPath {
        return Err(format!("status {:?}", exact.status));
    }
    for o in others.iter().filter(|o| o.ok()) {
        if !exact.ok() {
            return Err(format!(
                "{} found a path but the exact planner says {:?}",
                o.planner, exact.status
            ));
        }
        for (what, len) in [
            ("final", o.path.length),
            ("raw", polyline_length(&o.raw_path)),
            ("pruned", polyline_length(&o.path.polyline)),
        ] {
            if exact.path.length > len * (1.0 + 1e-9) {
                return Err(format!(
                    "{} {what} path {len} is shorter than the exact {}",
                    o.planner, exact.path.length
                ));
            }
        }
    }
    Ok(())
}

fn params(v: Value) -> Map<String, Value> {
    v.as_object().unwrap().clone()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    #[test]
    fn exact_paths_are_valid_and_never_longer_than_a_planners(s in world_strategy(), seed in 0u64..1000) {
        let world = World::new(s.clone()).unwrap();
        let exact = registry::plan(&world, "visibility", seed, &Map::new()).unwrap();
        let budget = json!({"max_iterations": 20000, "time_limit": 30.0});
        let mut paper = params(budget.clone());
        paper.insert("preset".into(), "paper".into());
        let others = [registry::plan(&world, "mrrt", seed, &params(budget)).unwrap(), registry::plan(&world, "mrrt", seed, &paper).unwrap()];
        if let Err(e) = compare(&s, &exact, &others) {
            return Err(TestCaseError::fail(e));
        }
    }
}

#[test]
fn paper_maps_exact_and_no_longer_than_the_planners() {
    for i in 0..5 {
        for seed in 0..4 {
            let s = mrrt_core::scenarios::PaperMap::series(i).generate(seed);
            let world = World::new(s.clone()).unwrap();
            let exact = registry::plan(&world, "visibility", seed, &Map::new()).unwrap();
            assert!(exact.ok(), "map {i} seed {seed}: {:?}", exact.status);
            let others: Vec<PlanResult> = ["mrrt", "rrt_connect"]
                .iter()
                .map(|n| registry::plan(&world, n, seed, &Map::new()).unwrap())
                .collect();
            compare(&s, &exact, &others).unwrap_or_else(|e| panic!("map {i} seed {seed}: {e}"));
        }
    }
}

#[test]
fn the_facade_record_of_the_exact_planner() {
    assert!(registry::planner_names().contains(&"visibility"));
    let names: Vec<&str> = registry::param_specs("visibility")
        .unwrap()
        .iter()
        .map(|p| p.name)
        .collect();
    assert_eq!(
        names,
        vec!["time_limit", "clearance", "goal_radius", "min_turn_radius"]
    );
    let bad = registry::resolve("visibility", &params(json!({"prune": true}))).unwrap_err();
    assert!(
        matches!(&bad, ParameterError::UnknownName { owner: Some(o), .. } if o == "visibility"),
        "{bad}"
    );
    assert!(registry::resolve("visibility", &params(json!({"time_limit": -1.0}))).is_err());
    let s = mrrt_core::scenarios::PaperMap::series(4).generate(3);
    let world = World::new(s.clone()).unwrap();
    let r = registry::plan(
        &world,
        "visibility",
        0,
        &params(json!({"min_turn_radius": 0.5})),
    )
    .unwrap();
    assert!(r.ok() && r.tree.points.is_empty() && r.path.corners.is_empty());
    assert_eq!(r.raw_path, r.path.polyline);
    assert_eq!(
        (r.raw_path.first(), r.raw_path.last()),
        (Some(&s.start), Some(&s.goal))
    );
    let radii: Vec<Real> = r
        .path
        .pieces
        .iter()
        .filter_map(|p| p.as_arc().map(|a| a.radius))
        .collect();
    assert!(
        !radii.is_empty(),
        "a paper map is not crossed in a straight line"
    );
    let kappa = 1.0 / radii.iter().cloned().fold(Real::INFINITY, Real::min);
    assert!((r.path.max_curvature - kappa).abs() < 1e-12);
    assert_eq!(r.path.curvature_ok, kappa <= 1.0 / 0.5);
    assert!((r.path.length - r.path.pieces.iter().map(Piece::length).sum::<Real>()).abs() < 1e-9);
    assert!(
        r.timing.search > 0.0 && r.timing.total >= r.timing.search && r.stats.collision_checks > 0
    );
    let json: Value = serde_json::from_str(&r.to_json()).unwrap();
    assert_eq!(
        json["params"],
        json!({"time_limit": 10.0, "min_turn_radius": 0.5})
    );
    let arc = json["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["type"] == "arc")
        .expect("an arc piece");
    for field in ["center", "radius", "start_angle", "end_angle"] {
        assert!(!arc[field].is_null(), "{field}");
    }
}
