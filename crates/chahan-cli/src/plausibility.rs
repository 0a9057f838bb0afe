//! `chahan plausibility`: what the thesis asked people (is it natural?), asked of physics —
//! the tilt at which resting rice starts to slide against `atan(μ_s)`, and the time it takes
//! to cross the pan at a fixed tilt against a block sliding with kinetic friction, and how
//! far it goes against the geometry of rice at rest against the far wall.

use std::path::PathBuf;

use chahan::{PanPose, Quat, Simulation, Vec3};

use crate::args::{number_in, CliError, ModelArgs};
use crate::{plot, ModelOptions};

/// Slide onset against atan(μ_s); crossing time against a sliding block; travel against
/// the rest states at the far wall
///
/// 1. Tilts the level pan slowly (1°/s) and reports the tilt at which the rice starts to
///    slide, next to atan(μ_s).
/// 2. Heaps the rice against the −x wall, tilts the pan towards +x in 0.25 s and holds 8 s;
///    reports the time the centroid takes to cover 90 % of its travel, next to a block
///    released at the same tilt with kinetic friction μ_k over the same distance (a check of
///    speed), and the travel next to where the centroid would end if the serving came to rest
///    against the +x wall with its surface at the angle of repose θ below the horizontal
///    ("at −θ", the most spread rest; past θ only), level ("level", as a liquid would), or at
///    θ above the horizontal ("at θ", the most piled): geometry of the pan, the serving and
///    the tilt alone, not the model (a check of distance; the rim is ignored). A group that
///    slides all the way to the wall and piles there ends between "at −θ" (or "level" below
///    θ, where a sliding layer cannot rest spread up the floor) and "at θ".
#[derive(clap::Args)]
pub struct PlausibilityArgs {
    /// tilts for the crossing, degrees
    #[arg(long,
        allow_negative_numbers = true, value_name = "DEG,DEG,...", value_delimiter = ',', default_value = "25,30,40,50", value_parser = number_in(1.0, 80.0))]
    tilts: Vec<f64>,
    #[command(flatten)]
    model: ModelArgs,
    /// crossing time against tilt, model and block (.png or .svg)
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// one JSON object
    #[arg(long)]
    json: bool,
}

fn tilt_pose(deg: f64) -> PanPose {
    PanPose::new(
        Vec3::new(0.0, 0.15, 0.0),
        Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -deg.to_radians()),
    )
}

const HZ: f64 = 120.0;

pub fn command(a: PlausibilityArgs) -> Result<(), CliError> {
    let model = ModelOptions::new(&a.model);
    let (tilts, plot_path, json) = (a.tilts, a.plot, a.json);
    let p = &model.config.params;
    let friction_deg = p.mu_static.atan().to_degrees();
    let onset = slide_onset(&model)?;
    let mut rows = Vec::new();
    for &deg in &tilts {
        rows.push(crossing(&model, deg)?);
    }
    if let Some(path) = &plot_path {
        let m: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.model_s.map(|t| (r.tilt_deg, t)))
            .collect();
        let b: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.block_s.map(|t| (r.tilt_deg, t)))
            .collect();
        plot::Plot::new(
            "Time to cross the pan at a fixed tilt",
            "tilt (degrees)",
            "time for 90 % of the travel (s)",
        )
        .markers("model (centroid of the rice)", m, plot::PALETTE[0])
        .dashed("block with kinetic friction", b, plot::PALETTE[3])
        .write(path)
        .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    }
    if json {
        let list: Vec<_> = rows
            .iter()
            .map(|r| serde_json::json!({"tilt_deg": r.tilt_deg, "travel_m": r.travel_m, "model_time_s": r.model_s, "block_time_s": r.block_s, "block_to_level_rest_time_s": r.block_to_level_s, "level_rest_travel_m": r.level_travel_m, "repose_rest_travel_m": r.repose_travel_m, "spread_rest_travel_m": r.spread_travel_m}))
            .collect();
        println!(
            "{}",
            serde_json::json!({"slide_onset_deg": onset, "atan_mu_static_deg": friction_deg, "crossing": list})
        );
    } else {
        println!(
            "slide onset: {} (atan μ_s = {friction_deg:.2}°)",
            onset.map_or("never".to_string(), |d| format!("{d:.2}°"))
        );
        println!(
            "{:>8} {:>10} {:>12} {:>12} {:>10} {:>10} {:>10} {:>8} {:>13}",
            "tilt °",
            "travel m",
            "model s",
            "block s",
            "at −θ m",
            "level m",
            "at θ m",
            "÷ level",
            "block→level s"
        );
        let f = |t: Option<f64>| t.map_or("—".to_string(), |t| format!("{t:.3}"));
        for r in &rows {
            println!(
                "{:>8.1} {:>10.4} {:>12} {:>12} {:>10} {:>10.4} {:>10.4} {:>7.0}% {:>13}",
                r.tilt_deg,
                r.travel_m,
                f(r.model_s),
                f(r.block_s),
                r.spread_travel_m
                    .map_or("—".to_string(), |d| format!("{d:.4}")),
                r.level_travel_m,
                r.repose_travel_m,
                100.0 * r.travel_m / r.level_travel_m,
                f(r.block_to_level_s)
            );
        }
        if let Some(p) = &plot_path {
            println!("plot: {}", p.display());
        }
    }
    Ok(())
}

fn step(sim: &mut Simulation, deg: f64) -> Result<(), CliError> {
    sim.step(1.0 / HZ, tilt_pose(deg))
        .map(|_| ())
        .map_err(|e| CliError::Failed(e.to_string()))
}

fn centroid_x(sim: &Simulation) -> f64 {
    sim.pan_centroid_m()[0]
}

/// The tilt at which the centroid first moves by more than 1 mm, tilting at 1°/s.
fn slide_onset(model: &ModelOptions) -> Result<Option<f64>, CliError> {
    let mut sim = model.build()?;
    let x0 = centroid_x(&sim);
    for k in 1..=(60.0 * HZ) as usize {
        let deg = k as f64 / HZ;
        step(&mut sim, deg)?;
        if centroid_x(&sim) - x0 > 1e-3 {
            return Ok(Some(deg));
        }
    }
    Ok(None)
}

pub struct Crossing {
    pub tilt_deg: f64,
    pub travel_m: f64,
    pub model_s: Option<f64>,
    pub block_s: Option<f64>,
    /// The block's time over 90 % of the level rest's travel instead of the model's, s.
    pub block_to_level_s: Option<f64>,
    /// Travel of the centroid to the serving at rest against the +x wall with a level
    /// surface, m (geometry: [`rest_centroid_x`]).
    pub level_travel_m: f64,
    /// The same with the surface at θ above the horizontal, rising towards the wall, m.
    pub repose_travel_m: f64,
    /// The same with the surface at θ below the horizontal (the most spread rest, boundary
    /// A's slope of 3.6), m; only past the angle of repose, where that surface still rises
    /// towards the wall (below it the most spread rest is the rice staying where it is).
    pub spread_travel_m: Option<f64>,
}

/// The block is released at the ramp's midpoint in time (the ramp takes 0.25 s), s.
const BLOCK_RELEASE_S: f64 = 0.125;

/// Quadrature spacing of the rest states, m: 1 mm, a tenth of the lattice's spacing, so that
/// the reference does not share the model's lattice.
const REST_GRID_M: f64 = 0.001;

/// Steepest surface of a rest state, measured from the floor, rad (89°: a pile pressed into
/// the wall with a near-vertical face; 90° would put all rice on the wall line).
const STEEPEST_REST_RAD: f64 = 89.0 * core::f64::consts::PI / 180.0;

/// Centroid x (pan frame, m) of `volume_m3` of rice at rest against the container's +x side
/// with a plane surface at `angle_rad` from the floor, rising towards +x: depth
/// `max(0, (x − c) tan angle)`, `c` found by bisection so that the volume is the serving's.
/// A level surface on a floor tilted by β is `angle = β`; one at the angle of repose θ above
/// the horizontal, `β + θ`. Pure geometry (a 1 mm grid over the floor), not the model.
pub fn rest_centroid_x(container: &chahan::Container, volume_m3: f64, angle_rad: f64) -> f64 {
    let slope = angle_rad.min(STEEPEST_REST_RAD).tan();
    let r = container
        .vertices()
        .iter()
        .fold(0.0f64, |m, v| m.max(v[0].abs()).max(v[1].abs()));
    let n = (2.0 * r / REST_GRID_M).ceil() as i64;
    let mut xs = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (x, z) = (-r + i as f64 * REST_GRID_M, -r + j as f64 * REST_GRID_M);
            if container.contains(x, z) {
                xs.push(x);
            }
        }
    }
    let cell = REST_GRID_M * REST_GRID_M;
    let volume = |c: f64| xs.iter().map(|&x| ((x - c) * slope).max(0.0)).sum::<f64>() * cell;
    let (mut lo, mut hi) = (-r - volume_m3 / (slope * cell * xs.len() as f64) - r, r);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if volume(mid) > volume_m3 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let c = 0.5 * (lo + hi);
    let (mut v, mut m) = (0.0, 0.0);
    for &x in &xs {
        let f = ((x - c) * slope).max(0.0);
        v += f;
        m += f * x;
    }
    m / v
}

/// Rice heaped against the −x wall slides to the +x wall at a fixed tilt.
fn crossing(model: &ModelOptions, deg: f64) -> Result<Crossing, CliError> {
    let mut sim = model.build()?;
    let l = sim.pan().lattice.clone();
    let r = sim.pan().container.inradius_m();
    // A wedge against the −x wall over a third of the diameter, holding the serving.
    let shape: Vec<f64> = (0..l.len())
        .map(|i| (1.0 - (l.x[i] + r) / (0.66 * r)).max(0.0))
        .collect();
    let scale = sim.volumes().initial_m3 / (shape.iter().sum::<f64>() * l.cell_area_m2);
    sim.set_pan_heights(&shape.iter().map(|s| s * scale).collect::<Vec<_>>())
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let ramp = (0.25 * HZ) as usize;
    let hold = (8.0 * HZ) as usize;
    let mut xs = Vec::with_capacity(ramp + hold);
    for k in 1..=ramp + hold {
        let u = (k as f64 / ramp as f64).min(1.0);
        step(&mut sim, deg * u * u * (3.0 - 2.0 * u))?;
        xs.push(centroid_x(&sim));
    }
    let (x0, x1) = (xs[0], *xs.last().unwrap());
    // Where the serving would rest at the far wall, measured like the model's travel.
    let (beta, theta) = (deg.to_radians(), sim.config().params.repose_angle_rad);
    let volume = sim.volumes().initial_m3;
    let container = &sim.config().container;
    let level_travel_m = rest_centroid_x(container, volume, beta) - x0;
    let repose_travel_m = rest_centroid_x(container, volume, beta + theta) - x0;
    let spread_travel_m =
        (beta > theta).then(|| rest_centroid_x(container, volume, beta - theta) - x0);
    let travel = x1 - x0;
    let model_s = (travel > 0.005)
        .then(|| {
            xs.iter()
                .position(|&x| x - x0 >= 0.9 * travel)
                .map(|k| (k + 1) as f64 / HZ)
        })
        .flatten();
    // A block from rest: 0.9·d = ½ a t², a = g (sin β − μ_k cos β), released at the end of
    // the ramp (its midpoint in time, to compare like with like), over the model's travel
    // (speed) and over the level rest's (how long a block would take to the far wall).
    let p = &sim.config().params;
    let b = deg.to_radians();
    let accel = p.gravity_m_s2 * (b.sin() - p.mu_kinetic * b.cos());
    let slides = b.tan() > p.mu_static;
    let block_s = (slides && accel > 0.0 && travel > 0.005)
        .then(|| BLOCK_RELEASE_S + (2.0 * 0.9 * travel / accel).sqrt());
    let block_to_level_s = (slides && accel > 0.0)
        .then(|| BLOCK_RELEASE_S + (2.0 * 0.9 * level_travel_m / accel).sqrt());
    Ok(Crossing {
        tilt_deg: deg,
        travel_m: travel,
        model_s,
        block_s,
        block_to_level_s,
        level_travel_m,
        repose_travel_m,
        spread_travel_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square tray 0.30 m wide: a plane surface at 30° from the floor covering the +x side
    /// from `c` is a triangular prism, volume `tan 30° (0.15 − c)² / 2 · 0.30`, centroid
    /// `c + (0.15 − c) · 2/3`; for 0.5 L, `0.15 − c` = 0.0760 m, centroid 0.0993 m.
    #[test]
    fn rest_centroid_of_a_wedge_in_a_square_tray_is_two_thirds_of_the_way_to_the_wall() {
        let tray = chahan::Container::square_tray();
        let (v, s, w) = (0.0005, 30f64.to_radians().tan(), 0.30);
        let run = (2.0 * v / (s * w)).sqrt();
        let expected = 0.15 - run + run * 2.0 / 3.0;
        let x = rest_centroid_x(&tray, v, 30f64.to_radians());
        assert!(
            (x - expected).abs() < 2.0 * REST_GRID_M,
            "{x} vs {expected}"
        );
    }
}
