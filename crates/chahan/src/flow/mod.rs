//! The repose collapse as a flow with a rate (extension, chapter 5): slopes steeper than θ relax at
//! the avalanche's speed; the push's pile limit; the landed rice's settling.

pub mod repose_collapse;
