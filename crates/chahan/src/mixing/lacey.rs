//! The Lacey mixing index (Lacey 1954; Fan et al. 1970 review it), over the rice of one body:
//! `M = (σ₀² − s²) / (σ₀² − σ_r²)`, with `p` the ingredient's share of all the rice,
//! `σ₀² = p(1 − p)` (fully segregated), `σ_r² = p(1 − p)/n` (randomly mixed samples of `n`
//! grains) and `s²` the variance of the share over the samples: 0 segregated, 1 random.
//!
//! **The samples** (ARCHITECTURE.md, "Mixing", holds the same): the floor is cut into squares
//! of [`SAMPLE_SIDE_M`] = 3 cm side in the body's frame, and a sample is the rice standing over
//! one square (about 18 mL in a 2 cm deep serving, some 500 grains). Samples hold unequal
//! volumes where the rice is heaped, so `s²` weights each by its volume (the same as cutting
//! the rice into equal small volumes), and `n` is the mean sample's volume over
//! [`GRAIN_VOLUME_M3`]. The model's share in a sample is a mean; a sample of `n` real grains
//! scatters about it binomially, and that scatter is added to `s²`, so that a field mixed to
//! the last decimal reads 1 (random), never more. The squares are fixed in size, not in lattice points, so the index
//! does not depend on the lattice's resolution.

use crate::heightfield::heap::Heap;

/// Side of the square samples, m.
pub const SAMPLE_SIDE_M: f64 = 0.03;
/// Bulk volume of one cooked grain (about 25 mm³ of grain at a packing of 0.6), m³.
pub const GRAIN_VOLUME_M3: f64 = 4.0e-8;

/// The Lacey index of field `field` (a share) over `heap`'s rice, `None` where it is not
/// defined: no rice, or the share is 0 or 1 everywhere (`p(1 − p) = 0`).
pub fn lacey_index(heap: &Heap, field: usize) -> Option<f64> {
    let l = &heap.lattice;
    let content = heap.fields.content_m.get(field)?;
    let (mut x0, mut z0) = (f64::INFINITY, f64::INFINITY);
    let (mut x1, mut z1) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..l.len() {
        x0 = x0.min(l.x[i]);
        z0 = z0.min(l.z[i]);
        x1 = x1.max(l.x[i]);
        z1 = z1.max(l.z[i]);
    }
    let cols = (libm::floor((x1 - x0) / SAMPLE_SIDE_M) as usize) + 1;
    let rows = (libm::floor((z1 - z0) / SAMPLE_SIDE_M) as usize) + 1;
    let mut volume = vec![0.0; cols * rows];
    let mut share_volume = vec![0.0; cols * rows];
    for i in 0..l.len() {
        let h = heap.height_m[i];
        if h <= 0.0 {
            continue;
        }
        let c = ((l.x[i] - x0) / SAMPLE_SIDE_M) as usize;
        let r = ((l.z[i] - z0) / SAMPLE_SIDE_M) as usize;
        volume[r * cols + c] += h;
        share_volume[r * cols + c] += content[i];
    }
    let total: f64 = volume.iter().sum();
    if total <= 0.0 {
        return None;
    }
    let p = (share_volume.iter().sum::<f64>() / total).clamp(0.0, 1.0);
    let sigma0 = p * (1.0 - p);
    if sigma0 <= 1e-12 {
        return None;
    }
    let samples = volume.iter().filter(|&&v| v > 0.0).count();
    let mean_sample_m3 = total * l.cell_area_m2 / samples as f64;
    let grains = (mean_sample_m3 / GRAIN_VOLUME_M3).max(1.0);
    // The model's shares are means; a real sample of n grains drawn where the mean share is
    // p_k adds its binomial scatter p_k(1 − p_k)/n to the variance measured (so a field mixed
    // to the last decimal reads M = 1, the random mixture, not more).
    let mut s2 = 0.0;
    for (v, e) in volume.iter().zip(&share_volume) {
        if *v > 0.0 {
            let pk = (e / v).clamp(0.0, 1.0);
            let d = pk - p;
            s2 += v * (d * d + pk * (1.0 - pk) / grains);
        }
    }
    s2 /= total;
    let sigma_r = sigma0 / grains;
    Some((sigma0 - s2) / (sigma0 - sigma_r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::{Lattice, LatticeSpec};

    fn pan_with(share: impl Fn(f64, f64) -> f64) -> Heap {
        let c = Container::round_pan();
        let l = Lattice::new(&c, LatticeSpec::Ring { rings: 20 }).unwrap();
        let mut heap = Heap::new(c, l);
        heap.height_m.iter_mut().for_each(|h| *h = 0.02);
        let content: Vec<f64> = (0..heap.lattice.len())
            .map(|i| share(heap.lattice.x[i], heap.lattice.z[i]) * 0.02)
            .collect();
        let h = heap.height_m.clone();
        heap.fields.push(content, &h).unwrap();
        heap
    }

    #[test]
    fn one_side_of_the_pan_is_segregated() {
        // Half the pan all egg, half none: every sample but those the middle line cuts is
        // pure, so s² is close to σ₀² and M close to 0.
        let m = lacey_index(&pan_with(|x, _| if x < 0.0 { 1.0 } else { 0.0 }), 0).unwrap();
        assert!(m.abs() < 0.15, "{m}");
    }

    #[test]
    fn an_even_share_everywhere_is_mixed() {
        let m = lacey_index(&pan_with(|_, _| 0.3), 0).unwrap();
        assert!((m - 1.0).abs() < 1e-9, "{m}");
    }

    #[test]
    fn a_share_of_nothing_has_no_index() {
        assert_eq!(lacey_index(&pan_with(|_, _| 0.0), 0), None);
    }
}
