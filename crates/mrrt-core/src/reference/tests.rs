//! Hand-computed cases: every expected length below is worked out from the geometry, not taken
//! from the planner.

use super::*;
use crate::geometry::{Aabb, Disk, Segment};
use std::f64::consts::PI;

fn world(max: (Real, Real), disks: &[(Real, Real, Real)]) -> DiskWorld {
    let disks = disks
        .iter()
        .map(|&(x, y, r)| Disk::new(Point::new(x, y), r))
        .collect();
    DiskWorld::new(
        Aabb::new(Point::new(0.0, 0.0), Point::new(max.0, max.1)),
        disks,
        0.0,
    )
}

/// Continuity, ends, length, and freedom by dense sampling against every disk (no index).
fn check(w: &DiskWorld, p: &ShortestPath, start: Point, goal: Point) {
    assert_eq!(p.status, Status::Exact);
    assert_eq!(p.pieces.first().unwrap().start(), start);
    assert_eq!(p.pieces.last().unwrap().end(), goal);
    for pair in p.pieces.windows(2) {
        assert!(
            pair[0].end().dist(pair[1].start()) < 1e-12,
            "gap between {pair:?}"
        );
    }
    assert!((p.length - p.pieces.iter().map(Piece::length).sum::<Real>()).abs() < 1e-12);
    let b = w.bounds();
    for piece in &p.pieces {
        for k in 0..=2000 {
            let q = piece.eval(k as Real / 2000.0);
            assert!(b.inflate(1e-9).contains(q), "{q:?} leaves the bounds");
            for d in w.disks() {
                assert!(q.dist(d.center) >= d.radius - 1e-9, "{q:?} inside {d:?}");
            }
        }
    }
    assert_eq!(p.polyline.first(), Some(&start));
    assert_eq!(p.polyline.last(), Some(&goal));
}

fn arcs(p: &ShortestPath) -> Vec<Piece> {
    p.pieces
        .iter()
        .filter(|q| matches!(q, Piece::Arc { .. }))
        .copied()
        .collect()
}

#[test]
fn one_disk_two_tangents_and_an_arc() {
    for (d, r) in [(4.0, 1.0), (3.0, 2.5), (9.0, 0.3)] {
        let w = world((30.0, 30.0), &[(15.0, 15.0, r)]);
        let (s, g) = (Point::new(15.0 - d, 15.0), Point::new(15.0 + d, 15.0));
        let p = shortest_path(&w, s, g);
        check(&w, &p, s, g);
        let expected = 2.0 * (d * d - r * r).sqrt() + r * (PI - 2.0 * (r / d).acos());
        assert!(
            (p.length - expected).abs() < 1e-12,
            "d {d} r {r}: {} vs {expected}",
            p.length
        );
        assert_eq!(p.pieces.len(), 3);
        assert_eq!(arcs(&p).len(), 1);
        assert!((p.max_curvature() - 1.0 / r).abs() < 1e-12);
        assert_eq!(p.polyline.len(), 4, "start, two tangent points, goal");
    }
}

#[test]
fn two_separate_disks_outer_bitangent() {
    // Both disks on the line y = 0: the path runs over (or under) both, along y = ±1 between.
    let w = world((40.0, 20.0), &[(10.0, 10.0, 1.0), (15.0, 10.0, 1.0)]);
    let (s, g) = (Point::new(5.0, 10.0), Point::new(20.0, 10.0));
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    let expected = 2.0 * 24f64.sqrt() + 2.0 * (PI / 2.0 - 0.2f64.acos()) + 5.0;
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
    assert_eq!(arcs(&p).len(), 2);
}

#[test]
fn two_separate_disks_inner_bitangent() {
    // Point-symmetric about m = (10, 0) + offset: over the first disk, under the second, the
    // inner bitangent through m. Each half is a one-disk path from an end to m.
    let (ox, oy) = (5.0, 5.0);
    let w = world(
        (30.0, 10.0),
        &[(ox + 5.0, oy - 0.5, 1.5), (ox + 15.0, oy + 0.5, 1.5)],
    );
    let (s, g) = (Point::new(ox, oy), Point::new(ox + 20.0, oy));
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    let d = 25.25f64.sqrt();
    let theta = PI - 0.1f64.atan() - (1.5 / d).acos(); // clockwise arrival over the top
    let expected = 2.0 * (2.0 * (d * d - 2.25).sqrt() + 1.5 * (2.0 * theta - PI));
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
    let turns: Vec<Real> = arcs(&p)
        .iter()
        .map(|a| a.as_arc().unwrap().sweep().signum())
        .collect();
    assert_eq!(
        turns,
        vec![-1.0, 1.0],
        "clockwise over the first, counter-clockwise under the second"
    );
    let m = Point::new(ox + 10.0, oy);
    let Piece::Line { a, b } = p.pieces[2] else {
        panic!("the bitangent is the third piece")
    };
    assert!(Segment::new(a, b).dist_to_point(m) < 1e-12);
}

/// A wall of overlapping disks across x = 10 from the floor to y = 8.5 and from y = 11.5 to
/// the ceiling; both halves cross the walls of the workspace.
fn wall(with_plug: bool) -> Vec<(Real, Real, Real)> {
    let mut v: Vec<(Real, Real, Real)> = (0..6)
        .flat_map(|k| {
            [
                (10.0, 1.5 * k as Real, 1.0),
                (10.0, 20.0 - 1.5 * k as Real, 1.0),
            ]
        })
        .collect();
    if with_plug {
        v.push((10.0, 10.0, 1.6));
    }
    v
}

#[test]
fn a_wall_of_overlapping_disks_with_a_gap() {
    let w = world((20.0, 20.0), &wall(false));
    let (s, g) = (Point::new(2.0, 2.0), Point::new(18.0, 2.0));
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    // Over the top disk of the lower half, (10, 7.5): symmetric about x = 10.
    let (dx, dy) = (-8.0, -5.5);
    let d2: Real = dx * dx + dy * dy;
    let theta = Real::atan2(dy, dx) - (1.0 / d2.sqrt()).acos() + 2.0 * PI;
    let expected = 2.0 * (d2 - 1.0).sqrt() + (2.0 * theta - PI);
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
    let arc = arcs(&p)[0].as_arc().unwrap();
    assert_eq!((arc.center, arc.radius), (Point::new(10.0, 7.5), 1.0));
}

#[test]
fn a_closed_wall_or_a_ring_means_no_path() {
    let w = world((20.0, 20.0), &wall(true));
    let p = shortest_path(&w, Point::new(2.0, 2.0), Point::new(18.0, 2.0));
    assert_eq!((p.status, p.status.as_str()), (Status::NoPath, "no_path"));
    assert!(p.pieces.is_empty() && p.length.is_infinite() && p.polyline.is_empty());
    // The goal enclosed by a ring of 40 overlapping disks.
    let ring: Vec<(Real, Real, Real)> = (0..40)
        .map(|k| {
            let a = k as Real * 2.0 * PI / 40.0;
            (30.0 + 6.0 * a.cos(), 20.0 + 6.0 * a.sin(), 1.0)
        })
        .collect();
    let w = world((60.0, 40.0), &ring);
    let p = shortest_path(&w, Point::new(2.0, 2.0), Point::new(30.0, 20.0));
    assert_eq!(p.status, Status::NoPath);
    // Inside the ring the straight segment is free.
    let p = shortest_path(&w, Point::new(27.0, 20.0), Point::new(33.0, 20.0));
    check(&w, &p, Point::new(27.0, 20.0), Point::new(33.0, 20.0));
    assert!((p.length - 6.0).abs() < 1e-12);
}

#[test]
fn start_equal_to_goal_and_invalid_ends() {
    let w = world((10.0, 10.0), &[(5.0, 5.0, 1.0)]);
    let s = Point::new(2.0, 2.0);
    let p = shortest_path(&w, s, s);
    assert_eq!(
        (p.status, p.length, p.polyline.clone()),
        (Status::Exact, 0.0, vec![s, s])
    );
    assert_eq!(p.pieces, vec![Piece::Line { a: s, b: s }]);
    assert_eq!(
        shortest_path(&w, Point::new(5.0, 5.5), s).status,
        Status::InvalidStart
    );
    assert_eq!(
        shortest_path(&w, s, Point::new(11.0, 5.0)).status,
        Status::InvalidGoal
    );
    // A start on a disk's boundary is free (touching is allowed).
    let on = Point::new(4.0, 5.0);
    let p = shortest_path(&w, on, Point::new(6.0, 5.0));
    check(&w, &p, on, Point::new(6.0, 5.0));
    assert!(
        (p.length - PI).abs() < 1e-9,
        "half the circle: {}",
        p.length
    );
}

#[test]
fn a_corridor_along_the_workspace_wall() {
    // Two overlapping disks touch the floor y = 0 and cross the ceiling y = 9: the only way
    // past runs along the floor from (10, 0) to (18, 0), touching both disks and the wall.
    let w = world((30.0, 9.0), &[(10.0, 5.0, 5.0), (18.0, 5.0, 5.0)]);
    let (s, g) = (Point::new(2.0, 4.0), Point::new(26.0, 4.0));
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    let theta = Real::atan2(-1.0, -8.0) + (5.0 / 65f64.sqrt()).acos(); // counter-clockwise arrival
    let expected = 2.0 * (40f64.sqrt() + 5.0 * (-PI / 2.0 - theta)) + 8.0;
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
    let along: Vec<_> = p
        .pieces
        .iter()
        .filter(|q| matches!(q, Piece::Line { a, b } if a.y.abs() < 1e-12 && b.y.abs() < 1e-12))
        .collect();
    assert!(
        along.len() == 1 && (along[0].length() - 8.0).abs() < 1e-12,
        "{:?}",
        p.pieces
    );
}

#[test]
fn an_arc_that_would_leave_the_bounds_is_not_used() {
    // The disk dips 0.05 m below the floor. Under it, the tangent points from start and goal
    // lie inside the bounds but the arc between them does not: the path must go over the top.
    let w = world((20.0, 10.0), &[(10.0, 1.95, 2.0)]);
    let (s, g) = (Point::new(7.5, 0.5), Point::new(12.5, 0.5));
    let (beta, d) = (
        Real::atan2(-1.45, -2.5),
        (2.5f64 * 2.5 + 1.45 * 1.45).sqrt(),
    );
    let gamma = (2.0 / d).acos();
    let under = beta + gamma; // counter-clockwise arrival below
    assert!(
        1.95 + 2.0 * under.sin() > 0.0,
        "the precondition: the tangent point is inside"
    );
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    let over = beta - gamma + 2.0 * PI;
    let expected = 2.0 * (d * d - 4.0).sqrt() + 2.0 * (2.0 * over - PI);
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
    let under_len = 2.0 * (d * d - 4.0).sqrt() + 2.0 * (-PI - 2.0 * under);
    assert!(
        under_len < expected,
        "the rejected way under would have been shorter"
    );
}

#[test]
fn overlapping_and_nested_disks_are_wrapped_as_their_union() {
    // Two overlapping disks and one inside the first: the path wraps the union's outline,
    // crossing from one circle to the other on their common outer tangent.
    let w = world(
        (30.0, 20.0),
        &[
            (12.0, 10.0, 2.0),
            (15.0, 10.0, 2.0),
            (12.5, 10.0, 1.0),
            (12.0, 10.0, 2.0),
        ],
    );
    let (s, g) = (Point::new(5.0, 10.0), Point::new(22.0, 10.0));
    let p = shortest_path(&w, s, g);
    check(&w, &p, s, g);
    // Symmetric about x = 13.5; per side a tangent of length sqrt(49 - 4) and an arc up to
    // the top, then the outer tangent y = 12 of length 3.
    let expected = 2.0 * (45f64.sqrt() + 2.0 * (PI / 2.0 - (2.0 / 7.0f64).acos())) + 3.0;
    assert!(
        (p.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        p.length
    );
}

#[test]
fn the_reported_pieces_pass_the_exact_checker() {
    let w = world(
        (30.0, 20.0),
        &[(10.0, 10.0, 2.0), (16.0, 12.0, 1.5), (13.0, 7.0, 1.0)],
    );
    let p = shortest_path(&w, Point::new(2.0, 10.0), Point::new(28.0, 10.0));
    assert!(p.ok());
    for piece in p.pieces.iter().filter(|q| q.as_arc().is_some()) {
        assert!(w.piece_free(piece), "{piece:?}");
    }
    let clear = Piece::Arc {
        center: Point::new(10.0, 10.0),
        radius: 2.5,
        start_angle: 0.0,
        end_angle: 1.0,
    };
    assert!(w.piece_free(&clear));
    let bad = Piece::Arc {
        center: Point::new(13.0, 10.0),
        radius: 2.5,
        start_angle: -2.0,
        end_angle: -1.2,
    };
    assert!(!w.piece_free(&bad), "its middle enters the disk at (13, 7)");
    let inside = Piece::Arc {
        center: Point::new(3.0, 10.0),
        radius: 3.5,
        start_angle: 0.0,
        end_angle: 2.0,
    };
    let out = Piece::Arc {
        center: Point::new(3.0, 10.0),
        radius: 3.5,
        start_angle: 0.0,
        end_angle: 4.0,
    };
    assert!(
        w.piece_free(&inside) && !w.piece_free(&out),
        "the longer one reaches x = -0.5"
    );
}

#[test]
fn the_pruning_bounds_never_exceed_a_path() {
    // The disk bound against the smallest |s − x| + |x − g| over points sampled on the disk.
    let mut seed = 11u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    for _ in 0..2000 {
        let d = Disk::new(Point::new(next() * 20.0, next() * 20.0), 0.1 + next() * 6.0);
        let (s, g) = (
            Point::new(next() * 20.0, next() * 20.0),
            Point::new(next() * 20.0, next() * 20.0),
        );
        let lb = node::through_disk(s, g, &d);
        let best = (0..720)
            .map(|k| {
                let a = k as Real * PI / 360.0;
                let x = d.center + Point::new(a.cos(), a.sin()) * d.radius;
                x.dist(s) + x.dist(g)
            })
            .fold(Real::INFINITY, Real::min);
        assert!(
            lb <= best + 1e-12,
            "{d:?} {s:?} {g:?}: bound {lb} above {best}"
        );
    }
}
