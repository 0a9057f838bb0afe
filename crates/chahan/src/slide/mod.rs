//! The lattice model proper (2.2–2.17): the group's centroid and the half-elliptic deformation
//! surface, the sliding, the wall reaction, the volume correction that adds the surface, and the
//! carry of the fields with the group's displacement.

pub mod deformation_surface;
pub mod group_carry;
pub mod sliding;
pub mod volume_correction;
pub mod wall_reaction;
