//! Tossing (issue 9): rice leaves the floor where the floor stops pressing it, flies and lands
//! back. Checked against independent references: the completely inelastic bouncing ball on a
//! sinusoidally vibrating floor (Mehta & Luck 1990; take-off at sin φ = 1/Γ, flight time from
//! the ballistic root), the peak height v²/2g of a flick, and the volume closure.

mod common;

use chahan::internals::spill_boundary::{boundary_a, spill_boundary};
use chahan::{Container, Lattice, LatticeSpec, PanPose, Quat, SimConfig, Simulation, Vec3};
use common::REST;
use std::f64::consts::{FRAC_PI_2, PI};

const G: f64 = 9.81;

fn level(y: f64) -> PanPose {
    PanPose::new(Vec3::new(REST.x, y, REST.z), Quat::IDENTITY)
}

/// Floor height of the vibrating pan: `y = A sin ψ + A` with `ψ = ωt − π/2`, which starts at
/// rest at t = 0 (pressing harder, so nothing leaves at the start).
fn vibrating(amplitude_m: f64, omega: f64, t: f64) -> f64 {
    REST.y + amplitude_m * ((omega * t - FRAC_PI_2).sin() + 1.0)
}

/// The reference: take-off phase ψ* = asin(1/Γ) and the flight time from the first root of
/// ball − floor after take-off (fine scan, then bisection), for a floor `A sin ψ`.
fn inelastic_ball(gamma: f64, omega: f64) -> (f64, f64) {
    let a = gamma * G / (omega * omega);
    let psi = (1.0 / gamma).asin();
    let floor = |s: f64| a * (psi + omega * s).sin(); // s after take-off
    let (y0, v0) = (floor(0.0), a * omega * psi.cos());
    let gap = |s: f64| y0 + v0 * s - 0.5 * G * s * s - floor(s);
    let (mut lo, mut hi) = (1e-6, 1e-6);
    while gap(hi) > 0.0 {
        lo = hi;
        hi += 1e-4;
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if gap(m) > 0.0 {
            lo = m
        } else {
            hi = m
        }
    }
    (psi, hi)
}

/// First take-off phase ψ and first flight time of the bed at `hz` steps per second.
fn bed_on_vibrating_floor(gamma: f64, frequency_hz: f64, hz: f64) -> (Option<f64>, Option<f64>) {
    let omega = 2.0 * PI * frequency_hz;
    let a = gamma * G / (omega * omega);
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    sim.teleport(level(REST.y)).unwrap();
    let dt = 1.0 / hz;
    let (mut phase, mut flight) = (None, None);
    for k in 1..=(3.0 / frequency_hz * hz) as usize {
        let t = k as f64 * dt;
        let s = *sim.step(dt, level(vibrating(a, omega, t))).unwrap();
        if phase.is_none() && s.took_off_m3 > 0.0 {
            phase = Some(omega * s.takeoff_time_s - FRAC_PI_2);
        }
        if flight.is_none() && s.tossed_landed_m3 > 0.0 {
            flight = Some(s.flight_time_s);
        }
        assert!(sim.volumes().closure_rel_error() < 1e-9, "closure at {t} s");
    }
    (phase, flight)
}

#[test]
fn bed_takes_off_at_asin_one_over_gamma_and_flies_the_ballistic_time() {
    for gamma in [1.5, 2.0, 3.0] {
        let (psi, flight) = inelastic_ball(gamma, 2.0 * PI * 3.0);
        let (phase, time) = bed_on_vibrating_floor(gamma, 3.0, 120.0);
        let (phase, time) = (phase.expect("took off"), time.expect("landed"));
        eprintln!(
            "Γ = {gamma}: take-off phase {phase:.4} rad (reference {psi:.4}), flight {time:.4} s (reference {flight:.4})"
        );
        assert!(
            (phase / psi - 1.0).abs() < 0.05,
            "Γ {gamma}: phase {phase} vs {psi}"
        );
        assert!(
            (time / flight - 1.0).abs() < 0.05,
            "Γ {gamma}: flight {time} vs {flight}"
        );
    }
}

#[test]
fn nothing_leaves_the_floor_below_gamma_one() {
    let (phase, _) = bed_on_vibrating_floor(0.9, 3.0, 120.0);
    assert_eq!(phase, None);
    let omega = 2.0 * PI * 3.0;
    let a = 0.95 * G / (omega * omega);
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let dt = 1.0 / 120.0;
    for k in 1..=360 {
        sim.step(dt, level(vibrating(a, omega, k as f64 * dt)))
            .unwrap();
        assert_eq!(sim.volumes().air_m3, 0.0, "step {k}");
    }
}

#[test]
fn bed_take_off_and_flight_do_not_depend_on_the_step_rate() {
    let (p120, f120) = bed_on_vibrating_floor(2.0, 3.0, 120.0);
    for hz in [60.0, 240.0] {
        let (p, f) = bed_on_vibrating_floor(2.0, 3.0, hz);
        let (p, f) = (p.unwrap(), f.unwrap());
        assert!((p / p120.unwrap() - 1.0).abs() < 0.05, "{hz} Hz phase {p}");
        assert!((f / f120.unwrap() - 1.0).abs() < 0.05, "{hz} Hz flight {f}");
    }
}

/// The pan's height for a vertical flick: accelerate up at `up_g` g to `speed`, then stop at
/// `stop_g` g, the deceleration eased in over `ease_s`; then hold. Returns (height, time at
/// which the deceleration reaches 1 g, speed then).
fn flick(speed: f64, up_g: f64, stop_g: f64, ease_s: f64) -> (impl Fn(f64) -> f64, f64, f64) {
    let t_up = 0.2 + speed / (up_g * G);
    // Deceleration d(s) = stop_g g · min(s/ease, 1); speed v(s) = speed − ∫d.
    let ramp_lost = 0.5 * stop_g * G * ease_s;
    let t_stop = t_up + ease_s + (speed - ramp_lost) / (stop_g * G);
    let accel = move |t: f64| -> f64 {
        if t < 0.2 {
            0.0
        } else if t < t_up {
            up_g * G
        } else if t < t_stop {
            -stop_g * G * ((t - t_up) / ease_s).min(1.0)
        } else {
            0.0
        }
    };
    // Integrate the analytic acceleration finely (the reference motion, not the model).
    let n = 200_000;
    let end = t_stop + 2.0;
    let h = end / n as f64;
    let mut table = vec![(0.0, REST.y, 0.0)];
    let (mut y, mut v) = (REST.y, 0.0);
    for k in 0..n {
        let t = k as f64 * h;
        let a = accel(t + 0.5 * h);
        y += v * h + 0.5 * a * h * h;
        v += a * h;
        table.push((t + h, y, v));
    }
    let t_g = t_up + ease_s / stop_g; // deceleration reaches 1 g
    let v_g = speed - 0.5 * G * (ease_s / stop_g);
    let f = move |t: f64| {
        let i = ((t / h) as usize).min(table.len() - 2);
        let (t0, y0, _) = table[i];
        let (t1, y1, _) = table[i + 1];
        y0 + (y1 - y0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    };
    (f, t_g, v_g)
}

#[test]
fn vertical_flick_throws_the_rice_to_v_squared_over_2g() {
    let (height, _t_g, v_g) = flick(2.0, 1.5, 3.0, 0.02);
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let hz = 120.0;
    let dt = 1.0 / hz;
    let (mut launch_y, mut peak) = (None::<f64>, f64::NEG_INFINITY);
    for k in 1..=(2.0 * hz) as usize {
        sim.step(dt, level(height(k as f64 * dt))).unwrap();
        let cols = &sim.airborne().columns;
        if !cols.is_empty() {
            let n = cols.len() as f64;
            let y = cols.iter().map(|c| c.base_m.y).sum::<f64>() / n;
            launch_y.get_or_insert(cols.iter().map(|c| c.launch_m.y).sum::<f64>() / n);
            peak = peak.max(y);
        }
    }
    let rise = peak - launch_y.expect("the rice took off");
    let reference = v_g * v_g / (2.0 * G);
    eprintln!(
        "flick: rose {rise:.4} m, v²/2g = {reference:.4} m (v = {v_g:.3} m/s at 1 g deceleration)"
    );
    assert!(
        (rise / reference - 1.0).abs() < 0.10,
        "{rise} vs {reference}"
    );
    assert!((rise / (2.0 * 2.0 / (2.0 * G)) - 1.0).abs() < 0.10);
    let v = sim.volumes();
    assert!(v.pan_m3 > 0.95 * v.initial_m3, "{v:?}");
}

#[test]
fn a_jerk_straight_up_never_empties_the_pan() {
    // The case: lift at 6 m/s and stop at 2 g. Before, boundary A went to −∞ and the
    // whole serving spilled over edge 0 in one step; now the rice flies ~1.8 m and lands back.
    let (height, _, _) = flick(6.0, 2.0, 2.0, 0.02);
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let dt = 1.0 / 120.0;
    let initial = sim.volumes().initial_m3;
    for k in 1..=(4.0 * 120.0) as usize {
        let before = sim.volumes();
        sim.step(dt, level(height(k as f64 * dt))).unwrap();
        let after = sim.volumes();
        assert!(after.closure_rel_error() < 1e-9);
        let lost = after.landed_m3() - before.landed_m3();
        assert!(lost < 0.05 * initial, "step {k} lost {lost} m³");
    }
    let v = sim.volumes();
    assert!(
        v.pan_m3 >= 0.95 * initial,
        "only {} of the serving back in the pan",
        v.pan_m3 / initial
    );
}

#[test]
fn weightless_or_lifted_rice_is_never_swallowed_by_boundary_a() {
    let pan = Container::round_pan();
    let l = Lattice::new(&pan, LatticeSpec::Ring { rings: 10 }).unwrap();
    let theta = 35f64.to_radians();
    let mut k = vec![0.0; l.len()];
    for force in [
        Vec3::new(0.0, 9.81, 0.0),    // the floor pulls away at 2 g
        Vec3::new(3.0, 0.5, 0.0),     // not pressing, sideways
        Vec3::new(1e-3, -1e-4, 2e-4), // near free fall: a tiny force with any direction
        Vec3::new(0.0, 0.0, 0.0),     // free fall
    ] {
        let a = boundary_a(&pan, force, theta);
        spill_boundary(&pan, &l, &a, theta, &mut k);
        assert!(
            k.iter().all(|&h| h >= pan.wall_height_m() - 1e-12),
            "{force:?}: the spill boundary dips below the rim"
        );
    }
}

#[test]
fn rice_crosses_the_rim_only_with_a_velocity_and_lands_outside() {
    // A sideways flick: up and towards +x, stopping hard, throws rice over the +x rim.
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let dt = 1.0 / 120.0;
    let (height, _, _) = flick(2.5, 1.5, 3.0, 0.02);
    for k in 1..=(3.0 * 120.0) as usize {
        let t = k as f64 * dt;
        // the pan moves up, the rice flies straight; then the pan is pulled back −x under it
        let x = if t > 0.6 {
            -0.4 * common::smoothstep((t - 0.6) / 0.3)
        } else {
            0.0
        };
        sim.step(
            dt,
            PanPose::new(Vec3::new(x, height(t), 0.0), Quat::IDENTITY),
        )
        .unwrap();
        assert!(sim.volumes().closure_rel_error() < 1e-9);
    }
    let v = sim.volumes();
    assert!(v.landed_m3() > 0.5 * v.initial_m3, "{v:?}");
}

/// Rice counts as tossed once it flew at least this high above its take-off, m (as
/// `chahan toss` counts it).
const TOSSED_MIN_HEIGHT_M: f64 = 0.005;

/// The shipped chef's toss at `hz` steps per second: (rice retained in the pan at the end as a
/// fraction of the serving, volume-weighted mean flight time of the rice tossed, s).
fn chef_toss_at(hz: f64) -> (f64, f64) {
    let path = format!(
        "{}/../../recordings/chef-toss.jsonl",
        env!("CARGO_MANIFEST_DIR")
    );
    let rec = chahan::recording::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let (mut tossed, mut time) = (0.0, 0.0);
    chahan::replay::replay(&mut sim, &rec, hz, |s, _| {
        for l in &s.airborne().landings {
            if l.apex_m >= TOSSED_MIN_HEIGHT_M {
                tossed += l.volume_m3;
                time += l.volume_m3 * l.flight_time_s;
            }
        }
        assert!(s.volumes().closure_rel_error() < 1e-9);
    })
    .unwrap();
    let v = sim.volumes();
    assert!(
        tossed > v.initial_m3,
        "{hz} Hz: the chef's toss tossed only {tossed} m³"
    );
    (v.pan_m3 / v.initial_m3, time / tossed)
}

#[test]
fn chef_toss_keeps_the_same_rice_and_flight_time_at_60_120_240_hz() {
    // The recording is sampled at 120 Hz and replayed by linear interpolation: at 240 Hz the
    // pan's motion between samples is piecewise linear, which must not read as a floor that
    // lets go at every sample (the take-off's differences span a fixed time) nor as a floor
    // that catches the rice between samples (the landing's slop covers the chord's sag).
    let (kept, flight) = chef_toss_at(120.0);
    eprintln!("120 Hz: retained {kept:.4}, flight {flight:.4} s");
    assert!(flight > 0.05, "flight {flight} s");
    for hz in [60.0, 240.0] {
        let (k, f) = chef_toss_at(hz);
        eprintln!("{hz} Hz: retained {k:.4}, flight {f:.4} s");
        assert!(
            (k / kept - 1.0).abs() <= 0.05,
            "{hz} Hz retained {k} vs {kept}"
        );
        assert!(
            (f / flight - 1.0).abs() <= 0.05,
            "{hz} Hz flight {f} s vs {flight} s"
        );
    }
}
