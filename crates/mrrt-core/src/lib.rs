//! # mrrt-core
//!
//! The M-RRT path planner of Tang, Ma and Xue (2024) for mobile robots and mobile sensor
//! nodes: a search corridor sized from obstacle coverage density, RRT restricted to it and
//! widened on failure, greedy node deletion, and quadratic-Bézier smoothing with a guaranteed
//! turning radius. Pure Rust; the Python package binds it through `mrrt-py`.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod cancel;
pub mod dynamic;
pub mod geometry;
pub mod params;
pub mod path;
pub mod pipeline;
pub mod planners;
pub mod postprocess;
pub mod reference;
pub mod registry;
pub mod sampling;
pub mod scenarios;
pub mod world;
pub mod wsn;

pub use geometry::{Aabb, Disk, Point, QuadBezier, Real, Segment};
pub use path::Piece;
pub use pipeline::{PlanResult, PlannerConfig, PlannerKind};
pub use postprocess::CornerQueries;
pub use sampling::{Corridor, Rng};
pub use world::{CollisionChecker, CoverageQueries, DiskWorld, Scenario, ScenarioError, World};
