//! Volume correction (2.16, 2.17) by its definition: after the correction the area-weighted
//! volume `A Σ f` is the target, and every height is scaled by the same ratio `V / V'`, so
//! the shape of the heap is kept; an empty heap (V' = 0) is left alone, never divided by 0.

use chahan::internals::container::Container;
use chahan::internals::deformation_surface::Surface;
use chahan::internals::lattice::{Lattice, LatticeSpec};
use chahan::internals::volume_correction::{add_and_correct, correct};

fn lattice() -> Lattice {
    Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 8 }).expect("lattice")
}

fn volume(l: &Lattice, h: &[f64]) -> f64 {
    l.cell_area_m2 * h.iter().sum::<f64>()
}

/// An uneven heap: 5–15 mm.
fn heap(l: &Lattice) -> Vec<f64> {
    (0..l.len())
        .map(|i| 0.01 + 0.005 * (i as f64 * 0.7).sin())
        .collect()
}

#[test]
fn volume_correction_keeps_the_target_volume() {
    let l = lattice();
    for factor in [0.5, 0.999, 1.0, 1.3, 4.0] {
        let mut h = heap(&l);
        let target = factor * volume(&l, &h);
        correct(&l, &mut h, target);
        let got = volume(&l, &h);
        assert!(
            (got / target - 1.0).abs() < 1e-13,
            "factor {factor}: volume {got} m³ after the correction, target {target} m³"
        );
    }
}

#[test]
fn volume_correction_scales_every_height_by_the_same_ratio() {
    let l = lattice();
    let before = heap(&l);
    let mut h = before.clone();
    let ratio = 1.25;
    correct(&l, &mut h, ratio * volume(&l, &before));
    for (i, (a, b)) in before.iter().zip(&h).enumerate() {
        assert!(
            (b / a - ratio).abs() < 1e-12,
            "point {i}: {a} m became {b} m, not {ratio}×"
        );
    }
}

#[test]
fn volume_correction_with_a_deformation_surface_adds_it_then_keeps_the_volume() {
    let l = lattice();
    let before = heap(&l);
    let s = Surface {
        direction: [0.6, 0.8],
        position_m: [0.02, -0.03],
        semi_major_m: 0.06,
        height_m: 0.004,
        half_length_m: 0.2,
        plate_fraction: 0.25,
        plate_reach_m: 0.05,
    };
    let added: f64 = (0..l.len())
        .map(|i| s.height_m * s.unit_height(l.x[i], l.z[i]))
        .sum::<f64>()
        * l.cell_area_m2;
    assert!(added > 0.0, "the surface adds nothing here: a useless test");
    let v = volume(&l, &before);
    let mut h = before.clone();
    add_and_correct(&l, &mut h, &s, v, added, v);
    assert!((volume(&l, &h) / v - 1.0).abs() < 1e-13);
    // 2.17 pointwise: f' = V / (V + A Σ bY) · (f + bY).
    let ratio = v / (v + added);
    for i in 0..l.len() {
        let want = ratio * (before[i] + s.height_m * s.unit_height(l.x[i], l.z[i]));
        assert!(
            (h[i] - want).abs() < 1e-15,
            "point {i}: {} m, want {want} m",
            h[i]
        );
    }
    // The surface moved rice: some heights rose relative to the others.
    assert!((0..l.len()).any(|i| (h[i] / before[i] - ratio).abs() > 1e-3));
}

#[test]
fn volume_correction_leaves_an_empty_heap_empty() {
    let l = lattice();
    let mut h = vec![0.0; l.len()];
    correct(&l, &mut h, 0.001);
    assert!(h.iter().all(|&x| x == 0.0), "rice appeared from nothing");
}

#[test]
fn volume_correction_keeps_a_height_at_the_snapping_threshold_and_drops_one_below() {
    // Only heights *below* HEIGHT_EPSILON_M are snapped to 0 (no subnormals); with the
    // volume already on target the ratio is exactly 1, so the threshold itself is kept.
    use chahan::internals::heap::HEIGHT_EPSILON_M;
    let l = lattice();
    let mut h = vec![0.01; l.len()];
    h[5] = HEIGHT_EPSILON_M;
    h[6] = 0.5 * HEIGHT_EPSILON_M;
    let v = volume(&l, &h);
    correct(&l, &mut h, v);
    assert_eq!(
        h[5], HEIGHT_EPSILON_M,
        "a height at the threshold was dropped"
    );
    assert_eq!(h[6], 0.0, "a height below the threshold was kept");
}
