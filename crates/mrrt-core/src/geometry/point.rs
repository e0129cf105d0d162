use super::Real;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A point (or vector) in the plane, metres.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point {
    /// x, metres.
    pub x: Real,
    /// y, metres.
    pub y: Real,
}

impl Point {
    /// A point from its coordinates.
    pub const fn new(x: Real, y: Real) -> Self {
        Self { x, y }
    }
    /// Dot product.
    pub fn dot(self, o: Point) -> Real {
        self.x * o.x + self.y * o.y
    }
    /// z component of the cross product (positive when `o` is counter-clockwise of `self`).
    pub fn cross(self, o: Point) -> Real {
        self.x * o.y - self.y * o.x
    }
    /// Euclidean norm (plain square root of the sum of squares: coordinates here are far from
    /// overflow, and `hypot` costs several times more).
    pub fn norm(self) -> Real {
        (self.x * self.x + self.y * self.y).sqrt()
    }
    /// Squared norm.
    pub fn norm2(self) -> Real {
        self.dot(self)
    }
    /// Distance to another point.
    pub fn dist(self, o: Point) -> Real {
        (self - o).norm()
    }
    /// Squared distance to another point.
    pub fn dist2(self, o: Point) -> Real {
        (self - o).norm2()
    }
    /// The unit vector in this direction, or `None` for the zero vector.
    pub fn normalized(self) -> Option<Point> {
        let n = self.norm();
        (n > 0.0 && n.is_finite()).then(|| self / n)
    }
    /// This vector turned 90° counter-clockwise.
    pub fn perp(self) -> Point {
        Point::new(-self.y, self.x)
    }
    /// Linear interpolation: `self` at t = 0, `o` at t = 1.
    pub fn lerp(self, o: Point, t: Real) -> Point {
        self + (o - self) * t
    }
    /// Both coordinates finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Point {
    type Output = Point;
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}
impl AddAssign for Point {
    fn add_assign(&mut self, o: Point) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl Sub for Point {
    type Output = Point;
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<Real> for Point {
    type Output = Point;
    fn mul(self, s: Real) -> Point {
        Point::new(self.x * s, self.y * s)
    }
}
impl Div<Real> for Point {
    type Output = Point;
    fn div(self, s: Real) -> Point {
        Point::new(self.x / s, self.y / s)
    }
}
impl Neg for Point {
    type Output = Point;
    fn neg(self) -> Point {
        Point::new(-self.x, -self.y)
    }
}

impl From<[Real; 2]> for Point {
    fn from(a: [Real; 2]) -> Self {
        Point::new(a[0], a[1])
    }
}
impl From<Point> for [Real; 2] {
    fn from(p: Point) -> Self {
        [p.x, p.y]
    }
}

impl serde::Serialize for Point {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.x, self.y].serialize(s)
    }
}
impl<'de> serde::Deserialize<'de> for Point {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(PointVisitor)
    }
}

/// Reads `[x, y]`, saying how many numbers a list of another length held.
struct PointVisitor;

impl<'de> serde::de::Visitor<'de> for PointVisitor {
    type Value = Point;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a point [x, y]")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Point, A::Error> {
        let short = |n: usize| {
            serde::de::Error::custom(format!("must be a point [x, y], got a list of {n}"))
        };
        let x: Real = seq.next_element()?.ok_or_else(|| short(0))?;
        let y: Real = seq.next_element()?.ok_or_else(|| short(1))?;
        let mut n = 2;
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > 2 {
            return Err(serde::de::Error::custom(format!(
                "must be a point [x, y], got a list of {n}"
            )));
        }
        Ok(Point::new(x, y))
    }
}
