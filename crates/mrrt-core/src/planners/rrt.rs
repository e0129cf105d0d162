//! The RRT baseline of the paper's §2: the whole workspace sampled, fixed step, goal bias.

use super::extend::{Budget, Grow, Growth, OneTree};
use super::{settled, SearchOutcome};
use crate::geometry::{Point, Real};
use crate::params::{check_range, declare_config, finite_or_none};
use crate::sampling::Rng;
use crate::world::CollisionChecker;

declare_config! {
    /// Configuration of [`Rrt`].
    pub struct RrtConfig {
        /// Step d_step: the largest distance from q_near to q_new.
        step: Real = 3.0, unit "m", range [1e-6, 1e9];
        /// Probability of sampling the goal instead of a random point.
        goal_bias: Real = 0.05, unit "", range [0.0, 1.0];
        /// On a goal sample, keep stepping toward the goal while each step is free (RRT-Connect's greedy CONNECT); false is the §2 single step.
        connect: bool = false, unit "", range [0, 1];
        /// Iterations (samples) before giving up with status timeout.
        max_iterations: u64 = 200_000, unit "", range [1, 1e12];
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
    }
}

/// RRT (LaValle 1998) as the paper's §2 describes it.
#[derive(Clone, Debug, Default)]
pub struct Rrt {
    /// Its configuration.
    pub config: RrtConfig,
}

impl Rrt {
    /// A planner with configuration `config`.
    pub fn new(config: RrtConfig) -> Self {
        Self { config }
    }

    /// Search from `start` to `goal`.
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
        let mut one = OneTree::new(
            start,
            Growth {
                step: c.step,
                goal_bias: c.goal_bias,
                goal,
                connect: c.connect,
            },
        );
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        let end = one.grow_in_bounds(checker, rng, &mut budget);
        SearchOutcome::grown(end, one.into_trees(), budget.used)
    }
}
