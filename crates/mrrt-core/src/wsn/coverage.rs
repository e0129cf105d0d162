//! Coverage: the area of the workspace rectangle inside the union of sensing discs.
//!
//! [`covered_area`] is exact up to round-off. By Green's theorem the area of a region is
//! `½ ∮ (x dy − y dx)` over its boundary, and the boundary of (union of discs) ∩ rectangle is
//! made of circle arcs (the parts of each circle inside the rectangle and outside every other
//! disc) and rectangle-edge segments (the parts of each edge inside some disc). Each arc and
//! segment has a closed-form contribution, so the only error is floating-point: a few ulps per
//! arc, about `1e-15` relative on the maps of `mrrt wsn` (coordinates are taken relative to the
//! rectangle's centre; checked in the tests against the closed forms of a disc, half and
//! quarter discs, the lens of two discs and disjoint discs, and against translated copies).
//! Obstacles cast no sensing shadow: coverage is of the workspace area, obstacles included.
//!
//! [`super::Raster`] is the fast approximate measure target selection works on.
//!
//! Complexity: `covered_area` is O(n² log n) for n discs (every pair is tested; the covered
//! angles of each circle are sorted).

use crate::geometry::{Aabb, Disk, Point, Real};
use crate::world::{dist2_point_box, PolygonMap};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// The area of `rect` covered by the union of `discs`, square metres (exact up to round-off).
///
/// ```
/// use mrrt_core::{Aabb, Disk, Point};
/// use mrrt_core::wsn::covered_area;
/// let rect = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
/// // A disc of radius 2 centred on a corner: a quarter of it lies inside.
/// let a = covered_area(&[Disk::new(Point::new(0.0, 0.0), 2.0)], rect);
/// assert!((a - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn covered_area(discs: &[Disk], rect: Aabb) -> Real {
    // Work relative to the rectangle's centre: the terms of Green's formula grow with the
    // coordinates, and so would their round-off.
    let o = (rect.min + rect.max) * 0.5;
    let rect = Aabb::new(rect.min - o, rect.max - o);
    let discs: Vec<Disk> = discs
        .iter()
        .map(|d| Disk::new(d.center - o, d.radius))
        .filter(|d| d.radius > 0.0 && d.aabb().intersects(&rect))
        .collect();
    let mut twice_area = 0.0;
    for (i, d) in discs.iter().enumerate() {
        for (a, b) in free_arcs(i, &discs, rect) {
            // ½ ∫ (x dy − y dx) along c + r (cos θ, sin θ), θ from a to b.
            twice_area += d.radius * d.radius * (b - a)
                + d.radius * d.center.x * (b.sin() - a.sin())
                - d.radius * d.center.y * (b.cos() - a.cos());
        }
    }
    // The edges, counter-clockwise: bottom (+x), right (+y), top (−x), left (−y).
    let (x0, y0, x1, y1) = (rect.min.x, rect.min.y, rect.max.x, rect.max.y);
    for (u, v) in chords(&discs, y0, true, x0, x1) {
        twice_area += y0 * (u - v);
    }
    for (u, v) in chords(&discs, x1, false, y0, y1) {
        twice_area += x1 * (v - u);
    }
    for (u, v) in chords(&discs, y1, true, x0, x1) {
        twice_area += y1 * (v - u);
    }
    for (u, v) in chords(&discs, x0, false, y0, y1) {
        twice_area += x0 * (u - v);
    }
    0.5 * twice_area
}

/// The area of (`discs` ∪ `cells`) ∩ `rect`, `cells` disjoint boxes (the blocked cells of an
/// occupancy grid): the discs' area, plus each cell's part in the rectangle, less what of it
/// the discs cover (each part measured exactly by [`covered_area`] on the cell). O(n log n)
/// for the discs plus O(cells × discs).
///
/// ```
/// use mrrt_core::geometry::{Aabb, Disk, Point};
/// use mrrt_core::wsn::covered_area_with_cells;
/// let rect = Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0));
/// let cell = Aabb::new(Point::new(1.0, 1.0), Point::new(2.0, 2.0));
/// // A disc around the cell's corner covers a quarter of itself inside the cell.
/// let d = Disk::new(Point::new(1.0, 1.0), 0.5);
/// let a = covered_area_with_cells(&[d], &[cell], rect);
/// assert!((a - (d.area() + 1.0 - d.area() / 4.0)).abs() < 1e-12);
/// ```
pub fn covered_area_with_cells(discs: &[Disk], cells: &[Aabb], rect: Aabb) -> Real {
    let mut area = covered_area(discs, rect);
    let mut near = Vec::new();
    for c in cells {
        let b = Aabb::new(
            Point::new(c.min.x.max(rect.min.x), c.min.y.max(rect.min.y)),
            Point::new(c.max.x.min(rect.max.x), c.max.y.min(rect.max.y)),
        );
        if b.min.x >= b.max.x || b.min.y >= b.max.y {
            continue;
        }
        area += b.area();
        near.clear();
        near.extend(
            discs
                .iter()
                .filter(|d| dist2_point_box(d.center, &b) < d.radius * d.radius),
        );
        if !near.is_empty() {
            area -= covered_area(&near, b);
        }
    }
    area
}

/// Polygon obstacles clipped to a rectangle (the workspace), as the straight edges of their
/// union, each oriented with the inside on its left, for exact coverage with discs.
pub(crate) struct Region {
    /// The edges, relative to `origin`.
    edges: Vec<(Point, Point)>,
    /// Where the coordinates are taken from (the rectangle's centre).
    origin: Point,
    /// The region's box, relative to `origin`.
    bbox: Aabb,
    area: Real,
    /// The polygons and their index (the inside test; the region is their part in the
    /// rectangle).
    map: Arc<PolygonMap>,
}

impl Region {
    /// The union of `polygons` inside `rect` (`geo`'s boolean operations), or `None` when
    /// they leave nothing of it.
    pub(crate) fn new(map: Arc<PolygonMap>, rect: Aabb) -> Option<Region> {
        use geo::orient::Direction;
        use geo::{Area, BooleanOps, Orient};
        let geos: Vec<_> = map
            .polygons()
            .iter()
            .map(|p| p.to_geo().orient(Direction::Default))
            .collect();
        let box_ = geo::Rect::new(
            geo::coord! { x: rect.min.x, y: rect.min.y },
            geo::coord! { x: rect.max.x, y: rect.max.y },
        )
        .to_polygon();
        // Exteriors counter-clockwise, holes clockwise: the inside on the left of each edge.
        let clipped = geo::unary_union(geos.iter())
            .intersection(&box_)
            .orient(Direction::Default);
        let area = clipped.unsigned_area();
        if area <= 0.0 {
            return None;
        }
        let origin = (rect.min + rect.max) * 0.5;
        let mut edges = Vec::new();
        for poly in &clipped {
            for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
                for line in ring.lines() {
                    let a = Point::new(line.start.x, line.start.y) - origin;
                    let b = Point::new(line.end.x, line.end.y) - origin;
                    if a != b {
                        edges.push((a, b));
                    }
                }
            }
        }
        let pts: Vec<Point> = edges.iter().flat_map(|&(a, b)| [a, b]).collect();
        Some(Region {
            bbox: Aabb::from_points(&pts)?,
            edges,
            origin,
            area,
            map,
        })
    }

    /// The region's area, square metres.
    pub(crate) fn area(&self) -> Real {
        self.area
    }

    /// Whether the point `p` (absolute coordinates) lies in the polygons.
    pub(crate) fn contains(&self, p: Point) -> bool {
        self.map.inside(p)
    }

    /// The area of the region inside the union of `discs`, square metres, exact up to
    /// round-off. By Green's theorem over the boundary of (discs ∩ region): the discs' free
    /// arcs cut where they cross an edge, each piece kept when its midpoint lies in the region;
    /// and the edges cut where they cross a circle, each piece kept when its midpoint lies in a
    /// disc. O(discs × edges) plus an inside test per piece.
    pub(crate) fn covered(&self, discs: &[Disk]) -> Real {
        let discs: Vec<Disk> = discs
            .iter()
            .map(|d| Disk::new(d.center - self.origin, d.radius))
            .filter(|d| d.radius > 0.0 && d.aabb().intersects(&self.bbox))
            .collect();
        let near = |d: &Disk, a: Point, b: Point| {
            let lo = Point::new(a.x.min(b.x), a.y.min(b.y));
            let hi = Point::new(a.x.max(b.x), a.y.max(b.y));
            d.aabb().intersects(&Aabb::new(lo, hi))
        };
        let mut twice_area = 0.0;
        let mut cuts = Vec::new();
        for (i, d) in discs.iter().enumerate() {
            let (c, r) = (d.center, d.radius);
            for (a, b) in free_arcs(i, &discs, self.bbox) {
                cuts.clear();
                cuts.push(a);
                cuts.push(b);
                for &(p, q) in self.edges.iter().filter(|&&(p, q)| near(d, p, q)) {
                    for t in circle_crossings(d, p, q) {
                        let x = p + (q - p) * t - c;
                        let angle = x.y.atan2(x.x).rem_euclid(TAU);
                        if a < angle && angle < b {
                            cuts.push(angle);
                        }
                    }
                }
                cuts.sort_by(Real::total_cmp);
                for w in cuts.windows(2) {
                    let (u, v) = (w[0], w[1]);
                    // A circle tangent to an edge is not cut there: of three points of the
                    // piece, the one farthest from the edges decides.
                    let at = |f: Real| {
                        let m = u + f * (v - u);
                        c + Point::new(m.cos(), m.sin()) * r + self.origin
                    };
                    let probe = [0.5, 0.382, 0.618]
                        .map(at)
                        .into_iter()
                        .max_by(|p, q| {
                            self.map
                                .edge_distance(*p)
                                .total_cmp(&self.map.edge_distance(*q))
                        })
                        .expect("three points");
                    if v > u && self.contains(probe) {
                        twice_area += r * r * (v - u) + r * c.x * (v.sin() - u.sin())
                            - r * c.y * (v.cos() - u.cos());
                    }
                }
            }
        }
        let mut ts = Vec::new();
        for &(p, q) in &self.edges {
            ts.clear();
            ts.push(0.0);
            ts.push(1.0);
            for d in discs.iter().filter(|d| near(d, p, q)) {
                ts.extend(circle_crossings(d, p, q));
            }
            ts.sort_by(Real::total_cmp);
            for w in ts.windows(2) {
                let (u, v) = (p + (q - p) * w[0], p + (q - p) * w[1]);
                let mid = (u + v) * 0.5;
                if w[1] > w[0]
                    && discs
                        .iter()
                        .any(|d| d.center.dist2(mid) < d.radius * d.radius)
                {
                    twice_area += u.x * v.y - v.x * u.y;
                }
            }
        }
        0.5 * twice_area
    }
}

/// Where the segment `p`–`q` crosses the circle of `d`, as parameters in (0, 1).
fn circle_crossings(d: &Disk, p: Point, q: Point) -> impl Iterator<Item = Real> {
    let u = q - p;
    let f = p - d.center;
    let (a, b, c) = (u.dot(u), 2.0 * f.dot(u), f.dot(f) - d.radius * d.radius);
    let disc = b * b - 4.0 * a * c;
    let roots = if a > 0.0 && disc > 0.0 {
        let s = disc.sqrt();
        [(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)]
    } else {
        [Real::NAN; 2]
    };
    roots.into_iter().filter(|t| *t > 0.0 && *t < 1.0)
}

/// The fraction of `rect` covered by the union of `discs`, in `[0, 1]`.
pub fn coverage_fraction(discs: &[Disk], rect: Aabb) -> Real {
    (covered_area(discs, rect) / rect.area()).clamp(0.0, 1.0)
}

/// The angle intervals (a < b, within [0, 2π)) of circle `i` that bound the covered region:
/// inside `rect` and outside every other disc (of discs identical to round-off, the first
/// one counts).
fn free_arcs(i: usize, discs: &[Disk], rect: Aabb) -> Vec<(Real, Real)> {
    let d = discs[i];
    let (c, r) = (d.center, d.radius);
    let mut hidden: Vec<(Real, Real)> = Vec::new();
    for (j, e) in discs.iter().enumerate() {
        if j == i {
            continue;
        }
        let dist = c.dist(e.center);
        let inside_e = dist + r <= e.radius;
        let e_inside = dist + e.radius <= r;
        if inside_e && e_inside {
            // The same disc, to round-off: the first one counts.
            if j < i {
                return Vec::new();
            }
            continue;
        }
        if dist >= r + e.radius || e_inside {
            continue; // apart, or e inside this disc
        }
        if inside_e {
            return Vec::new(); // this circle lies inside e
        }
        let phi = (e.center.y - c.y).atan2(e.center.x - c.x);
        let cos_half =
            ((r * r + dist * dist - e.radius * e.radius) / (2.0 * r * dist)).clamp(-1.0, 1.0);
        let half = cos_half.acos();
        hidden.push((phi - half, phi + half));
    }
    // Outside the rectangle: beyond each edge line. With `n` the unit vector at angle `dir`
    // pointing out through the edge, the point c + r (cos θ, sin θ) is beyond the edge when
    // r cos(θ − dir) > `beyond` (the distance from the centre to the edge line, signed), that
    // is when |θ − dir| < acos(beyond / r).
    for (beyond, dir) in [
        (c.x - rect.min.x, PI),        // x < xmin
        (rect.max.x - c.x, 0.0),       // x > xmax
        (c.y - rect.min.y, -PI / 2.0), // y < ymin
        (rect.max.y - c.y, PI / 2.0),  // y > ymax
    ] {
        let u = beyond / r;
        if u >= 1.0 {
            continue;
        }
        if u <= -1.0 {
            return Vec::new();
        }
        let half = u.acos();
        hidden.push((dir - half, dir + half));
    }
    complement(hidden)
}

/// The complement in [0, 2π) of a union of angle intervals (each of length < 2π, any offset).
fn complement(hidden: Vec<(Real, Real)>) -> Vec<(Real, Real)> {
    let mut iv: Vec<(Real, Real)> = Vec::with_capacity(hidden.len() + 2);
    for (a, b) in hidden {
        let a0 = a.rem_euclid(TAU);
        let b0 = a0 + (b - a);
        if b0 <= TAU {
            iv.push((a0, b0));
        } else {
            iv.push((a0, TAU));
            iv.push((0.0, b0 - TAU));
        }
    }
    iv.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut free = Vec::new();
    let mut at = 0.0;
    for (a, b) in iv {
        if a > at {
            free.push((at, a));
        }
        at = at.max(b);
    }
    if at < TAU {
        free.push((at, TAU));
    }
    free
}

/// The merged intervals, clipped to `[lo, hi]`, where the line `y = at` (`horizontal`) or
/// `x = at` crosses the discs.
fn chords(discs: &[Disk], at: Real, horizontal: bool, lo: Real, hi: Real) -> Vec<(Real, Real)> {
    let mut iv: Vec<(Real, Real)> = discs
        .iter()
        .filter_map(|d| {
            let (along, across) = if horizontal {
                (d.center.x, d.center.y)
            } else {
                (d.center.y, d.center.x)
            };
            let h2 = d.radius * d.radius - (at - across) * (at - across);
            (h2 > 0.0).then(|| {
                let h = h2.sqrt();
                ((along - h).max(lo), (along + h).min(hi))
            })
        })
        .filter(|(a, b)| b > a)
        .collect();
    merge(&mut iv)
}

/// Merge overlapping intervals (sorted on the way).
fn merge(iv: &mut [(Real, Real)]) -> Vec<(Real, Real)> {
    iv.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut out: Vec<(Real, Real)> = Vec::with_capacity(iv.len());
    for &(a, b) in iv.iter() {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use crate::sampling::Rng;
    use crate::world::Polygon;

    fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Aabb {
        Aabb::new(Point::new(x0, y0), Point::new(x1, y1))
    }
    fn disc(x: Real, y: Real, r: Real) -> Disk {
        Disk::new(Point::new(x, y), r)
    }
    fn close(a: Real, b: Real) {
        assert!((a - b).abs() <= 1e-11 * b.abs().max(1.0), "{a} vs {b}");
    }
    /// The lens of two discs of radii r1, r2 at distance d (the closed form).
    fn lens(r1: Real, r2: Real, d: Real) -> Real {
        let a1 = ((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1)).acos();
        let a2 = ((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2)).acos();
        r1 * r1 * a1 + r2 * r2 * a2
            - 0.5 * ((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)).sqrt()
    }

    #[test]
    fn one_disc_inside_is_pi_r_squared() {
        let r = rect(0.0, 0.0, 20.0, 10.0);
        close(covered_area(&[disc(7.0, 4.0, 3.0)], r), PI * 9.0);
        close(
            coverage_fraction(&[disc(7.0, 4.0, 3.0)], r),
            PI * 9.0 / 200.0,
        );
    }

    #[test]
    fn discs_cut_by_the_boundary_are_half_and_quarter_discs() {
        let r = rect(0.0, 0.0, 20.0, 10.0);
        for d in [
            disc(0.0, 5.0, 2.0),
            disc(20.0, 5.0, 2.0),
            disc(8.0, 0.0, 2.0),
            disc(8.0, 10.0, 2.0),
        ] {
            close(covered_area(&[d], r), PI * 2.0);
        }
        for d in [
            disc(0.0, 0.0, 3.0),
            disc(20.0, 0.0, 3.0),
            disc(20.0, 10.0, 3.0),
            disc(0.0, 10.0, 3.0),
        ] {
            close(covered_area(&[d], r), PI * 9.0 / 4.0);
        }
        // A disc covering the whole rectangle.
        close(covered_area(&[disc(10.0, 5.0, 50.0)], r), 200.0);
        // A segment of a disc: the part above the chord at distance h from the centre.
        let (rad, h): (Real, Real) = (3.0, 1.0);
        let segment = rad * rad * (h / rad).acos() - h * (rad * rad - h * h).sqrt();
        close(covered_area(&[disc(10.0, -1.0, 3.0)], r), segment);
    }

    #[test]
    fn two_overlapping_discs_follow_the_lens_formula() {
        let r = rect(-10.0, -10.0, 10.0, 10.0);
        for (r1, r2, d) in [
            (2.0, 2.0, 1.0),
            (3.0, 1.5, 2.5),
            (1.0, 4.0, 3.5),
            (2.0, 2.0, 3.99),
        ] {
            let union = PI * (r1 * r1 + r2 * r2) - lens(r1, r2, d);
            close(
                covered_area(&[disc(-1.0, 0.5, r1), disc(-1.0 + d, 0.5, r2)], r),
                union,
            );
        }
        // One inside the other, identical ones, and disjoint ones that add up.
        close(
            covered_area(&[disc(0.0, 0.0, 4.0), disc(1.0, 1.0, 1.0)], r),
            PI * 16.0,
        );
        close(
            covered_area(
                &[
                    disc(1.0, 1.0, 2.0),
                    disc(1.0, 1.0, 2.0),
                    disc(1.0, 1.0, 2.0),
                ],
                r,
            ),
            PI * 4.0,
        );
        close(
            covered_area(
                &[
                    disc(-5.0, -5.0, 1.0),
                    disc(5.0, 5.0, 2.0),
                    disc(5.0, -5.0, 3.0),
                ],
                r,
            ),
            PI * 14.0,
        );
    }

    #[test]
    fn round_off_does_not_grow_with_the_coordinates() {
        let mut rng = Rng::new(11);
        let discs: Vec<Disk> = (0..120)
            .map(|_| disc(rng.range(0.0, 100.0), rng.range(0.0, 100.0), 8.0))
            .collect();
        let a = covered_area(&discs, rect(0.0, 0.0, 100.0, 100.0));
        for (dx, dy) in [(0.3, 0.7), (1e3, -5e2), (-1e5, 1e5)] {
            let moved: Vec<Disk> = discs
                .iter()
                .map(|d| disc(d.center.x + dx, d.center.y + dy, d.radius))
                .collect();
            let b = covered_area(&moved, rect(dx, dy, 100.0 + dx, 100.0 + dy));
            // (Before the centring, 1e-10 at 1e5 m; the inputs themselves round at 1e-11 m.)
            assert!((a - b).abs() < 1e-13 * a, "{a} vs {b} at ({dx}, {dy})");
        }
    }

    // Regression: two discs whose centres differ by 1e-128 each counted the other as inside
    // itself (dist + r rounds to r) and both kept their arcs: the area came out doubled.
    #[test]
    fn nearly_identical_discs_count_once() {
        let r = rect(0.0, 0.0, 20.0, 10.0);
        for eps in [2.4e-128, 1e-17, 1e-15] {
            let a = covered_area(&[disc(0.0, 0.0, 1.0), disc(0.0, eps, 1.0)], r);
            close(a, PI / 4.0);
            let b = covered_area(&[disc(5.0, 5.0, 1.0), disc(5.0 + eps, 5.0, 1.0 + eps)], r);
            close(b, PI);
        }
    }

    #[test]
    fn exact_area_agrees_with_a_fine_raster_on_random_layouts() {
        let mut rng = Rng::new(3);
        for _ in 0..5 {
            let r = rect(0.0, 0.0, 30.0, 20.0);
            let discs: Vec<Disk> = (0..25)
                .map(|_| {
                    disc(
                        rng.range(-3.0, 33.0),
                        rng.range(-3.0, 23.0),
                        rng.range(0.5, 5.0),
                    )
                })
                .collect();
            let exact = covered_area(&discs, r);
            let mut ras = super::super::Raster::new(r, 0.02);
            for d in &discs {
                ras.paint(d);
            }
            // A cell's centre decides it: the error is at most the cells the boundary crosses,
            // about (total perimeter / cell) cells of area cell².
            let perimeter: Real = discs.iter().map(|d| TAU * d.radius).sum::<Real>() + 100.0;
            let bound = perimeter * 2.0 * ras.cell;
            let approx = ras.fraction() * r.area();
            assert!(
                (exact - approx).abs() < bound,
                "{exact} vs {approx} (bound {bound})"
            );
            assert!((exact - approx).abs() < 0.01 * exact, "{exact} vs {approx}");
        }
    }

    fn region_of(polygons: &[Polygon], r: Aabb) -> Option<Region> {
        Region::new(Arc::new(PolygonMap::new(polygons.to_vec())), r)
    }

    /// `n` discs with centres in [0, side]² and radii in [r0, r1].
    fn random_discs(rng: &mut Rng, n: usize, side: Real, r0: Real, r1: Real) -> Vec<Disk> {
        (0..n)
            .map(|_| {
                disc(
                    rng.range(0.0, side),
                    rng.range(0.0, side),
                    rng.range(r0, r1),
                )
            })
            .collect()
    }

    fn square(x0: Real, y0: Real, x1: Real, y1: Real) -> Vec<Point> {
        vec![
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ]
    }

    #[test]
    fn region_area_in_discs_has_the_closed_forms() {
        let r = rect(0.0, 0.0, 10.0, 10.0);
        let poly = Polygon::new(square(2.0, 2.0, 8.0, 8.0), Vec::new());
        let region = region_of(&[poly], r).expect("inside");
        close(region.area(), 36.0);
        close(region.covered(&[disc(5.0, 5.0, 1.0)]), PI);
        close(region.covered(&[disc(2.0, 2.0, 1.0)]), PI / 4.0);
        close(region.covered(&[disc(5.0, 8.0, 1.0)]), PI / 2.0);
        close(region.covered(&[disc(5.0, 5.0, 10.0)]), 36.0);
        close(region.covered(&[disc(20.0, 5.0, 1.0)]), 0.0);
        // Tangent to the edges, from inside and from outside (the circle is not cut there).
        close(region.covered(&[disc(5.0, 5.0, 3.0)]), 9.0 * PI);
        close(region.covered(&[disc(11.0, 5.0, 3.0)]), 0.0);
        close(region.covered(&[disc(5.0, 11.0, 3.0)]), 0.0);
        // A hole of side 2 in the middle: a disc of radius 2 there covers 4π less the hole.
        let holed = Polygon::new(
            square(2.0, 2.0, 8.0, 8.0),
            vec![square(4.0, 4.0, 6.0, 6.0).into_iter().rev().collect()],
        );
        let region = region_of(&[holed], r).expect("inside");
        close(region.area(), 32.0);
        close(region.covered(&[disc(5.0, 5.0, 0.5)]), 0.0);
        close(region.covered(&[disc(5.0, 5.0, 2.0)]), 4.0 * PI - 4.0);
        // Two discs on the same spot count once; a lens is counted once.
        close(
            region.covered(&[disc(5.0, 5.0, 2.0), disc(5.0, 5.0, 2.0)]),
            4.0 * PI - 4.0,
        );
        // Clipped by the rectangle: half of a square that sticks out of it.
        let out = Polygon::new(square(8.0, 4.0, 12.0, 6.0), Vec::new());
        let region = region_of(&[out], r).expect("half inside");
        close(region.area(), 4.0);
        close(region.covered(&[disc(10.0, 5.0, 0.5)]), PI / 8.0);
        assert!(region_of(&[Polygon::new(square(11.0, 0.0, 12.0, 1.0), Vec::new())], r).is_none());
    }

    #[test]
    fn region_of_boxes_matches_the_rectangle_measure() {
        // Overlapping boxes as polygons (their union an L), against covered_area on boxes
        // (inclusion-exclusion), which clips to rectangles by its own code.
        let mut rng = Rng::new(11);
        let r = rect(0.0, 0.0, 20.0, 20.0);
        let (a, b) = (rect(3.0, 3.0, 9.0, 15.0), rect(3.0, 3.0, 17.0, 8.0));
        let both = rect(3.0, 3.0, 9.0, 8.0);
        let polys: Vec<Polygon> = [a, b]
            .iter()
            .map(|q| Polygon::new(square(q.min.x, q.min.y, q.max.x, q.max.y), Vec::new()))
            .collect();
        let region = region_of(&polys, r).expect("inside");
        close(region.area(), a.area() + b.area() - both.area());
        for _ in 0..200 {
            let n = 1 + rng.next_u64() as usize % 12;
            let discs = random_discs(&mut rng, n, 20.0, 0.2, 4.0);
            let want =
                covered_area(&discs, a) + covered_area(&discs, b) - covered_area(&discs, both);
            let got = region.covered(&discs);
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
    }

    #[test]
    fn region_area_in_discs_agrees_with_a_point_count_on_random_polygons() {
        let mut rng = Rng::new(12);
        let r = rect(0.0, 0.0, 20.0, 20.0);
        for _ in 0..4 {
            // Star-shaped polygons (rays of random length round a centre), some past the edge.
            let polys: Vec<Polygon> = (0..3)
                .map(|_| {
                    let c = Point::new(rng.range(2.0, 18.0), rng.range(2.0, 18.0));
                    let n = 5 + rng.next_u64() as usize % 8;
                    let shell = (0..n)
                        .map(|k| {
                            let t = TAU * k as Real / n as Real;
                            c + Point::new(t.cos(), t.sin()) * rng.range(1.0, 5.0)
                        })
                        .collect();
                    Polygon::new(shell, Vec::new())
                })
                .collect();
            let discs = random_discs(&mut rng, 10, 20.0, 0.5, 4.0);
            let Some(region) = region_of(&polys, r) else {
                continue;
            };
            let exact = region.covered(&discs);
            // Cell centres 0.02 apart, in a polygon (crossing-number test) and in a disc.
            let h = 0.02;
            let inside = |p: Point| {
                polys.iter().any(|poly| {
                    let s = &poly.shell;
                    let mut odd = false;
                    for k in 0..s.len() {
                        let (u, v) = (s[k], s[(k + 1) % s.len()]);
                        if (u.y > p.y) != (v.y > p.y)
                            && p.x < u.x + (p.y - u.y) / (v.y - u.y) * (v.x - u.x)
                        {
                            odd = !odd;
                        }
                    }
                    odd
                })
            };
            let mut count = 0usize;
            for i in 0..1000 {
                for j in 0..1000 {
                    let p = Point::new((i as Real + 0.5) * h, (j as Real + 0.5) * h);
                    if discs
                        .iter()
                        .any(|d| d.center.dist2(p) < d.radius * d.radius)
                        && inside(p)
                    {
                        count += 1;
                    }
                }
            }
            let approx = count as Real * h * h;
            assert!(
                (exact - approx).abs() < 0.01 * exact.max(1.0),
                "{exact} vs {approx}"
            );
        }
    }
}
