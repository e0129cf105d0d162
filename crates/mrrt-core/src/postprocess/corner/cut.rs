//! How far a corner can be cut: the region a growing corner curve sweeps, and where it first
//! meets an obstacle.
//!
//! At a vertex `S` with unit leg directions `u_in`, `u_out` (interior angle α in (0, π)), the
//! corner curve for cut `d` is `B_d(t) = S + d β(t)`, `β(t) = (1−t)² u_in + t² u_out`: the
//! quadratic Bézier `(S + d u_in, S, S + d u_out)` ([`corner_curve`]). Writing a point as
//! `S + λ u_in + μ u_out`, the curve for cut `d` is the set `√λ + √μ = √d` (λ = d(1−t)²,
//! μ = d t²), so the closed region between the legs and the curve is
//!
//! ```text
//! R(d) = { S + λ u_in + μ u_out : λ, μ ≥ 0, (√λ + √μ)² ≤ d } = ⋃_{d' ≤ d} B_{d'}.
//! ```
//!
//! Every point of the cone lies on exactly one curve `B_{G(p)}`, `G = (√λ + √μ)²`, and `R(d)`
//! grows with `d`. So "`R(d)` is free" is monotone in `d`, and the largest free cut is the
//! smallest value of `G` over the obstacles: the first cut at which some curve touches one. A
//! check of the single curve `B_d` is not enough — an obstacle lying wholly between the legs
//! and `B_d` leaves `B_d` free although smaller cuts hit it — which is why the cut limit is
//! computed on the region.
//!
//! For a disk, `G` is minimised along rays from `S`: on the ray of direction `β(t)` the gauge is
//! the multiple `k` of `β(t)`, so the disk is first reached at its near intersection
//! `k(t) = (|v|² − r²) / (v·β + √(r²|β|² − (v×β)²))` (`v` the centre relative to `S`), over the
//! `t` whose rays meet the disk. [`disk_contact`] minimises `k(t)` on that interval.

use super::relax::DiskSource;
use crate::geometry::{bisect, ray_in_box, Aabb, Disk, Point, QuadBezier, Real, Segment};
use crate::world::CollisionChecker;
use std::ops::ControlFlow;

/// The corner curve for cut `d` at `apex`: the quadratic Bézier
/// `(apex + u_in·d, apex, apex + u_out·d)`, built exactly this way by everything that checks or
/// uses it, so that a cut checked free is the curve returned.
pub(crate) fn corner_curve(apex: Point, u_in: Point, u_out: Point, d: Real) -> QuadBezier {
    QuadBezier::new(apex + u_in * d, apex, apex + u_out * d)
}

/// `β(t)` for the unit cut.
fn beta(u_in: Point, u_out: Point, t: Real) -> Point {
    let s = 1.0 - t;
    u_in * (s * s) + u_out * (t * t)
}

/// The smallest cut `d` at which the corner region `R(d)` at `apex` meets the open disk
/// (`Real::INFINITY` when no cut ever does; 0 when the disk holds `apex`).
///
/// Exact up to the 1-D minimisation of `k(t)` (module doc): 16 samples over the interval of
/// rays that meet the disk, then golden-section search around the two lowest sampled minima
/// to a parameter width of ~7e-5 of the bracket (20 steps), whose error in `k` is second order
/// (~1e-10 relative, far inside the millionth the cut limit backs off). A dip narrower than the
/// sample spacing could be missed; whoever builds the curve checks it exactly (as the
/// smoother does), so that costs length, never safety.
pub(crate) fn disk_contact(apex: Point, u_in: Point, u_out: Point, disk: &Disk) -> Real {
    let v = disk.center - apex;
    let r = disk.radius;
    let vv = v.norm2();
    let rr = r * r;
    if vv < rr {
        return 0.0;
    }
    let cr = u_in.cross(u_out);
    if cr == 0.0 {
        return 0.0; // not a proper corner: nothing can be cut
    }
    let sg = cr.signum();
    // Angles from u_in, positive toward u_out; the cone is [0, alpha].
    let ang = |w: Point| (sg * u_in.cross(w)).atan2(u_in.dot(w));
    let alpha = ang(u_out);
    let vn = vv.sqrt();
    let gamma = (r / vn).min(1.0).asin();
    let phi = ang(v);
    let (mut a0, mut a1) = ((phi - gamma).max(0.0), (phi + gamma).min(alpha));
    if a0 >= a1 {
        // The disk's directions may wrap past ±π (a large disk behind the apex).
        let w0 = phi - gamma + std::f64::consts::TAU;
        if phi - gamma < -std::f64::consts::PI && w0 < alpha {
            (a0, a1) = (w0.max(0.0), alpha);
        } else {
            return Real::INFINITY;
        }
    }
    // The curve parameter whose ray has angle a: (1−t)² sin a = t² sin(α − a).
    let t_of = |a: Real| {
        let (p, q) = (a.sin().max(0.0).sqrt(), (alpha - a).sin().max(0.0).sqrt());
        if p + q > 0.0 {
            p / (p + q)
        } else {
            0.5
        }
    };
    let (t0, t1) = (t_of(a0), t_of(a1));
    let k = |t: Real| -> Real {
        let b = beta(u_in, u_out, t);
        let vb = v.dot(b);
        if vb <= 0.0 {
            return Real::INFINITY;
        }
        let vx = v.cross(b);
        let disc = (rr * b.norm2() - vx * vx).max(0.0);
        // The near root of |k β − v|² = r², in the form free of cancellation.
        (vv - rr).max(0.0) / (vb + disc.sqrt())
    };
    const N: usize = 16;
    let at = |i: usize| t0 + (t1 - t0) * (i as Real / N as Real);
    let mut f = [0.0; N + 1];
    for (i, fi) in f.iter_mut().enumerate() {
        *fi = k(at(i));
    }
    // The two lowest sampled local minima, each refined by golden-section search on the
    // bracket around it (k is smooth; it may have two dips where the disk faces the curve).
    let (mut m1, mut m2) = (usize::MAX, usize::MAX);
    for i in 0..=N {
        let left = i == 0 || f[i] <= f[i - 1];
        let right = i == N || f[i] <= f[i + 1];
        if left && right {
            if m1 == usize::MAX || f[i] < f[m1] {
                m2 = m1;
                m1 = i;
            } else if m2 == usize::MAX || f[i] < f[m2] {
                m2 = i;
            }
        }
    }
    let mut best = f.iter().copied().fold(Real::INFINITY, Real::min);
    for m in [m1, m2] {
        if m != usize::MAX {
            best = best.min(golden_min(&k, at(m.saturating_sub(1)), at((m + 1).min(N))));
        }
    }
    best
}

/// The smallest value golden-section search finds for `k` on `[lo, hi]`.
fn golden_min(k: &impl Fn(Real) -> Real, mut lo: Real, mut hi: Real) -> Real {
    const G: Real = 0.618_033_988_749_894_8;
    let mut x1 = hi - G * (hi - lo);
    let mut x2 = lo + G * (hi - lo);
    let (mut f1, mut f2) = (k(x1), k(x2));
    for _ in 0..20 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - G * (hi - lo);
            f1 = k(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + G * (hi - lo);
            f2 = k(x2);
        }
    }
    f1.min(f2)
}

/// [`CornerQueries::corner_cut_limit`](super::CornerQueries::corner_cut_limit) for disks in a box with a grid index: one visit of
/// the disks near the corner's triangle, and [`disk_contact`] for each one near enough to
/// matter (each once). When a disk sets the limit, the answer is backed off by a millionth of
/// itself: contacts are often tangencies (a leg tangent to a disk), where a cut that touches
/// exactly would fail an exact check by rounding, and a tangency separates only to second
/// order. Cost: O(cells of the triangle + disks in them).
pub(crate) fn disk_cut_limit(
    bounds: &Aabb,
    disks: &impl DiskSource,
    apex: Point,
    u_in: Point,
    u_out: Point,
    max_cut: Real,
) -> Real {
    if max_cut.is_nan() || max_cut <= 0.0 || !bounds.contains(apex) || u_in.cross(u_out) == 0.0 {
        return 0.0;
    }
    // The bounds are convex: with both leg ends inside, so is the whole region.
    let cap = max_cut
        .min(ray_in_box(bounds, apex, u_in))
        .min(ray_in_box(bounds, apex, u_out));
    let mut best = cap;
    // Disks listed in several cells are solved once (a short list of those seen, by value:
    // a source may hand out disks it builds on the fly).
    let mut seen = [Disk::new(Point::default(), Real::NAN); 16];
    let mut n_seen = 0;
    // The region lies in the triangle of the legs for the cut `cap`: its cells only.
    let triangle = [apex, apex + u_in * cap, apex + u_out * cap];
    disks.each(&triangle, |disk| {
        // R(best) lies in the triangle of the legs for cut `best`: a disk that misses it
        // cannot lower the answer.
        if !disk_meets_triangle(disk, apex, apex + u_in * best, apex + u_out * best)
            || seen[..n_seen.min(16)].contains(disk)
        {
            return ControlFlow::Continue(());
        }
        seen[n_seen % 16] = *disk;
        n_seen += 1;
        best = best.min(disk_contact(apex, u_in, u_out, disk));
        ControlFlow::Continue(())
    });
    if best < cap {
        best * (1.0 - 1e-6)
    } else {
        cap
    }
}

/// Whether the open disk meets the closed triangle `a b c`.
fn disk_meets_triangle(disk: &Disk, a: Point, b: Point, c: Point) -> bool {
    let (p, rr) = (disk.center, disk.radius * disk.radius);
    let (d1, d2, d3) = (
        (b - a).cross(p - a),
        (c - b).cross(p - b),
        (a - c).cross(p - c),
    );
    let inside = (d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0) || (d1 <= 0.0 && d2 <= 0.0 && d3 <= 0.0);
    inside
        || [(a, b), (b, c), (c, a)]
            .iter()
            .any(|&(x, y)| Segment::new(x, y).dist2_to_point(p) < rr)
}

/// Clearance certificates a region check may spend, at most.
const COVER_BUDGET: usize = 96;

/// The default [`CornerQueries::corner_cut_limit`](super::CornerQueries::corner_cut_limit): sound for any checker, conservative.
///
/// A cut is accepted only when the legs and the curve are free (exact queries) and the region
/// between them is covered by free disks: the region is split in the curve parameter and in
/// the radial scale into cells, each enclosed in a disk whose centre's clearance is at least its
/// radius (clearance is the distance to the nearest obstacle, so that disk is free). Cells that
/// cannot be certified within 96 clearance queries reject the cut; bisection then settles on
/// a certified one. Never reports a region free that is not.
pub(crate) fn generic_cut_limit<C: CollisionChecker + ?Sized>(
    c: &C,
    apex: Point,
    u_in: Point,
    u_out: Point,
    max_cut: Real,
) -> Real {
    if max_cut.is_nan() || max_cut <= 0.0 || u_in.cross(u_out) == 0.0 || !c.point_free(apex) {
        return 0.0;
    }
    let free = |d: Real| d <= 0.0 || certified_free(c, apex, u_in, u_out, d);
    if free(max_cut) {
        return max_cut;
    }
    bisect(max_cut, 50, free)
}

fn certified_free<C: CollisionChecker + ?Sized>(
    c: &C,
    apex: Point,
    u_in: Point,
    u_out: Point,
    d: Real,
) -> bool {
    let q = corner_curve(apex, u_in, u_out, d);
    if !(c.segment_free(apex, q.p0) && c.segment_free(apex, q.p2) && c.bezier_free(&q)) {
        return false;
    }
    // Cells (k0, k1, t0, t1): the points apex + k β(t).
    let mut stack: Vec<(Real, Real, Real, Real)> = vec![(0.0, d, 0.0, 1.0)];
    let mut spent = 0;
    while let Some((k0, k1, t0, t1)) = stack.pop() {
        if spent == COVER_BUDGET {
            return false;
        }
        spent += 1;
        // The sub-arc of β on [t0, t1] lies in the triangle of its control points.
        let (b0, b1) = (beta(u_in, u_out, t0), beta(u_in, u_out, t1));
        let deriv = u_in * (-2.0 * (1.0 - t0)) + u_out * (2.0 * t0);
        let ctrl = b0 + deriv * (0.5 * (t1 - t0));
        let pts = [b0 * k0, ctrl * k0, b1 * k0, b0 * k1, ctrl * k1, b1 * k1];
        let centre = pts.iter().fold(Point::default(), |s, &p| s + p) / 6.0;
        let radius = pts.iter().map(|p| p.dist(centre)).fold(0.0, Real::max);
        if c.clearance(apex + centre) >= radius {
            continue;
        }
        if k1 - k0 >= k1 * b0.dist(b1) {
            let km = 0.5 * (k0 + k1);
            stack.push((k0, km, t0, t1));
            stack.push((km, k1, t0, t1));
        } else {
            let tm = 0.5 * (t0 + t1);
            stack.push((k0, k1, t0, tm));
            stack.push((k0, k1, tm, t1));
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::super::CornerQueries;
    use super::*;
    use crate::sampling::Rng;
    use crate::world::{DiskWorld, RequiredOnly};

    /// Brute force, sharing nothing with the gauge: the region for cut `d` as a polygon (apex,
    /// then 2000 points along the curve); a disk meets it when its centre is inside, or when
    /// one of 2000 points on each leg and on the curve is inside the disk.
    fn brute_region_hits(apex: Point, u_in: Point, u_out: Point, d: Real, disks: &[Disk]) -> bool {
        let n = 2000;
        let mut poly = vec![apex];
        for i in 0..=n {
            let t = i as Real / n as Real;
            let s = 1.0 - t;
            poly.push(apex + (u_in * (s * s) + u_out * (t * t)) * d);
        }
        let inside = |p: Point| {
            let mut wn = false;
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)
                {
                    wn = !wn;
                }
            }
            wn
        };
        let boundary = |i: usize| -> [Point; 3] {
            let t = i as Real / n as Real;
            [poly[i + 1], apex + u_in * (d * t), apex + u_out * (d * t)]
        };
        disks.iter().any(|dk| {
            let r = dk.radius * (1.0 - 1e-9);
            inside(dk.center) || (0..=n).any(|i| boundary(i).iter().any(|p| p.dist(dk.center) < r))
        })
    }

    #[test]
    fn region_gauge_matches_the_curve_family() {
        // A point on B_d has gauge d; points strictly between the legs and B_d have less.
        let (u_in, u_out) = (Point::new(1.0, 0.0), Point::new(0.3f64.cos(), 0.3f64.sin()));
        let apex = Point::new(2.0, -1.0);
        for &d in &[0.5, 3.0] {
            let q = corner_curve(apex, u_in, u_out, d);
            for i in 1..10 {
                let p = q.eval(i as Real / 10.0);
                let small = Disk::new(apex + (p - apex) * 0.999, 1e-6);
                let c = disk_contact(apex, u_in, u_out, &small);
                assert!((c - 0.999 * d).abs() < 1e-4 * d, "{c} vs {d}");
            }
        }
    }

    // The exact limit against brute force over random corners in random worlds: the region at
    // the answer is free, and a slightly larger one is not (unless the legs cap it).
    #[test]
    fn cut_limit_is_the_first_contact() {
        let mut r = Rng::new(77);
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 40.0));
        let mut tested = 0;
        let mut capped = 0;
        while tested < 400 {
            let disks = r.disks(60, bounds, (0.2, 2.2));
            let w = DiskWorld::new(bounds, disks.clone(), 0.0);
            let alpha = 0.05 + r.unit() * 3.05;
            let sg = if r.unit() < 0.5 { 1.0 } else { -1.0 };
            let (apex, a) = if r.unit() < 0.7 {
                // Near a disk, the disk roughly inside the turn: the cases that bind.
                let dk = disks[(r.unit() * disks.len() as Real) as usize];
                let e = r.unit() * std::f64::consts::TAU;
                let apex =
                    dk.center + Point::new(e.cos(), e.sin()) * (dk.radius + 0.02 + 2.0 * r.unit());
                let to = dk.center - apex;
                (
                    apex,
                    to.y.atan2(to.x) - sg * alpha * (0.5 + 0.6 * (r.unit() - 0.5)),
                )
            } else {
                (
                    Point::new(5.0 + r.unit() * 30.0, 5.0 + r.unit() * 30.0),
                    r.unit() * std::f64::consts::TAU,
                )
            };
            let u_in = Point::new(a.cos(), a.sin());
            let u_out = Point::new((a + sg * alpha).cos(), (a + sg * alpha).sin());
            let cap = 2.0 + r.unit() * 14.0;
            let (ea, eb) = (apex + u_in * cap, apex + u_out * cap);
            if !(bounds.contains(ea)
                && bounds.contains(eb)
                && w.segment_free(apex, ea)
                && w.segment_free(apex, eb))
            {
                continue;
            }
            tested += 1;
            // Only disks within reach matter; the brute force need not look at the others.
            let disks: Vec<Disk> = disks
                .iter()
                .copied()
                .filter(|dk| dk.center.dist(apex) - dk.radius < cap)
                .collect();
            let d = w.corner_cut_limit(apex, u_in, u_out, cap);
            assert!((0.0..=cap).contains(&d));
            if brute_region_hits(apex, u_in, u_out, d, &disks) {
                for dk in &disks {
                    eprintln!(
                        "disk {dk:?} contact {}",
                        disk_contact(apex, u_in, u_out, dk)
                    );
                }
                panic!("region hit at {d}: apex {apex:?} u_in {u_in:?} u_out {u_out:?} cap {cap}");
            }
            assert!(w.bezier_free(&corner_curve(apex, u_in, u_out, d)));
            if d >= cap {
                capped += 1;
            } else {
                let more = (d * (1.0 + 1e-3) + 1e-3).min(cap);
                assert!(
                    brute_region_hits(apex, u_in, u_out, more, &disks),
                    "{d} is not the first contact (cap {cap})"
                );
            }
            // The generic default is sound and never claims more.
            let g = RequiredOnly(&w).corner_cut_limit(apex, u_in, u_out, cap);
            assert!(g <= d + 1e-9, "generic {g} > exact {d}");
            assert!(!brute_region_hits(apex, u_in, u_out, g, &disks));
        }
        eprintln!("{capped} of 400 capped");
        assert!(
            capped > 20 && capped < 300,
            "{capped} of 400 capped: the test is not testing"
        );
    }

    // Regression guard for the case bisection on the curve alone gets wrong: a small disk
    // wholly inside the region of the full cut.
    #[test]
    fn disk_inside_the_region_stops_the_cut() {
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
        let (u_in, u_out) = (Point::new(1.0, 0.0), Point::new(0.0, 1.0));
        // Full cut 10: the curve passes (2.5, 2.5); a disk at (1.5, 1.5) lies inside.
        let disk = Disk::new(Point::new(1.5, 1.5), 0.3);
        let w = DiskWorld::new(bounds, vec![disk], 0.0);
        assert!(w.bezier_free(&corner_curve(Point::default(), u_in, u_out, 10.0)));
        let d = w.corner_cut_limit(Point::default(), u_in, u_out, 10.0);
        // The curve first touches the disk where the gauge (√λ + √μ)² is smallest on it.
        let brute = (0..=20000)
            .map(|i| {
                let a = i as Real / 20000.0 * std::f64::consts::TAU;
                let p = disk.center + Point::new(a.cos(), a.sin()) * disk.radius;
                (p.x.sqrt() + p.y.sqrt()).powi(2)
            })
            .fold(Real::INFINITY, Real::min);
        assert!(d <= brute && d > brute * (1.0 - 2e-6), "{d} vs {brute}");
    }
}
