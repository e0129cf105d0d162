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

use super::disks::{curve_meets, SegmentHit};
use super::grid::Grid;
use crate::geometry::{Aabb, Disk, Point, QuadBezier, Real};
use std::cell::Cell;
use std::ops::ControlFlow;

/// Where the corner queries find the disks near a polygon: the grid, or a scope's short list.
pub(crate) trait DiskSource {
    /// Calls `f` with every disk that may meet the polygon `poly` (a superset; repeats allowed),
    /// until `f` breaks.
    fn each(&self, poly: &[Point], f: impl FnMut(&Disk) -> ControlFlow<()>);
}

/// The world's disks through its grid.
pub(crate) struct Indexed<'a> {
    pub disks: &'a [Disk],
    pub grid: &'a Grid,
}

impl DiskSource for Indexed<'_> {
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
pub(crate) fn relax_corner(disks: &impl DiskSource, a: Point, v: Point, b: Point) -> Option<Point> {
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
pub(crate) fn flip_chain(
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

/// The disks that can matter to corner queries inside one convex region, the hull of a path
/// being tightened (where relaxing keeps every corner): gathered from the grid once, then
/// scanned as a short list, which costs a fraction of a grid query over a wide triangle (its
/// many cells, most of them empty, and the repeats of disks listed in several). It answers
/// only queries inside the region (`None` otherwise: ask the world); each answer counts as
/// one query on the counter it carries, a [`Counting`](super::Counting) wrapper's.
pub struct CornerScope<'c> {
    /// Counter-clockwise, no three points on a line: each vertex and the edge from it.
    hull: Vec<(Point, Point)>,
    bounds: Aabb,
    /// In increasing order of `keys`, their centres' positions along `axis`.
    disks: Vec<Disk>,
    axis: Point,
    keys: Vec<Real>,
    /// The largest radius.
    reach: Real,
    counter: Option<&'c Cell<u64>>,
}

/// A scope is built only over at most this many grid cells (about as many disks).
const MAX_SCOPE_CELLS: usize = 1024;

impl<'c> CornerScope<'c> {
    /// The scope of the hull of `pts` (`None` when the points are on one line, or when the
    /// hull spans more than [`MAX_SCOPE_CELLS`] cells of the grid).
    pub(crate) fn new(
        world_disks: &[Disk],
        grid: &Grid,
        bounds: Aabb,
        pts: &[Point],
    ) -> Option<Self> {
        let hull = convex_hull(pts);
        if hull.len() < 3 {
            return None;
        }
        let bx = Aabb::from_points(&hull).expect("three points");
        let (x0, y0, x1, y1) = grid.cell_range(&bx);
        let cells = (x1 - x0 + 1) * (y1 - y0 + 1);
        if cells > MAX_SCOPE_CELLS {
            // A long path across a large world: its corners' queries are local and the grid
            // answers them well; gathering and sorting thousands of disks would cost more.
            return None;
        }
        // Each edge's inward unit normal and offset: a disk whose centre is more than its
        // radius outside one edge's line misses the hull. The rest (a superset near the
        // vertices, which is harmless: queries test exactly) is kept.
        let n = hull.len();
        let lines: Vec<(Point, Real)> = (0..n)
            .map(|k| {
                let (u, w) = (hull[k], hull[(k + 1) % n]);
                let e = w - u;
                let normal = Point::new(-e.y, e.x) / e.norm();
                (normal, normal.dot(u))
            })
            .collect();
        let meets = |d: &Disk| {
            lines
                .iter()
                .all(|&(nrm, off)| nrm.dot(d.center) - off >= -d.radius)
        };
        let mut disks: Vec<Disk> = if cells >= world_disks.len() {
            // A hull over more cells than there are disks: every disk once beats the cells.
            world_disks.iter().filter(|d| meets(d)).copied().collect()
        } else {
            let mut ids = Vec::new();
            let _ = grid.visit_polygon(&hull, |id| {
                if meets(&world_disks[id as usize]) {
                    ids.push(id);
                }
                ControlFlow::Continue(())
            });
            ids.sort_unstable();
            ids.dedup();
            ids.into_iter().map(|id| world_disks[id as usize]).collect()
        };
        // Sorted along the path's general direction (first point to last): a query then scans
        // only the disks whose span along it meets the query's.
        let axis = (pts[pts.len() - 1] - pts[0])
            .normalized()
            .unwrap_or(Point::new(1.0, 0.0));
        disks.sort_by(|p, q| axis.dot(p.center).total_cmp(&axis.dot(q.center)));
        let keys = disks.iter().map(|d| axis.dot(d.center)).collect();
        let reach = disks.iter().map(|d| d.radius).fold(0.0, Real::max);
        let hull = (0..n)
            .map(|k| (hull[k], hull[(k + 1) % n] - hull[k]))
            .collect();
        Some(Self {
            hull,
            bounds,
            disks,
            axis,
            keys,
            reach,
            counter: None,
        })
    }

    /// The disks whose span along the axis meets that of `pts` (a superset of those that
    /// meet the points' hull).
    fn along(&self, pts: &[Point]) -> &[Disk] {
        let (lo, hi) = pts
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &p| {
                let s = self.axis.dot(p);
                (l.min(s), h.max(s))
            });
        let i = self.keys.partition_point(|&k| k < lo - self.reach);
        let j = self.keys.partition_point(|&k| k <= hi + self.reach);
        &self.disks[i..j.max(i)]
    }

    /// The same scope, counting its answers on `counter`.
    pub(crate) fn counted(self, counter: &'c Cell<u64>) -> Self {
        Self {
            counter: Some(counter),
            ..self
        }
    }

    fn bump(&self) {
        if let Some(c) = self.counter {
            c.set(c.get() + 1);
        }
    }

    /// Whether every point lies in the region (then so does any polygon on them).
    pub fn covers(&self, pts: &[Point]) -> bool {
        pts.iter()
            .all(|&p| self.hull.iter().all(|&(u, e)| e.cross(p - u) >= 0.0))
    }

    /// [`CollisionChecker::segment_free`](super::CollisionChecker::segment_free), for a
    /// segment in the region.
    pub fn segment_free(&self, a: Point, b: Point) -> Option<bool> {
        if !self.covers(&[a, b]) {
            return None;
        }
        self.bump();
        if !(self.bounds.contains(a) && self.bounds.contains(b)) {
            return Some(false);
        }
        let hit = SegmentHit::new(a, b);
        let bx = Aabb::new(a, a).include(b);
        Some(
            !self
                .along(&[a, b])
                .iter()
                .any(|d| near_box(d, &bx) && hit.meets(d)),
        )
    }

    /// [`CollisionChecker::bezier_free`](super::CollisionChecker::bezier_free), for a curve
    /// whose control points are in the region (the curve lies in their triangle).
    pub fn bezier_free(&self, q: &QuadBezier) -> Option<bool> {
        if !self.covers(&[q.p0, q.p1, q.p2]) {
            return None;
        }
        self.bump();
        let bx = q.aabb();
        if !(self.bounds.contains(bx.min) && self.bounds.contains(bx.max)) {
            return Some(false);
        }
        Some(
            !self
                .along(&[q.p0, q.p1, q.p2])
                .iter()
                .any(|d| curve_meets(q, &bx, d)),
        )
    }

    /// [`CollisionChecker::corner_cut_limit`](super::CollisionChecker::corner_cut_limit), for
    /// a corner whose legs up to `max_cut` are in the region.
    pub fn corner_cut_limit(
        &self,
        apex: Point,
        u_in: Point,
        u_out: Point,
        max_cut: Real,
    ) -> Option<Real> {
        if !(max_cut.is_finite()
            && self.covers(&[apex, apex + u_in * max_cut, apex + u_out * max_cut]))
        {
            return None;
        }
        self.bump();
        Some(super::corner::disk_cut_limit(
            &self.bounds,
            self,
            apex,
            u_in,
            u_out,
            max_cut,
        ))
    }

    /// [`CollisionChecker::relax_corner`](super::CollisionChecker::relax_corner), for a corner
    /// in the region (its new legs lie in the old triangle, so in the region too).
    pub fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Option<Point>> {
        if !self.covers(&[a, v, b]) {
            return None;
        }
        self.bump();
        let Some(x) = relax_corner(self, a, v, b) else {
            return Some(None);
        };
        // The legs lie in the triangle; should rounding put one a hair outside the region,
        // the world answers instead.
        match (self.segment_free(a, x)?, self.segment_free(x, b)?) {
            (true, true) => Some(Some(x)),
            _ => Some(None),
        }
    }

    /// [`CollisionChecker::flip_chain`](super::CollisionChecker::flip_chain), for a chain in the
    /// region; the new legs may leave it, so `legs_free` judges them.
    pub fn flip_chain(
        &self,
        a: Point,
        vs: &[Point],
        b: Point,
        legs_free: impl Fn(Point, Point) -> bool,
    ) -> Option<Option<Point>> {
        if !(self.covers(&[a, b]) && self.covers(vs)) {
            return None;
        }
        self.bump();
        Some(flip_chain(self, a, vs, b).filter(|&x| legs_free(a, x) && legs_free(x, b)))
    }
}

impl DiskSource for CornerScope<'_> {
    fn each(&self, poly: &[Point], mut f: impl FnMut(&Disk) -> ControlFlow<()>) {
        let Some(bx) = Aabb::from_points(poly) else {
            return;
        };
        for d in self.along(poly) {
            if near_box(d, &bx) && f(d).is_break() {
                return;
            }
        }
    }
}

/// Whether the disk's bounding box meets `b`.
#[inline]
fn near_box(d: &Disk, b: &Aabb) -> bool {
    let (p, r) = (d.center, d.radius);
    p.x + r >= b.min.x && p.x - r <= b.max.x && p.y + r >= b.min.y && p.y - r <= b.max.y
}

/// The convex hull of `pts`, counter-clockwise, without points on its edges (Andrew's
/// monotone chain); fewer than three points when they are all on one line.
fn convex_hull(pts: &[Point]) -> Vec<Point> {
    let mut p: Vec<Point> = pts.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    // The lower chain left to right, then the upper one back; each drops its last point,
    // which starts the other.
    let mut hull: Vec<Point> = Vec::with_capacity(2 * p.len());
    for chain in [&p[..], &p.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let start = hull.len();
        for &q in chain {
            while hull.len() >= start + 2
                && (hull[hull.len() - 1] - hull[hull.len() - 2]).cross(q - hull[hull.len() - 2])
                    <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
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
    use crate::geometry::{Aabb, Disk, Point, QuadBezier, Real, Segment};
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
    fn a_scope_answers_as_the_world_does() {
        // Random worlds and random paths; every corner query among the path's points (and
        // points of the hull between them) asked of the scope and of the world: the same
        // answers, and `None` for queries the hull does not cover.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(60.0, 60.0));
        let mut rng = Rng::new(5);
        let (mut asked, mut answered, mut relaxed, mut flipped, mut outside) = (0, 0, 0, 0, 0);
        let (mut curves, mut cuts) = (0, 0);
        for _ in 0..400 {
            let n = 1 + (rng.range(0.0, 60.0) as usize);
            let disks = rng.disks(
                n,
                Aabb::new(Point::new(0.0, 0.0), Point::new(60.0, 60.0)),
                (0.3, 4.0),
            );
            let w = DiskWorld::new(bounds, disks, 0.0);
            let path: Vec<Point> = (0..6)
                .map(|_| Point::new(rng.range(1.0, 59.0), rng.range(1.0, 59.0)))
                .collect();
            let Some(scope) = w.corner_scope(&path) else {
                continue;
            };
            let pick = |rng: &mut Rng| path[(rng.range(0.0, 6.0) as usize).min(5)];
            for _ in 0..40 {
                let (a, v, b) = (pick(&mut rng), pick(&mut rng), pick(&mut rng));
                // A point between two path points: inside the hull.
                let m = pick(&mut rng).lerp(pick(&mut rng), rng.range(0.0, 1.0));
                asked += 1;
                // (A point on the hull's edge may round outside it: then no answer.)
                if let Some(got) = scope.segment_free(a, m) {
                    assert_eq!(got, w.segment_free(a, m));
                    answered += 1;
                }
                if let Some(got) = scope.relax_corner(a, v, b) {
                    let want = w.relax_corner(a, v, b);
                    relaxed += want.is_some() as usize;
                    assert_eq!(got, want, "relax {a:?} {v:?} {b:?}");
                }
                if let Some(got) = scope.flip_chain(a, &[v, m], b, |p, q| w.segment_free(p, q)) {
                    let want = w.flip_chain(a, &[v, m], b);
                    flipped += want.is_some() as usize;
                    assert_eq!(got, want, "flip {a:?} {v:?} {m:?} {b:?}");
                }
                // The smoother's queries: a curve on three path points, and the cut limit of
                // the corner at v with legs toward a and b (up to the shorter one).
                let q = QuadBezier::new(a, v, b);
                if let Some(got) = scope.bezier_free(&q) {
                    curves += 1;
                    assert_eq!(got, w.bezier_free(&q), "curve {q:?}");
                }
                if let (Some(u_in), Some(u_out)) = ((a - v).normalized(), (b - v).normalized()) {
                    let cap = (a - v).norm().min((b - v).norm());
                    if let Some(got) = scope.corner_cut_limit(v, u_in, u_out, cap) {
                        cuts += 1;
                        assert_eq!(got, w.corner_cut_limit(v, u_in, u_out, cap), "cut at {v:?}");
                    }
                }
                // A point well outside every path point's hull: not answered.
                let far = Point::new(-30.0, -30.0);
                if scope.relax_corner(a, far, b).is_none() {
                    outside += 1;
                }
            }
        }
        assert!(
            answered > asked * 3 / 4
                && relaxed > 500
                && flipped > 50
                && curves > asked / 2
                && cuts > asked / 2,
            "{asked} {answered} {relaxed} {flipped} {curves} {cuts}"
        );
        assert_eq!(outside, asked, "a query outside the hull was answered");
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
