//! Spilling (3.4–3.12): the boundaries A, B, K, what leaves over K, and the free-fall particles
//! that carry it over the rim onto the plate or the counter.

pub mod free_fall;
pub mod spill_boundary;
