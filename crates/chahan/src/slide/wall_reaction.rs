//! Wall reaction (2.6–2.11): how much of the push the wall the rice is pressed into takes,
//! and from it the semi-major radius `a` of the deformation surface.

use crate::heightfield::lattice::Lattice;

/// The thesis model's reading (model.md §7.1): only the contact the force pushes into counts,
/// `|N'_s| = T · Σ_wall f A max(0, n̂ · Ŝ)`; here normalised by the group's volume and scaled
/// by the reach so that `|N'_s|` is a length comparable with `a` at any lattice resolution.
/// Returns `|N'_s|`, m.
pub fn pressed_contact(
    lattice: &Lattice,
    height_m: &[f64],
    volume_m3: f64,
    direction: [f64; 2],
    wall_gain: f64,
    reach_m: f64,
) -> f64 {
    if volume_m3 <= 0.0 {
        return 0.0;
    }
    let mut pressed = 0.0;
    for (k, &i) in lattice.wall_points.iter().enumerate() {
        let n = lattice.wall_normal[k];
        let cos = n[0] * direction[0] + n[1] * direction[1];
        if cos > 0.0 {
            pressed += height_m[i as usize] * cos;
        }
    }
    wall_gain * reach_m * pressed * lattice.cell_area_m2 / volume_m3
}

/// The equations as printed: `V_s` (2.7), `G_s` (2.8), `N_s = −|V_s| G_s/|G_s|` (2.6) and
/// `|N'_s| = |N_s| T cos(π − φ + ψ)` (2.9, 2.10), clamped at 0 when `N_s` does not oppose the
/// force; normalised like [`pressed_contact`]. Returns `|N'_s|`, m.
pub fn printed(
    lattice: &Lattice,
    height_m: &[f64],
    volume_m3: f64,
    direction: [f64; 2],
    wall_gain: f64,
    reach_m: f64,
) -> f64 {
    let (mut vs, mut gx, mut gz) = (0.0, 0.0, 0.0);
    for &i in &lattice.wall_points {
        let f = height_m[i as usize];
        vs += f;
        gx += f * lattice.x[i as usize];
        gz += f * lattice.z[i as usize];
    }
    if vs <= 0.0 || volume_m3 <= 0.0 {
        return 0.0;
    }
    let (gx, gz) = (gx / vs, gz / vs);
    let g_len = libm::hypot(gx, gz);
    if g_len <= 0.0 {
        return 0.0; // contact all round, centred: 2.6 has no direction
    }
    let vs_m3 = vs * lattice.cell_area_m2;
    let (nx, nz) = (-vs_m3 * gx / g_len, -vs_m3 * gz / g_len);
    let phi = libm::atan2(nz, nx);
    let psi = libm::atan2(direction[1], direction[0]);
    let n_s = libm::hypot(nx, nz) * libm::cos(core::f64::consts::PI - phi + psi);
    wall_gain * reach_m * n_s.max(0.0) / volume_m3
}

/// Semi-major radius (2.11): `a = T − |N'_s|` while the reach exceeds the reaction, else 0, m.
pub fn semi_major_radius(reach_m: f64, reaction_m: f64) -> f64 {
    if reach_m >= reaction_m {
        reach_m - reaction_m
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::{Lattice, LatticeSpec};

    fn pan() -> Lattice {
        Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap()
    }

    #[test]
    fn printed_wall_reaction_has_full_size_in_a_full_pan_but_pressed_contact_counts_one_side() {
        let l = pan();
        let h = vec![0.02; l.len()];
        let v = 0.02 * l.cell_area_m2 * l.len() as f64;
        let pressed = pressed_contact(&l, &h, v, [1.0, 0.0], 1.0, 0.06);
        // Only the +x half of the wall ring counts, weighted by cos: Σcos⁺ ≈ n_wall/π.
        let expected =
            0.06 * 0.02 * l.cell_area_m2 * (l.wall_points.len() as f64 / core::f64::consts::PI) / v;
        assert!(
            (pressed / expected - 1.0).abs() < 0.02,
            "{pressed} vs {expected}"
        );
        assert!(
            semi_major_radius(0.06, pressed) > 0.05,
            "a full pan can still slide"
        );
    }

    #[test]
    fn rice_against_the_low_wall_opposes_the_force_in_both_readings() {
        let l = pan();
        let mut h = vec![0.0; l.len()];
        for &i in &l.wall_points {
            if l.x[i as usize] > 0.1 {
                h[i as usize] = 0.05;
            }
        }
        let v: f64 = h.iter().sum::<f64>() * l.cell_area_m2;
        let a = printed(&l, &h, v, [1.0, 0.0], 1.0, 0.06);
        let b = pressed_contact(&l, &h, v, [1.0, 0.0], 1.0, 0.06);
        assert!(a > 0.05 && b > 0.05, "{a} {b}");
        // Pushed away from that wall, neither opposes.
        assert_eq!(printed(&l, &h, v, [-1.0, 0.0], 1.0, 0.06), 0.0);
        assert_eq!(pressed_contact(&l, &h, v, [-1.0, 0.0], 1.0, 0.06), 0.0);
    }

    #[test]
    fn semi_major_radius_is_zero_once_the_reaction_exceeds_the_reach() {
        assert!((semi_major_radius(0.06, 0.02) - 0.04).abs() < 1e-15);
        assert_eq!(semi_major_radius(0.06, 0.07), 0.0);
    }
}

#[cfg(test)]
#[path = "wall_reaction_tests.rs"]
mod wall_reaction_tests;
