//! One RRT extension step (§2, and Fig. 8's Extend_Tree), shared by every tree planner; growth
//! by iterations of it within a budget, for one tree here and for two in `bidirectional`.

use super::tree::Tree;
use crate::geometry::{Point, Real};
use crate::sampling::Rng;
use crate::world::CollisionChecker;
use std::time::Instant;

/// What one extension did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Step {
    /// No node was added (the new node collided or left the area).
    Rejected,
    /// A node was added.
    Added,
    /// A node was added and joined to the goal; the goal's node index.
    Reached(usize),
}

/// How the tree grows: step length, goal bias, and whether a goal sample is followed greedily.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Growth {
    pub step: Real,
    pub goal_bias: Real,
    pub goal: Point,
    /// On a goal sample, keep stepping toward the goal until blocked (RRT-Connect's CONNECT).
    pub connect: bool,
}

impl Growth {
    /// One iteration: sample (with goal biasing), find the nearest node, steer by at most one
    /// step, and add the new node if its edge is free and `admit` accepts it; then try to join
    /// the goal when it is within one step.
    pub(crate) fn extend<C: CollisionChecker + ?Sized>(
        &self,
        checker: &C,
        tree: &mut Tree,
        rng: &mut Rng,
        deadline: Instant,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: impl Fn(Point) -> bool,
    ) -> Step {
        // sample random state (with goal biasing)
        let to_goal = rng.unit() < self.goal_bias;
        let q_rand = if to_goal { self.goal } else { sample(rng) };
        // nearest neighbour in the tree
        let near = tree.nearest(q_rand);
        let first = self.step_toward(checker, tree, near, q_rand, &admit);
        if !(to_goal && self.connect) {
            return first;
        }
        // CONNECT: march on toward the goal while each step is free, and while the budget's
        // clock allows (read every 64 steps: a tiny step makes the march long).
        let mut last = first;
        let mut steps: u64 = 0;
        while let Step::Added = last {
            steps += 1;
            if tree.is_full()
                || (steps % 64 == 0 && (crate::cancel::requested() || Instant::now() >= deadline))
            {
                break;
            }
            last = self.step_toward(checker, tree, tree.len() - 1, q_rand, &admit);
        }
        match (first, last) {
            (Step::Rejected, _) => Step::Rejected,
            (_, Step::Reached(g)) => Step::Reached(g),
            _ => Step::Added,
        }
    }

    /// Steer from node `near` by at most one step toward `q_rand`; add the node if admitted.
    fn step_toward<C: CollisionChecker + ?Sized>(
        &self,
        checker: &C,
        tree: &mut Tree,
        near: usize,
        q_rand: Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Step {
        let q_near = tree.points()[near];
        // New_Configuration: at most d_step from q_near toward q_rand
        let d = q_near.dist(q_rand);
        if d == 0.0 {
            return Step::Rejected;
        }
        let q_new = if d <= self.step {
            q_rand
        } else {
            q_near + (q_rand - q_near) * (self.step / d)
        };
        // Collision(q_new, tree) and Collision_Border(q_new, d_free)
        if !admit(q_new) || !checker.segment_free(q_near, q_new) {
            return Step::Rejected;
        }
        let new = tree.add(q_new, near);
        // |q_new − q_end| < d_step and the last segment free: done
        if q_new == self.goal {
            return Step::Reached(new);
        }
        if q_new.dist(self.goal) < self.step && checker.segment_free(q_new, self.goal) {
            return Step::Reached(tree.add(self.goal, new));
        }
        Step::Added
    }
}

/// How a bout of growth ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Grown {
    /// The goal was reached: the path from start to goal.
    Met(Vec<Point>),
    /// The bout's iterations are used up.
    RoundOver,
    /// The whole budget is spent.
    BudgetSpent,
}

/// Trees that grow one iteration (one sample) at a time: one tree ([`OneTree`]) or two
/// ([`BiTrees`](super::bidirectional::BiTrees)).
pub(crate) trait Grow {
    /// One iteration toward a sample of `sample`, keeping only the nodes that `admit` accepts;
    /// the path from start to goal once the goal is reached.
    fn iterate<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        deadline: Instant,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Option<Vec<Point>>;

    /// The start tree, and the goal tree if there is one.
    fn into_trees(self) -> (Tree, Option<Tree>);

    /// Whether a tree is full ([`Tree::is_full`]): the search can grow no further.
    fn is_full(&self) -> bool;

    /// At most `iterations` iterations, within `budget`.
    fn grow<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        budget: &mut Budget,
        iterations: u64,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Grown {
        for _ in 0..iterations {
            if self.is_full() || !budget.tick() {
                return Grown::BudgetSpent;
            }
            if let Some(path) = self.iterate(checker, rng, budget.deadline, sample, admit) {
                return Grown::Met(path);
            }
        }
        Grown::RoundOver
    }

    /// Iterations over the whole workspace (samples uniform in the bounds) until the goal is
    /// reached or `budget` is spent.
    fn grow_in_bounds<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        budget: &mut Budget,
    ) -> Grown {
        let bounds = checker.bounds();
        let mut sample = |r: &mut Rng| r.point_in(bounds);
        let admit = |p: Point| bounds.contains(p);
        self.grow(checker, rng, budget, u64::MAX, &mut sample, &admit)
    }
}

/// One tree from the start, extended toward samples until it reaches the goal (§2; Fig. 8).
#[derive(Clone, Debug)]
pub(crate) struct OneTree {
    tree: Tree,
    growth: Growth,
}

impl OneTree {
    pub(crate) fn new(start: Point, growth: Growth) -> Self {
        Self {
            tree: Tree::new(start),
            growth,
        }
    }
}

impl Grow for OneTree {
    /// Extend_Tree: one extension toward a sample (or the goal).
    fn iterate<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        deadline: Instant,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Option<Vec<Point>> {
        match self
            .growth
            .extend(checker, &mut self.tree, rng, deadline, sample, admit)
        {
            Step::Reached(g) => Some(self.tree.path_to(g)),
            Step::Rejected | Step::Added => None,
        }
    }

    fn into_trees(self) -> (Tree, Option<Tree>) {
        (self.tree, None)
    }

    fn is_full(&self) -> bool {
        self.tree.is_full()
    }
}

/// An iteration and wall-clock budget.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget {
    pub max_iterations: u64,
    pub deadline: Instant,
    pub used: u64,
    spent: bool,
}

impl Budget {
    pub(crate) fn new(max_iterations: u64, time_limit: Real) -> Self {
        let limit = std::time::Duration::from_secs_f64(time_limit.clamp(0.0, 1e9));
        let deadline = Instant::now()
            .checked_add(limit)
            .unwrap_or_else(|| Instant::now() + std::time::Duration::from_secs(1 << 30));
        Self {
            max_iterations,
            deadline,
            used: 0,
            spent: false,
        }
    }
    /// Count one iteration; false when the budget is spent. The clock is read every 64.
    pub(crate) fn tick(&mut self) -> bool {
        if self.spent || crate::cancel::requested() {
            self.spent = true;
            return false;
        }
        if self.used >= self.max_iterations
            || (self.used % 64 == 63 && Instant::now() >= self.deadline)
        {
            self.spent = true;
            return false;
        }
        self.used += 1;
        true
    }
}
