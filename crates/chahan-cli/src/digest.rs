//! `chahan digest`: one FNV-1a digest per recording and model over every step's state, so a
//! refactor can show it changed no bit ("refactors keep the bits": run it before and after,
//! compare the lines).

use std::path::PathBuf;

use chahan::{replay, Model, Simulation};

use crate::args::{CliError, ModelArgs};

/// Digest every step of every recording in every model
///
/// Replays each recording in its scene once per model (thesis, thesis-strict, lattice-only)
/// and folds, after every step, the heights, mesh heights, drawn flags, spill boundary, carry
/// and particles of the pan, the plate and the counter, the free-fall and airborne rice, the
/// tool's heap, the volumes and the step's statistics into one 64-bit FNV-1a digest. Prints
/// one line per run: recording, model, steps, digest.
#[derive(clap::Args)]
pub struct DigestArgs {
    /// the recordings (JSON Lines) [default: every recordings/*.jsonl]
    #[arg(value_name = "FILE")]
    files: Vec<PathBuf>,
    /// options over each recording's scene (`--model` is ignored: every model runs)
    #[command(flatten)]
    model: ModelArgs,
    /// also cook: where the scene does not cook already, lay three shares on the rice (as
    /// `chahan bench`'s ingredient rows do) and turn heat on (3 kW, the pan at 200 °C, the rice
    /// at 5 °C), so that the digest covers the fields' transport and the heat stage on every
    /// recording (every field on every body and in the air, and the heat state, are folded
    /// whenever there are fields)
    #[arg(long)]
    cook: bool,
}

/// FNV-1a over a stream of 64-bit words.
struct Fnv(u64);

impl Fnv {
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
    fn bytes(&mut self, xs: &[u8]) {
        self.word(xs.len() as u64);
        xs.iter().for_each(|&x| self.word(x as u64));
    }
}

/// Everything a step leaves behind that a caller can read.
fn fold_step(d: &mut Fnv, s: &Simulation) {
    for heap in [s.pan(), s.plate(), s.counter()] {
        d.f64s(&heap.height_m);
        d.f32s(&heap.mesh_height_m);
        d.bytes(&heap.drawn);
        d.f64s(&heap.spill_boundary_m);
        d.f64s(&heap.spill_carry_m3);
        d.f32s(&heap.ep_particles);
    }
    d.f32s(&s.free_fall().render);
    d.word(s.free_fall().particles.len() as u64);
    d.f64s(&[s.airborne().volume_m3()]);
    if let Some(tool) = s.tool() {
        d.f64s(&tool.heap.height_m);
        d.f32s(&tool.heap.mesh_height_m);
        d.f64s(&[tool.air_m3(), tool.volume_m3()]);
    }
    let v = s.volumes();
    d.f64s(&[
        v.initial_m3,
        v.pan_m3,
        v.air_m3,
        v.plate_m3,
        v.counter_m3,
        v.tool_m3,
    ]);
    let st = s.stats();
    d.f64s(&[
        st.semi_major_m,
        st.surface_height_m,
        st.wall_share,
        st.slide_speed_m_s,
        st.centroid_shift_m,
        st.tilt_rad,
        st.spilled_m3,
        st.fell_back_m3,
        st.took_off_m3,
        st.takeoff_time_s,
        st.tossed_landed_m3,
        st.flight_time_s,
    ]);
    d.word(st.collapse_sweeps as u64);
    d.word(s.is_asleep() as u64);
    fold_fields(d, s);
}

/// The fields on every body and in the air, and the heat state, where there are any.
fn fold_fields(d: &mut Fnv, s: &Simulation) {
    if s.field_count() == 0 {
        return;
    }
    let tool = s.tool().map(|t| &t.heap);
    for heap in [Some(s.pan()), Some(s.plate()), Some(s.counter()), tool]
        .into_iter()
        .flatten()
    {
        let f = &heap.fields;
        for k in 0..s.field_count() {
            d.f64s(&f.content_m[k]);
            d.f64s(&f.floor_m[k]);
            d.f64s(&f.carry_m3[k]);
        }
    }
    for p in &s.free_fall().particles {
        d.f64s(&p.content);
    }
    for (v, c) in s.parcels_in_air() {
        d.f64s(&[v]);
        d.f64s(&c);
    }
    if let Some(h) = s.heat() {
        d.f64s(&[h.pan_c, h.burner_w, h.evaporation_kg_s]);
        d.f32s(&h.surface_c);
        d.f32s(&h.surface_browning);
    }
}

/// Three shares laid as fields (egg 0.2 on the near half, scallion 0.05, ham 0.1 on the far
/// half) and heat on: the cooking load of `chahan bench`.
fn cook(sim: &mut Simulation) -> Result<(), CliError> {
    let x = sim.pan().lattice.x.clone();
    let egg: Vec<f64> = x.iter().map(|&x| if x < 0.0 { 0.2 } else { 0.0 }).collect();
    let scallion = vec![0.05; x.len()];
    let ham: Vec<f64> = x.iter().map(|&x| if x > 0.0 { 0.1 } else { 0.0 }).collect();
    for share in [egg, scallion, ham] {
        sim.add_field(&share)
            .map_err(|e| CliError::Failed(e.to_string()))?;
    }
    sim.enable_heat(chahan::HeatSettings {
        burner_w: 3000.0,
        pan_temperature_c: 200.0,
        food_temperature_c: 5.0,
        ..Default::default()
    })
    .map_err(|e| CliError::Failed(e.to_string()))
    .map(|_| ())
}

pub fn command(a: DigestArgs) -> Result<(), CliError> {
    let files = if a.files.is_empty() {
        shipped_recordings()?
    } else {
        a.files
    };
    for file in &files {
        let name = file.display();
        let text =
            std::fs::read_to_string(file).map_err(|e| CliError::Failed(format!("{name}: {e}")))?;
        let recording = chahan::recording::parse(&text)
            .map_err(|e| CliError::Failed(format!("{name}: {e}")))?;
        for model in [Model::Thesis, Model::ThesisStrict, Model::LatticeOnly] {
            let mut config = chahan::SimConfig::default();
            if let Some(scene) = &recording.scene {
                scene.apply(&mut config);
            }
            a.model.apply(&mut config);
            config.model = model;
            let hz = recording
                .scene
                .as_ref()
                .and_then(|s| s.hz)
                .unwrap_or(crate::DEFAULT_HZ);
            let mut sim = Simulation::new(config).map_err(|e| CliError::Usage(e.to_string()))?;
            // A scene that cooks already is digested as it is (its fields and heat).
            let scene_cooks = recording
                .scene
                .as_ref()
                .is_some_and(|s| s.heat.is_some() || !s.ingredients.is_empty());
            if a.cook && !scene_cooks {
                cook(&mut sim)?;
            }
            let mut d = Fnv(0xcbf2_9ce4_8422_2325);
            fold_step(&mut d, &sim);
            let steps = replay::replay(&mut sim, &recording, hz, |s, _| fold_step(&mut d, s))
                .map_err(|e| CliError::Failed(format!("{name}: {e}")))?;
            println!("{name} {} {steps} {:016x}", model.name(), d.0);
        }
    }
    Ok(())
}

fn shipped_recordings() -> Result<Vec<PathBuf>, CliError> {
    let dir = std::path::Path::new("recordings");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| CliError::Failed(format!("{}: {e}", dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    files.sort();
    Ok(files)
}
