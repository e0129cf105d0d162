//! Which planner a plan runs, and with what parameters.

use crate::planners::{MrrtConfig, RrtConfig, RrtConnectConfig, RrtStarConfig};
use crate::reference::VisibilityConfig;

/// The kinds of planner, each with the name tools and records use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerKind {
    /// Plain RRT (§2).
    Rrt,
    /// M-RRT.
    Mrrt,
    /// RRT-Connect.
    RrtConnect,
    /// RRT*.
    RrtStar,
    /// Informed RRT* (RRT* with `informed` set).
    InformedRrtStar,
    /// The exact shortest path over the tangent visibility graph ([`crate::reference`]).
    Visibility,
}

impl PlannerKind {
    /// The name used on the command line, in Python and in result files.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Rrt => "rrt",
            PlannerKind::Mrrt => "mrrt",
            PlannerKind::RrtConnect => "rrt_connect",
            PlannerKind::RrtStar => "rrt_star",
            PlannerKind::InformedRrtStar => "informed_rrt_star",
            PlannerKind::Visibility => "visibility",
        }
    }
}

/// A planner's configuration: which search, and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum PlannerConfig {
    /// Plain RRT.
    Rrt(RrtConfig),
    /// M-RRT.
    Mrrt(MrrtConfig),
    /// RRT-Connect.
    RrtConnect(RrtConnectConfig),
    /// RRT* (informed when its `informed` is set).
    RrtStar(RrtStarConfig),
    /// The exact shortest path over the tangent visibility graph ([`crate::reference`]).
    Visibility(VisibilityConfig),
}

impl PlannerConfig {
    /// Which planner this configures.
    pub fn kind(&self) -> PlannerKind {
        match self {
            PlannerConfig::Rrt(_) => PlannerKind::Rrt,
            PlannerConfig::Mrrt(_) => PlannerKind::Mrrt,
            PlannerConfig::RrtConnect(_) => PlannerKind::RrtConnect,
            PlannerConfig::RrtStar(c) if c.informed => PlannerKind::InformedRrtStar,
            PlannerConfig::RrtStar(_) => PlannerKind::RrtStar,
            PlannerConfig::Visibility(_) => PlannerKind::Visibility,
        }
    }

    /// The wall-clock limit of the search, seconds.
    pub fn time_limit(&self) -> crate::geometry::Real {
        match self {
            PlannerConfig::Rrt(c) => c.time_limit,
            PlannerConfig::Mrrt(c) => c.time_limit,
            PlannerConfig::RrtConnect(c) => c.time_limit,
            PlannerConfig::RrtStar(c) => c.time_limit,
            PlannerConfig::Visibility(c) => c.time_limit,
        }
    }

    /// The same configuration with at most `seconds` of wall clock (never less than a
    /// microsecond, the declared minimum).
    pub fn with_time_left(&self, seconds: crate::geometry::Real) -> PlannerConfig {
        let t = self.time_limit().min(seconds).max(1e-6);
        let mut c = self.clone();
        match &mut c {
            PlannerConfig::Rrt(c) => c.time_limit = t,
            PlannerConfig::Mrrt(c) => c.time_limit = t,
            PlannerConfig::RrtConnect(c) => c.time_limit = t,
            PlannerConfig::RrtStar(c) => c.time_limit = t,
            PlannerConfig::Visibility(c) => c.time_limit = t,
        }
        c
    }
}
