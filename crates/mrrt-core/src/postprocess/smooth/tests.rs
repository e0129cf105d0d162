use super::*;
use crate::geometry::{Aabb, Disk};
use crate::path::polyline_length;
use crate::sampling::Rng;
use crate::world::DiskWorld;

fn empty(side: Real) -> DiskWorld {
    DiskWorld::new(
        Aabb::new(Point::new(-side, -side), Point::new(side, side)),
        vec![],
        0.0,
    )
}

fn opts(r: Real, mode: SmoothMode) -> SmoothOptions {
    SmoothOptions {
        min_turn_radius: r,
        mode,
    }
}

/// Continuity (exact: each piece starts where the last ended), G1 (unit tangents within
/// 1e-9 plus rounding of the control points), start and end kept.
fn assert_chain(s: &Smoothed, path: &[Point]) {
    let first = s.pieces.first().expect("pieces");
    assert_eq!(first.start(), path[0]);
    assert_eq!(s.pieces.last().unwrap().end(), *path.last().unwrap());
    let sharp: Vec<Point> = s
        .corners
        .iter()
        .filter(|c| c.cut == 0.0)
        .map(|c| c.point)
        .collect();
    for w in s.pieces.windows(2) {
        assert_eq!(
            w[0].end(),
            w[1].start(),
            "gap between {:?} and {:?}",
            w[0],
            w[1]
        );
        if sharp.contains(&w[0].end()) {
            continue;
        }
        let (t0, t1) = (w[0].end_tangent().unwrap(), w[1].start_tangent().unwrap());
        let scale = w[0].end().x.abs().max(w[0].end().y.abs()) + 1.0;
        let size = |p: &Piece| {
            if let Piece::QuadBezier(q) = p {
                q.p0.dist(q.p1).min(q.p1.dist(q.p2))
            } else {
                p.length()
            }
        };
        let tol = 1e-9 + 1e-15 * scale / size(&w[0]).min(size(&w[1]));
        assert!(
            t0.dist(t1) <= tol,
            "not G1: {t0:?} vs {t1:?} between {:?} and {:?}",
            w[0],
            w[1]
        );
    }
}

#[test]
fn corner_curvature_peaks_at_the_middle_and_the_required_cut_meets_r_min() {
    let r_min = 1.7;
    for &alpha in &[0.2f64, 0.9, 1.6, 2.5, 3.1] {
        let u_in = Point::new(1.0, 0.0);
        let u_out = Point::new(alpha.cos(), alpha.sin());
        let lo = r_min * (alpha / 2.0).cos() / (alpha / 2.0).sin().powi(2);
        let q = QuadBezier::new(u_in * lo, Point::default(), u_out * lo);
        assert!(
            (q.curvature(0.5).abs() * r_min - 1.0).abs() < 1e-9,
            "alpha {alpha}"
        );
        assert!((q.max_curvature() * r_min - 1.0).abs() < 1e-9);
        for i in 0..=2000 {
            assert!(q.curvature(i as Real / 2000.0).abs() * r_min <= 1.0 + 1e-9);
        }
        // A shorter cut is too tight.
        let q2 = QuadBezier::new(u_in * (0.99 * lo), Point::default(), u_out * (0.99 * lo));
        assert!(q2.max_curvature() * r_min > 1.005);
        // The smoother reports the same required cut.
        let w = empty(100.0);
        let path = [u_in * 50.0, Point::default(), u_out * 50.0];
        let s = smooth(&w, &path, &opts(r_min, SmoothMode::Optimal));
        assert_eq!(s.corners.len(), 1);
        assert!((s.corners[0].required_cut - lo).abs() < 1e-9 * lo);
        assert!((s.corners[0].interior_angle - alpha).abs() < 1e-12);
    }
}

#[test]
fn unit_curve_length_is_linear_in_the_cut() {
    // The curve for cut d is the unit curve scaled by d about the vertex.
    let (u_in, u_out) = (Point::new(1.0, 0.0), Point::new(0.7f64.cos(), 0.7f64.sin()));
    let c1 = QuadBezier::new(u_in, Point::default(), u_out).length();
    for d in [0.01, 0.5, 3.0, 40.0] {
        let q = QuadBezier::new(u_in * d, Point::default(), u_out * d);
        assert!((q.length() - d * c1).abs() < 1e-12 * d.max(1.0));
    }
}

#[test]
fn pieces_are_continuous_g1_and_as_long_as_their_sum() {
    let w = empty(50.0);
    let path = [
        Point::new(-40.0, -40.0),
        Point::new(-10.0, -35.0),
        Point::new(-20.0, 0.0),
        Point::new(10.0, 5.0),
        Point::new(12.0, 30.0),
        Point::new(40.0, 40.0),
    ];
    for mode in [SmoothMode::Optimal, SmoothMode::Paper] {
        let s = smooth(&w, &path, &opts(2.0, mode));
        assert_chain(&s, &path);
        let sum: Real = s.pieces.iter().map(Piece::length).sum();
        assert_eq!(s.length, sum);
        assert!(s.length < polyline_length(&path));
        // Paper's greedy rule may leave a corner short of the radius; Optimal does not here.
        if mode == SmoothMode::Optimal {
            assert!(s.curvature_ok, "{:?}", s.corners);
            assert!(s.max_curvature <= 0.5 * (1.0 + 1e-9));
        }
        assert_eq!(
            s.corners.iter().map(|c| c.index).collect::<Vec<_>>(),
            vec![1, 2, 3, 4]
        );
    }
}

#[test]
fn mode_none_keeps_the_polyline() {
    let w = empty(20.0);
    let path = [
        Point::new(0.0, 0.0),
        Point::new(5.0, 0.0),
        Point::new(5.0, 5.0),
    ];
    let s = smooth(&w, &path, &opts(1.0, SmoothMode::None));
    assert_eq!(
        s.pieces,
        vec![
            Piece::Line {
                a: path[0],
                b: path[1]
            },
            Piece::Line {
                a: path[1],
                b: path[2]
            }
        ]
    );
    assert_eq!(s.max_curvature, Real::INFINITY);
    assert!(!s.curvature_ok && s.length == 10.0);
    // A straight path is fine in every mode.
    let straight = smooth(&w, &[path[0], path[1]], &opts(1.0, SmoothMode::None));
    assert!(straight.curvature_ok && straight.max_curvature == 0.0 && straight.corners.is_empty());
}

#[test]
fn duplicates_and_collinear_points_are_dropped() {
    let w = empty(20.0);
    let path = [
        Point::new(0.0, 0.0),
        Point::new(0.0, 0.0),
        Point::new(2.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(4.0, 6.0),
    ];
    let s = smooth(&w, &path, &opts(1.0, SmoothMode::Optimal));
    assert_eq!(s.corners.len(), 1);
    assert_eq!(s.corners[0].index, 3);
    assert_chain(&s, &path);
    // The corner takes the whole 4 m leg: a curve, then the rest of the second leg.
    assert!(
        matches!(s.pieces[..], [Piece::QuadBezier(_), Piece::Line { .. }]),
        "{:?}",
        s.pieces
    );
}

// The sharp corner's lower bound exceeds its legs: the nearest feasible choice is the longest
// cut, and the report says what curvature that reaches.
#[test]
fn infeasible_corner_reports_the_curvature_reached() {
    let w = empty(20.0);
    let alpha: Real = 0.4;
    let path = [
        Point::new(3.0, 0.0),
        Point::new(0.0, 0.0),
        Point::new(3.0 * alpha.cos(), 3.0 * alpha.sin()),
    ];
    let r_min = 2.0;
    for mode in [SmoothMode::Optimal, SmoothMode::Paper] {
        let s = smooth(&w, &path, &opts(r_min, mode));
        let c = &s.corners[0];
        assert!(c.required_cut > 3.0 && !c.feasible && !s.curvature_ok);
        assert!((c.cut - 3.0).abs() < 1e-12 && (c.max_cut - 3.0).abs() < 1e-12);
        let reached = (alpha / 2.0).cos() / (3.0 * (alpha / 2.0).sin().powi(2));
        assert!(
            (c.curvature - reached).abs() < 1e-9 * reached,
            "{} vs {reached}",
            c.curvature
        );
        assert!((s.max_curvature - reached).abs() < 1e-9 * reached);
        assert!(c.curvature * r_min > 1.0);
        assert_chain(&s, &path);
    }
}

#[test]
fn obstacle_inside_the_turn_limits_the_cut() {
    // A right angle at the origin, legs along +x and +y, a disk in the corner.
    let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
    let disk = Disk::new(Point::new(2.0, 2.0), 1.0);
    let w = DiskWorld::new(bounds, vec![disk], 0.0);
    let path = [
        Point::new(10.0, 0.0),
        Point::new(0.0, 0.0),
        Point::new(0.0, 10.0),
    ];
    let s = smooth(&w, &path, &opts(0.5, SmoothMode::Optimal));
    let c = &s.corners[0];
    assert!(c.max_cut < 10.0 && c.max_cut > c.required_cut, "{c:?}");
    assert_eq!(c.cut, c.max_cut);
    // The limit is where the curve touches the disk (distance r), less the millionth the
    // limit backs off: the distance is r to within about 1e-6 of the cut.
    let q = QuadBezier::new(
        Point::new(c.cut, 0.0),
        Point::default(),
        Point::new(0.0, c.cut),
    );
    let gap = q.dist_to_point(disk.center) - 1.0;
    assert!(gap >= 0.0 && gap < 2e-6 * c.cut, "{gap}");
    assert!(s.curvature_ok);
    assert_chain(&s, &path);
}

// A disk inscribed in the corner, tangent to both legs at distance f = ρ / tan(α/2) from the
// vertex: the region first touches it when the curve's ends reach the tangent points, so the
// largest cut is f (less the millionth the exact check backs off at a tangency).
#[test]
fn inscribed_disk_caps_the_cut_at_its_tangent_points() {
    let bounds = Aabb::new(Point::new(-30.0, -30.0), Point::new(30.0, 30.0));
    for &(alpha, rho) in &[(1.0f64, 1.0f64), (2.0, 0.5), (2.8, 3.0), (0.4, 0.2)] {
        let h = alpha / 2.0;
        let f = rho / h.tan();
        let centre = Point::new(h.cos(), h.sin()) * (rho / h.sin());
        // (A hair smaller, so that the legs are free under rounding.)
        let w = DiskWorld::new(bounds, vec![Disk::new(centre, rho * (1.0 - 1e-14))], 0.0);
        let (u_in, u_out) = (Point::new(1.0, 0.0), Point::new(alpha.cos(), alpha.sin()));
        let path = [u_in * (f + 5.0), Point::default(), u_out * (f + 5.0)];
        let s = smooth(&w, &path, &opts(0.01, SmoothMode::Optimal));
        let c = &s.corners[0];
        assert!(
            c.max_cut <= f * (1.0 + 1e-6) && c.max_cut >= f * (1.0 - 2e-6),
            "alpha {alpha}: {} vs {f}",
            c.max_cut
        );
        assert_eq!(c.cut, c.max_cut);
        assert!(s.curvature_ok, "{s:?}");
        assert_chain(&s, &path);
    }
}

#[test]
fn paper_mode_serves_the_sharpest_corner_first() {
    // Two corners sharing a 4 m leg; the sharper one (at index 2) takes all it can.
    let w = empty(50.0);
    let path = [
        Point::new(-20.0, -5.0),
        Point::new(0.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(-10.0, 8.0),
    ];
    let s = smooth(&w, &path, &opts(0.1, SmoothMode::Paper));
    let (c1, c2) = (&s.corners[0], &s.corners[1]);
    assert!(c2.interior_angle < c1.interior_angle);
    assert!((c2.cut - 4.0).abs() < 1e-12, "{c2:?}");
    assert_eq!(c1.cut, 0.0);
    assert!(
        c1.curvature == Real::INFINITY
            && !c1.feasible
            && s.max_curvature == Real::INFINITY
            && !s.curvature_ok
    );
    // Optimal shares the leg and meets both turning radii.
    let o = smooth(&w, &path, &opts(0.1, SmoothMode::Optimal));
    assert!(o.curvature_ok && o.corners[0].cut > 0.0);
    assert!((o.corners[0].cut + o.corners[1].cut - 4.0).abs() < 1e-9);
    assert_chain(&o, &path);
    assert_chain(&s, &path);
}

fn random_world(r: &mut Rng) -> (DiskWorld, Vec<Disk>) {
    let k = (r.unit() * 12.0) as usize;
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(50.0, 50.0));
    let disks = r.disks(k, bounds, (0.3, 4.3));
    (DiskWorld::new(bounds, disks.clone(), 0.0), disks)
}

#[test]
fn optimal_saves_at_least_as_much_as_paper() {
    let mut r = Rng::new(11);
    let mut compared = 0;
    for _ in 0..600 {
        let (w, _) = random_world(&mut r);
        let n = 3 + (r.unit() * 6.0) as usize;
        let Some(path) = r.walk(&w, n) else {
            continue;
        };
        let rm = 0.2 + r.unit() * 2.0;
        let p = smooth(&w, &path, &opts(rm, SmoothMode::Paper));
        let o = smooth(&w, &path, &opts(rm, SmoothMode::Optimal));
        if p.curvature_ok {
            compared += 1;
            assert!(o.curvature_ok, "{path:?}");
            assert!(
                o.length <= p.length + 1e-9 * (1.0 + p.length),
                "{} > {} for {path:?}",
                o.length,
                p.length
            );
        }
    }
    assert!(compared > 80, "{compared}");
}

/// The oracle for Optimal, end to end: saving `Σ (2 − c(α_i)) d_i` with `c` from dense
/// Simpson integration of the unit curve, maximised over a grid of the cuts each corner
/// allows (reported lo/hi) that respect the shared legs.
#[test]
fn optimal_beats_a_grid_search_over_the_cuts() {
    let mut r = Rng::new(5);
    let mut tested = 0;
    while tested < 80 {
        let (w, _) = random_world(&mut r);
        let n = 4 + (r.unit() * 3.0) as usize; // 2–4 corners
        let Some(path) = r.walk(&w, n) else {
            continue;
        };
        let rm = 0.1 + r.unit();
        let o = smooth(&w, &path, &opts(rm, SmoothMode::Optimal));
        if o.corners.len() != n - 2 || !o.curvature_ok {
            continue;
        }
        tested += 1;
        let simpson = |q: &QuadBezier| {
            let m = 2000;
            let h = 1.0 / m as Real;
            let mut s = q.derivative(0.0).norm() + q.derivative(1.0).norm();
            for i in 1..m {
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * q.derivative(i as Real * h).norm();
            }
            s * h / 3.0
        };
        let weights: Vec<Real> = (1..n - 1)
            .map(|j| {
                let u_in = (path[j - 1] - path[j]).normalized().unwrap();
                let u_out = (path[j + 1] - path[j]).normalized().unwrap();
                2.0 - simpson(&QuadBezier::new(u_in, Point::default(), u_out))
            })
            .collect();
        let legs: Vec<Real> = path.windows(2).map(|p| p[0].dist(p[1])).collect();
        let m = weights.len();
        let g = 24usize;
        let mut best: Real = Real::NEG_INFINITY;
        let mut idx = vec![0usize; m];
        loop {
            let d: Vec<Real> = (0..m)
                .map(|k| {
                    let c = &o.corners[k];
                    c.required_cut + (c.max_cut - c.required_cut) * idx[k] as Real / g as Real
                })
                .collect();
            if (0..m - 1).all(|k| d[k] + d[k + 1] <= legs[k + 1]) {
                best = best.max((0..m).map(|k| weights[k] * d[k]).sum());
            }
            let mut k = 0;
            while k < m && idx[k] == g {
                idx[k] = 0;
                k += 1;
            }
            if k == m {
                break;
            }
            idx[k] += 1;
        }
        let saved = polyline_length(&path) - o.length;
        assert!(
            saved >= best - 1e-7,
            "saved {saved} < grid {best} for {path:?}"
        );
    }
}

#[test]
fn same_input_same_output() {
    let mut r = Rng::new(99);
    for _ in 0..100 {
        let (w, _) = random_world(&mut r);
        let Some(path) = r.walk(&w, 6) else {
            continue;
        };
        for mode in [SmoothMode::Optimal, SmoothMode::Paper] {
            let a = smooth(&w, &path, &opts(1.0, mode));
            let b = smooth(&w, &path, &opts(1.0, mode));
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }
}
