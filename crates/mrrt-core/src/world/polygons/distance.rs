//! Exact distances between a polygon edge and the shapes a query asks about: a point, a
//! segment, a quadratic Bézier piece.

use crate::geometry::{Point, QuadBezier, Real, Segment};

/// Squared distance from `p` to the segment `a`–`b` ([`Segment::dist2_to_point`]).
pub(crate) fn dist2_point_segment(p: Point, a: Point, b: Point) -> Real {
    Segment::new(a, b).dist2_to_point(p)
}

/// Whether `q` lies on the closed segment `a`–`b`, given that the three are collinear.
fn on_collinear(a: Point, b: Point, q: Point) -> bool {
    q.x >= a.x.min(b.x) && q.x <= a.x.max(b.x) && q.y >= a.y.min(b.y) && q.y <= a.y.max(b.y)
}

/// Whether the closed segments `a`–`b` and `c`–`d` meet (touching counts).
pub(crate) fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let o1 = (b - a).cross(c - a);
    let o2 = (b - a).cross(d - a);
    let o3 = (d - c).cross(a - c);
    let o4 = (d - c).cross(b - c);
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_collinear(a, b, c))
        || (o2 == 0.0 && on_collinear(a, b, d))
        || (o3 == 0.0 && on_collinear(c, d, a))
        || (o4 == 0.0 && on_collinear(c, d, b))
}

/// Squared distance between the segments `a`–`b` and `c`–`d`: 0 when they meet, else that of
/// an endpoint of one to the other.
pub(crate) fn dist2_segment_segment(a: Point, b: Point, c: Point, d: Point) -> Real {
    if segments_meet(a, b, c, d) {
        return 0.0;
    }
    dist2_point_segment(a, c, d)
        .min(dist2_point_segment(b, c, d))
        .min(dist2_point_segment(c, a, b))
        .min(dist2_point_segment(d, a, b))
}

/// Real roots of `a t² + b t + c` in `[0, 1]`, pushed onto `out`.
fn unit_roots(a: Real, b: Real, c: Real, out: &mut Vec<Real>) {
    let mut push = |t: Real| {
        if (0.0..=1.0).contains(&t) {
            out.push(t);
        }
    };
    if a.abs() <= 1e-300 {
        if b != 0.0 {
            push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q != 0.0 {
        push(q / a);
        push(c / q);
    } else {
        push(-b / (2.0 * a));
    }
}

/// Squared distance between the quadratic Bézier `q` and the segment `a`–`b`, exact up to
/// rounding.
///
/// The distance from a point to the segment is the least of its distances to the two ends
/// and, where its projection falls on the segment, to the segment's line. So the least over
/// the curve is the least of the curve's distances to each end (exact, [`QuadBezier::closest_param`])
/// and of `|f(t)|`, the signed distance to the line (a quadratic in `t`), over the parameters
/// whose projection `s(t)` (a quadratic too) falls on the segment. Those parameters form
/// intervals ending where `s` is 0 or the length, or at 0 and 1; on each, `|f|` is least at
/// an end, at a root of `f` or at its vertex, all of which are candidates here.
pub(crate) fn dist2_curve_segment(q: &QuadBezier, a: Point, b: Point) -> Real {
    let best = q.closest_param(a).1.min(q.closest_param(b).1);
    if best == 0.0 {
        return best;
    }
    best.min(dist2_curve_segment_inner(q, a, b))
}

/// The part of [`dist2_curve_segment`] that is not the curve's distance to the segment's two
/// ends: the least distance from the curve to the segment over the parameters whose
/// projection falls on the segment (`INFINITY` for a segment of no length).
pub(crate) fn dist2_curve_segment_inner(q: &QuadBezier, a: Point, b: Point) -> Real {
    let mut best = Real::INFINITY;
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return best;
    }
    let u = d * (1.0 / len);
    let n = u.perp();
    let c2 = q.p0 - q.p1 * 2.0 + q.p2;
    let c1 = (q.p1 - q.p0) * 2.0;
    let c0 = q.p0 - a;
    let mut ts = vec![0.0, 1.0];
    unit_roots(u.dot(c2), u.dot(c1), u.dot(c0), &mut ts);
    unit_roots(u.dot(c2), u.dot(c1), u.dot(c0) - len, &mut ts);
    unit_roots(n.dot(c2), n.dot(c1), n.dot(c0), &mut ts);
    if n.dot(c2) != 0.0 {
        let v = -n.dot(c1) / (2.0 * n.dot(c2));
        if (0.0..=1.0).contains(&v) {
            ts.push(v);
        }
    }
    for t in ts {
        best = best.min(dist2_point_segment(q.eval(t), a, b));
    }
    best
}

/// Squared distance between the circular arc of centre `c`, radius `rho`, angles `lo..=hi`
/// (`lo <= hi`) and the segment `a`–`b`, exact up to rounding: as for a curve
/// ([`dist2_curve_segment`]), the least of the arc's distances to the segment's ends (least at
/// an end of the arc or where it points at the end) and of the distance to the segment's line
/// where the projection falls on the segment (least at an end of such an interval, where the
/// arc crosses the line, or where it is farthest along the line's normal).
pub(crate) fn dist2_arc_segment(
    c: Point,
    rho: Real,
    lo: Real,
    hi: Real,
    a: Point,
    b: Point,
) -> Real {
    use std::f64::consts::{PI, TAU};
    let at = |t: Real| c + Point::new(t.cos(), t.sin()) * rho;
    let mut ts = vec![lo, hi];
    let ang = |v: Point| v.y.atan2(v.x);
    ts.push(ang(a - c));
    ts.push(ang(b - c));
    let d = b - a;
    let len = d.norm();
    if len > 0.0 && rho > 0.0 {
        let u = d * (1.0 / len);
        let n = u.perp();
        let (pu, pn) = (ang(u), ang(n));
        // s(θ) = u·(c - a) + ρ cos(θ - φu), f(θ) = n·(c - a) + ρ cos(θ - φn).
        let (su, fn_) = (u.dot(c - a), n.dot(c - a));
        for (phi, k) in [(pu, -su / rho), (pu, (len - su) / rho), (pn, -fn_ / rho)] {
            if k.abs() <= 1.0 {
                let w = k.acos();
                ts.extend([phi + w, phi - w]);
            }
        }
        ts.extend([pn, pn + PI]);
    }
    let mut best = Real::INFINITY;
    for t0 in ts {
        for t in [t0, t0 + TAU, t0 - TAU, t0 + 2.0 * TAU, t0 - 2.0 * TAU] {
            if t >= lo && t <= hi {
                best = best.min(dist2_point_segment(at(t), a, b));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    // Against dense sampling of the curve: never farther than the samples, and within the
    // sampling step of the nearest.
    #[test]
    fn curve_to_segment_distance_matches_dense_sampling() {
        let mut rng = Rng::new(4);
        for _ in 0..2000 {
            let mut p = || Point::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            let q = QuadBezier::new(p(), p(), p());
            let (a, b) = (p(), p());
            let exact = dist2_curve_segment(&q, a, b).sqrt();
            let n = 4000;
            let sampled = (0..=n)
                .map(|i| dist2_point_segment(q.eval(i as Real / n as Real), a, b).sqrt())
                .fold(Real::INFINITY, Real::min);
            assert!(exact <= sampled + 1e-9, "{exact} > {sampled}");
            assert!(sampled - exact <= 30.0 / n as Real, "{exact} << {sampled}");
        }
    }

    #[test]
    fn arc_to_segment_distance_matches_dense_sampling() {
        let mut rng = Rng::new(6);
        for _ in 0..2000 {
            let mut p = || Point::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            let (c, a, b) = (p(), p(), p());
            let rho = rng.range(0.1, 4.0);
            let lo = rng.range(-7.0, 7.0);
            let hi = lo + rng.range(0.0, 6.0);
            let exact = dist2_arc_segment(c, rho, lo, hi, a, b).sqrt();
            let n = 4000;
            let sampled = (0..=n)
                .map(|i| {
                    let t = lo + (hi - lo) * i as Real / n as Real;
                    dist2_point_segment(c + Point::new(t.cos(), t.sin()) * rho, a, b).sqrt()
                })
                .fold(Real::INFINITY, Real::min);
            assert!(exact <= sampled + 1e-9, "{exact} > {sampled}");
            assert!(sampled - exact <= 30.0 / n as Real, "{exact} << {sampled}");
        }
    }

    #[test]
    fn segment_to_segment_distance_matches_dense_sampling() {
        let mut rng = Rng::new(5);
        for _ in 0..2000 {
            let mut p = || Point::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            let (a, b, c, d) = (p(), p(), p(), p());
            let exact = dist2_segment_segment(a, b, c, d).sqrt();
            let n = 2000;
            let sampled = (0..=n)
                .map(|i| dist2_point_segment(a.lerp(b, i as Real / n as Real), c, d).sqrt())
                .fold(Real::INFINITY, Real::min);
            assert!(exact <= sampled + 1e-9);
            assert!(sampled - exact <= 15.0 / n as Real);
        }
    }
}
