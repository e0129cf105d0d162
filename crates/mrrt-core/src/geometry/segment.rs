use super::{Aabb, Point, Real};

/// A straight segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start.
    pub a: Point,
    /// End.
    pub b: Point,
}

impl Segment {
    /// A segment between two points.
    pub const fn new(a: Point, b: Point) -> Self {
        Self { a, b }
    }
    /// Length.
    pub fn length(&self) -> Real {
        self.a.dist(self.b)
    }
    /// Bounding box.
    pub fn aabb(&self) -> Aabb {
        Aabb::new(self.a, self.a).include(self.b)
    }
    /// Parameter in `[0, 1]` of the point of the segment closest to `p`.
    pub fn closest_param(&self, p: Point) -> Real {
        let d = self.b - self.a;
        let l2 = d.norm2();
        if l2 == 0.0 {
            return 0.0;
        }
        ((p - self.a).dot(d) / l2).clamp(0.0, 1.0)
    }
    /// Squared distance from `p` to the segment.
    pub fn dist2_to_point(&self, p: Point) -> Real {
        let t = self.closest_param(p);
        self.a.lerp(self.b, t).dist2(p)
    }
    /// Distance from `p` to the segment.
    pub fn dist_to_point(&self, p: Point) -> Real {
        self.dist2_to_point(p).sqrt()
    }
}
