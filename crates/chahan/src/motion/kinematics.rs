//! Motion → force: from the pan's pose over time to the force per unit mass on the rice, in
//! the pan frame (issue: "gravity minus the pan's acceleration, rotation included").
//!
//! The pan's linear and angular velocity and acceleration are finite differences of the poses
//! the caller gives, passed through a first-order low-pass with time constant
//! `Params::kinematics_filter_s`, so that the same motion sampled at 60, 120 or 240 Hz gives
//! the same force (an unfiltered second difference of sampled poses grows with the rate).

use crate::base::math::{Quat, Vec3};
use crate::motion::pose::PanPose;
use std::collections::VecDeque;

/// Filtered velocities and accelerations below this (in SI units) are flushed to 0: far below
/// anything felt (1e-30 m/s²), and well above the subnormals (≈ 1e-308) that a filter decaying
/// towards zero would otherwise reach, where arithmetic slows by orders of magnitude.
const FLUSH_TO_ZERO: f64 = 1e-30;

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
        let flush = |v: f64| if v.abs() < FLUSH_TO_ZERO { 0.0 } else { v };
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

/// Time span of the floor's finite differences, s: the poses used are `h = max(this, dt)` apart
/// in time, not one step apart. A caller's poses are often piecewise linear in time — a
/// recording sampled at 120 Hz replayed at 240 Hz steps, or the app's tracked hand reached in
/// equal parts over a 60 Hz frame's steps — and a second difference one step wide sees such a
/// motion as zero acceleration between the samples and a spike at each, so the floor "lets go"
/// at every kink and the take-off depends on the step rate. Over a span that is a multiple of
/// the input's sample interval the second difference of a piecewise-linear motion is the
/// samples' own second difference, interpolated: the same at any step rate. 1/60 s covers
/// inputs sampled at 60 Hz and faster; for a smooth motion its error is `(ω h)²/12` on the
/// acceleration and `(ω h)²/6` on the velocity, 1 % and 2 % at a 3.3 Hz toss.
pub const FLOOR_DIFFERENCE_SPAN_S: f64 = 1.0 / 60.0;

/// The floor's motion at one past time, from central differences of the poses `h` before and
/// after it ([`FLOOR_DIFFERENCE_SPAN_S`]; unfiltered, second-order accurate): what the take-off
/// stage judges separation by.
///
/// The filtered [`PanMotion`] lags a 3 Hz toss by about a third of a radian (two cascaded
/// low-passes of 0.02 s), far too much for a take-off phase within 5 % of `asin(1/Γ)`; a
/// central second difference is accurate to `(ω h)²/12` and does not grow with the step rate.
/// It is `h` late, which the take-off stage absorbs by interpolating the crossing in time and
/// flying the rice on from there exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FloorSample {
    /// Time of the sample, s (simulation time).
    pub time_s: f64,
    /// The pan's pose at the sample.
    pub pose: PanPose,
    /// Pressing force per unit mass of the floor on rice resting at pan-local floor point
    /// (x, 0, z), along the floor normal: `P = n·(a(r) − g)` (world `g = (0, −g, 0)`), m/s².
    /// Affine in (x, z) because a rigid motion's acceleration field is: `P = p0 + px x + pz z`.
    pub press_m_s2: [f64; 3],
    /// World velocity of the floor point (x, 0, z): `v0 + vx x + vz z`, m/s (rotation included).
    pub velocity_m_s: [Vec3; 3],
}

/// Relative margin of [`FloorSample::presses_all_of`] over the rounding of `press_at`'s two
/// products and two sums (a few ulp, 1e-16 relative each).
const PRESS_ROUNDING_MARGIN: f64 = 1e-12;

impl FloorSample {
    /// Pressing force at pan-local floor point (x, z), m/s²; > 0 while the floor holds the rice.
    #[inline]
    pub fn press_at(&self, x: f64, z: f64) -> f64 {
        let p = self.press_m_s2;
        p[0] + p[1] * x + p[2] * z
    }
    /// Whether the floor presses at every point of the box `[x_min, x_max, z_min, z_max]` (m):
    /// `P` is linear in (x, z), so its least value over the box is at a corner. With a margin
    /// over the rounding of [`FloorSample::press_at`], so that `true` means every point's
    /// `press_at` is > 0 in floating point too.
    pub fn presses_all_of(&self, bounds_m: [f64; 4]) -> bool {
        let [p0, px, pz] = self.press_m_s2;
        let [x0, x1, z0, z1] = bounds_m;
        let least = p0 + (px * x0).min(px * x1) + (pz * z0).min(pz * z1);
        let scale =
            p0.abs() + (px * x0).abs().max((px * x1).abs()) + (pz * z0).abs().max((pz * z1).abs());
        least > PRESS_ROUNDING_MARGIN * scale
    }
    /// World velocity of the floor at pan-local floor point (x, z), m/s.
    #[inline]
    pub fn velocity_at(&self, x: f64, z: f64) -> Vec3 {
        let v = self.velocity_m_s;
        v[0] + v[1] * x + v[2] * z
    }
}

/// The poses of the last `2h` seconds (and one before), for [`FloorSample`]s.
#[derive(Clone, Debug)]
pub struct FloorHistory {
    /// (time s, pose), oldest first; before the oldest the pan is taken to have been at rest.
    poses: VecDeque<(f64, PanPose)>,
    gravity_m_s2: f64,
    /// The sample one step before the newest one (for the crossing interpolation).
    previous: Option<FloorSample>,
    /// The newest sample.
    latest: Option<FloorSample>,
}

impl FloorHistory {
    /// At rest at `pose` since forever, at time `time_s`.
    pub fn at_rest(pose: PanPose, time_s: f64, gravity_m_s2: f64) -> FloorHistory {
        let mut poses = VecDeque::new();
        poses.push_back((time_s, pose));
        FloorHistory {
            poses,
            gravity_m_s2,
            previous: None,
            latest: None,
        }
    }

    /// The newest pose given.
    pub fn latest_pose(&self) -> PanPose {
        self.poses.back().map(|p| p.1).unwrap_or_default()
    }
    /// Time of the newest pose, s.
    pub fn latest_time_s(&self) -> f64 {
        self.poses.back().map(|p| p.0).unwrap_or_default()
    }
    /// The sample before the newest one, if any.
    pub fn previous(&self) -> Option<&FloorSample> {
        self.previous.as_ref()
    }

    /// Adds the pose at `time_s` and returns the floor's motion `h` before it
    /// (`h = max(FLOOR_DIFFERENCE_SPAN_S, time_s − previous time)`).
    pub fn push(&mut self, time_s: f64, pose: PanPose) -> FloorSample {
        let dt = time_s - self.latest_time_s();
        let h = FLOOR_DIFFERENCE_SPAN_S.max(dt);
        self.poses.push_back((time_s, pose));
        // Keep the newest pose at or before time_s − 2h (the interpolation needs it).
        while self.poses.len() > 2 && self.poses[1].0 <= time_s - 2.0 * h {
            self.poses.pop_front();
        }
        let t1 = time_s - h;
        let sample = self.sample(t1 - h, t1, time_s);
        self.previous = self.latest.replace(sample);
        sample
    }

    /// The pose at `t_s`, linear between the poses given (as `Recording::pose_at` is);
    /// the oldest before them.
    fn pose_at(&self, t_s: f64) -> PanPose {
        let i = self.poses.partition_point(|p| p.0 <= t_s);
        if i == 0 {
            return self.poses[0].1;
        }
        if i == self.poses.len() {
            return self.poses[i - 1].1;
        }
        let ((ta, a), (tb, b)) = (self.poses[i - 1], self.poses[i]);
        a.interpolate(&b, (t_s - ta) / (tb - ta))
    }

    /// Central differences at `t1` of the poses at `t0 < t1 < t2`.
    fn sample(&self, t0: f64, t1: f64, t2: f64) -> FloorSample {
        let (p0, p1, p2) = (self.pose_at(t0), self.pose_at(t1), self.pose_at(t2));
        let (d1, d2) = (t1 - t0, t2 - t1);
        let span = d1 + d2;
        // Point r = (x, 0, z) of the floor is at c + x ex + z ez in the world.
        let basis = |p: &PanPose| {
            [
                p.position_m,
                p.orientation.rotate(Vec3::new(1.0, 0.0, 0.0)),
                p.orientation.rotate(Vec3::new(0.0, 0.0, 1.0)),
            ]
        };
        let (b0, b1, b2) = (basis(&p0), basis(&p1), basis(&p2));
        let n = p1.orientation.rotate(Vec3::Y);
        let mut press = [0.0; 3];
        let mut vel = [Vec3::ZERO; 3];
        for k in 0..3 {
            let (back, fwd) = ((b1[k] - b0[k]) * (1.0 / d1), (b2[k] - b1[k]) * (1.0 / d2));
            // Second derivative and velocity exact for quadratics on an uneven grid.
            let acc = (fwd - back) * (2.0 / span);
            vel[k] = back * (d2 / span) + fwd * (d1 / span);
            press[k] = n.dot(acc);
        }
        press[0] += self.gravity_m_s2 * n.y; // − n·g with g = (0, −g, 0)
        FloorSample {
            time_s: t1,
            pose: p1,
            press_m_s2: press,
            velocity_m_s: vel,
        }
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

#[cfg(test)]
#[path = "kinematics_tests.rs"]
mod kinematics_tests;
