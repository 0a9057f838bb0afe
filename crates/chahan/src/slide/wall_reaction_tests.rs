//! The printed wall reaction (2.6–2.10) against plane geometry.

use super::*;
use crate::heightfield::container::Container;
use crate::heightfield::lattice::LatticeSpec;

/// Rice only at the wall points of one side of the round pan, at angle α from +x (those
/// within 40° of it), and a push towards α: the contact's centre `G_s` (2.8) lies at α, so
/// `N_s` (2.6) points straight against the push (`cos(π − φ + ψ)` = 1) and
/// `|N'_s| = gain · T · |V_s| / V` (2.9, 2.10, normalised by the volume) with `|V_s| = V`
/// here; a push at right angles to it meets no reaction (cos = 0), and one away from the
/// wall is clamped at 0. Tried towards +x, +z and the diagonal between −x and −z.
#[test]
fn printed_reaction_opposes_a_push_into_the_wall_contact_in_full_and_not_a_push_across_it() {
    let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
    let (gain, reach) = (0.8, 0.05);
    for alpha_deg in [0.0f64, 90.0, 225.0] {
        let alpha = alpha_deg.to_radians();
        let (ca, sa) = (libm::cos(alpha), libm::sin(alpha));
        let mut h = vec![0.0; l.len()];
        for &i in &l.wall_points {
            let i = i as usize;
            let (x, z) = (l.x[i], l.z[i]);
            if (x * ca + z * sa) / libm::hypot(x, z) > libm::cos(40f64.to_radians()) {
                h[i] = 0.01;
            }
        }
        let v = l.cell_area_m2 * h.iter().sum::<f64>();
        assert!(v > 0.0);
        let into = printed(&l, &h, v, [ca, sa], gain, reach);
        assert!(
            (into - gain * reach).abs() < 1e-3 * gain * reach,
            "{alpha_deg}°: {into} against {}",
            gain * reach
        );
        let across = printed(&l, &h, v, [-sa, ca], gain, reach);
        assert!(
            across.abs() < 1e-3 * gain * reach,
            "{alpha_deg}°: across {across}"
        );
        assert_eq!(printed(&l, &h, v, [-ca, -sa], gain, reach), 0.0);
    }
}
