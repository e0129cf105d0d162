//! Relaxing one corner of a free polyline toward tangency, exactly, for the disk world.
//!
//! The corner `v` between `a` and `b` exists because obstacles block `a`–`b`; those that
//! matter lie in the triangle `a v b`. Seen from `a`, each such disk covers an interval of
//! directions; turned toward `v` from the direction of `b`, its far edge is the tangent from
//! `a` on `v`'s side. The ray from `a` along the largest of these angles, and the same ray
//! from `b`, meet at `v'`: the corner of the shortest path `a`–`v'`–`b` that keeps every one of
//! those disks on the same side as before. The region between the old and the new corner
//! holds no disk (a disk's directions from `a` and from `b` are all within the two rays), so
//! the path keeps its homotopy class, and the new legs only touch the disks they are tangent
//! to.

use crate::geometry::{Disk, Point, Real};
use crate::world::Grid;
use std::ops::ControlFlow;

/// Where the corner queries find the disks near a polygon: the grid, or a scope's short list.
pub(super) trait DiskSource {
    /// Calls `f` with every disk that may meet the polygon `poly` (a superset; repeats allowed),
    /// until `f` breaks.
    fn each(&self, poly: &[Point], f: impl FnMut(&Disk) -> ControlFlow<()>);
}

/// The world's disks through its grid.
pub(super) struct Indexed<'a> {
    pub(super) disks: &'a [Disk],
    pub(super) grid: &'a Grid,
}

impl DiskSource for Indexed<'_> {
    #[inline]
    fn each(&self, poly: &[Point], mut f: impl FnMut(&Disk) -> ControlFlow<()>) {
        let _ = self
            .grid
            .visit_polygon(poly, |id| f(&self.disks[id as usize]));
    }
}

/// A small polygon (at most [`Prepared::MAX`] vertices) made ready for many disk tests: per
/// edge its start, direction, inverse squared length and inverse slope, so that a test divides
/// nothing.
struct Prepared {
    edges: [(Point, Point, Real, Real); Prepared::MAX],
    n: usize,
}

impl Prepared {
    const MAX: usize = 6;

    fn new(poly: &[Point]) -> Option<Self> {
        let n = poly.len();
        if n > Self::MAX {
            return None;
        }
        let mut edges = [(Point::default(), Point::default(), 0.0, 0.0); Self::MAX];
        for (k, edge) in edges.iter_mut().enumerate().take(n) {
            let (u, w) = (poly[k], poly[(k + 1) % n]);
            let e = w - u;
            let inv_len2 = 1.0 / e.norm2().max(1e-300);
            let inv_slope = if e.y != 0.0 { e.x / e.y } else { 0.0 };
            *edge = (u, e, inv_len2, inv_slope);
        }
        Some(Self { edges, n })
    }

    /// Whether the closed disk meets the polygon (its interior or its edges).
    #[inline]
    fn meets(&self, d: &Disk) -> bool {
        let p = d.center;
        let r2 = d.radius * d.radius;
        let mut inside = false;
        for &(u, e, inv_len2, inv_slope) in &self.edges[..self.n] {
            let w = p - u;
            let t = (w.dot(e) * inv_len2).clamp(0.0, 1.0);
            if (e * t - w).norm2() < r2 {
                return true;
            }
            // Crossing number: the edge crosses the horizontal ray from p to +x.
            let (y0, y1) = (u.y, u.y + e.y);
            if (y0 > p.y) != (y1 > p.y) && p.x < u.x + (p.y - y0) * inv_slope {
                inside = !inside;
            }
        }
        inside
    }
}

/// The relaxed corner `v'` (see the module text), or `None` when nothing in the triangle
/// blocks `a`–`b` (the corner can simply be deleted), the corner is straight, or rounding
/// leaves no strict improvement. The caller checks the new legs (the construction makes them
/// free; the check guards rounding).
pub(super) fn relax_corner(disks: &impl DiskSource, a: Point, v: Point, b: Point) -> Option<Point> {
    let e = b - a;
    let turn = e.cross(v - a);
    if turn.abs() <= 1e-12 * e.norm2().max(1e-300) {
        return None;
    }
    let side = turn.signum();
    let mut ext_a = Extreme::new(e, side, 1.0);
    let mut ext_b = Extreme::new(-e, -side, 1.0);
    let mut any = false;
    let tri = Prepared::new(&[a, v, b]).expect("three vertices");
    disks.each(&[a, v, b], |d| {
        if !tri.meets(d) {
            return ControlFlow::Continue(());
        }
        ext_a.add(d, a);
        ext_b.add(d, b);
        any = true;
        ControlFlow::Continue(())
    });
    if !any {
        return None;
    }
    // Each ray: the extreme far tangent turned a nanoradian further (so that rounding never
    // leaves the leg a hair inside the disk it touches), but never beyond the triangle's own
    // side (the old leg); an end on a disk's boundary (saturated) keeps its leg. Directions
    // in each end's frame, compared by pseudo-angle: no trigonometry.
    let ray = |ext: &Extreme, leg: Point| -> Option<Point> {
        let max = ext.local(leg);
        let u = match ext.best {
            _ if ext.saturated => return Some(max),
            None => return None,
            Some((_, u)) => rotate_tiny(u, 1e-9),
        };
        if u.y <= 0.0 {
            return None; // not turned toward v at all
        }
        Some(if pseudo_angle(u) < pseudo_angle(max) {
            u
        } else {
            max
        })
    };
    let ua = ext_a.global(ray(&ext_a, v - a)?);
    let ub = ext_b.global(ray(&ext_b, v - b)?);
    // Rays a + s·ua and b + t·ub meet ahead of both ends (their angles sum below π).
    let (x, _, t) = rays_meet_dir(a, ua, b, ub)?;
    if t <= 0.0 {
        return None;
    }
    let gain = (v - a).norm() + (b - v).norm() - (x - a).norm() - (b - x).norm();
    (gain > 1e-12 * e.norm()).then_some(x)
}

/// The single corner that replaces the chain `a`–`vs`–`b` (every `vs` strictly on one side of
/// `a`–`b`) and passes every disk in the polygon `a vs b` on the other side: the meeting point
/// of the rays from `a` and from `b` just below the lowest near edge of those disks (seen from
/// each end, turned toward the chain), when that path is shorter than the chain. This changes
/// the homotopy class; the caller checks the new legs, which may meet disks outside the
/// polygon.
pub(super) fn flip_chain(
    disks: &impl DiskSource,
    a: Point,
    vs: &[Point],
    b: Point,
) -> Option<Point> {
    let e = b - a;
    let tiny = 1e-12 * e.norm2().max(1e-300);
    let side = vs.first().map(|&v| e.cross(v - a).signum())?;
    if vs.iter().any(|&v| side * e.cross(v - a) <= tiny) {
        return None;
    }
    let mut poly = Vec::with_capacity(vs.len() + 2);
    poly.push(a);
    poly.extend_from_slice(vs);
    poly.push(b);
    let chain_len: Real = poly.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut ext_a = Extreme::new(e, side, -1.0);
    let mut ext_b = Extreme::new(-e, -side, -1.0);
    let mut any = false;
    let mut blocked = false;
    let prepared = Prepared::new(&poly);
    disks.each(&poly, |d| {
        if !prepared
            .as_ref()
            .map_or_else(|| disk_meets_polygon(d, &poly), |q| q.meets(d))
        {
            return ControlFlow::Continue(());
        }
        any = true;
        ext_a.add(d, a);
        ext_b.add(d, b);
        if ext_a.saturated || ext_b.saturated {
            // An end on the disk, or a near edge behind the end: no flip.
            blocked = true;
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    });
    // A nanoradian beyond the near edge, in each end's frame.
    let (Some((_, ua)), Some((_, ub))) = (ext_a.best, ext_b.best) else {
        return None;
    };
    let (ua, ub) = (rotate_tiny(ua, -1e-9), rotate_tiny(ub, -1e-9));
    if !any || blocked || ua.y >= 0.0 && ub.y >= 0.0 {
        // Nothing to pass, or the rays stay on v's side (relaxing covers that).
        return None;
    }
    let (x, _, _) = rays_meet_dir(a, ext_a.global(ua), b, ext_b.global(ub))?;
    if (x - a).dot(e) <= 0.0 || (x - b).dot(e) >= 0.0 {
        return None;
    }
    let len = (x - a).norm() + (b - x).norm();
    (len < chain_len - 1e-12 * e.norm()).then_some(x)
}

/// The extreme tangent over a set of disks seen from one end: the largest angle of a far
/// tangent (`edge` +1) or the smallest of a near tangent (`edge` -1), turned from `dir` toward
/// `side`. Kept as a direction in that end's frame, compared by pseudo-angle, so a disk costs
/// one square root and no trigonometry.
struct Extreme {
    dir: Point,
    side: Real,
    edge: Real,
    best: Option<(Real, Point)>,
    /// An end lies on a disk, or a tangent turned past ±π: the extreme is unbounded.
    saturated: bool,
}

impl Extreme {
    fn new(dir: Point, side: Real, edge: Real) -> Extreme {
        Extreme {
            dir,
            side,
            edge,
            best: None,
            saturated: false,
        }
    }

    #[inline]
    fn add(&mut self, d: &Disk, from: Point) {
        if self.saturated {
            return;
        }
        let w = d.center - from;
        let dist2 = w.norm2();
        if dist2 <= d.radius * d.radius {
            self.saturated = true;
            return;
        }
        // The centre's direction in the frame of `dir` (x along it, y toward `side`), then
        // turned by asin(r / dist) toward the tangent: the rotation (cos, sin) scaled by dist
        // is (sqrt(dist² − r²), r), and a direction's scale does not matter.
        let (x, y) = (self.dir.dot(w), self.side * self.dir.cross(w));
        let c = (dist2 - d.radius * d.radius).sqrt();
        let se = self.edge * d.radius;
        let u = Point::new(c * x - se * y, se * x + c * y);
        // Past ±π: a far tangent from a centre on `side` (y >= 0) that ends below, or a near
        // one from a centre off `side` that ends above.
        if (self.edge > 0.0 && y >= 0.0 && u.y < 0.0) || (self.edge < 0.0 && y < 0.0 && u.y > 0.0) {
            self.saturated = true;
            return;
        }
        let key = self.edge * pseudo_angle(u);
        if self.best.is_none_or(|(k, _)| key > k) {
            self.best = Some((key, u));
        }
    }

    /// `w` (from this end) in this end's frame: x along `dir`, y toward `side`.
    fn local(&self, w: Point) -> Point {
        Point::new(self.dir.dot(w), self.side * self.dir.cross(w))
    }

    /// A direction of this end's frame in world coordinates.
    fn global(&self, u: Point) -> Point {
        self.dir * u.x + self.dir.perp() * (self.side * u.y)
    }
}

/// `u` turned by the small angle `eps` radians (first order: exact to eps²).
fn rotate_tiny(u: Point, eps: Real) -> Point {
    Point::new(u.x - eps * u.y, u.y + eps * u.x)
}

/// Where the ray `a + s·ua` meets the ray `b + t·ub`, with `s > 0`: `(point, s, t)`; `None`
/// when they are parallel or meet behind `a`.
fn rays_meet_dir(a: Point, ua: Point, b: Point, ub: Point) -> Option<(Point, Real, Real)> {
    let det = ua.cross(ub);
    if det.abs() <= 1e-300 {
        return None;
    }
    let e = b - a;
    let s = e.cross(ub) / det;
    let t = e.cross(ua) / det;
    let x = a + ua * s;
    (x.is_finite() && s > 0.0).then_some((x, s, t))
}

/// A number in (-2, 2] that grows with the angle of `u` in (-π, π] (`u` not zero).
fn pseudo_angle(u: Point) -> Real {
    let l1 = u.x.abs() + u.y.abs();
    if u.y >= 0.0 {
        1.0 - u.x / l1
    } else {
        u.x / l1 - 1.0
    }
}

/// Whether the closed disk meets the simple polygon `poly` (its interior or its edges).
fn disk_meets_polygon(d: &Disk, poly: &[Point]) -> bool {
    let p = d.center;
    let r2 = d.radius * d.radius;
    let n = poly.len();
    let mut inside = false;
    for k in 0..n {
        let (u, w) = (poly[k], poly[(k + 1) % n]);
        let e = w - u;
        let t = ((p - u).dot(e) / e.norm2().max(1e-300)).clamp(0.0, 1.0);
        if (u + e * t - p).norm2() < r2 {
            return true;
        }
        // Crossing number: the edge crosses the horizontal ray from p to +x.
        if (u.y > p.y) != (w.y > p.y) && p.x < u.x + (p.y - u.y) / (w.y - u.y) * (w.x - u.x) {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::super::CornerQueries;
    use crate::geometry::{Aabb, Disk, Point, Real, Segment};
    use crate::sampling::Rng;
    use crate::world::{CollisionChecker, DiskWorld};

    fn inside_triangle(p: Point, a: Point, b: Point, c: Point) -> bool {
        let s1 = (b - a).cross(p - a);
        let s2 = (c - b).cross(p - b);
        let s3 = (a - c).cross(p - c);
        (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0)
    }

    #[test]
    fn one_disk_gives_the_corner_of_the_two_tangents() {
        // a and b 10 m either side of a 3 m disk; the tangents from both meet above its centre
        // at height 10 tan(asin 0.3).
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
        let w = DiskWorld::new(bounds, vec![Disk::new(Point::new(0.0, 0.0), 3.0)], 0.0);
        let (a, v, b) = (
            Point::new(-10.0, 0.0),
            Point::new(1.0, 8.0),
            Point::new(10.0, 0.0),
        );
        let x = w.relax_corner(a, v, b).expect("the corner can move");
        let h = 10.0 * (0.3_f64).asin().tan();
        assert!(
            (x.x).abs() < 1e-6 && (x.y - h).abs() < 1e-6,
            "{x:?} vs (0, {h})"
        );
        // Both legs touch the disk (tangent) and are free.
        for (p, q) in [(a, x), (x, b)] {
            let d = Segment::new(p, q)
                .dist2_to_point(Point::new(0.0, 0.0))
                .sqrt();
            assert!(
                (d - 3.0).abs() < 1e-6 && d >= 3.0,
                "leg at {d} from the centre"
            );
            assert!(w.segment_free(p, q));
        }
        // Nothing in the way: no corner to offer (the caller deletes it).
        let empty = DiskWorld::new(bounds, vec![], 0.0);
        assert!(empty.relax_corner(a, v, b).is_none());
    }

    #[test]
    fn relaxed_and_flipped_corners_are_free_and_shorter_and_relaxing_sweeps_no_obstacle() {
        // Random disks and random free corners; judged by brute force: legs sampled densely
        // against every disk, and points of the swept region (in the old triangle, outside
        // the new one) tested against every disk.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(50.0, 50.0));
        let mut rng = Rng::new(7);
        let (mut moved, mut flipped) = (0, 0);
        for _ in 0..2000 {
            let n = 1 + (rng.range(0.0, 12.0) as usize);
            let disks = rng.disks(
                n,
                Aabb::new(Point::new(5.0, 5.0), Point::new(45.0, 45.0)),
                (0.5, 5.0),
            );
            let w = DiskWorld::new(bounds, disks.clone(), 0.0);
            let pick = |rng: &mut Rng| Point::new(rng.range(1.0, 49.0), rng.range(1.0, 49.0));
            let (a, v, b) = (pick(&mut rng), pick(&mut rng), pick(&mut rng));
            if !(w.segment_free(a, v) && w.segment_free(v, b)) {
                continue;
            }
            if let Some(y) = w.flip_chain(a, &[v], b) {
                // The other side: free legs (brute force) and shorter; on the other side of a-b
                // or below every disk of the triangle.
                flipped += 1;
                let outside = |p: Point| {
                    disks
                        .iter()
                        .all(|d| (p - d.center).norm() >= d.radius - 1e-7)
                };
                for (p, q) in [(a, y), (y, b)] {
                    for k in 0..=400 {
                        assert!(
                            outside(p.lerp(q, k as Real / 400.0)),
                            "flipped leg enters a disk"
                        );
                    }
                }
                assert!((y - a).norm() + (b - y).norm() < (v - a).norm() + (b - v).norm());
            }
            // A chain of two corners (a, v, u, b) flipped into one.
            let u = pick(&mut rng);
            if w.segment_free(v, u) && w.segment_free(u, b) {
                if let Some(y) = w.flip_chain(a, &[v, u], b) {
                    flipped += 1;
                    for (p, q) in [(a, y), (y, b)] {
                        for k in 0..=400 {
                            let z = p.lerp(q, k as Real / 400.0);
                            assert!(
                                disks
                                    .iter()
                                    .all(|d| (z - d.center).norm() >= d.radius - 1e-7),
                                "flipped chain leg enters a disk"
                            );
                        }
                    }
                    let chain = (v - a).norm() + (u - v).norm() + (b - u).norm();
                    assert!((y - a).norm() + (b - y).norm() < chain);
                }
            }
            let Some(x) = w.relax_corner(a, v, b) else {
                continue;
            };
            moved += 1;
            let outside = |p: Point| {
                disks
                    .iter()
                    .all(|d| (p - d.center).norm() >= d.radius - 1e-7)
            };
            for (p, q) in [(a, x), (x, b)] {
                for k in 0..=400 {
                    assert!(outside(p.lerp(q, k as Real / 400.0)), "leg enters a disk");
                }
            }
            let len = |p: Point| (p - a).norm() + (b - p).norm();
            assert!(len(x) < len(v));
            assert!(inside_triangle(x, a, v, b));
            for _ in 0..400 {
                // A uniform point of the old triangle.
                let (mut s, mut t) = (rng.range(0.0, 1.0), rng.range(0.0, 1.0));
                if s + t > 1.0 {
                    (s, t) = (1.0 - s, 1.0 - t);
                }
                let p = a + (v - a) * s + (b - a) * t;
                if !inside_triangle(p, a, x, b) {
                    assert!(outside(p), "the move swept over an obstacle at {p:?}");
                }
            }
        }
        assert!(
            moved > 150,
            "only {moved} corners moved: the test checks too little"
        );
        assert!(
            flipped > 20,
            "only {flipped} corners flipped: the test checks too little"
        );
    }
    #[test]
    fn prepared_polygons_meet_the_disks_the_plain_test_does() {
        // Random star-shaped triangles to hexagons and random disks: the prepared test (no
        // division) and the plain one agree.
        let mut rng = Rng::new(3);
        let mut met = 0;
        for _ in 0..3000 {
            let k = 3 + (rng.range(0.0, 4.0) as usize).min(3);
            let c = Point::new(rng.range(0.0, 50.0), rng.range(0.0, 50.0));
            let poly = rng.star_polygon(k, c, (1.0, 20.0));
            let prepared = super::Prepared::new(&poly).expect("at most six vertices");
            for _ in 0..20 {
                let d = Disk::new(
                    Point::new(rng.range(-10.0, 60.0), rng.range(-10.0, 60.0)),
                    rng.range(0.1, 6.0),
                );
                let plain = super::disk_meets_polygon(&d, &poly);
                assert_eq!(prepared.meets(&d), plain, "{d:?} {poly:?}");
                met += plain as usize;
            }
        }
        assert!(met > 3000, "only {met} disks met a polygon");
    }
}
