//! RRT-Connect for a car (Kuffner & LaValle 2000, in a Dubins state space as OMPL's
//! `RRTConnect` runs in `DubinsStateSpace`): two trees of poses, from the start and from the
//! goal, each extended along shortest Dubins paths toward random poses and greedily connected
//! to the other. Every edge is a Dubins path of turning radius `radius`, so the result is a
//! chain of lines and arcs of exactly that radius, tangent-continuous (G1), from the start pose
//! to the goal pose, driven forward all the way.
//!
//! ```
//! use mrrt_core::geometry::{Aabb, Disk, Point, Pose};
//! use mrrt_core::planners::{dubins_connect, DubinsConnectConfig, Status};
//! use mrrt_core::{DiskWorld, Rng};
//! let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 40.0));
//! let world = DiskWorld::new(bounds, vec![Disk::new(Point::new(20.0, 20.0), 5.0)], 0.0);
//! let (start, goal) = (Pose::new(5.0, 20.0, 0.0), Pose::new(35.0, 20.0, 0.0));
//! let cfg = DubinsConnectConfig { radius: 2.0, ..Default::default() };
//! let out = dubins_connect(&world, start, goal, &cfg, &mut Rng::new(1));
//! assert_eq!(out.status, Status::Exact);
//! assert!(out.pieces[0].start().dist(start.p) < 1e-9);
//! assert!(out.pieces.last().unwrap().end().dist(goal.p) < 1e-9);
//! assert!(out.length >= 30.0);
//! ```
//!
//! Cost: each iteration is one nearest-neighbour query (the trees' k-d index), one Dubins
//! solve (O(1)) and the collision checks of at most three pieces; a connection repeats that
//! until it reaches the other tree or is blocked.

mod simplify;
#[cfg(test)]
mod tests;

use super::extend::Budget;
use super::tree::Tree;
use super::Status;
use crate::geometry::{dubins_shortest, DubinsPath, Pose, Real};
use crate::params::{check_range, declare_config, finite_or_none};
use crate::path::{pieces_length, Piece};
use crate::sampling::Rng;
use crate::world::CollisionChecker;
use std::f64::consts::PI;
use std::time::Instant;

pub use simplify::shortcut;

declare_config! {
    /// Configuration of [`dubins_connect`].
    pub struct DubinsConnectConfig {
        /// Turning radius of the car: the radius of every arc of the path.
        radius: Real = 1.0, unit "m", range [1e-6, 1e9];
        /// Range: the longest edge one extension adds (0: a fifth of the bounds' diagonal).
        range: Real = 0.0, unit "m", range [0, 1e9];
        /// Iterations (samples) before giving up with status timeout.
        max_iterations: u64 = 200_000, unit "", range [1, 1e12];
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
        /// Shorten the path found by Dubins shortcuts (see [`shortcut`]).
        simplify: bool = true, unit "", range [0, 1];
    }
}

/// What [`dubins_connect`] returns.
#[derive(Clone, Debug)]
pub struct DubinsOutcome {
    /// How it ended.
    pub status: Status,
    /// The path from start to goal as lines and arcs (empty unless `status` is `Exact`).
    pub pieces: Vec<Piece>,
    /// The poses the path's Dubins paths join, start first and goal last (empty unless
    /// `status` is `Exact`).
    pub poses: Vec<Pose>,
    /// Length of the path, metres (infinite without one).
    pub length: Real,
    /// Iterations used (samples drawn).
    pub iterations: u64,
    /// Nodes of the two trees together.
    pub tree_nodes: usize,
}

impl DubinsOutcome {
    fn failed(status: Status, iterations: u64, tree_nodes: usize) -> Self {
        Self {
            status,
            pieces: Vec::new(),
            poses: Vec::new(),
            length: Real::INFINITY,
            iterations,
            tree_nodes,
        }
    }
}

/// Search for a forward path of turning radius `cfg.radius` from `start` to `goal` in
/// `checker`'s world. Deterministic for a seed of `rng`. The start (then the goal) not free is
/// status invalid start (invalid goal); a spent budget, or trees of
/// `MAX_TREE_NODES` nodes, is status timeout.
pub fn dubins_connect<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Pose,
    goal: Pose,
    cfg: &DubinsConnectConfig,
    rng: &mut Rng,
) -> DubinsOutcome {
    if !start.is_finite() || !checker.point_free(start.p) {
        return DubinsOutcome::failed(Status::InvalidStart, 0, 0);
    }
    if !goal.is_finite() || !checker.point_free(goal.p) {
        return DubinsOutcome::failed(Status::InvalidGoal, 0, 0);
    }
    let bounds = checker.bounds();
    let range = if cfg.range > 0.0 {
        cfg.range
    } else {
        0.2 * bounds.min.dist(bounds.max)
    };
    let grow = Grow {
        checker,
        radius: cfg.radius,
        range,
    };
    let mut trees = [PoseTree::new(start, true), PoseTree::new(goal, false)];
    let mut budget = Budget::new(cfg.max_iterations, cfg.time_limit);
    let mut a = 0;
    let mut joined = None;
    while joined.is_none() && budget.tick() && !trees.iter().any(PoseTree::is_full) {
        // sample a random pose: a uniform point of the bounds, a uniform heading
        let p = rng.point_in(bounds);
        let q_rand = Pose {
            p,
            yaw: rng.range(-PI, PI),
        };
        // EXTEND the current tree toward it
        let (first, second) = trees.split_at_mut(1);
        let (ta, tb) = if a == 0 {
            (&mut first[0], &mut second[0])
        } else {
            (&mut second[0], &mut first[0])
        };
        if let Extension::Added(new) | Extension::Reached(new) = grow.extend(ta, q_rand) {
            // CONNECT: extend the other tree toward the new pose until reached or blocked
            let target = ta.pose(new);
            if let Some(reached) = grow.connect(tb, target, budget.deadline) {
                joined = Some(if a == 0 {
                    (new, reached)
                } else {
                    (reached, new)
                });
            }
        }
        // SWAP the trees
        a = 1 - a;
    }
    let nodes = trees.iter().map(|t| t.tree.len()).sum();
    let Some((s, g)) = joined else {
        return DubinsOutcome::failed(Status::Timeout, budget.used, nodes);
    };
    let mut chain = trees[0].edges_from_root(s);
    chain.extend(trees[1].edges_to_root(g));
    if cfg.simplify {
        chain = shortcut(checker, &chain, rng).0;
    }
    let pieces: Vec<Piece> = chain.iter().flat_map(DubinsPath::pieces).collect();
    let mut poses: Vec<Pose> = chain.iter().map(|e| e.start).collect();
    poses.push(chain.last().map_or(start, DubinsPath::end));
    DubinsOutcome {
        status: Status::Exact,
        length: pieces_length(&pieces),
        pieces,
        poses,
        iterations: budget.used,
        tree_nodes: nodes,
    }
}

/// Whether every piece of `path` is free.
pub(crate) fn path_free<C: CollisionChecker + ?Sized>(checker: &C, path: &DubinsPath) -> bool {
    path.pieces().iter().all(|p| checker.piece_free(p))
}

/// A tree of poses. The start tree's edges run from parent to child, the goal tree's from
/// child to parent, so that every edge is driven forward toward the goal.
struct PoseTree {
    /// Positions, parents and the nearest-neighbour index.
    tree: Tree,
    yaws: Vec<Real>,
    /// The Dubins path between each node and its parent (`None` at the root).
    edges: Vec<Option<DubinsPath>>,
    /// Whether edges leave the tree (the start tree).
    outward: bool,
}

impl PoseTree {
    fn new(root: Pose, outward: bool) -> Self {
        Self {
            tree: Tree::new(root.p),
            yaws: vec![root.yaw],
            edges: vec![None],
            outward,
        }
    }
    fn pose(&self, i: usize) -> Pose {
        Pose {
            p: self.tree.points()[i],
            yaw: self.yaws[i],
        }
    }
    fn is_full(&self) -> bool {
        self.tree.is_full()
    }
    fn add(&mut self, pose: Pose, parent: usize, edge: DubinsPath) -> usize {
        self.yaws.push(pose.yaw);
        self.edges.push(Some(edge));
        self.tree.add(pose.p, parent)
    }
    /// The edges from the root down to node `i` (the start tree).
    fn edges_from_root(&self, i: usize) -> Vec<DubinsPath> {
        let mut out = self.edges_to_root(i);
        out.reverse();
        out
    }
    /// The edges from node `i` up to the root (the goal tree).
    fn edges_to_root(&self, i: usize) -> Vec<DubinsPath> {
        let mut out = Vec::new();
        let mut cur = i;
        while let (Some(p), Some(e)) = (self.tree.parent(cur), self.edges[cur]) {
            out.push(e);
            cur = p;
        }
        out
    }
}

/// What one extension did.
enum Extension {
    /// Blocked: nothing was added.
    Trapped,
    /// A node was added, `range` short of the target.
    Added(usize),
    /// The target itself was added.
    Reached(usize),
}

/// How trees grow: in which world, at which turning radius, by at most how much.
struct Grow<'a, C: ?Sized> {
    checker: &'a C,
    radius: Real,
    range: Real,
}

impl<C: CollisionChecker + ?Sized> Grow<'_, C> {
    /// Extend `tree` from its node nearest to `target` (by position) along the shortest Dubins
    /// path toward `target` (from `target`, for the goal tree), by at most `range`; the new
    /// node is added if its edge is free.
    fn extend(&self, tree: &mut PoseTree, target: Pose) -> Extension {
        // nearest neighbour in the tree
        let near = tree.tree.nearest(target.p);
        let from = tree.pose(near);
        let (a, b) = if tree.outward {
            (from, target)
        } else {
            (target, from)
        };
        let Some(path) = dubins_shortest(a, b, self.radius) else {
            return Extension::Trapped;
        };
        // new state: at most `range` along the path from the tree
        let reach = path.length() <= self.range;
        let (edge, pose) = match (reach, tree.outward) {
            (true, _) => (path, target),
            (false, true) => {
                let e = path.truncated(self.range);
                (e, e.end())
            }
            (false, false) => {
                let e = path.suffix(path.length() - self.range);
                (e, e.start)
            }
        };
        // the motion to it must be free
        if !path_free(self.checker, &edge) {
            return Extension::Trapped;
        }
        let new = tree.add(pose, near, edge);
        if reach {
            Extension::Reached(new)
        } else {
            Extension::Added(new)
        }
    }

    /// Extend `tree` toward `target` until it is reached (the node holding it) or the
    /// extension is blocked, the tree is full or `deadline` passes (`None`). The clock is read
    /// every 64 steps.
    fn connect(&self, tree: &mut PoseTree, target: Pose, deadline: Instant) -> Option<usize> {
        let mut steps: u64 = 0;
        loop {
            match self.extend(tree, target) {
                Extension::Reached(i) => return Some(i),
                Extension::Trapped => return None,
                Extension::Added(_) => {}
            }
            steps += 1;
            if tree.is_full()
                || (steps % 64 == 0 && (crate::cancel::requested() || Instant::now() >= deadline))
            {
                return None;
            }
        }
    }
}
