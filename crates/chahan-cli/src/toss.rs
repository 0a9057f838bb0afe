//! `chahan toss`: the chef's toss (Ko & Hu 2020) through the model, reported per toss by the
//! three metrics Ko & Hu rank wok kinematics by — the fraction of rice tossed, its flight height
//! and its angular displacement (how far it is carried over, i.e. mixed) — plus rice lost.
//!
//! [`measure`] is the one loop; the bench can call it with a callback around each step to
//! time steps while rice flies against steps at rest.

use chahan::replay;
use chahan::{SimConfig, Simulation};

use crate::args::{number_in, CliError, ModelArgs};
use crate::recordings::{chef_toss, egg_on_one_side, ChefToss};
use crate::ModelOptions;
use chahan::IngredientSpec;

/// Tosses the rice with Ko & Hu's two-link kinematics (translation along world x, rotation of
/// the front about world z lagging it by a phase; period 0.3 s) and reports per toss: the
/// fraction of the serving tossed (landed back after flying at least 5 mm high), its mean
/// flight height, its mean angular displacement (carry-over along x as an angle on Ko & Hu's
/// 39 cm wok), and the rice lost to the plate and counter.
#[derive(clap::Args)]
pub struct TossArgs {
    /// toss frequency, Hz [default: 3.333, period 0.3 s]
    #[arg(long, value_name = "HZ", value_parser = number_in(0.5, 10.0))]
    frequency: Option<f64>,
    /// lag of the rotation behind the translation, rad [default: 1.396, 80°]
    #[arg(long, value_name = "RAD", value_parser = number_in(0.0, std::f64::consts::TAU))]
    phase_lag: Option<f64>,
    /// translation amplitude, m [default: 0.05]
    #[arg(long, value_name = "M", value_parser = number_in(0.0, 0.3))]
    translation: Option<f64>,
    /// lift amplitude of the floor centre, m [default: 0.03]
    #[arg(long, value_name = "M", value_parser = number_in(0.0, 0.2))]
    lift: Option<f64>,
    /// rotation amplitude, front up, rad [default: 0.262, 15°]
    #[arg(long, value_name = "RAD", value_parser = number_in(0.0, 1.0))]
    rotation: Option<f64>,
    /// number of tosses [default: 6]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100))]
    tosses: Option<u32>,
    /// simulation steps per second
    #[arg(long, value_name = "HZ", default_value_t = 120.0, value_parser = number_in(30.0, 1000.0))]
    hz: f64,
    /// sweep the phase lag (0..180°) and the frequency (2..5 Hz) instead
    #[arg(long)]
    sweep: bool,
    #[command(flatten)]
    model: ModelArgs,
    /// print one JSON object
    #[arg(long)]
    json: bool,
}

/// Rice counts as tossed once it flew at least this high above its take-off, m.
pub const TOSSED_MIN_HEIGHT_M: f64 = 0.005;
/// Radius of curvature of Ko & Hu's wok (39 cm across, 13 cm deep: R = (r² + d²)/2d), m: the
/// carry-over along the floor is reported as an angle on it, comparable with theirs.
pub const KO_HU_WOK_RADIUS_M: f64 = (0.195 * 0.195 + 0.13 * 0.13) / (2.0 * 0.13);

/// One toss (one period of the motion).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Toss {
    pub index: u32,
    /// Fraction of the serving that landed back in the pan during this period after flying at
    /// least [`TOSSED_MIN_HEIGHT_M`].
    pub fraction_tossed: f64,
    /// Volume-weighted mean apex above take-off of that rice, m.
    pub flight_height_m: f64,
    /// Volume-weighted mean flight time of that rice, s.
    pub flight_time_s: f64,
    /// Volume-weighted mean |carry-over along x| as an angle on Ko & Hu's wok, rad.
    pub angular_displacement_rad: f64,
    /// Fraction of the serving that reached the plate or counter during this period.
    pub fraction_lost: f64,
    /// The Lacey index of the egg laid on one side (`recordings::egg_on_one_side`) over the
    /// pan's rice at the end of this period, when the run mixes one in.
    pub lacey_egg: Option<f64>,
}

/// A whole run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TossReport {
    pub kinematics: Option<ChefTossSummary>,
    pub tosses: Vec<Toss>,
    pub retained_fraction: f64,
    pub worst_closure: f64,
    pub steps: u64,
    /// The egg's Lacey index before the first toss, when the run mixes one in.
    pub lacey_egg_start: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChefTossSummary {
    pub frequency_hz: f64,
    pub phase_lag_rad: f64,
}

/// Runs the chef's toss `k` at `hz` on a fresh simulation of `config`, calling `around_step`
/// with the simulation after each step (the bench times steps with it: `sim.volumes().air_m3 > 0`
/// tells a step with rice in flight).
pub fn measure(
    config: &SimConfig,
    k: &ChefToss,
    hz: f64,
    egg: Option<&IngredientSpec>,
    mut around_step: impl FnMut(&Simulation),
) -> Result<TossReport, String> {
    let mut sim = Simulation::new(config.clone()).map_err(|e| e.to_string())?;
    let mut recording = chef_toss(k);
    let mut lacey_egg_start = None;
    if let Some(egg) = egg {
        // Laid now (the replay would lay it too, but the serving is read first).
        sim.lay_ingredient(&egg.name, egg.volume_m3, egg.at_m, egg.radius_m)
            .map_err(|e| e.to_string())?;
        lacey_egg_start = sim.ingredient_report()[0].lacey_pan;
        recording.scene = None;
    }
    let serving = sim.volumes().initial_m3;
    let period = k.period_s();
    let n = k.tosses as usize + 1; // the last bin takes the landings after the motion ends
    let mut tosses: Vec<Toss> = (0..n)
        .map(|i| Toss {
            index: i as u32 + 1,
            ..Default::default()
        })
        .collect();
    let mut sums = vec![[0.0f64; 3]; n]; // Σ V·h, Σ V·t, Σ V·angle
    let mut worst = 0.0f64;
    let mut landed_before = 0.0;
    let steps = replay::replay(&mut sim, &recording, hz, |sim, _| {
        let bin = (((sim.time_s() - k.start_s()) / period).max(0.0) as usize).min(n - 1);
        for l in &sim.airborne().landings {
            if l.apex_m >= TOSSED_MIN_HEIGHT_M {
                let carried = (l.landing_local_m[0] - l.launch_local_m[0]).abs();
                tosses[bin].fraction_tossed += l.volume_m3;
                sums[bin][0] += l.volume_m3 * l.apex_m;
                sums[bin][1] += l.volume_m3 * l.flight_time_s;
                sums[bin][2] += l.volume_m3 * carried / KO_HU_WOK_RADIUS_M;
            }
        }
        if egg.is_some() {
            tosses[bin].lacey_egg = sim.ingredient_report()[0].lacey_pan;
        }
        let v = sim.volumes();
        tosses[bin].fraction_lost += v.landed_m3() - landed_before;
        landed_before = v.landed_m3();
        worst = worst.max(v.closure_rel_error());
        around_step(sim);
    })
    .map_err(|e| e.to_string())?;
    for (t, s) in tosses.iter_mut().zip(&sums) {
        if t.fraction_tossed > 0.0 {
            t.flight_height_m = s[0] / t.fraction_tossed;
            t.flight_time_s = s[1] / t.fraction_tossed;
            t.angular_displacement_rad = s[2] / t.fraction_tossed;
        }
        t.fraction_tossed /= serving;
        t.fraction_lost /= serving;
    }
    Ok(TossReport {
        kinematics: Some(ChefTossSummary {
            frequency_hz: k.frequency_hz,
            phase_lag_rad: k.phase_lag_rad,
        }),
        tosses,
        retained_fraction: sim.volumes().pan_m3 / serving,
        worst_closure: worst,
        steps,
        lacey_egg_start,
    })
}

/// Mean over the tosses of the steady part (the 2nd to the last full toss).
pub fn steady_mean(r: &TossReport) -> Toss {
    let full = r.tosses.len().saturating_sub(1);
    let body: Vec<&Toss> = r.tosses.iter().take(full).skip(1).collect();
    let n = body.len().max(1) as f64;
    let mut m = Toss::default();
    for t in body {
        m.fraction_tossed += t.fraction_tossed / n;
        m.flight_height_m += t.flight_height_m / n;
        m.flight_time_s += t.flight_time_s / n;
        m.angular_displacement_rad += t.angular_displacement_rad / n;
        m.fraction_lost += t.fraction_lost / n;
    }
    m
}

pub fn command(a: TossArgs) -> Result<(), CliError> {
    let mut k = ChefToss::default();
    if let Some(v) = a.frequency {
        k.frequency_hz = v;
    }
    if let Some(v) = a.phase_lag {
        k.phase_lag_rad = v;
    }
    if let Some(v) = a.translation {
        k.translation_m = v;
    }
    if let Some(v) = a.lift {
        k.lift_m = v;
    }
    if let Some(v) = a.rotation {
        k.rotation_rad = v;
    }
    if let Some(v) = a.tosses {
        k.tosses = v;
    }
    let (hz, sweep, json) = (a.hz, a.sweep, a.json);
    let model = ModelOptions::new(&a.model);
    // Egg laid on the near half is mixed in by the tosses: its Lacey index per toss.
    let egg = egg_on_one_side();
    let run =
        |k: &ChefToss| measure(&model.config, k, hz, Some(&egg), |_| {}).map_err(CliError::Failed);
    if sweep {
        let mut rows = Vec::new();
        for lag_deg in [0.0, 30.0, 60.0, 80.0, 90.0, 120.0, 150.0, 180.0] {
            let kk = ChefToss {
                phase_lag_rad: f64::to_radians(lag_deg),
                ..k
            };
            rows.push(("phase_lag_deg", lag_deg, run(&kk)?));
        }
        for f in [2.0, 2.5, 3.0, 1.0 / 0.3, 4.0, 4.5, 5.0] {
            let kk = ChefToss {
                frequency_hz: f,
                ..k
            };
            rows.push(("frequency_hz", f, run(&kk)?));
        }
        if json {
            let items: Vec<serde_json::Value> = rows
                .iter()
                .map(|(what, value, r)| {
                    let m = steady_mean(r);
                    serde_json::json!({
                        "vary": what, "value": value,
                        "fraction_tossed": m.fraction_tossed,
                        "flight_height_m": m.flight_height_m,
                        "flight_time_s": m.flight_time_s,
                        "angular_displacement_rad": m.angular_displacement_rad,
                        "fraction_lost_per_toss": m.fraction_lost,
                        "retained_fraction": r.retained_fraction,
                        "worst_closure": r.worst_closure,
                        "lacey_egg_start": r.lacey_egg_start,
                        "lacey_egg_after_first_toss": r.tosses.first().and_then(|t| t.lacey_egg),
                        "lacey_egg_end": r.tosses.last().and_then(|t| t.lacey_egg),
                    })
                })
                .collect();
            println!("{}", serde_json::json!({ "sweep": items }));
        } else {
            println!("vary            value   tossed/toss  height m  flight s  angle °  lost/toss  retained  Lacey egg: 1st toss  end");
            for (what, value, r) in &rows {
                let m = steady_mean(r);
                let lacey = |m: Option<f64>| m.map_or("—".into(), |m| format!("{m:.3}"));
                println!(
                    "{what:<14} {value:7.3}   {:9.3}  {:8.4}  {:8.4}  {:7.2}  {:9.4}  {:8.4}  {:>19}  {:>5}",
                    m.fraction_tossed,
                    m.flight_height_m,
                    m.flight_time_s,
                    m.angular_displacement_rad.to_degrees(),
                    m.fraction_lost,
                    r.retained_fraction,
                    lacey(r.tosses.first().and_then(|t| t.lacey_egg)),
                    lacey(r.tosses.last().and_then(|t| t.lacey_egg)),
                );
            }
        }
        return Ok(());
    }
    let r = run(&k)?;
    if json {
        let tosses: Vec<serde_json::Value> = r
            .tosses
            .iter()
            .map(|t| {
                serde_json::json!({
                    "toss": t.index,
                    "fraction_tossed": t.fraction_tossed,
                    "flight_height_m": t.flight_height_m,
                    "flight_time_s": t.flight_time_s,
                    "angular_displacement_rad": t.angular_displacement_rad,
                    "fraction_lost": t.fraction_lost,
                    "lacey_egg": t.lacey_egg,
                })
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({
                "frequency_hz": k.frequency_hz,
                "phase_lag_rad": k.phase_lag_rad,
                "hz": hz,
                "steps": r.steps,
                "tosses": tosses,
                "retained_fraction": r.retained_fraction,
                "worst_closure": r.worst_closure,
                "lacey_egg_start": r.lacey_egg_start,
            })
        );
    } else {
        println!(
            "chef's toss: {:.3} Hz, phase lag {:.1}°, {} tosses, {hz} Hz steps",
            k.frequency_hz,
            k.phase_lag_rad.to_degrees(),
            k.tosses
        );
        println!(
            "egg laid on the near half: Lacey index {} before the first toss",
            r.lacey_egg_start.map_or("—".into(), |m| format!("{m:.3}"))
        );
        println!("toss  tossed  height m  flight s  angle °  lost    Lacey egg");
        for t in &r.tosses {
            println!(
                "{:4}  {:6.3}  {:8.4}  {:8.4}  {:7.2}  {:.4}  {}",
                t.index,
                t.fraction_tossed,
                t.flight_height_m,
                t.flight_time_s,
                t.angular_displacement_rad.to_degrees(),
                t.fraction_lost,
                t.lacey_egg.map_or("—".into(), |m| format!("{m:.3}"))
            );
        }
        println!(
            "retained {:.4} of the serving; worst closure {:.1e}",
            r.retained_fraction, r.worst_closure
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chef_toss_throws_rice_up_and_catches_it() {
        let r = measure(
            &SimConfig::default(),
            &ChefToss::default(),
            120.0,
            None,
            |_| {},
        )
        .unwrap();
        let m = steady_mean(&r);
        assert!(m.fraction_tossed > 0.2, "{m:?}");
        assert!(m.flight_height_m > TOSSED_MIN_HEIGHT_M, "{m:?}");
        assert!(r.retained_fraction > 0.99, "{r:?}");
        assert!(r.worst_closure < 1e-9);
    }

    #[test]
    fn chef_toss_keeps_the_same_rice_at_60_120_240_hz() {
        let kept: Vec<f64> = [60.0, 120.0, 240.0]
            .iter()
            .map(|&hz| {
                measure(
                    &SimConfig::default(),
                    &ChefToss::default(),
                    hz,
                    None,
                    |_| {},
                )
                .unwrap()
                .retained_fraction
            })
            .collect();
        for k in &kept {
            assert!((k / kept[1] - 1.0).abs() <= 0.05, "{kept:?}");
        }
    }
}
