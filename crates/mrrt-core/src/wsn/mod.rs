//! Sensor-network missions (`mrrt wsn`): static nodes fail and open coverage holes; the
//! redundant mobile nodes move to restore coverage without colliding with each other.
//!
//! 1. [`coverage`]: the exact area of the workspace covered by the sensing discs.
//! 2. [`targets`]: greedy maximum coverage over candidate positions in free space.
//! 3. [`assign()`]: the Hungarian algorithm on the matrix of planned M-RRT lengths.
//! 4. [`mission`]: every node plans with the other mobile nodes as obstacles (assumption 1),
//!    then prioritised planning with time-indexed reservations lets them move at once.
//!
//! docs/wsn.md describes the method, its guarantees and the report format.

pub mod assign;
pub mod coverage;
pub mod mission;
pub mod raster;
pub mod report;
pub mod schedule;
mod setup;
pub mod targets;

pub use assign::assign;
pub use coverage::{coverage_fraction, covered_area, covered_area_with_cells};
pub use mission::{wsn_mission, WsnError};
pub use raster::Raster;
pub use report::{NodeReport, WsnReport, WSN_FORMAT};
pub use setup::{fill_unused_fields, UNUSED_FIELDS};

use crate::geometry::Real;
use crate::params::{check_range, declare_choice, declare_config, finite_or_none};

declare_choice! {
    /// The order in which mobile nodes reserve space-time (earlier ones never wait for later).
    pub enum Priority {
        /// The longest planned path first (it has the least slack).
        LongestFirst = "longest_first",
        /// The shortest planned path first.
        ShortestFirst = "shortest_first",
        /// By mobile-node index.
        Index = "index",
    }
}

declare_config! {
    /// The parameters of a sensor-network mission (any other name given is passed on to the
    /// M-RRT planner, whose parameters `mrrt params mrrt` lists).
    pub struct WsnConfig {
        /// Spacing of the grid of candidate target positions (hole centres are added).
        candidate_spacing: Real = 1.0, unit "m", range [0.1, 100.0];
        /// Cell side of the coverage raster target selection counts gains on.
        raster_cell: Real = 0.25, unit "m", range [0.01, 10.0];
        /// Weight k of the turning term in the energy e = L + k * (total absolute turning angle).
        turn_weight: Real = 1.0, unit "m/rad", range [0.0, 1000.0];
        /// Speed of every mobile node; 0 takes the scenario's robot.speed (1 m/s when absent).
        speed: Real = 0.0, unit "m/s", range [0.0, 1000.0];
        /// Time between trajectory samples (at most 0.1 s).
        time_step: Real = 0.05, unit "s", range [0.001, 0.1];
        /// Wall-clock limit of the mission: each plan gets at most the time left, and a mission that passes it while planning is refused naming this limit.
        wall_time_s: Real = 300.0, unit "s", range [0.01, 86400.0];
        /// Part of wall_time_s kept for the work after the mission, per number of its trajectories (handing them to Python, checking and writing them take about 0.15 us each): a mission that would end past the limit with it is refused naming wall_time_s.
        wall_time_per_number_us: Real = 0.3, unit "us", range [0.0, 1000.0];
        /// Largest set of trajectories, in numbers held (2 per node per time step, waits aside): a mission above it is refused before its schedule is built (at the largest allowed, a command peaks near 220 MB).
        max_trajectory_numbers: u64 = 3000000, unit "", range [1000, 3.5e6];
        /// Clearance kept between nodes (and from obstacles) beyond what the in-time check needs.
        extra_margin: Real = 0.02, unit "m", range [0.0, 10.0];
        /// Which node reserves its path first: longest_first, shortest_first or index.
        priority: Priority = Priority::LongestFirst, unit "", range [Real::NEG_INFINITY, Real::INFINITY];
        /// Seed of the planner runs (each node-target pair gets its own stream derived from it).
        seed: u64 = 0, unit "", range [0.0, Real::INFINITY];
    }
}
