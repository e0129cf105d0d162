//! One corner around a group of disks: the geometry of [`CornerQueries::detour`] on disks.
//!
//! [`CornerQueries::detour`]: super::CornerQueries::detour

use crate::geometry::{Aabb, Disk, Point, Real};

/// How far beyond tangency (radians) the detour's rays pass, so that rounding never puts a
/// leg inside the disk it touches.
const ANGLE_MARGIN: Real = 1e-9;

/// The corner that takes `p`–`q` around the disks `group` (ids into `disks`) on its left
/// (`left`, seen from `p`) or right: the ray from `p` that leaves every disk of the group on
/// the far side, turned from `p`–`q` toward that side by the smallest angle, and the same ray
/// from `q`, meet at the corner. `None` when `p` or `q` lies in a disk of the group, when the
/// group reaches round either end by a half turn or more (the rays do not meet ahead), or when
/// the corner is outside `bounds`. Cost: O(group size).
pub(super) fn detour_around(
    disks: &[Disk],
    group: &[u32],
    bounds: &Aabb,
    p: Point,
    q: Point,
    left: bool,
) -> Option<Point> {
    let dir = (q - p).normalized()?;
    let side: Real = if left { 1.0 } else { -1.0 };
    // The turn from `from`'s heading `d` toward side `s` that clears every disk of the group:
    // each disk's tangent direction in the frame of `d` (x along it, y toward the side),
    // compared by a pseudo-angle monotone on (−π, π), one arctangent for the largest.
    let turn = |from: Point, d: Point, s: Real| -> Option<Real> {
        let mut best: Option<(Real, Real, Real)> = None;
        for &id in group {
            let disk = &disks[id as usize];
            let w = disk.center - from;
            let dist = w.norm();
            if dist <= disk.radius {
                return None;
            }
            let (sin_a, cos_a) = {
                let sa = disk.radius / dist;
                (sa, (1.0 - sa * sa).sqrt())
            };
            let (wc, ws) = (d.dot(w), s * d.cross(w));
            let (uc, us) = (wc * cos_a - ws * sin_a, ws * cos_a + wc * sin_a);
            if ws >= 0.0 && us < 0.0 && uc < 0.0 {
                // The tangent turns past a half turn: the group reaches round `from`.
                return None;
            }
            let pseudo = (1.0 - uc / dist).copysign(us);
            if best.is_none_or(|(b, _, _)| pseudo > b) {
                best = Some((pseudo, uc, us));
            }
        }
        let (_, uc, us) = best?;
        let angle = us.atan2(uc);
        (angle > 0.0 && angle < std::f64::consts::PI).then_some(angle + ANGLE_MARGIN)
    };
    let rotate = |d: Point, a: Real| d * a.cos() + d.perp() * a.sin();
    // Seen from `q` looking back at `p`, the same side of the segment is the other hand.
    let tp = turn(p, dir, side)?;
    let tq = turn(q, -dir, -side)?;
    if tp + tq >= std::f64::consts::PI {
        return None;
    }
    let (up, uq) = (rotate(dir, side * tp), rotate(-dir, -side * tq));
    // p + s up = q + t uq
    let det = up.cross(uq);
    if det.abs() < 1e-15 {
        return None;
    }
    let s = (q - p).cross(uq) / det;
    let corner = p + up * s;
    (s > 0.0 && corner.is_finite() && bounds.contains(corner)).then_some(corner)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_detour_touches_the_group_and_passes_it_on_the_asked_side() {
        // A wall of three overlapping disks across the x axis; p and q on either side.
        let disks: Vec<Disk> = (0..3)
            .map(|i| Disk::new(Point::new(0.0, -2.0 + 2.0 * i as Real), 1.5))
            .collect();
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
        let (p, q) = (Point::new(-10.0, 0.0), Point::new(10.0, 0.0));
        for left in [true, false] {
            let t = detour_around(&disks, &[0, 1, 2], &bounds, p, q, left).unwrap();
            // Left of p→q is +y: the corner passes above the top disk (or below the bottom).
            let top: Real = if left { 3.5 } else { -3.5 };
            assert!(t.x.abs() < 1e-9 && t.y * top.signum() > top.abs(), "{t:?}");
            for d in &disks {
                for (a, b) in [(p, t), (t, q)] {
                    let dist = crate::geometry::Segment::new(a, b).dist_to_point(d.center);
                    assert!(dist >= d.radius, "a leg enters a disk");
                }
            }
        }
        // Bounds that cut the wall's far side off: no corner there.
        let tight = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 3.0));
        assert!(detour_around(&disks, &[0, 1, 2], &tight, p, q, true).is_none());
        assert!(detour_around(&disks, &[0, 1, 2], &tight, p, q, false).is_some());
    }
}
