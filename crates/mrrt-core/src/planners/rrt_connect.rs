//! RRT-Connect (Kuffner & LaValle 2000): two trees, from the start and from the goal, each
//! extended toward random samples and greedily connected to the other.

use super::bidirectional::BiTrees;
use super::extend::{Budget, Grow};
use super::{settled, SearchOutcome};
use crate::geometry::{Point, Real};
use crate::params::{check_range, declare_choice, declare_config, finite_or_none};
use crate::sampling::Rng;
use crate::world::CollisionChecker;

declare_choice! {
    /// How RRT-Connect's trees grow.
    pub enum Steering {
        /// Straight segments between points, then the post-processing of every planner.
        Straight = "straight",
        /// Dubins curves between poses (forward only, arcs of radius R_min): the car-like
        /// baseline, its path final after shortcutting, like OMPL's RRTConnect in a
        /// `DubinsStateSpace` with `simplifyMax`.
        Dubins = "dubins",
    }
}

declare_config! {
    /// Configuration of [`RrtConnect`].
    pub struct RrtConnectConfig {
        /// Step: the largest distance from q_near to q_new.
        step: Real = 3.0, unit "m", range [1e-6, 1e9];
        /// Iterations (samples) before giving up with status timeout.
        max_iterations: u64 = 200_000, unit "", range [1, 1e12];
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
        /// Straight segments (then post-processing), or Dubins curves between poses (a start or goal without a yaw faces the other end).
        steering: Steering = Steering::Straight, unit "", range [f64::NEG_INFINITY, f64::INFINITY];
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
        let mut bi = BiTrees::new(start, goal, c.step);
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        let end = bi.grow_in_bounds(checker, rng, &mut budget);
        SearchOutcome::grown(end, bi.into_trees(), budget.used)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::planners::Status;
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
