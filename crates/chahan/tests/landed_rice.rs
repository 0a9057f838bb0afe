//! Rice that lands on the plate piles at its angle of repose (lib.rs, stage 9: the repose
//! collapse settles the landed rice), checked against the slope limit itself.

use chahan::recording::parse;
use chahan::{SimConfig, Simulation};

const TILT_TO_SPILL: &str = include_str!("../../../recordings/tilt-to-spill.jsonl");

/// The shipped `tilt-to-spill` in its own scene pours part of the serving onto the plate,
/// one free-fall particle (a column one lattice cell across and about a spacing tall) at a
/// time. Held 2 s more at the last pose, after the last particle has landed, the plate's
/// rice stands nowhere steeper than the angle of repose θ between neighbours (to the
/// collapse's tolerance): the particles were spread into a pile, not left standing as
/// columns.
#[test]
fn rice_landed_on_the_plate_settles_no_steeper_than_the_angle_of_repose() {
    let rec = parse(TILT_TO_SPILL).expect("the shipped recording parses");
    let scene = rec.scene.clone().expect("it carries its scene");
    let mut config = SimConfig::default();
    scene.apply(&mut config);
    let hz = scene.hz.expect("a step rate");
    let theta = config.params.repose_angle_rad;
    let tol = config.params.collapse_tolerance_fraction;
    let mut sim = Simulation::new(config).expect("the scene builds");
    chahan::replay::replay(&mut sim, &rec, hz, |_, _| {}).expect("replays");
    let last = rec.pose_at(rec.duration_s());
    let mut since_landing = 0;
    for _ in 0..(6.0 * hz) as usize {
        let before = sim.volumes().plate_m3;
        sim.step(1.0 / hz, last).expect("steps");
        since_landing = if sim.volumes().plate_m3 == before {
            since_landing + 1
        } else {
            0
        };
        if since_landing as f64 >= 2.0 * hz {
            break;
        }
    }
    assert!(
        since_landing as f64 >= 2.0 * hz,
        "rice was still landing on the plate"
    );
    let plate = sim.plate();
    let v = sim.volumes();
    println!("plate {:.3e} m³ of {:.3e} m³", v.plate_m3, v.initial_m3);
    assert!(v.plate_m3 > 0.05 * v.initial_m3, "little reached the plate");
    let l = &plate.lattice;
    let h = &plate.height_m;
    let mut steepest: f64 = 0.0;
    for (k, &[i, j]) in l.pairs.iter().enumerate() {
        let [dx, dz] = l.pair_offset[k];
        let d = libm::hypot(dx, dz);
        let slope = (h[i as usize] - h[j as usize]).abs() / d;
        let excess = slope - libm::tan(theta) - 2.0 * tol * l.spacing_m / d;
        steepest = steepest.max(excess);
    }
    assert!(
        steepest <= 1e-9,
        "the plate's rice stands {steepest} steeper than tan θ somewhere"
    );
}

/// A pour never stands on the plate above the cone its volume makes at the angle of repose:
/// `V = π h³ / (3 tan² θ)` (a cone of slope θ), so `h = (3 V tan² θ / π)^⅓`. Rice that lands
/// on a pile steeper than θ rolls down it; it does not stack into a column. Tip-out drops
/// airborne columns of 15–20 mL at once: each once stood on one plate point, and the pile
/// stood 66 cm high for a moment (8 times its cone). Checked after every step of tip-out
/// and tilt-to-spill, with room for the lattice (half a repose step between neighbours) and
/// a fifth over the cone.
#[test]
fn a_pour_onto_the_plate_never_stands_above_its_repose_cone() {
    for (name, text) in [
        ("tip-out", include_str!("../../../recordings/tip-out.jsonl")),
        ("tilt-to-spill", TILT_TO_SPILL),
    ] {
        let rec = parse(text).expect("the shipped recording parses");
        let mut config = SimConfig::default();
        if let Some(scene) = &rec.scene {
            scene.apply(&mut config);
        }
        let tan = config.params.repose_angle_rad.tan();
        let mut sim = Simulation::new(config).expect("the scene builds");
        let spacing = sim.plate().lattice.spacing_m;
        let mut worst = (0.0f64, 0.0f64, 0u64);
        chahan::replay::replay(&mut sim, &rec, 120.0, |s, k| {
            let top = s.plate().height_m.iter().copied().fold(0.0, f64::max);
            let cone = (3.0 * s.volumes().plate_m3 * tan * tan / std::f64::consts::PI).cbrt();
            let bound = 1.2 * cone + 0.5 * tan * spacing;
            if top / bound > worst.0 / worst.1.max(1e-9) {
                worst = (top, bound, k);
            }
        })
        .expect("replays");
        assert!(
            worst.0 <= worst.1,
            "{name}: at step {} the plate's rice stood {:.1} mm high, over its repose cone's bound {:.1} mm",
            worst.2,
            worst.0 * 1e3,
            worst.1 * 1e3
        );
    }
}
