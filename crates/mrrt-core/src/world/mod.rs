//! The world the robot plans in: the collision interface every planner and post-processing
//! step talks to, the disk world of the paper's §3 with its spatial index, and the scenario
//! file that describes it.

mod checker;
mod corner;
mod disks;
mod grid;
mod relax;
mod scenario;
mod scoped;

pub use checker::{CollisionChecker, Counting, Interval, RequiredOnly};
pub use disks::DiskWorld;
pub use relax::CornerScope;
pub use scenario::{
    Failures, MovingObstacleSpec, NodeSet, ObstacleSpec, RobotSpec, Scenario, ScenarioError, World,
    DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS, SCENARIO_FORMAT,
};
pub use scoped::Scoped;
