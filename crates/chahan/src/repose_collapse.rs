//! Repose collapse (extension; thesis chapter 5, model.md §7.2): no slope of the rice surface
//! may stand steeper than `tan θ` against the effective horizontal — the plane normal to the
//! force per unit mass (gravity minus the pan's acceleration) in the pan frame. Material above
//! that slope moves downhill to the neighbouring point, pair by pair, conserving volume
//! exactly (what one point loses its neighbour gains), as in heightfield sand (Sumner et al.
//! 1999). Relaxation sweeps run until no pair exceeds the slope by more than a tolerance, so
//! the result does not depend on the step rate; each sweep is linear in the lattice.

use crate::lattice::Lattice;
use crate::math::Vec3;

/// Outcome of one collapse.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CollapseStats {
    pub sweeps: u32,
    /// Largest remaining excess height over the slope limit, m.
    pub residual_m: f64,
    /// Volume moved between points, m³.
    pub moved_m3: f64,
}

/// Relaxes `height_m` so that between neighbours `|e_i − e_j| ≤ tan θ · h_ij`, with
/// `e = −ĝ · (x, f, z)` the elevation along the effective vertical and `h_ij` their
/// horizontal separation. `force` is the force per unit mass in the pan frame (m/s²).
pub fn collapse(lattice: &Lattice, height_m: &mut [f64], force: Vec3, repose_angle_rad: f64, tolerance_m: f64, max_sweeps: u32) -> CollapseStats {
    let f_len = force.length();
    let mut stats = CollapseStats::default();
    if f_len <= 0.0 {
        return stats;
    }
    let g = force * (1.0 / f_len); // effective "down"
    let up = -g.y; // cos of the tilt: how much one metre of height raises the elevation
    if up < 0.05 {
        return stats; // pan on its side or upside down: the spill boundary empties it
    }
    let tan_theta = libm::tan(repose_angle_rad);
    let inv_two_up = 0.5 / up;
    for sweep in 0..max_sweeps {
        let mut worst = 0.0f64;
        let mut moved = 0.0;
        let forward = sweep % 2 == 0;
        let n = lattice.pairs.len();
        for k in 0..n {
            let k = if forward { k } else { n - 1 - k };
            let [i, j] = lattice.pairs[k];
            let (i, j) = (i as usize, j as usize);
            let [dx, dz] = lattice.pair_offset[k];
            let along = dx * g.x + dz * g.z;
            let d2 = dx * dx + dz * dz;
            let horizontal = libm::sqrt((d2 - along * along).max(0.0));
            let limit = tan_theta * horizontal;
            // e_i − e_j with e = −g·p: floor part −g·(m_i − m_j) = +along, height part.
            let diff = up * (height_m[i] - height_m[j]) + along;
            let excess = diff.abs() - limit;
            if excess <= tolerance_m * 0.5 {
                continue;
            }
            worst = worst.max(excess);
            let (from, to) = if diff > 0.0 { (i, j) } else { (j, i) };
            let delta = (excess * inv_two_up).min(height_m[from]);
            if delta <= 0.0 {
                continue;
            }
            height_m[from] -= delta;
            height_m[to] += delta;
            moved += delta;
        }
        stats.sweeps = sweep + 1;
        stats.moved_m3 += moved * lattice.cell_area_m2;
        stats.residual_m = worst;
        if worst <= tolerance_m {
            break;
        }
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::container::Container;
    use crate::lattice::LatticeSpec;

    #[test]
    fn collapse_conserves_volume_and_limits_every_slope() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let mut h = vec![0.0; l.len()];
        h[0] = 0.5;
        let v0: f64 = h.iter().sum();
        let down = Vec3::new(0.0, -9.81, 0.0);
        let theta = 35f64.to_radians();
        let tol = 1e-6;
        for _ in 0..200 {
            collapse(&l, &mut h, down, theta, tol, 64);
        }
        let v1: f64 = h.iter().sum();
        assert!((v1 / v0 - 1.0).abs() < 1e-13);
        for (k, &[i, j]) in l.pairs.iter().enumerate() {
            let [dx, dz] = l.pair_offset[k];
            let slope = (h[i as usize] - h[j as usize]).abs() / libm::hypot(dx, dz);
            assert!(slope <= theta.tan() + 2.0 * tol / libm::hypot(dx, dz) + 1e-9, "slope {slope}");
        }
        assert!(h.iter().all(|&f| f >= 0.0));
    }

    #[test]
    fn a_flat_layer_in_a_tilted_pan_flows_downhill_only_past_the_angle_of_repose() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let theta = 35f64.to_radians();
        for (tilt_deg, moves) in [(30.0, false), (40.0, true)] {
            let t: f64 = f64::to_radians(tilt_deg);
            let force = Vec3::new(9.81 * t.sin(), -9.81 * t.cos(), 0.0);
            let mut h = vec![0.02; l.len()];
            let s = collapse(&l, &mut h, force, theta, 1e-7, 200);
            assert_eq!(s.moved_m3 > 0.0, moves, "tilt {tilt_deg}°");
            if moves {
                let xs: f64 = (0..l.len()).map(|i| h[i] * l.x[i]).sum();
                assert!(xs > 0.0, "rice moves towards +x, the low side");
            }
        }
    }
}
