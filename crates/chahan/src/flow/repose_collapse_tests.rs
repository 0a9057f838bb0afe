//! `collapse` (the Gauss–Seidel relaxation the ladle's heap uses) with the two options the
//! pan's flow has its own tests for: the push's pile limit and the spill boundary as a lip.
//! Checked against the slope limits they state and the volume books, not the model's output.

use super::*;
use crate::heightfield::container::Container;
use crate::heightfield::lattice::LatticeSpec;

fn ring10() -> Lattice {
    Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap()
}

const DOWN: Vec3 = Vec3::new(0.0, -9.81, 0.0);

/// A level pan whose rice (1 cm flat before the push) was pushed into a bank 1 cm higher
/// beyond x = 0.05 m: with the pile limit along +x at slope 0.2, no pair rises towards the
/// wall ahead by more than `0.2 ×` its distance along the push (plus the tolerance; the flat
/// heights before the push had no rise), what the bank loses the rice behind it gains (the
/// volume is kept to rounding), and the bank was sent back (something moved).
#[test]
fn collapse_with_a_pile_limit_holds_the_pushed_bank_to_its_slope_and_keeps_the_volume() {
    let l = ring10();
    let before = vec![0.01; l.len()];
    let mut h: Vec<f64> = (0..l.len())
        .map(|i| if l.x[i] > 0.05 { 0.02 } else { 0.01 })
        .collect();
    let v0: f64 = h.iter().sum();
    let pile = PileLimit {
        direction: [1.0, 0.0],
        slope: 0.2,
        before_m: &before,
    };
    let (theta, tol) = (35f64.to_radians(), 1e-7);
    let s = collapse(
        Rice::bare(&l, &mut h, &mut Fields::default()),
        Slope {
            force: DOWN,
            repose_angle_rad: theta,
            tolerance_m: tol,
        },
        2000,
        Some(pile),
        None,
    );
    assert!(s.pile_moved_m3 > 0.0, "the bank was not sent back");
    let v1: f64 = h.iter().sum();
    assert!((v1 / v0 - 1.0).abs() < 1e-13, "volume {v0} -> {v1}");
    for (k, &[i, j]) in l.pairs.iter().enumerate() {
        let [dx, _] = l.pair_offset[k];
        let (back, front, dist) = if dx >= 0.0 { (i, j, dx) } else { (j, i, -dx) };
        let rise = h[front as usize] - h[back as usize];
        assert!(
            rise <= 0.2 * dist + tol,
            "pair {i}–{j} rises {rise} m over {dist} m along the push"
        );
    }
    assert!(h.iter().all(|&f| f >= 0.0));
}

/// A 10 cm column on a level floor at a point of ring 2 (so that it is the first point of
/// some of its pairs and the second of others), every other point's `K` at the floor: all
/// that slides off the column pours over its neighbours' lips, none of it stays on them, and
/// the column is left standing exactly at θ over its nearest neighbour, `tan θ · spacing`
/// high (to the tolerance); the heights plus the poured volume make the serving.
#[test]
fn collapse_pours_a_column_over_the_lips_around_it_down_to_the_angle_of_repose() {
    let l = ring10();
    let col = 10; // ring 2: points 7–18
    let mut h = vec![0.0; l.len()];
    h[col] = 0.1;
    let mut boundary = vec![0.0; l.len()];
    boundary[col] = f64::INFINITY;
    let mut spilled = vec![0.0; l.len()];
    let (theta, tol) = (35f64.to_radians(), 1e-7);
    let neighbours: Vec<(usize, f64)> = l
        .pairs
        .iter()
        .zip(&l.pair_offset)
        .filter(|(p, _)| p.contains(&(col as u32)))
        .map(|(&[i, j], &[dx, dz])| ((i + j) as usize - col, libm::hypot(dx, dz)))
        .collect();
    assert!(neighbours.iter().any(|&(n, _)| n < col) && neighbours.iter().any(|&(n, _)| n > col));
    let nearest = neighbours.iter().map(|n| n.1).fold(f64::INFINITY, f64::min);
    collapse(
        Rice::bare(&l, &mut h, &mut Fields::default()),
        Slope {
            force: DOWN,
            repose_angle_rad: theta,
            tolerance_m: tol,
        },
        200,
        None,
        Some(Overflow {
            boundary_m: &boundary,
            spilled_m3: &mut spilled,
            cell_area_m2: l.cell_area_m2,
        }),
    );
    let want = libm::tan(theta) * nearest;
    assert!(
        (h[col] - want).abs() < 2.0 * tol,
        "the column stands {} m, tan θ · {nearest} = {want} m",
        h[col]
    );
    for (n, _) in &neighbours {
        assert_eq!(h[*n], 0.0, "rice stayed on the lip of point {n}");
    }
    let poured: f64 = spilled.iter().sum();
    let total = h.iter().sum::<f64>() * l.cell_area_m2 + poured;
    assert!((total / (0.1 * l.cell_area_m2) - 1.0).abs() < 1e-12);
}

/// The pile limit's rice sent back stops at the tool (`Ceiling`): a bank pushed up towards
/// +x (0.3 per metre against an allowed 0.2) with a blade's underside 2 mm above the 1 cm
/// layer over the strip −3 cm < x < 0 behind it. Every point under the blade ends no higher
/// than the blade (what does not fit stays ahead), the volume is kept, and without the
/// ceiling the same strip does rise above 1.2 cm (so the ceiling is what held it).
#[test]
fn pile_limit_sends_rice_back_no_higher_than_the_tools_underside() {
    let l = ring10();
    let before = vec![0.01; l.len()];
    let bank: Vec<f64> = l.x.iter().map(|&x| 0.01 + 0.3 * x.max(0.0)).collect();
    let pile = PileLimit {
        direction: [1.0, 0.0],
        slope: 0.2,
        before_m: &before,
    };
    let under = |i: usize| l.x[i] > -0.03 && l.x[i] < 0.0;
    let top = 0.012;
    let ceiling: Vec<f64> = (0..l.len())
        .map(|i| if under(i) { top } else { f64::INFINITY })
        .collect();
    let force = Vec3::new(9.81 * 0.5, -9.81 * 0.75f64.sqrt(), 0.0); // 30°
    let highest_under = |h: &[f64]| {
        (0..l.len())
            .filter(|&i| under(i))
            .map(|i| h[i])
            .fold(0.0, f64::max)
    };

    let mut free = bank.clone();
    limit_pile(
        Rice::bare(&l, &mut free, &mut Fields::default()),
        force,
        pile,
        PileSweeps {
            tolerance_m: 1e-6,
            max_sweeps: 12,
            ceiling: None,
        },
    );
    assert!(
        highest_under(&free) > top + 1e-4,
        "the rice sent back never reached the blade"
    );

    let mut h = bank.clone();
    let (moved, _) = limit_pile(
        Rice::bare(&l, &mut h, &mut Fields::default()),
        force,
        pile,
        PileSweeps {
            tolerance_m: 1e-6,
            max_sweeps: 12,
            ceiling: Some(Ceiling { height_m: &ceiling }),
        },
    );
    assert!(moved > 0.0);
    assert!(
        highest_under(&h) <= top + 1e-15,
        "{} m under a blade at {top} m",
        highest_under(&h)
    );
    let (v0, v1): (f64, f64) = (bank.iter().sum(), h.iter().sum());
    assert!((v1 / v0 - 1.0).abs() < 1e-13, "volume {v0} -> {v1}");
}
