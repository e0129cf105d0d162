//! Moving obstacles and closed-loop execution.
//!
//! - [`motion`]: where a moving obstacle is at time t, in closed form (constant velocity
//!   reflecting at the walls: a triangle wave per axis; or a closed waypoint loop).
//! - [`timed`]: the node's disk at time t against each obstacle's disk at the same t, along a
//!   path driven in time, with a margin growing with prediction time; conservative
//!   advancement, so no conflict is missed.
//! - [`tracker`]: the unicycle of Eq. 9 driving a smoothed path with `|u| <= U_max`.
//! - [`replan`] and [`simulate`]: each control step the rest of the plan is checked over the
//!   horizon; a predicted conflict triggers a replan from the current pose (a lead-in along the
//!   heading, the junction smoothed within R_min and verified), with the conflicting
//!   obstacle's predicted positions as inflated static disks; without a safe plan the node
//!   stops and retries.

mod config;
mod lead;
mod log;
pub mod motion;
pub mod path_table;
mod planning;
pub mod replan;
mod run;
mod sim;
pub mod timed;
pub mod tracker;

pub use config::SimConfig;
pub use log::{Contact, PlanRecord, ReplanRecord, SimError, SimLog, SimOutcome, SIM_FORMAT};
pub use motion::MovingObstacle;
pub use path_table::PathTable;
pub use planning::SimPlanning;
pub use sim::{sim_param_specs, simulate, TRACK_TOLERANCE};
pub use tracker::{Pose, Sample, Tracker};
