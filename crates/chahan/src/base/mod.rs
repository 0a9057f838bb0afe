//! Value types every stage shares, and nothing else: vectors and quaternions, the seeded hash,
//! the parameters, and what a step reports. A leaf: it uses no stage.

pub mod math;
pub mod params;
pub mod report;
pub mod rng;
pub mod timers;
