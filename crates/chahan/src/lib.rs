//! # Chahan — granular food in containers, in real time
//!
//! The model of "existence-probability particles for a heightfield granular-group manipulation
//! model" (the thesis in `shared/seed/`; English rendering and readings in
//! `shared/docs/model.md`): the whole serving of rice is one heightfield over the pan floor,
//! moved by a half-elliptic deformation surface and a volume correction (2.1–2.17), drawn with
//! existence-probability particles (3.1–3.3) and spilled as free-fall particles (3.4–3.12).
//! Equation numbers in this crate are the thesis's.
//!
//! This crate is pure model code: no I/O, no clocks, no platform calls; all transcendentals go
//! through `libm`, and randomness is a counter-based hash of a seed, so native and WebAssembly
//! builds compute the same bits.
//!
//! ## Conventions
//! - **Units**: SI throughout — metres, seconds, kilograms; angles in radians (degrees only
//!   where a name says `_deg`). Field names carry their unit (`_m`, `_m3`, `_m_s2`, `_rad`).
//! - **World frame**: right-handed, `y` up; gravity is `(0, −g, 0)`; the counter top is the
//!   plane `y = Scene::counter_height_m`.
//! - **Pan-local frame**: origin at the floor centre, `y` along the floor normal (up out of the
//!   pan), `x` and `z` in the floor plane. A pan pose's quaternion `(x, y, z, w)` rotates
//!   pan-local vectors into world vectors. Heights `f` are along pan-local `y`.
//! - **Lattice indexing**: a lattice is a flat list of points `0..N` with positions
//!   `(x[i], z[i])`; every per-point buffer (heights, mesh heights, spill boundary) is indexed
//!   the same way. Each point stands for the same floor area `A_cell` (m²), so the volume is
//!   `V = A_cell Σ f` (2.1, area-weighted). The ring lattice lists the centre, then ring 1
//!   (6 points), ring 2 (12), … counter-clockwise from +x; the square lattice is row-major in
//!   `z`, then `x`.
//! - **Particles** in render buffers are 4 `f32` each: x, y, z, diameter (m).
//!
//! ## Stages, in the order [`Simulation::step`] calls them
//! One folder per part of the pipeline; thesis equation numbers in brackets.
//! 1. `toss/takeoff.rs` lifts the columns the floor no longer presses and `toss/airborne.rs`
//!    flies them ballistically until they land back in the pan or leave over the rim.
//! 2. `motion/kinematics.rs` — pan pose → force per unit mass in the pan frame [§2.1, 4.1].
//! 3. `slide/deformation_surface.rs` with `slide/sliding.rs` (the default model's sliding, 2.12
//!    as we read it) and `slide/wall_reaction.rs` — centroid, direction, `a`, `b` [2.2–2.15].
//! 4. `slide/volume_correction.rs` — add the surface, rescale to the same volume [2.16, 2.17].
//! 5. `spill/spill_boundary.rs` — boundaries A, B, K, before the collapse that pours over K
//!    [3.4–3.9].
//! 6. `tools/shape.rs` (shapes, push and scoop) and `tools/tool.rs` (the held [`Tool`]).
//! 7. `flow/repose_collapse.rs` — the push's pile limit, then the flow at the avalanche's
//!    rate (extension); `slide/sliding.rs` judges whether the rice rests against the wall.
//! 8. `spill/spill_boundary.rs` — the spill [3.10–3.12]; `spill/free_fall.rs` — spilled rice
//!    as ballistic particles, landing on the plate or counter [3.4.3].
//! 9. `tools/tool.rs` — the tool's own heap spills; `flow/repose_collapse.rs` settles the
//!    landed rice.
//! 10. `heat/exchange.rs` (with heat on, `Simulation::enable_heat`) — the burner heats the pan,
//!     the pan the rice's floor layer, the layers each other and the room; water boils off,
//!     the rice browns, the egg sets; the energy book closes [ch. 1, 炒める; extension].
//! 11. `draw/existence_probability.rs` — what is drawn as mesh and what as particles [3.1–3.3].
//!
//! The old model of reference [14] (`Model::LatticeOnly`) skips 1, 5 and 7, and
//! `draw/lattice_only.rs` replaces 8 (it gathers thin layers) and 11 (mesh only);
//! `Model::ThesisStrict` runs the printed 2.6–2.12 instead of the sliding and skips 7.
//!
//! ## Fields that ride on the rice
//! [`Simulation::add_field`] registers a conserved per-point field (an ingredient's share, a
//! specific energy) on the serving. It lives in the one per-point store beside the heights,
//! [`Fields`] on every [`Heap`], and every stage moves it with the volume it moves through that
//! store's few operations (take from the top, put on top, a Jacobi pass of the flow, a column
//! with its two layers, spill into the carry, the slide's carry along the group's shift); rice
//! off a heightfield (a [`Particle`], an airborne [`Column`]) carries its [`Content`]. A field
//! added later is therefore carried everywhere without editing a stage (`tests/fields.rs`).
//! Ingredients ([`Simulation::lay_ingredient`], [`Simulation::add_ingredient`]) are such
//! fields: shares of the rice's volume, measured by [`lacey_index`]; heat
//! ([`Simulation::enable_heat`]) is five more (heat, water, browning, the egg set, the floor
//! layer's contact age), so a tossed column carries its heat into the air and back.

// Per-point stages index several structure-of-arrays buffers with one index.
#![allow(clippy::needless_range_loop)]

// The pipeline, one folder per part of the model (ARCHITECTURE.md has the table of which file
// owns which stage and equation). Folders are private: the API is what is re-exported below.
pub(crate) mod base;
pub(crate) mod draw;
pub(crate) mod flow;
pub(crate) mod heat;
pub(crate) mod heightfield;
pub(crate) mod io;
pub(crate) mod mixing;
pub(crate) mod motion;
pub(crate) mod slide;
pub(crate) mod spill;
pub(crate) mod tools;
pub(crate) mod toss;

mod simulation;

pub use base::math::{Quat, Vec3};
pub use base::params::{Model, Params, Stages};
pub use base::report::{StepError, StepStats, Volumes, MAX_POSITION_M, MAX_STEP_S};
/// The seeded, counter-based hash the model draws its random numbers with (the same bits on
/// every target): `uniform(seed, stream, index)` in [0, 1).
pub use base::rng::uniform;
/// Per-stage timers of the step off a clock the caller supplies ([`Simulation::set_stage_clock`]).
pub use base::timers::{Clock, Stage, StageTimes};
pub use heat::exchange::HeatFields;
pub use heat::properties::HeatParams;
/// The ranges heat settings are checked against (burner power, temperatures).
pub mod heat_limits {
    pub use crate::heat::properties::{MAX_BURNER_W, TEMPERATURE_RANGE_C};
}
pub use heat::{EnergyBook, Heat, HeatReport, HeatSettings};
pub use heightfield::container::{Container, ContainerError};
pub use heightfield::heap::{Content, Fields, Heap, LayeredContent, FLOOR_LAYER_M, MAX_FIELDS};
pub use heightfield::lattice::{Lattice, LatticeError, LatticeSpec};
pub use io::recorded_scene::{IngredientSpec, RecordedScene, SceneHeat, MAX_STEP_HZ, MIN_STEP_HZ};
/// Recordings: the JSON Lines format, its strict parser (`recording::parse`) and writer.
pub use io::recording;
/// The one replay loop every target shares (`replay::replay`, `replay::step_count`).
pub use io::replay;
pub use mixing::ingredient::{Addition, GrainShape, Ingredient, Preset, PRESETS};
pub use mixing::lacey::{lacey_index, GRAIN_VOLUME_M3, SAMPLE_SIDE_M};
pub use motion::kinematics::PanMotion;
pub use motion::pose::PanPose;
pub use simulation::{
    ConfigError, IngredientReport, Scene, SimConfig, Simulation, MAX_POUR_PARTICLES,
    POUR_HEIGHT_ABOVE_RIM_M,
};
pub use spill::free_fall::{FreeFall, Particle, Phase};
pub use spill::spill_boundary::capacity_m3;
pub use tools::shape::{ToolKind, ToolParams};
pub use tools::tool::Tool;
pub use toss::airborne::{Airborne, Column};

/// The stages themselves, for this crate's own tests and benches (feature `internals`, which
/// its dev-dependencies turn on). Not a stable API.
#[cfg(feature = "internals")]
pub mod internals {
    pub use crate::base::{math, params, rng};
    pub use crate::draw::{existence_probability, lattice_only};
    pub use crate::flow::repose_collapse;
    pub use crate::heat::{browning, exchange, properties};
    pub use crate::heightfield::{container, heap, lattice};
    pub use crate::io::recorded_scene;
    pub use crate::mixing::{ingredient, lacey};
    pub use crate::motion::{kinematics, pose};
    pub use crate::slide::{
        deformation_surface, group_carry, sliding, volume_correction, wall_reaction,
    };
    pub use crate::spill::{free_fall, spill_boundary};
    pub use crate::tools::{shape, tool};
    pub use crate::toss::{airborne, takeoff};
}

/// Lattices at least this large run the volume correction on all cores (feature `parallel`).
pub const PARALLEL_THRESHOLD: usize = 50_000;
