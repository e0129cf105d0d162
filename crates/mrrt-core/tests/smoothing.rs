//! Smoothing against brute force over random worlds: random disks in a box, random free
//! polylines (random walks of free segments), every mode. Each returned piece chain must start
//! and end where the polyline does, be continuous and G1, be collision-free by dense sampling
//! against every disk (nothing shared with the grid index or the exact queries), meet the
//! turning radius wherever it says so, never be longer than the polyline, be no longer in
//! Optimal mode than in Paper mode when Paper is feasible, and be the same bit for bit on the
//! same input.

use mrrt_core::path::polyline_length;
use mrrt_core::postprocess::{smooth, smooth_with_repair, SmoothMode, SmoothOptions, Smoothed};
use mrrt_core::{Aabb, CollisionChecker, Disk, DiskWorld, Piece, Point, Real, Rng};
use proptest::prelude::*;

const SIDE: Real = 40.0;

fn world(rng: &mut Rng) -> (DiskWorld, Vec<Disk>) {
    let k = (rng.unit() * 25.0) as usize;
    let disks: Vec<Disk> = (0..k)
        .map(|_| {
            Disk::new(
                Point::new(rng.unit() * SIDE, rng.unit() * SIDE),
                0.2 + rng.unit() * 3.5,
            )
        })
        .collect();
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(SIDE, SIDE));
    (DiskWorld::new(bounds, disks.clone(), 0.0), disks)
}

/// A random walk of free segments, `n` points (or `None` when the walk gets stuck).
fn walk(rng: &mut Rng, w: &DiskWorld, n: usize) -> Option<Vec<Point>> {
    let mut p = vec![Point::new(rng.unit() * SIDE, rng.unit() * SIDE)];
    if !w.point_free(p[0]) {
        return None;
    }
    for _ in 0..100 {
        if p.len() == n {
            return Some(p);
        }
        let a = rng.unit() * std::f64::consts::TAU;
        let last = *p.last().unwrap();
        let q = last + Point::new(a.cos(), a.sin()) * (0.5 + rng.unit() * 14.0);
        if w.segment_free(last, q) {
            p.push(q);
        }
    }
    None
}

/// Brute force: 600 points along each piece (plus its exact end points), each at least
/// `r − 1e-9` from every disk centre and inside the box.
fn brute_free(disks: &[Disk], piece: &Piece) -> bool {
    let inside =
        |x: Point| x.x >= -1e-9 && x.y >= -1e-9 && x.x <= SIDE + 1e-9 && x.y <= SIDE + 1e-9;
    let ok = |x: Point| inside(x) && disks.iter().all(|d| x.dist(d.center) >= d.radius - 1e-9);
    ok(piece.start()) && ok(piece.end()) && (1..600).all(|i| ok(piece.eval(i as Real / 600.0)))
}

fn check(disks: &[Disk], path: &[Point], s: &Smoothed, r_min: Real) -> Result<(), TestCaseError> {
    prop_assert!(!s.pieces.is_empty());
    prop_assert_eq!(s.pieces[0].start(), path[0]);
    prop_assert_eq!(s.pieces.last().unwrap().end(), *path.last().unwrap());
    let sharp: Vec<Point> = s
        .corners
        .iter()
        .filter(|c| c.cut == 0.0)
        .map(|c| c.point)
        .collect();
    for w in s.pieces.windows(2) {
        prop_assert_eq!(w[0].end(), w[1].start());
        if sharp.contains(&w[0].end()) {
            continue;
        }
        let (t0, t1) = (w[0].end_tangent().unwrap(), w[1].start_tangent().unwrap());
        // Unit tangents agree within 1e-9, plus the rounding of the control points relative
        // to the smaller of the two pieces.
        let size = |p: &Piece| {
            if let Piece::QuadBezier(q) = p {
                q.p0.dist(q.p1).min(q.p1.dist(q.p2))
            } else {
                p.length()
            }
        };
        let tol = 1e-9 + 1e-15 * SIDE / size(&w[0]).min(size(&w[1]));
        prop_assert!(
            t0.dist(t1) <= tol,
            "not G1 ({}) between {:?} and {:?}",
            t0.dist(t1),
            w[0],
            w[1]
        );
    }
    for p in &s.pieces {
        prop_assert!(brute_free(disks, p), "piece collides: {:?}", p);
    }
    let sum: Real = s.pieces.iter().map(Piece::length).sum();
    prop_assert!((s.length - sum).abs() <= 1e-12 * (1.0 + sum));
    if s.curvature_ok {
        for p in &s.pieces {
            prop_assert!(
                r_min <= 0.0 || p.max_curvature() * r_min <= 1.0 + 1e-9,
                "curvature {} > 1/{}",
                p.max_curvature(),
                r_min
            );
        }
        prop_assert!(r_min <= 0.0 || s.max_curvature * r_min <= 1.0 + 1e-9);
    }
    for c in &s.corners {
        if c.feasible {
            prop_assert!(c.curvature * r_min <= 1.0 + 1e-9 || r_min <= 0.0);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn smoothing_matches_brute_force(seed in any::<u64>(), n in 3usize..10, r_choice in 0usize..4) {
        let mut rng = Rng::new(seed);
        let (w, disks) = world(&mut rng);
        let Some(path) = walk(&mut rng, &w, n) else { return Ok(()) };
        let r_min = [0.0, 0.3, 1.0, 3.0][r_choice];
        let lp = polyline_length(&path);
        let mut paper_len = None;
        for mode in [SmoothMode::None, SmoothMode::Paper, SmoothMode::Optimal] {
            let opts = SmoothOptions { min_turn_radius: r_min, mode };
            let s = smooth(&w, &path, &opts);
            check(&disks, &path, &s, r_min)?;
            prop_assert!(s.length <= lp * (1.0 + 1e-12) + 1e-12, "{:?} lengthened {} -> {}", mode, lp, s.length);
            // Same input, same output, bit for bit.
            let again = smooth(&w, &path, &opts);
            prop_assert_eq!(format!("{s:?}"), format!("{again:?}"));
            match mode {
                SmoothMode::Paper if s.curvature_ok => paper_len = Some(s.length),
                SmoothMode::Optimal => {
                    if let Some(pl) = paper_len {
                        prop_assert!(s.curvature_ok, "Paper feasible, Optimal not: {:?}", path);
                        prop_assert!(s.length <= pl + 1e-9 * (1.0 + pl), "Optimal {} > Paper {}", s.length, pl);
                    }
                }
                _ => {}
            }
        }
    }

    #[test]
    fn repaired_smoothing_is_free_and_keeps_the_ends(seed in any::<u64>(), n in 3usize..8) {
        let mut rng = Rng::new(seed);
        let (w, disks) = world(&mut rng);
        let Some(path) = walk(&mut rng, &w, n) else { return Ok(()) };
        let r_min = 0.5 + rng.unit() * 2.5;
        let opts = SmoothOptions { min_turn_radius: r_min, mode: SmoothMode::Optimal };
        let plain = smooth(&w, &path, &opts);
        let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
        prop_assert_eq!(poly[0], path[0]);
        prop_assert_eq!(*poly.last().unwrap(), *path.last().unwrap());
        for q in poly.windows(2) {
            prop_assert!(w.segment_free(q[0], q[1]));
        }
        check(&disks, &poly, &s, r_min)?;
        prop_assert_eq!(rep.needed, !plain.curvature_ok);
        prop_assert_eq!(rep.succeeded, s.curvature_ok);
        if !rep.needed {
            prop_assert_eq!(&s, &plain);
        }
        // Repair never makes things worse: at most as many infeasible corners.
        let bad = |s: &Smoothed| s.corners.iter().filter(|c| !c.feasible).count();
        prop_assert!(bad(&s) <= bad(&plain));
    }
}
