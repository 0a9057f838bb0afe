//! Fields that ride on the rice (the per-point store of `heightfield::heap::Fields`): a field
//! registered on the serving is carried by every stage with the volume it moves — the slide,
//! the flow, the pile limit, the spill and its carry, the free-fall particles, the toss's
//! airborne sheet, the tool's push and scoop and its own heap, the plate's and the counter's
//! heaps — without any stage knowing what the field is.
//!
//! References, independent of the model: a conserved quantity's total does not change
//! (pan + plate + counter + tool + air, to 1e-9 relative), and a quantity carried with the
//! volume it rides on, and only mixed, never takes a value outside the range of the values it
//! was mixed from (a share registered in [0.2, 0.9] stays there; a field that is 1 everywhere
//! stays 1 everywhere).

use chahan::recording::{self, Recording};
use chahan::replay::replay;
use chahan::{Model, SimConfig, Simulation};

/// Values are judged where at least this much rice lies, m: at a point the stages have all
/// but emptied, `content / height` is a ratio of two roundings.
const JUDGED_HEIGHT_M: f64 = 1e-9;
/// Parcels are judged from this volume up, m³ (the same, for a particle or a column).
const JUDGED_VOLUME_M3: f64 = 1e-13;
/// Heights below this are snapped to zero (`chahan::internals::heap::HEIGHT_EPSILON_M`: no
/// subnormals), and the next volume correction restores that volume without any field: a
/// body's values may move by up to `HEIGHT_EPSILON_M × floor area / its volume` per step
/// (measured: 3.5e-9 in a pan all but emptied by a toss, 1.4e-7 m³ left, bound 1.6e-7).
const SNAPPED_HEIGHT_M: f64 = chahan::internals::heap::HEIGHT_EPSILON_M;

fn shipped() -> Vec<(String, Recording)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../recordings");
    let mut out: Vec<(String, Recording)> = std::fs::read_dir(dir)
        .expect("the shipped recordings")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        // Not the fried-rice lesson's two (minutes long, an empty pan its pours fill): their
        // motions are the chef's toss and the tip-out, judged here in their own recordings, and
        // their heat's and ingredients' books are `tests/heat.rs`'s.
        .filter(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            name != "fried-rice.jsonl" && name != "left-on-the-heat.jsonl"
        })
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let mut rec = recording::parse(&text).unwrap();
            // A scene's ingredients bring rice that carries none of these two fields (so the
            // field of ones would read less than 1 there): their own books are
            // `tests/mixing.rs`'s; here the motion is what is judged.
            if let Some(scene) = rec.scene.as_mut() {
                scene.ingredients.clear();
            }
            (name, rec)
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(
        out.len() >= 8,
        "every shipped recording but the lesson's: {}",
        out.len()
    );
    out
}

/// The range every value of `field` must keep, and the checks after one step.
struct Watch {
    name: String,
    initial: Vec<f64>,
    range: Vec<[f64; 2]>,
    worst_closure: f64,
}

impl Watch {
    fn check(&mut self, sim: &Simulation, step: u64) {
        for f in 0..sim.field_count() {
            let total = sim.field_total(f);
            let err = (total - self.initial[f]).abs() / self.initial[f].abs();
            self.worst_closure = self.worst_closure.max(err);
            assert!(
                err <= 1e-9,
                "{}: field {f}'s total {total} drifted from {} ({err:e}) at step {step}",
                self.name,
                self.initial[f]
            );
            let [lo, hi] = self.range[f];
            let scale = hi.abs().max(lo.abs());
            let within_for = |v: f64, heap: &chahan::Heap| {
                let snapped = SNAPPED_HEIGHT_M * heap.container.area_m2() / heap.volume_m3();
                let slack = (1e-9 + snapped) * scale;
                v >= lo - slack && v <= hi + slack
            };
            let mut heaps = vec![
                ("pan", sim.pan()),
                ("plate", sim.plate()),
                ("counter", sim.counter()),
            ];
            if let Some(t) = sim.tool() {
                heaps.push(("tool", &t.heap));
            }
            for (body, heap) in heaps {
                let holder = heap.volume_m3();
                let within = |v: f64| within_for(v, heap);
                let values = heap.field_values(f);
                for (i, (&v, &h)) in values.iter().zip(&heap.height_m).enumerate() {
                    assert!(
                        h < JUDGED_HEIGHT_M || within(v),
                        "{}: field {f} is {v} at {body} point {i} (height {h} m; the body holds {holder:e} m³), outside [{lo}, {hi}], step {step}",
                        self.name
                    );
                }
                // The floor layer (the bottom `FLOOR_LAYER_M` of each column) is judged alike.
                for (i, (&c, &h)) in heap.fields.floor_m[f]
                    .iter()
                    .zip(&heap.height_m)
                    .enumerate()
                {
                    let depth = h.min(chahan::FLOOR_LAYER_M);
                    assert!(
                        h < JUDGED_HEIGHT_M || within(c / depth),
                        "{}: field {f} is {} in the floor layer at {body} point {i} (height {h} m), outside [{lo}, {hi}], step {step}",
                        self.name,
                        c / depth
                    );
                }
                for (i, (&c, &k)) in heap.fields.carry_m3[f]
                    .iter()
                    .zip(&heap.spill_carry_m3)
                    .enumerate()
                {
                    assert!(
                        k < JUDGED_VOLUME_M3 || within(c / k),
                        "{}: field {f} is {} in {body}'s carry at point {i}, step {step}",
                        self.name,
                        c / k
                    );
                }
            }
            for (v, content) in sim.parcels_in_air() {
                assert!(
                    v < JUDGED_VOLUME_M3 || within_for(content[f] / v, sim.pan()),
                    "{}: field {f} is {} in a parcel of {v} m³ in the air, step {step}",
                    self.name,
                    content[f] / v
                );
            }
        }
    }
}

/// Two fields on the serving: a share that grows from 0.2 at one side of the pan to 0.9 at
/// the other (what an ingredient laid on one side looks like), and one that is 1 everywhere.
fn register_fields(sim: &mut Simulation) -> ([f64; 2], Vec<[f64; 2]>) {
    let l = &sim.pan().lattice;
    let r = l.x.iter().fold(0.0f64, |m, &x| m.max(x.abs())).max(1e-9);
    let gradient: Vec<f64> = l.x.iter().map(|&x| 0.55 + 0.35 * x / r).collect();
    let ones = vec![1.0; l.len()];
    let range = vec![
        [
            gradient.iter().cloned().fold(f64::INFINITY, f64::min),
            gradient.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        ],
        [1.0, 1.0],
    ];
    assert_eq!(sim.add_field(&gradient).unwrap(), 0);
    assert_eq!(sim.add_field(&ones).unwrap(), 1);
    ([sim.field_total(0), sim.field_total(1)], range)
}

/// Every shipped recording, in its scene, in every model: both fields' totals stay what was
/// registered to 1e-9 on every step, and no value leaves the range it started in, on any body,
/// in any carry, in any parcel in the air.
#[test]
fn a_field_registered_on_the_rice_is_conserved_and_bounded_through_every_stage() {
    let mut tossed = false;
    let mut tooled = false;
    let mut landed = false;
    for (name, rec) in shipped() {
        for model in [Model::Thesis, Model::ThesisStrict, Model::LatticeOnly] {
            let mut config = SimConfig::default();
            if let Some(scene) = &rec.scene {
                scene.apply(&mut config);
            }
            config.model = model;
            let hz = rec.scene.as_ref().and_then(|s| s.hz).unwrap_or(120.0);
            let mut sim = Simulation::new(config).unwrap();
            let (initial, range) = register_fields(&mut sim);
            let mut watch = Watch {
                name: format!("{name} ({})", model.name()),
                initial: initial.to_vec(),
                range,
                worst_closure: 0.0,
            };
            replay(&mut sim, &rec, hz, |s, k| {
                tossed |= s.stats().took_off_m3 > 0.0;
                tooled |= s.tool().is_some_and(|t| t.volume_m3() > 0.0);
                watch.check(s, k);
            })
            .unwrap();
            landed |= sim.volumes().plate_m3 > 1e-6;
            let v = sim.volumes();
            assert!(v.closure_rel_error() < 1e-9, "{}", watch.name);
        }
    }
    // The recordings reached the stages the test is about.
    assert!(
        tossed && tooled && landed,
        "toss {tossed}, tool {tooled}, plate {landed}"
    );
}

/// A field is refused with the reason for a wrong length or a non-finite value, and nothing is
/// registered.
#[test]
fn a_field_with_the_wrong_length_or_a_nan_is_refused_by_name() {
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let n = sim.pan().lattice.len();
    let e = sim.add_field(&vec![0.5; n - 1]).unwrap_err().to_string();
    assert!(
        e.contains(&format!("{} field values given for {n}", n - 1)),
        "{e}"
    );
    let mut bad = vec![0.5; n];
    bad[7] = f64::NAN;
    let e = sim.add_field(&bad).unwrap_err().to_string();
    assert!(e.contains("at point 7 must be finite"), "{e}");
    assert_eq!(sim.field_count(), 0);
    for _ in 0..chahan::MAX_FIELDS {
        sim.add_field(&vec![0.5; n]).unwrap();
    }
    let e = sim.add_field(&vec![0.5; n]).unwrap_err().to_string();
    assert!(e.contains("at most"), "{e}");
}

/// Registering fields changes no bit of the rice: heights, volumes and particles of a
/// spilling, tossing and tool recording are the same with and without two fields.
#[test]
fn fields_ride_on_the_rice_without_moving_it() {
    for (name, rec) in shipped() {
        let run = |with_fields: bool| {
            let mut config = SimConfig::default();
            if let Some(scene) = &rec.scene {
                scene.apply(&mut config);
            }
            let hz = rec.scene.as_ref().and_then(|s| s.hz).unwrap_or(120.0);
            let mut sim = Simulation::new(config).unwrap();
            if with_fields {
                register_fields(&mut sim);
            }
            replay(&mut sim, &rec, hz, |_, _| {}).unwrap();
            (
                sim.pan().height_m.clone(),
                sim.plate().height_m.clone(),
                sim.free_fall().render.clone(),
                sim.volumes(),
            )
        };
        assert!(run(false) == run(true), "{name}");
    }
}

/// The parcels off the heightfields are all the rice in the air: on every step of the shipped
/// chef's toss, their volumes add up to the air's volume less what waits at the spill boundary
/// to become a particle (`Volumes::air_m3` counts it, no parcel holds it), and rice does fly.
#[test]
fn parcels_in_the_air_are_all_the_rice_in_the_air() {
    let (_, rec) = shipped()
        .into_iter()
        .find(|(n, _)| n == "chef-toss.jsonl")
        .expect("chef-toss is shipped");
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let mut most = 0.0f64;
    replay(&mut sim, &rec, 120.0, |sim, step| {
        let parcels: f64 = sim.parcels_in_air().iter().map(|p| p.0).sum();
        let air = sim.volumes().air_m3 - sim.pan().carry_m3();
        assert!(
            (parcels - air).abs() <= 1e-12 * sim.volumes().initial_m3,
            "step {step}: parcels {parcels:e} m³, air {air:e} m³"
        );
        most = most.max(parcels);
    })
    .unwrap();
    assert!(
        most > 50e-6,
        "at most {most:e} m³ in the air: the toss threw nothing"
    );
}
