use super::*;
use crate::geometry::{Aabb, Disk};
use crate::path::Piece;
use crate::world::{CollisionChecker, DiskWorld};

fn brute_free(disks: &[Disk], p: &Piece) -> bool {
    (0..=4000).all(|i| {
        let x = p.eval(i as Real / 4000.0);
        disks.iter().all(|d| x.dist(d.center) >= d.radius - 1e-9)
    })
}

// A sharp turn (about 17°) on 10 m legs with R_min = 1 m needs a 47 m cut; a disk just
// outside the vertex stops the vertex from moving out, so the repair must split.
#[test]
fn sharp_corner_next_to_an_obstacle_is_repaired() {
    let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(30.0, 30.0));
    let disks = vec![Disk::new(Point::new(11.5, 0.5), 1.0)];
    let w = DiskWorld::new(bounds, disks.clone(), 0.0);
    let path = [
        Point::new(0.0, 0.0),
        Point::new(10.0, 0.0),
        Point::new(0.0, 3.0),
    ];
    for p in path.windows(2) {
        assert!(w.segment_free(p[0], p[1]));
    }
    // (Paper mode cannot use a split: its sharpest half takes the whole chamfer.)
    {
        let mode = SmoothMode::Optimal;
        let opts = SmoothOptions {
            min_turn_radius: 1.0,
            mode,
        };
        let plain = smooth(&w, &path, &opts);
        assert!(!plain.curvature_ok && !plain.corners[0].feasible);
        let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
        assert!(rep.needed && rep.succeeded, "{mode:?}: {rep:?}");
        assert!(
            rep.actions.iter().any(|a| a.starts_with("split")),
            "{rep:?}"
        );
        assert!(s.curvature_ok && s.max_curvature <= 1.0 + 1e-9);
        assert_eq!((poly[0], *poly.last().unwrap()), (path[0], path[2]));
        assert_eq!(
            (s.pieces[0].start(), s.pieces.last().unwrap().end()),
            (path[0], path[2])
        );
        for p in &s.pieces {
            assert!(brute_free(&disks, p), "{p:?}");
        }
        for q in poly.windows(2) {
            assert!(w.segment_free(q[0], q[1]));
        }
    }
}

// A tight path over a small disk (radius 0.5 < R_min = 2): both legs tangent to it, so
// the cut stops at the tangent points, far short of what the turn needs. No chamfer is free
// (it would cross the disk); moving the vertex up gives the curve room.
#[test]
fn corner_wrapped_tightly_around_a_small_obstacle_is_moved_out() {
    let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
    let rho: Real = 0.5;
    let disks = vec![Disk::new(Point::new(0.0, 0.0), rho)];
    let w = DiskWorld::new(bounds, disks.clone(), 0.0);
    let h = 10.0 * rho / (100.0 - rho * rho).sqrt() * (1.0 + 1e-12);
    let path = [
        Point::new(-10.0, 0.0),
        Point::new(0.0, h),
        Point::new(10.0, 0.0),
    ];
    for p in path.windows(2) {
        assert!(w.segment_free(p[0], p[1]), "{p:?}");
    }
    let opts = SmoothOptions {
        min_turn_radius: 2.0,
        mode: SmoothMode::Optimal,
    };
    let plain = smooth(&w, &path, &opts);
    assert!(
        !plain.curvature_ok && plain.corners[0].max_cut < 0.5 * plain.corners[0].required_cut,
        "{:?}",
        plain.corners
    );
    let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
    assert!(rep.succeeded, "{rep:?}");
    assert!(rep.actions.iter().any(|a| a.starts_with("move")), "{rep:?}");
    assert!(s.curvature_ok && s.max_curvature <= 0.5 * (1.0 + 1e-9));
    assert_eq!((poly[0], *poly.last().unwrap()), (path[0], path[2]));
    for p in &s.pieces {
        assert!(brute_free(&disks, p), "{p:?}");
    }
}

#[test]
fn feasible_paths_are_left_alone() {
    let w = DiskWorld::new(
        Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0)),
        vec![],
        0.0,
    );
    let path = [
        Point::new(1.0, 1.0),
        Point::new(10.0, 1.0),
        Point::new(10.0, 10.0),
    ];
    let opts = SmoothOptions {
        min_turn_radius: 1.0,
        mode: SmoothMode::Optimal,
    };
    let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
    assert_eq!(poly, path.to_vec());
    assert_eq!(s, smooth(&w, &path, &opts));
    assert_eq!(
        rep,
        RepairReport {
            needed: false,
            succeeded: true,
            attempts: 0,
            actions: vec![]
        }
    );
}
