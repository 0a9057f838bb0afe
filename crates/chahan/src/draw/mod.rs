//! What is drawn (3.1–3.3, 3.10): existence-probability particles and mesh heights; and the old
//! lattice model of reference [14], whose thin-layer gathering and mesh-only drawing replace them.

pub mod existence_probability;
pub mod lattice_only;
