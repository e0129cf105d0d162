//! The simulation's parameters, declared once (CLI `--set`, Python kwargs and docs read this).

use crate::params::{check_range, declare_config, finite_or_none};

declare_config! {
    /// The closed-loop simulation: control, prediction, replanning and stopping.
    pub struct SimConfig {
        /// Control rate: the tracker, the prediction and the replanning decision run once per period.
        control_hz: crate::geometry::Real = 10.0, unit "Hz", range [1.0, 1000.0];
        /// Prediction horizon: the rest of the plan is checked against the moving obstacles this far ahead (obstacles that do not move are checked along the whole rest of the plan).
        horizon_s: crate::geometry::Real = 3.0, unit "s", range [0.1, 120.0];
        /// Margin kept around a moving obstacle at prediction time 0 (covers the tracking error and the motion between control steps; raised, when smaller, to (v + fastest obstacle speed) / control_hz / 2 + 0.05 m).
        margin0: crate::geometry::Real = 0.3, unit "m", range [0.0, 10.0];
        /// Growth of the margin with prediction time: margin0 + margin_growth * (t - now).
        margin_growth: crate::geometry::Real = 0.1, unit "m/s", range [0.0, 10.0];
        /// Forward speed v; 0 takes the scenario's robot.speed (1 m/s when it gives none).
        speed: crate::geometry::Real = 0.0, unit "m/s", range [0.0, 100.0];
        /// Simulated time after which the run ends as timeout.
        t_max: crate::geometry::Real = 600.0, unit "s", range [0.1, 1e6];
        /// The goal counts as reached within this distance.
        goal_tolerance: crate::geometry::Real = 0.3, unit "m", range [0.001, 100.0];
        /// While stopped (no safe plan), try to replan again every retry_s.
        retry_s: crate::geometry::Real = 0.5, unit "s", range [0.0, 60.0];
        /// Wall-clock limit of the whole run: past it the run ends as wall_time, its log kept so far.
        wall_time_s: crate::geometry::Real = 300.0, unit "s", range [0.01, 86400.0];
        /// Part of wall_time_s kept back for the work after the run, per number logged (the independent check and writing the log take about 0.4 us each): the run ends as wall_time once its time plus this times the numbers logged so far reaches wall_time_s.
        wall_time_per_number_us: crate::geometry::Real = 0.5, unit "us", range [0.0, 1000.0];
        /// Largest log, in numbers held: a run of t_max * control_hz samples of 5 numbers and 2 per moving obstacle above it is refused before it starts (8 bytes a number, held a few times over while the log is handed to Python, checked and written).
        max_log_numbers: u64 = 3000000, unit "", range [1000, 1e7];
        /// Stopped this long in a row without a safe plan ends the run as stuck.
        stuck_s: crate::geometry::Real = 60.0, unit "s", range [0.0, 1e6];
        /// Natural frequency of the tracker's error dynamics (heading gain 2w, cross-track gain w^2/v).
        track_gain: crate::geometry::Real = 1.5, unit "rad/s", range [0.01, 100.0];
        /// Extra clearance from static obstacles and walls when planning, beyond the robot radius, so that the tracking error cannot touch them (reduced near a start or goal that has less).
        track_margin: crate::geometry::Real = 0.2, unit "m", range [0.0, 10.0];
        /// Plans are smoothed with turning radius R_min * turn_headroom, leaving U_max (1 - 1/turn_headroom) for feedback.
        turn_headroom: crate::geometry::Real = 1.25, unit "", range [1.0, 10.0];
        /// Plan, check in time, add the conflicting obstacle's predicted disks: at most this many rounds per replan.
        conflict_rounds: u64 = 5, unit "", range [1, 50];
        /// Search budget of a replan's planner call (its max_iterations, unless that is given): a search that cannot succeed (the goal cut off by predicted obstacles) would otherwise run to the planner's own budget, seconds.
        replan_max_iterations: u64 = 5000, unit "", range [1, 1e12];
        /// At most this many planner calls per replan (lead-ins times rounds), bounding its latency; past it the replan reports no plan (the node stops and retries).
        max_planner_calls: u64 = 10, unit "", range [1, 1000];
        /// Predicted positions of a conflicting obstacle are added from t_c - predict_window_s to t_c + predict_window_s ...
        predict_window_s: crate::geometry::Real = 1.5, unit "s", range [0.0, 60.0];
        /// ... every predict_step_s (each disk grown by speed * predict_step_s / 2 to cover the motion between them; at most 200 disks a conflict, the step lengthened to match).
        predict_step_s: crate::geometry::Real = 0.25, unit "s", range [0.01, 10.0];
        /// Before a full replan, try a local detour: replan only to a vertex of the current plan past the conflict and keep the rest.
        detour: bool = true, unit "", range [0, 1];
        /// Tighten replans too (the planner's tightening step has rare slow cases, ~20 ms on the 100-obstacle map); the first plan follows the planner's own setting, and an explicit tighten parameter applies to both.
        replan_tighten: bool = false, unit "", range [0, 1];
        /// Sampling of the plan for tracking and timing: at most this far apart along curves.
        table_spacing: crate::geometry::Real = 0.05, unit "m", range [0.001, 10.0];
    }
}
