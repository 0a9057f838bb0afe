//! Scenes travel with recordings: a header's `"scene"` is read back as written, a malformed
//! one is refused naming its field, and the shipped `tilt-to-spill` replayed in its own scene
//! spills down to the analytic capacity of the pan at 60° (3.9), as its name says.

use chahan::internals::recorded_scene::RecordedScene;
use chahan::internals::spill_boundary::capacity_m3;
use chahan::recording::{parse, Recording};
use chahan::{LatticeSpec, Model, PanPose, SimConfig, Simulation};

const TILT_TO_SPILL: &str = include_str!("../../../recordings/tilt-to-spill.jsonl");

fn header(scene: &str) -> String {
    format!(
        "{{\"format\":\"chahan-recording\",\"version\":1,\"units\":{{\"time\":\"s\",\"position\":\"m\",\"orientation\":\"quaternion xyzw, pan-local to world\"}},\"frame\":\"world, y up, gravity -y\",\"scene\":{scene}}}\n{{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}}\n"
    )
}

#[test]
fn a_scene_written_into_a_header_reads_back_the_same() {
    let scene = RecordedScene {
        volume_m3: Some(0.00123),
        container: Some("baking-dish".into()),
        lattice: Some(LatticeSpec::Square { spacing_m: 0.0125 }),
        model: Some(Model::ThesisStrict),
        repose_angle_deg: Some(31.5),
        mu_static: Some(0.55),
        mu_kinetic: Some(0.45),
        seed: Some(9_007_199_254_740_993),
        hz: Some(90.0),
        ingredients: vec![
            chahan::IngredientSpec::parse("scallion:2e-5:0.01:-0.02:0.03:0.25").unwrap(),
        ],
        heat: Some(chahan::SceneHeat {
            burner_w: 2500.0,
            pan_temperature_c: Some(180.5),
            food_temperature_c: Some(5.0),
            room_temperature_c: None,
            burner_changes: vec![(60.0, 1500.0), (30.25, 0.0)],
        }),
    };
    let rec = Recording::from_fn("d", 120.0, 0.1, |_| PanPose::default()).with_scene(scene.clone());
    let back = parse(&rec.to_jsonl()).expect("parses");
    assert_eq!(back.scene, Some(scene));
    // A partial scene keeps what it leaves out unset.
    let partial = parse(&header("{\"volume_m3\":0.001}")).expect("parses");
    let s = partial.scene.expect("a scene");
    assert_eq!(s.volume_m3, Some(0.001));
    assert_eq!((s.lattice, s.model, s.seed, s.hz), (None, None, None, None));
    // No scene at all: None.
    assert_eq!(
        parse(&Recording::from_fn("d", 120.0, 0.1, |_| PanPose::default()).to_jsonl())
            .unwrap()
            .scene,
        None
    );
}

#[test]
fn a_malformed_scene_is_refused_naming_the_field() {
    for (scene, field) in [
        ("[]", "scene"),
        ("{\"lattice\":\"hex:3\"}", "scene.lattice"),
        ("{\"container\":\"wok\"}", "scene.container"),
        ("{\"model\":\"soup\"}", "scene.model"),
        ("{\"seed\":-1}", "scene.seed"),
        ("{\"hz\":5}", "scene.hz"),
        ("{\"volume_m3\":-1e-4}", "scene.volume_m3"),
        ("{\"volume_m3\":\"lots\"}", "scene.volume_m3"),
        ("{\"colour\":\"gold\"}", "scene.colour"),
        (
            "{\"parameters\":{\"mu_static\":\"high\"}}",
            "scene.parameters.mu_static",
        ),
        ("{\"parameters\":{\"spice\":1}}", "scene.parameters.spice"),
        (
            "{\"parameters\":{\"repose_angle_deg\":-10}}",
            "scene.parameters",
        ),
    ] {
        let e = parse(&header(scene)).expect_err(scene).to_string();
        assert!(
            e.starts_with("line 1: ") && e.contains(&format!("\"{field}\"")),
            "{scene}: {e}"
        );
    }
}

#[test]
fn tilt_to_spill_in_its_own_scene_spills_down_to_the_capacity_at_60_degrees() {
    let rec = parse(TILT_TO_SPILL).expect("the shipped recording parses");
    let scene = rec.scene.clone().expect("tilt-to-spill carries its scene");
    let mut config = SimConfig::default();
    scene.apply(&mut config);
    let hz = scene.hz.expect("a step rate");
    let serving = config.volume_m3;
    let container = config.container.clone();
    let theta = config.params.repose_angle_rad;
    let mut sim = Simulation::new(config).expect("the scene builds");
    chahan::replay::replay(&mut sim, &rec, hz, |_, _| {}).expect("replays");
    let v = sim.volumes();
    let capacity = capacity_m3(&container, theta, 60f64.to_radians(), 0.001);
    assert!(
        capacity < 0.9 * serving,
        "the pan holds {capacity} m³ at 60°: a serving of {serving} m³ would not spill"
    );
    // What stays is what the tilted pan can hold (the model's lattice resolves it to a few %).
    assert!(
        (v.pan_m3 - capacity).abs() < 0.05 * serving,
        "pan {} m³ after the tilt, capacity {capacity} m³",
        v.pan_m3
    );
    assert!(
        v.landed_m3() > 0.1 * serving,
        "only {} m³ spilled",
        v.landed_m3()
    );
}

/// Reading is the model's only way into a recording, and writing (`to_jsonl`) must give every
/// shipped file back byte for byte: numbers in the same shortest form, keys in the same order,
/// the scene as written.
#[test]
fn every_shipped_recording_writes_back_byte_for_byte() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../recordings");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("the recordings folder")
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "jsonl"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 10,
        "only {} recordings in {}",
        files.len(),
        dir.display()
    );
    for path in files {
        let text = std::fs::read_to_string(&path).expect("a shipped recording is UTF-8");
        let written = parse(&text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .to_jsonl();
        if written != text {
            let line = written
                .lines()
                .zip(text.lines())
                .position(|(a, b)| a != b)
                .map_or(written.lines().count().min(text.lines().count()), |k| k);
            panic!(
                "{}: line {} is written differently",
                path.display(),
                line + 1
            );
        }
    }
}
