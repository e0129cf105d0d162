//! Tangent segments between circles; a point is a circle of radius 0.

use crate::geometry::{Point, Real};

/// The direction a path travels around a disk it wraps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Turn {
    /// Counter-clockwise: the disk is on the left.
    Ccw,
    /// Clockwise: the disk is on the right.
    Cw,
}

impl Turn {
    /// Both turns, counter-clockwise first.
    pub(crate) const BOTH: [Turn; 2] = [Turn::Ccw, Turn::Cw];
    /// +1 counter-clockwise, −1 clockwise: the sign of the angle swept.
    pub(crate) fn sign(self) -> Real {
        match self {
            Turn::Ccw => 1.0,
            Turn::Cw => -1.0,
        }
    }
    /// 0 or 1, for tables indexed by turn.
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// A segment tangent to two circles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tangent {
    /// Where it leaves the first circle.
    pub from: Point,
    /// Where it reaches the second circle.
    pub to: Point,
    /// Unit outward normal of the first circle at `from` (its angle locates `from`).
    pub from_normal: Point,
    /// Unit outward normal of the second circle at `to`.
    pub to_normal: Point,
    /// Length, metres.
    pub len: Real,
}

/// The segment that leaves circle `(ca, ra)` continuing an arc that turns `ta` and reaches
/// circle `(cb, rb)` where an arc turning `tb` continues it. O(1), one square root.
///
/// With `w` the unit normal on the right of the segment's direction, the first circle's
/// outward normal at the tangent point is `sign(ta) · w` and the second's is `sign(tb) · w`,
/// so the segment is tangent to both exactly when `(cb − ca) · w = sign(ta) ra − sign(tb) rb`.
/// It exists when that offset `k` is at most the centre distance: equal turns give the outer
/// tangents (no tangent when one circle holds the other), opposite turns the inner ones (none
/// when the disks overlap; a zero-length one where they touch). `None` for concentric circles.
pub(crate) fn tangent(
    ca: Point,
    ra: Real,
    ta: Turn,
    cb: Point,
    rb: Real,
    tb: Turn,
) -> Option<Tangent> {
    let dv = cb - ca;
    let d2 = dv.norm2();
    let k = ta.sign() * ra - tb.sign() * rb;
    let l2 = d2 - k * k;
    if d2 == 0.0 || l2.is_nan() || l2 < 0.0 {
        return None;
    }
    let len = l2.sqrt();
    // w = rotation of the centre direction by the angle whose cosine is k / d (clockwise).
    let w = (dv * k - dv.perp() * len) / d2;
    let (na, nb) = (w * ta.sign(), w * tb.sign());
    Some(Tangent {
        from: ca + na * ra,
        to: cb + nb * rb,
        from_normal: na,
        to_normal: nb,
        len,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(t: &Tangent, ca: Point, ra: Real, ta: Turn, cb: Point, rb: Real, tb: Turn) {
        assert!((t.from.dist(ca) - ra).abs() < 1e-12 && (t.to.dist(cb) - rb).abs() < 1e-12);
        assert!((t.from.dist(t.to) - t.len).abs() < 1e-12);
        let Some(dir) = (t.to - t.from).normalized() else {
            return;
        };
        // The travel direction of an arc turning `ta` at `from` is the segment's direction.
        let travel = |n: Point, turn: Turn| n.perp() * turn.sign();
        if ra > 0.0 {
            assert!(
                travel(t.from_normal, ta).dist(dir) < 1e-12,
                "leaves {ta:?} along the segment"
            );
        }
        if rb > 0.0 {
            assert!(
                travel(t.to_normal, tb).dist(dir) < 1e-12,
                "arrives {tb:?} along the segment"
            );
        }
    }

    #[test]
    fn all_four_tangents_of_separate_circles_and_the_point_tangents() {
        let (ca, cb) = (Point::new(0.0, 0.0), Point::new(7.0, 2.0));
        for ta in Turn::BOTH {
            for tb in Turn::BOTH {
                let t =
                    tangent(ca, 1.5, ta, cb, 2.5, tb).expect("separate circles have four tangents");
                check(&t, ca, 1.5, ta, cb, 2.5, tb);
                let p = tangent(ca, 0.0, Turn::Ccw, cb, 2.5, tb).unwrap();
                check(&p, ca, 0.0, Turn::Ccw, cb, 2.5, tb);
                assert!((p.len - (53.0f64 - 6.25).sqrt()).abs() < 1e-12);
            }
        }
        // Arriving counter-clockwise from the left passes below the disk.
        let t = tangent(
            Point::new(-5.0, 0.0),
            0.0,
            Turn::Ccw,
            Point::new(0.0, 0.0),
            3.0,
            Turn::Ccw,
        )
        .unwrap();
        assert!(t.to.y < 0.0 && (t.len - 4.0).abs() < 1e-12);
    }

    #[test]
    fn overlapping_nested_and_touching_circles() {
        let (ca, cb) = (Point::new(0.0, 0.0), Point::new(3.0, 0.0));
        // Overlapping: outer tangents only.
        assert!(tangent(ca, 2.0, Turn::Ccw, cb, 2.0, Turn::Cw).is_none());
        let t = tangent(ca, 2.0, Turn::Cw, cb, 2.0, Turn::Cw).unwrap();
        check(&t, ca, 2.0, Turn::Cw, cb, 2.0, Turn::Cw);
        assert!(
            (t.from.y - 2.0).abs() < 1e-12 && (t.len - 3.0).abs() < 1e-12,
            "clockwise runs along the top"
        );
        // Nested: none.
        assert!(tangent(ca, 5.0, Turn::Ccw, cb, 1.0, Turn::Ccw).is_none());
        // Touching: the inner tangents shrink to the contact point.
        let t = tangent(ca, 1.0, Turn::Ccw, Point::new(2.0, 0.0), 1.0, Turn::Cw).unwrap();
        assert!(t.len == 0.0 && t.from.dist(Point::new(1.0, 0.0)) < 1e-15);
        assert!(tangent(ca, 1.0, Turn::Ccw, ca, 1.0, Turn::Ccw).is_none());
    }
}
