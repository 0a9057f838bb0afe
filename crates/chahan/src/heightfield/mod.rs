//! Where the rice lies: the container's floor and walls, the lattice over it (2.1), and the
//! heap of rice on one body (heights and what rides on them).

pub mod container;
pub mod heap;
pub mod lattice;
