//! Tossing (煽り, chapter 5): where the floor stops pressing the rice takes off, flies
//! ballistically and lands back.

pub mod airborne;
pub mod takeoff;
