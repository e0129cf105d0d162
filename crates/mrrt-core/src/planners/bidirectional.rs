//! Two trees, from the start and from the goal, grown toward each other by RRT-Connect's EXTEND
//! and CONNECT (Kuffner & LaValle 2000) in any region: RRT-Connect grows them over the whole
//! workspace, M-RRT inside its corridor.

use super::extend::{Grow, Growth, Step};
use super::tree::Tree;
use crate::geometry::{Point, Real};
use crate::sampling::Rng;
use crate::world::CollisionChecker;

/// A start tree and a goal tree grown toward each other.
#[derive(Clone, Debug)]
pub(crate) struct BiTrees {
    /// The start tree and the goal tree.
    trees: [Tree; 2],
    /// The tree extended toward the next sample.
    a: usize,
    /// The largest distance from q_near to q_new.
    step: Real,
}

impl BiTrees {
    pub(crate) fn new(start: Point, goal: Point, step: Real) -> Self {
        Self {
            trees: [Tree::new(start), Tree::new(goal)],
            a: 0,
            step,
        }
    }
}

impl Grow for BiTrees {
    /// Extend one tree a step toward a sample and connect the other tree to the new node; the
    /// trees take turns.
    fn iterate<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        deadline: std::time::Instant,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Option<Vec<Point>> {
        // sample random state
        let q_rand = sample(rng);
        // EXTEND tree a one step toward it
        let a = self.a;
        let grow_a = Growth {
            step: self.step,
            goal_bias: 0.0,
            goal: q_rand,
            connect: false,
        };
        let mut fixed = |_: &mut Rng| q_rand;
        let q_new = match grow_a.extend(
            checker,
            &mut self.trees[a],
            rng,
            deadline,
            &mut fixed,
            admit,
        ) {
            Step::Rejected => {
                self.a = 1 - a;
                return None;
            }
            Step::Added | Step::Reached(_) => *self.trees[a]
                .points()
                .last()
                .expect("a node was just added"),
        };
        // CONNECT tree b toward q_new: step until blocked or there
        let b = 1 - a;
        let grow_b = Growth {
            step: self.step,
            goal_bias: 1.0,
            goal: q_new,
            connect: true,
        };
        if let Step::Reached(joint) = grow_b.extend(
            checker,
            &mut self.trees[b],
            rng,
            deadline,
            &mut fixed,
            admit,
        ) {
            return Some(self.path_through(a, joint));
        }
        self.a = b;
        None
    }

    fn into_trees(self) -> (Tree, Option<Tree>) {
        let [tree, goal_tree] = self.trees;
        (tree, Some(goal_tree))
    }

    fn is_full(&self) -> bool {
        self.trees.iter().any(Tree::is_full)
    }
}

impl BiTrees {
    /// The path from start to goal through the newest node of tree `a` and node `joint` of the
    /// other tree, which CONNECT placed at the same point.
    fn path_through(&self, a: usize, joint: usize) -> Vec<Point> {
        let ia = self.trees[a].len() - 1;
        let (from_start, from_goal) = if a == 0 { (ia, joint) } else { (joint, ia) };
        let mut path = self.trees[0].path_to(from_start);
        let mut back = self.trees[1].path_to(from_goal);
        back.reverse();
        // The joint is in both halves.
        path.pop();
        path.extend(back);
        path
    }
}
