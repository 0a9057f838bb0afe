//! The ingredients of fried rice (具材). Each is a conserved field on the rice
//! (`heightfield::heap::Fields`): its content at a point is its share of the column's volume
//! × the height, so an ingredient goes wherever the rice that carries it goes, in every stage.
//! The rice itself is what the ingredients leave: its share is `1 − Σ shares`.

/// How an ingredient's grains are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GrainShape {
    /// A cooked rice grain: an ellipsoid about 2 : 1 : 1.
    Grain,
    /// Scrambled egg: irregular flat bits.
    Bits,
    /// Sliced scallion: green rings.
    Ring,
    /// Diced ham: cubes.
    Cube,
}

/// An ingredient the class knows (the presets of [`PRESETS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preset {
    /// Its name in scenes, recordings and the CLI.
    pub name: &'static str,
    /// Colour drawn, linear-ish sRGB bytes.
    pub colour_rgb: [u8; 3],
    /// Size of one piece as drawn, m.
    pub grain_size_m: f64,
    pub shape: GrainShape,
    /// Bulk density (pieces and the air between them), kg/m³.
    pub bulk_density_kg_m3: f64,
}

/// The presets: cooked rice (bulk density of cooked rice heaped loosely, about 0.5–0.8 g/mL),
/// scrambled egg bits, sliced scallion rings, diced ham. Sizes are what a home cook cuts.
pub const PRESETS: [Preset; 4] = [
    Preset {
        name: "rice",
        colour_rgb: [244, 239, 225],
        grain_size_m: 0.006,
        shape: GrainShape::Grain,
        bulk_density_kg_m3: 650.0,
    },
    Preset {
        name: "egg",
        colour_rgb: [242, 194, 48],
        grain_size_m: 0.010,
        shape: GrainShape::Bits,
        bulk_density_kg_m3: 550.0,
    },
    Preset {
        name: "scallion",
        colour_rgb: [95, 168, 58],
        grain_size_m: 0.006,
        shape: GrainShape::Ring,
        bulk_density_kg_m3: 300.0,
    },
    Preset {
        name: "ham",
        colour_rgb: [232, 148, 154],
        grain_size_m: 0.007,
        shape: GrainShape::Cube,
        bulk_density_kg_m3: 700.0,
    },
];

/// The preset called `name`, or an error that lists the ones there are.
pub fn preset(name: &str) -> Result<&'static Preset, String> {
    PRESETS.iter().find(|p| p.name == name).ok_or_else(|| {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        format!(
            "unknown ingredient {name:?}: expected one of {}",
            names.join(", ")
        )
    })
}

/// An ingredient in a simulation: which field carries it and how much was put in.
#[derive(Clone, Debug, PartialEq)]
pub struct Ingredient {
    pub preset: &'static Preset,
    /// The field that carries its share (`Simulation::add_field`'s index).
    pub field: usize,
    /// Everything laid and poured in so far, m³.
    pub added_m3: f64,
}

/// One laying or pouring of an ingredient, as a scene records it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Addition {
    pub name: &'static str,
    pub volume_m3: f64,
    /// Centre of the disc, pan frame (x, z), m, and its radius, m.
    pub at_m: [f64; 2],
    pub radius_m: f64,
    /// When it was poured in, s; `None`: laid at the start.
    pub time_s: Option<f64>,
}
