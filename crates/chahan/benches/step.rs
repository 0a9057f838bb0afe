//! Criterion benchmarks of `Simulation::step` and of each stage, per lattice size and window
//! (the workload of `benches/common/workload.rs`, shared with `chahan bench`). A stage's time
//! is its share of the real step, read by the step's own per-stage timers
//! (`Simulation::set_stage_clock`). Throughput is
//! in lattice points, so criterion's "elem/s" is points per second; ns per point per step is
//! its inverse.
//!
//! `cargo bench -p chahan --bench step` runs every size up to 10⁶ points (minutes; the 10⁴
//! replay that seeds the big lattices comes first). `CHAHAN_BENCH_MAX_POINTS=20000` leaves
//! the big lattices out; criterion's filter picks benchmarks, e.g. `-- step/spill`.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};

#[path = "common/workload.rs"]
mod workload;

use chahan::Stage;
use workload::{Size, Window, HZ};

/// The stage timers' clock: seconds since its first reading.
fn clock() -> f64 {
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

fn max_points() -> f64 {
    std::env::var("CHAHAN_BENCH_MAX_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::INFINITY)
}

fn approx_points(s: Size) -> f64 {
    match s {
        Size::Ring(r) => chahan::LatticeSpec::ring_points(r) as f64,
        Size::Square(n) => n as f64,
    }
}

/// Each size's state at the start of each window, with the step it stands at.
fn states() -> Vec<(Size, Window, chahan::Simulation, u64)> {
    let tilt = workload::tilt_to_spill();
    let sizes: Vec<Size> = Size::all()
        .into_iter()
        .filter(|s| approx_points(*s) <= max_points())
        .collect();
    let mut out = Vec::new();
    let mut reference = None;
    let mut rest_source: Option<chahan::Simulation> = None;
    for &size in &sizes {
        if size.replayed() {
            let snaps = workload::replay_to_windows(size, &tilt, HZ, |_| {}, |_, _| {});
            for w in [Window::Spill, Window::Rest] {
                out.push((size, w, snaps.get(w).clone(), snaps.windows.start(w)));
            }
            if size == Size::Square(10_000) {
                reference = Some(snaps);
            }
        } else {
            let r = reference.get_or_insert_with(|| {
                workload::replay_to_windows(Size::Square(10_000), &tilt, HZ, |_| {}, |_, _| {})
            });
            for w in [Window::Spill, Window::Rest] {
                let source = match w {
                    Window::Spill => r.get(w),
                    Window::Rest => rest_source.as_ref().unwrap_or(r.get(w)),
                };
                let s = workload::resampled_state(size, w, source, r.windows.start(w), &tilt);
                if let Some((relaxed, _)) = s.relaxed {
                    rest_source = Some(relaxed);
                }
                out.push((size, w, s.sim, s.start));
            }
        }
    }
    out
}

fn benches(c: &mut Criterion) {
    let tilt = workload::tilt_to_spill();
    let dt = 1.0 / HZ;
    let states = states();
    for (size, w, sim, start) in &states {
        let points = sim.pan().lattice.len();
        let next = tilt.pose_at((start + 1) as f64 * dt);
        let slow = points > 300_000;
        let mut g = c.benchmark_group(format!("step/{}", w.name()));
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(if slow { 100 } else { 500 }))
            .measurement_time(Duration::from_secs(if slow { 20 } else { 3 }))
            .throughput(Throughput::Elements(points as u64));
        g.bench_with_input(BenchmarkId::from_parameter(points), size, |b, _| {
            b.iter_batched(
                || sim.clone(),
                |mut s| {
                    s.step(dt, next).expect("recorded pose is valid");
                    s
                },
                BatchSize::PerIteration,
            )
        });
        g.finish();

        let mut g = c.benchmark_group(format!("stage/{}", w.name()));
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(100))
            .measurement_time(Duration::from_secs(if slow { 10 } else { 1 }))
            .throughput(Throughput::Elements(points as u64));
        for stage in Stage::ALL {
            g.bench_with_input(
                BenchmarkId::new(stage.name(), points),
                &stage,
                |b, &stage| {
                    b.iter_custom(|iters| {
                        let mut total = 0.0;
                        for _ in 0..iters {
                            let mut s = sim.clone();
                            s.set_stage_clock(Some(clock));
                            s.step(dt, next).expect("recorded pose is valid");
                            total += s.stage_times().expect("clock set").seconds(stage);
                        }
                        Duration::from_secs_f64(total)
                    })
                },
            );
        }
        g.finish();
    }

    // The roofline: a triad over f64 arrays as long as each lattice.
    let mut g = c.benchmark_group("triad");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(1));
    let mut seen = Vec::new();
    for (_, _, sim, _) in &states {
        let n = sim.pan().lattice.len();
        if seen.contains(&n) {
            continue;
        }
        seen.push(n);
        let (mut a, b, cc) = (vec![0.0f64; n], vec![1.0f64; n], vec![2.0f64; n]);
        g.throughput(Throughput::Bytes(24 * n as u64));
        g.bench_function(BenchmarkId::from_parameter(n), |bch| {
            bch.iter(|| workload::triad(&mut a, &b, &cc, 0.5))
        });
    }
    g.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
