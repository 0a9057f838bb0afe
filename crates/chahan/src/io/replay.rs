//! Replaying a recording: the one loop the CLI, the WebAssembly module and the tests share,
//! so that a seed and a recording give the same bits on every target.

use crate::base::report::StepError;
use crate::io::recorded_scene::IngredientSpec;
use crate::io::recording::Recording;
use crate::simulation::Simulation;

/// Number of fixed steps of `1/hz` that cover the recording.
pub fn step_count(recording: &Recording, hz: f64) -> u64 {
    libm::ceil(recording.duration_s() * hz - 1e-9).max(0.0) as u64
}

/// Puts the pan at the recording's first pose (and the tool, if it has one), lays the scene's
/// ingredients, then steps at `hz` through the recording (pouring the scene's timed
/// ingredients in at their times), calling `after_step` after every step. Returns the number
/// of steps.
pub fn replay(
    sim: &mut Simulation,
    recording: &Recording,
    hz: f64,
    mut after_step: impl FnMut(&Simulation, u64),
) -> Result<u64, StepError> {
    if !hz.is_finite() || !(1.0..=10_000.0).contains(&hz) {
        return Err(StepError::TimeStep(if hz.is_finite() && hz > 0.0 {
            1.0 / hz
        } else {
            f64::NAN
        }));
    }
    sim.teleport(recording.pose_at(0.0))?;
    // A recording with a tool (version 2) puts it in the second hand.
    if let (Some(kind), Some(pose)) = (recording.tool, recording.tool_pose_at(0.0)) {
        sim.set_tool(Some(kind), pose)?;
    }
    // The scene's heat and ingredients: on and laid now, or set and poured at their times.
    scene_due(sim, recording, 0, hz)?;
    let dt = 1.0 / hz;
    let steps = step_count(recording, hz);
    for k in 1..=steps {
        scene_due(sim, recording, k, hz)?;
        if let Some(tool) = recording.tool_pose_at(k as f64 * dt) {
            sim.set_tool_pose(tool)?;
        }
        sim.step(dt, recording.pose_at(k as f64 * dt))?;
        after_step(sim, k);
    }
    Ok(steps)
}

/// What of the recording's scene is due before step `k` (of `1/hz` s) of its replay: with
/// `k = 0`, before the first step, the heat turned on and the ingredients laid on the rice at
/// the start; with `k ≥ 1`, the burner settings and the pours timed within that step's start
/// (something timed at T happens with the first step that starts at or after T:
/// `(k − 2)/hz < T ≤ (k − 1)/hz`, to 1e-12 s; pours before burner settings, each in the order
/// of their times). Every loop that steps through a recording (here, the C ABI's callers)
/// calls it before each step, so the scene is applied the same way everywhere.
pub fn scene_due(
    sim: &mut Simulation,
    recording: &Recording,
    k: u64,
    hz: f64,
) -> Result<(), StepError> {
    let Some(scene) = &recording.scene else {
        return Ok(());
    };
    if k == 0 {
        if let Some(heat) = &scene.heat {
            sim.enable_heat(heat.settings())?;
        }
        for g in scene.ingredients.iter().filter(|g| g.time_s.is_none()) {
            sim.lay_ingredient(&g.name, g.volume_m3, g.at_m, g.radius_m)?;
        }
        return Ok(());
    }
    let dt = 1.0 / hz;
    const SLACK_S: f64 = 1e-12;
    let start = (k - 1) as f64 * dt + SLACK_S;
    let before = if k >= 2 {
        (k - 2) as f64 * dt + SLACK_S
    } else {
        f64::NEG_INFINITY
    };
    // In the order of their times (the scene's order among equal times).
    let mut due: Vec<&IngredientSpec> = scene
        .ingredients
        .iter()
        .filter(|g| g.time_s.is_some_and(|t| t > before && t <= start))
        .collect();
    due.sort_by(|a, b| {
        a.time_s
            .partial_cmp(&b.time_s)
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    for g in due {
        sim.add_ingredient(&g.name, g.volume_m3, g.at_m, g.radius_m)?;
    }
    if let Some(heat) = &scene.heat {
        let mut changes: Vec<(f64, f64)> = heat
            .burner_changes
            .iter()
            .copied()
            .filter(|&(t, _)| t > before && t <= start)
            .collect();
        changes.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, w) in changes {
            sim.set_burner(w)?;
        }
    }
    Ok(())
}

/// Where spilled rice crossed the rim, gathered over a run (issue 8): the length of rim that
/// holds the middle 90 % of the spilled volume's crossing points.
#[derive(Clone, Debug, Default)]
pub struct RimSpread {
    /// (angle of the crossing point about the floor's centre, rad; volume, m³).
    crossings: Vec<(f64, f64)>,
}

impl RimSpread {
    /// Adds the crossings of the step the simulation just took.
    pub fn add(&mut self, sim: &Simulation) {
        let [cx, cz] = sim.pan().container.centre();
        for &[x, z, v] in &sim.free_fall().crossings {
            self.crossings.push((libm::atan2(z - cz, x - cx), v));
        }
    }

    /// Rim length holding the middle 90 % (5 % … 95 %) of the crossed volume, m: the angles
    /// are unwrapped about the volume-weighted mean direction, and the angular spread is
    /// turned into length with the rim's mean radius (`perimeter / 2π`). 0 if nothing spilled.
    pub fn spread_m(&self, perimeter_m: f64) -> f64 {
        let total: f64 = self.crossings.iter().map(|c| c.1).sum();
        if total <= 0.0 {
            return 0.0;
        }
        let (sx, sz) = self.crossings.iter().fold((0.0, 0.0), |(sx, sz), &(a, v)| {
            (sx + v * libm::cos(a), sz + v * libm::sin(a))
        });
        let mean = libm::atan2(sz, sx);
        let pi = core::f64::consts::PI;
        let mut rel: Vec<(f64, f64)> = self
            .crossings
            .iter()
            .map(|&(a, v)| {
                let mut d = a - mean;
                while d > pi {
                    d -= 2.0 * pi;
                }
                while d <= -pi {
                    d += 2.0 * pi;
                }
                (d, v)
            })
            .collect();
        rel.sort_by(|p, q| p.0.total_cmp(&q.0));
        let quantile = |f: f64| {
            let mut acc = 0.0;
            for &(d, v) in &rel {
                acc += v;
                if acc >= f * total {
                    return d;
                }
            }
            rel[rel.len() - 1].0
        };
        (quantile(0.95) - quantile(0.05)) * perimeter_m / (2.0 * pi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::math::{Quat, Vec3};
    use crate::motion::pose::PanPose;
    use crate::simulation::SimConfig;

    /// Crossings spread evenly over ±10° of a rim of radius 0.1 m (and across the ±180°
    /// seam, where the unwrapping matters: the angles as `add` gives them, in (−180°, 180°],
    /// about a mean on either side of the seam): the middle 90 % cover 18° of arc.
    #[test]
    fn rim_spread_is_the_arc_of_the_middle_ninety_percent() {
        let r = 0.1;
        let perimeter = 2.0 * core::f64::consts::PI * r;
        for centre_deg in [0.0, 175.0, 185.0] {
            let mut rim = RimSpread::default();
            for k in 0..=2000 {
                let deg: f64 = centre_deg - 10.0 + 20.0 * k as f64 / 2000.0;
                let (s, c) = libm::sincos(deg.to_radians());
                rim.crossings.push((libm::atan2(s, c), 1e-6));
            }
            let arc = 18f64.to_radians() * r;
            let got = rim.spread_m(perimeter);
            assert!((got - arc).abs() < 1e-3 * arc, "{got} vs {arc}");
        }
        assert_eq!(RimSpread::default().spread_m(perimeter), 0.0);
    }

    /// `replay` steps `⌈duration · hz⌉` times by `1/hz`, and step `k` puts the pan where the
    /// recording is at `k/hz`: here a tilt about z at 0.5 rad/s, sampled at 60 Hz and
    /// stepped at 120 Hz (so every other step falls between two samples), whose angle at
    /// time t is 0.5 t.
    #[test]
    fn replay_steps_through_the_recording_at_one_over_hz_with_the_recorded_pose() {
        let rec = Recording::from_fn("tilt", 60.0, 1.0, |t| {
            PanPose::new(
                Vec3::new(0.0, 0.15, 0.0),
                Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -0.5 * t),
            )
        });
        let mut sim = Simulation::new(SimConfig::default()).unwrap();
        let mut seen = Vec::new();
        let n = replay(&mut sim, &rec, 120.0, |s, k| {
            let t = k as f64 / 120.0;
            assert_eq!(s.step_count(), k);
            assert!(
                (s.time_s() - t).abs() < 1e-12,
                "step {k} at {} s",
                s.time_s()
            );
            let pose = s.motion().pose;
            // The floor normal (pan-local y) tipped by 0.5 t towards +x.
            let up = pose.orientation.rotate(Vec3::new(0.0, 1.0, 0.0));
            let angle = libm::atan2(up.x, up.y);
            assert!(
                (angle - 0.5 * t).abs() < 1e-6,
                "step {k}: {angle} rad, not {}",
                0.5 * t
            );
            assert!((pose.position_m - Vec3::new(0.0, 0.15, 0.0)).length() < 1e-15);
            seen.push(k);
        })
        .unwrap();
        assert_eq!(n, 120);
        assert_eq!(seen, (1..=120).collect::<Vec<u64>>());
        // A duration that is not a whole number of steps is covered by one step more.
        let longer = Recording::from_fn("tilt", 200.0, 1.005, |_| PanPose::default());
        assert_eq!(step_count(&longer, 120.0), 121);
        assert_eq!(step_count(&rec, 120.0), 120);
    }
}
