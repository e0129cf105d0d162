//! The search's nodes and queue entries.

use super::tangent::Turn;
use crate::geometry::{Disk, Point, Real};
use std::cmp::Ordering;

/// No disk: the goal as a target, the start's parent.
pub(crate) const NONE: u32 = u32::MAX;

/// An arrival reached by the search (index 0 is the start).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Arrival {
    /// The disk (the start's rail id for the start).
    pub disk: u32,
    /// The turn on it.
    pub turn: Turn,
    /// Outward normal at the arrival point.
    pub normal: Point,
    /// Travel coordinate of the arrival point.
    pub tau: Real,
    /// True travel angle of the arrival point, radians.
    pub alpha: Real,
    /// Travel coordinate of free rim ahead.
    pub room: Real,
    /// Cost from the start, metres.
    pub g: Real,
    /// Radius of its disk (0 for the start), metres.
    pub radius: Real,
    /// The arrival it came from ([`NONE`] for the start).
    pub parent: u32,
    /// The departure `(rail disk, turn, index)` it came by.
    pub via: (u32, Turn, u32),
}

/// A window `lo..hi` of the rail of arrival `from` (`wrap`: reached after passing the rail's
/// origin, a full turn further); `k` is its smallest key.
pub(crate) struct Entry {
    pub f: Real,
    pub seq: u32,
    pub from: u32,
    pub lo: u32,
    pub hi: u32,
    pub k: u32,
    pub wrap: bool,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    /// The heap pops the smallest `f`, ties to the earliest pushed.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.seq.cmp(&self.seq))
    }
}

/// A lower bound on the length of any path from `s` to `g` that touches disk `d`: every point
/// x of the disk has |s − x| + |x − g| ≥ |s − c| + |c − g| − 2r.
pub(crate) fn through_disk(s: Point, g: Point, d: &Disk) -> Real {
    d.center.dist(s) + d.center.dist(g) - 2.0 * d.radius
}

/// How a search ended.
pub(crate) enum Ending {
    /// The last arrival before the goal and the departure to the goal it took.
    Found(u32, (u32, Turn, u32)),
    /// Every reachable node was expanded.
    Exhausted,
    /// The time limit passed.
    Timeout,
}

/// A heap entry that pops the smallest cost first, ties to the smaller id.
#[derive(PartialEq)]
pub(crate) struct Queued<I>(pub Real, pub I);
impl<I: Ord> Eq for Queued<I> {}
impl<I: Ord> PartialOrd for Queued<I> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl<I: Ord> Ord for Queued<I> {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
