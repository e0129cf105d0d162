//! The departures of one disk for one turn (a *rail*): every tangent segment that leaves its
//! free rim continuing the turn, sorted along the rim, with a range-minimum tree over the
//! part of their cost that does not depend on where the path arrived.

use super::node::NONE;
use super::rim::{diamond, travel, travel_angle, Rim};
use super::tangent::{tangent, Tangent, Turn};
use crate::geometry::{Point, Real};
use crate::world::DiskWorld;

/// One tangent segment leaving a disk (or the start), at a free point of its rim.
pub(crate) struct Departure {
    /// Travel coordinate of the departure point (sorts the rail).
    pub tau: Real,
    /// True travel angle of the departure point, radians.
    pub alpha: Real,
    /// Outward normal of its disk at the departure point.
    pub normal: Point,
    /// Outward normal of the target disk where the segment ends (unused for the goal).
    pub to_normal: Point,
    /// Segment length, metres.
    pub len: Real,
    /// The target disk, or [`NONE`] for the goal.
    pub target: u32,
    /// The turn the path takes on the target disk.
    pub to_turn: Turn,
}

/// The departures of one disk for one turn, sorted along the rim, with a range-minimum tree
/// over their keys and which of them have been taken (a taken departure's key is infinite, so
/// no window offers it again).
pub(crate) struct Rail {
    /// The departures.
    pub dep: Vec<Departure>,
    key: Vec<Real>,
    /// `tree[m + i] = i`; `tree[p]` the index of the smaller key of its two children.
    tree: Vec<u32>,
    taken: Vec<bool>,
}

impl Rail {
    /// A rail from departures sorted by `tau` and their keys. O(m).
    pub(crate) fn new(dep: Vec<Departure>, key: Vec<Real>) -> Rail {
        let m = dep.len();
        let mut tree = vec![0u32; 2 * m];
        for i in 0..m {
            tree[m + i] = i as u32;
        }
        let mut rail = Rail {
            dep,
            key,
            tree,
            taken: vec![false; m],
        };
        for p in (1..m).rev() {
            rail.tree[p] = rail.better(rail.tree[2 * p], rail.tree[2 * p + 1]);
        }
        rail
    }
    fn better(&self, a: u32, b: u32) -> u32 {
        if self.key[b as usize] < self.key[a as usize]
            || (self.key[b as usize] == self.key[a as usize] && b < a)
        {
            b
        } else {
            a
        }
    }
    /// The key of departure `k`: its estimated total cost less the cost of reaching its rim
    /// at travel angle 0 (infinite once taken).
    pub(crate) fn key(&self, k: u32) -> Real {
        self.key[k as usize]
    }
    /// Whether departure `k` has been taken.
    pub(crate) fn is_taken(&self, k: u32) -> bool {
        self.taken[k as usize]
    }
    /// Mark departure `k` taken: its key becomes infinite in the tree. O(log m).
    pub(crate) fn take(&mut self, k: u32) {
        self.taken[k as usize] = true;
        self.key[k as usize] = Real::INFINITY;
        let mut p = self.dep.len() + k as usize;
        while p > 1 {
            p >>= 1;
            self.tree[p] = self.better(self.tree[2 * p], self.tree[2 * p + 1]);
        }
    }
    /// The index of the smallest key in `lo..hi` (ties to the lower index). O(log m).
    pub(crate) fn argmin(&self, lo: usize, hi: usize) -> Option<u32> {
        let m = self.dep.len();
        let (mut l, mut r) = (lo + m, hi + m);
        let mut best: Option<u32> = None;
        while l < r {
            for idx in [(l & 1 == 1).then_some(l), (r & 1 == 1).then_some(r - 1)]
                .into_iter()
                .flatten()
            {
                let c = self.tree[idx];
                best = Some(best.map_or(c, |b| self.better(b, c)));
            }
            l = (l + 1) >> 1;
            r >>= 1;
        }
        best
    }
}

/// Whether a tangent `t` from the disk with rim `from` (`None`: the start) to disk `target`
/// (or the goal, [`NONE`]) lies along the boundary of the union of the disks, as far as the
/// rims tell: it reaches a free point of the target's rim, and enters none of the disks that
/// overlap either end. Every tangent segment of a shortest path passes; a segment refused
/// here would fail its full check in the search. O(disks overlapping the two ends).
fn along_union(
    world: &DiskWorld,
    rims: &[Option<Rim>],
    from: Option<(&Rim, u32)>,
    target: u32,
    t: &Tangent,
) -> bool {
    let source = from.map_or(NONE, |(_, id)| id);
    let skip = [source, target];
    if from.is_some_and(|(rim, _)| rim.segment_enters_overlap(world, t.from, t.to, skip)) {
        return false;
    }
    if target == NONE {
        return true;
    }
    let to = rims[target as usize]
        .as_ref()
        .expect("every candidate of the union graph has its rim");
    to.is_free(diamond(t.to_normal)) && !to.segment_enters_overlap(world, t.from, t.to, skip)
}

/// The two rails of `disk` (its rim `rim`): a tangent to every candidate disk for each pair of
/// turns, and to the goal, kept when it leaves from the free rim and its lower bound
/// `|s − from| + len + |to − g|` is within `bound` (the smallest one dropped is noted in
/// `dropped`), and, given the candidates' rims `union`, when it lies along the union's
/// boundary ([`along_union`]). O(m log m) for the m candidates.
/// `h(target, head)` is the lower bound on the distance from a departure's head (a point of
/// disk `target`, or the goal for [`NONE`]) to the goal that orders the search.
#[allow(clippy::too_many_arguments)]
pub(crate) fn build_rails(
    world: &DiskWorld,
    rim: &Rim,
    disk: u32,
    candidates: &[u32],
    union: Option<&[Option<Rim>]>,
    ends: (Point, Point),
    bound: Real,
    dropped: &mut Real,
    h: &mut impl FnMut(u32, Point) -> Real,
) -> [Rail; 2] {
    let (start, goal) = ends;
    let (c, r) = (rim.center, rim.radius);
    Turn::BOTH.map(|ta| {
        let mut list = Vec::new();
        let mut add = |t: Tangent, target: u32, to_turn: Turn| {
            let lb = t.from.dist(start) + t.len + t.to.dist(goal);
            if lb > bound {
                *dropped = dropped.min(lb);
                return;
            }
            // A departure on a covered part could only be reached through it, which the room
            // check refuses anyway; dropping it here keeps the rail short.
            let p = diamond(t.from_normal);
            let along =
                || union.is_none_or(|rims| along_union(world, rims, Some((rim, disk)), target, &t));
            if rim.is_free(p) && along() {
                let tau = travel(t.from_normal, ta);
                let alpha = travel_angle(t.from_normal, ta, tau);
                list.push(Departure {
                    tau,
                    alpha,
                    normal: t.from_normal,
                    to_normal: t.to_normal,
                    len: t.len,
                    target,
                    to_turn,
                });
            }
        };
        if let Some(t) = tangent(c, r, ta, goal, 0.0, Turn::Ccw) {
            add(t, NONE, Turn::Ccw);
        }
        for &j in candidates {
            let other = world.disks()[j as usize];
            for tb in Turn::BOTH {
                match tangent(c, r, ta, other.center, other.radius, tb) {
                    Some(t) if j != disk => add(t, j, tb),
                    _ => {}
                }
            }
        }
        list.sort_unstable_by(|a, b| {
            a.tau
                .total_cmp(&b.tau)
                .then(a.target.cmp(&b.target))
                .then(a.to_turn.index().cmp(&b.to_turn.index()))
        });
        let key = list
            .iter()
            .map(|d| r * d.alpha + d.len + h(d.target, head(world, goal, d)))
            .collect();
        Rail::new(list, key)
    })
}

/// The start's rail: straight to the goal, and a tangent to every candidate disk each way
/// within the bound (and, given the candidates' rims `union`, along the union's boundary),
/// ordered by `h` as in [`build_rails`]. O(m).
pub(crate) fn start_rail(
    world: &DiskWorld,
    candidates: &[u32],
    union: Option<&[Option<Rim>]>,
    ends: (Point, Point),
    bound: Real,
    dropped: &mut Real,
    h: &mut impl FnMut(u32, Point) -> Real,
) -> Rail {
    let (start, goal) = ends;
    let mut list = vec![Departure {
        tau: 0.0,
        alpha: 0.0,
        normal: Point::default(),
        to_normal: Point::default(),
        len: start.dist(goal),
        target: NONE,
        to_turn: Turn::Ccw,
    }];
    for &j in candidates {
        let d = world.disks()[j as usize];
        for tb in Turn::BOTH {
            if let Some(t) = tangent(start, 0.0, Turn::Ccw, d.center, d.radius, tb) {
                let lb = t.len + t.to.dist(goal);
                if lb > bound {
                    *dropped = dropped.min(lb);
                } else if union.is_none_or(|rims| along_union(world, rims, None, j, &t)) {
                    list.push(Departure {
                        tau: 0.0,
                        alpha: 0.0,
                        normal: Point::default(),
                        to_normal: t.to_normal,
                        len: t.len,
                        target: j,
                        to_turn: tb,
                    });
                }
            }
        }
    }
    let key = list
        .iter()
        .map(|d| d.len + h(d.target, head(world, goal, d)))
        .collect();
    Rail::new(list, key)
}

/// Where a departure's segment ends.
fn head(world: &DiskWorld, goal: Point, d: &Departure) -> Point {
    if d.target == NONE {
        goal
    } else {
        let t = world.disks()[d.target as usize];
        t.center + d.to_normal * t.radius
    }
}
