//! A* over the tangent visibility graph, generating each node's edges best first.
//!
//! A node is an *arrival*: the start, or a point where a tangent segment reaches a disk and the
//! path goes on around it turning one way. From an arrival at travel angle `α_a` with cost
//! `g_a`, the path follows the free rim ahead and leaves along a tangent that continues the arc
//! (a shortest path never leaves against its turn, which halves the tangents). Departure `k`
//! of that rim reaches its head at estimated total
//! `f = g_a + r (α_k − α_a) + len_k + h(head_k) = (g_a − r α_a) + key_k`,
//! where `key_k = r α_k + len_k + h(head_k)` does not depend on the arrival. So the
//! departures of each rim are sorted along it with a range-minimum tree over their keys, and an
//! arrival enumerates the departures in its free window in increasing `f` (pop the window's
//! minimum, push the two sub-windows on either side). A taken departure's key becomes
//! infinite, so a window never offers it again (a window queued before is queued once more at
//! its best untaken departure). The heuristic `h` is consistent: the straight-line distance to
//! the goal in the first pass (a segment is as long as its chord, an arc longer), and in the
//! later ones the bound of `rooms.rs`, which follows the gaps in long walls and never falls
//! below the straight line, or the larger of it and the king-move bound of `lattice.rs`, which
//! follows corridors (a maximum of consistent bounds is one), or the latter alone where it
//! sees further from the start. Entries pop in `f` order with ties to the earliest pushed, and an
//! entry's tangent segment is collision-checked only when it pops (the disks that last blocked
//! a segment from the same rim first), so the first free segment to the goal ends the search
//! with a shortest path. A departure is taken once (the first time is the cheapest), and an
//! arrival that another arrival on the same rim reaches more cheaply along a free arc is
//! dropped before its segment is checked.
//!
//! Each pass is bounded by a length U: a disk no path of length ≤ U can touch (outside the
//! ellipse |s − x| + |x − g| ≤ U, or, once the lattices are built, with the least sum of
//! their bounds from the start and to the goal over its cells above U) gets no tangents, and
//! a tangent or entry whose lower bound (distance from the start + its own length + distance
//! to the goal) exceeds U is dropped.
//! Every node of a path no longer than U passes these tests, so a pass with U ≥ the optimum
//! finds the optimum; a pass that finds nothing is repeated with a larger U, at least the
//! smallest lower bound it dropped. A pass that dropped nothing and found nothing proves that
//! no path exists. The first U is 0.5 % above the straight-line distance and the slack grows
//! fourfold per pass, so the last pass dominates the cost.

use super::lattice::Lattice;
use super::node::{Arrival, Ending, Entry, NONE};
use super::pocket::recessed;
use super::rail::{build_rails, start_rail, Departure, Rail};
use super::rim::{advance, arc_sweep, diamond, travel, travel_angle, Rim, PERIOD};
use super::rooms::Rooms;
use super::tangent::Turn;
use super::{segment_enters, Graph, SearchStats, TOLERANCE};
use crate::geometry::{Point, Real, Segment};
use crate::world::DiskWorld;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::time::Instant;

/// Most departures, arrivals and open entries a search holds (about 400 MB with their
/// indexes): a search that reaches it ends as at its time limit, so no time limit lets the
/// tangent graph of a huge world grow without bound.
const MAX_HELD: usize = 6_000_000;

/// The lattice is built only where no path is known within this factor of the rooms' bound
/// (or the straight line) at the start.
const LATTICE_DETOUR: Real = 1.1;

/// The start's lattice is built only when more disks than this lie in the pass's ellipse.
const MANY_CANDIDATES: usize = 200;

/// How many of the disks that blocked a departure of a disk are tried first on its next ones.
const BLOCKERS: usize = 4;

/// The rails of one disk (per turn), the arrivals kept on each, and the disks that last
/// blocked a segment leaving it (most recent first, [`NONE`] where unused).
struct DiskRails {
    rails: [Rail; 2],
    kept: [Vec<u32>; 2],
    blockers: [u32; BLOCKERS],
}

impl DiskRails {
    fn new(rails: [Rail; 2]) -> Self {
        DiskRails {
            rails,
            kept: Default::default(),
            blockers: [NONE; BLOCKERS],
        }
    }
}

/// The search state: rims and rails of the disks reached, the open list and the arrivals.
pub(crate) struct Search<'w> {
    world: &'w DiskWorld,
    graph: Graph,
    /// Where the path starts.
    pub start: Point,
    /// Where it ends.
    pub goal: Point,
    rims: Vec<Option<Rim>>,
    /// Per disk, whether the union graph takes it in (`None`: not yet decided): its circle has
    /// a free part and not all of it lies in pockets (see `pocket.rs`).
    on_rim: Vec<Option<bool>>,
    /// Rails per disk (index n: the start's) and the arrivals kept on each, per turn.
    rails: Vec<Option<DiskRails>>,
    heap: BinaryHeap<Entry>,
    /// Departures held on the rails built this pass.
    held: usize,
    seq: u32,
    /// This pass's bound U on the length, metres.
    bound: Real,
    /// The disks a path no longer than `bound` may touch, in id order.
    candidates: Vec<u32>,
    /// The smallest lower bound dropped in this pass (∞ when nothing was).
    dropped: Real,
    /// The rooms bounding the distance to the goal (`None`: the straight line; built for the
    /// passes after the first, see [`Rooms`]).
    rooms: Option<Rooms>,
    /// The king-move bound on a lattice of cells (`None`: not built; built with the rooms,
    /// see [`Lattice`]), used where it sees a detour from the start.
    lattice: Option<Lattice>,
    /// The same cells' bound on the distance from the start (built with the lattice), for the
    /// candidate disks.
    from_start: Option<Lattice>,
    /// Whether the rooms and the lattice have been considered (once per search).
    bounds_built: bool,
    /// The length of a free path known to the search (∞ when none is).
    upper: Real,
    /// Every arrival reached, in the order reached.
    pub arrivals: Vec<Arrival>,
    /// Counters.
    pub stats: SearchStats,
}

impl<'w> Search<'w> {
    /// A search from `start` to `goal` (both free) in `world` over the tangent graph `graph`.
    pub(crate) fn new(world: &'w DiskWorld, start: Point, goal: Point, graph: Graph) -> Self {
        let n = world.disks().len();
        let mut rims = Vec::new();
        rims.resize_with(n, || None);
        let mut rails = Vec::new();
        rails.resize_with(n + 1, || None);
        Search {
            world,
            graph,
            on_rim: vec![None; n],
            start,
            goal,
            rims,
            rails,
            heap: BinaryHeap::new(),
            held: 0,
            seq: 0,
            bound: Real::INFINITY,
            candidates: Vec::new(),
            dropped: Real::INFINITY,
            rooms: None,
            lattice: None,
            from_start: None,
            bounds_built: false,
            upper: Real::INFINITY,
            arrivals: Vec::new(),
            stats: SearchStats::default(),
        }
    }

    /// The id of the start's rail.
    fn start_id(&self) -> u32 {
        self.world.disks().len() as u32
    }

    /// Whether `a` is the start.
    pub(crate) fn is_start(&self, a: &Arrival) -> bool {
        a.disk == self.start_id()
    }

    /// The rim of a disk the search has reached.
    pub(crate) fn rim(&self, disk: u32) -> &Rim {
        self.rims[disk as usize]
            .as_ref()
            .expect("a reached disk has a rim")
    }

    fn rail(&self, disk: u32, turn: Turn) -> &Rail {
        &self.rails[disk as usize]
            .as_ref()
            .expect("a reached disk has rails")
            .rails[turn.index()]
    }

    /// Departure `k` of the rail of `disk` (or the start) for `turn`.
    pub(crate) fn departure(&self, disk: u32, turn: Turn, k: u32) -> &Departure {
        &self.rail(disk, turn).dep[k as usize]
    }

    /// Where departure `d` of `src` leaves, and where its segment ends.
    pub(crate) fn ends(&self, src: u32, d: &Departure) -> (Point, Point) {
        let point = |id: u32, n: Point| {
            let disk = self.world.disks()[id as usize];
            disk.center + n * disk.radius
        };
        let from = if src == self.start_id() {
            self.start
        } else {
            point(src, d.normal)
        };
        let to = if d.target == NONE {
            self.goal
        } else {
            point(d.target, d.to_normal)
        };
        (from, to)
    }

    /// The swept angle (radians) from arrival `a` to departure `d` of its rail, `wrap` when
    /// past the rail's origin.
    pub(crate) fn sweep(&self, a: &Arrival, d: &Departure, wrap: bool) -> Real {
        if self.is_start(a) {
            0.0
        } else {
            (d.alpha + if wrap { TAU } else { 0.0 } - a.alpha).max(0.0)
        }
    }

    /// Whether something with lower bound `lb` may lie on a path within this pass's bound
    /// (otherwise `lb` is noted as dropped).
    fn within(&mut self, lb: Real) -> bool {
        if lb <= self.bound {
            true
        } else {
            self.dropped = self.dropped.min(lb);
            false
        }
    }

    /// Whether the segment `a`–`b` leaving the rail of `src` enters no disk deeper than the
    /// tolerance, ignoring the disks `skip` it is tangent to. The disks that last blocked a
    /// segment leaving `src` are tried first (neighbouring departures tend to meet the same
    /// wall), then every disk near the segment: O(cells crossed × disks per cell).
    fn segment_clear(&mut self, src: u32, a: Point, b: Point, skip: [u32; 2]) -> bool {
        self.stats.segment_checks += 1;
        let s = Segment::new(a, b);
        let disks = self.world.disks();
        let enters =
            |id: u32| id != skip[0] && id != skip[1] && segment_enters(&s, &disks[id as usize]);
        let cache = &mut self.rails[src as usize]
            .as_mut()
            .expect("a reached disk has rails")
            .blockers;
        if let Some(i) = cache.iter().position(|&id| id != NONE && enters(id)) {
            cache[..=i].rotate_right(1);
            return false;
        }
        let mut blocker = NONE;
        let _ = self.world.visit_near_segment(a, b, |id| {
            if enters(id) {
                blocker = id;
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        if blocker == NONE {
            return true;
        }
        cache.rotate_right(1);
        cache[0] = blocker;
        false
    }

    fn ensure_rim(&mut self, disk: u32) -> &Rim {
        if self.rims[disk as usize].is_none() {
            self.rims[disk as usize] = Some(Rim::new(self.world, disk));
        }
        self.rim(disk)
    }

    /// Whether disk `disk` enters the union graph: part of its circle is free, and not all of
    /// that in pockets of the union ([`recessed`]).
    fn is_on_rim(&mut self, disk: u32) -> bool {
        if let Some(on) = self.on_rim[disk as usize] {
            return on;
        }
        let (world, start, goal) = (self.world, self.start, self.goal);
        let rim = self.ensure_rim(disk);
        let on = !rim.is_whole() && !recessed(world, rim, start, goal);
        self.on_rim[disk as usize] = Some(on);
        on
    }

    fn ensure_rails(&mut self, disk: u32) {
        if self.rails[disk as usize].is_none() {
            self.stats.disks_reached += 1;
            self.ensure_rim(disk);
            let rim = self.rims[disk as usize].as_ref().expect("just built");
            let mut dropped = self.dropped;
            let (world, goal) = (self.world, self.goal);
            let union = (self.graph == Graph::Union).then_some(&self.rims[..]);
            let (rooms, lattice) = (&self.rooms, &self.lattice);
            let rails = build_rails(
                world,
                rim,
                disk,
                &self.candidates,
                union,
                (self.start, goal),
                self.bound,
                &mut dropped,
                &mut |target, x| heuristic(rooms, lattice, world, goal, target, x),
            );
            self.dropped = dropped;
            self.held += rails[0].dep.len() + rails[1].dep.len();
            self.rails[disk as usize] = Some(DiskRails::new(rails));
        }
    }

    /// Whether the search holds [`MAX_HELD`] departures, arrivals and open entries.
    fn is_full(&self) -> bool {
        self.held + self.arrivals.len() + self.heap.len() >= MAX_HELD
    }

    /// Run passes with a growing bound until the goal is reached, a pass that dropped nothing
    /// is exhausted, or `time_limit` seconds pass. After the first pass that finds nothing,
    /// `upper` may give the length of a free path: the next pass is bounded by it (and finds
    /// the optimum), and the bounds grow on past it only if that pass finds nothing after all.
    pub(crate) fn run(&mut self, time_limit: Real, upper: impl FnOnce() -> Option<Real>) -> Ending {
        let t0 = Instant::now();
        let straight = self.start.dist(self.goal);
        let mut bound = straight * 1.005 + TOLERANCE;
        let mut upper = Some(upper);
        let mut cap = Real::INFINITY;
        loop {
            match self.pass(bound, t0, time_limit) {
                Ending::Exhausted if self.dropped.is_finite() => {
                    if let Some(ask) = upper.take() {
                        if let Some(u) = ask().filter(|u| u.is_finite()) {
                            cap = u * (1.0 + 1e-9) + TOLERANCE;
                            self.upper = cap;
                        }
                    }
                    let next = self.dropped.max(straight + 4.0 * (bound - straight));
                    // Straight to the free path's length, which the optimum is not above.
                    bound = if bound < cap {
                        cap.max(self.dropped)
                    } else {
                        next
                    };
                }
                end => return end,
            }
        }
    }

    /// One pass bounded by `bound` (see the module doc).
    fn pass(&mut self, bound: Real, t0: Instant, time_limit: Real) -> Ending {
        self.stats.passes += 1;
        let (start, goal, sid) = (self.start, self.goal, self.start_id());
        self.bound = bound;
        self.dropped = Real::INFINITY;
        self.heap.clear();
        self.arrivals.clear();
        self.rails.iter_mut().for_each(|r| *r = None);
        self.held = 0;
        if self.stats.passes > 1 && !self.bounds_built && self.graph == Graph::Union {
            self.bounds_built = true;
            self.rooms = Rooms::new(self.world, goal).filter(|r| r.sees_detour(self.world, start));
            // Where the rooms' bound, or the straight line, is already near a known path's
            // length, the lattice could narrow the search too little to pay for itself.
            let straight = start.dist(goal);
            let known = match &self.rooms {
                Some(r) => r.bound(self.world, None, start),
                None => straight,
            };
            if self.upper > LATTICE_DETOUR * known {
                self.lattice = Lattice::new(self.world, goal).filter(|l| l.bound(start) > straight);
                // Where the lattice sees further than the rooms from the start, the rooms'
                // bound would rarely raise it and costs more to evaluate.
                if self
                    .lattice
                    .as_ref()
                    .is_some_and(|l| l.bound(start) >= known)
                {
                    self.rooms = None;
                }
                // The start's count over the cells narrows the candidates; among few disks the
                // ellipse leaves too few for it to pay for its breadth-first search.
                let inside = self
                    .world
                    .disks()
                    .iter()
                    .filter(|d| super::node::through_disk(start, goal, d) <= bound)
                    .count();
                if inside > MANY_CANDIDATES {
                    self.from_start = self.lattice.as_ref().and_then(|l| l.rebased(start));
                }
            }
        }
        let mut candidates = Vec::new();
        for (j, d) in self.world.disks().iter().enumerate() {
            let mut lb = super::node::through_disk(start, goal, d);
            if let (Some(to_goal), Some(from_start)) = (&self.lattice, &self.from_start) {
                if lb <= self.bound {
                    lb = lb.max(to_goal.through_disk(from_start, d));
                }
            }
            if self.within(lb) && (self.graph != Graph::Union || self.is_on_rim(j as u32)) {
                candidates.push(j as u32);
            }
        }
        self.candidates = candidates;
        let mut dropped = self.dropped;
        let world = self.world;
        let union = (self.graph == Graph::Union).then_some(&self.rims[..]);
        let (rooms, lattice) = (&self.rooms, &self.lattice);
        let rail = start_rail(
            world,
            &self.candidates,
            union,
            (start, goal),
            bound,
            &mut dropped,
            &mut |target, x| heuristic(rooms, lattice, world, goal, target, x),
        );
        self.dropped = dropped;
        let none = Rail::new(Vec::new(), Vec::new());
        self.rails[sid as usize] = Some(DiskRails::new([rail, none]));
        let at_start = Arrival {
            disk: sid,
            turn: Turn::Ccw,
            normal: Point::default(),
            tau: 0.0,
            alpha: 0.0,
            room: 0.0,
            g: 0.0,
            radius: 0.0,
            parent: NONE,
            via: (NONE, Turn::Ccw, 0),
        };
        self.arrivals.push(at_start);
        self.open(0);
        let mut pops = 0u64;
        while let Some(e) = self.heap.pop() {
            pops += 1;
            if pops % 512 == 0
                && (crate::cancel::requested()
                    || t0.elapsed().as_secs_f64() > time_limit
                    || self.is_full())
            {
                return Ending::Timeout;
            }
            if let Some(end) = self.take(&e) {
                return end;
            }
        }
        Ending::Exhausted
    }

    /// Queue the free window ahead of arrival `a` on its rail (the whole rail for the start).
    fn open(&mut self, a: u32) {
        let arr = self.arrivals[a as usize];
        let rail = self.rail(arr.disk, arr.turn);
        let m = rail.dep.len() as u32;
        if self.is_start(&arr) {
            return self.push_window(a, 0, m, false);
        }
        let lo = rail.dep.partition_point(|d| d.tau < arr.tau - 1e-12) as u32;
        let end = arr.tau + arr.room + 1e-12;
        if end < PERIOD {
            let hi = rail.dep.partition_point(|d| d.tau <= end) as u32;
            self.push_window(a, lo, hi, false);
        } else {
            let hi = (rail.dep.partition_point(|d| d.tau <= end - PERIOD) as u32).min(lo);
            self.push_window(a, lo, m, false);
            self.push_window(a, 0, hi, true);
        }
    }

    /// Queue departures `lo..hi` of arrival `a`'s rail at the smallest estimate among them.
    fn push_window(&mut self, a: u32, lo: u32, hi: u32, wrap: bool) {
        if lo >= hi {
            return;
        }
        let arr = self.arrivals[a as usize];
        let rail = self.rail(arr.disk, arr.turn);
        let k = rail
            .argmin(lo as usize, hi as usize)
            .expect("a non-empty window");
        // g + r (α_k − α) + len + h = (g − r α) + key_k, a full turn more when wrapped.
        if rail.is_taken(k) {
            return; // every departure of the window is taken
        }
        let r = arr.radius;
        let f = arr.g - r * arr.alpha + rail.key(k) + if wrap { TAU * r } else { 0.0 };
        if self.within(f) {
            self.seq += 1;
            self.heap.push(Entry {
                f,
                seq: self.seq,
                from: a,
                lo,
                hi,
                k,
                wrap,
            });
        }
    }

    /// An entry popped: its sub-windows queued, then its departure taken (once): the segment
    /// checked, the goal reached or a new arrival opened.
    fn take(&mut self, e: &Entry) -> Option<Ending> {
        let arr = self.arrivals[e.from as usize];
        let (disk, turn) = (arr.disk, arr.turn);
        let rail = &mut self.rails[disk as usize]
            .as_mut()
            .expect("a reached disk has rails")
            .rails[turn.index()];
        if rail.is_taken(e.k) {
            // Taken since the window was queued: queue it again at its best untaken departure.
            self.push_window(e.from, e.lo, e.hi, e.wrap);
            return None;
        }
        rail.take(e.k);
        self.push_window(e.from, e.lo, e.k, e.wrap);
        self.push_window(e.from, e.k + 1, e.hi, e.wrap);
        self.stats.expanded += 1;
        let d = self.departure(disk, turn, e.k);
        let (target, to_turn, n, len) = (d.target, d.to_turn, d.to_normal, d.len);
        let (from, to) = self.ends(disk, d);
        let g = arr.g + arr.radius * self.sweep(&arr, d, e.wrap) + len;
        let skip = if self.is_start(&arr) { NONE } else { disk };
        if target == NONE {
            return self
                .segment_clear(disk, from, to, [skip, NONE])
                .then_some(Ending::Found(e.from, (disk, turn, e.k)));
        }
        let p = diamond(n);
        let rim = self.ensure_rim(target);
        if !rim.is_free(p) {
            return None;
        }
        let (room, rt) = (rim.room(p, to_turn), rim.radius);
        let tau = travel(n, to_turn);
        let alpha = travel_angle(n, to_turn, tau);
        // Dropped when an arrival kept on this rim reaches it more cheaply along a free arc
        // (tested before the segment: either way the departure ends here).
        if let Some(rails) = &self.rails[target as usize] {
            let dominated = rails.kept[to_turn.index()].iter().any(|&i| {
                let old = &self.arrivals[i as usize];
                let forward = advance(old.tau, tau);
                forward <= old.room + 1e-12
                    && old.g + rt * arc_sweep(old.normal, n, to_turn, forward) <= g
            });
            if dominated {
                return None;
            }
        }
        if !self.segment_clear(disk, from, to, [skip, target]) {
            return None;
        }
        self.ensure_rails(target);
        let new = Arrival {
            disk: target,
            turn: to_turn,
            normal: n,
            tau,
            alpha,
            room,
            g,
            radius: rt,
            parent: e.from,
            via: (disk, turn, e.k),
        };
        let id = self.arrivals.len() as u32;
        self.arrivals.push(new);
        self.rails[target as usize]
            .as_mut()
            .expect("just built")
            .kept[to_turn.index()]
        .push(id);
        self.open(id);
        None
    }
}

/// The search's lower bound on the distance from `x` (a point of disk `target`, or the goal for
/// [`NONE`]) to the goal: the larger of the rooms' (when built, else the straight line) and
/// the lattice's (when built).
fn heuristic(
    rooms: &Option<Rooms>,
    lattice: &Option<Lattice>,
    world: &DiskWorld,
    goal: Point,
    target: u32,
    x: Point,
) -> Real {
    if target == NONE {
        return x.dist(goal);
    }
    let h = match rooms {
        Some(r) => r.bound(world, Some(target), x),
        None => x.dist(goal),
    };
    match lattice {
        Some(l) => h.max(l.bound(x)),
        None => h,
    }
}
