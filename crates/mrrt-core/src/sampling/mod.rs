//! Random numbers and the regions planners sample from.

mod corridor;
mod rng;

pub use corridor::Corridor;
pub use rng::Rng;
