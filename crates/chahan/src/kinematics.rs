//! Motion → force: from the pan's pose over time to the force per unit mass on the rice, in
//! the pan frame (issue: "gravity minus the pan's acceleration, rotation included").
//!
//! The pan's linear and angular velocity and acceleration are finite differences of the poses
//! the caller gives, passed through a first-order low-pass with time constant
//! `Params::kinematics_filter_s`, so that the same motion sampled at 60, 120 or 240 Hz gives
//! the same force (an unfiltered second difference of sampled poses grows with the rate).

use crate::math::{Quat, Vec3};
use crate::pose::PanPose;

/// The pan's motion at the end of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PanMotion {
    pub pose: PanPose,
    /// Velocity of the pan origin, world frame, m/s.
    pub velocity_world_m_s: Vec3,
    /// Acceleration of the pan origin, world frame, m/s².
    pub acceleration_world_m_s2: Vec3,
    /// Angular velocity, pan frame, rad/s.
    pub angular_velocity_pan_rad_s: Vec3,
    /// Angular acceleration, pan frame, rad/s².
    pub angular_acceleration_pan_rad_s2: Vec3,
    /// Gravity minus the origin's acceleration, pan frame, m/s².
    pub origin_force_pan_m_s2: Vec3,
}

impl PanMotion {
    /// Force per unit mass on rice at rest in the pan at pan-local point `r`, pan frame, m/s²:
    /// `Rᵀ(g − a) − α × r − ω × (ω × r)` (Coriolis is left out: the rice barely moves in the
    /// pan frame compared with the pan).
    pub fn force_at(&self, r: Vec3) -> Vec3 {
        let w = self.angular_velocity_pan_rad_s;
        let alpha = self.angular_acceleration_pan_rad_s2;
        self.origin_force_pan_m_s2 - alpha.cross(r) - w.cross(w.cross(r))
    }
    /// Velocity of the pan-local point `r`, world frame, m/s (rotation included).
    pub fn velocity_of(&self, r: Vec3) -> Vec3 {
        let w_world = self
            .pose
            .orientation
            .rotate(self.angular_velocity_pan_rad_s);
        self.velocity_world_m_s + w_world.cross(self.pose.orientation.rotate(r))
    }
}

/// Filtered finite differences of the pan's pose.
#[derive(Clone, Debug)]
pub struct Kinematics {
    motion: PanMotion,
    gravity_m_s2: f64,
}

impl Kinematics {
    /// Starts at rest at `pose`.
    pub fn at_rest(pose: PanPose, gravity_m_s2: f64) -> Kinematics {
        let g = Vec3::new(0.0, -gravity_m_s2, 0.0);
        let motion = PanMotion {
            pose,
            origin_force_pan_m_s2: pose.orientation.inverse_rotate(g),
            ..Default::default()
        };
        Kinematics {
            motion,
            gravity_m_s2,
        }
    }

    pub fn motion(&self) -> &PanMotion {
        &self.motion
    }

    /// Advances to `pose` after `dt_s` seconds.
    pub fn update(&mut self, dt_s: f64, pose: PanPose, filter_s: f64) -> &PanMotion {
        let prev = self.motion;
        let q = if prev.pose.orientation.dot(pose.orientation) < 0.0 {
            Quat {
                x: -pose.orientation.x,
                y: -pose.orientation.y,
                z: -pose.orientation.z,
                w: -pose.orientation.w,
            }
        } else {
            pose.orientation
        };
        let pose = PanPose {
            position_m: pose.position_m,
            orientation: q,
        };
        let k = if filter_s > 0.0 {
            1.0 - libm::exp(-dt_s / filter_s)
        } else {
            1.0
        };
        // Values decaying towards zero are flushed well before they turn subnormal.
        let flush = |v: f64| if v.abs() < 1e-30 { 0.0 } else { v };
        let blend = |old: Vec3, new: Vec3| {
            let b = old + (new - old) * k;
            Vec3::new(flush(b.x), flush(b.y), flush(b.z))
        };

        let v_raw = (pose.position_m - prev.pose.position_m) * (1.0 / dt_s);
        let velocity = blend(prev.velocity_world_m_s, v_raw);
        let a_raw = (velocity - prev.velocity_world_m_s) * (1.0 / dt_s);
        // Body-frame angular velocity: q_prev⁻¹ q = exp(ω dt / 2).
        let w_raw = prev
            .pose
            .orientation
            .conjugate()
            .compose(q)
            .to_rotation_vector()
            * (1.0 / dt_s);
        let omega = blend(prev.angular_velocity_pan_rad_s, w_raw);
        let alpha_raw = (omega - prev.angular_velocity_pan_rad_s) * (1.0 / dt_s);
        let acceleration = blend(prev.acceleration_world_m_s2, a_raw);
        let alpha = blend(prev.angular_acceleration_pan_rad_s2, alpha_raw);
        let g = Vec3::new(0.0, -self.gravity_m_s2, 0.0);
        self.motion = PanMotion {
            pose,
            velocity_world_m_s: velocity,
            acceleration_world_m_s2: acceleration,
            angular_velocity_pan_rad_s: omega,
            angular_acceleration_pan_rad_s2: alpha,
            origin_force_pan_m_s2: q.inverse_rotate(g - acceleration),
        };
        &self.motion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pan_at_rest_feels_gravity_along_minus_y() {
        let k = Kinematics::at_rest(PanPose::default(), 9.81);
        let f = k.motion().force_at(Vec3::ZERO);
        assert!((f - Vec3::new(0.0, -9.81, 0.0)).length() < 1e-12);
    }

    #[test]
    fn a_tilted_pan_feels_an_in_plane_force_towards_its_low_side() {
        // +x side down: rotate about z by −25°.
        let q = Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -25f64.to_radians());
        let k = Kinematics::at_rest(PanPose::new(Vec3::ZERO, q), 9.81);
        let f = k.motion().force_at(Vec3::ZERO);
        assert!(f.x > 0.0 && f.z.abs() < 1e-12);
        assert!((libm::atan2(f.x, -f.y).to_degrees() - 25.0).abs() < 1e-9);
    }

    #[test]
    fn accelerating_the_pan_pushes_the_rice_backwards_at_any_step_rate() {
        for hz in [60.0, 240.0] {
            let dt = 1.0 / hz;
            let mut k = Kinematics::at_rest(PanPose::default(), 9.81);
            let mut t = 0.0;
            while t < 0.5 {
                t += dt;
                let x = 0.5 * 2.0 * t * t; // 2 m/s² along +x
                k.update(
                    dt,
                    PanPose::new(Vec3::new(x, 0.0, 0.0), Quat::IDENTITY),
                    0.02,
                );
            }
            let f = k.motion().force_at(Vec3::ZERO);
            assert!((f.x + 2.0).abs() < 0.05, "{hz} Hz: {f:?}");
        }
    }

    #[test]
    fn spinning_pan_reports_its_angular_velocity_and_carries_points_round() {
        let dt = 1.0 / 120.0;
        let mut k = Kinematics::at_rest(PanPose::default(), 9.81);
        for i in 1..=120 {
            let q = Quat::from_axis_angle(Vec3::Y, 2.0 * dt * i as f64); // 2 rad/s about y
            k.update(dt, PanPose::new(Vec3::ZERO, q), 0.02);
        }
        let m = k.motion();
        assert!((m.angular_velocity_pan_rad_s.y - 2.0).abs() < 1e-6);
        let v = m.velocity_of(Vec3::new(0.1, 0.0, 0.0));
        assert!((v.length() - 0.2).abs() < 1e-6);
        // centrifugal force points outward
        assert!(m.force_at(Vec3::new(0.1, 0.0, 0.0)).x > 0.39);
    }
}
