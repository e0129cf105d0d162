//! The exact planner `visibility` against an oracle that shares nothing with it: a dense
//! visibility graph over polygons circumscribing every disk (brute-force segment checks, no
//! index, no tangents); its paths checked by dense sampling against every disk; and the exact
//! arc check against dense sampling.

mod common;

use common::{check_path, Lcg};
use mrrt_core::geometry::{Aabb, CircleArc, Disk, Point, Real, Segment};
use mrrt_core::planners::Status;
use mrrt_core::reference::shortest_path;
use mrrt_core::world::{CollisionChecker, DiskWorld, RequiredOnly};
use mrrt_core::Piece;
use std::f64::consts::{PI, TAU};

/// Shortest path over the vertices of an m-gon circumscribing each disk (its edges touch the
/// circle, so a path can wrap the disk), the start and the goal, with every segment checked
/// against every disk. Its length exceeds the exact one by the discretisation (≈ (π/m)²/3
/// relative where it wraps), never falls short of it, and it may miss gaps narrower than
/// r (1/cos(π/m) − 1). Dijkstra on the complete graph, edges checked when they would improve.
fn oracle(b: Aabb, disks: &[Disk], s: Point, g: Point, m: usize) -> Option<Real> {
    let mut pts = vec![s, g];
    for d in disks {
        let rr = d.radius / (PI / m as Real).cos() * (1.0 + 1e-12);
        for k in 0..m {
            let a = TAU * k as Real / m as Real;
            let p = d.center + Point::new(a.cos(), a.sin()) * rr;
            if b.contains(p) && disks.iter().all(|e| p.dist(e.center) >= e.radius) {
                pts.push(p);
            }
        }
    }
    let free = |a: Point, c: Point| {
        let seg = Segment::new(a, c);
        disks
            .iter()
            .all(|d| seg.dist2_to_point(d.center) >= d.radius * d.radius)
    };
    let mut dist = vec![Real::INFINITY; pts.len()];
    let mut done = vec![false; pts.len()];
    dist[0] = 0.0;
    loop {
        let u = (0..pts.len())
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for v in 0..pts.len() {
            let w = dist[u] + pts[u].dist(pts[v]);
            if !done[v] && w < dist[v] && free(pts[u], pts[v]) {
                dist[v] = w;
            }
        }
    }
}

/// A small random world in [0, 20] × [0, 10]: up to six disks between a start on the left and a
/// goal on the right, overlapping each other and crossing the walls at random.
fn small_case(seed: u64) -> (Aabb, Vec<Disk>, Point, Point) {
    let mut r = Lcg(seed * 7919 + 1);
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 10.0));
    let n = 1 + (seed % 6) as usize;
    let disks: Vec<Disk> = (0..n)
        .map(|_| {
            Disk::new(
                Point::new(r.range(3.0, 17.0), r.range(-1.0, 11.0)),
                r.range(0.5, 3.5),
            )
        })
        .collect();
    let free = |p: Point| disks.iter().all(|d| p.dist(d.center) > d.radius);
    let mut pick = |x0: Real, x1: Real| loop {
        let p = Point::new(r.range(x0, x1), r.range(0.0, 10.0));
        if free(p) {
            return p;
        }
    };
    let (s, g) = (pick(0.0, 3.0), pick(17.0, 20.0));
    (b, disks, s, g)
}

#[test]
fn dense_visibility_graph_oracle_on_small_random_worlds() {
    let (mut compared, mut no_path) = (0, 0);
    for seed in 0..120 {
        let (b, disks, s, g) = small_case(seed);
        let w = DiskWorld::new(b, disks.clone(), 0.0);
        let exact = shortest_path(&w, s, g);
        let dense = oracle(b, &disks, s, g, 256);
        match exact.status {
            Status::Exact => {
                check_path(b, &disks, &exact, s, g).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                if let Some(o) = dense {
                    compared += 1;
                    assert!(
                        o >= exact.length - 1e-9,
                        "seed {seed}: a free polyline of {o} beats the exact {}",
                        exact.length
                    );
                    assert!(
                        o <= exact.length * (1.0 + 5e-4) + 1e-6,
                        "seed {seed}: oracle {o} far above the exact {}",
                        exact.length
                    );
                }
            }
            Status::NoPath => {
                no_path += 1;
                assert!(
                    dense.is_none(),
                    "seed {seed}: no path reported but the oracle found {dense:?}"
                );
            }
            other => panic!("seed {seed}: {other:?}"),
        }
    }
    assert!(compared >= 90 && no_path >= 3, "the cases should mostly be comparable, some blocked: {compared} compared, {no_path} without a path");
}

#[test]
fn a_wrapped_disk_whose_centre_lies_far_off_the_line() {
    // The path passes over A and under B within 0.04 m of the straight length, so the first
    // pass (bound 0.5 % = 1 m above it) must find it: both disks' centres have distance sums
    // 6.4 m above the straight line's, and only the sound disk bound |s − c| + |c − g| − 2r keeps
    // them (a bound without the full 2r would drop them and need a second pass).
    let b = Aabb::new(Point::new(-1.0, -20.0), Point::new(201.0, 20.0));
    let disks = vec![
        Disk::new(Point::new(4.0, -9.5), 10.0),
        Disk::new(Point::new(6.0, 10.49), 10.0),
    ];
    let (s, g) = (Point::new(0.0, 0.0), Point::new(200.0, 0.0));
    let w = DiskWorld::new(b, disks.clone(), 0.0);
    let exact = shortest_path(&w, s, g);
    check_path(b, &disks, &exact, s, g).unwrap();
    assert_eq!(
        exact.pieces.iter().filter(|p| p.as_arc().is_some()).count(),
        2,
        "{:?}",
        exact.pieces
    );
    let o = oracle(b, &disks, s, g, 256).expect("the gap is 9 cm wide");
    assert!(
        o >= exact.length - 1e-9 && o <= exact.length + 1e-4,
        "oracle {o} vs exact {}",
        exact.length
    );
    assert!(exact.length < 200.1);
    assert_eq!(exact.stats.passes, 1);
}

#[test]
fn a_rim_with_two_free_parts_for_the_same_turn() {
    // A wall L–X–R from the left workspace wall: X's top and bottom are free, its sides covered.
    // The start sits above X, so the first arrival on X (clockwise, on its top) is cheap; the
    // path must still come back under the wall and wrap X's bottom clockwise. An arrival on the
    // bottom is not dominated by the cheaper one on the top: the rim between them is covered.
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 20.0));
    let disks = vec![
        Disk::new(Point::new(2.0, 10.0), 3.5),
        Disk::new(Point::new(9.0, 10.0), 4.0),
        Disk::new(Point::new(15.0, 10.0), 3.0),
    ];
    let (s, g) = (Point::new(9.0, 16.0), Point::new(3.0, 5.5));
    let w = DiskWorld::new(b, disks.clone(), 0.0);
    let exact = shortest_path(&w, s, g);
    check_path(b, &disks, &exact, s, g).unwrap();
    let wraps_x_below = exact
        .pieces
        .iter()
        .filter_map(|p| p.as_arc())
        .any(|a| a.radius == 4.0 && a.sweep() < 0.0 && a.end().y < 10.0);
    assert!(wraps_x_below, "{:?}", exact.pieces);
    let o = oracle(b, &disks, s, g, 256).unwrap();
    assert!(
        o >= exact.length - 1e-9 && o <= exact.length * (1.0 + 5e-4),
        "oracle {o} vs exact {}",
        exact.length
    );
}

#[test]
fn exact_arc_check_matches_dense_sampling() {
    let mut r = Lcg(99);
    let disks: Vec<Disk> = (0..300)
        .map(|_| {
            Disk::new(
                Point::new(r.range(0.0, 100.0), r.range(0.0, 100.0)),
                r.range(0.2, 4.0),
            )
        })
        .collect();
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
    let w = DiskWorld::new(b, disks.clone(), 0.0);
    let (mut free, mut blocked) = (0, 0);
    for _ in 0..3000 {
        let a0 = r.range(-PI, PI);
        let arc = CircleArc::new(
            Point::new(r.range(0.0, 100.0), r.range(0.0, 100.0)),
            r.range(0.1, 8.0),
            a0,
            a0 + r.range(-TAU, TAU),
        );
        let n = 4000;
        let pts: Vec<Point> = (0..=n).map(|k| arc.eval(k as Real / n as Real)).collect();
        // Signed margin: how far the worst sample stays clear of every disk and wall (a linear
        // scan; disks too far from the arc's circle to matter skipped).
        let near: Vec<&Disk> = disks
            .iter()
            .filter(|d| d.center.dist(arc.center) <= arc.radius + d.radius + 1.0)
            .collect();
        let margin = pts
            .iter()
            .map(|q| {
                near.iter()
                    .map(|d| q.dist(d.center) - d.radius)
                    .fold(q.x.min(100.0 - q.x).min(q.y).min(100.0 - q.y), Real::min)
            })
            .fold(Real::INFINITY, Real::min);
        let exact = w.arc_free(&arc);
        let step = arc.length() / n as Real;
        if margin > step {
            assert!(exact, "{arc:?} is clear by {margin}");
            free += 1;
        } else if margin < 0.0 {
            assert!(!exact, "{arc:?} enters by {margin}");
            blocked += 1;
        }
        // The default is sound: it never calls a colliding arc free.
        if RequiredOnly(&w).arc_free(&arc) {
            assert!(exact, "{arc:?}: the default check passed a colliding arc");
        }
        let piece = Piece::Arc {
            center: arc.center,
            radius: arc.radius,
            start_angle: arc.start_angle,
            end_angle: arc.end_angle,
        };
        assert_eq!(w.piece_free(&piece), exact);
    }
    assert!(
        free > 300 && blocked > 300,
        "{free} free, {blocked} blocked"
    );
}
