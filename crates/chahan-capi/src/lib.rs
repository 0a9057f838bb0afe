//! The stable C ABI of the Chahan model (`include/chahan.h`): plain `extern "C"` functions
//! over an opaque handle, exported as-is by the WebAssembly module (no imports, no
//! wasm-bindgen) and linkable from native engines. The page reads the model's buffers as
//! typed-array views once per frame: no call per lattice point.
//!
//! Every entry point checks its arguments and reports failure as a status with a message;
//! nothing here panics on bad input.

#![allow(clippy::missing_safety_doc)] // the contract of each pointer is in chahan.h

use std::cell::RefCell;

use chahan::recording;
use chahan::replay;
use chahan::{Container, LatticeSpec, Model, PanPose, Params, Quat, SimConfig, Simulation, Vec3};
use chahan::{IngredientSpec, RecordedScene, MAX_STEP_HZ, MIN_STEP_HZ};

pub const ABI_VERSION: u32 = 1;
pub const OK: i32 = 0;
pub const E_INVALID_ARGUMENT: i32 = -1;
pub const E_NULL: i32 = -2;
pub const E_PARSE: i32 = -3;

/// Container presets by ABI code (`CHAHAN_CONTAINER_*`), by the names a recording's scene
/// gives them (`Container::preset`).
pub const CONTAINERS: [&str; 3] = ["round-pan", "square-tray", "baking-dish"];
/// Models by ABI code (`CHAHAN_MODEL_*`); `Model::name` is what a scene and the CLI call them.
pub const MODELS: [Model; 3] = [Model::Thesis, Model::ThesisStrict, Model::LatticeOnly];

/// Parameter ids of `chahan_sim_set_param`.
pub const PARAM_REPOSE_ANGLE_DEG: u32 = 0;
pub const PARAM_MU_STATIC: u32 = 1;
pub const PARAM_MU_KINETIC: u32 = 2;

thread_local! {
    static CREATE_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_create_error(msg: String) {
    CREATE_ERROR.with(|e| *e.borrow_mut() = msg);
}

/// Render-side copies of one body's geometry, in the `f32`/`u32` layouts of chahan.h.
struct BodyBuffers {
    xz: Vec<f32>,
    triangles: Vec<u32>,
    outline: Vec<f32>,
    pose: [f64; 7],
}

impl BodyBuffers {
    fn new(heap: &chahan::Heap, pose: &PanPose) -> BodyBuffers {
        let l = &heap.lattice;
        BodyBuffers {
            xz: (0..l.len())
                .flat_map(|i| [l.x[i] as f32, l.z[i] as f32])
                .collect(),
            triangles: l.triangles.iter().flatten().copied().collect(),
            outline: heap
                .container
                .vertices()
                .iter()
                .flat_map(|v| [v[0] as f32, v[1] as f32])
                .collect(),
            pose: pose_array(pose),
        }
    }
}

fn pose_array(p: &PanPose) -> [f64; 7] {
    let (t, q) = (p.position_m, p.orientation);
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
}

/// The opaque handle behind `ChahanSim*`.
pub struct Handle {
    sim: Simulation,
    bodies: [BodyBuffers; 3],
    volumes: [f64; 5],
    error: String,
    /// The last `chahan_sim_write_scene`'s JSON text.
    scene: String,
    /// The last `chahan_sim_heat_report`'s values (`HEAT_REPORT_LEN`, chahan.h's order).
    heat_report: [f64; HEAT_REPORT_LEN],
}

/// Values `chahan_sim_heat_report` writes (chahan.h lists them in order).
pub const HEAT_REPORT_LEN: usize = 20;

impl Handle {
    fn new(sim: Simulation) -> Handle {
        let bodies = [
            BodyBuffers::new(sim.pan(), &sim.motion().pose),
            BodyBuffers::new(sim.plate(), sim.plate_pose()),
            BodyBuffers::new(sim.counter(), sim.counter_pose()),
        ];
        let mut h = Handle {
            sim,
            bodies,
            volumes: [0.0; 5],
            error: String::new(),
            scene: String::new(),
            heat_report: [f64::NAN; HEAT_REPORT_LEN],
        };
        h.refresh();
        h
    }
    fn refresh(&mut self) {
        let v = self.sim.volumes();
        self.volumes = [v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3];
        self.bodies[0].pose = pose_array(&self.sim.motion().pose);
    }
    /// What a call that changes the simulation returns: `OK` with the read-back buffers
    /// refreshed, or `E_INVALID_ARGUMENT` with the message kept for `chahan_sim_last_error`.
    fn report<E: std::fmt::Display>(&mut self, result: Result<(), E>) -> i32 {
        match result {
            Ok(()) => {
                self.refresh();
                OK
            }
            Err(e) => {
                self.error = e.to_string();
                E_INVALID_ARGUMENT
            }
        }
    }
    fn heap(&self, body: u32) -> Option<&chahan::Heap> {
        match body {
            0 => Some(self.sim.pan()),
            1 => Some(self.sim.plate()),
            2 => Some(self.sim.counter()),
            _ => None,
        }
    }
}

/// Builds a configuration from the ABI's enums, naming what is wrong.
pub fn config(
    container: u32,
    lattice_kind: u32,
    lattice_param: f64,
    model: u32,
    seed: u32,
    volume_m3: f64,
) -> Result<SimConfig, String> {
    let container = match CONTAINERS
        .get(container as usize)
        .and_then(|n| Container::preset(n))
    {
        Some(c) => c,
        None => {
            return Err(format!(
                "unknown container preset {container} (0 round pan, 1 square tray, 2 baking dish)"
            ))
        }
    };
    if !lattice_param.is_finite() {
        return Err(format!("lattice parameter {lattice_param} is not finite"));
    }
    let lattice = match lattice_kind {
        0 if (1.0..=4000.0).contains(&lattice_param) && lattice_param.fract() == 0.0 => {
            LatticeSpec::Ring {
                rings: lattice_param as u32,
            }
        }
        0 => {
            return Err(format!(
                "ring lattice needs a whole number of rings, got {lattice_param}"
            ))
        }
        1 => LatticeSpec::Square {
            spacing_m: lattice_param,
        },
        k => return Err(format!("unknown lattice kind {k} (0 ring, 1 square)")),
    };
    let model = match MODELS.get(model as usize) {
        Some(&m) => m,
        None => {
            return Err(format!(
                "unknown model {model} (0 thesis, 1 thesis-strict, 2 lattice-only)"
            ))
        }
    };
    Ok(SimConfig {
        container,
        lattice,
        model,
        seed: seed as u64,
        volume_m3,
        ..SimConfig::default()
    })
}

#[no_mangle]
pub extern "C" fn chahan_abi_version() -> u32 {
    ABI_VERSION
}

#[no_mangle]
pub extern "C" fn chahan_sim_new(
    container: u32,
    lattice_kind: u32,
    lattice_param: f64,
    model: u32,
    seed: u32,
    volume_m3: f64,
) -> *mut Handle {
    let sim = config(
        container,
        lattice_kind,
        lattice_param,
        model,
        seed,
        volume_m3,
    )
    .and_then(|c| Simulation::new(c).map_err(|e| e.to_string()));
    match sim {
        Ok(sim) => {
            set_create_error(String::new());
            Box::into_raw(Box::new(Handle::new(sim)))
        }
        Err(e) => {
            set_create_error(e);
            std::ptr::null_mut()
        }
    }
}

#[no_mangle]
pub extern "C" fn chahan_last_create_error() -> *const u8 {
    CREATE_ERROR.with(|e| e.borrow().as_ptr())
}
#[no_mangle]
pub extern "C" fn chahan_last_create_error_len() -> u32 {
    CREATE_ERROR.with(|e| e.borrow().len() as u32)
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_free(sim: *mut Handle) {
    if !sim.is_null() {
        drop(Box::from_raw(sim));
    }
}

unsafe fn handle<'a>(sim: *const Handle) -> Option<&'a Handle> {
    sim.as_ref()
}
unsafe fn handle_mut<'a>(sim: *mut Handle) -> Option<&'a mut Handle> {
    sim.as_mut()
}

/// Defines an `extern "C"` accessor of a simulation handle: null gives `$default`, else `$get`
/// of the handle (the null check and the pointer read written once, for every accessor).
macro_rules! sim_getter {
    ($(#[$m:meta])* $name:ident -> $ret:ty, $default:expr, |$h:ident| $get:expr) => {
        $(#[$m])*
        #[no_mangle]
        pub unsafe extern "C" fn $name(sim: *const Handle) -> $ret {
            handle(sim).map_or($default, |$h| $get)
        }
    };
}

/// The same for one body of the scene (0 pan, 1 plate, 2 counter): `heap` reads its `Heap`,
/// `body` its render buffers; an unknown body reads like a null handle.
macro_rules! body_getter {
    ($(#[$m:meta])* $name:ident -> $ret:ty, $default:expr, heap |$x:ident| $get:expr) => {
        $(#[$m])*
        #[no_mangle]
        pub unsafe extern "C" fn $name(sim: *const Handle, body: u32) -> $ret {
            handle(sim)
                .and_then(|h| h.heap(body))
                .map_or($default, |$x| $get)
        }
    };
    ($(#[$m:meta])* $name:ident -> $ret:ty, $default:expr, body |$x:ident| $get:expr) => {
        $(#[$m])*
        #[no_mangle]
        pub unsafe extern "C" fn $name(sim: *const Handle, body: u32) -> $ret {
            handle(sim)
                .and_then(|h| h.bodies.get(body as usize))
                .map_or($default, |$x| $get)
        }
    };
}

/// The same for a parsed recording's handle.
macro_rules! recording_getter {
    ($(#[$m:meta])* $name:ident -> $ret:ty, $default:expr, |$h:ident| $get:expr) => {
        $(#[$m])*
        #[no_mangle]
        pub unsafe extern "C" fn $name(rec: *const RecordingHandle) -> $ret {
            rec.as_ref().map_or($default, |$h| $get)
        }
    };
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_reset(sim: *mut Handle, seed: u32) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let cfg = SimConfig {
        seed: seed as u64,
        ..h.sim.config().clone()
    };
    match Simulation::new(cfg) {
        Ok(s) => {
            *h = Handle::new(s);
            OK
        }
        Err(e) => {
            h.error = e.to_string();
            E_INVALID_ARGUMENT
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_heap_mound(sim: *mut Handle, radius_m: f64) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h.sim.heap_into_mound(radius_m);
    h.report(result)
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_set_param(sim: *mut Handle, param: u32, value: f64) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let mut p: Params = h.sim.config().params.clone();
    match param {
        PARAM_REPOSE_ANGLE_DEG => p.repose_angle_rad = value.to_radians(),
        PARAM_MU_STATIC => {
            p.mu_static = value;
            p.mu_kinetic = p.mu_kinetic.min(value);
        }
        PARAM_MU_KINETIC => p.mu_kinetic = value,
        _ => {
            h.error = format!("unknown parameter id {param}");
            return E_INVALID_ARGUMENT;
        }
    }
    match h.sim.set_params(p) {
        Ok(()) => OK,
        Err(e) => {
            h.error = e;
            E_INVALID_ARGUMENT
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_get_param(sim: *const Handle, param: u32) -> f64 {
    let Some(h) = handle(sim) else {
        return f64::NAN;
    };
    let p = &h.sim.config().params;
    match param {
        PARAM_REPOSE_ANGLE_DEG => p.repose_angle_rad.to_degrees(),
        PARAM_MU_STATIC => p.mu_static,
        PARAM_MU_KINETIC => p.mu_kinetic,
        _ => f64::NAN,
    }
}

#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn chahan_sim_step(
    sim: *mut Handle,
    dt_s: f64,
    px: f64,
    py: f64,
    pz: f64,
    qx: f64,
    qy: f64,
    qz: f64,
    qw: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h
        .sim
        .step(dt_s, pose_from(&[px, py, pz, qx, qy, qz, qw]))
        .map(|_| ());
    h.report(result)
}

/// Puts the pan at a world pose, at rest, without stepping (`Simulation::teleport`): what
/// `chahan replay` does with a recording's first pose before its first step.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // a pose, as chahan_sim_step takes it
pub unsafe extern "C" fn chahan_sim_teleport(
    sim: *mut Handle,
    px: f64,
    py: f64,
    pz: f64,
    qx: f64,
    qy: f64,
    qz: f64,
    qw: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h.sim.teleport(pose_from(&[px, py, pz, qx, qy, qz, qw]));
    h.report(result)
}

/// The scene this simulation runs in (serving, container, lattice, model, parameters, seed)
/// at `hz` steps a second, as a recording header's `"scene"` (`RecordedScene::to_json`), so a
/// recording made here replays in it: read it with `chahan_sim_scene_json`.
pub fn scene_of(sim: &Simulation, hz: f64) -> Result<RecordedScene, String> {
    if !(MIN_STEP_HZ..=MAX_STEP_HZ).contains(&hz) {
        return Err(format!(
            "step rate {hz} Hz must be between {MIN_STEP_HZ} and {MAX_STEP_HZ}"
        ));
    }
    let c = sim.config();
    let container = CONTAINERS
        .iter()
        .find(|n| Container::preset(n).as_ref() == Some(&c.container))
        .ok_or("the container is not one of the presets a scene can name")?;
    Ok(RecordedScene {
        volume_m3: Some(c.volume_m3),
        container: Some(container.to_string()),
        lattice: Some(c.lattice),
        model: Some(c.model),
        repose_angle_deg: Some(c.params.repose_angle_rad.to_degrees()),
        mu_static: Some(c.params.mu_static),
        mu_kinetic: Some(c.params.mu_kinetic),
        seed: Some(c.seed),
        hz: Some(hz),
        ingredients: sim
            .additions()
            .iter()
            .map(|a| IngredientSpec {
                name: a.name.to_string(),
                volume_m3: a.volume_m3,
                at_m: a.at_m,
                radius_m: a.radius_m,
                time_s: a.time_s,
            })
            .collect(),
        heat: sim.heat().map(|h| chahan::SceneHeat {
            burner_w: h.start.burner_w,
            pan_temperature_c: Some(h.start.pan_temperature_c),
            food_temperature_c: Some(h.start.food_temperature_c),
            room_temperature_c: Some(h.start.room_temperature_c),
            burner_changes: h.burner_log.clone(),
        }),
    })
}

#[no_mangle]
pub unsafe extern "C" fn chahan_sim_write_scene(sim: *mut Handle, hz: f64) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    match scene_of(&h.sim, hz) {
        Ok(scene) => {
            h.scene = scene.to_json();
            OK
        }
        Err(e) => {
            h.error = e;
            E_INVALID_ARGUMENT
        }
    }
}
sim_getter!(chahan_sim_scene_json -> *const u8, std::ptr::null(), |h| h.scene.as_ptr());
sim_getter!(chahan_sim_scene_json_len -> u32, 0, |h| h.scene.len() as u32);

sim_getter!(chahan_sim_last_error -> *const u8, std::ptr::null(), |h| h.error.as_ptr());
sim_getter!(chahan_sim_last_error_len -> u32, 0, |h| h.error.len() as u32);

sim_getter!(chahan_sim_volumes -> *const f64, std::ptr::null(), |h| h.volumes.as_ptr());
sim_getter!(chahan_sim_step_time_s -> f64, f64::NAN, |h| h.sim.time_s());

body_getter!(chahan_sim_lattice_len -> u32, 0, heap |heap| heap.lattice.len() as u32);
body_getter!(chahan_sim_lattice_xz -> *const f32, std::ptr::null(), body |b| b.xz.as_ptr());
body_getter!(
    /// The rice heights the model computes with (f64, m), not the drawn mesh's.
    chahan_sim_height -> *const f64, std::ptr::null(), heap |heap| heap.height_m.as_ptr());
body_getter!(
    /// The floor area each lattice point stands for, m² (equal for every point).
    chahan_sim_cell_area_m2 -> f64, f64::NAN, heap |heap| heap.lattice.cell_area_m2);

// ---- Fields that ride on the rice (the per-point store, `chahan::Fields`) ----

/// Registers a conserved field on the serving: `values` holds one value per pan point (a
/// share, a specific energy; content = value × height). Returns the field's index (≥ 0), or
/// `E_INVALID_ARGUMENT` (a wrong length, a non-finite value, too many fields; the handle's
/// error says which) or `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_add_field(
    sim: *mut Handle,
    values: *const f64,
    len: u32,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    if values.is_null() {
        h.error = "null field values".into();
        return E_INVALID_ARGUMENT;
    }
    let values = std::slice::from_raw_parts(values, len as usize);
    match h.sim.add_field(values) {
        Ok(field) => field as i32,
        Err(e) => {
            h.error = e.to_string();
            E_INVALID_ARGUMENT
        }
    }
}
sim_getter!(
    /// Number of fields registered.
    chahan_sim_field_count -> u32, 0, |h| h.sim.field_count() as u32);
/// A field's total over every body, the tool and the air, unit × m³; NaN for an unknown field.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_field_total(sim: *const Handle, field: u32) -> f64 {
    match handle(sim) {
        Some(h) if (field as usize) < h.sim.field_count() => h.sim.field_total(field as usize),
        _ => f64::NAN,
    }
}
/// Field `field`'s content at every point of a body, unit × m of height (1 double per point;
/// the value is content / height); null for an unknown body or field. Valid until the next
/// call that changes the simulation.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_field_content(
    sim: *const Handle,
    body: u32,
    field: u32,
) -> *const f64 {
    handle(sim)
        .and_then(|h| h.heap(body))
        .and_then(|heap| heap.fields.content_m.get(field as usize))
        .map_or(std::ptr::null(), |c| c.as_ptr())
}

// ---- Ingredients (issue 18): kinds are `chahan::PRESETS`' indices (0 rice, 1 egg, …) ----

/// Number of ingredient kinds (presets), rice (kind 0) included.
#[no_mangle]
pub extern "C" fn chahan_ingredient_kind_count() -> u32 {
    chahan::PRESETS.len() as u32
}
/// A kind's drawn colour as 0xRRGGBB (sRGB bytes); 0xFFFFFFFF for an unknown kind.
#[no_mangle]
pub extern "C" fn chahan_ingredient_colour_rgb(kind: u32) -> u32 {
    chahan::PRESETS.get(kind as usize).map_or(u32::MAX, |p| {
        let [r, g, b] = p.colour_rgb;
        (r as u32) << 16 | (g as u32) << 8 | b as u32
    })
}
/// A kind's piece size as drawn, m; NaN for an unknown kind.
#[no_mangle]
pub extern "C" fn chahan_ingredient_size_m(kind: u32) -> f64 {
    chahan::PRESETS
        .get(kind as usize)
        .map_or(f64::NAN, |p| p.grain_size_m)
}
/// A kind's shape (0 grain, 1 irregular bits, 2 ring, 3 cube); u32::MAX for an unknown kind.
#[no_mangle]
pub extern "C" fn chahan_ingredient_shape(kind: u32) -> u32 {
    chahan::PRESETS
        .get(kind as usize)
        .map_or(u32::MAX, |p| match p.shape {
            chahan::GrainShape::Grain => 0,
            chahan::GrainShape::Bits => 1,
            chahan::GrainShape::Ring => 2,
            chahan::GrainShape::Cube => 3,
        })
}

fn kind_name(kind: u32) -> Result<&'static str, String> {
    chahan::PRESETS
        .get(kind as usize)
        .map(|p| p.name)
        .ok_or_else(|| {
            format!(
                "unknown ingredient kind {kind} (0..{})",
                chahan::PRESETS.len()
            )
        })
}

/// Lays `volume_m3` of ingredient `kind` on top of the pan's rice over the disc of `radius_m`
/// around pan-frame (x, z) (before the first step). `OK`, or `E_INVALID_ARGUMENT` with the
/// reason (nothing changed), or `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_lay_ingredient(
    sim: *mut Handle,
    kind: u32,
    volume_m3: f64,
    x_m: f64,
    z_m: f64,
    radius_m: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = kind_name(kind).and_then(|name| {
        h.sim
            .lay_ingredient(name, volume_m3, [x_m, z_m], radius_m)
            .map_err(|e| e.to_string())
    });
    h.report(result)
}
/// Pours `volume_m3` of ingredient `kind` into the pan as free-fall particles over the disc
/// (`Simulation::add_ingredient`). `OK`, `E_INVALID_ARGUMENT` (nothing changed) or `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_add_ingredient(
    sim: *mut Handle,
    kind: u32,
    volume_m3: f64,
    x_m: f64,
    z_m: f64,
    radius_m: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = kind_name(kind).and_then(|name| {
        h.sim
            .add_ingredient(name, volume_m3, [x_m, z_m], radius_m)
            .map_err(|e| e.to_string())
    });
    h.report(result)
}
/// The field carrying ingredient `kind` (for `chahan_sim_field_content`), or -1 if it was
/// never added.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_ingredient_field(sim: *const Handle, kind: u32) -> i32 {
    let Some(h) = handle(sim) else {
        return E_NULL;
    };
    let name = chahan::PRESETS.get(kind as usize).map(|p| p.name);
    h.sim
        .ingredients()
        .iter()
        .find(|g| Some(g.preset.name) == name)
        .map_or(-1, |g| g.field as i32)
}
/// Ingredient `kind`'s Lacey index over a body's rice (0 pan, 1 plate); NaN where undefined
/// (not added, no rice, none of it there) or for an unknown body.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_ingredient_lacey(
    sim: *const Handle,
    kind: u32,
    body: u32,
) -> f64 {
    let Some(h) = handle(sim) else {
        return f64::NAN;
    };
    let field = chahan_sim_ingredient_field(sim, kind);
    match (field, h.heap(body)) {
        (f, Some(heap)) if f >= 0 => chahan::lacey_index(heap, f as usize).unwrap_or(f64::NAN),
        _ => f64::NAN,
    }
}
/// Ingredient `kind`'s volume on a body (0 pan, 1 plate, 2 counter; heightfield and carry) or
/// everywhere (3: bodies, tool and air), m³; 0 if never added, NaN for an unknown body.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_ingredient_volume(
    sim: *const Handle,
    kind: u32,
    body: u32,
) -> f64 {
    let Some(h) = handle(sim) else {
        return f64::NAN;
    };
    let field = chahan_sim_ingredient_field(sim, kind);
    if body == 3 {
        return if field >= 0 {
            h.sim.field_total(field as usize)
        } else {
            0.0
        };
    }
    match h.heap(body) {
        Some(heap) if field >= 0 => heap.fields.totals(heap.lattice.cell_area_m2)[field as usize],
        Some(_) => 0.0,
        None => f64::NAN,
    }
}
/// Turns heat on (`Simulation::enable_heat`, before the first step): the burner at
/// `burner_w`, the pan, the food and the room at their temperatures (°C). `OK`,
/// `E_INVALID_ARGUMENT` with the reason (nothing changed), or `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_enable_heat(
    sim: *mut Handle,
    burner_w: f64,
    pan_temperature_c: f64,
    food_temperature_c: f64,
    room_temperature_c: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h.sim.enable_heat(chahan::HeatSettings {
        burner_w,
        pan_temperature_c,
        food_temperature_c,
        room_temperature_c,
        ..Default::default()
    });
    h.report(result)
}
/// Sets the burner's power, W. `OK`, `E_INVALID_ARGUMENT` (bad power, or heat off), `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_set_burner(sim: *mut Handle, power_w: f64) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h.sim.set_burner(power_w);
    h.report(result)
}
/// The field carrying heat quantity `which` (0 energy, 1 water, 2 browning, 3 egg set,
/// 4 contact age; for `chahan_sim_field_content`), or -1 with heat off or an unknown `which`:
/// the fields' indices depend on what was registered before the heat, so callers ask.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_heat_field(sim: *const Handle, which: u32) -> i32 {
    let Some(h) = handle(sim) else {
        return E_NULL;
    };
    let Some(heat) = h.sim.heat() else {
        return -1;
    };
    let f = &heat.fields;
    match which {
        0 => f.energy as i32,
        1 => f.water as i32,
        2 => f.browning as i32,
        3 => f.egg_set as i32,
        4 => f.contact_age as i32,
        _ => -1,
    }
}
/// The heat now (`Simulation::heat_report`), `HEAT_REPORT_LEN` doubles in chahan.h's order,
/// valid until the next call; NULL with heat off or a null handle.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_heat_report(sim: *mut Handle) -> *const f64 {
    let Some(h) = handle_mut(sim) else {
        return std::ptr::null();
    };
    let (Some(r), Some(heat)) = (h.sim.heat_report(), h.sim.heat()) else {
        return std::ptr::null();
    };
    h.heat_report = [
        r.burner_w,
        r.pan_temperature_c,
        r.food_mean_temperature_c,
        r.hot_share,
        r.golden_share,
        r.burnt_share,
        r.egg_set_share,
        r.served_mean_temperature_c,
        r.served_hot_share,
        r.served_golden_share,
        r.served_burnt_share,
        r.water_evaporated_kg,
        r.evaporation_kg_s,
        r.stored_j,
        r.burner_in_j,
        r.to_room_j,
        r.evaporation_j,
        r.energy_closure_rel_error,
        heat.params.golden_index,
        heat.params.burnt_index,
    ];
    h.heat_report.as_ptr()
}
sim_getter!(
    /// Each pan point's top-layer temperature, °C (1 float per point); NULL with heat off.
    chahan_sim_surface_temperature -> *const f32, std::ptr::null(),
    |h| h.sim.heat().map_or(std::ptr::null(), |x| x.surface_c.as_ptr()));
sim_getter!(
    /// Each pan point's top-layer browning index (1 float per point); NULL with heat off.
    chahan_sim_surface_browning -> *const f32, std::ptr::null(),
    |h| h.sim.heat().map_or(std::ptr::null(), |x| x.surface_browning.as_ptr()));

body_getter!(
    /// The kind each existence-probability particle is drawn as (1 byte per particle).
    chahan_sim_ep_kinds -> *const u8, std::ptr::null(), heap |heap| heap.ep_kind.as_ptr());
sim_getter!(
    /// The kind each free-fall particle is drawn as (1 byte per particle of `ff_particles`).
    chahan_sim_ff_kinds -> *const u8, std::ptr::null(), |h| h.sim.free_fall().render_kind.as_ptr());
sim_getter!(
    /// The kind each airborne grain is drawn as (1 byte per grain of `air_particles`).
    chahan_sim_air_kinds -> *const u8, std::ptr::null(), |h| h.sim.airborne().render_kind.as_ptr());

#[cfg(test)]
mod ingredient_abi_tests {
    use super::*;

    /// Heat through the ABI: refused while off, on before the first step, the report's
    /// values in chahan.h's order, the views one float per pan point.
    #[test]
    fn heat_through_the_abi_reports_in_the_headers_order() {
        let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
        unsafe {
            assert!(chahan_sim_heat_report(sim).is_null());
            assert!(chahan_sim_surface_temperature(sim).is_null());
            assert_eq!(chahan_sim_set_burner(sim, 1000.0), E_INVALID_ARGUMENT);
            assert_eq!(
                chahan_sim_enable_heat(sim, f64::NAN, 20.0, 5.0, 20.0),
                E_INVALID_ARGUMENT
            );
            assert_eq!(chahan_sim_enable_heat(sim, 3000.0, 200.0, 5.0, 20.0), OK);
            assert_eq!(chahan_sim_set_burner(sim, 2500.0), OK);
            for _ in 0..60 {
                assert_eq!(
                    chahan_sim_step(sim, 1.0 / 60.0, 0.0, 0.15, 0.0, 0.0, 0.0, 0.0, 1.0),
                    OK
                );
            }
            let r = std::slice::from_raw_parts(chahan_sim_heat_report(sim), HEAT_REPORT_LEN);
            assert_eq!(r[0], 2500.0);
            assert!(
                r[1] < 200.0 && r[1] > 20.0,
                "the pan gives heat to the rice: {}",
                r[1]
            );
            assert!(r[2] > 5.0 && r[2] < 100.0, "the rice warms: {}", r[2]);
            assert!(r[17] < 1e-9, "closure {}", r[17]);
            assert_eq!((r[18], r[19]), (0.5, 2.0));
            let n = chahan_sim_lattice_len(sim, 0) as usize;
            let t = std::slice::from_raw_parts(chahan_sim_surface_temperature(sim), n);
            assert!(t.iter().all(|&x| (5.0..200.0).contains(&x)), "{t:?}");
            let b = std::slice::from_raw_parts(chahan_sim_surface_browning(sim), n);
            assert!(b.iter().all(|&x| (0.0..0.5).contains(&x)));
            chahan_sim_free(sim);
        }
    }

    /// The heat fields' indices come from the model: after an ingredient registered first they
    /// move up by one, and the browning field's content is the browning the view shows.
    #[test]
    fn heat_field_names_the_field_each_heat_quantity_rides_in() {
        unsafe {
            let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
            assert_eq!(chahan_sim_heat_field(sim, 2), -1, "heat off");
            assert_eq!(chahan_sim_lay_ingredient(sim, 1, 4e-5, 0.0, 0.0, 0.05), OK);
            assert_eq!(chahan_sim_enable_heat(sim, 3000.0, 200.0, 5.0, 20.0), OK);
            let fields: Vec<i32> = (0..5).map(|w| chahan_sim_heat_field(sim, w)).collect();
            assert_eq!(fields, [1, 2, 3, 4, 5], "after the egg's field 0");
            assert_eq!(chahan_sim_heat_field(sim, 5), -1);
            assert_eq!(chahan_sim_heat_field(std::ptr::null(), 2), E_NULL);
            chahan_sim_free(sim);
            let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
            assert_eq!(chahan_sim_enable_heat(sim, 3000.0, 200.0, 5.0, 20.0), OK);
            assert_eq!(chahan_sim_heat_field(sim, 2), 2);
            chahan_sim_free(sim);
        }
    }

    /// Egg laid through the ABI is found, conserved and drawn; bad input is refused by name.
    #[test]
    fn an_ingredient_laid_through_the_abi_is_booked_and_drawn() {
        let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
        unsafe {
            assert_eq!(chahan_ingredient_kind_count(), 4);
            assert_eq!(chahan_ingredient_colour_rgb(1), 0xf2c230);
            assert_eq!(chahan_ingredient_colour_rgb(9), u32::MAX);
            assert_eq!(chahan_sim_ingredient_field(sim, 1), -1);
            assert_eq!(
                chahan_sim_lay_ingredient(sim, 1, 5e-5, -0.05, 0.0, 0.06),
                OK
            );
            assert_eq!(chahan_sim_ingredient_field(sim, 1), 0);
            let v = chahan_sim_ingredient_volume(sim, 1, 3);
            assert!((v / 5e-5 - 1.0).abs() < 1e-12, "{v}");
            assert!((chahan_sim_volumes(sim).read() / 8.5e-4 - 1.0).abs() < 1e-12);
            let m = chahan_sim_ingredient_lacey(sim, 1, 0);
            assert!(m > 0.0 && m < 1.0, "{m}");
            assert!(chahan_sim_ingredient_lacey(sim, 1, 1).is_nan());
            let n = chahan_sim_ep_count(sim, 0) as usize;
            let kinds = std::slice::from_raw_parts(chahan_sim_ep_kinds(sim, 0), n);
            assert!(kinds.iter().all(|&k| k <= 1));
            assert_eq!(
                chahan_sim_add_ingredient(sim, 7, 1e-5, 0.0, 0.0, 0.03),
                E_INVALID_ARGUMENT
            );
            let err = std::str::from_utf8(std::slice::from_raw_parts(
                chahan_sim_last_error(sim),
                chahan_sim_last_error_len(sim) as usize,
            ))
            .unwrap();
            assert!(err.contains("unknown ingredient kind 7"), "{err}");
            assert_eq!(
                chahan_sim_add_ingredient(sim, 2, -1.0, 0.0, 0.0, 0.03),
                E_INVALID_ARGUMENT
            );
            assert_eq!(chahan_sim_add_ingredient(sim, 2, 1e-5, 0.0, 0.0, 0.03), OK);
            assert!(chahan_sim_ff_count(sim) > 0);
            chahan_sim_free(sim);
        }
    }
}

#[cfg(test)]
mod field_abi_tests {
    use super::*;

    /// A field registered through the ABI reads back as content = value × height, its total
    /// is what was registered, and bad input is refused by name.
    #[test]
    fn a_field_registered_through_the_abi_reads_back_and_bad_input_is_refused() {
        let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
        unsafe {
            let n = chahan_sim_lattice_len(sim, 0) as usize;
            let values = vec![0.25; n];
            assert_eq!(chahan_sim_add_field(sim, values.as_ptr(), n as u32), 0);
            assert_eq!(chahan_sim_field_count(sim), 1);
            let c = std::slice::from_raw_parts(chahan_sim_field_content(sim, 0, 0), n);
            let h = std::slice::from_raw_parts(chahan_sim_height(sim, 0), n);
            for (c, h) in c.iter().zip(h) {
                assert_eq!(*c, 0.25 * h);
            }
            let total = chahan_sim_field_total(sim, 0);
            assert!((total / (0.25 * 0.0008) - 1.0).abs() < 1e-12, "{total}");
            assert!(chahan_sim_field_total(sim, 1).is_nan());
            assert!(chahan_sim_field_content(sim, 0, 1).is_null());
            assert!(chahan_sim_field_content(sim, 3, 0).is_null());
            assert_eq!(
                chahan_sim_add_field(sim, values.as_ptr(), n as u32 - 1),
                E_INVALID_ARGUMENT
            );
            assert!(
                (*sim).error.contains("field values given for"),
                "{}",
                (*sim).error
            );
            assert_eq!(
                chahan_sim_add_field(sim, std::ptr::null(), 0),
                E_INVALID_ARGUMENT
            );
            assert_eq!(
                chahan_sim_add_field(std::ptr::null_mut(), values.as_ptr(), 1),
                E_NULL
            );
            assert_eq!(chahan_sim_field_count(sim), 1);
            chahan_sim_free(sim);
        }
    }
}
body_getter!(chahan_sim_mesh_height -> *const f32, std::ptr::null(), heap |heap| heap.mesh_height_m.as_ptr());
body_getter!(chahan_sim_triangle_count -> u32, 0, body |b| (b.triangles.len() / 3) as u32);
body_getter!(chahan_sim_triangles -> *const u32, std::ptr::null(), body |b| b.triangles.as_ptr());
body_getter!(chahan_sim_spacing_m -> f64, f64::NAN, heap |heap| heap.lattice.spacing_m);
body_getter!(chahan_sim_outline_len -> u32, 0, body |b| (b.outline.len() / 2) as u32);
body_getter!(chahan_sim_outline_xz -> *const f32, std::ptr::null(), body |b| b.outline.as_ptr());
body_getter!(chahan_sim_wall_height_m -> f64, f64::NAN, heap |heap| heap.container.wall_height_m());
body_getter!(chahan_sim_body_pose -> *const f64, std::ptr::null(), body |b| b.pose.as_ptr());
body_getter!(chahan_sim_ep_count -> u32, 0, heap |heap| heap.ep_count() as u32);
body_getter!(chahan_sim_ep_particles -> *const f32, std::ptr::null(), heap |heap| heap.ep_particles.as_ptr());
sim_getter!(chahan_sim_ff_count -> u32, 0, |h| h.sim.free_fall().particles.len() as u32);
sim_getter!(chahan_sim_ff_particles -> *const f32, std::ptr::null(), |h| h.sim.free_fall().render.as_ptr());
sim_getter!(
    /// Grains drawn for the airborne rice of a toss (issue 9).
    chahan_sim_air_count -> u32, 0, |h| (h.sim.airborne().render.len() / 4) as u32);
sim_getter!(
    /// 4 floats per grain (x, y, z, diameter), world m.
    chahan_sim_air_particles -> *const f32, std::ptr::null(), |h| h.sim.airborne().render.as_ptr());

#[no_mangle]
pub extern "C" fn chahan_alloc(len: u32) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len.max(1) as usize);
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}
#[no_mangle]
pub unsafe extern "C" fn chahan_free(ptr: *mut u8, len: u32) {
    if !ptr.is_null() {
        drop(Vec::from_raw_parts(ptr, 0, len.max(1) as usize));
    }
}

/// Replays a recording and returns the final volumes: the same loop as `chahan replay`.
pub fn replay_volumes(
    text: &str,
    cfg: SimConfig,
    hz: f64,
) -> Result<(u64, [f64; 5]), (i32, String)> {
    let rec = recording::parse(text).map_err(|e| (E_PARSE, format!("recording: {e}")))?;
    let mut sim = Simulation::new(cfg).map_err(|e| (E_INVALID_ARGUMENT, e.to_string()))?;
    let steps = replay::replay(&mut sim, &rec, hz, |_, _| {})
        .map_err(|e| (E_INVALID_ARGUMENT, e.to_string()))?;
    let v = sim.volumes();
    Ok((
        steps,
        [v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3],
    ))
}

#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn chahan_replay(
    recording: *const u8,
    len: u32,
    container: u32,
    lattice_kind: u32,
    lattice_param: f64,
    model: u32,
    seed: u32,
    volume_m3: f64,
    hz: f64,
    out: *mut f64,
) -> i64 {
    if recording.is_null() || out.is_null() {
        set_create_error("null recording or output pointer".into());
        return E_NULL as i64;
    }
    let bytes = std::slice::from_raw_parts(recording, len as usize);
    let Ok(text) = std::str::from_utf8(bytes) else {
        set_create_error("recording is not UTF-8".into());
        return E_PARSE as i64;
    };
    let cfg = match config(
        container,
        lattice_kind,
        lattice_param,
        model,
        seed,
        volume_m3,
    ) {
        Ok(c) => c,
        Err(e) => {
            set_create_error(e);
            return E_INVALID_ARGUMENT as i64;
        }
    };
    match replay_volumes(text, cfg, hz) {
        Ok((steps, v)) => {
            std::ptr::copy_nonoverlapping(v.as_ptr(), out, 5);
            set_create_error(String::new());
            steps as i64
        }
        Err((code, msg)) => {
            set_create_error(msg);
            code as i64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handle_round_trip_steps_and_reports_volumes() {
        let sim = chahan_sim_new(0, 0, 10.0, 0, 7, 0.0008);
        assert!(!sim.is_null());
        unsafe {
            assert_eq!(chahan_sim_lattice_len(sim, 0), 331);
            assert_eq!(
                chahan_sim_step(sim, 1.0 / 120.0, 0.0, 0.15, 0.0, 0.0, 0.0, 0.0, 1.0),
                OK
            );
            let v = std::slice::from_raw_parts(chahan_sim_volumes(sim), 5);
            assert!((v[1] / v[0] - 1.0).abs() < 1e-12);
            assert_eq!(
                chahan_sim_step(sim, f64::NAN, 0.0, 0.15, 0.0, 0.0, 0.0, 0.0, 1.0),
                E_INVALID_ARGUMENT
            );
            let msg = std::slice::from_raw_parts(
                chahan_sim_last_error(sim),
                chahan_sim_last_error_len(sim) as usize,
            );
            assert!(std::str::from_utf8(msg).unwrap().contains("time step"));
            chahan_sim_free(sim);
        }
    }

    #[test]
    fn bad_configuration_returns_null_with_a_reason() {
        assert!(chahan_sim_new(9, 0, 10.0, 0, 1, 0.001).is_null());
        let msg = unsafe {
            std::slice::from_raw_parts(
                chahan_last_create_error(),
                chahan_last_create_error_len() as usize,
            )
        };
        assert!(std::str::from_utf8(msg)
            .unwrap()
            .contains("unknown container preset 9"));
        assert!(chahan_sim_new(0, 0, 10.0, 0, 1, f64::NAN).is_null());
    }
}

// ---- The cooking tool in the second hand (issue 10; chahan::tool, chahan::tool_heap). ----

thread_local! {
    /// Read-back buffers of `chahan_sim_tool_pose` and `chahan_sim_tool_heap_*`: one tool per
    /// thread is read at a time (the page reads them once a frame, right after a step).
    static TOOL_READBACK: RefCell<ToolReadback> = RefCell::new(ToolReadback::default());
}

#[derive(Default)]
struct ToolReadback {
    pose: [f64; 7],
    xz: Vec<f32>,
}

fn pose_from(p: &[f64; 7]) -> PanPose {
    PanPose::new(
        Vec3::new(p[0], p[1], p[2]),
        Quat {
            x: p[3],
            y: p[4],
            z: p[5],
            w: p[6],
        },
    )
}

/// Takes up a tool (`kind` 1 spatula, 2 ladle) at the world pose `px..qw`, or puts it down
/// (`kind` 0: its rice goes as a block onto what is below).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn chahan_sim_set_tool(
    sim: *mut Handle,
    kind: u32,
    px: f64,
    py: f64,
    pz: f64,
    qx: f64,
    qy: f64,
    qz: f64,
    qw: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let tool = match kind {
        0 => None,
        k => match chahan::ToolKind::from_code(k) {
            Some(t) => Some(t),
            None => {
                h.error = format!("unknown tool kind {k} (0 none, 1 spatula, 2 ladle)");
                return E_INVALID_ARGUMENT;
            }
        },
    };
    let result = h
        .sim
        .set_tool(tool, pose_from(&[px, py, pz, qx, qy, qz, qw]));
    h.report(result)
}

/// Where the hand holds the tool (world), applied at the next step.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn chahan_sim_set_tool_pose(
    sim: *mut Handle,
    px: f64,
    py: f64,
    pz: f64,
    qx: f64,
    qy: f64,
    qz: f64,
    qw: f64,
) -> i32 {
    let Some(h) = handle_mut(sim) else {
        return E_NULL;
    };
    let result = h
        .sim
        .set_tool_pose(pose_from(&[px, py, pz, qx, qy, qz, qw]));
    h.report(result)
}

/// The tool held: 0 none, 1 spatula, 2 ladle.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_tool_kind(sim: *const Handle) -> u32 {
    handle(sim)
        .and_then(|h| h.sim.tool())
        .map_or(0, |t| t.kind().code())
}

sim_getter!(
    /// Rice on the tool, m³ (`Volumes::tool_m3`; `chahan_sim_volumes` keeps its 5 entries).
    chahan_sim_tool_volume_m3 -> f64, f64::NAN, |h| h.sim.volumes().tool_m3);

/// The tool's pose after the clamp (world, 7 doubles: x, y, z, qx, qy, qz, qw), or null.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_tool_pose(sim: *const Handle) -> *const f64 {
    let Some(t) = handle(sim).and_then(|h| h.sim.tool()) else {
        return std::ptr::null();
    };
    TOOL_READBACK.with(|r| {
        let mut r = r.borrow_mut();
        r.pose = pose_array(&t.pose);
        r.pose.as_ptr()
    })
}

/// The tool heap's lattice: point count, x/z (tool frame, 2 floats each) and mesh heights.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_tool_heap_len(sim: *const Handle) -> u32 {
    handle(sim)
        .and_then(|h| h.sim.tool())
        .map_or(0, |t| t.heap.lattice.len() as u32)
}
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_tool_heap_xz(sim: *const Handle) -> *const f32 {
    let Some(t) = handle(sim).and_then(|h| h.sim.tool()) else {
        return std::ptr::null();
    };
    TOOL_READBACK.with(|r| {
        let mut r = r.borrow_mut();
        let l = &t.heap.lattice;
        r.xz = (0..l.len())
            .flat_map(|i| [l.x[i] as f32, l.z[i] as f32])
            .collect();
        r.xz.as_ptr()
    })
}
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_tool_heap_height(sim: *const Handle) -> *const f32 {
    handle(sim)
        .and_then(|h| h.sim.tool())
        .map_or(std::ptr::null(), |t| t.heap.mesh_height_m.as_ptr())
}

#[cfg(test)]
mod tool_abi_tests {
    use super::*;

    #[test]
    fn tool_abi_takes_up_moves_and_reports_the_tool() {
        let cfg = config(0, 0, 10.0, 0, 1, 0.0008).unwrap();
        let h = Box::into_raw(Box::new(Handle::new(Simulation::new(cfg).unwrap())));
        unsafe {
            assert_eq!(chahan_sim_tool_kind(h), 0);
            assert!(chahan_sim_tool_pose(h).is_null());
            assert_eq!(
                chahan_sim_set_tool(h, 7, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 1.0),
                E_INVALID_ARGUMENT
            );
            assert_eq!(
                chahan_sim_set_tool(h, 1, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 1.0),
                OK
            );
            assert_eq!(chahan_sim_tool_kind(h), 1);
            assert_eq!(
                chahan_sim_set_tool_pose(h, 0.0, 0.25, 0.0, 0.0, 0.0, 0.0, f64::NAN),
                E_INVALID_ARGUMENT
            );
            assert_eq!(
                chahan_sim_set_tool_pose(h, 0.0, 0.25, 0.0, 0.0, 0.0, 0.0, 1.0),
                OK
            );
            assert!(chahan_sim_tool_heap_len(h) > 50);
            assert!(!chahan_sim_tool_heap_xz(h).is_null());
            assert_eq!(chahan_sim_tool_volume_m3(h), 0.0);
            let p = chahan_sim_tool_pose(h);
            assert_eq!(*p.add(1), 0.3);
            chahan_sim_free(h);
        }
    }
}

// ---- One recording parser for every caller (issue 11): the page reads recordings through ----
// ---- chahan::recording::parse, so the app and the CLI accept and refuse the same files.   ----

/// Doubles per sample in `chahan_recording_samples` without a tool: t, px, py, pz, qx, qy, qz, qw.
pub const RECORDING_STRIDE: u32 = 8;
/// Doubles per sample with a tool: the above, then tpx, tpy, tpz, tqx, tqy, tqz, tqw.
pub const RECORDING_STRIDE_TOOL: u32 = 15;

/// The opaque handle behind `ChahanRecording*`: a recording (parsed, or built from samples to
/// be written) flattened for reading, or the refusal.
pub struct RecordingHandle {
    /// The recording itself: what `pose_at`, `step_count` and `to_jsonl` run on.
    recording: Option<recording::Recording>,
    /// Why it was refused ("line N: ..." for a parse), empty when it was not.
    error: String,
    /// The 1-based line the error names, 0 when the recording parsed.
    error_line: u32,
    /// Why the last call on an accepted recording failed (a NaN time, a rate out of range).
    call_error: RefCell<String>,
    samples: Vec<f64>,
    stride: u32,
    /// The header's scene as JSON text (`RecordedScene::to_json`), empty without one.
    scene: String,
    /// `Recording::to_jsonl`, written on first request.
    jsonl: RefCell<String>,
}

fn accepted(rec: recording::Recording) -> RecordingHandle {
    let stride = if rec.tool.is_some() {
        RECORDING_STRIDE_TOOL
    } else {
        RECORDING_STRIDE
    };
    let mut samples = Vec::with_capacity(rec.samples.len() * stride as usize);
    for s in &rec.samples {
        samples.push(s.time_s);
        samples.extend_from_slice(&pose_array(&s.pose));
        if rec.tool.is_some() {
            // parse() gives every sample of a tool recording its tool pose.
            samples.extend_from_slice(&pose_array(&s.tool.unwrap_or_default()));
        }
    }
    RecordingHandle {
        scene: rec.scene.as_ref().map_or(String::new(), |s| s.to_json()),
        recording: Some(rec),
        error: String::new(),
        error_line: 0,
        call_error: RefCell::new(String::new()),
        samples,
        stride,
        jsonl: RefCell::new(String::new()),
    }
}

fn refused(error: String, line: u32) -> RecordingHandle {
    RecordingHandle {
        recording: None,
        error,
        error_line: line,
        call_error: RefCell::new(String::new()),
        samples: Vec::new(),
        stride: RECORDING_STRIDE,
        scene: String::new(),
        jsonl: RefCell::new(String::new()),
    }
}

impl RecordingHandle {
    /// The accepted recording, or `Err` with the reason kept for `chahan_recording_last_error`.
    fn check_call(&self, what: &str, time_or_rate: f64) -> Result<&recording::Recording, i32> {
        let fail = |msg: String| {
            *self.call_error.borrow_mut() = msg;
        };
        let Some(rec) = &self.recording else {
            fail(format!("{what} on a refused recording ({})", self.error));
            return Err(E_PARSE);
        };
        if !time_or_rate.is_finite() {
            fail(format!("{what}: {time_or_rate} is not a finite number"));
            return Err(E_INVALID_ARGUMENT);
        }
        Ok(rec)
    }
}

/// Parses `text` as `chahan replay` does; the handle holds the recording or the refusal.
pub fn parse_recording(text: &str) -> RecordingHandle {
    match recording::parse(text) {
        Ok(rec) => accepted(rec),
        Err(e) => refused(e.to_string(), e.line as u32),
    }
}

/// Builds the recording a writer means to save, refused unless the model's own parser reads
/// it back: so a page can only write files that `chahan replay` accepts. `samples` is
/// `stride` doubles a sample (as `chahan_recording_samples`), `scene_json` the header's scene
/// (empty for none).
pub fn build_recording(
    samples: &[f64],
    stride: u32,
    tool: u32,
    description: &str,
    scene_json: &str,
) -> RecordingHandle {
    let tool = match tool {
        0 => None,
        k => match chahan::ToolKind::from_code(k) {
            Some(t) => Some(t),
            None => {
                return refused(
                    format!("unknown tool kind {k} (0 none, 1 spatula, 2 ladle)"),
                    0,
                )
            }
        },
    };
    let expected = if tool.is_some() {
        RECORDING_STRIDE_TOOL
    } else {
        RECORDING_STRIDE
    };
    if stride != expected {
        return refused(
            format!(
                "a recording {} a tool has {expected} doubles a sample, got stride {stride}",
                if tool.is_some() { "with" } else { "without" }
            ),
            0,
        );
    }
    if let Some(i) = samples.iter().position(|v| !v.is_finite()) {
        let k = i / stride as usize;
        return refused(
            format!(
                "sample {k}: value {} is {}, not a finite number",
                i % stride as usize,
                samples[i]
            ),
            0,
        );
    }
    let scene = if scene_json.trim().is_empty() {
        None
    } else {
        let value: serde_json::Value = match serde_json::from_str(scene_json) {
            Ok(v) => v,
            Err(e) => return refused(format!("scene is not JSON: {e}"), 0),
        };
        match RecordedScene::from_json(&value) {
            Ok(s) => Some(s),
            Err(e) => return refused(format!("{}: {}", e.field, e.message), 0),
        }
    };
    let pose = |s: &[f64]| pose_from(&[s[0], s[1], s[2], s[3], s[4], s[5], s[6]]);
    let rec = recording::Recording {
        description: description.to_string(),
        samples: samples
            .chunks_exact(stride as usize)
            .map(|s| recording::Sample {
                time_s: s[0],
                pose: pose(&s[1..8]),
                tool: tool.map(|_| pose(&s[8..15])),
            })
            .collect(),
        scene,
        tool,
    };
    // The one validator: what the parser refuses here it would refuse when read back.
    let text = rec.to_jsonl();
    match recording::parse(&text) {
        Ok(_) => {
            let h = accepted(rec);
            *h.jsonl.borrow_mut() = text;
            h
        }
        Err(e) if e.line >= 2 => refused(format!("sample {}: {}", e.line - 2, e.kind), 0),
        Err(e) => refused(format!("header: {}", e.kind), 0),
    }
}

unsafe fn text_arg(ptr: *const u8, len: u32) -> Option<String> {
    if len == 0 {
        return Some(String::new());
    }
    if ptr.is_null() {
        return None;
    }
    Some(String::from_utf8_lossy(std::slice::from_raw_parts(ptr, len as usize)).into_owned())
}

/// Parses a recording (UTF-8 JSON Lines; invalid sequences read as U+FFFD). Never null:
/// `chahan_recording_status` says whether it parsed. Free with `chahan_recording_free`.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_parse(text: *const u8, len: u32) -> *mut RecordingHandle {
    let h = match text_arg(text, len) {
        Some(t) => parse_recording(&t),
        None => refused("null recording pointer".into(), 0),
    };
    Box::into_raw(Box::new(h))
}

/// Builds a recording to write (`build_recording`). Never null; check `chahan_recording_status`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn chahan_recording_new(
    samples: *const f64,
    count: u32,
    stride: u32,
    tool: u32,
    description: *const u8,
    description_len: u32,
    scene_json: *const u8,
    scene_json_len: u32,
) -> *mut RecordingHandle {
    let values = if count == 0 || stride == 0 {
        Some(&[][..])
    } else if samples.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(
            samples,
            count as usize * stride as usize,
        ))
    };
    let h = match (
        values,
        text_arg(description, description_len),
        text_arg(scene_json, scene_json_len),
    ) {
        (Some(v), Some(d), Some(s)) => build_recording(v, stride, tool, &d, &s),
        _ => refused("null samples, description or scene pointer".into(), 0),
    };
    Box::into_raw(Box::new(h))
}

#[no_mangle]
pub unsafe extern "C" fn chahan_recording_free(rec: *mut RecordingHandle) {
    if !rec.is_null() {
        drop(Box::from_raw(rec));
    }
}

/// `OK` when the recording parsed, `E_PARSE` when refused, `E_NULL` for a null handle.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_status(rec: *const RecordingHandle) -> i32 {
    match rec.as_ref() {
        None => E_NULL,
        Some(h) if h.recording.is_some() => OK,
        Some(_) => E_PARSE,
    }
}
recording_getter!(chahan_recording_error -> *const u8, std::ptr::null(), |h| h.error.as_ptr());
recording_getter!(chahan_recording_error_len -> u32, 0, |h| h.error.len() as u32);
recording_getter!(chahan_recording_error_line -> u32, 0, |h| h.error_line);
recording_getter!(chahan_recording_sample_count -> u32, 0, |h| h.recording.as_ref().map_or(0, |r| r.samples.len() as u32));
recording_getter!(
    /// Doubles per sample: 8 without a tool, 15 with one.
    chahan_recording_sample_stride -> u32, 0, |h| h.stride);
/// count × stride doubles, or null when refused / empty.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_samples(rec: *const RecordingHandle) -> *const f64 {
    match rec.as_ref() {
        Some(h) if !h.samples.is_empty() => h.samples.as_ptr(),
        _ => std::ptr::null(),
    }
}
recording_getter!(
    /// 0 none, 1 spatula, 2 ladle (as `chahan_sim_set_tool`).
    chahan_recording_tool_kind -> u32, 0, |h| h.recording.as_ref().and_then(|r| r.tool).map_or(0, |t| t.code()));
recording_getter!(chahan_recording_description -> *const u8, std::ptr::null(), |h| h.recording.as_ref().map_or(std::ptr::null(), |r| r.description.as_ptr()));
recording_getter!(chahan_recording_description_len -> u32, 0, |h| h.recording.as_ref().map_or(0, |r| r.description.len() as u32));
recording_getter!(chahan_recording_scene_json -> *const u8, std::ptr::null(), |h| h.scene.as_ptr());
recording_getter!(chahan_recording_scene_json_len -> u32, 0, |h| h.scene.len() as u32);
recording_getter!(
    /// Why the last pose, step-count or write call on this recording failed.
    chahan_recording_last_error -> *const u8, std::ptr::null(), |h| h.call_error.borrow().as_ptr());
recording_getter!(chahan_recording_last_error_len -> u32, 0, |h| h.call_error.borrow().len() as u32);
recording_getter!(
    /// `Recording::duration_s`: the last sample's time, s (0 when refused).
    chahan_recording_duration_s -> f64, 0.0, |h| h.recording.as_ref().map_or(0.0, |r| r.duration_s()));

/// A pose of the recording at `t_s` (`pose_of`: the pan's or the tool's) written to `out`
/// (7 doubles); a NaN time, a refused recording or no such pose is a status with a reason.
unsafe fn recording_pose(
    rec: *const RecordingHandle,
    t_s: f64,
    out: *mut f64,
    what: &str,
    pose_of: impl Fn(&recording::Recording, f64) -> Option<PanPose>,
) -> i32 {
    let Some(h) = rec.as_ref() else { return E_NULL };
    if out.is_null() {
        return E_NULL;
    }
    match h.check_call(what, t_s).map(|r| pose_of(r, t_s)) {
        Ok(Some(pose)) => {
            std::ptr::copy_nonoverlapping(pose_array(&pose).as_ptr(), out, 7);
            OK
        }
        Ok(None) => {
            *h.call_error.borrow_mut() = "the recording has no tool".into();
            E_INVALID_ARGUMENT
        }
        Err(code) => code,
    }
}

/// `Recording::pose_at`: the pan's pose at `t_s` (7 doubles to `out`), as `chahan replay` feeds it.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_pose_at(
    rec: *const RecordingHandle,
    t_s: f64,
    out: *mut f64,
) -> i32 {
    recording_pose(rec, t_s, out, "pose_at time", |r, t| Some(r.pose_at(t)))
}

/// `Recording::tool_pose_at`: the tool's pose at `t_s`; `E_INVALID_ARGUMENT` without a tool.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_tool_pose_at(
    rec: *const RecordingHandle,
    t_s: f64,
    out: *mut f64,
) -> i32 {
    recording_pose(rec, t_s, out, "tool_pose_at time", |r, t| r.tool_pose_at(t))
}

/// `replay::scene_due`: applies to `sim` what the recording's scene lays or pours before
/// step `k` of a replay at `hz` (`k = 0`: before the first step, the ingredients laid at the
/// start). Every caller that steps through a recording itself calls it before each step, so
/// the scene is applied as `chahan replay` applies it. `OK`, or an error on the simulation
/// (`chahan_sim_last_error`; a refused ingredient) or `E_NULL`.
#[no_mangle]
pub unsafe extern "C" fn chahan_sim_recording_ingredients_due(
    sim: *mut Handle,
    rec: *const RecordingHandle,
    k: u64,
    hz: f64,
) -> i32 {
    let (Some(h), Some(r)) = (handle_mut(sim), rec.as_ref()) else {
        return E_NULL;
    };
    let Some(recording) = r.recording.as_ref() else {
        h.error = format!("the recording was refused: {}", r.error);
        return E_INVALID_ARGUMENT;
    };
    if !hz.is_finite() || !(MIN_STEP_HZ..=MAX_STEP_HZ).contains(&hz) {
        h.error = format!("step rate {hz} Hz must be between {MIN_STEP_HZ} and {MAX_STEP_HZ}");
        return E_INVALID_ARGUMENT;
    }
    let result = replay::scene_due(&mut h.sim, recording, k, hz);
    h.report(result)
}

/// `replay::step_count`: the steps of 1/`hz` that cover the recording, or a negative status
/// for a rate `chahan replay` refuses.
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_step_count(rec: *const RecordingHandle, hz: f64) -> i64 {
    let Some(h) = rec.as_ref() else {
        return E_NULL as i64;
    };
    match h.check_call("step rate", hz) {
        Ok(_) if !(MIN_STEP_HZ..=MAX_STEP_HZ).contains(&hz) => {
            *h.call_error.borrow_mut() =
                format!("step rate {hz} Hz must be between {MIN_STEP_HZ} and {MAX_STEP_HZ}");
            E_INVALID_ARGUMENT as i64
        }
        Ok(r) => replay::step_count(r, hz) as i64,
        Err(code) => code as i64,
    }
}

/// `Recording::to_jsonl`: the recording as the CLI writes it (null when refused).
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_jsonl(rec: *const RecordingHandle) -> *const u8 {
    let Some(h) = rec.as_ref() else {
        return std::ptr::null();
    };
    let Some(r) = &h.recording else {
        return std::ptr::null();
    };
    let mut text = h.jsonl.borrow_mut();
    if text.is_empty() {
        *text = r.to_jsonl();
    }
    text.as_ptr()
}
/// Bytes of `chahan_recording_jsonl` (call that first).
#[no_mangle]
pub unsafe extern "C" fn chahan_recording_jsonl_len(rec: *const RecordingHandle) -> u32 {
    rec.as_ref().map_or(0, |h| h.jsonl.borrow().len() as u32)
}

#[cfg(test)]
mod recording_abi_tests {
    use super::*;

    const HEADER: &str = r#"{"format":"chahan-recording","version":1,"units":{"time":"s","position":"m","orientation":"quaternion xyzw, pan-local to world"},"frame":"world, y up, gravity -y","description":"two","scene":{"volume_m3":0.0012,"seed":3}}"#;

    fn text_of(p: *const u8, len: u32) -> String {
        if len == 0 {
            return String::new();
        }
        String::from_utf8(unsafe { std::slice::from_raw_parts(p, len as usize) }.to_vec()).unwrap()
    }

    #[test]
    fn a_good_recording_reads_back_as_one_flat_buffer() {
        let t = format!(
            "{HEADER}\n{{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}}\n{{\"t\":0.5,\"p\":[0.1,0.15,0],\"q\":[0,0,0,1]}}\n"
        );
        unsafe {
            let r = chahan_recording_parse(t.as_ptr(), t.len() as u32);
            assert_eq!(chahan_recording_status(r), OK);
            assert_eq!(chahan_recording_sample_count(r), 2);
            assert_eq!(chahan_recording_sample_stride(r), RECORDING_STRIDE);
            let s = std::slice::from_raw_parts(chahan_recording_samples(r), 16);
            assert_eq!(&s[8..12], &[0.5, 0.1, 0.15, 0.0]);
            assert_eq!(s[15], 1.0);
            assert_eq!(chahan_recording_tool_kind(r), 0);
            let d = text_of(
                chahan_recording_description(r),
                chahan_recording_description_len(r),
            );
            assert_eq!(d, "two");
            let scene = text_of(
                chahan_recording_scene_json(r),
                chahan_recording_scene_json_len(r),
            );
            assert_eq!(scene, r#"{"volume_m3":0.0012,"seed":3}"#);
            chahan_recording_free(r);
        }
    }

    #[test]
    fn a_bad_recording_is_refused_with_the_parsers_message_and_line() {
        let t = format!(
            "{HEADER}\n{{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}}\n{{\"t\":0.1,\"p\":[0,0.15,0],\"q\":[0,0,0,2]}}\n"
        );
        let expected = recording::parse(&t).unwrap_err().to_string();
        unsafe {
            let r = chahan_recording_parse(t.as_ptr(), t.len() as u32);
            assert_eq!(chahan_recording_status(r), E_PARSE);
            assert_eq!(chahan_recording_error_line(r), 3);
            let e = text_of(chahan_recording_error(r), chahan_recording_error_len(r));
            assert_eq!(e, expected);
            assert!(e.starts_with("line 3: quaternion is not unit"));
            assert_eq!(chahan_recording_sample_count(r), 0);
            assert!(chahan_recording_samples(r).is_null());
            chahan_recording_free(r);
            assert_eq!(chahan_recording_status(std::ptr::null()), E_NULL);
            let n = chahan_recording_parse(std::ptr::null(), 4);
            assert_eq!(chahan_recording_status(n), E_PARSE);
            chahan_recording_free(n);
        }
    }
    fn shipped(name: &str) -> String {
        std::fs::read_to_string(format!(
            "{}/../../recordings/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    #[test]
    fn pose_at_and_step_count_are_the_models_own_bit_for_bit() {
        let text = shipped("spatula-push.jsonl");
        let model = recording::parse(&text).unwrap();
        unsafe {
            let r = chahan_recording_parse(text.as_ptr(), text.len() as u32);
            assert_eq!(
                chahan_recording_step_count(r, 120.0),
                replay::step_count(&model, 120.0) as i64
            );
            assert_eq!(chahan_recording_duration_s(r), model.duration_s());
            let mut out = [0.0; 7];
            for k in 0..=1500 {
                let t = k as f64 / 137.0;
                assert_eq!(chahan_recording_pose_at(r, t, out.as_mut_ptr()), OK);
                assert_eq!(out, pose_array(&model.pose_at(t)), "pan pose at {t} s");
                assert_eq!(chahan_recording_tool_pose_at(r, t, out.as_mut_ptr()), OK);
                assert_eq!(
                    out,
                    pose_array(&model.tool_pose_at(t).unwrap()),
                    "tool pose at {t} s"
                );
            }
            chahan_recording_free(r);
        }
    }

    #[test]
    fn a_nan_time_or_a_rate_out_of_range_is_refused_with_a_reason() {
        let text = shipped("tip-out.jsonl");
        unsafe {
            let r = chahan_recording_parse(text.as_ptr(), text.len() as u32);
            let mut out = [0.0; 7];
            let err = || {
                text_of(
                    chahan_recording_last_error(r),
                    chahan_recording_last_error_len(r),
                )
            };
            assert_eq!(
                chahan_recording_pose_at(r, f64::NAN, out.as_mut_ptr()),
                E_INVALID_ARGUMENT
            );
            assert_eq!(err(), "pose_at time: NaN is not a finite number");
            assert_eq!(
                chahan_recording_step_count(r, 5.0),
                E_INVALID_ARGUMENT as i64
            );
            assert!(err().contains("step rate 5 Hz"), "{}", err());
            assert_eq!(
                chahan_recording_tool_pose_at(r, 0.0, out.as_mut_ptr()),
                E_INVALID_ARGUMENT
            );
            assert_eq!(err(), "the recording has no tool");
            chahan_recording_free(r);
        }
    }

    #[test]
    fn a_built_recording_is_written_as_the_cli_writes_it() {
        let text = shipped("scoop-to-plate.jsonl");
        unsafe {
            let p = chahan_recording_parse(text.as_ptr(), text.len() as u32);
            let (n, stride) = (
                chahan_recording_sample_count(p),
                chahan_recording_sample_stride(p),
            );
            let samples =
                std::slice::from_raw_parts(chahan_recording_samples(p), (n * stride) as usize);
            let desc = text_of(
                chahan_recording_description(p),
                chahan_recording_description_len(p),
            );
            let scene = text_of(
                chahan_recording_scene_json(p),
                chahan_recording_scene_json_len(p),
            );
            let b = chahan_recording_new(
                samples.as_ptr(),
                n,
                stride,
                chahan_recording_tool_kind(p),
                desc.as_ptr(),
                desc.len() as u32,
                scene.as_ptr(),
                scene.len() as u32,
            );
            assert_eq!(chahan_recording_status(b), OK);
            let ptr = chahan_recording_jsonl(b);
            let written = text_of(ptr, chahan_recording_jsonl_len(b));
            assert_eq!(written, recording::parse(&text).unwrap().to_jsonl());
            chahan_recording_free(b);
            chahan_recording_free(p);
        }
    }

    #[test]
    fn a_recording_the_parser_would_refuse_is_not_written() {
        let mut samples = vec![0.0, 0.0, 0.15, 0.0, 0.0, 0.0, 0.0, 1.0];
        samples.extend([0.1, 0.0, 0.15, 0.0, 0.0, 0.0, 0.0, 2.0]);
        let r = build_recording(&samples, 8, 0, "", "");
        assert!(
            r.error.starts_with("sample 1: quaternion is not unit"),
            "{}",
            r.error
        );
        samples[9] = f64::NAN;
        let r = build_recording(&samples, 8, 0, "", "");
        assert_eq!(r.error, "sample 1: value 1 is NaN, not a finite number");
        let r = build_recording(&samples[..8], 8, 0, "", r#"{"model":"lattice-only [14]"}"#);
        assert!(
            r.error.starts_with("scene.model: \"lattice-only [14]\""),
            "{}",
            r.error
        );
    }

    #[test]
    fn a_simulations_scene_names_its_model_and_replays_in_it() {
        for (code, model) in MODELS.iter().enumerate() {
            let cfg = config(2, 0, 10.0, code as u32, 4, 0.0007).unwrap();
            let sim = Simulation::new(cfg).unwrap();
            let scene = scene_of(&sim, 120.0).unwrap();
            let json = scene.to_json();
            assert!(
                json.contains(&format!("\"model\":\"{}\"", model.name())),
                "{json}"
            );
            assert!(json.contains("\"container\":\"baking-dish\""), "{json}");
            let mut back = SimConfig::default();
            RecordedScene::from_json(&serde_json::from_str(&json).unwrap())
                .unwrap()
                .apply(&mut back);
            let c = sim.config();
            assert_eq!(
                (
                    back.model,
                    back.lattice,
                    back.seed,
                    back.volume_m3,
                    &back.container
                ),
                (c.model, c.lattice, c.seed, c.volume_m3, &c.container)
            );
            assert_eq!(back.params.repose_angle_rad, c.params.repose_angle_rad);
        }
        let sim = Simulation::new(SimConfig::default()).unwrap();
        assert!(scene_of(&sim, f64::NAN).is_err());
    }
}

// The f64 heights (`chahan_sim_height`), checked against the model's heightfield.
#[cfg(test)]
mod heights_abi_tests {
    use super::*;

    #[test]
    fn heights_are_the_models_f64_heightfield_of_each_body() {
        let sim = chahan_sim_new(0, 0, 10.0, 0, 1, 0.0008);
        unsafe {
            assert_eq!(chahan_sim_heap_mound(sim, 0.08), OK);
            for body in 0..3 {
                let n = chahan_sim_lattice_len(sim, body) as usize;
                let got = std::slice::from_raw_parts(chahan_sim_height(sim, body), n);
                let heap = (*sim).heap(body).unwrap();
                assert_eq!(got, &heap.height_m[..]);
            }
            // The pan's heights hold the serving: A_cell Σ h = the pan's volume.
            let n = chahan_sim_lattice_len(sim, 0) as usize;
            let pan = std::slice::from_raw_parts(chahan_sim_height(sim, 0), n);
            assert!(pan.iter().any(|&h| h > 0.0));
            assert!(chahan_sim_height(sim, 3).is_null());
            assert!(chahan_sim_height(std::ptr::null(), 0).is_null());
            chahan_sim_free(sim);
        }
    }
}
