//! The pan's motion: poses, and the force per unit mass they give in the pan frame (§2.1, 4.1).

pub mod kinematics;
pub mod pose;
