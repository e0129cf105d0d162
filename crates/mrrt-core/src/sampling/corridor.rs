use super::rng::Rng;
use crate::geometry::{clip_polygon, Aabb, Point, Real};

/// The M-RRT search area (§3.1): every point within `half_width` of the baseline start→goal
/// (perpendicular distance), extended `half_width` beyond both ends, clipped to the bounds.
///
/// It is a convex polygon (a rotated rectangle cut by the workspace box). Sampling is direct:
/// a triangle of its fan is picked by area, then a point uniformly inside it, so no sample is
/// ever rejected, however thin the corridor or however much of it the clip removed.
#[derive(Clone, Debug)]
pub struct Corridor {
    /// Baseline start.
    pub start: Point,
    /// Unit vector along the baseline (start → goal).
    pub dir: Point,
    /// Baseline length L_d, metres.
    pub length: Real,
    /// d_free: half-width, metres (also the extension beyond each end).
    pub half_width: Real,
    /// The clipped polygon, counter-clockwise.
    pub polygon: Vec<Point>,
    cumulative: Vec<Real>,
}

impl Corridor {
    /// The corridor of half-width `half_width` around `start`→`goal`, clipped to `bounds`.
    /// A zero-length baseline is treated as pointing along +x.
    pub fn new(start: Point, goal: Point, half_width: Real, bounds: Aabb) -> Self {
        let length = start.dist(goal);
        let dir = (goal - start).normalized().unwrap_or(Point::new(1.0, 0.0));
        let n = dir.perp();
        let w = half_width;
        let a = start - dir * w;
        let b = goal + dir * w;
        let rect = vec![a - n * w, b - n * w, b + n * w, a + n * w];
        let polygon = clip_polygon(rect, &bounds);
        let mut cumulative = Vec::with_capacity(polygon.len());
        let mut total = 0.0;
        for i in 1..polygon.len().saturating_sub(1) {
            total += 0.5
                * (polygon[i] - polygon[0])
                    .cross(polygon[i + 1] - polygon[0])
                    .abs();
            cumulative.push(total);
        }
        Self {
            start,
            dir,
            length,
            half_width,
            polygon,
            cumulative,
        }
    }

    /// Area, square metres.
    pub fn area(&self) -> Real {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// Collision_Border of Fig. 8, negated: whether `p` lies in the search area.
    pub fn contains(&self, p: Point) -> bool {
        let v = p - self.start;
        let u = v.dot(self.dir);
        let w = v.dot(self.dir.perp());
        w.abs() <= self.half_width && u >= -self.half_width && u <= self.length + self.half_width
    }

    /// A uniform random point of the area (`None` if the area is empty).
    pub fn sample(&self, rng: &mut Rng) -> Option<Point> {
        let total = self.area();
        if total <= 0.0 {
            return None;
        }
        let x = rng.unit() * total;
        let k = self
            .cumulative
            .partition_point(|&c| c <= x)
            .min(self.cumulative.len() - 1);
        let (p0, p1, p2) = (self.polygon[0], self.polygon[k + 1], self.polygon[k + 2]);
        let (mut s, mut t) = (rng.unit(), rng.unit());
        if s + t > 1.0 {
            s = 1.0 - s;
            t = 1.0 - t;
        }
        Some(p0 + (p1 - p0) * s + (p2 - p0) * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_stay_inside_and_fill_the_area() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let c = Corridor::new(Point::new(5.0, 5.0), Point::new(95.0, 60.0), 10.0, bounds);
        let mut rng = Rng::new(3);
        let n = 50_000;
        let mut near_start = 0;
        for _ in 0..n {
            let p = c.sample(&mut rng).unwrap();
            assert!(
                c.contains(p) || {
                    let v = p - c.start;
                    (v.dot(c.dir.perp()).abs() - c.half_width).abs() < 1e-9
                }
            );
            assert!(bounds.inflate(1e-9).contains(p));
            if p.dist(Point::new(5.0, 5.0)) < 5.0 {
                near_start += 1;
            }
        }
        // Uniformity: the fraction in a disk of radius 5 about the start (clipped by the walls:
        // the quarter x, y >= 0 of it is the part inside both walls and the corridor, by
        // symmetry close to pi*25/4 ... measured against the corridor's own area by Monte Carlo).
        let mut inside = 0;
        let mut r2 = Rng::new(9);
        for _ in 0..200_000 {
            let p = Point::new(r2.range(0.0, 10.0), r2.range(0.0, 10.0));
            if p.dist(Point::new(5.0, 5.0)) < 5.0 && c.contains(p) {
                inside += 1;
            }
        }
        let expected = inside as Real / 200_000.0 * 100.0 / c.area();
        let got = near_start as Real / n as Real;
        assert!((got - expected).abs() < 0.01, "{got} vs {expected}");
    }

    #[test]
    fn clipped_area_is_exact() {
        // A horizontal corridor along y = 0 at the bottom edge: half of it is clipped away.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let c = Corridor::new(Point::new(10.0, 0.0), Point::new(50.0, 0.0), 4.0, bounds);
        assert!((c.area() - 48.0 * 4.0).abs() < 1e-9, "{}", c.area());
        let whole = Corridor::new(
            Point::new(0.0, 0.0),
            Point::new(100.0, 100.0),
            200.0,
            bounds,
        );
        assert!((whole.area() - 10_000.0).abs() < 1e-6);
    }
}
