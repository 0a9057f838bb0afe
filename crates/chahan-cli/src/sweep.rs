//! `chahan sweep-tilt`: tilts the pan slowly and holds at each angle, reporting the fraction
//! of the rice retained next to the analytic maximum under `K = min(A, B)` (3.9) for rice at
//! its angle of repose in that tilted container.

use std::path::PathBuf;

use chahan::capacity_m3;
use chahan::{PanPose, Quat, Vec3};

use crate::args::{number_in, CliError, ModelArgs};
use crate::{plot, ModelOptions, Progress};

/// Tilt slowly; retained fraction against the analytic capacity
///
/// Tilts the pan (its +x side down) from --from to --to in --step increments at --rate,
/// holding --hold seconds at each angle, and prints the retained fraction next to the
/// analytic capacity of the tilted pan for rice at its angle of repose.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// first angle, degrees
    #[arg(long,
        allow_negative_numbers = true, value_name = "DEG", default_value_t = 0.0, value_parser = number_in(-90.0, 180.0))]
    from: f64,
    /// last angle, degrees
    #[arg(long,
        allow_negative_numbers = true, value_name = "DEG", default_value_t = 75.0, value_parser = number_in(-90.0, 180.0))]
    to: f64,
    /// increment between angles, degrees
    #[arg(long,
        allow_negative_numbers = true, value_name = "DEG", default_value_t = 5.0, value_parser = number_in(0.01, 90.0))]
    step: f64,
    /// tilting speed between angles, degrees per second
    #[arg(long,
        allow_negative_numbers = true, value_name = "DEG_PER_S", default_value_t = 5.0, value_parser = number_in(0.01, 1000.0))]
    rate: f64,
    /// time held at each angle, s
    #[arg(long,
        allow_negative_numbers = true, value_name = "S", default_value_t = 3.0, value_parser = number_in(0.0, 600.0))]
    hold: f64,
    /// simulation steps per second
    #[arg(long,
        allow_negative_numbers = true, value_name = "HZ", default_value_t = 120.0, value_parser = number_in(10.0, 10_000.0))]
    hz: f64,
    #[command(flatten)]
    model: ModelArgs,
    /// plot retained and analytic fractions against the tilt (.png or .svg)
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// one JSON object with a row per angle
    #[arg(long)]
    json: bool,
}

pub struct SweepRow {
    pub tilt_deg: f64,
    pub retained: f64,
    pub analytic_max: f64,
    pub in_air: f64,
}

pub fn command(a: SweepArgs) -> Result<(), CliError> {
    let model = ModelOptions::new(&a.model);
    let (from, to, step, rate, hold, hz) = (a.from, a.to, a.step, a.rate, a.hold, a.hz);
    let (plot_path, json) = (a.plot, a.json);
    if to < from {
        return Err(CliError::Usage(format!("--to {to} is below --from {from}")));
    }
    let rows = sweep(&model, from, to, step, rate, hold, hz)?;
    if let Some(path) = &plot_path {
        let retained: Vec<(f64, f64)> = rows.iter().map(|r| (r.tilt_deg, r.retained)).collect();
        let analytic: Vec<(f64, f64)> = rows.iter().map(|r| (r.tilt_deg, r.analytic_max)).collect();
        plot::Plot::new(
            "Rice retained in the tilted pan",
            "tilt (degrees)",
            "fraction of the serving",
        )
        .line("model (retained in the pan)", retained, plot::PALETTE[0])
        .dashed(
            "analytic maximum, K = min(A, B)",
            analytic,
            plot::PALETTE[3],
        )
        .write(path)
        .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    }
    if json {
        let list: Vec<_> = rows
            .iter()
            .map(|r| serde_json::json!({"tilt_deg": r.tilt_deg, "retained_fraction": r.retained, "analytic_max_fraction": r.analytic_max, "in_air_fraction": r.in_air}))
            .collect();
        let c = &model.config;
        println!(
            "{}",
            serde_json::json!({"lattice_points": chahan::Lattice::new(&c.container, c.lattice).map(|l| l.len()).unwrap_or(0), "repose_deg": c.params.repose_angle_rad.to_degrees(), "volume_m3": c.volume_m3, "rows": list})
        );
    } else {
        println!(
            "{:>8} {:>10} {:>16} {:>8}",
            "tilt °", "retained", "analytic max", "in air"
        );
        for r in &rows {
            println!(
                "{:>8.1} {:>10.4} {:>16.4} {:>8.4}",
                r.tilt_deg, r.retained, r.analytic_max, r.in_air
            );
        }
        if let Some(p) = &plot_path {
            println!("plot: {}", p.display());
        }
    }
    Ok(())
}

fn tilt_pose(deg: f64) -> PanPose {
    PanPose::new(
        Vec3::new(0.0, 0.15, 0.0),
        Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -deg.to_radians()),
    )
}

/// Runs the sweep; each row is read at the end of the hold.
pub fn sweep(
    model: &ModelOptions,
    from: f64,
    to: f64,
    step: f64,
    rate: f64,
    hold: f64,
    hz: f64,
) -> Result<Vec<SweepRow>, CliError> {
    let mut sim = model.build()?;
    let dt = 1.0 / hz;
    let theta = sim.config().params.repose_angle_rad;
    let container = sim.config().container.clone();
    sim.teleport(tilt_pose(from))
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let angles: Vec<f64> = (0..)
        .map(|k| from + step * k as f64)
        .take_while(|&a| a <= to + 1e-9)
        .collect();
    let mut progress = Progress::new("sweep", angles.len() as u64);
    let mut rows = Vec::new();
    let mut current = from;
    for (k, &target) in angles.iter().enumerate() {
        // Tilt at `rate` with a smoothstep so the angular acceleration stays finite.
        let ramp = ((target - current).abs() / rate).max(0.0);
        let ramp_steps = (ramp * hz).ceil() as u64;
        for s in 1..=ramp_steps {
            let u = s as f64 / ramp_steps as f64;
            let eased = u * u * (3.0 - 2.0 * u);
            sim.step(dt, tilt_pose(current + (target - current) * eased))
                .map_err(|e| CliError::Failed(e.to_string()))?;
        }
        for _ in 0..(hold * hz).round() as u64 {
            sim.step(dt, tilt_pose(target))
                .map_err(|e| CliError::Failed(e.to_string()))?;
        }
        current = target;
        let v = sim.volumes();
        let cap = capacity_m3(&container, theta, target.to_radians(), 0.001);
        rows.push(SweepRow {
            tilt_deg: target,
            retained: v.pan_m3 / v.initial_m3,
            analytic_max: (cap / v.initial_m3).min(1.0),
            in_air: v.air_m3 / v.initial_m3,
        });
        progress.update(k as u64 + 1);
    }
    progress.finish();
    Ok(rows)
}
