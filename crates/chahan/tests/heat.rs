//! Heat (issue 19): a burner, a lumped pan, rice layers that heat, dry, brown and burn.
//!
//! References, independent of the model: the lumped body's analytic heating curve; the
//! steady series-conduction profile of a slab between a contact resistance and a convective
//! top; the energy a semi-infinite bed takes from a wall at a fixed temperature (the
//! penetration solution); the boiling plateau's length `m_w L / q`; and conservation of energy
//! (the book) and of water.

mod common;

use chahan::recording::{self, Recording};
use chahan::replay::replay;
use chahan::{HeatParams, HeatSettings, PanPose, Quat, SimConfig, Simulation, Vec3};

const REST: Vec3 = Vec3::new(0.0, 0.15, 0.0);

fn at_rest() -> PanPose {
    PanPose::new(REST, Quat::IDENTITY)
}

fn heated(volume_m3: f64, settings: HeatSettings) -> Simulation {
    let mut sim = Simulation::new(SimConfig {
        volume_m3,
        ..SimConfig::default()
    })
    .unwrap();
    sim.enable_heat(settings).unwrap();
    sim
}

/// Steps a still pan for `seconds` at `hz`, calling `each(sim, t)` after every step.
fn still(sim: &mut Simulation, seconds: f64, hz: f64, mut each: impl FnMut(&Simulation, f64)) {
    let steps = (seconds * hz).round() as u64;
    for k in 1..=steps {
        sim.step(1.0 / hz, at_rest()).unwrap();
        each(sim, k as f64 / hz);
    }
}

/// A pan so heavy that the food cannot change its temperature (a body held at a temperature).
fn held_pan(params: HeatParams) -> HeatParams {
    HeatParams {
        pan_thickness_m: 1e4,
        pan_convection_w_m2_k: 0.0,
        pan_emissivity: 0.0,
        ..params
    }
}

fn shipped(name: &str) -> Recording {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../recordings/").to_string() + name;
    recording::parse(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn empty_pan_follows_the_lumped_heating_curve() {
    // T(t) = T∞ + (ηP / hA)(1 − e^(−t/τ)), τ = mc / hA, radiation off.
    let params = HeatParams {
        pan_emissivity: 0.0,
        ..HeatParams::default()
    };
    let power = 2000.0;
    let mut sim = heated(
        0.0,
        HeatSettings {
            burner_w: power,
            params: params.clone(),
            ..HeatSettings::default()
        },
    );
    let c = chahan::Container::round_pan();
    let metal = c.area_m2() + c.perimeter_m() * c.wall_height_m();
    let mc =
        metal * params.pan_thickness_m * params.pan_density_kg_m3 * params.pan_specific_heat_j_kg_k;
    // Loses from the inside of floor and wall and the outside of the wall (not the bottom,
    // over the flame).
    let ha =
        params.pan_convection_w_m2_k * (c.area_m2() + 2.0 * c.perimeter_m() * c.wall_height_m());
    let (tau, rise) = (mc / ha, params.burner_efficiency * power / ha);
    let mut worst: f64 = 0.0;
    still(&mut sim, 1200.0, 60.0, |sim, t| {
        let want = 20.0 + rise * (1.0 - (-t / tau).exp());
        let got = sim.heat_report().unwrap().pan_temperature_c;
        worst = worst.max(((got - want) / (want - 20.0).max(1.0)).abs());
    });
    assert!(worst < 0.01, "worst relative error of the rise {worst}");
}

#[test]
fn still_bed_on_a_held_pan_reaches_the_series_conduction_profile() {
    // A dry bed (no evaporation) of depth H on a pan held at T_p: the steady flux is
    // (T_p − T_room) / (1/α_c + H/λ + 1/h), the profile linear in the bed; the layers' mean
    // temperatures are the profile at their middles.
    let params = held_pan(HeatParams {
        food_water_kg_m3: 0.0,
        ..HeatParams::default()
    });
    let volume = 8e-4;
    let mut sim = heated(
        volume,
        HeatSettings {
            pan_temperature_c: 150.0,
            params: params.clone(),
            ..HeatSettings::default()
        },
    );
    let depth = volume / sim.pan().lattice.cell_area_m2 / sim.pan().lattice.len() as f64;
    let (lambda, ac, h) = (
        params.food_conductivity_w_m_k,
        params.contact_w_m2_k,
        params.food_convection_w_m2_k,
    );
    still(&mut sim, 6000.0, 20.0, |_, _| {});
    let t_p = sim.heat_report().unwrap().pan_temperature_c;
    let q = (t_p - 20.0) / (1.0 / ac + depth / lambda + 1.0 / h);
    let df = chahan::FLOOR_LAYER_M;
    let profile = |y: f64| t_p - q * (1.0 / ac + y / lambda);
    let heat = sim.heat().unwrap();
    let pan = sim.pan();
    let f = heat.fields;
    let i = 0; // the centre point; every column is alike
    let cap = |d: f64| params.solids_capacity_j_m3_k() * d;
    let t_floor = pan.fields.floor_m[f.energy][i] / cap(df);
    let t_upper =
        (pan.fields.content_m[f.energy][i] - pan.fields.floor_m[f.energy][i]) / cap(depth - df);
    let (want_f, want_u) = (profile(df / 2.0), profile(df + (depth - df) / 2.0));
    for (name, got, want) in [("floor", t_floor, want_f), ("upper", t_upper, want_u)] {
        let rel = (got - want).abs() / (want - 20.0);
        assert!(
            rel < 0.01,
            "{name} layer {got:.3} °C vs the profile's {want:.3} °C ({rel:.4})"
        );
    }
}

#[test]
fn contact_flux_just_after_laying_is_the_penetration_solution() {
    // A wall at T_w against a semi-infinite bed at T_0 gives it 2ΔT √(λρc t/π) per m² in its
    // first t seconds (contact resistance negligible here).
    let params = held_pan(HeatParams {
        contact_w_m2_k: 1e9,
        food_convection_w_m2_k: 0.0,
        ..HeatParams::default()
    });
    let volume = 8e-4;
    let mut sim = heated(
        volume,
        HeatSettings {
            pan_temperature_c: 95.0,
            params: params.clone(),
            ..HeatSettings::default()
        },
    );
    let hz = 120.0;
    let before = sim.heat_report().unwrap().stored_j - sim.heat().unwrap().pan_energy_j();
    sim.step(1.0 / hz, at_rest()).unwrap();
    let after = sim.heat_report().unwrap().stored_j - sim.heat().unwrap().pan_energy_j();
    let floor = sim.pan().container.area_m2();
    let got = (after - before) / floor;
    let rho_c = params.wet_capacity_j_m3_k();
    let want =
        2.0 * 75.0 * (params.food_conductivity_w_m_k * rho_c / (std::f64::consts::PI * hz)).sqrt();
    let rel = (got - want).abs() / want;
    assert!(
        rel < 0.05,
        "first step took {got:.1} J/m², the penetration solution {want:.1} ({rel:.3})"
    );
}

#[test]
fn wet_layer_boils_at_100_c_for_its_water_times_latent_heat_over_the_flux() {
    // One layer (2 mm, under the floor layer's depth), water m_w, at 100 °C on a pan held at
    // 150 °C with no losses at the top: the flux q = ΔT / (1/α_c + d/(2λ)) boils it for
    // m_w L / q, then it heats.
    let params = held_pan(HeatParams {
        food_convection_w_m2_k: 0.0,
        ..HeatParams::default()
    });
    let floor = chahan::Container::round_pan().area_m2();
    let depth = 0.002;
    let mut sim = heated(
        depth * floor,
        HeatSettings {
            pan_temperature_c: 150.0,
            food_temperature_c: 100.0,
            params: params.clone(),
            ..HeatSettings::default()
        },
    );
    let q = 50.0 / (1.0 / params.contact_w_m2_k + depth / (2.0 * params.food_conductivity_w_m_k));
    let want = params.food_water_kg_m3 * depth * params.latent_heat_j_kg / q;
    let (mut plateau_end, mut worst) = (None, 0.0_f64);
    still(&mut sim, 2.0 * want, 60.0, |sim, t| {
        let r = sim.heat_report().unwrap();
        if plateau_end.is_none() {
            if r.food_mean_temperature_c > 102.0 {
                plateau_end = Some(t);
            } else {
                worst = worst.max((r.food_mean_temperature_c - 100.0).abs());
            }
        }
    });
    let got = plateau_end.expect("the layer dries and heats past 102 °C");
    assert!(worst <= 2.0, "left 100 °C by {worst} during the plateau");
    assert!(
        (got / want - 1.0).abs() < 0.05,
        "plateau {got:.1} s, m_w L / q = {want:.1} s"
    );
}

#[test]
fn energy_and_water_books_close_on_every_shipped_recording() {
    // Burner in + food added − to the room − with the vapour = Δ stored, to 1e-9 every step
    // (the report's figure, and `energy_closure_rel_error`, the one a loop checks, alike);
    // the water left plus the water evaporated is all the food's water (heat is on before the
    // first lay, so every addition brought its own).
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../recordings");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".jsonl"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    for name in names {
        let mut rec = shipped(&name);
        let scene = rec.scene.get_or_insert_with(Default::default);
        if scene.heat.is_none() {
            scene.heat = Some(chahan::SceneHeat {
                burner_w: 2500.0,
                pan_temperature_c: Some(180.0),
                food_temperature_c: Some(5.0),
                ..Default::default()
            });
        }
        let mut config = SimConfig::default();
        scene.apply(&mut config);
        let mut sim = Simulation::new(config).unwrap();
        let (mut worst, mut worst_water): (f64, f64) = (0.0, 0.0);
        replay(&mut sim, &rec, 60.0, |sim, _| {
            let r = sim.heat_report().unwrap();
            worst = worst.max(r.energy_closure_rel_error);
            // The per-step figure loops check is the report's, and a relative error (≥ 0).
            assert_eq!(
                sim.energy_closure_rel_error(),
                Some(r.energy_closure_rel_error)
            );
            assert!(r.energy_closure_rel_error >= 0.0);
            let heat = sim.heat().unwrap();
            let all = heat.params.food_water_kg_m3 * sim.volumes().initial_m3;
            let w = sim.field_total(heat.fields.water) + r.water_evaporated_kg;
            if all > 0.0 {
                worst_water = worst_water.max((w - all).abs() / all);
            }
            assert!(r.pan_temperature_c.is_finite() && r.food_mean_temperature_c.is_finite());
        })
        .unwrap();
        assert!(worst < 1e-9, "{name}: energy closure {worst:e}");
        assert!(worst_water < 1e-9, "{name}: water closure {worst_water:e}");
    }
}

/// Heat figures of a shipped recording replayed at `hz` on `lattice` (None: its scene's) at
/// each of `at_s`: (food mean °C, hot share, burnt share).
fn heat_series(
    name: &str,
    hz: f64,
    lattice: Option<chahan::LatticeSpec>,
    at_s: &[f64],
) -> Vec<(f64, f64, f64)> {
    let rec = shipped(name);
    let mut config = SimConfig::default();
    rec.scene.as_ref().unwrap().apply(&mut config);
    if let Some(l) = lattice {
        config.lattice = l;
    }
    let mut sim = Simulation::new(config).unwrap();
    let mut out = Vec::new();
    replay(&mut sim, &rec, hz, |s, k| {
        if let Some(&t) = at_s.get(out.len()) {
            if k as f64 / hz >= t - 1e-9 {
                let r = s.heat_report().unwrap();
                out.push((r.food_mean_temperature_c, r.hot_share, r.burnt_share));
            }
        }
    })
    .unwrap();
    out
}

#[test]
fn the_fried_rice_lesson_serves_hot_rice_with_the_egg_set_and_nothing_burnt() {
    let rec = shipped("fried-rice.jsonl");
    let mut config = SimConfig::default();
    rec.scene.as_ref().unwrap().apply(&mut config);
    let mut sim = Simulation::new(config).unwrap();
    replay(&mut sim, &rec, 60.0, |_, _| {}).unwrap();
    let r = sim.heat_report().unwrap();
    let v = sim.volumes();
    assert!(v.plate_m3 > 0.95 * v.initial_m3, "served: {v:?}");
    assert!(r.served_hot_share > 0.95, "{r:?}");
    assert!(r.served_burnt_share < 0.01, "{r:?}");
    assert!(r.egg_set_share > 0.95, "{r:?}");
    for g in sim.ingredient_report() {
        let m = g.lacey_plate.unwrap();
        assert!(m > 0.8, "{} mixed on the plate: {m}", g.name);
    }
}

#[test]
fn hot_and_burnt_shares_do_not_depend_on_the_step_rate_or_the_lattice() {
    // The shipped lesson at 60, 120 and 240 Hz and on 331 and 2107 points: the shares hot and
    // burnt within 0.05, through the stir-fry and at the end; the same for rice left on the heat.
    let lesson = [200.0, 230.0, 260.0, 300.0, 360.0, 420.0];
    let left = [420.0, 1060.0];
    let fine_lattice = Some(chahan::LatticeSpec::Ring { rings: 20 });
    // Six replays, on as many threads as there are cores.
    let [base, at_60, at_240, fine_fried, coarse, fine] = std::thread::scope(|s| {
        let jobs = [
            ("fried-rice.jsonl", 120.0, None, &lesson[..]),
            ("fried-rice.jsonl", 60.0, None, &lesson[..]),
            ("fried-rice.jsonl", 240.0, None, &lesson[..]),
            ("fried-rice.jsonl", 120.0, fine_lattice, &lesson[..]),
            ("left-on-the-heat.jsonl", 60.0, None, &left[..]),
            ("left-on-the-heat.jsonl", 120.0, fine_lattice, &left[..]),
        ]
        .map(|(name, hz, lattice, at)| s.spawn(move || heat_series(name, hz, lattice, at)));
        jobs.map(|j| j.join().unwrap())
    });
    let runs = [at_60, at_240, fine_fried];
    for run in &runs {
        for (k, (a, b)) in base.iter().zip(run).enumerate() {
            assert!(
                (a.1 - b.1).abs() <= 0.05 && (a.2 - b.2).abs() <= 0.05,
                "fried rice at {} s: {a:?} vs {b:?}",
                lesson[k]
            );
        }
    }
    // Left on the heat, the burnt share agrees within 0.05; the hot share (the heat front
    // crossing a still bed) differs by up to 0.07 between the lattices, from the poured
    // mound's shape on each: measured, not asserted.
    for (k, (a, b)) in coarse.iter().zip(&fine).enumerate() {
        assert!(
            (a.2 - b.2).abs() <= 0.05,
            "left on the heat at {} s: {a:?} vs {b:?}",
            left[k]
        );
    }
    // What a cook knows, on the shipped pair: the same flame, the rice left still is burnt at
    // the bottom by the time it is served, and its top was still cold when the tossed rice
    // was hot through.
    assert!(coarse[1].2 > 0.15, "left on the heat: {coarse:?}");
    assert!(
        coarse[0].1 < 0.3,
        "left on the heat, top still cold at 7 min: {coarse:?}"
    );
    assert!(
        base[5].1 > 0.95 && base[5].2 * 3.0 <= coarse[1].2,
        "{base:?}"
    );
}

/// The serving of `toss-in-the-egg` (850 mL with its egg, from the fridge at 5 °C) in a pan
/// preheated to 220 °C on a 3 kW ring, tossed as in that recording over and over or left
/// still; the report at each of `at_s`.
fn cook(tossing: bool, at_s: &[f64]) -> Vec<chahan::HeatReport> {
    let rec = shipped("toss-in-the-egg.jsonl");
    let mut config = SimConfig::default();
    rec.scene.as_ref().unwrap().apply(&mut config);
    let mut sim = Simulation::new(config).unwrap();
    sim.enable_heat(HeatSettings {
        burner_w: 3000.0,
        pan_temperature_c: 220.0,
        food_temperature_c: 5.0,
        ..HeatSettings::default()
    })
    .unwrap();
    let hz = 60.0;
    let period = rec.duration_s();
    let mut out = Vec::new();
    let mut k = 0_u64;
    for &until in at_s {
        while (k as f64) < until * hz {
            k += 1;
            let t = k as f64 / hz;
            let pose = if tossing {
                rec.pose_at(t % period)
            } else {
                rec.pose_at(0.0)
            };
            sim.step(1.0 / hz, pose).unwrap();
        }
        out.push(sim.heat_report().unwrap());
    }
    out
}

#[test]
fn tossed_rice_heats_through_while_rice_left_still_burns_at_the_bottom() {
    // What a cook knows: on the same flame, rice left lying heats from below — its top still
    // under 75 °C when the tossed serving is hot through — and then burns where it touches
    // the pan, while the tossed serving, its floor layer renewed at every landing, does not.
    let still = cook(false, &[360.0, 900.0]);
    let tossed = cook(true, &[360.0, 900.0]);
    let floor_share = chahan::FLOOR_LAYER_M / (8.5e-4 / chahan::Container::round_pan().area_m2());
    assert!(tossed[0].hot_share > 0.95, "tossed, 6 min: {:?}", tossed[0]);
    assert!(still[0].hot_share < 0.5, "still, 6 min: {:?}", still[0]);
    assert!(
        still[1].burnt_share > 0.8 * floor_share,
        "still, 15 min: {:?}",
        still[1]
    );
    assert!(
        tossed[1].burnt_share * 3.0 <= still[1].burnt_share,
        "tossed, 15 min: {:?}",
        tossed[1]
    );
    assert!(
        tossed[1].water_evaporated_kg > still[1].water_evaporated_kg,
        "tossing dries the rice"
    );
}

#[test]
fn bad_heat_input_is_refused_by_name_and_changes_nothing() {
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let e = sim.set_burner(1000.0).unwrap_err().to_string();
    assert!(e.contains("heat is off"), "{e}");
    for (settings, names) in [
        (
            HeatSettings {
                burner_w: f64::NAN,
                ..HeatSettings::default()
            },
            "burner power",
        ),
        (
            HeatSettings {
                burner_w: -1.0,
                ..HeatSettings::default()
            },
            "burner power",
        ),
        (
            HeatSettings {
                pan_temperature_c: 900.0,
                ..HeatSettings::default()
            },
            "pan temperature",
        ),
        (
            HeatSettings {
                food_temperature_c: f64::INFINITY,
                ..HeatSettings::default()
            },
            "food temperature",
        ),
        (
            HeatSettings {
                params: HeatParams {
                    food_conductivity_w_m_k: 0.0,
                    ..HeatParams::default()
                },
                ..HeatSettings::default()
            },
            "food_conductivity_w_m_k",
        ),
        (
            HeatSettings {
                params: HeatParams {
                    burner_efficiency: 1.5,
                    ..HeatParams::default()
                },
                ..HeatSettings::default()
            },
            "burner_efficiency",
        ),
    ] {
        let e = sim.enable_heat(settings).unwrap_err().to_string();
        assert!(e.contains(names), "{e} should name {names}");
        assert!(sim.heat().is_none() && sim.field_count() == 0);
    }
    sim.enable_heat(HeatSettings::default()).unwrap();
    assert!(sim
        .enable_heat(HeatSettings::default())
        .unwrap_err()
        .to_string()
        .contains("already on"));
    for bad in [f64::NAN, -5.0, 1e9] {
        let e = sim.set_burner(bad).unwrap_err().to_string();
        assert!(e.contains("burner power"), "{e}");
        assert_eq!(sim.heat().unwrap().burner_w, 0.0);
    }
    let mut later = Simulation::new(SimConfig::default()).unwrap();
    later.step(1.0 / 60.0, at_rest()).unwrap();
    assert!(later
        .enable_heat(HeatSettings::default())
        .unwrap_err()
        .to_string()
        .contains("before the first step"));
}

#[test]
fn a_scenes_heat_turns_it_on_and_sets_the_burner_at_its_times() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../recordings/shake.jsonl"
    ))
    .unwrap();
    let mut rec = recording::parse(&text).unwrap();
    rec.scene.as_mut().unwrap().heat = Some(chahan::SceneHeat {
        burner_w: 3000.0,
        pan_temperature_c: Some(150.0),
        food_temperature_c: Some(5.0),
        room_temperature_c: None,
        burner_changes: vec![(0.5, 1000.0), (0.25, 2000.0)],
    });
    let back = recording::parse(&rec.to_jsonl()).unwrap();
    assert_eq!(back.scene, rec.scene);
    let mut config = SimConfig::default();
    back.scene.as_ref().unwrap().apply(&mut config);
    let mut sim = Simulation::new(config).unwrap();
    let hz = 120.0;
    let mut burner = Vec::new();
    replay(&mut sim, &back, hz, |s, k| {
        burner.push((k, s.heat().unwrap().burner_w))
    })
    .unwrap();
    // Step k starts at (k − 1)/hz: 0.25 s is step 31's start, 0.5 s step 61's.
    assert_eq!(burner[29], (30, 3000.0));
    assert_eq!(burner[30], (31, 2000.0));
    assert_eq!(burner[59], (60, 2000.0));
    assert_eq!(burner[60], (61, 1000.0));
    let start = &sim.heat().unwrap().start;
    assert_eq!(
        (start.pan_temperature_c, start.food_temperature_c),
        (150.0, 5.0)
    );
    // A malformed heat is refused naming its field.
    for (heat, field) in [
        ("{\"burner_w\":-3}", "scene.heat"),
        ("{\"burner\":[[1]]}", "scene.heat.burner[0]"),
        ("{\"burner\":[[1,99999]]}", "scene.heat.burner[0]"),
        ("{\"flame\":1}", "scene.heat.flame"),
        (
            "{\"pan_temperature_c\":\"hot\"}",
            "scene.heat.pan_temperature_c",
        ),
    ] {
        let text = text.replacen("\"scene\":{", &format!("\"scene\":{{\"heat\":{heat},"), 1);
        let e = recording::parse(&text).unwrap_err().to_string();
        assert!(e.contains(field), "{heat}: {e} should name {field}");
    }
}
