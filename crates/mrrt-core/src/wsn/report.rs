//! The `mrrt-wsn/1` report: everything a mission decided, with the scenario itself, so that
//! coverage and the joint execution can be re-checked from the file alone.

use crate::geometry::{Point, Real};
use crate::path::Piece;
use crate::world::Scenario;
use serde::Serialize;
use serde_json::Value;

/// The format string of a mission report.
pub const WSN_FORMAT: &str = "mrrt-wsn/1";

/// What one mobile node did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeReport {
    /// Index in `mobile_nodes.positions`.
    pub index: usize,
    /// `moved` (reached its target), `idle` (no target for it, or no feasible pair) or
    /// `unscheduled` (no wait schedule kept it clear; it stayed).
    pub status: &'static str,
    /// Start, metres.
    pub start: Point,
    /// Index of its target in `targets` (null when it stayed).
    pub target: Option<usize>,
    /// The planned path (`mrrt-result/1` pieces; empty when it stayed).
    pub pieces: Vec<Piece>,
    /// Exact length of `pieces`, metres.
    pub length: Real,
    /// Whether every smoothed corner of the path meets the turning radius R_min.
    pub curvature_ok: bool,
    /// Total absolute turning angle along the path, corners between pieces included, radians.
    pub turning: Real,
    /// Energy e = length + turn_weight * turning, metres.
    pub energy: Real,
    /// Arrival time, seconds from the common start (waiting included).
    pub time: Real,
    /// Seconds spent waiting.
    pub wait: Real,
    /// Seed its plan was drawn with.
    pub plan_seed: u64,
    /// Place in the reservation order (0 first; null when it stayed).
    pub priority: Option<usize>,
}

/// Seconds per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct WsnTiming {
    /// Coverage and target selection.
    pub targets: Real,
    /// The planner runs of the cost matrix.
    pub plans: Real,
    /// Assignment and reservations.
    pub schedule: Real,
    /// All of it.
    pub total: Real,
}

/// The report of a sensor-network mission.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WsnReport {
    /// Always `"mrrt-wsn/1"`.
    pub format: &'static str,
    /// The mission's parameters, resolved (the planner's included).
    pub params: Value,
    /// Failed static nodes (indices into `static_nodes.positions`).
    pub failed: Vec<usize>,
    /// Sensing radius of the static nodes, metres.
    pub static_sensing_radius: Real,
    /// Sensing radius of the mobile nodes, metres.
    pub mobile_sensing_radius: Real,
    /// Fraction of the workspace covered by every static node.
    pub coverage_before: Real,
    /// Fraction covered by the working static nodes.
    pub coverage_after_failure: Real,
    /// Fraction covered by the working static nodes and the mobile nodes parked at targets.
    pub coverage_after_repair: Real,
    /// The same three, as fractions of the free area (the workspace minus the obstacles):
    /// `[before, after_failure, after_repair]`.
    pub free_coverage: [Real; 3],
    /// The target positions, in the order chosen.
    pub targets: Vec<Point>,
    /// Area each target added when chosen, on the raster, square metres.
    pub target_gains: Vec<Real>,
    /// Number of candidate positions considered.
    pub candidates: usize,
    /// Planned length of every mobile node (rows) to every target (columns); null: no path.
    pub cost_matrix: Vec<Vec<Option<Real>>>,
    /// For each mobile node, its target index (null: it stays).
    pub assignment: Vec<Option<usize>>,
    /// Mobile nodes in reservation order.
    pub priority_order: Vec<usize>,
    /// Radius of a mobile node, metres.
    pub node_radius: Real,
    /// Speed of every mobile node, m/s.
    pub speed: Real,
    /// Time between trajectory samples, seconds.
    pub time_step: Real,
    /// Distance kept between nodes beyond the sum of their radii, metres.
    pub gap: Real,
    /// Per mobile node.
    pub nodes: Vec<NodeReport>,
    /// Per mobile node, `[t, x, y]` every `time_step` from 0 to its arrival (waits included);
    /// a node that stays has the single sample `[0, x, y]`.
    pub trajectories: Vec<Vec<[Real; 3]>>,
    /// Sum of the moved nodes' path lengths, metres.
    pub total_length: Real,
    /// Sum of the moved nodes' energies, metres.
    pub total_energy: Real,
    /// The last arrival, seconds.
    pub makespan: Real,
    /// Seconds per phase.
    pub timing: WsnTiming,
    /// The scenario the mission ran on.
    pub scenario: Scenario,
}

impl WsnReport {
    /// The report as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a report always serialises")
    }
}
