//! The old lattice model of reference [14] (thesis 3.3.2): heights below `H_m` are gathered
//! into the neighbouring point with the most rice, so thin layers vanish — which is why the
//! middle of the pan shows nothing while the rice slides across it (Fig. 4.3 A).

use crate::heightfield::heap::Fields;
use crate::heightfield::lattice::Lattice;

/// Moves every height below `H_m` into its highest neighbour (if that one holds as much).
/// Conserves volume exactly. Returns the volume moved, m³.
pub fn gather_thin_layers(lattice: &Lattice, height_m: &mut [f64], fields: &mut Fields) -> f64 {
    let h_m = lattice.spacing_m;
    let mut moved = 0.0;
    for i in 0..height_m.len() {
        let f = height_m[i];
        if f <= 0.0 || f >= h_m {
            continue;
        }
        let mut best = (usize::MAX, f);
        for &j in lattice.neighbours_of(i) {
            let fj = height_m[j as usize];
            if fj >= best.1 && (best.0 == usize::MAX || fj > best.1) {
                best = (j as usize, fj);
            }
        }
        if best.0 != usize::MAX {
            fields.move_top(i, f, best.0, best.1, f);
            height_m[best.0] += f;
            height_m[i] = 0.0;
            moved += f;
        }
    }
    moved * lattice.cell_area_m2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::LatticeSpec;

    #[test]
    fn thin_layers_are_gathered_and_volume_is_kept() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let hm = l.spacing_m;
        let mut h: Vec<f64> = (0..l.len())
            .map(|i| if l.x[i] > 0.1 { 2.0 * hm } else { 0.3 * hm })
            .collect();
        let v0: f64 = h.iter().sum();
        for _ in 0..50 {
            gather_thin_layers(&l, &mut h, &mut Fields::default());
        }
        assert!(((h.iter().sum::<f64>()) / v0 - 1.0).abs() < 1e-13);
        let thin = h.iter().filter(|&&f| f > 0.0 && f < hm).count();
        assert!(thin < l.len() / 20, "{thin} thin points remain");
    }
}
