//! `chahan bench`'s still pan (issue 20, item 3): a pan held level and still after its rice
//! has settled, stepped for a simulated hour at 120 Hz, per lattice size. A sleeping pan does
//! nothing per point — no take-off scan (the floor presses everywhere: a bound over the
//! lattice's box), no airborne scan, no copy of the heights — so its step should cost the
//! same at 331 points as at 50 311. The mean and the slowest step are given, and the ratio of
//! the largest lattice's mean to the smallest's (1 for a step that is O(1)).

use std::time::Instant;

use chahan::{LatticeSpec, PanPose, Quat, SimConfig, Simulation, Vec3};
use serde_json::{json, Value};

/// Step rate, Hz.
const HZ: f64 = 120.0;
/// At most this many steps for the serving to settle and the pan to fall asleep.
const SETTLE_STEPS: usize = 6000;
/// A simulated hour at [`HZ`] (a minute with `--quick`).
const HOUR_STEPS: usize = 3600 * 120;

/// One lattice size's still pan.
#[derive(Clone, Copy, Debug)]
pub struct StillPan {
    pub rings: u32,
    pub points: usize,
    pub steps: usize,
    pub mean_s: f64,
    pub max_s: f64,
    /// Whether the pan slept through every timed step.
    pub slept: bool,
}

/// The still pan on `rings` rings, `steps` steps after it fell asleep.
pub fn measure(rings: u32, steps: usize) -> StillPan {
    let mut sim = Simulation::new(SimConfig {
        lattice: LatticeSpec::Ring { rings },
        ..SimConfig::default()
    })
    .expect("the default scene builds");
    let rest = PanPose::new(Vec3::ZERO, Quat::IDENTITY);
    sim.teleport(rest).expect("rest pose");
    for _ in 0..SETTLE_STEPS {
        sim.step(1.0 / HZ, rest).expect("steps");
        if sim.is_asleep() {
            break;
        }
    }
    let (mut slept, mut max_s) = (true, 0.0f64);
    let start = Instant::now();
    let mut last = start;
    for _ in 0..steps {
        sim.step(1.0 / HZ, rest).expect("steps");
        slept &= sim.is_asleep();
        let now = Instant::now();
        max_s = max_s.max((now - last).as_secs_f64());
        last = now;
    }
    StillPan {
        rings,
        points: sim.pan().lattice.len(),
        steps,
        mean_s: (last - start).as_secs_f64() / steps.max(1) as f64,
        max_s,
        slept,
    }
}

/// The still pan on every size of `rings`, an hour each (a minute with `quick`).
pub fn rows(rings: &[u32], quick: bool) -> Vec<StillPan> {
    let steps = if quick { HOUR_STEPS / 60 } else { HOUR_STEPS };
    rings.iter().map(|&r| measure(r, steps)).collect()
}

fn growth(rows: &[StillPan]) -> f64 {
    match (rows.first(), rows.last()) {
        (Some(a), Some(b)) if a.mean_s > 0.0 => b.mean_s / a.mean_s,
        _ => f64::NAN,
    }
}

pub fn print(rows: &[StillPan]) {
    println!();
    println!("a still pan (level, settled, asleep; 120 Hz): µs per step, mean and slowest");
    println!(
        " {:>5} {:>6}  {:>8} {:>9} {:>9}  {:>6}",
        "rings", "points", "steps", "mean µs", "max µs", "asleep"
    );
    for r in rows {
        println!(
            " {:>5} {:>6}  {:>8} {:>9.3} {:>9.1}  {:>6}",
            r.rings,
            r.points,
            r.steps,
            r.mean_s * 1e6,
            r.max_s * 1e6,
            if r.slept { "yes" } else { "NO" }
        );
    }
    println!("  largest ÷ smallest lattice's mean: {:.2}", growth(rows));
}

pub fn to_json(rows: &[StillPan]) -> Value {
    json!({
        "kind": "still_pan",
        "hz": HZ,
        "largest_over_smallest": growth(rows),
        "rows": rows.iter().map(|r| json!({
            "rings": r.rings,
            "points": r.points,
            "steps": r.steps,
            "mean_step_us": r.mean_s * 1e6,
            "max_step_us": r.max_s * 1e6,
            "asleep": r.slept,
        })).collect::<Vec<_>>(),
    })
}
