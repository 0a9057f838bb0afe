//! `Kinematics::update` against quaternion algebra: `q` and `−q` are the same rotation.

use super::*;
use crate::base::math::{Quat, Vec3};

/// A pose given as `−q` right after `q` (a tracker or a recording may switch the sign; both
/// are the same rotation) is no turn at all, and the reported orientation stays `q`, on the
/// previous one's hemisphere: a renderer that interpolates the reported poses (the C ABI
/// hands them out) would otherwise turn the pan the long way round between the two frames.
#[test]
fn a_quaternion_given_with_its_sign_switched_is_no_turn_and_is_reported_unswitched() {
    let axis = Vec3::new(0.3, 0.9, -0.2);
    let q = Quat::from_axis_angle(axis * (1.0 / axis.length()), 0.7);
    let at = PanPose::new(Vec3::new(0.0, 0.15, 0.0), q);
    let mut k = Kinematics::at_rest(at, 9.81);
    let minus = Quat {
        x: -q.x,
        y: -q.y,
        z: -q.z,
        w: -q.w,
    };
    let m = *k.update(1.0 / 120.0, PanPose::new(at.position_m, minus), 0.0);
    assert_eq!(
        [
            m.pose.orientation.x,
            m.pose.orientation.y,
            m.pose.orientation.z,
            m.pose.orientation.w
        ],
        [q.x, q.y, q.z, q.w]
    );
    assert!(m.angular_velocity_pan_rad_s.length() < 1e-12);
    let g = q.inverse_rotate(Vec3::new(0.0, -9.81, 0.0));
    assert!((m.origin_force_pan_m_s2 - g).length() < 1e-12);
}
