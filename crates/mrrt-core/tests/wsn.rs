//! The sensor-network mission on the built-in `wsn` map, checked against its own promises
//! with geometry that does not use the mission's code: paths free of the grown obstacles,
//! nodes never closer than their radii plus the gap at any step, steps no longer than the
//! speed allows, and coverage that the repair raises.

use mrrt_core::registry;
use mrrt_core::scenarios::wsn_scenario;
use mrrt_core::wsn::{coverage_fraction, WsnError};
use mrrt_core::{Disk, Point, Scenario};
use serde_json::{json, Map, Value};

fn params(v: Value) -> Map<String, Value> {
    v.as_object().unwrap().clone()
}

#[test]
fn the_default_mission_repairs_coverage_without_contact() {
    let s = wsn_scenario(0);
    let r = registry::wsn_mission(&s, &Map::new()).expect("the built-in mission runs");
    println!(
        "before {:.4} after failure {:.4} after repair {:.4}, length {:.1}, {:.2} s",
        r.coverage_before,
        r.coverage_after_failure,
        r.coverage_after_repair,
        r.total_length,
        r.timing.total
    );
    assert_eq!(r.failed.len(), 20);
    assert!(r.coverage_after_failure < r.coverage_before);
    assert!(r.coverage_after_repair > r.coverage_after_failure + 0.01);
    let moved: Vec<_> = r.nodes.iter().filter(|n| n.status == "moved").collect();
    assert_eq!(
        moved.len(),
        5,
        "{:?}",
        r.nodes.iter().map(|n| n.status).collect::<Vec<_>>()
    );
    // Steps at most speed x time_step; every trajectory starts at its node and ends at its target.
    let vdt = r.speed * r.time_step;
    for (i, tr) in r.trajectories.iter().enumerate() {
        assert_eq!(Point::new(tr[0][1], tr[0][2]), r.nodes[i].start);
        if let Some(j) = r.assignment[i] {
            let last = tr.last().unwrap();
            assert!(Point::new(last[1], last[2]).dist(r.targets[j]) < 1e-9);
        }
        for w in tr.windows(2) {
            assert!((w[1][0] - w[0][0] - r.time_step).abs() < 1e-9);
            assert!(Point::new(w[0][1], w[0][2]).dist(Point::new(w[1][1], w[1][2])) <= vdt);
        }
    }
    // Pairwise separation at every common step (held at the ends).
    let at = |tr: &Vec<[f64; 3]>, k: usize| {
        let p = tr[k.min(tr.len() - 1)];
        Point::new(p[1], p[2])
    };
    let steps = r.trajectories.iter().map(Vec::len).max().unwrap();
    for a in 0..5 {
        for b in a + 1..5 {
            for k in 0..steps {
                let d = at(&r.trajectories[a], k).dist(at(&r.trajectories[b], k));
                assert!(
                    d >= 2.0 * r.node_radius + vdt,
                    "nodes {a} {b} at step {k}: {d}"
                );
            }
        }
    }
    // Every sampled position clear of the obstacles and static nodes by the node radius.
    for tr in &r.trajectories {
        for p in tr {
            let q = Point::new(p[1], p[2]);
            for o in &s.obstacles {
                let mrrt_core::world::ObstacleSpec::Circle { center, radius } = o;
                assert!(q.dist(*center) >= radius + r.node_radius);
            }
            for c in &s.static_nodes.as_ref().unwrap().positions {
                assert!(q.dist(*c) >= 0.1 + r.node_radius);
            }
        }
    }
    // The report's coverage is the exact area of its own discs.
    let statics = &s.static_nodes.as_ref().unwrap().positions;
    let mut discs: Vec<Disk> = statics
        .iter()
        .enumerate()
        .filter(|(i, _)| !r.failed.contains(i))
        .map(|(_, p)| Disk::new(*p, 8.0))
        .collect();
    assert!((coverage_fraction(&discs, s.workspace()) - r.coverage_after_failure).abs() < 1e-12);
    discs.extend(
        r.assignment
            .iter()
            .flatten()
            .map(|&j| Disk::new(r.targets[j], 8.0)),
    );
    assert!((coverage_fraction(&discs, s.workspace()) - r.coverage_after_repair).abs() < 1e-12);
    // Same seed, same mission.
    let again = registry::wsn_mission(&s, &Map::new()).unwrap();
    assert_eq!(again.trajectories, r.trajectories);
    assert_eq!(again.cost_matrix, r.cost_matrix);
}

#[test]
fn missing_sensing_radius_and_bad_parameters_are_named() {
    let mut s: Scenario = wsn_scenario(1);
    s.static_nodes.as_mut().unwrap().sensing_radius = None;
    match registry::wsn_mission(&s, &Map::new()) {
        Err(WsnError::Scenario(e)) => assert_eq!(e.field, "static_nodes.sensing_radius"),
        other => panic!("{other:?}"),
    }
    let s = wsn_scenario(1);
    for (k, v) in [
        ("time_step", json!(0.5)),
        ("no_such", json!(1)),
        ("step", json!(-1)),
    ] {
        match registry::wsn_mission(&s, &params(json!({ k: v }))) {
            Err(WsnError::Parameter(e)) => assert_eq!(e.name(), k),
            other => panic!("{k}: {other:?}"),
        }
    }
}

#[test]
fn failures_are_validated_by_field_and_drawn_by_seed() {
    let base = wsn_scenario(2);
    let n = base.static_nodes.as_ref().unwrap().positions.len();
    let with = |f: Value| {
        let mut v = serde_json::to_value(&base).unwrap();
        v["failures"] = f;
        Scenario::from_json_str(&v.to_string())
    };
    for (f, field) in [
        (json!({"nodes": [1, n]}), "failures.nodes[1]"),
        (json!({"nodes": [4, 2, 4]}), "failures.nodes[2]"),
        (json!({"count": n + 1}), "failures.count"),
        (json!({"count": 2, "nodes": [1]}), "failures"),
        (json!({"nodes": [1], "seed": 3}), "failures.seed"),
        (json!({"cont": 2}), "failures"),
    ] {
        let e = with(f.clone()).expect_err(&f.to_string());
        assert!(e.field.starts_with(field), "{f}: {e}");
    }
    let a = with(json!({"count": 7, "seed": 5})).unwrap();
    let drawn = a.failures.as_ref().unwrap().resolve(n);
    assert_eq!(
        drawn,
        with(json!({"count": 7, "seed": 5}))
            .unwrap()
            .failures
            .unwrap()
            .resolve(n)
    );
    assert_ne!(
        drawn,
        with(json!({"count": 7, "seed": 6}))
            .unwrap()
            .failures
            .unwrap()
            .resolve(n)
    );
    assert!(drawn.windows(2).all(|w| w[0] < w[1]) && drawn.len() == 7 && drawn[6] < n);
    let listed = with(json!({"nodes": [9, 3]})).unwrap();
    assert_eq!(listed.failures.unwrap().resolve(n), vec![3, 9]);
}

// Two nodes the same distance from a 1 m gap in a wall, both sent beyond it: one waits.
#[test]
fn two_nodes_sent_through_one_gap_keep_apart_and_one_waits() {
    let mut wall: Vec<f64> = (0..6).map(|k| 11.5 + 1.8 * k as f64).collect();
    wall.extend((0..6).map(|k| 8.5 - 1.8 * k as f64));
    let statics: Vec<[f64; 2]> = [3.0, 9.0, 15.0]
        .iter()
        .flat_map(|&x| [3.0, 10.0, 17.0].map(|y| [x, y]))
        .collect();
    let obstacles: Vec<Value> = wall
        .iter()
        .map(|y| json!({"type": "circle", "center": [20.0, y], "radius": 1.0}))
        .collect();
    let text = json!({
        "format": "mrrt-scenario/1", "bounds": [0, 0, 40, 20],
        "robot": {"radius": 0.2, "speed": 1.0},
        "obstacles": obstacles,
        "static_nodes": {"radius": 0.1, "sensing_radius": 4.0, "positions": statics},
        "mobile_nodes": {"radius": 0.2, "positions": [[14, 6], [14, 14]]},
        "start": [1, 1], "goal": [2, 2]
    })
    .to_string();
    let s = Scenario::from_json_str(&text).unwrap();
    let r = registry::wsn_mission(&s, &Map::new()).unwrap();
    assert!(r.targets.iter().all(|t| t.x > 21.0), "{:?}", r.targets);
    assert!(r.nodes.iter().all(|n| n.status == "moved"));
    let waits: Vec<f64> = r.nodes.iter().map(|n| n.wait).collect();
    assert!(
        waits.iter().any(|&w| w > 0.0) && waits.contains(&0.0),
        "{waits:?}"
    );
    let (a, b) = (&r.trajectories[0], &r.trajectories[1]);
    for k in 0..a.len().max(b.len()) {
        let p = a[k.min(a.len() - 1)];
        let q = b[k.min(b.len() - 1)];
        let d = Point::new(p[1], p[2]).dist(Point::new(q[1], q[2]));
        assert!(
            d >= 2.0 * r.node_radius + r.speed * r.time_step,
            "step {k}: {d}"
        );
    }
}

#[test]
fn a_mission_file_may_leave_start_and_goal_out() {
    // `mrrt wsn` refused a mission file without `start` and `goal`, which it never reads.
    let mut given = serde_json::to_value(wsn_scenario(0)).unwrap();
    let mut bare = given.clone();
    let obj = bare.as_object_mut().unwrap();
    obj.remove("start");
    obj.remove("goal");
    assert_eq!(
        mrrt_core::wsn::fill_unused_fields(&mut given),
        Vec::<&str>::new()
    );
    assert_eq!(
        mrrt_core::wsn::fill_unused_fields(&mut bare),
        vec!["start", "goal"]
    );
    let [x0, y0, x1, y1] = wsn_scenario(0).bounds;
    assert_eq!(bare["start"], json!([0.5 * (x0 + x1), 0.5 * (y0 + y1)]));
    let (a, b): (Scenario, Scenario) = (
        serde_json::from_value(given).unwrap(),
        serde_json::from_value(bare).unwrap(),
    );
    let (ra, rb) = (
        registry::wsn_mission(&a, &Map::new()).unwrap(),
        registry::wsn_mission(&b, &Map::new()).unwrap(),
    );
    assert_eq!(ra.targets, rb.targets);
    assert_eq!(ra.total_length, rb.total_length);
    let mut odd = json!({"bounds": "wide"});
    assert!(mrrt_core::wsn::fill_unused_fields(&mut odd).is_empty());
}

/// A mission across a wall with one door (x from 20 to 21, the door at y from 9 to 11) between
/// the working nodes and the failed ones, the wall (and more) given by `map`: the scenario's
/// map fields. Checked with the caller's own geometry: `gap(p)` is the distance from `p` to the
/// obstacles (0 inside one), `free(p)` whether a sample point lies in the free area. Targets and
/// every trajectory sample keep the node radius from the obstacles, and the free coverage the
/// report gives is a dense count of sample points over the free area.
fn door_mission(map: Value, gap: impl Fn(Point) -> f64, free: impl Fn(Point) -> bool) {
    let statics: Vec<[f64; 2]> = [4.0, 11.0, 17.0, 26.0, 34.0]
        .iter()
        .flat_map(|&x| [4.0, 10.0, 16.0].map(|y| [x, y]))
        .collect();
    let failed = 9..15;
    let mut scenario = json!({
        "format": "mrrt-scenario/1", "bounds": [0, 0, 40, 20],
        "robot": {"radius": 0.2, "speed": 1.0},
        "static_nodes": {"radius": 0.1, "sensing_radius": 4.0, "positions": statics},
        "mobile_nodes": {"radius": 0.2, "positions": [[8, 7], [8, 13]]},
        "failures": {"nodes": failed.clone().collect::<Vec<_>>()},
        "start": [1, 1], "goal": [2, 2]
    });
    for (k, v) in map.as_object().expect("map fields") {
        scenario[k] = v.clone();
    }
    let s = Scenario::from_json_str(&scenario.to_string()).unwrap();
    let r = registry::wsn_mission(&s, &Map::new()).unwrap();
    println!(
        "targets {:?}, lengths {:?}, free coverage {:?}",
        r.targets,
        r.nodes.iter().map(|n| n.length).collect::<Vec<_>>(),
        r.free_coverage
    );
    assert!(r.targets.iter().any(|t| t.x > 21.0), "{:?}", r.targets);
    for t in &r.targets {
        assert!(gap(*t) >= r.node_radius, "target {t:?} in a wall");
    }
    let moved = r.nodes.iter().filter(|n| n.status == "moved").count();
    assert!(
        moved >= 1,
        "{:?}",
        r.nodes.iter().map(|n| n.status).collect::<Vec<_>>()
    );
    for tr in &r.trajectories {
        for p in tr {
            let q = Point::new(p[1], p[2]);
            assert!(
                gap(q) >= r.node_radius - 1e-9,
                "{q:?} is {} from a wall",
                gap(q)
            );
        }
    }
    let discs_of = |failed_too: bool, repaired: bool| {
        let mut d: Vec<Disk> = statics
            .iter()
            .enumerate()
            .filter(|(i, _)| failed_too || !failed.contains(i))
            .map(|(_, p)| Disk::new(Point::new(p[0], p[1]), 4.0))
            .collect();
        if repaired {
            for (i, n) in r.nodes.iter().enumerate() {
                if n.status == "moved" {
                    d.push(Disk::new(
                        r.targets[r.assignment[i].unwrap()],
                        r.mobile_sensing_radius,
                    ));
                }
            }
        }
        d
    };
    // Sample points on a 0.05 m lattice over the free area.
    let lattice: Vec<Point> = (0..800)
        .flat_map(|i| {
            (0..400).map(move |j| Point::new((i as f64 + 0.5) * 0.05, (j as f64 + 0.5) * 0.05))
        })
        .filter(|&p| free(p))
        .collect();
    let counted = |discs: &[Disk]| {
        let cov = lattice
            .iter()
            .filter(|&&p| discs.iter().any(|d| p.dist(d.center) < d.radius))
            .count();
        cov as f64 / lattice.len() as f64
    };
    let want = [
        counted(&discs_of(true, false)),
        counted(&discs_of(false, false)),
        counted(&discs_of(false, true)),
    ];
    for (got, want) in r.free_coverage.iter().zip(want) {
        assert!(
            (got - want).abs() < 2e-3,
            "free coverage {got} vs counted {want}"
        );
    }
    assert!(
        r.free_coverage[2] > r.free_coverage[1] + 0.02,
        "{:?}",
        r.free_coverage
    );
}

// On an occupancy grid: the wall of cells, and a short wall in the far room.
#[test]
fn a_mission_on_a_grid_goes_through_the_door_and_repairs_the_free_coverage() {
    let (w, h) = (40usize, 20usize);
    let blocked = |c: usize, r: usize| (c == 20 && !(9..11).contains(&r)) || (c == 30 && r < 6);
    // Rows top down, as a map file is drawn: row 0 is the top (y from 19 to 20).
    let rows: Vec<String> = (0..h)
        .map(|top| {
            let r = h - 1 - top;
            (0..w)
                .map(|c| if blocked(c, r) { '#' } else { '.' })
                .collect()
        })
        .collect();
    let cells: Vec<(f64, f64)> = (0..w)
        .flat_map(|c| (0..h).map(move |row| (c, row)))
        .filter(|&(c, row)| blocked(c, row))
        .map(|(c, row)| (c as f64, row as f64))
        .collect();
    let gap = |p: Point| {
        cells
            .iter()
            .map(|&(x, y)| {
                let dx = (x - p.x).max(p.x - x - 1.0).max(0.0);
                let dy = (y - p.y).max(p.y - y - 1.0).max(0.0);
                (dx * dx + dy * dy).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    door_mission(
        json!({"grid": {"rows": rows, "resolution": 1.0, "origin": [0, 0]}}),
        gap,
        |p| !blocked(p.x as usize, p.y as usize),
    );
}

// Among polygons: the wall as two rectangles, a triangle and a square with a square hole in
// the far room; inside tests by crossing numbers, distances to the edges.
#[test]
fn a_mission_among_polygons_goes_through_the_door_and_repairs_the_free_coverage() {
    let rings: Vec<Vec<Vec<[f64; 2]>>> = vec![
        vec![vec![[20.0, 0.0], [21.0, 0.0], [21.0, 9.0], [20.0, 9.0]]],
        vec![vec![[20.0, 11.0], [21.0, 11.0], [21.0, 20.0], [20.0, 20.0]]],
        vec![vec![[28.0, 2.0], [33.0, 3.0], [29.0, 6.0]]],
        vec![
            vec![[36.0, 11.0], [39.5, 11.0], [39.5, 15.0], [36.0, 15.0]],
            vec![[37.0, 12.0], [37.0, 14.0], [38.5, 14.0], [38.5, 12.0]],
        ],
    ];
    let pt = |p: &[f64; 2]| Point::new(p[0], p[1]);
    let crossing_odd = |ring: &Vec<[f64; 2]>, p: Point| {
        let mut odd = false;
        for k in 0..ring.len() {
            let (u, v) = (pt(&ring[k]), pt(&ring[(k + 1) % ring.len()]));
            if (u.y > p.y) != (v.y > p.y) && p.x < u.x + (p.y - u.y) / (v.y - u.y) * (v.x - u.x) {
                odd = !odd;
            }
        }
        odd
    };
    let inside = |p: Point| {
        rings
            .iter()
            .any(|poly| crossing_odd(&poly[0], p) && !poly[1..].iter().any(|h| crossing_odd(h, p)))
    };
    let edge_gap = |p: Point| {
        let mut best = f64::INFINITY;
        for ring in rings.iter().flatten() {
            for k in 0..ring.len() {
                let (a, b) = (pt(&ring[k]), pt(&ring[(k + 1) % ring.len()]));
                let ab = b - a;
                let t = ((p - a).dot(ab) / ab.dot(ab)).clamp(0.0, 1.0);
                best = best.min(p.dist(a + ab * t));
            }
        }
        best
    };
    door_mission(
        json!({"polygons": {"shapes": rings}}),
        |p| if inside(p) { 0.0 } else { edge_gap(p) },
        |p| !inside(p),
    );
}
