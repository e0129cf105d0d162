//! The planners. Each one searches for a raw path from any start to any goal in any
//! [`CollisionChecker`](crate::world::CollisionChecker) world; post-processing is separate
//! (see [`crate::postprocess`] and [`crate::pipeline`]).

mod bidirectional;
mod dubins_connect;
mod extend;
pub mod guide;
mod mrrt;
mod rrt;
mod rrt_connect;
mod rrt_star;
mod tree;

pub use dubins_connect::{dubins_connect, shortcut, DubinsConnectConfig, DubinsOutcome};
pub use mrrt::{Density, Mrrt, MrrtConfig};
pub use rrt::{Rrt, RrtConfig};
pub use rrt_connect::{RrtConnect, RrtConnectConfig, Steering};
pub use rrt_star::{RrtStar, RrtStarConfig};
pub use tree::Tree;

use crate::geometry::{Point, Real};
use extend::Grown;
use serde::Serialize;

/// How a search ended (OMPL's `PlannerStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A path from start to goal was found.
    Exact,
    /// The iteration or time budget ran out first.
    Timeout,
    /// The start is not free.
    InvalidStart,
    /// The goal is not free.
    InvalidGoal,
    /// No free path exists (a definite answer, from an exact planner).
    NoPath,
}

impl Status {
    /// Every status, the one with a path first.
    pub const ALL: [Status; 5] = [
        Status::Exact,
        Status::Timeout,
        Status::InvalidStart,
        Status::InvalidGoal,
        Status::NoPath,
    ];

    /// The name used in files.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Exact => "exact",
            Status::Timeout => "timeout",
            Status::InvalidStart => "invalid_start",
            Status::InvalidGoal => "invalid_goal",
            Status::NoPath => "no_path",
        }
    }
}

/// What a search returns: the outcome, the raw tree path and what plots and statistics need.
#[derive(Clone, Debug)]
pub struct SearchOutcome {
    /// How it ended.
    pub status: Status,
    /// The tree path from start to goal (empty unless `status` is `Exact`).
    pub path: Vec<Point>,
    /// The search tree (from the start).
    pub tree: Tree,
    /// The tree grown from the goal, for bidirectional planners.
    pub goal_tree: Option<Tree>,
    /// Iterations used (samples drawn).
    pub iterations: u64,
    /// Rounds of search (1 for plain RRT).
    pub rounds: u32,
    /// The search area's half-width d_free in each round (empty for plain RRT), metres.
    pub round_widths: Vec<Real>,
    /// The search area polygon of each round (empty for plain RRT).
    pub areas: Vec<Vec<Point>>,
    /// Whether the path is M-RRT's guide's (a chain through a raster of the free space) rather
    /// than a tree's.
    pub guided: bool,
}

impl SearchOutcome {
    /// No path, a tree of the start alone and no statistics yet: status `status`.
    pub(crate) fn empty(status: Status, start: Point) -> Self {
        Self {
            status,
            path: Vec::new(),
            tree: Tree::new(start),
            goal_tree: None,
            iterations: 0,
            rounds: 0,
            round_widths: Vec::new(),
            areas: Vec::new(),
            guided: false,
        }
    }

    /// The outcome of growth that ended with `end` after `iterations` iterations, with the
    /// start tree and the goal tree if any: exact with the path found, else timeout; one round.
    pub(crate) fn grown(
        end: Grown,
        (tree, goal_tree): (Tree, Option<Tree>),
        iterations: u64,
    ) -> Self {
        let (status, path) = match end {
            Grown::Met(path) => (Status::Exact, path),
            Grown::RoundOver | Grown::BudgetSpent => (Status::Timeout, Vec::new()),
        };
        Self {
            status,
            path,
            tree,
            goal_tree,
            iterations,
            rounds: 1,
            round_widths: Vec::new(),
            areas: Vec::new(),
            guided: false,
        }
    }
}

/// What every planner answers before it searches: a start or goal that is not free, or a
/// start that already is the goal (`None`: search).
pub(crate) fn settled<C: crate::world::CollisionChecker + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
) -> Option<SearchOutcome> {
    if let Some(bad) = check_ends(checker, start, goal) {
        return Some(SearchOutcome::empty(bad, start));
    }
    (start == goal).then(|| SearchOutcome {
        path: vec![start, goal],
        ..SearchOutcome::empty(Status::Exact, start)
    })
}

/// The check of the two ends.
fn check_ends<C: crate::world::CollisionChecker + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
) -> Option<Status> {
    if !checker.point_free(start) {
        Some(Status::InvalidStart)
    } else if !checker.point_free(goal) {
        Some(Status::InvalidGoal)
    } else {
        None
    }
}

/// A world for tests whose point (50, 50) no path reaches: a closed ring of 36 disks of
/// radius 2 round it, 10 m out, in [0, 100]².
#[cfg(test)]
pub(crate) fn closed_ring() -> crate::world::DiskWorld {
    use crate::geometry::{Aabb, Disk};
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
    let disks = (0..36)
        .map(|i| {
            let t = i as Real * std::f64::consts::TAU / 36.0;
            Disk::new(
                Point::new(50.0, 50.0) + Point::new(t.cos(), t.sin()) * 10.0,
                2.0,
            )
        })
        .collect();
    crate::world::DiskWorld::new(bounds, disks, 0.0)
}
