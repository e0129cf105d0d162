//! What the closed loop plans with: the node's speed, U_max and R_min, and the planner's
//! configurations for the first plan and for every replan.

use super::config::SimConfig;
use crate::geometry::Real;
use crate::pipeline::PlannerConfig;
use crate::postprocess::{PostConfig, SmoothMode};
use crate::world::Scenario;

/// How the closed loop plans: the first plan's search and post-processing, and every
/// replan's.
#[derive(Clone, Debug, PartialEq)]
pub struct SimPlanning {
    /// The first plan's search.
    pub first: PlannerConfig,
    /// The first plan's post-processing (its `min_turn_radius` decides R_plan).
    pub first_post: PostConfig,
    /// Every replan's search.
    pub replan: PlannerConfig,
    /// Every replan's post-processing.
    pub replan_post: PostConfig,
}

impl SimPlanning {
    /// The closed loop's planning for a planner configured as `cfg` and `post` (as its preset
    /// leaves it; a caller's own parameters go on top): plain RRT prunes, smooths optimally and
    /// repairs; plans are smoothed with R_min · `turn_headroom`; replans search with
    /// `replan_max_iterations` as their budget (a failing search would otherwise run to the
    /// planner's own, seconds) and without tightening unless `replan_tighten`.
    pub fn new(
        cfg: PlannerConfig,
        mut post: PostConfig,
        scenario: &Scenario,
        sim: &SimConfig,
    ) -> Self {
        if matches!(cfg, PlannerConfig::Rrt(_)) {
            post.prune = true;
            post.smoothing = SmoothMode::Optimal;
            post.repair = true;
        }
        post.min_turn_radius = Drive::of(scenario, sim).r_min * sim.turn_headroom;
        let mut replan = cfg.clone();
        let budget = sim.replan_max_iterations;
        match &mut replan {
            PlannerConfig::Rrt(c) => c.max_iterations = budget,
            PlannerConfig::Mrrt(c) => c.max_iterations = budget,
            PlannerConfig::RrtConnect(c) => c.max_iterations = budget,
            PlannerConfig::RrtStar(c) => c.max_iterations = budget,
            // Refused by `simulate`.
            PlannerConfig::Visibility(_) => {}
        }
        let replan_post = PostConfig {
            tighten: post.tighten && sim.replan_tighten,
            ..post.clone()
        };
        SimPlanning {
            first: cfg,
            first_post: post,
            replan,
            replan_post,
        }
    }
}

/// The node's speed, U_max and R_min (Eq. 10).
#[derive(Clone, Copy, Debug)]
pub(super) struct Drive {
    pub(super) speed: Real,
    pub(super) u_max: Real,
    pub(super) r_min: Real,
}

impl Drive {
    pub(super) fn of(scenario: &Scenario, sim: &SimConfig) -> Self {
        let robot = scenario.robot.as_ref();
        let speed = if sim.speed > 0.0 {
            sim.speed
        } else {
            robot.and_then(|r| r.speed).unwrap_or(1.0)
        };
        let u_max = robot
            .and_then(|r| r.max_angular_speed)
            .unwrap_or(speed / scenario.min_turn_radius());
        Drive {
            speed,
            u_max,
            r_min: speed / u_max,
        }
    }
}
