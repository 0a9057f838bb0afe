//! The benchmark workload, shared by the criterion benches (`benches/step.rs`) and by
//! `chahan bench` (which includes this file by path), so that both time the same thing.
//!
//! - **Lattices**: the thesis's ring lattices (331, 817, 1387, 2107 points) and square
//!   lattices of about 10⁴, 10⁵ and 10⁶ points in the round pan (spacing `sqrt(area / N)`),
//!   all with a serving of `area × 0.02 m` = 1.66 L (a few `H_m` deep on the big lattices;
//!   the default 0.8 L spills nothing by 60°). Table 4.1 uses the default serving.
//! - **Motion**: the shipped recording `recordings/tilt-to-spill.jsonl` at 120 Hz, seed 1.
//! - **Windows**: the *spill* window starts a quarter second after the first step that spills
//!   (tilt past the angle of repose: every stage works, the repose collapse runs its most
//!   sweeps); the *rest* window is the recording's last second (held at 60°, spilled out).
//! - **State**: lattices up to 10⁴ points reach a window by replaying the recording from its
//!   start; larger ones start from the 10⁴-point replay's state at the window, resampled
//!   (bilinear) onto the finer lattice, then run a few settling steps before timing. Replaying
//!   10⁶ points through the flow phase would take tens of minutes.
//!
//! No clocks here: the callers time (the whole step, or its stages through the step's own
//! per-stage timers and a clock they supply).

#![allow(dead_code)] // each includer uses a different part

// The relaxation of a resampled rest state (`relax`) runs the collapse to rest itself: the
// one use of the stages here. The step's stages are timed by the step's own timers
// (`Simulation::set_stage_clock`), not by calling them.
use chahan::internals::repose_collapse;
use chahan::internals::spill_boundary;
use chahan::recording::Recording;
use chahan::replay;
use chahan::{Container, Fields, LatticeSpec, SimConfig, Simulation};

/// Steps per second of the timed windows.
pub const HZ: f64 = 120.0;
/// Steps per second of a 90 Hz VR frame, for the budget search.
pub const VR_HZ: f64 = 90.0;
pub const SEED: u64 = 1;
/// Ring counts of the thesis's Table 4.1 lattices.
pub const RINGS: [u32; 4] = [10, 16, 21, 26];
/// Target point counts of the square lattices.
pub const SQUARES: [usize; 3] = [10_000, 100_000, 1_000_000];
/// Depth of the timed windows' serving, m (a few `H_m` deep on the big lattices).
pub const SERVING_DEPTH_M: f64 = 0.02;
/// Time between the first spill and the spill window, s.
pub const SPILL_DELAY_S: f64 = 0.25;
/// Length of the spill window, s.
pub const SPILL_WINDOW_S: f64 = 0.5;
/// Length of the rest window (the recording's last second), s.
pub const REST_WINDOW_S: f64 = 1.0;

pub const TILT_TO_SPILL: &str = include_str!("../../../../recordings/tilt-to-spill.jsonl");
pub const SLIDE_WALL_TO_WALL: &str =
    include_str!("../../../../recordings/slide-wall-to-wall.jsonl");

pub fn tilt_to_spill() -> Recording {
    chahan::recording::parse(TILT_TO_SPILL).expect("shipped recording parses")
}
pub fn slide_wall_to_wall() -> Recording {
    chahan::recording::parse(SLIDE_WALL_TO_WALL).expect("shipped recording parses")
}

/// One benchmarked lattice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Size {
    Ring(u32),
    /// About this many points of a square lattice.
    Square(usize),
}

impl Size {
    pub fn all() -> Vec<Size> {
        RINGS
            .iter()
            .map(|&r| Size::Ring(r))
            .chain(SQUARES.iter().map(|&n| Size::Square(n)))
            .collect()
    }
    pub fn spec(self) -> LatticeSpec {
        match self {
            Size::Ring(rings) => LatticeSpec::Ring { rings },
            Size::Square(n) => LatticeSpec::Square {
                spacing_m: square_spacing_m(n as f64),
            },
        }
    }
    /// The timed windows' serving: `area × 0.02 m` on every lattice (1.66 L; at 0.8 L,
    /// the default serving, nothing spills by 60°).
    pub fn volume_m3(self) -> f64 {
        pan_area_m2() * SERVING_DEPTH_M
    }
    /// The same lattice with the default serving (`SimConfig::default()`, 0.8 L), as
    /// `chahan replay` runs it: Table 4.1.
    pub fn default_serving_config(self) -> SimConfig {
        SimConfig {
            volume_m3: SimConfig::default().volume_m3,
            ..self.config()
        }
    }
    pub fn config(self) -> SimConfig {
        SimConfig {
            lattice: self.spec(),
            volume_m3: self.volume_m3(),
            seed: SEED,
            ..SimConfig::default()
        }
    }
    /// `ring:N` or `square:SPACING_M`, as `chahan replay --lattice` takes it.
    pub fn label(self) -> String {
        match self.spec() {
            LatticeSpec::Ring { rings } => format!("ring:{rings}"),
            LatticeSpec::Square { spacing_m } => format!("square:{spacing_m}"),
        }
    }
    /// Whether the windows are reached by replaying from the start (else by resampling).
    pub fn replayed(self) -> bool {
        match self {
            Size::Ring(_) => true,
            Size::Square(n) => n <= 10_000,
        }
    }
}

pub fn pan_area_m2() -> f64 {
    Container::round_pan().area_m2()
}

/// Spacing of a square lattice of about `n` points in the round pan, m.
pub fn square_spacing_m(n: f64) -> f64 {
    (pan_area_m2() / n).sqrt()
}

/// Which part of the recording.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    Spill,
    Rest,
}

impl Window {
    pub fn name(self) -> &'static str {
        match self {
            Window::Spill => "spill",
            Window::Rest => "rest",
        }
    }
}

/// Where the windows lie in a replay of tilt-to-spill, in steps (step k ends at k/HZ s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Windows {
    /// First step that spilled (None if nothing spilled: then the spill window starts at 12 s).
    pub first_spill: Option<u64>,
    /// The spill window: steps `spill_start + 1 ..= spill_start + spill_len`.
    pub spill_start: u64,
    pub spill_len: u64,
    /// The rest window: steps `rest_start + 1 ..= total_steps`.
    pub rest_start: u64,
    pub total_steps: u64,
    pub hz: f64,
}

impl Windows {
    pub fn new(total_steps: u64, hz: f64) -> Windows {
        let rest_len = (REST_WINDOW_S * hz).round() as u64;
        Windows {
            first_spill: None,
            spill_start: (12.0 * hz) as u64,
            spill_len: (SPILL_WINDOW_S * hz).round() as u64,
            rest_start: total_steps.saturating_sub(rest_len),
            total_steps,
            hz,
        }
    }
    /// Places the spill window after the first spill at step `k`.
    pub fn spilled_at(&mut self, k: u64) {
        self.first_spill = Some(k);
        let delay = (SPILL_DELAY_S * self.hz).round() as u64;
        self.spill_start = (k + delay).min(self.rest_start.saturating_sub(self.spill_len));
    }
    pub fn start(&self, w: Window) -> u64 {
        match w {
            Window::Spill => self.spill_start,
            Window::Rest => self.rest_start,
        }
    }
    pub fn len(&self, w: Window) -> u64 {
        match w {
            Window::Spill => self.spill_len,
            Window::Rest => self.total_steps - self.rest_start,
        }
    }
    /// Which window step `k` (1-based) falls in.
    pub fn of_step(&self, k: u64) -> Option<Window> {
        if k > self.spill_start && k <= self.spill_start + self.spill_len {
            Some(Window::Spill)
        } else if k > self.rest_start {
            Some(Window::Rest)
        } else {
            None
        }
    }
}

/// The state of one lattice at the start of each window (a replay's snapshots).
pub struct Snapshots {
    pub windows: Windows,
    pub spill: Simulation,
    pub rest: Simulation,
}

impl Snapshots {
    pub fn get(&self, w: Window) -> &Simulation {
        match w {
            Window::Spill => &self.spill,
            Window::Rest => &self.rest,
        }
    }
}

/// Replays tilt-to-spill at `hz` from the start on `size`, calling `before_step(k)` and
/// `after_step(k, &sim)` around every step `k` (the caller may time it), and keeps the state
/// at the start of each window. The spill window is found on the way: it starts
/// [`SPILL_DELAY_S`] after the first step that leaves rice in the air (`volumes().air_m3 > 0`,
/// which the C ABI shows too); until then it is placed at 12 s (the steepest tilt).
pub fn replay_to_windows(
    size: Size,
    recording: &Recording,
    hz: f64,
    mut before_step: impl FnMut(u64),
    mut after_step: impl FnMut(u64, &Simulation),
) -> Snapshots {
    let mut sim = Simulation::new(size.config()).expect("benchmark configuration is valid");
    let mut windows = Windows::new(replay::step_count(recording, hz), hz);
    sim.teleport(recording.pose_at(0.0)).expect("first pose");
    let dt = 1.0 / hz;
    let (mut spill_snap, mut rest_snap) = (None, None);
    for k in 1..=windows.total_steps {
        // The state before step k is the start of a window beginning at step k − 1.
        if spill_snap.is_none() && windows.spill_start == k - 1 {
            spill_snap = Some(sim.clone());
        }
        if windows.rest_start == k - 1 {
            rest_snap = Some(sim.clone());
        }
        before_step(k);
        sim.step(dt, recording.pose_at(k as f64 * dt))
            .expect("recorded pose is valid");
        after_step(k, &sim);
        if windows.first_spill.is_none() && spill_snap.is_none() && sim.volumes().air_m3 > 0.0 {
            windows.spilled_at(k);
        }
    }
    let fallback = || Simulation::new(size.config()).expect("valid");
    Snapshots {
        windows,
        spill: spill_snap.unwrap_or_else(fallback),
        rest: rest_snap.unwrap_or_else(fallback),
    }
}

/// Builds `size`'s state at a window from a coarser replay's state `source` (square lattices
/// only): heights resampled bilinearly (nearest point where a corner lies outside the
/// coarse lattice), the pan put at the source's pose, at rest.
pub fn resample(size: Size, source: &Simulation) -> Simulation {
    let mut sim = Simulation::new(size.config()).expect("benchmark configuration is valid");
    let src = &source.pan().lattice;
    let src_h = &source.pan().height_m;
    let s = src.spacing_m;
    // Index of the coarse square lattice's point at grid (i, j), if any.
    let mut grid = std::collections::HashMap::with_capacity(src.len());
    for p in 0..src.len() {
        let key = ((src.x[p] / s).round() as i64, (src.z[p] / s).round() as i64);
        grid.insert(key, p);
    }
    let fine = &sim.pan().lattice;
    let heights: Vec<f64> = (0..fine.len())
        .map(|q| {
            let (x, z) = (fine.x[q] / s, fine.z[q] / s);
            let (i0, j0) = (x.floor() as i64, z.floor() as i64);
            let (fx, fz) = (x - i0 as f64, z - j0 as f64);
            let corners = [
                grid.get(&(i0, j0)),
                grid.get(&(i0 + 1, j0)),
                grid.get(&(i0, j0 + 1)),
                grid.get(&(i0 + 1, j0 + 1)),
            ];
            if let [Some(&a), Some(&b), Some(&c), Some(&d)] = corners {
                let lo = src_h[a] * (1.0 - fx) + src_h[b] * fx;
                let hi = src_h[c] * (1.0 - fx) + src_h[d] * fx;
                lo * (1.0 - fz) + hi * fz
            } else {
                src_h[src.nearest(fine.x[q], fine.z[q])]
            }
        })
        .collect();
    sim.set_pan_heights(&heights)
        .expect("resampled heights are valid");
    sim.teleport(source.motion().pose)
        .expect("source pose is valid");
    sim
}

/// Settling steps and timed steps of a resampled lattice's window.
pub fn resampled_steps(points: usize, w: Window) -> (u64, u64) {
    let big = points > 300_000;
    match (w, big) {
        (Window::Spill, true) => (2, 4),
        (Window::Spill, false) => (3, 10),
        (Window::Rest, true) => (3, 10),
        (Window::Rest, false) => (5, 30),
    }
}

/// Most sweeps [`relax`] runs.
pub const RELAX_MAX_SWEEPS: u32 = 4000;

/// Relaxes the pan's heights with the repose collapse under the pan's force (at rest) until a
/// sweep moves nothing, at most `max_sweeps` sweeps, pouring what stands above the spill
/// boundary `K` over it (as the step does), and returns the sweeps run. The relaxed heights
/// become the pan's (`set_pan_heights`: the plate, counter and air are emptied), so the rest
/// window starts with the rice at rest below `K`.
pub fn relax(sim: &mut Simulation, max_sweeps: u32) -> u32 {
    let p = sim.config().params.clone();
    let pan = sim.pan();
    let lattice = &pan.lattice;
    let force = sim.motion().origin_force_pan_m_s2;
    let a = spill_boundary::boundary_a(&pan.container, force, p.repose_angle_rad);
    let mut boundary = vec![0.0; lattice.len()];
    spill_boundary::spill_boundary(
        &pan.container,
        lattice,
        &a,
        p.repose_angle_rad,
        &mut boundary,
    );
    let mut h = pan.height_m.clone();
    let mut carry = vec![0.0; lattice.len()];
    spill_boundary::spill(
        lattice,
        &mut h,
        &mut Fields::default(),
        &boundary,
        &mut carry,
    );
    let mut poured = vec![0.0; lattice.len()];
    let stats = repose_collapse::collapse(
        repose_collapse::Rice::bare(lattice, &mut h, &mut Fields::default()),
        repose_collapse::Slope {
            force,
            repose_angle_rad: p.repose_angle_rad,
            tolerance_m: p.collapse_tolerance_fraction * lattice.spacing_m,
        },
        max_sweeps,
        None,
        Some(repose_collapse::Overflow {
            boundary_m: &boundary,
            spilled_m3: &mut poured,
            cell_area_m2: lattice.cell_area_m2,
        }),
    );
    spill_boundary::spill(
        lattice,
        &mut h,
        &mut Fields::default(),
        &boundary,
        &mut carry,
    );
    sim.set_pan_heights(&h).expect("relaxed heights are valid");
    stats.sweeps_run
}

/// A resampled window state.
pub struct Resampled {
    /// The state after the settling steps, at step `start`.
    pub sim: Simulation,
    pub start: u64,
    /// Rest window only: the relaxed state before the settling steps (the next finer
    /// lattice resamples from it), and the sweeps the relaxation ran.
    pub relaxed: Option<(Simulation, u32)>,
}

/// `size`'s state at window `w`, resampled from a coarser lattice's state `source` at step
/// `source_step` (the 10⁴-point replay's snapshot, or for the rest window the next coarser
/// lattice's relaxed state) and run through the settling steps. The rest window's state is
/// first relaxed ([`relax`]): resampling leaves slopes over the limit at the finer spacing,
/// and the rest window is the pan at rest.
pub fn resampled_state(
    size: Size,
    w: Window,
    source: &Simulation,
    source_step: u64,
    recording: &Recording,
) -> Resampled {
    let mut sim = resample(size, source);
    let relaxed = (w == Window::Rest).then(|| {
        let sweeps = relax(&mut sim, RELAX_MAX_SWEEPS);
        (sim.clone(), sweeps)
    });
    let (settle, _) = resampled_steps(sim.pan().lattice.len(), w);
    let dt = 1.0 / HZ;
    for k in source_step + 1..=source_step + settle {
        sim.step(dt, recording.pose_at(k as f64 * dt))
            .expect("recorded pose is valid");
    }
    Resampled {
        sim,
        start: source_step + settle,
        relaxed,
    }
}

/// The triad `a[i] = b[i] + s·c[i]` over `a.len()` f64 (24 bytes per element moved).
#[inline(never)]
pub fn triad(a: &mut [f64], b: &[f64], c: &[f64], s: f64) {
    for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
        *a = b + s * c;
    }
}
