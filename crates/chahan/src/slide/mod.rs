//! The lattice model proper (2.2–2.17): the group's centroid and the half-elliptic deformation
//! surface, the sliding, the wall reaction, and the volume correction that adds the surface.

pub mod deformation_surface;
pub mod sliding;
pub mod volume_correction;
pub mod wall_reaction;
