//! Volume correction (2.16, 2.17): after the deformation surface is added, every height is
//! rescaled so that the group keeps the volume it had: `f' = (V / V') f`.

use crate::heightfield::heap::HEIGHT_EPSILON_M;
use crate::heightfield::lattice::Lattice;
use crate::slide::deformation_surface::Surface;

/// Adds `b · Y` (2.15) at every point and rescales so that the area-weighted volume is
/// `target_volume_m3` (2.16, 2.17), in one pass. `added_volume_m3` is `A Σ b Y`, known from
/// [`crate::slide::deformation_surface::surface_moments`]. Heights that fall below
/// [`HEIGHT_EPSILON_M`] are snapped to zero (no subnormals).
pub fn add_and_correct(
    lattice: &Lattice,
    height_m: &mut [f64],
    surface: &Surface,
    current_volume_m3: f64,
    added_volume_m3: f64,
    target_volume_m3: f64,
) {
    let v_prime = current_volume_m3 + added_volume_m3; // 2.16
    if v_prime <= 0.0 {
        return;
    }
    let ratio = target_volume_m3 / v_prime; // 2.17
    let b = surface.height_m;
    let apply = |i: usize, f: &mut f64| {
        let y = if b > 0.0 {
            b * surface.unit_height(lattice.x[i], lattice.z[i])
        } else {
            0.0
        };
        let g = ratio * (*f + y);
        *f = if g < HEIGHT_EPSILON_M { 0.0 } else { g };
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if height_m.len() >= crate::PARALLEL_THRESHOLD {
            height_m
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, f)| apply(i, f));
            return;
        }
    }
    height_m
        .iter_mut()
        .enumerate()
        .for_each(|(i, f)| apply(i, f));
}

#[cfg(any(test, feature = "internals"))]
/// Rescales the heights so that their area-weighted volume is exactly `target_volume_m3`
/// (2.17 with no surface), e.g. after rounding.
pub fn correct(lattice: &Lattice, height_m: &mut [f64], target_volume_m3: f64) {
    let current = lattice.cell_area_m2 * height_m.iter().sum::<f64>();
    let none = Surface::default();
    add_and_correct(lattice, height_m, &none, current, 0.0, target_volume_m3);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::LatticeSpec;
    use crate::slide::deformation_surface::{surface_moments, Surface};

    #[test]
    fn volume_correction_keeps_v_exactly() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let mut h: Vec<f64> = (0..l.len())
            .map(|i| 0.01 + 0.005 * libm::sin(i as f64))
            .collect();
        let v = l.cell_area_m2 * h.iter().sum::<f64>();
        let s = Surface {
            direction: [0.6, 0.8],
            position_m: [0.02, 0.03],
            semi_major_m: 0.05,
            height_m: 0.003,
            half_length_m: 0.2,
            plate_fraction: 0.25,
            plate_reach_m: 0.05,
        };
        let sm = surface_moments(&l, &h, &s);
        add_and_correct(&l, &mut h, &s, v, s.height_m * sm.volume_m2, v);
        let v_after = l.cell_area_m2 * h.iter().sum::<f64>();
        assert!((v_after / v - 1.0).abs() < 1e-14, "{v_after} vs {v}");
    }

    #[test]
    fn correction_snaps_vanishing_heights_to_zero() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 4 }).unwrap();
        let mut h = vec![0.01; l.len()];
        h[3] = 1e-13;
        let v = l.cell_area_m2 * h.iter().sum::<f64>();
        correct(&l, &mut h, v);
        assert_eq!(h[3], 0.0);
    }
}
