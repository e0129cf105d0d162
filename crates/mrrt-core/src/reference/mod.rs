//! The exact reference planner `visibility`: the true shortest collision-free path of a point
//! among closed disks (the inflated obstacles) inside the rectangle of the bounds. It is the
//! oracle the sampling planners' lengths are measured against.
//!
//! # Method
//!
//! A shortest path in the plane among convex obstacles is taut: straight where it is free of
//! the obstacles, wrapped around them where it touches. Among disks it is a chain of segments
//! tangent to the disks (or ending at the start and goal) and arcs of disk boundaries, each
//! arc continued by a tangent that keeps its turning direction. The search is A* over that
//! tangent visibility graph (see `search.rs`): start and goal tangents, outer and inner
//! bitangents, and arcs between the tangent points of one disk. A node's edges are generated
//! when it is reached, and handed out best first (a range-minimum tree over the tangents of each
//! disk), each tangent segment collision-checked with the grid index of the [`DiskWorld`] only
//! when it pops. Passes bounded by a growing length limit drop every disk and tangent that
//! cannot lie on a path within the limit; a pass that drops nothing and finds nothing proves
//! that there is no path.
//!
//! # Overlapping disks
//!
//! Where disks overlap, each covers part of the others' boundaries. Every disk's boundary is
//! cut into free arcs (circle–circle intersection, as angle intervals); a tangent point on a
//! covered part is discarded, and an arc may not pass from one free arc into the next through a
//! covered part. Overlapping disks have no inner bitangents; a disk inside another has none
//! at all, and disks that only touch pass the path through their contact point (touching is
//! free).
//!
//! The graph follows the boundary of the union of the disks only: a disk enters it when part
//! of its circle is free and not all of that part lies in a pocket between two neighbours
//! (`pocket.rs`: the stretch of a straight wall between its ends, the inner face of a ring),
//! and a tangent enters it when it reaches a free point of its target and enters none of the
//! disks that overlap either of its ends. A test keeps the plain graph (every tangent from a
//! free point to every disk) and checks that both give the same lengths.
//!
//! # The bounds
//!
//! The path stays in the closed rectangle of the bounds. Tangent points and arcs outside it
//! are cut away exactly like the parts of a boundary covered by another disk; a segment between
//! two points of the rectangle lies in it (it is convex). No rectangle corner or wall point is
//! needed as a node: a shortest path only bends where it wraps an obstacle, and the free space
//! is convex at every point of the walls (flat along them, 90° at the corners, less than 180°
//! where a disk crosses a wall), so a path that meets a wall runs straight along it, as part of
//! one of the tangent segments (a corridor between the wall and a row of disks tangent to it is
//! such a segment). The search is therefore exact with the walls too.
//!
//! # Tolerance
//!
//! Tangent paths touch the disks, so rounding matters: a segment or arc counts as free when it
//! enters no disk deeper than [`TOLERANCE`] (10⁻⁹ m) and leaves the bounds by no more. Exact
//! point checks (start and goal) are strict, as in every planner.
//!
//! # Cost
//!
//! The first time a pass reaches a disk, the disk's tangents are built: O(m log m) for the m
//! disks inside the pass's ellipse (a tangent to each, sorted along the rim, with the
//! range-minimum tree). Each entry popped costs O(log m + log N) and at most one segment check
//! of O(cells crossed × disks per cell). A* with the Euclidean heuristic reaches only disks near
//! the ellipse of paths no longer than the answer, so a pass costs O(k m log m) for the k disks
//! reached, not the O(n³) of building the whole graph; the passes grow geometrically, so the
//! last one dominates. Where the first pass fails (the optimum is more than 0.5 % longer than
//! the straight line), the later passes are ordered by a lower bound that follows the gaps of
//! long walls (`rooms.rs`: a Delaunay triangulation of the centres of the union's large
//! components, by the `spade` crate, cut into rooms joined by narrow gates), built once per
//! search in O(n log n) and used only when it sees a detour from the start, and, where the
//! rooms leave a known path's length well above their bound (a maze, nested rings), by the
//! larger of it and a bound that follows corridors (`lattice.rs`: king moves over the cells of
//! a lattice that the disks do not cover, a breadth-first search from the goal's cell over at
//! most 32,768 cells), or by that bound alone where it sees further from the start. Measured by
//! `examples/visibility_paper_maps.rs` on a shared 2-core machine: a median of 0.05–0.8 ms on the
//! paper's five maps (144–224 disks), about 6 ms with 1,656 disks and 90 ms with 6,624. On the
//! hard families (`examples/visibility_hard_maps.rs`, 50 seeds), medians of 2–5 ms on walls,
//! gaps, nested, maze and walls500 (p95 about 18–25 ms on nested, 11–16 ms on maze), about 1 ms
//! or less on the others.
//!
//! ```
//! use mrrt_core::geometry::{Aabb, Disk, Point};
//! use mrrt_core::reference::{Visibility, VisibilityConfig};
//! use mrrt_core::world::DiskWorld;
//! let w = DiskWorld::new(Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0)), vec![Disk::new(Point::new(5.0, 5.0), 1.0)], 0.0);
//! let p = Visibility::new(VisibilityConfig::default()).solve(&w, Point::new(1.0, 5.0), Point::new(9.0, 5.0));
//! let expected = 2.0 * 15f64.sqrt() + (std::f64::consts::PI - 2.0 * (0.25f64).acos());
//! assert!((p.length - expected).abs() < 1e-12);
//! ```

mod lattice;
mod node;
mod pocket;
mod rail;
mod rim;
mod rooms;
mod search;
mod tangent;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod union_tests;

use crate::geometry::{CircleArc, Disk, Point, Real, Segment};
use crate::params::{check_range, declare_config, finite_or_none};
use crate::path::{pieces_length, Piece};
// The status vocabulary is shared with the planners (a plain enum, no planning code).
use crate::planners::Status;
use crate::world::{CollisionChecker, DiskWorld};

mod cells;
pub use cells::{grid_shortest_path, map_shortest_path, polygon_shortest_path};
use node::Ending;
use search::Search;
use serde::Serialize;
use std::time::Instant;
use tangent::Turn;

/// How deep (metres) a segment or arc of the reference path may enter a disk, or leave the
/// bounds, and still count as free: tangent paths touch the disks, and rounding must not
/// block them.
pub const TOLERANCE: Real = 1e-9;

/// Whether segment `s` enters disk `d` deeper than [`TOLERANCE`].
pub(crate) fn segment_enters(s: &Segment, d: &Disk) -> bool {
    let r = d.radius - TOLERANCE;
    r > 0.0 && s.dist2_to_point(d.center) < r * r
}

declare_config! {
    /// Configuration of [`Visibility`].
    pub struct VisibilityConfig {
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
    }
}

/// Counters of one search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SearchStats {
    /// Nodes reached and expanded (start, arrivals, departures, goal).
    pub expanded: u64,
    /// Segment collision checks made.
    pub segment_checks: u64,
    /// Disks whose departure table was built (disks the search reached), over all passes.
    pub disks_reached: u64,
    /// Bounded passes run (see the module doc of `search.rs`).
    pub passes: u32,
}

/// The exact shortest path, as [`Visibility::solve`] returns it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShortestPath {
    /// `Exact`, `NoPath` (no free path exists), `Timeout`, `InvalidStart` or `InvalidGoal`.
    pub status: Status,
    /// Lines and arcs, end to end from start to goal (empty unless `Exact`).
    pub pieces: Vec<Piece>,
    /// Exact length of `pieces`, metres (infinite unless `Exact`).
    pub length: Real,
    /// Start, the tangent points in order, goal (empty unless `Exact`). Not itself free: its
    /// chords cut across the arcs.
    pub polyline: Vec<Point>,
    /// Counters.
    pub stats: SearchStats,
    /// Seconds spent.
    pub seconds: Real,
}

impl ShortestPath {
    /// Once found: the length of the pieces and the polyline of their ends (start, tangent
    /// points, goal). Nothing without a path.
    pub(crate) fn close(&mut self, start: Point, goal: Point) {
        if !self.ok() {
            return;
        }
        self.length = pieces_length(&self.pieces);
        self.polyline = vec![start];
        for p in &self.pieces {
            if self.polyline.last() != Some(&p.end()) {
                self.polyline.push(p.end());
            }
        }
        if self.polyline.len() == 1 {
            self.polyline.push(goal);
        }
    }

    /// Whether a path was found.
    pub fn ok(&self) -> bool {
        self.status == Status::Exact
    }
    /// The largest curvature along the path: 1 / the smallest arc radius, 0 when straight.
    pub fn max_curvature(&self) -> Real {
        self.pieces
            .iter()
            .map(Piece::max_curvature)
            .fold(0.0, Real::max)
    }
}

/// The exact shortest-path planner over the tangent visibility graph (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct Visibility {
    /// Its configuration.
    pub config: VisibilityConfig,
}

impl Visibility {
    /// A planner with configuration `config`.
    pub fn new(config: VisibilityConfig) -> Self {
        Self { config }
    }

    /// The shortest free path from `start` to `goal` in `world`. Cost: see the module doc
    /// (O(k n log n) for the k of n disks the search reaches).
    ///
    /// When the first bounded pass finds nothing (the optimum is more than 0.5 % longer than
    /// the straight line), the length of a free path bounds the later passes: M-RRT's guide
    /// (A* through a raster of the free space) tightened. A bound near the optimum keeps the
    /// last pass from reaching far past it; the answer does not depend on it.
    pub fn solve(&self, world: &DiskWorld, start: Point, goal: Point) -> ShortestPath {
        let deadline = Instant::now() + std::time::Duration::from_secs_f64(self.config.time_limit);
        let upper = || {
            let path = crate::planners::guide::guide_path(world, start, goal, Some(deadline))?;
            Some(crate::path::polyline_length(
                &crate::postprocess::tighten(world, &path).0,
            ))
        };
        self.solve_with(world, start, goal, Graph::Union, upper)
    }

    /// [`Visibility::solve`], with `upper` asked (once, after a first bounded pass that found
    /// nothing) for the length of some free path: later passes are bounded by it instead of
    /// growing past it. Any free path's length serves (none: `None`); the answer is the same
    /// shortest path, and a bound below the optimum only costs a pass.
    pub fn solve_bounded(
        &self,
        world: &DiskWorld,
        start: Point,
        goal: Point,
        upper: impl FnOnce() -> Option<Real>,
    ) -> ShortestPath {
        self.solve_with(world, start, goal, Graph::Union, upper)
    }

    /// [`Visibility::solve_bounded`] over the tangent graph `graph`.
    fn solve_with(
        &self,
        world: &DiskWorld,
        start: Point,
        goal: Point,
        graph: Graph,
        upper: impl FnOnce() -> Option<Real>,
    ) -> ShortestPath {
        let t0 = Instant::now();
        let mut out = ShortestPath {
            status: Status::Exact,
            pieces: Vec::new(),
            length: Real::INFINITY,
            polyline: Vec::new(),
            stats: SearchStats::default(),
            seconds: 0.0,
        };
        // Both ends must be free (strictly, as for every planner).
        if !world.point_free(start) {
            out.status = Status::InvalidStart;
        } else if !world.point_free(goal) {
            out.status = Status::InvalidGoal;
        } else if start == goal {
            out.pieces = vec![Piece::Line { a: start, b: goal }];
        } else {
            let mut search = Search::new(world, start, goal, graph);
            match search.run(self.config.time_limit, upper) {
                Ending::Found(last, to_goal) => out.pieces = chain(&search, last, to_goal),
                Ending::Exhausted => out.status = Status::NoPath,
                Ending::Timeout => out.status = Status::Timeout,
            }
            out.stats = search.stats;
        }
        out.close(start, goal);
        out.seconds = t0.elapsed().as_secs_f64();
        out
    }
}

/// Which tangents the search's graph holds (both give the same shortest paths).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Graph {
    /// Along the boundary of the union of the disks only: tangents between disks with a free
    /// part of their circle, leaving and reaching free points, and clear of the disks that
    /// overlap either end. What [`Visibility::solve`] searches.
    Union,
    /// Every tangent leaving a free point, to every disk near the ellipse of the bound: the
    /// plain tangent graph, kept for tests to compare with.
    #[cfg(test)]
    Plain,
}

/// The shortest path over the plain tangent graph ([`Graph::Plain`]).
#[cfg(test)]
pub(crate) fn shortest_path_plain(world: &DiskWorld, start: Point, goal: Point) -> ShortestPath {
    Visibility::default().solve_with(world, start, goal, Graph::Plain, || None)
}

/// The shortest path with the default configuration.
pub fn shortest_path(world: &DiskWorld, start: Point, goal: Point) -> ShortestPath {
    Visibility::default().solve(world, start, goal)
}

/// The pieces of the path that reaches the goal from arrival `last` by departure `to_goal`:
/// per disk visited an arc from where the path arrives to where it leaves, and the tangent
/// segments between, each piece starting exactly where the previous one ends. O(path nodes).
fn chain(search: &Search<'_>, last: u32, to_goal: (u32, Turn, u32)) -> Vec<Piece> {
    let mut hops = vec![(last, to_goal)];
    let mut i = last;
    while search.arrivals[i as usize].parent != node::NONE {
        let a = &search.arrivals[i as usize];
        hops.push((a.parent, a.via));
        i = a.parent;
    }
    hops.reverse();
    let mut pieces = Vec::new();
    let mut at = search.start;
    for (from, (disk, turn, k)) in hops {
        let a = &search.arrivals[from as usize];
        let d = search.departure(disk, turn, k);
        if !search.is_start(a) {
            let rim = search.rim(a.disk);
            let theta = a.normal.y.atan2(a.normal.x);
            let sweep = search.sweep(a, d, d.tau < a.tau - 1e-12);
            if sweep > 0.0 {
                let arc =
                    CircleArc::new(rim.center, rim.radius, theta, theta + turn.sign() * sweep);
                at = arc.end();
                pieces.push(Piece::Arc {
                    center: arc.center,
                    radius: arc.radius,
                    start_angle: arc.start_angle,
                    end_angle: arc.end_angle,
                });
            }
        }
        let to = if d.target == node::NONE {
            search.goal
        } else {
            let rim = search.rim(d.target);
            let theta = d.to_normal.y.atan2(d.to_normal.x);
            CircleArc::new(rim.center, rim.radius, theta, theta).start()
        };
        if to != at {
            pieces.push(Piece::Line { a: at, b: to });
        }
        at = to;
    }
    pieces
}
