//! Plane geometry: points, segments, axis-aligned boxes, disks, circular arcs and quadratic
//! Bézier pieces, with the exact closest-distance queries the collision layer is built on;
//! clipping to a box, the convex hull, and bisection on a monotone predicate; Dubins curves
//! (the shortest forward paths of bounded curvature between two poses).

mod aabb;
mod arc;
mod bezier;
mod bisect;
mod clip;
mod dubins;
mod hull;
mod point;
mod segment;

pub use aabb::Aabb;
pub use arc::CircleArc;
pub use bezier::QuadBezier;
pub use bisect::bisect;
pub use clip::{clip_polygon, clip_segment, ray_in_box};
pub use dubins::{
    dubins_paths, dubins_shortest, wrap_angle, DubinsPart, DubinsPath, DubinsWord, Pose,
};
pub use hull::convex_hull;
pub use point::Point;
pub use segment::Segment;

/// The one float type of the crate.
pub type Real = f64;

/// A closed disk: the robot (a point after inflation) may touch its boundary but not enter it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Disk {
    /// Centre, metres.
    pub center: Point,
    /// Radius, metres (> 0).
    pub radius: Real,
}

impl Disk {
    /// A disk from centre and radius.
    pub fn new(center: Point, radius: Real) -> Self {
        Self { center, radius }
    }
    /// The bounding box of the disk.
    pub fn aabb(&self) -> Aabb {
        Aabb::new(
            Point::new(self.center.x - self.radius, self.center.y - self.radius),
            Point::new(self.center.x + self.radius, self.center.y + self.radius),
        )
    }
    /// Area, square metres.
    pub fn area(&self) -> Real {
        std::f64::consts::PI * self.radius * self.radius
    }
}
