//! Helpers shared by the behaviour tests: poses, smooth tilt ramps, and measurements on the
//! pan's heightfield. World y up; the pan floor centre rests at (0, 0.15, 0); a positive tilt
//! lowers the pan's +x side (a rotation by −tilt about world z).
#![allow(dead_code)]

use chahan::{PanPose, Quat, Simulation, Vec3};

/// Where the pan floor centre rests, world m.
pub const REST: Vec3 = Vec3::new(0.0, 0.15, 0.0);

/// The pan at rest position tilted by `deg` (positive lowers +x).
pub fn tilt_pose(deg: f64) -> PanPose {
    PanPose::new(
        REST,
        Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -deg.to_radians()),
    )
}

/// 3u² − 2u³ on u clamped to [0, 1].
pub fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// Piecewise smoothstep through `keys` (time s, value), holding the end values outside them.
pub fn eased_keys(t: f64, keys: &[(f64, f64)]) -> f64 {
    let (first, last) = (keys[0], keys[keys.len() - 1]);
    if t <= first.0 {
        return first.1;
    }
    keys.windows(2).find(|w| t < w[1].0).map_or(last.1, |w| {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        v0 + (v1 - v0) * smoothstep((t - t0) / (t1 - t0))
    })
}

/// Steps `sim` at `hz` for `duration_s`, the pan tilted by `tilt_deg(t)` (t from 0 at the
/// first step of this call), calling `each` after every step.
pub fn run_tilt(
    sim: &mut Simulation,
    hz: f64,
    duration_s: f64,
    tilt_deg: impl Fn(f64) -> f64,
    mut each: impl FnMut(&Simulation, f64),
) {
    let dt = 1.0 / hz;
    let steps = (duration_s * hz).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * dt;
        sim.step(dt, tilt_pose(tilt_deg(t))).expect("step");
        each(sim, t);
    }
}

/// Centroid (x, z) of the pan's rice, pan frame, m (2.2).
pub fn centroid(sim: &Simulation) -> [f64; 2] {
    let h = &sim.pan().height_m;
    let l = &sim.pan().lattice;
    let v: f64 = h.iter().sum();
    let mx: f64 = h.iter().zip(&l.x).map(|(f, x)| f * x).sum();
    let mz: f64 = h.iter().zip(&l.z).map(|(f, z)| f * z).sum();
    [mx / v, mz / v]
}

/// Mean height of the points with `pred(x, z)`, m.
pub fn mean_height_where(sim: &Simulation, pred: impl Fn(f64, f64) -> bool) -> f64 {
    let l = &sim.pan().lattice;
    let (mut s, mut n) = (0.0, 0usize);
    for i in 0..l.len() {
        if pred(l.x[i], l.z[i]) {
            s += sim.pan().height_m[i];
            n += 1;
        }
    }
    assert!(n > 0, "no lattice point matches");
    s / n as f64
}

pub fn max_height(sim: &Simulation) -> f64 {
    sim.pan().height_m.iter().copied().fold(0.0, f64::max)
}
