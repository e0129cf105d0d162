//! The `mrrt-sim/1` log of a closed-loop run, and the errors that keep one from starting.

use super::tracker::Sample;
use crate::geometry::{Point, Real};
use crate::params::ParameterError;
use crate::path::Piece;
use crate::world::ScenarioError;
use serde::Serialize;
use serde_json::Value;

/// The `format` string of a simulation log.
pub const SIM_FORMAT: &str = "mrrt-sim/1";

/// A simulation that could not start: a bad scenario or a bad parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A planner or simulation parameter is invalid.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
}

/// One replan: when, how long it took (wall clock), why, and what came of it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplanRecord {
    /// Simulated time, seconds.
    pub t: Real,
    /// Wall-clock time the replan took, seconds.
    pub latency_s: Real,
    /// Why it was needed.
    pub reason: String,
    /// `detour` (a local detour rejoining the plan), `full` (to the goal) or `none` (no safe
    /// plan: the node stops or stays stopped).
    pub result: &'static str,
    /// Planner calls made.
    pub planner_calls: u32,
    /// Seconds of `latency_s` spent inside the planner (search and post-processing).
    pub planner_s: Real,
    /// Rounds of conflict-driven predicted disks.
    pub rounds: u32,
}

/// A plan in force from `t`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanRecord {
    /// From when, seconds.
    pub t: Real,
    /// Its pieces (the `mrrt-result/1` piece format).
    pub pieces: Vec<Piece>,
}

/// The node's disk touched an obstacle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Contact {
    /// When (first sample of the contact), seconds.
    pub t: Real,
    /// `moving` (then `obstacle` indexes `moving_obstacles`) or `static` (any static obstacle,
    /// node or wall; `obstacle` is null).
    pub kind: &'static str,
    /// Index in `moving_obstacles`.
    pub obstacle: Option<usize>,
    /// The node was stopped: the obstacle rammed it (not counted as a collision).
    pub unavoidable: bool,
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SimOutcome {
    /// Within `goal_tolerance` of the goal.
    Reached,
    /// The moving node touched an obstacle.
    Collision,
    /// `t_max` passed.
    Timeout,
    /// No safe plan for `stuck_s` in a row (or none at all at the start).
    Stuck,
    /// The wall-clock limit `wall_time_s` passed (the log holds the run so far).
    WallTime,
}

/// The `mrrt-sim/1` log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimLog {
    /// Always `"mrrt-sim/1"`.
    pub format: &'static str,
    /// One per control step: the state at `t` and the angular speed applied from `t`.
    pub samples: Vec<Sample>,
    /// Per sample, the centre of each moving obstacle (scenario order).
    pub obstacle_positions: Vec<Vec<Point>>,
    /// Every replan.
    pub replans: Vec<ReplanRecord>,
    /// How it ended.
    pub outcome: SimOutcome,
    /// Smallest clearance at any sample between the node's disk and any obstacle (static or
    /// moving) or wall, metres (negative: overlap).
    pub min_clearance: Real,
    /// The plans in force, the first from t = 0.
    pub plans: Vec<PlanRecord>,
    /// Contacts.
    pub contacts: Vec<Contact>,
    /// Intervals `[t0, t1]` during which the node stood still.
    pub stops: Vec<[Real; 2]>,
    /// The simulation parameters in force.
    pub config: Value,
    /// The planner's resolved parameters.
    pub planner_params: Value,
    /// Planner name.
    pub planner: String,
    /// Seed.
    pub seed: u64,
    /// Length driven, metres.
    pub driven_length: Real,
    /// Time of arrival, seconds (null unless reached).
    pub time_to_goal: Option<Real>,
    /// Forward speed v, m/s.
    pub speed: Real,
    /// U_max, rad/s.
    pub max_angular_speed: Real,
    /// R_min = v / U_max, metres.
    pub min_turn_radius: Real,
    /// Turning radius the plans were smoothed with, metres.
    pub plan_turn_radius: Real,
    /// Node radius, metres.
    pub robot_radius: Real,
    /// Control period, seconds.
    pub dt: Real,
    /// Wall-clock seconds of the first plan.
    pub initial_plan_latency_s: Real,
    /// Largest |cross-track error| at a control step while driving, metres.
    pub max_cross_track: Real,
}

impl SimLog {
    /// The log as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a log always serialises")
    }
}
