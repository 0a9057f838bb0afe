mod common;
use chahan::*;
use common::*;

#[test]
fn carry_probe() {
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let keys = [
        (0.0, 0.0),
        (14.0, 70.0),
        (17.0, 70.0),
        (19.0, 0.0),
        (30.0, 0.0),
    ];
    let mut last = 0.0;
    run_tilt(
        &mut sim,
        120.0,
        30.0,
        |t| eased_keys(t, &keys),
        |s, t| {
            if t - last >= 1.0 - 1e-9 {
                last = t;
                let v = s.volumes();
                let nz = s.pan().spill_carry_m3.iter().filter(|&&c| c > 0.0).count();
                println!("t {t:.1} tilt {:.1} pan {:.4} air {:.4} carry {:.5} pts {nz} plate {:.4} counter {:.4} np {}", eased_keys(t,&keys), v.pan_m3/v.initial_m3, v.air_m3/v.initial_m3, s.pan().carry_m3()/v.initial_m3, v.plate_m3/v.initial_m3, v.counter_m3/v.initial_m3, s.free_fall().particles.len());
            }
        },
    );
    let unit = sim.pan().lattice.cell_area_m2 * sim.pan().lattice.spacing_m;
    println!(
        "unit {unit:e} max carry/unit {}",
        sim.pan().spill_carry_m3.iter().cloned().fold(0.0, f64::max) / unit
    );
}
