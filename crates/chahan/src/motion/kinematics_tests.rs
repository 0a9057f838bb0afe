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

/// The still pan's O(1) take-off test ([`FloorSample::presses_all_of`]) against the lattice
/// point by point: whenever it says the floor presses everywhere, `press_at` is > 0 at every
/// point of a real lattice — over random floors whose `P = 0` line crosses the pan, grazes it
/// or misses it, so both answers occur. And a pan held still (`P = g` everywhere) is one.
#[test]
fn a_floor_said_to_press_everywhere_presses_every_lattice_point() {
    use crate::base::rng::uniform;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::{Lattice, LatticeSpec};
    let lattice = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
    let mut sample = FloorSample {
        press_m_s2: [9.81, 0.0, 0.0],
        ..FloorSample::default()
    };
    assert!(sample.presses_all_of(lattice.bounds_m));
    let (mut said, mut refused) = (0, 0);
    for k in 0..20_000u64 {
        let slope = 200.0 * (uniform(7, 1, k) - 0.5);
        let angle = std::f64::consts::TAU * uniform(7, 2, k);
        let (px, pz) = (slope * angle.cos(), slope * angle.sin());
        // The zero line at a random distance from the centre, up to twice the pan's reach.
        let p0 = slope.abs() * 0.3 * uniform(7, 3, k) + 1e-3 * (uniform(7, 4, k) - 0.5);
        sample.press_m_s2 = [p0, px, pz];
        let everywhere =
            (0..lattice.len()).all(|i| sample.press_at(lattice.x[i], lattice.z[i]) > 0.0);
        if sample.presses_all_of(lattice.bounds_m) {
            said += 1;
            assert!(
                everywhere,
                "{:?} said to press everywhere, but not at every point",
                sample.press_m_s2
            );
        } else if !everywhere {
            refused += 1;
        }
    }
    assert!(
        said > 1000 && refused > 1000,
        "both cases occur: {said} pressing, {refused} lifting somewhere"
    );
}
