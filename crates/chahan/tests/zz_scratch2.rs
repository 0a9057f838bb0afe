mod common;
use chahan::free_fall::Phase;
use chahan::*;
use common::*;

#[test]
fn spill_probe() {
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let mut first = None;
    let mut last = 0.0;
    let tmax: f64 = std::env::var("TMAX")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(75.0);
    let dur = tmax / 5.0 + 6.0;
    run_tilt(
        &mut sim,
        120.0,
        dur,
        |t| (5.0 * t).min(tmax),
        |s, t| {
            if first.is_none() && !s.free_fall().particles.is_empty() {
                let p = &s.free_fall().particles[0];
                let loc = s.motion().pose.to_local(p.position_m);
                println!(
                    "first particle t {t:.3} tilt {:.2} world {:?} local {:?} n {}",
                    5.0 * t,
                    p.position_m,
                    loc,
                    s.free_fall().particles.len()
                );
                first = Some(t);
            }
            if t - last >= 0.5 - 1e-9 {
                last = t;
                let v = s.volumes();
                let ff = s.free_fall();
                let rim = ff
                    .particles
                    .iter()
                    .filter(|p| matches!(p.phase, Phase::RimRun { .. }))
                    .count();
                let inside = ff.particles.iter().filter(|p| p.inside_pan).count();
                println!("t {t:.1} tilt {:.1} pan {:.4} air {:.4} carry {:.5} plate {:.4} counter {:.4} np {} rim {rim} inside {inside} cap {:.4}", (5.0*t).min(tmax), v.pan_m3/v.initial_m3, v.air_m3/v.initial_m3, s.pan().carry_m3()/v.initial_m3, v.plate_m3/v.initial_m3, v.counter_m3/v.initial_m3, ff.particles.len(),
              spill_boundary::capacity_m3(&s.config().container, 35f64.to_radians(), (5.0*t).min(tmax).to_radians(), 0.002)/v.initial_m3);
            }
        },
    );
    let ff = sim.free_fall();
    for p in ff.particles.iter().take(5) {
        println!(
            "{:?} local {:?}",
            p,
            sim.motion().pose.to_local(p.position_m)
        );
    }
}
