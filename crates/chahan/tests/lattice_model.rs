//! The lattice model step (thesis 2.1–2.17, model.md §3 and §7.1): under a steady in-plane
//! force the group's centroid moves along the force (2.2–2.5, 2.13–2.15), the rice piles
//! against the wall it is pushed into, the motion stops once the rice rests against the wall,
//! nothing slides below static friction (2.12), and the volume correction keeps the volume
//! (2.16, 2.17).
//!
//! What stops the rice in the default model is not 2.6–2.11 (`a = T − |N'_s|` stays well
//! above 0 for a serving this thin, and the rice stops as well with no wall reaction at all)
//! but `Sliding::stop_at_wall` (`sliding.rs`): once the repose collapse's pile limit sends back
//! at least half of what the push added (`HELD_PILE_FRACTION`), or the step moves the centroid
//! by a tenth of the slide or less (`REST_SHIFT_FRACTION`), the step is undone and the group
//! rests until the force turns by more than `REST_TOLERANCE_RAD` (the resting latch). The
//! unit tests in `sliding.rs` test each of these rules by name.
//!
//! Default scene: round pan Ø0.325 m, wall 0.064 m, ring lattice n = 10 (331 points), 0.8 L
//! of rice spread evenly (9.6 mm deep, wall to wall), θ = 35°, μ_s = 0.36 (atan μ_s = 19.8°),
//! μ_k = 0.30. Tilts ramp smoothly over 1 s.

mod common;

use chahan::{Model, SimConfig, Simulation};
use common::*;

const HZ: f64 = 120.0;
/// Points this close to the wall count as "near the wall", m.
const NEAR_WALL_M: f64 = 0.03;

fn sim(model: Model) -> Simulation {
    Simulation::new(SimConfig {
        model,
        ..Default::default()
    })
    .unwrap()
}

fn radius(sim: &Simulation) -> f64 {
    sim.config().container.inradius_m()
}

/// Ramps the tilt 0 → `deg` over 1 s and holds it; `each(sim, t)` after every step.
fn tilt_and_hold(
    sim: &mut Simulation,
    deg: f64,
    duration_s: f64,
    each: impl FnMut(&Simulation, f64),
) {
    run_tilt(sim, HZ, duration_s, |t| deg * smoothstep(t), each);
}

/// 2.2–2.5, 2.13–2.17: a tilt of 30° (past atan μ_s = 19.8°) moves the centroid along the
/// force (+x, never back, never sideways), and the rice piles up against the +x wall while the
/// −x side empties.
#[test]
fn steady_tilt_moves_the_centroid_downhill_and_piles_rice_against_the_low_wall() {
    let mut s = sim(Model::Thesis);
    let r = radius(&s);
    let f0 = s.pan().height_m[0];
    let mut prev = centroid(&s);
    let mut worst_back = 0.0f64;
    let mut worst_side = 0.0f64;
    tilt_and_hold(&mut s, 30.0, 4.0, |s, _| {
        let c = centroid(s);
        worst_back = worst_back.max(prev[0] - c[0]);
        worst_side = worst_side.max(c[1].abs());
        prev = c;
    });
    let c = centroid(&s);
    let near_low = mean_height_where(&s, |x, _| x > r - NEAR_WALL_M);
    let near_high = mean_height_where(&s, |x, _| x < -(r - NEAR_WALL_M));
    println!(
        "30°: centroid x {:.4} m; mean height near +x wall {:.4} m, near −x wall {:.4} m (initial {:.4} m)",
        c[0], near_low, near_high, f0
    );
    assert!(c[0] > 0.02, "centroid moved only {:.4} m along +x", c[0]);
    assert!(
        worst_back < 1e-9,
        "centroid moved back against the force by {worst_back} m"
    );
    // The relaxation sweeps run in lattice order, so the mirror symmetry z → −z holds only to
    // rounding of the sweep order: allow 1 % of the motion along the force.
    assert!(
        worst_side < 0.01 * c[0],
        "centroid moved sideways by {worst_side} m (along the force {} m)",
        c[0]
    );
    assert!(
        near_low > 1.5 * f0,
        "no pile at the +x wall: {near_low} vs {f0}"
    );
    assert!(
        near_high < 0.5 * f0,
        "the −x side did not empty: {near_high} vs {f0}"
    );
}

/// `Sliding::stop_at_wall` (not 2.9–2.11, see the module doc): once the rice rests against
/// the wall, within a few seconds of reaching the tilt (1 s ramp to 30°, then held), the slide
/// speed and the centroid shift fall to zero for good, and the step on which it stops reports
/// `wall_share` = 1. (While the tilt still grows the rice may stop and restart.) Fails with
/// `stop_at_wall` never stopping the group, or without the pile limit.
#[test]
fn motion_stops_once_the_rice_rests_against_the_wall() {
    let mut s = sim(Model::Thesis);
    let mut steps = Vec::new();
    let mut a_seen = Vec::new();
    tilt_and_hold(&mut s, 30.0, 5.0, |s, t| {
        let st = s.stats();
        let moving = st.slide_speed_m_s > 0.0 || st.centroid_shift_m.abs() > 0.0;
        steps.push((t, moving, st.wall_share));
        a_seen.push(st.semi_major_m);
    });
    let last = steps
        .iter()
        .rposition(|s| s.1)
        .expect("the rice never slid");
    let (t_last, _, _) = steps[last];
    let a_last = a_seen[last];
    let (t_stop, _, share) = *steps.get(last + 1).expect("still sliding at the end");
    println!("30°: last moving step at t = {t_last:.3} s (tilt reached at 1 s), stopped at {t_stop:.3} s with wall_share {share}; 2.11's a on the last moving step {a_last:.4} m of T = {:.4} m", s.config().params.reach_m);
    assert!(
        t_last < 4.0,
        "still sliding {:.2} s after the tilt was reached",
        t_last - 1.0
    );
    assert_eq!(
        share, 1.0,
        "the stopping step must report that the wall took everything"
    );
}

/// `StepStats::wall_share` is documented as "0 free, 1 at rest on the wall": while the rice
/// keeps resting against the wall under the same force it should read 1 on every step.
#[test]
fn wall_share_stays_one_while_the_rice_rests_on_the_wall() {
    let mut s = sim(Model::Thesis);
    let mut shares = Vec::new();
    tilt_and_hold(&mut s, 30.0, 5.0, |s, t| {
        if t > 4.0 {
            shares.push(s.stats().wall_share);
        }
    });
    let off = shares.iter().filter(|&&w| w != 1.0).count();
    assert_eq!(
        off,
        0,
        "{off} of {} held steps report wall_share ≠ 1 (first {:?})",
        shares.len(),
        shares.first()
    );
}

/// §7.1 and 2.6–2.11: with rice touching the wall all round, the printed 2.6 (contact
/// centroid ≈ pan centre, full |V_s| in an arbitrary direction) refuses the push and the rice
/// barely moves, while the thesis model (only the pressed contact counts) slides it.
#[test]
fn full_pan_slides_in_the_thesis_model_but_barely_as_printed() {
    let shift = |model| {
        let mut s = sim(model);
        assert!(
            s.pan().height_m.iter().all(|&f| f > 0.0),
            "the serving must cover the floor wall to wall"
        );
        tilt_and_hold(&mut s, 30.0, 4.0, |_, _| {});
        centroid(&s)[0]
    };
    let thesis = shift(Model::Thesis);
    let strict = shift(Model::ThesisStrict);
    println!("full pan at 30°: centroid shift thesis {thesis:.4} m, thesis-strict {strict:.4} m");
    assert!(thesis > 0.01, "thesis model moved it only {thesis} m");
    assert!(strict.abs() < 0.003, "printed model moved it {strict} m");
    assert!(thesis > 10.0 * strict.abs());
}

/// Rice resting against the low wall stays where it is while the tilt is held, bit for bit:
/// each step's push is undone by `Sliding::stop_at_wall` (or not tried, under the resting
/// latch), so no height changes at all. Without `stop_at_wall` the pile limit and the
/// height-moment cap hold it only to rounding (heights creep by ≈ 3e-11 m in 5 s), which this
/// test refuses; without those as well, by ≈ 1 cm.
#[test]
fn rice_resting_against_the_low_wall_stays_put_while_held() {
    let mut s = sim(Model::Thesis);
    tilt_and_hold(&mut s, 30.0, 3.0, |_, _| {});
    let c0 = centroid(&s);
    let h0 = s.pan().height_m.clone();
    let mut worst = 0.0f64;
    run_tilt(
        &mut s,
        HZ,
        5.0,
        |_| 30.0,
        |s, _| {
            let c = centroid(s);
            worst = worst.max((c[0] - c0[0]).abs()).max((c[1] - c0[1]).abs());
        },
    );
    let dh = s
        .pan()
        .height_m
        .iter()
        .zip(&h0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("held 5 s at 30°: centroid drift {worst:e} m, largest height change {dh:e} m");
    assert_eq!(worst, 0.0, "centroid drifted {worst} m while held");
    assert_eq!(dh, 0.0, "heights changed by {dh} m while held");
}

/// 2.12: below static friction (`F < F'_s`: a 15° tilt, under atan 0.36 = 19.8°) the
/// deformation surface has no height and nothing moves.
#[test]
fn below_static_friction_nothing_slides() {
    let mut s = sim(Model::Thesis);
    let h0 = s.pan().height_m.clone();
    let mut moved = 0.0f64;
    tilt_and_hold(&mut s, 15.0, 3.0, |s, _| {
        moved = moved
            .max(s.stats().slide_speed_m_s)
            .max(s.stats().centroid_shift_m.abs());
    });
    assert_eq!(moved, 0.0, "rice slid below static friction");
    assert_eq!(
        s.pan().height_m,
        h0,
        "heights changed below static friction"
    );
}

/// 2.16, 2.17: the volume correction keeps the volume. Through a wall-to-wall slide
/// (±25°, nothing spills) in every model, the pan holds the initial volume to 1e-9 relative
/// at every step, and the books close (pan + air + landed = initial) to 1e-9.
#[test]
fn lattice_stage_keeps_the_volume_in_every_model() {
    let keys = [
        (0.0, 0.0),
        (1.0, 25.0),
        (3.0, 25.0),
        (5.0, -25.0),
        (7.0, -25.0),
        (8.0, 0.0),
    ];
    for model in [Model::Thesis, Model::ThesisStrict, Model::LatticeOnly] {
        let mut s = sim(model);
        let mut worst_pan = 0.0f64;
        let mut worst_closure = 0.0f64;
        let mut span = [f64::MAX, f64::MIN];
        run_tilt(
            &mut s,
            HZ,
            8.0,
            |t| eased_keys(t, &keys),
            |s, _| {
                let v = s.volumes();
                worst_pan = worst_pan.max((v.pan_m3 / v.initial_m3 - 1.0).abs());
                worst_closure = worst_closure.max(v.closure_rel_error());
                let c = centroid(s)[0];
                span = [span[0].min(c), span[1].max(c)];
            },
        );
        println!(
            "{}: centroid x from {:.4} to {:.4} m, pan volume error {worst_pan:e}, closure {worst_closure:e}",
            model.name(),
            span[0],
            span[1]
        );
        assert!(
            worst_pan <= 1e-9,
            "{}: pan volume changed by {worst_pan}",
            model.name()
        );
        assert!(
            worst_closure <= 1e-9,
            "{}: closure {worst_closure}",
            model.name()
        );
    }
}

/// Centroid x at the end of each hold of: level → +`deg` (1 s) → hold 2 s → −`deg` (2 s) →
/// hold 2 s.
fn cross(volume_m3: f64, deg: f64) -> (f64, f64) {
    let mut s = Simulation::new(SimConfig {
        volume_m3,
        ..Default::default()
    })
    .unwrap();
    let keys = [(0.0, 0.0), (1.0, deg), (3.0, deg), (5.0, -deg), (7.0, -deg)];
    let mut after_plus = 0.0;
    run_tilt(
        &mut s,
        HZ,
        7.0,
        |t| eased_keys(t, &keys),
        |s, t| {
            if (t - 3.0).abs() < 1e-9 {
                after_plus = centroid(s)[0];
            }
        },
    );
    (after_plus, centroid(&s)[0])
}

/// 2.2–2.5 and 2.12: reversing the tilt (past atan μ_s both ways) slides the rice from the +x
/// wall across the pan to the −x wall: a full serving at ±30°, half a serving at ±25°.
#[test]
fn reversed_tilt_slides_the_rice_to_the_other_wall() {
    for (volume, deg) in [(0.0008, 30.0), (0.0004, 25.0)] {
        let (plus, minus) = cross(volume, deg);
        println!("{volume} m³ at ±{deg}°: centroid x {plus:.4} m after +, {minus:.4} m after −");
        assert!(
            plus > 0.02,
            "{volume} m³ ±{deg}°: did not slide to +x ({plus})"
        );
        assert!(
            minus < -0.02,
            "{volume} m³ ±{deg}°: did not slide back to −x ({minus})"
        );
    }
}

/// The shipped `recordings/slide-wall-to-wall.jsonl` (rest 1 s, +25° by 2 s, held to 5 s,
/// through level to −25° by 7 s, held to 10 s; ±25° is past atan μ_s = 19.8° of its scene's
/// μ_s = 0.36) replayed in its own scene, a full 0.8 L serving: 2.12 says the group moves
/// whenever `F ≥ F'_s`, so it rests at the +x wall at the end of the first hold and has slid
/// back to the −x side by the end of the second.
#[test]
fn shipped_slide_wall_to_wall_brings_a_full_serving_back() {
    let rec =
        chahan::recording::parse(include_str!("../../../recordings/slide-wall-to-wall.jsonl"))
            .expect("the shipped recording parses");
    let scene = rec.scene.clone().expect("it carries its scene");
    let mut config = SimConfig::default();
    scene.apply(&mut config);
    assert_eq!(config.volume_m3, 0.0008, "a full serving");
    assert!(libm::atan(config.params.mu_static).to_degrees() < 25.0);
    let hz = scene.hz.expect("a step rate");
    // The recorded tilt of the floor normal from world y, degrees, signed towards +x.
    let tilt = |t: f64| {
        let up = rec
            .pose_at(t)
            .orientation
            .rotate(chahan::Vec3::new(0.0, 1.0, 0.0));
        libm::atan2(up.x, up.y).to_degrees()
    };
    assert!((tilt(4.0) - 25.0).abs() < 0.5 && (tilt(9.0) + 25.0).abs() < 0.5);
    let mut sim = Simulation::new(config).expect("the scene builds");
    let (mut after_plus, mut after_minus) = (None, None);
    chahan::replay::replay(&mut sim, &rec, hz, |s, _| {
        let t = s.time_s();
        if after_plus.is_none() && t >= 5.0 - 1e-9 {
            after_plus = Some(centroid(s)[0]);
        }
        if after_minus.is_none() && t >= 10.0 - 1e-9 {
            after_minus = Some(centroid(s)[0]);
        }
    })
    .expect("replays");
    let (plus, minus) = (after_plus.unwrap(), after_minus.unwrap());
    println!("slide-wall-to-wall: centroid x {plus:.4} m at 5 s, {minus:.4} m at 10 s");
    assert!(plus > 0.02, "did not slide to +x ({plus})");
    assert!(minus < -0.02, "did not slide back to −x ({minus})");
}

/// The default model's rest against the wall does not come from the wall reaction
/// (2.6–2.11): with `wall_gain` = 0 (`|N'_s|` = 0, so `a` = T always) the rice tilted to 30°
/// still comes to rest within 3 s of reaching the tilt, held by the pile limit through
/// `Sliding::stop_at_wall`, with `wall_share` = 1 from then on.
#[test]
fn rice_comes_to_rest_against_the_wall_without_any_wall_reaction() {
    let mut s = Simulation::new(SimConfig {
        params: chahan::Params {
            wall_gain: 0.0,
            ..Default::default()
        },
        ..Default::default()
    })
    .unwrap();
    let mut last_moving = None;
    let mut shares = Vec::new();
    tilt_and_hold(&mut s, 30.0, 5.0, |s, t| {
        let st = s.stats();
        if st.slide_speed_m_s > 0.0 || st.centroid_shift_m != 0.0 {
            last_moving = Some(t);
            assert!(
                (st.semi_major_m - s.config().params.reach_m).abs() < 1e-15,
                "a = {} m: the wall reaction is off, so a must be T",
                st.semi_major_m
            );
        }
        if t > 4.0 {
            shares.push(st.wall_share);
        }
    });
    let t_last = last_moving.expect("the rice never slid");
    println!("wall_gain 0, 30°: last moving step at t = {t_last:.3} s");
    assert!(
        t_last < 4.0,
        "still sliding {:.2} s after the tilt was reached",
        t_last - 1.0
    );
    assert!(shares.iter().all(|&w| w == 1.0), "{shares:?}");
}
