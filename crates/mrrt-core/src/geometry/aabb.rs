use super::{Point, Real};

/// An axis-aligned box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

impl Aabb {
    /// A box from its corners (not reordered).
    pub const fn new(min: Point, max: Point) -> Self {
        Self { min, max }
    }
    /// The smallest box holding all `points` (`None` when empty).
    pub fn from_points(points: &[Point]) -> Option<Self> {
        let first = *points.first()?;
        Some(
            points
                .iter()
                .fold(Aabb::new(first, first), |b, &p| b.include(p)),
        )
    }
    /// This box grown to hold `p`.
    pub fn include(self, p: Point) -> Self {
        Aabb::new(
            Point::new(self.min.x.min(p.x), self.min.y.min(p.y)),
            Point::new(self.max.x.max(p.x), self.max.y.max(p.y)),
        )
    }
    /// This box grown by `m` on every side (shrunk when `m < 0`).
    pub fn inflate(self, m: Real) -> Self {
        Aabb::new(self.min - Point::new(m, m), self.max + Point::new(m, m))
    }
    /// Width (x extent).
    pub fn width(&self) -> Real {
        self.max.x - self.min.x
    }
    /// Height (y extent).
    pub fn height(&self) -> Real {
        self.max.y - self.min.y
    }
    /// Area.
    pub fn area(&self) -> Real {
        self.width().max(0.0) * self.height().max(0.0)
    }
    /// Length of the diagonal.
    pub fn diagonal(&self) -> Real {
        self.width().hypot(self.height())
    }
    /// Whether `p` lies in the closed box.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
    /// How far `p` is inside the box: the distance to its nearest side (negative outside).
    pub fn depth(&self, p: Point) -> Real {
        (p.x - self.min.x)
            .min(self.max.x - p.x)
            .min(p.y - self.min.y)
            .min(self.max.y - p.y)
    }
    /// Whether the two closed boxes share a point.
    pub fn intersects(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }
    /// The four corners, counter-clockwise from `min`.
    pub fn corners(&self) -> [Point; 4] {
        [
            self.min,
            Point::new(self.max.x, self.min.y),
            self.max,
            Point::new(self.min.x, self.max.y),
        ]
    }
}
