//! RRT-Connect (Kuffner & LaValle 2000): two trees, from the start and from the goal, each
//! extended toward random samples and greedily connected to the other.

use super::extend::{Budget, Growth, Step};
use super::tree::Tree;
use super::{settled, SearchOutcome, Status};
use crate::geometry::{Point, Real};
use crate::params::{check_range, declare_config, finite_or_none};
use crate::sampling::Rng;
use crate::world::CollisionChecker;

declare_config! {
    /// Configuration of [`RrtConnect`].
    pub struct RrtConnectConfig {
        /// Step: the largest distance from q_near to q_new.
        step: Real = 3.0, unit "m", range [1e-6, 1e9];
        /// Iterations (samples) before giving up with status timeout.
        max_iterations: u64 = 200_000, unit "", range [1, 1e12];
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
    }
}

/// Bidirectional RRT with greedy connection.
#[derive(Clone, Debug, Default)]
pub struct RrtConnect {
    /// Its configuration.
    pub config: RrtConnectConfig,
}

impl RrtConnect {
    /// A planner with configuration `config`.
    pub fn new(config: RrtConnectConfig) -> Self {
        Self { config }
    }

    /// Search from `start` to `goal`. The returned `tree` is the start tree; the goal tree is
    /// in `goal_tree`.
    pub fn solve<C: CollisionChecker + ?Sized>(
        &self,
        checker: &C,
        start: Point,
        goal: Point,
        rng: &mut Rng,
    ) -> SearchOutcome {
        if let Some(done) = settled(checker, start, goal) {
            return done;
        }
        let c = &self.config;
        let bounds = checker.bounds();
        let mut out = SearchOutcome::invalid(Status::Timeout, start);
        let mut bi = BiTrees::new(start, goal);
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        let mut sample = |r: &mut Rng| {
            Point::new(
                r.range(bounds.min.x, bounds.max.x),
                r.range(bounds.min.y, bounds.max.y),
            )
        };
        if let Grown::Met(path) = bi.grow(
            checker,
            rng,
            c.step,
            &mut budget,
            u64::MAX,
            &mut sample,
            &|p| bounds.contains(p),
        ) {
            out.status = Status::Exact;
            out.path = path;
        }
        out.iterations = budget.used;
        out.rounds = 1;
        let [ts, tg] = bi.trees;
        out.tree = ts;
        out.goal_tree = Some(tg);
        out
    }
}

/// How a bout of bidirectional growth ended.
pub(crate) enum Grown {
    /// The trees met: the path from start to goal.
    Met(Vec<Point>),
    /// The bout's iterations are used up.
    RoundOver,
    /// The whole budget is spent.
    BudgetSpent,
}

/// A start tree and a goal tree grown toward each other (RRT-Connect's EXTEND and CONNECT),
/// usable in any region: M-RRT grows them inside its corridor.
pub(crate) struct BiTrees {
    pub trees: [Tree; 2],
    /// The tree extended toward the next sample.
    a: usize,
}

impl BiTrees {
    pub(crate) fn new(start: Point, goal: Point) -> Self {
        Self {
            trees: [Tree::new(start), Tree::new(goal)],
            a: 0,
        }
    }

    /// Grow for at most `iterations` iterations (and within `budget`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn grow<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        step: Real,
        budget: &mut Budget,
        iterations: u64,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Grown {
        for _ in 0..iterations {
            if !budget.tick() {
                return Grown::BudgetSpent;
            }
            // sample random state
            let q_rand = sample(rng);
            // EXTEND tree a one step toward it
            let a = self.a;
            let grow_a = Growth {
                step,
                goal_bias: 0.0,
                goal: q_rand,
                connect: false,
            };
            let mut fixed = |_: &mut Rng| q_rand;
            let q_new = match grow_a.extend(checker, &mut self.trees[a], rng, &mut fixed, admit) {
                Step::Rejected => {
                    self.a = 1 - a;
                    continue;
                }
                Step::Added | Step::Reached(_) => *self.trees[a]
                    .points()
                    .last()
                    .expect("a node was just added"),
            };
            // CONNECT tree b toward q_new: step until blocked or there
            let b = 1 - a;
            let grow_b = Growth {
                step,
                goal_bias: 1.0,
                goal: q_new,
                connect: true,
            };
            if let Step::Reached(joint) =
                grow_b.extend(checker, &mut self.trees[b], rng, &mut fixed, admit)
            {
                let ia = self.trees[a].len() - 1;
                let (from_start, from_goal) = if a == 0 { (ia, joint) } else { (joint, ia) };
                let mut path = self.trees[0].path_to(from_start);
                let mut back = self.trees[1].path_to(from_goal);
                back.reverse();
                // The joint is in both halves.
                path.pop();
                path.extend(back);
                return Grown::Met(path);
            }
            self.a = b;
        }
        Grown::RoundOver
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::world::DiskWorld;

    #[test]
    fn joins_the_two_trees_into_one_free_path() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let disks = (0..30)
            .map(|i| Disk::new(Point::new(50.0, 3.0 * i as Real), 2.0))
            .collect();
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(10.0, 50.0), Point::new(90.0, 50.0));
        for seed in 0..20 {
            let out = RrtConnect::default().solve(&w, s, g, &mut Rng::new(seed));
            assert_eq!(out.status, Status::Exact);
            assert_eq!((out.path[0], *out.path.last().unwrap()), (s, g));
            for seg in out.path.windows(2) {
                assert!(w.segment_free(seg[0], seg[1]), "{seg:?}");
                assert!(seg[0] != seg[1]);
            }
        }
    }
}
