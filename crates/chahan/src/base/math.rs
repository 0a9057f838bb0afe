//! Small 3-vector and quaternion types in f64.
//!
//! Own types instead of a linear-algebra crate so that every transcendental goes through
//! `libm` and native and WebAssembly builds compute the same bits.

use core::ops::{Add, Mul, Neg, Sub};

/// A 3-vector (units given by its use: m, m/s, m/s², rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Vec3 {
    pub const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    pub const Y: Vec3 = Vec3::new(0.0, 1.0, 0.0);

    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }
    pub fn from_array(a: [f64; 3]) -> Self {
        Vec3::new(a[0], a[1], a[2])
    }
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    pub fn length(self) -> f64 {
        libm::sqrt(self.dot(self))
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

/// A rotation as a unit quaternion `(x, y, z, w)`; `w` is the scalar part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quat {
    fn default() -> Self {
        Quat::IDENTITY
    }
}

impl Quat {
    pub const IDENTITY: Quat = Quat {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };

    pub fn from_array(a: [f64; 4]) -> Self {
        Quat {
            x: a[0],
            y: a[1],
            z: a[2],
            w: a[3],
        }
    }
    pub fn to_array(self) -> [f64; 4] {
        [self.x, self.y, self.z, self.w]
    }
    /// Rotation of `angle_rad` about the unit vector `axis` (right-handed).
    pub fn from_axis_angle(axis: Vec3, angle_rad: f64) -> Self {
        let (s, c) = (libm::sin(angle_rad * 0.5), libm::cos(angle_rad * 0.5));
        Quat {
            x: axis.x * s,
            y: axis.y * s,
            z: axis.z * s,
            w: c,
        }
    }
    pub fn norm(self) -> f64 {
        libm::sqrt(self.x * self.x + self.y * self.y + self.z * self.z + self.w * self.w)
    }
    pub fn normalized(self) -> Self {
        let n = self.norm();
        Quat {
            x: self.x / n,
            y: self.y / n,
            z: self.z / n,
            w: self.w / n,
        }
    }
    pub fn conjugate(self) -> Self {
        Quat {
            x: -self.x,
            y: -self.y,
            z: -self.z,
            w: self.w,
        }
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite() && self.w.is_finite()
    }
    pub fn dot(self, o: Quat) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z + self.w * o.w
    }
    /// Hamilton product `self * o` (apply `o` first, then `self`).
    pub fn compose(self, o: Quat) -> Quat {
        Quat {
            w: self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            x: self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            y: self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            z: self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        }
    }
    /// Rotates `v` by this (unit) quaternion.
    pub fn rotate(self, v: Vec3) -> Vec3 {
        let u = Vec3::new(self.x, self.y, self.z);
        let t = u.cross(v) * 2.0;
        v + t * self.w + u.cross(t)
    }
    /// Rotates `v` by the inverse of this (unit) quaternion.
    pub fn inverse_rotate(self, v: Vec3) -> Vec3 {
        self.conjugate().rotate(v)
    }
    /// Normalised linear interpolation along the shorter arc; `t` in [0, 1].
    pub fn nlerp(self, o: Quat, t: f64) -> Quat {
        let o = if self.dot(o) < 0.0 {
            Quat {
                x: -o.x,
                y: -o.y,
                z: -o.z,
                w: -o.w,
            }
        } else {
            o
        };
        Quat {
            x: self.x + (o.x - self.x) * t,
            y: self.y + (o.y - self.y) * t,
            z: self.z + (o.z - self.z) * t,
            w: self.w + (o.w - self.w) * t,
        }
        .normalized()
    }
    /// The rotation vector (axis × angle, rad) of this unit quaternion, angle in [0, π].
    pub fn to_rotation_vector(self) -> Vec3 {
        let q = if self.w < 0.0 {
            Quat {
                x: -self.x,
                y: -self.y,
                z: -self.z,
                w: -self.w,
            }
        } else {
            self
        };
        let s = libm::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        if s < 1e-12 {
            return Vec3::new(q.x, q.y, q.z) * 2.0;
        }
        let angle = 2.0 * libm::atan2(s, q.w);
        Vec3::new(q.x, q.y, q.z) * (angle / s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_matches_axis_angle() {
        let q = Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), core::f64::consts::FRAC_PI_2);
        let v = q.rotate(Vec3::new(1.0, 0.0, 0.0));
        assert!((v - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-12);
        let back = q.inverse_rotate(v);
        assert!((back - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-12);
    }

    /// `q` and `−q` are one rotation: halfway from the identity to a 40° turn about an oblique
    /// axis written with its sign flipped is the 20° turn (the shorter arc, 2 × 20° = 40°), not a
    /// turn the long way round, and every component of the flipped end counts.
    #[test]
    fn nlerp_takes_the_shorter_arc_when_the_end_is_written_negated() {
        let axis = Vec3::new(1.0, -2.0, 0.5) * (1.0 / Vec3::new(1.0, -2.0, 0.5).length());
        let far = Quat::from_axis_angle(axis, 40f64.to_radians());
        let negated = Quat {
            x: -far.x,
            y: -far.y,
            z: -far.z,
            w: -far.w,
        };
        let half = Quat::IDENTITY.nlerp(negated, 0.5);
        let want = Quat::from_axis_angle(axis, 20f64.to_radians());
        let v = Vec3::new(0.3, 0.4, -0.8);
        let (got, expected) = (half.rotate(v), want.rotate(v));
        assert!((got - expected).length() < 1e-12, "{got:?} vs {expected:?}");
    }

    #[test]
    fn rotation_vector_round_trips() {
        let axis = Vec3::new(1.0, 2.0, -0.5) * (1.0 / Vec3::new(1.0, 2.0, -0.5).length());
        let q = Quat::from_axis_angle(axis, 0.7);
        let r = q.to_rotation_vector();
        assert!((r - axis * 0.7).length() < 1e-12);
    }
}
