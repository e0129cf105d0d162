//! The free parts of one disk's boundary circle: the angles at which it is not inside another
//! disk and not outside the bounds.

use super::tangent::Turn;
use super::{segment_enters, TOLERANCE};
use crate::geometry::{Point, Real, Segment};
use crate::world::{CollisionChecker, DiskWorld};
use std::f64::consts::{PI, TAU};
use std::ops::ControlFlow;

/// The period of the rim coordinate: one turn of the circle.
pub(crate) const PERIOD: Real = 4.0;

/// A monotone stand-in for the angle of the unit vector `n` (the "diamond angle"): 0 along +x,
/// growing counter-clockwise to [`PERIOD`]. Ordering points along a rim needs no
/// trigonometry; true angles are taken only for arc lengths ([`arc_sweep`]).
pub(crate) fn diamond(n: Point) -> Real {
    let p = n.y / (n.x.abs() + n.y.abs());
    if n.x >= 0.0 {
        if p >= 0.0 {
            p
        } else if PERIOD + p < PERIOD {
            PERIOD + p
        } else {
            0.0 // p so small that 4 + p rounds to 4
        }
    } else {
        2.0 - p
    }
}

/// `x.rem_euclid(PERIOD)` for `|x| < PERIOD` (the difference of two rim coordinates), bit for
/// bit, without the division.
fn wrap(x: Real) -> Real {
    if x < 0.0 {
        x + PERIOD
    } else {
        x
    }
}

/// The travel coordinate of the rim point with outward normal `n` for a path turning `turn`:
/// it grows in the direction of travel, in `[0, PERIOD)`.
pub(crate) fn travel(n: Point, turn: Turn) -> Real {
    let p = diamond(n);
    match turn {
        Turn::Ccw => p,
        Turn::Cw if p == 0.0 => 0.0,
        Turn::Cw => PERIOD - p,
    }
}

/// How far forward (travel coordinate, in `[0, PERIOD)`) `to` lies from `from`; a `to` behind
/// `from` by at most 10⁻¹² counts as reached (collinear tangents, rounding).
pub(crate) fn advance(from: Real, to: Real) -> Real {
    if to >= from - 1e-12 {
        (to - from).max(0.0)
    } else {
        to + PERIOD - from
    }
}

/// The true angle (radians) swept turning `turn` from the rim point with normal `a` to the one
/// with normal `b`, given `forward = advance(..)` between their travel coordinates (which
/// settles the half-turn when rounding leaves it in doubt).
pub(crate) fn arc_sweep(a: Point, b: Point, turn: Turn, forward: Real) -> Real {
    if forward == 0.0 {
        return 0.0;
    }
    let mut s = (turn.sign() * a.cross(b)).atan2(a.dot(b));
    if s < 0.0 {
        s += TAU;
    }
    if forward < 1.0 && s > 1.5 * PI {
        0.0
    } else if forward > 3.0 && s < 0.5 * PI {
        TAU
    } else {
        s
    }
}

/// The true travel angle (radians) of the rim point with outward normal `n` for a path turning
/// `turn`, consistent with its travel coordinate `tau` where rounding straddles the wrap
/// (so it may leave `[0, 2π)` by a rounding error).
pub(crate) fn travel_angle(n: Point, turn: Turn, tau: Real) -> Real {
    let mut a = (turn.sign() * n.y).atan2(n.x);
    if a < 0.0 {
        a += TAU;
    }
    if tau < 1.0 && a > 1.5 * PI {
        a - TAU
    } else if tau > 3.0 && a < 0.5 * PI {
        a + TAU
    } else {
        a
    }
}

/// A free arc of a rim: the blocker (`None`: a wall) and unit normal where it begins and where
/// it ends, counter-clockwise.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FreeArc {
    pub from: (Option<u32>, Point),
    pub to: (Option<u32>, Point),
}

/// The boundary circle of one disk with the open intervals of rim coordinate where it is
/// blocked.
///
/// A point of the circle with outward normal `n` is blocked when it lies deeper than
/// [`TOLERANCE`] inside another disk or farther than [`TOLERANCE`] outside the bounds. Each such
/// condition is `n · u > q` for a unit vector `u` (towards the other centre, or out through the
/// wall) and a threshold `q`, so it blocks one open interval around the direction of `u`.
/// Nothing is merged: a disk overlaps few others, and membership and the free room ahead are
/// minima over the intervals.
pub(crate) struct Rim {
    /// Centre, metres.
    pub center: Point,
    /// Radius, metres.
    pub radius: Real,
    /// Blocked open intervals `(start, length)` of the counter-clockwise coordinate
    /// ([`diamond`]), `start ∈ [0, PERIOD)`.
    blocked: Vec<(Real, Real)>,
    /// Per blocked interval: the disk that blocks it (`None`: a wall of the bounds) and the
    /// unit normals at its two ends, counter-clockwise.
    ends: Vec<(Option<u32>, Point, Point)>,
    /// The whole circle is blocked.
    whole: bool,
    /// The other disks that reach into this one (those that block part of its circle, and
    /// concentric ones), in id order.
    overlapping: Vec<u32>,
}

impl Rim {
    /// The rim of disk `id` of `world`. O(disks near it), from the grid index.
    pub(crate) fn new(world: &DiskWorld, id: u32) -> Rim {
        let disk = world.disks()[id as usize];
        let (c, r) = (disk.center, disk.radius);
        let mut rim = Rim {
            center: c,
            radius: r,
            blocked: Vec::new(),
            ends: Vec::new(),
            whole: false,
            overlapping: Vec::new(),
        };
        // The walls: outside the bounds where n · u > (inside distance + tolerance) / r.
        let b = world.bounds();
        for (u, inside) in [
            (Point::new(-1.0, 0.0), c.x - b.min.x),
            (Point::new(1.0, 0.0), b.max.x - c.x),
            (Point::new(0.0, -1.0), c.y - b.min.y),
            (Point::new(0.0, 1.0), b.max.y - c.y),
        ] {
            rim.block(u, (inside + TOLERANCE) / r, None);
        }
        // The other disks, shrunk by the tolerance: |c + r n − c'| < ρ ⇔ n · u > (d² + r² − ρ²) / (2 r d).
        let mut near = Vec::new();
        let _ = world.visit_near_box(&disk.aabb(), |j| {
            if j != id {
                near.push(j);
            }
            ControlFlow::Continue(())
        });
        near.sort_unstable();
        near.dedup();
        for j in near {
            let other = world.disks()[j as usize];
            let rho = other.radius - TOLERANCE;
            let dv = other.center - c;
            let d = dv.norm();
            if rho <= 0.0 || d >= r + rho {
                continue;
            }
            rim.overlapping.push(j);
            if d == 0.0 {
                rim.whole |= rho > r;
                continue;
            }
            rim.block(dv / d, (d * d + r * r - rho * rho) / (2.0 * r * d), Some(j));
        }
        rim
    }

    /// Block the normals with `n · u > q` (`u` a unit vector): the open arc of half-angle
    /// `acos q` around `u`, its ends `u` rotated by ∓ that angle.
    fn block(&mut self, u: Point, q: Real, by: Option<u32>) {
        if q.is_nan() || q <= -1.0 {
            self.whole = true;
        } else if q < 1.0 {
            let s = (1.0 - q * q).sqrt();
            let (lo, hi) = (u * q - u.perp() * s, u * q + u.perp() * s);
            let start = diamond(lo);
            let mut len = (diamond(hi) - start).rem_euclid(PERIOD);
            // Less than a half-turn exactly when q > 0; rounding must not flip it.
            if q > 0.0 && len > 2.0 {
                len = 0.0;
            } else if q < 0.0 && len < 2.0 {
                len = PERIOD;
            }
            self.blocked.push((start, len));
            self.ends.push((by, lo, hi));
        }
    }

    /// Whether no point of the circle is free: the disk lies inside the union of the others
    /// (or outside the bounds), and no shortest path touches it.
    pub(crate) fn is_whole(&self) -> bool {
        self.whole
    }

    /// Whether some part of the circle is blocked.
    pub(crate) fn is_blocked(&self) -> bool {
        self.whole || !self.blocked.is_empty()
    }

    /// Whether the segment `a`–`b` enters one of the disks that reach into this one (other
    /// than `skip`) deeper than the tolerance: the test of a full segment check on those disks
    /// alone, so a segment it refuses is refused by the full check too. O(overlapping disks).
    pub(crate) fn segment_enters_overlap(
        &self,
        world: &DiskWorld,
        a: Point,
        b: Point,
        skip: [u32; 2],
    ) -> bool {
        let s = Segment::new(a, b);
        self.overlapping
            .iter()
            .any(|&j| !skip.contains(&j) && segment_enters(&s, &world.disks()[j as usize]))
    }

    /// The free arcs of the circle between blocked intervals, counter-clockwise, each as the
    /// blocker and the unit normal where it begins, and the blocker and the normal where it
    /// ends (a blocker `None` is a wall of the bounds); empty when nothing or everything
    /// blocks. O(k log k) for the k blocked intervals.
    pub(crate) fn free_arcs(&self) -> Vec<FreeArc> {
        if self.whole || self.blocked.is_empty() {
            return Vec::new();
        }
        let mut order: Vec<usize> = (0..self.blocked.len()).collect();
        order.sort_unstable_by(|&a, &b| self.blocked[a].0.total_cmp(&self.blocked[b].0));
        // Sweep two turns from the first start: runs of overlapping intervals, and the gaps
        // between runs that begin within the first turn.
        let first = self.blocked[order[0]].0;
        let mut arcs = Vec::new();
        let (mut end, mut last) = (Real::NEG_INFINITY, order[0]);
        for turn in 0..2 {
            for &i in &order {
                let (s, l) = self.blocked[i];
                let s = s + turn as Real * PERIOD;
                if end > Real::NEG_INFINITY && s >= end {
                    if end >= first + PERIOD {
                        return arcs;
                    }
                    arcs.push(FreeArc {
                        from: (self.ends[last].0, self.ends[last].2),
                        to: (self.ends[i].0, self.ends[i].1),
                    });
                }
                if s + l > end {
                    end = s + l;
                    last = i;
                }
            }
        }
        arcs
    }

    /// Whether the rim point with counter-clockwise coordinate `p` ([`diamond`]) is free.
    /// O(blocked intervals).
    pub(crate) fn is_free(&self, p: Real) -> bool {
        !self.whole
            && self.blocked.iter().all(|&(s, l)| {
                let o = wrap(p - s);
                !(o > 0.0 && o < l)
            })
    }

    /// How far (travel coordinate) a path may go along the circle from the free point with
    /// counter-clockwise coordinate `p`, turning `turn`, before it enters a blocked interval;
    /// infinite when nothing blocks. O(blocked intervals).
    pub(crate) fn room(&self, p: Real, turn: Turn) -> Real {
        if self.whole {
            return 0.0;
        }
        self.blocked
            .iter()
            .map(|&(s, l)| match turn {
                Turn::Ccw => wrap(s - p),
                Turn::Cw => (p - (s + l)).rem_euclid(PERIOD),
            })
            .fold(Real::INFINITY, Real::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use std::f64::consts::FRAC_PI_2;

    fn at(theta: Real) -> Real {
        diamond(Point::new(theta.cos(), theta.sin()))
    }

    #[test]
    fn the_rim_coordinate_is_monotone_and_sweeps_are_true_angles() {
        let mut last = -1.0;
        for k in 0..4000 {
            let p = at(k as Real * TAU / 4000.0);
            assert!(p > last && p < PERIOD, "{k}: {p} after {last}");
            last = p;
        }
        assert_eq!(
            (
                diamond(Point::new(1.0, 0.0)),
                diamond(Point::new(-1.0, 0.0)),
                diamond(Point::new(0.0, -1.0))
            ),
            (0.0, 2.0, 3.0)
        );
        let (a, b) = (Point::new(1.0, 0.0), Point::new(0.0, 1.0));
        let fwd = advance(travel(a, Turn::Ccw), travel(b, Turn::Ccw));
        assert!((arc_sweep(a, b, Turn::Ccw, fwd) - FRAC_PI_2).abs() < 1e-15);
        let back = advance(travel(a, Turn::Cw), travel(b, Turn::Cw));
        assert!((arc_sweep(a, b, Turn::Cw, back) - 3.0 * FRAC_PI_2).abs() < 1e-15);
        assert!(
            (advance(PERIOD - 0.1, 0.1) - 0.2).abs() < 1e-15 && advance(1.0, 1.0 - 1e-13) == 0.0
        );
        assert_eq!(arc_sweep(a, a, Turn::Ccw, 0.0), 0.0);
        let n = Point::new(0.0, -1.0);
        assert!((travel_angle(n, Turn::Ccw, travel(n, Turn::Ccw)) - 1.5 * PI).abs() < 1e-15);
        assert!((travel_angle(n, Turn::Cw, travel(n, Turn::Cw)) - 0.5 * PI).abs() < 1e-15);
        let just_below = Point::new(1.0, -1e-17);
        assert!(
            travel_angle(just_below, Turn::Ccw, 0.0) < 1e-16,
            "agrees with the coordinate near the wrap"
        );
    }

    #[test]
    fn overlaps_and_walls_block_the_expected_angles() {
        // Disk 0 at the origin r = 2; disk 1 overlaps its right side; the wall y = -1 cuts its
        // bottom; disk 2 lies inside disk 0 and blocks nothing of its circle.
        let disks = vec![
            Disk::new(Point::new(0.0, 0.0), 2.0),
            Disk::new(Point::new(3.0, 0.0), 2.0),
            Disk::new(Point::new(0.5, 0.0), 0.5),
        ];
        let w = DiskWorld::new(
            Aabb::new(Point::new(-10.0, -1.0), Point::new(10.0, 10.0)),
            disks,
            0.0,
        );
        let rim = Rim::new(&w, 0);
        let free = |theta: Real| rim.is_free(at(theta));
        // The circles cross where cos θ = 3/4; the wall where sin θ = -1/2.
        let cross = (0.75f64).acos();
        assert!(free(cross + 1e-6) && !free(cross - 1e-6) && !free(-cross + 1e-6));
        assert!(free(FRAC_PI_2) && free(PI) && !free(-FRAC_PI_2));
        assert!(
            !free(-PI / 6.0 - 1e-6 + TAU)
                && !free(-5.0 * PI / 6.0 + 1e-6)
                && free(-5.0 * PI / 6.0 - 1e-6)
        );
        // The room ahead, in rim coordinate, ends where the blocked intervals begin.
        let top = at(FRAC_PI_2);
        assert!((rim.room(top, Turn::Cw) - (top - at(cross))).abs() < 1e-9);
        assert!((rim.room(top, Turn::Ccw) - (at(7.0 * PI / 6.0) - top)).abs() < 1e-9);
        assert!(
            Rim::new(&w, 2).is_whole(),
            "a disk inside another has no free boundary"
        );
    }
}
