//! Determinism and rate independence (model.md §3 "Units": area-weighted volumes and
//! increments scaled by the time step, so that the same manipulation gives the same result at
//! any resolution and step rate; lib.rs: randomness is a counter-based hash of the seed).
//!
//! - the same seed and recording give the recorded bits (a golden digest), and a lattice
//!   past `PARALLEL_THRESHOLD` gives the serial build's bits in parallel at 1 and 2 threads;
//! - another seed draws other particles (3.1, 3.2) but moves the same rice;
//! - one recording (rest 0.5 s, tilt 0 → 70° at 10°/s, hold 2 s: it spills from about 60°)
//!   stepped at 60, 120 and 240 Hz leaves the same volume in the pan within 5 %, and on
//!   331 (ring:10) and 2107 (ring:26) points within 10 %;
//! - so does a harder motion (a pan held at 50° and shaken), across step rates and
//!   resolutions. It did not while what stood above the spill boundary left within the step
//!   (3.11): the push, judged per step, ran against a boundary placed by the low-passed force
//!   (0.809 / 0.734 / 0.732 kept at 60 / 120 / 240 Hz, 0.734 on 331 points against 0.850 on
//!   2107). Now rice above it drains to the rim at the avalanche's speed
//!   (`spill_boundary::drain_towards_rim`): 0.875 / 0.861 / 0.854, and 0.861 against 0.939.

mod common;

use chahan::recording::Recording;
use chahan::replay::replay;
use chahan::{LatticeSpec, SimConfig, Simulation};
use common::*;

/// Rest 0.5 s; tilt 0 → `max_deg` at 10°/s (eased ends); hold 2 s.
fn slow_tilt_recording(max_deg: f64) -> Recording {
    let ramp = max_deg / 10.0;
    Recording::from_fn("slow tilt", 120.0, 2.5 + ramp, move |t| {
        tilt_pose(eased_keys(t, &[(0.5, 0.0), (0.5 + ramp, max_deg)]))
    })
}

/// Level → +30° (1 s) → hold 2 s → −30° (2 s) → hold 2 s: the rice slides wall to wall and
/// nothing spills.
fn slide_recording() -> Recording {
    let keys = [
        (0.0, 0.0),
        (1.0, 30.0),
        (3.0, 30.0),
        (5.0, -30.0),
        (7.0, -30.0),
    ];
    Recording::from_fn("slide", 120.0, 7.0, move |t| {
        tilt_pose(eased_keys(t, &keys))
    })
}

/// FNV-1a over a stream of 64-bit words.
struct Digest(u64);
impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f64s(&mut self, xs: &[f64]) {
        self.word(xs.len() as u64);
        xs.iter().for_each(|x| self.word(x.to_bits()));
    }
    fn f32s(&mut self, xs: &[f32]) {
        self.word(xs.len() as u64);
        xs.iter().for_each(|x| self.word(x.to_bits() as u64));
    }
}

/// Per-step digests of the heightfields, of the particles (existence-probability and
/// free-fall) and of the volumes.
#[derive(Debug, PartialEq)]
struct Trace {
    heights: Vec<u64>,
    particles: Vec<u64>,
    volumes: Vec<u64>,
}

fn trace(seed: u64, recording: &Recording, hz: f64) -> (Trace, Simulation) {
    let mut sim = Simulation::new(SimConfig {
        seed,
        ..Default::default()
    })
    .unwrap();
    let mut t = Trace {
        heights: Vec::new(),
        particles: Vec::new(),
        volumes: Vec::new(),
    };
    replay(&mut sim, recording, hz, |s, _| {
        let mut h = Digest::new();
        for heap in [s.pan(), s.plate(), s.counter()] {
            h.f64s(&heap.height_m);
            h.f32s(&heap.mesh_height_m);
        }
        h.f64s(&s.pan().spill_carry_m3);
        t.heights.push(h.0);
        let mut p = Digest::new();
        for heap in [s.pan(), s.plate(), s.counter()] {
            p.f32s(&heap.ep_particles);
        }
        p.f32s(&s.free_fall().render);
        t.particles.push(p.0);
        let v = s.volumes();
        let mut d = Digest::new();
        d.f64s(&[v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3]);
        t.volumes.push(d.0);
    })
    .unwrap();
    (t, sim)
}

impl Trace {
    /// One digest of the whole run: every step's heights, particles and volumes, in order.
    fn digest(&self) -> u64 {
        let mut d = Digest::new();
        for w in [&self.heights, &self.particles, &self.volumes] {
            w.iter().for_each(|&x| d.word(x));
        }
        d.0
    }
}

/// The slow tilt that spills to 70° (seed 7, 120 Hz, the default scene) digested over every
/// step's heights, particles and volumes, recorded 2026-12-25 (rice landing on the plate
/// and the counter rolls down slopes past repose, `Heap::deposit_rolling`; before, 2026-12-21
/// at 5daea63: 0xff63_4b4f_a70c_56aa), native x86-64, without the `parallel` feature. Running the same build twice in one process
/// proves nothing (no global state); this pins the bits across builds, features and
/// machines, as a recording's replay promises (lib.rs: libm and a counter-based hash). A
/// change to the model's arithmetic changes it on purpose: then record the new value, and
/// say so in the commit.
const SLOW_TILT_GOLDEN: u64 = 0x4ac0_11e8_0dad_7e72;

/// Seed + scene + recording give the recorded bits: the slow tilt's digest equals
/// [`SLOW_TILT_GOLDEN`], in this build whatever its features (the workspace's `cargo test`
/// turns `parallel` on through the CLI's dependency; `cargo test -p chahan` leaves it off).
#[test]
fn slow_tilt_replays_to_the_recorded_bits() {
    let rec = slow_tilt_recording(70.0);
    let (t, s) = trace(7, &rec, 120.0);
    assert!(s.volumes().landed_m3() > 0.0, "the recording should spill");
    assert!(s.free_fall().particles.len() + s.pan().ep_count() > 0);
    assert_eq!(t.heights.len() as u64, s.step_count());
    let d = t.digest();
    assert_eq!(d, SLOW_TILT_GOLDEN, "digest {d:#018x}");
}

/// Ring lattice of 129 rings on the round pan: 1 + 3·129·130 = 50 311 points, past
/// [`chahan::PARALLEL_THRESHOLD`], so that the volume correction runs on all cores in the
/// `parallel` build.
const LARGE: LatticeSpec = LatticeSpec::Ring { rings: 129 };

/// Digest of a short slide on the large lattice (tilt 0 → 30° in 0.2 s, held to 0.3 s, 36
/// steps at 120 Hz: the rice slides, so every step adds a surface and corrects the volume).
fn large_lattice_digest() -> u64 {
    let mut sim = Simulation::new(SimConfig {
        lattice: LARGE,
        seed: 3,
        ..Default::default()
    })
    .unwrap();
    assert!(sim.pan().lattice.len() >= chahan::PARALLEL_THRESHOLD);
    let rec = Recording::from_fn("quick tilt", 120.0, 0.3, |t| {
        tilt_pose(eased_keys(t, &[(0.0, 0.0), (0.2, 30.0)]))
    });
    let mut d = Digest::new();
    let mut slid = 0;
    replay(&mut sim, &rec, 120.0, |s, _| {
        slid += (s.stats().slide_speed_m_s > 0.0) as usize;
        d.f64s(&s.pan().height_m);
        d.f32s(&s.pan().ep_particles);
        let v = s.volumes();
        d.f64s(&[v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3]);
    })
    .unwrap();
    assert!(slid > 10, "the rice should slide ({slid} steps)");
    d.0
}

/// The large lattice's run recorded 2026-12-21 (commit 5daea63) without the `parallel`
/// feature, i.e. by the serial volume correction (see [`SLOW_TILT_GOLDEN`] on re-recording).
const LARGE_LATTICE_GOLDEN: u64 = 0x754a_2833_1963_f492;

/// `parallel`'s promise (Cargo.toml: results equal the single-threaded ones bit for bit) at
/// 5·10⁴ points: the serial build reproduces the recorded digest, and the `parallel` build
/// reproduces the same digest in a pool of 1 thread and of 2 threads.
#[test]
fn large_lattice_gives_the_serial_bits_in_parallel_at_one_and_two_threads() {
    #[cfg(not(feature = "parallel"))]
    {
        let d = large_lattice_digest();
        assert_eq!(d, LARGE_LATTICE_GOLDEN, "serial: {d:#018x}");
    }
    #[cfg(feature = "parallel")]
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let d = pool.install(large_lattice_digest);
        assert_eq!(
            d, LARGE_LATTICE_GOLDEN,
            "parallel, {threads} threads: {d:#018x}"
        );
    }
}

/// Another seed draws other existence-probability particles (3.1, 3.2), but the heightfield
/// is not random: over a wall-to-wall slide (nothing spills) the pan's heights and volume are
/// bit-identical. Over a spilling tilt the free-fall clumps differ too, and the pan volume
/// still agrees within 1 % (rice may land back in the pan).
#[test]
fn different_seed_draws_different_particles_but_moves_the_same_rice() {
    let rec = slide_recording();
    let (a, sa) = trace(1, &rec, 120.0);
    let (b, sb) = trace(2, &rec, 120.0);
    let differing = a
        .particles
        .iter()
        .zip(&b.particles)
        .filter(|(p, q)| p != q)
        .count();
    println!(
        "slide: particles differ at {differing} of {} steps",
        a.particles.len()
    );
    assert!(
        differing > a.particles.len() / 2,
        "seeds 1 and 2 drew the same particles"
    );
    assert_eq!(
        sa.pan().height_m,
        sb.pan().height_m,
        "the heightfield depends on the seed"
    );
    assert_eq!(sa.volumes().pan_m3, sb.volumes().pan_m3);

    let rec = slow_tilt_recording(70.0);
    let (_, sa) = trace(1, &rec, 120.0);
    let (_, sb) = trace(2, &rec, 120.0);
    let (va, vb) = (sa.volumes(), sb.volumes());
    println!(
        "spilling tilt: pan volume seed 1 {:.5}, seed 2 {:.5} of the serving",
        va.pan_m3 / va.initial_m3,
        vb.pan_m3 / vb.initial_m3
    );
    assert!((va.pan_m3 / vb.pan_m3 - 1.0).abs() <= 0.01);
}

fn retained(lattice: LatticeSpec, hz: f64, recording: &Recording) -> (f64, f64) {
    let mut sim = Simulation::new(SimConfig {
        lattice,
        ..Default::default()
    })
    .unwrap();
    replay(&mut sim, recording, hz, |s, _| {
        assert!(s.volumes().closure_rel_error() <= 1e-9);
    })
    .unwrap();
    let v = sim.volumes();
    (v.pan_m3 / v.initial_m3, v.air_m3 / v.initial_m3)
}

/// §3 "Units": the slow tilt to 70° stepped at 60, 120 and 240 Hz (331 points) leaves the
/// same fraction of the serving in the pan within 5 % (max/min of the three).
#[test]
fn retained_volume_does_not_depend_on_the_step_rate() {
    let rec = slow_tilt_recording(70.0);
    let runs: Vec<(f64, (f64, f64))> = [60.0, 120.0, 240.0]
        .into_iter()
        .map(|hz| (hz, retained(LatticeSpec::Ring { rings: 10 }, hz, &rec)))
        .collect();
    for (hz, (pan, air)) in &runs {
        println!("ring:10 at {hz} Hz: retained {pan:.4} of the serving (in the air {air:.4})");
    }
    let kept: Vec<f64> = runs.iter().map(|r| r.1 .0).collect();
    let (lo, hi) = (
        kept.iter().copied().fold(f64::MAX, f64::min),
        kept.iter().copied().fold(0.0, f64::max),
    );
    println!("rate ratio max/min = {:.4}", hi / lo);
    assert!(
        lo > 0.2 && lo < 0.95,
        "the recording should spill part of the serving: {kept:?}"
    );
    assert!(hi / lo <= 1.05, "retained fractions {kept:?}");
}

/// §3 "Units": the same slow tilt on 331 (ring:10) and 2107 (ring:26) points, both at
/// 120 Hz, leaves the same fraction in the pan within 10 %.
#[test]
fn retained_volume_does_not_depend_on_the_lattice_resolution() {
    let rec = slow_tilt_recording(70.0);
    let (coarse, _) = retained(LatticeSpec::Ring { rings: 10 }, 120.0, &rec);
    let (fine, _) = retained(LatticeSpec::Ring { rings: 26 }, 120.0, &rec);
    let ratio = coarse.max(fine) / coarse.min(fine);
    println!("retained: 331 points {coarse:.4}, 2107 points {fine:.4}, ratio {ratio:.4}");
    assert!(coarse < 0.95, "the recording should spill");
    assert!(ratio <= 1.10, "331 points {coarse}, 2107 points {fine}");
}

/// Tilt to 50° (0.5 s … 3 s, nothing spills at rest), then shake along world x, 1.5 cm at
/// 3 Hz (peak 0.54 g), for 3.5 s (0.5 s ramps), hold: the shake throws a seventh of the rice
/// out, and the floor always presses the rice (the pan's acceleration along the floor's
/// normal, 5.3 · sin 50° = 4.1 m/s², stays under g · cos 50° = 6.3 m/s²: nothing takes off).
///
/// Sampled at 480 Hz, above every step rate tried: a recording is replayed by linear
/// interpolation between its samples, so a 120 Hz recording stepped at 240 Hz is a piecewise-
/// linear path whose acceleration comes in impulses at the samples — another motion.
/// (The earlier shake, 3 cm at 55°, now lifts the rice off the floor every cycle (issue 9's
/// take-off: 10.7 · sin 55° = 8.8 m/s² > g · cos 55° = 5.6 m/s²) and empties the pan at every
/// rate, so it no longer tells step rates apart.)
fn tilted_shake_recording() -> Recording {
    Recording::from_fn("tilted shake", 480.0, 8.0, |t| {
        let tilt = eased_keys(t, &[(0.5, 0.0), (3.0, 50.0)]);
        let envelope = eased_keys(t, &[(3.0, 0.0), (3.5, 1.0), (6.5, 1.0), (7.0, 0.0)]);
        let x = 0.015 * envelope * (core::f64::consts::TAU * 3.0 * (t - 3.0)).sin();
        let p = tilt_pose(tilt);
        chahan::PanPose::new(p.position_m + chahan::Vec3::new(x, 0.0, 0.0), p.orientation)
    })
}

/// §3 "Units" under a harder motion: shaking a pan held at 50°. At 60, 120 and 240 Hz (331
/// points) the retained fraction agrees within 5 % (measured 0.822 / 0.824 / 0.818, spread
/// 1.008; it was 1.105 while the spill above `K` left within the step, and 1.031 with the
/// drain but `flow_filter_s` = 0.15 s).
#[test]
fn shaking_while_tilted_spills_the_same_at_any_step_rate() {
    let rec = tilted_shake_recording();
    let kept: Vec<f64> = [60.0, 120.0, 240.0]
        .into_iter()
        .map(|hz| retained(LatticeSpec::Ring { rings: 10 }, hz, &rec).0)
        .collect();
    let (lo, hi) = (
        kept.iter().copied().fold(f64::MAX, f64::min),
        kept.iter().copied().fold(0.0, f64::max),
    );
    println!(
        "tilted shake: retained {kept:?} at 60/120/240 Hz, spread {:.4}",
        hi / lo
    );
    assert!(lo < 0.9, "the shake should throw rice out: {kept:?}");
    assert!(hi / lo <= 1.05, "rate spread {:.4}", hi / lo);
}

/// The same on 331 (ring:10) and 2107 (ring:26) points at 120 Hz: within 10 % (measured
/// 0.824 against 0.882, ratio 1.070; it was 1.159). What is left comes from the low-pass on
/// the force that places `K` (`Params::flow_filter_s`): 0.848 against 0.930 (1.096) with
/// 0.15 s, 1.020 with 0.05 s, which pours a chef's toss over the rim.
#[test]
fn shaking_while_tilted_spills_the_same_at_any_resolution() {
    let rec = tilted_shake_recording();
    let coarse = retained(LatticeSpec::Ring { rings: 10 }, 120.0, &rec).0;
    let fine = retained(LatticeSpec::Ring { rings: 26 }, 120.0, &rec).0;
    let ratio = coarse.max(fine) / coarse.min(fine);
    println!(
        "tilted shake: retained {coarse:.4} on 331 points, {fine:.4} on 2107, ratio {ratio:.4}"
    );
    assert!(ratio <= 1.10, "resolution ratio {ratio:.4}");
}
