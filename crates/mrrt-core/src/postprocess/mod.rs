//! Post-processing of a polyline path, usable on any path (like OMPL's `PathSimplifier`):
//! greedy node deletion (§3.4), tightening toward the taut path, and quadratic-Bézier corner
//! smoothing with a turning-radius guarantee (§3.5). Each step takes a path and returns a new
//! one; none lengthens a path, and none leaves free space. What tightening and smoothing ask
//! of a world about corners is [`CornerQueries`].

mod corner;
mod escape;
mod prune;
mod repair;
mod smooth;
mod tighten;

pub use corner::{CornerAnswer, CornerLayer, CornerQueries, CornerQuery, CornerScope, Scoped};
pub use escape::escape;
pub use prune::prune;
pub use repair::{smooth_with_repair, RepairReport};
pub use smooth::{smooth, CornerReport, SmoothOptions, Smoothed};
pub use tighten::tighten;

use crate::params::{check_range, finite_or_none};
use crate::params::{declare_choice, declare_config};

declare_choice! {
    /// How corners are smoothed.
    pub enum SmoothMode {
        /// No smoothing: the path stays a polyline (corners have infinite curvature).
        None = "none",
        /// The paper's §3.5 minimum-angle-priority rule: sharpest corner first, each cut as
        /// long as the legs and obstacles allow, adjacent junction points meeting.
        Paper = "paper",
        /// The exact minimum-length choice of every corner cut (a linear program on a chain).
        Optimal = "optimal",
    }
}

declare_config! {
    /// Post-processing applied to a planner's raw tree path.
    pub struct PostConfig {
        /// Greedy node deletion (§3.4): anchor-based line-of-sight pruning, repeated until the number of nodes stops changing.
        prune: bool = true, unit "", range [0, 1];
        /// Tighten the pruned path toward the locally shortest path by cutting each corner as far as free space allows, then pruning again, until the length stops improving.
        tighten: bool = true, unit "", range [0, 1];
        /// After tightening, try passing groups of obstacles on their other side (a bridge of detours round the first group each shortcut meets, tightened) and keep what is shorter: moves the path out of a homotopy class the search chose badly (the far gap of a wall, the long way round a node).
        escape: bool = false, unit "", range [0, 1];
        /// Corner smoothing with quadratic Béziers (§3.5): none, paper or optimal.
        smoothing: SmoothMode = SmoothMode::Optimal, unit "", range [f64::NEG_INFINITY, f64::INFINITY];
        /// When a corner cannot meet the turning radius, try to repair the path (split the corner, move it off the obstacle) before reporting it.
        repair: bool = true, unit "", range [0, 1];
        /// Room to turn: the polyline is planned and tightened this far (a multiple of R_min) further from the obstacles than the curves must stay, so the smoother has room to turn; falls back to 0 where no path keeps it.
        turn_margin: crate::geometry::Real = 0.25, unit "x R_min", range [0.0, 100.0];
        /// Hard clearance: every point of the path stays at least this far from every grown obstacle (the bounds are not obstacles); no_path when no path keeps it.
        clearance: crate::geometry::Real = 0.0, unit "m", range [0.0, 1e6];
        /// Preferred clearance beyond the hard one (soft, like Nav2's inflation radius): paths are planned this much further from the obstacles where they can be, and traded against length by `clearance_weight`.
        preferred_clearance: crate::geometry::Real = 0.0, unit "m", range [0.0, 1e6];
        /// Weight of the preferred clearance (like Nav2's cost scaling): a path's cost is its length plus this weight times the integral, along the path, of how far it falls short of the preferred clearance.
        clearance_weight: crate::geometry::Real = 1.0, unit "", range [0.0, 1e3];
        /// Goal region: the path may end at its first point within this distance of the goal (with the goal's heading within `goal_yaw_tolerance` when the goal has one).
        goal_radius: crate::geometry::Real = 0.0, unit "m", range [0.0, 1e6];
        /// Heading tolerance at the goal when the goal has a yaw.
        goal_yaw_tolerance: crate::geometry::Real = 0.0, unit "rad", range [0.0, std::f64::consts::PI];
        /// Smallest turning radius R_min; 0 takes the scenario's (v / U_max, or R_move + R_static).
        min_turn_radius: crate::geometry::Real = 0.0, unit "m", range [0.0, 1e6];
    }
}
