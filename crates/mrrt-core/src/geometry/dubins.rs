//! Dubins curves (Dubins 1957): the shortest paths between two poses of a car that only drives
//! forward and turns no tighter than a radius `r`. Every such path is a word of three pieces,
//! each a left turn (L), a right turn (R) or a straight line (S) — LSL, RSR, LSR, RSL, RLR or
//! LRL — and each word is solved here in closed form from the turning circles at the two ends:
//! a CSC word follows a common tangent of the first and the last circle, a CCC word rolls
//! around a third circle touching both.
//!
//! ```
//! use mrrt_core::geometry::{dubins_shortest, Pose};
//! use mrrt_core::path::pieces_length;
//! // A U-turn: from (0, 0) heading +x to (0, 4) heading −x, turning radius 2 m.
//! let a = Pose::new(0.0, 0.0, 0.0);
//! let b = Pose::new(0.0, 4.0, std::f64::consts::PI);
//! let path = dubins_shortest(a, b, 2.0).unwrap();
//! assert_eq!(path.word.name(), "LSL");
//! assert!((path.length() - 2.0 * std::f64::consts::PI).abs() < 1e-12);
//! assert!(path.end().p.dist(b.p) < 1e-12);
//! assert!((pieces_length(&path.pieces()) - path.length()).abs() < 1e-12);
//! ```
//!
//! Cost: O(1) per word; all six words take a few dozen trigonometric calls.

use super::{CircleArc, Point, Real, Segment};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Parts shorter than this (metres) are left out of [`DubinsPath::parts`].
const MIN_PIECE: Real = 1e-12;
/// A turn this close to a full circle (radians) is no turn: round-off of a zero turn.
const FULL_TURN_SLACK: Real = 1e-12;
/// Relative slack on the tangency conditions (circles 2r apart for LSR and RSL, at most 4r
/// apart for RLR and LRL), so that a pose pair exactly at the limit keeps its word.
const TANGENCY_SLACK: Real = 1e-12;

/// A position and a heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position, metres.
    pub p: Point,
    /// Heading, radians, counter-clockwise from +x.
    pub yaw: Real,
}

impl Pose {
    /// The pose at `(x, y)` heading `yaw`.
    pub const fn new(x: Real, y: Real, yaw: Real) -> Self {
        Self {
            p: Point::new(x, y),
            yaw,
        }
    }
    /// Unit vector of the heading.
    pub fn heading(&self) -> Point {
        unit(self.yaw)
    }
    /// Whether position and heading are finite.
    pub fn is_finite(&self) -> bool {
        self.p.is_finite() && self.yaw.is_finite()
    }
}

/// The six Dubins words: the turn (L, R) or line (S) of each of the three pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Right, straight, right.
    Rsr,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

impl DubinsWord {
    /// Every word.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::Lsl,
        DubinsWord::Rsr,
        DubinsWord::Lsr,
        DubinsWord::Rsl,
        DubinsWord::Rlr,
        DubinsWord::Lrl,
    ];

    /// The word in capitals (`"LSL"`).
    pub fn name(&self) -> &'static str {
        match self {
            DubinsWord::Lsl => "LSL",
            DubinsWord::Rsr => "RSR",
            DubinsWord::Lsr => "LSR",
            DubinsWord::Rsl => "RSL",
            DubinsWord::Rlr => "RLR",
            DubinsWord::Lrl => "LRL",
        }
    }

    /// The word named `name` (either case).
    pub fn from_name(name: &str) -> Option<DubinsWord> {
        Self::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(name))
    }

    /// The signed turn of each piece: +1 left (counter-clockwise), −1 right, 0 straight.
    pub fn turns(&self) -> [Real; 3] {
        match self {
            DubinsWord::Lsl => [1.0, 0.0, 1.0],
            DubinsWord::Rsr => [-1.0, 0.0, -1.0],
            DubinsWord::Lsr => [1.0, 0.0, -1.0],
            DubinsWord::Rsl => [-1.0, 0.0, 1.0],
            DubinsWord::Rlr => [-1.0, 1.0, -1.0],
            DubinsWord::Lrl => [1.0, -1.0, 1.0],
        }
    }
}

/// One part of a Dubins path: a straight line or a turn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DubinsPart {
    /// The straight piece.
    Line(Segment),
    /// A turn: counter-clockwise (`end_angle > start_angle`) for L, clockwise for R.
    Arc(CircleArc),
}

/// A path of one Dubins word: from `start`, the three pieces of `word` with lengths `lengths`
/// (metres, each ≥ 0), turning at radius `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DubinsPath {
    /// Where it starts.
    pub start: Pose,
    /// Which turns it makes.
    pub word: DubinsWord,
    /// Turning radius, metres (> 0).
    pub radius: Real,
    /// Length of each of the three pieces, metres.
    pub lengths: [Real; 3],
}

impl DubinsPath {
    /// Total length, metres.
    pub fn length(&self) -> Real {
        self.lengths.iter().sum()
    }

    /// The pose at the end.
    pub fn end(&self) -> Pose {
        self.pose_at(Real::INFINITY)
    }

    /// The pose `s` metres along the path (`s` clamped to `[0, length]`); the heading is
    /// wrapped to `(−π, π]`.
    pub fn pose_at(&self, s: Real) -> Pose {
        let mut pose = self.start;
        let mut left = s.max(0.0);
        for (&k, &len) in self.word.turns().iter().zip(&self.lengths) {
            let step = len.min(left);
            pose = advance(pose, k, step, self.radius);
            left -= step;
        }
        Pose {
            yaw: wrap_angle(pose.yaw),
            ..pose
        }
    }

    /// The path as lines and arcs: an arc of radius `radius` for each turn and a segment for
    /// the straight piece, each tangent to the next; parts shorter than 1e-12 m are left out.
    /// ([`DubinsPath::pieces`] gives them as path pieces.)
    pub fn parts(&self) -> Vec<DubinsPart> {
        let mut out = Vec::with_capacity(3);
        let mut pose = self.start;
        for (&k, &len) in self.word.turns().iter().zip(&self.lengths) {
            let next = advance(pose, k, len, self.radius);
            if len >= MIN_PIECE {
                out.push(if k == 0.0 {
                    DubinsPart::Line(Segment::new(pose.p, next.p))
                } else {
                    let start_angle = pose.yaw - k * FRAC_PI_2;
                    DubinsPart::Arc(CircleArc::new(
                        pose.p + unit(pose.yaw).perp() * (k * self.radius),
                        self.radius,
                        start_angle,
                        start_angle + k * len / self.radius,
                    ))
                });
            }
            pose = next;
        }
        out
    }

    /// The first `s` metres of the path (`s` clamped to `[0, length]`).
    pub fn truncated(&self, s: Real) -> DubinsPath {
        let mut left = s.max(0.0);
        let mut lengths = self.lengths;
        for len in &mut lengths {
            *len = len.min(left);
            left -= *len;
        }
        DubinsPath { lengths, ..*self }
    }

    /// The path after its first `s` metres (`s` clamped to `[0, length]`): the same word
    /// from [`pose_at(s)`](Self::pose_at), its pieces shortened from the front.
    pub fn suffix(&self, s: Real) -> DubinsPath {
        let mut skip = s.max(0.0);
        let mut lengths = self.lengths;
        for len in &mut lengths {
            let cut = len.min(skip);
            *len -= cut;
            skip -= cut;
        }
        DubinsPath {
            start: self.pose_at(s),
            lengths,
            ..*self
        }
    }
}

/// Every Dubins word that joins `a` to `b` at turning radius `radius`, shortest first (ties in
/// the order of [`DubinsWord::ALL`]). LSL and RSR always exist; LSR and RSL need the two
/// circles they join at least `2 radius` apart, RLR and LRL at most `4 radius`. Of the two
/// middle circles a CCC word can roll around, the shorter path is kept. Empty when `radius` is
/// not positive and finite or a pose is not finite.
pub fn dubins_paths(a: Pose, b: Pose, radius: Real) -> Vec<DubinsPath> {
    if !(radius > 0.0 && radius.is_finite() && a.is_finite() && b.is_finite()) {
        return Vec::new();
    }
    let mut out: Vec<DubinsPath> = DubinsWord::ALL
        .into_iter()
        .filter_map(|word| {
            solve(a, b, radius, word).map(|lengths| DubinsPath {
                start: a,
                word,
                radius,
                lengths,
            })
        })
        .collect();
    out.sort_by(|x, y| x.length().total_cmp(&y.length()));
    out
}

/// The shortest path from `a` to `b` of a car turning at radius `radius` or wider (`None`
/// only when `radius` is not positive and finite or a pose is not finite).
pub fn dubins_shortest(a: Pose, b: Pose, radius: Real) -> Option<DubinsPath> {
    dubins_paths(a, b, radius).into_iter().next()
}

/// The lengths of the three pieces of `word` from `a` to `b`, or `None` if the word cannot
/// join them.
fn solve(a: Pose, b: Pose, r: Real, word: DubinsWord) -> Option<[Real; 3]> {
    let [k1, k2, k3] = word.turns();
    // The turning circles at the two ends: centre on the side the car turns to.
    let c1 = a.p + a.heading().perp() * (k1 * r);
    let c2 = b.p + b.heading().perp() * (k3 * r);
    let v = c2 - c1;
    let d = v.norm();
    // Direction from the first centre to the last (any direction when they coincide).
    let base = if d > 0.0 { v.y.atan2(v.x) } else { a.yaw };
    // Turning by `k` from heading `from` to heading `to`: the angle, in [0, 2π), times r.
    let turn = |k: Real, from: Real, to: Real| r * ccw(k * (to - from));
    if k2 == 0.0 {
        // CSC: the line leaves the first circle and meets the last at heading `h`.
        let (h, line) = if k1 == k3 {
            // Outer tangent: parallel to the line of centres.
            (base, d)
        } else {
            // Inner tangent: it crosses the line of centres; with the line's direction `u`,
            // c2 − c1 = line·u − 2r k1·perp(u).
            let sq = d * d - 4.0 * r * r;
            if sq < -TANGENCY_SLACK * 4.0 * r * r {
                return None;
            }
            let line = sq.max(0.0).sqrt();
            (base + k1 * (2.0 * r).atan2(line), line)
        };
        return Some([turn(k1, a.yaw, h), line, turn(k3, h, b.yaw)]);
    }
    // CCC: a middle circle of radius r touching both end circles, its centre 2r from each.
    if d > 4.0 * r * (1.0 + TANGENCY_SLACK) {
        return None;
    }
    let u = Point::new(base.cos(), base.sin());
    let height = (4.0 * r * r - d * d / 4.0).max(0.0).sqrt();
    [1.0, -1.0]
        .into_iter()
        .map(|side| {
            let c3 = c1 + u * (d / 2.0) + u.perp() * (side * height);
            // Headings where the middle circle is entered and left: at the touching points,
            // perpendicular to the line of centres.
            let w1 = c3 - c1;
            let w2 = c3 - c2;
            let h1 = w1.y.atan2(w1.x) + k1 * FRAC_PI_2;
            let h2 = w2.y.atan2(w2.x) + k3 * FRAC_PI_2;
            [turn(k1, a.yaw, h1), turn(k2, h1, h2), turn(k3, h2, b.yaw)]
        })
        .min_by(|x, y| x.iter().sum::<Real>().total_cmp(&y.iter().sum::<Real>()))
}

/// Drive `len` metres from `pose` with turn `k` (+1 left, −1 right, 0 straight) at radius `r`.
/// The heading is not wrapped.
fn advance(pose: Pose, k: Real, len: Real, r: Real) -> Pose {
    if k == 0.0 {
        return Pose {
            p: pose.p + pose.heading() * len,
            yaw: pose.yaw,
        };
    }
    // Along the chord: length 2r·|sin(Δ/2)|, direction halfway between the two headings
    // (accurate for short turns, where the centre form would cancel).
    let delta = k * len / r;
    let chord = 2.0 * r * k * (delta / 2.0).sin();
    Pose {
        p: pose.p + unit(pose.yaw + delta / 2.0) * chord,
        yaw: pose.yaw + delta,
    }
}

/// The unit vector at angle `theta`.
fn unit(theta: Real) -> Point {
    Point::new(theta.cos(), theta.sin())
}

/// `theta` modulo 2π in `[0, 2π)`, with a turn within round-off of a full circle taken as none.
fn ccw(theta: Real) -> Real {
    let t = theta.rem_euclid(TAU);
    if t >= TAU - FULL_TURN_SLACK {
        0.0
    } else {
        t
    }
}

/// `theta` wrapped to `(−π, π]`.
pub fn wrap_angle(theta: Real) -> Real {
    let t = theta.rem_euclid(TAU);
    if t > PI {
        t - TAU
    } else {
        t
    }
}

#[cfg(test)]
mod tests;
