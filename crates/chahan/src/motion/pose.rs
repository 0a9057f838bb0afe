//! The pan's pose: where the pan-local frame sits in the world.

use crate::base::math::{Quat, Vec3};

/// The pan's pose in the world frame (y up, m).
///
/// `position_m` is the pan-local origin (floor centre) in world coordinates, m;
/// `orientation` rotates pan-local vectors into world vectors (unit quaternion).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PanPose {
    /// Floor centre of the pan in the world, m.
    pub position_m: Vec3,
    /// Pan-local → world rotation (unit quaternion).
    pub orientation: Quat,
}

impl PanPose {
    pub fn new(position_m: Vec3, orientation: Quat) -> Self {
        PanPose {
            position_m,
            orientation,
        }
    }
    /// Pan-local point (m) → world point (m).
    pub fn to_world(&self, local: Vec3) -> Vec3 {
        self.position_m + self.orientation.rotate(local)
    }
    /// World point (m) → pan-local point (m).
    pub fn to_local(&self, world: Vec3) -> Vec3 {
        self.orientation.inverse_rotate(world - self.position_m)
    }
    /// Linear interpolation of position and normalised interpolation of orientation.
    pub fn interpolate(&self, other: &PanPose, t: f64) -> PanPose {
        PanPose {
            position_m: self.position_m + (other.position_m - self.position_m) * t,
            orientation: self.orientation.nlerp(other.orientation, t),
        }
    }
}
