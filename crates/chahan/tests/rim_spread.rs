//! Issue 8: a spill spreads along the rim. Rice over boundary A crosses the rim where the pile
//! meets it (`free_fall::emit`), not through the one edge of the 64-gon nearest the low point;
//! `replay::RimSpread` measures the rim length holding the middle 90 % of the crossings.

mod common;

use chahan::recording::{self, Recording};
use chahan::replay::{replay, RimSpread};
use chahan::{SimConfig, Simulation};

fn tilt_to_spill() -> Recording {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../recordings/tilt-to-spill.jsonl"
    );
    recording::parse(&std::fs::read_to_string(path).expect("shipped recording")).unwrap()
}

/// Replays tilt-to-spill with `volume_m3`; returns the rim spread (m), the spilled volume
/// (m³) and the largest distance of a crossing point from the rim (m).
fn spread(volume_m3: f64) -> (f64, f64, f64) {
    let mut s = Simulation::new(SimConfig {
        volume_m3,
        ..Default::default()
    })
    .unwrap();
    let mut rim = RimSpread::default();
    let (mut crossed, mut off_rim) = (0.0, 0.0f64);
    replay(&mut s, &tilt_to_spill(), 120.0, |s, _| {
        rim.add(s);
        let c = &s.pan().container;
        for &[x, z, v] in &s.free_fall().crossings {
            crossed += v;
            off_rim = off_rim.max(c.inside_distance(x, z).abs());
        }
    })
    .unwrap();
    (
        rim.spread_m(s.pan().container.perimeter_m()),
        crossed,
        off_rim,
    )
}

/// The brief's figure: tilt-to-spill with 1.2 L of rice spills over at least 4 cm of rim (the
/// single edge of the old emission is 1.6 cm long); every crossing lies on the rim (to
/// rounding); a much larger serving (2.0 L), whose pile meets more of the low wall, spills over
/// a longer stretch. (The spread counts whole rim edges of 1.6 cm: 1.2 and 1.6 L both cover
/// seven, 2.0 L nine.)
#[test]
fn a_spill_leaves_over_the_stretch_of_rim_where_the_pile_meets_it() {
    let (big, crossed, off) = spread(0.0012);
    let (large, crossed_large, _) = spread(0.0020);
    let edge = chahan::Container::round_pan().edges()[0].length_m();
    println!(
        "rim spread: {big:.4} m for 1.2 L ({crossed:.2e} m³ crossed), {large:.4} m for 2.0 L \
         ({crossed_large:.2e} m³); one rim edge is {edge:.4} m; crossings off the rim by ≤ {off:.1e} m"
    );
    assert!(
        crossed > 0.0 && crossed_large > crossed,
        "spilled {crossed}, {crossed_large}"
    );
    assert!(big >= 0.04, "spread {big} m");
    assert!(
        big > 2.0 * edge,
        "spread {big} m is about one edge ({edge} m)"
    );
    assert!(off <= 1e-9, "a crossing {off} m off the rim");
    assert!(large > big, "2.0 L spread {large} m, 1.2 L {big} m");
}
