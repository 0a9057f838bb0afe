//! Existence-probability particles (thesis 3.1–3.3, 3.3.2, 3.3.3; model.md §4): resting rice
//! keeps its drawn/not-drawn decisions (no flicker, 3.3.3), a wall-to-wall slide shows thin
//! rice crossing the middle of the pan as particles where the old lattice model of reference
//! [14] shows only patches of gathered rice (3.3.2, Fig. 4.3), and zone-2 particles keep the volume in expectation
//! (3.2, 3.3: `E = H_m · f / H_m = f`).

mod common;

use chahan::internals::container::Container;
use chahan::internals::existence_probability::{self, DrawSettings, REFERENCE_FRAME_S};
use chahan::internals::heap::{Heap, UNDECIDED};
use chahan::{Lattice, LatticeSpec, Model, PanPose, Params, Quat, SimConfig, Simulation};
use common::*;

const HZ: f64 = 120.0;

fn level() -> PanPose {
    PanPose::new(REST, Quat::IDENTITY)
}

/// Steps a level pan at rest for `seconds`; returns the particle buffer after every step.
fn rest_buffers(sim: &mut Simulation, seconds: f64) -> Vec<Vec<f32>> {
    let steps = (seconds * HZ) as usize;
    (0..steps)
        .map(|_| {
            sim.step(1.0 / HZ, level()).unwrap();
            sim.pan().ep_particles.clone()
        })
        .collect()
}

/// 3.3.3: a level pan at rest for 2 s draws the same particles every step once the first
/// few steps are over: the default serving (9.6 mm, all zone 2, P_l ≈ 0.62), and a heap
/// (zone 1 on top, zone 2 round its foot) that first settles under the repose collapse.
#[test]
fn resting_rice_does_not_flicker() {
    // Uniform thin layer.
    let mut s = Simulation::new(SimConfig::default()).unwrap();
    let bufs = rest_buffers(&mut s, 2.0);
    let n = bufs[0].len() / 4;
    let points = s.pan().lattice.len();
    assert!(
        n > points / 4 && n < points,
        "{n} of {points} points drawn: not a zone-2 mix"
    );
    let changed = bufs.windows(2).filter(|w| w[0] != w[1]).count();
    println!("uniform layer: {n} particles of {points} points, {changed} changes in 2 s");
    assert_eq!(
        changed, 0,
        "the particle set changed {changed} times at rest"
    );

    // A heap: a cone 6 cm tall, 10 cm in radius (slope 0.6 < tan 35° = 0.70).
    let mut s = Simulation::new(SimConfig::default()).unwrap();
    let l = s.pan().lattice.clone();
    let cone: Vec<f64> = (0..l.len())
        .map(|i| (0.06 * (1.0 - l.x[i].hypot(l.z[i]) / 0.10)).max(0.0))
        .collect();
    s.set_pan_heights(&cone).unwrap();
    let bufs = rest_buffers(&mut s, 2.0);
    let settle = 12; // 0.1 s
    let changed = bufs[settle..].windows(2).filter(|w| w[0] != w[1]).count();
    println!(
        "cone: {} particles, {changed} changes after the first {settle} steps",
        bufs.last().unwrap().len() / 4
    );
    assert!(!bufs.last().unwrap().is_empty());
    assert_eq!(
        changed, 0,
        "the heap's particles flickered {changed} times at rest"
    );
}

/// What the middle of the pan (|x| < 4 cm) shows while a serving piled against the +x wall
/// slides to the −x wall.
#[derive(Debug, Default)]
struct Crossing {
    centroid_before_m: f64,
    centroid_after_m: f64,
    /// Steps, and of them those with existence-probability particles in the middle.
    steps: usize,
    steps_with_particles: usize,
    /// Largest volume in the middle band, m³.
    max_middle_m3: f64,
    /// Mean over the steps with rice in the middle of the fraction of its points holding
    /// any, and of those holding less than `H_m` (a thin layer).
    wet_fraction: f64,
    thin_fraction: f64,
    /// The same mean of the fraction of the middle's points the mesh is drawn at (> 0).
    mesh_fraction: f64,
    /// Largest volume beyond the middle (x < −4 cm) while the centroid is still on the +x
    /// side (x > 4 cm), m³: rice running ahead of the group.
    max_ahead_m3: f64,
}

/// 0.4 L piled evenly on x > 7 cm (2 cm deep), nothing elsewhere, so that no thin layer is
/// left in the middle from the start; the pan tilts from level to −25° over 1 s (lowering −x;
/// below θ = 35°, past atan μ_s = 19.8°) and holds 3 s.
fn crossing(model: Model, params: Params) -> Crossing {
    let mut s = Simulation::new(SimConfig {
        model,
        params,
        volume_m3: 0.0004,
        ..Default::default()
    })
    .unwrap();
    let l = s.pan().lattice.clone();
    let on_pile = |i: usize| l.x[i] > 0.07;
    let n = (0..l.len()).filter(|&i| on_pile(i)).count() as f64;
    let depth = 0.0004 / (n * l.cell_area_m2);
    let pile: Vec<f64> = (0..l.len())
        .map(|i| if on_pile(i) { depth } else { 0.0 })
        .collect();
    s.set_pan_heights(&pile).unwrap();
    let middle: Vec<usize> = (0..l.len()).filter(|&i| l.x[i].abs() < 0.04).collect();
    let h_m = l.spacing_m;
    let mut c = Crossing {
        centroid_before_m: centroid(&s)[0],
        ..Default::default()
    };
    let (mut wet_steps, mut wet, mut thin, mut mesh) = (0usize, 0.0, 0.0, 0.0);
    let keys = [(0.0, 0.0), (1.0, -25.0), (4.0, -25.0)];
    run_tilt(
        &mut s,
        HZ,
        4.0,
        |t| eased_keys(t, &keys),
        |s, _| {
            let h = &s.pan().height_m;
            c.steps += 1;
            let n = s
                .pan()
                .ep_particles
                .chunks(4)
                .filter(|p| p[0].abs() < 0.04)
                .count();
            c.steps_with_particles += (n > 0) as usize;
            let v = middle.iter().map(|&i| h[i]).sum::<f64>() * l.cell_area_m2;
            c.max_middle_m3 = c.max_middle_m3.max(v);
            if v > 0.0 {
                wet_steps += 1;
                let m = middle.len() as f64;
                wet += middle.iter().filter(|&&i| h[i] > 0.0).count() as f64 / m;
                thin += middle.iter().filter(|&&i| h[i] > 0.0 && h[i] < h_m).count() as f64 / m;
                let drawn = &s.pan().mesh_height_m;
                mesh += middle.iter().filter(|&&i| drawn[i] > 0.0).count() as f64 / m;
            }
            if centroid(s)[0] > 0.04 {
                let ahead: f64 = (0..l.len()).filter(|&i| l.x[i] < -0.04).map(|i| h[i]).sum();
                c.max_ahead_m3 = c.max_ahead_m3.max(ahead * l.cell_area_m2);
            }
        },
    );
    c.centroid_after_m = centroid(&s)[0];
    c.wet_fraction = wet / wet_steps.max(1) as f64;
    c.thin_fraction = thin / wet_steps.max(1) as f64;
    c.mesh_fraction = mesh / wet_steps.max(1) as f64;
    c
}

/// 3.3.2, Fig. 4.3, below the angle of repose (25° < θ = 35°), so that the repose collapse
/// alone does not carry the rice through the middle (control: with friction too high to
/// slide, μ_s = μ_k = 1, it brings less than a tenth as much there). A serving piled at one
/// wall slides to the other:
/// - thesis model: the whole middle band is wet, mostly with a thin layer (below `H_m`, zone
///   2), and shows existence-probability particles on most steps;
/// - the old model of reference [14]: the same rice crosses, but its mesh (it draws nothing
///   else) shows it in the middle only as patches its gathering leaves, on under half the
///   middle's points (≈ 23 %), never as a layer (Fig. 4.3 A: the motion through the middle is
///   not represented; here it is, patchily: the old model does not show *nothing*);
/// - the plate-shaped surface (3.3.2) lays a thin layer ahead of the group: with it, at least
///   1.5× as much rice reaches past the middle while the group is still on the far side as
///   without it (`plate_fraction` 0). (The particles in the middle do not depend on the plate
///   in this model: the half-ellipse alone leaves a thin layer behind the group.)
#[test]
fn wall_to_wall_slide_crosses_the_middle_as_a_thin_layer_of_particles_only_in_the_thesis_model() {
    let thesis = crossing(Model::Thesis, Params::default());
    let no_plate = crossing(
        Model::Thesis,
        Params {
            plate_fraction: 0.0,
            ..Default::default()
        },
    );
    let collapse_only = crossing(
        Model::Thesis,
        Params {
            mu_static: 1.0,
            mu_kinetic: 1.0,
            ..Default::default()
        },
    );
    let old = crossing(Model::LatticeOnly, Params::default());
    for (name, c) in [
        ("thesis", &thesis),
        ("thesis, no plate", &no_plate),
        ("collapse only", &collapse_only),
        ("lattice-only", &old),
    ] {
        println!(
            "{name}: centroid {:.3} → {:.3} m; middle: max {:.2e} m³, particles on {} of {} steps, \
             wet {:.2}, thin {:.2}, mesh {:.2}; ahead of the group {:.2e} m³",
            c.centroid_before_m,
            c.centroid_after_m,
            c.max_middle_m3,
            c.steps_with_particles,
            c.steps,
            c.wet_fraction,
            c.thin_fraction,
            c.mesh_fraction,
            c.max_ahead_m3
        );
    }
    for (name, c) in [("thesis", &thesis), ("lattice-only", &old)] {
        assert!(
            c.centroid_before_m > 0.1 && c.centroid_after_m < -0.05,
            "{name}: the rice did not cross ({:.3} → {:.3} m)",
            c.centroid_before_m,
            c.centroid_after_m
        );
    }
    assert!(
        collapse_only.max_middle_m3 < 0.1 * thesis.max_middle_m3,
        "the collapse alone brings {:.2e} m³ to the middle (the slide {:.2e})",
        collapse_only.max_middle_m3,
        thesis.max_middle_m3
    );
    assert!(
        2 * thesis.steps_with_particles > thesis.steps,
        "thesis model: particles in the middle on only {} of {} steps",
        thesis.steps_with_particles,
        thesis.steps
    );
    assert!(
        thesis.wet_fraction > 0.9 && thesis.thin_fraction > 0.5,
        "thesis model: no thin layer across the middle ({thesis:?})"
    );
    assert_eq!(
        old.steps_with_particles, 0,
        "the old lattice model drew particles"
    );
    assert!(
        old.mesh_fraction < 0.5,
        "old model: its mesh covers the middle as a layer ({old:?})"
    );
    assert!(
        thesis.max_ahead_m3 > 1.5 * no_plate.max_ahead_m3,
        "the plate-shaped surface lays no more rice ahead of the group ({:.2e} m³) than the \
         half-ellipse alone ({:.2e} m³)",
        thesis.max_ahead_m3,
        no_plate.max_ahead_m3
    );
}

/// 3.2, 3.3 at the Simulation level: a uniform thin layer (0.3 L: f ≈ 0.23 H_m, all zone 2)
/// drawn afresh by 1000 simulations with seeds 1..=1000 (each draws every point once when it
/// is built). The mean drawn volume `A_cell · H_m · count` equals the rice in the pan.
/// Tolerance: the count over all runs is binomial(331 000, p = f/H_m); its relative standard
/// error is √((1 − p)/(p · 331 000)) ≈ 0.32 %; we allow 4 standard errors (≈ 1.3 %).
#[test]
fn expected_drawn_volume_of_a_thin_layer_equals_its_volume_over_seeds() {
    let runs = 1000u64;
    let (mut drawn, mut rice) = (0.0, 0.0);
    let mut p = 0.0;
    let mut points = 0;
    for seed in 1..=runs {
        let s = Simulation::new(SimConfig {
            seed,
            volume_m3: 0.0003,
            ..Default::default()
        })
        .unwrap();
        let l = &s.pan().lattice;
        drawn += s.pan().ep_count() as f64 * l.cell_area_m2 * l.spacing_m;
        rice += s.volumes().pan_m3;
        p = s.pan().height_m[0] / l.spacing_m;
        points = l.len();
        assert!(
            s.pan().mesh_height_m.iter().all(|&m| m == 0.0),
            "zone 2 draws no mesh"
        );
    }
    let trials = runs as f64 * points as f64;
    let se = ((1.0 - p) / (p * trials)).sqrt();
    let ratio = drawn / rice;
    println!(
        "P_l = {p:.4}: drawn/rice = {ratio:.5} (1 SE = {se:.5}, tolerance {:.5})",
        4.0 * se
    );
    assert!(p > 0.0 && p < 1.0, "not a zone-2 layer: f/H_m = {p}");
    assert!((ratio - 1.0).abs() < 4.0 * se, "drawn/rice = {ratio}");
}

/// 3.2, 3.3 through `existence_probability::draw`, per point: a layer whose height varies
/// from 0 to H_m across the pan (every point in zone 2), redrawn 4000 times with fresh
/// decisions. Each point is drawn with frequency `f/H_m` (allowed 5 binomial standard errors,
/// `√(p(1 − p)/4000)`, plus 1e-3), and the mean drawn volume equals the layer's volume
/// within 4 standard errors of the total.
#[test]
fn each_thin_point_is_drawn_with_probability_f_over_h_m() {
    let pan = Container::round_pan();
    let l = Lattice::new(&pan, LatticeSpec::Ring { rings: 10 }).unwrap();
    let mut h = Heap::new(pan.clone(), l.clone());
    let hm = l.spacing_m;
    let r = pan.inradius_m();
    for i in 0..l.len() {
        h.height_m[i] = hm * (l.x[i] + r) / (2.0 * r) * 0.999;
    }
    h.previous_height_m.clone_from(&h.height_m);
    let trials = 4000u64;
    let mut hits = vec![0u32; l.len()];
    let mut drawn_volume = 0.0;
    for t in 0..trials {
        h.drawn.iter_mut().for_each(|d| *d = UNDECIDED);
        existence_probability::draw(
            &mut h,
            &DrawSettings {
                seed: 7,
                stream: t,
                dt_s: REFERENCE_FRAME_S,
                stillness_m: 0.0,
            },
        );
        for (k, d) in h.drawn.iter().enumerate() {
            hits[k] += (*d == 1) as u32;
        }
        drawn_volume += h.ep_count() as f64 * l.cell_area_m2 * hm;
    }
    let mut worst: f64 = 0.0;
    for (i, (&f, &n)) in h.height_m.iter().zip(&hits).enumerate() {
        let p = f / hm;
        let freq = n as f64 / trials as f64;
        let se = (p * (1.0 - p) / trials as f64).sqrt();
        worst = worst.max((freq - p).abs() / (se + 1e-9));
        assert!(
            (freq - p).abs() <= 5.0 * se + 1e-3,
            "point {i}: drawn {freq:.4} of the time, P_l = {p:.4}"
        );
    }
    let rice = l.cell_area_m2 * h.height_m.iter().sum::<f64>();
    let var: f64 = h.height_m.iter().map(|f| (f / hm) * (1.0 - f / hm)).sum();
    let se = (var / trials as f64).sqrt() / (rice / (l.cell_area_m2 * hm));
    let ratio = drawn_volume / trials as f64 / rice;
    println!("per-point worst deviation {worst:.2} SE; drawn/rice = {ratio:.5} (1 SE {se:.5})");
    assert!((ratio - 1.0).abs() < 4.0 * se, "drawn/rice = {ratio}");
}

/// 3.2, 3.3 after `set_pan_heights`: new heights are new rice, so their particles must be
/// drawn for the new heights. A 0.2 L layer (P_l ≈ 0.16) replaced by a 0.9 H_m layer should
/// draw about 0.9 of the points (mean over 50 seeds within 5 standard errors), not keep the
/// old decisions.
#[test]
fn replaced_heights_are_drawn_for_their_new_height() {
    let (mut count, mut points, runs) = (0usize, 0usize, 50u64);
    for seed in 1..=runs {
        let mut s = Simulation::new(SimConfig {
            seed,
            volume_m3: 0.0002,
            ..Default::default()
        })
        .unwrap();
        let n = s.pan().lattice.len();
        let hm = s.pan().lattice.spacing_m;
        s.set_pan_heights(&vec![0.9 * hm; n]).unwrap();
        s.step(1.0 / HZ, level()).unwrap();
        count += s.pan().ep_count();
        points += n;
    }
    let p = 0.9;
    let freq = count as f64 / points as f64;
    let se = (p * (1.0 - p) / points as f64).sqrt();
    println!("after set_pan_heights(0.9 H_m): drawn fraction {freq:.4} (expected {p})");
    assert!(
        (freq - p).abs() < 5.0 * se,
        "drawn fraction {freq}, expected {p}"
    );
}

/// 3.1 takes `|f_t − f_(t−1)|` per 1/60 s with the step's own dt, so a caller that varies dt
/// (the C ABI lets it) draws a step exactly as a caller that always stepped at that dt.
/// Three pans rest 60 steps at 1/30, 1/240 and 1/120 s, are given the same steep cone (45°,
/// past θ, so the collapse moves its zone-1 points), and take one step of 1/120 s: the
/// particles and the mesh must be the same bits. With the mean dt of the run instead, the
/// slow and fast histories would scale P_h wrongly and draw differently.
#[test]
fn a_variable_dt_caller_gets_p_h_from_the_current_steps_dt() {
    let draw_after = |history_dt: f64| {
        let mut sim = Simulation::new(SimConfig::default()).unwrap();
        for _ in 0..60 {
            sim.step(history_dt, level()).unwrap();
        }
        let l = &sim.pan().lattice;
        let cone: Vec<f64> = (0..l.len())
            .map(|i| (0.06 - (l.x[i] * l.x[i] + l.z[i] * l.z[i]).sqrt()).max(0.0))
            .collect();
        sim.set_pan_heights(&cone).unwrap();
        sim.step(1.0 / HZ, level()).unwrap();
        let p = sim.pan();
        let hm = p.lattice.spacing_m;
        // Zone-1 points the step moved: where P_h is neither 0 nor (necessarily) 1.
        let moving = (0..p.lattice.len())
            .filter(|&i| p.height_m[i] > hm && p.height_m[i] != p.previous_height_m[i])
            .count();
        (p.ep_particles.clone(), p.mesh_height_m.clone(), moving)
    };
    let (steady_particles, steady_mesh, moving) = draw_after(1.0 / HZ);
    assert!(moving > 0, "the cone's collapse moves zone-1 points");
    for history_dt in [1.0 / 30.0, 1.0 / 240.0] {
        let (particles, mesh, _) = draw_after(history_dt);
        assert_eq!(
            particles, steady_particles,
            "after a history at {history_dt} s the particles differ"
        );
        assert_eq!(
            mesh, steady_mesh,
            "after a history at {history_dt} s the mesh differs"
        );
    }
}
