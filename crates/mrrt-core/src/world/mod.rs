//! The world the robot plans in: the collision queries every planner and post-processing
//! step asks ([`CollisionChecker`]) and those of M-RRT's corridor ([`CoverageQueries`]), the
//! layers that wrap a checker (counting, answering from a local index), the disk world of the
//! paper's §3 with its spatial index, and the scenario file that describes it.

mod cells;
mod checker;
mod disks;
mod grid;
mod landmarks;
mod layer;
mod map;
pub mod maps;
pub mod polygons;
mod raster;
mod scenario;

pub(crate) use cells::dist2_point_box;
pub(crate) use cells::in_triangle;
pub use cells::{CellWorld, OccupancyGrid};
pub use checker::{CollisionChecker, CoverageQueries, Interval};
pub use disks::DiskWorld;
pub(crate) use disks::{curve_meets, SegmentHit};
pub(crate) use grid::Grid;
pub use landmarks::{Landmarks, LANDMARKS};
pub use layer::{Answer, Counting, Layer, Query, RequiredOnly};
pub use map::MapWorld;
pub use polygons::{Polygon, PolygonMap, PolygonWorld};
pub use raster::Raster;
pub use scenario::{
    Failures, GridSpec, MovingObstacleSpec, NodeSet, ObstacleSpec, PolygonSpec, RobotSpec,
    Scenario, ScenarioError, World, DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS, MAX_MAGNITUDE,
    MIN_EXTENT, MIN_TURN_RADIUS, SCENARIO_FORMAT,
};
