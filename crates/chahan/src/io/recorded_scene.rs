//! The scene a recording was made in: the optional `"scene"` object of a recording's header.
//! A recording reproduces a run only together with its scene (seed + scene + samples give
//! the same bits), so the scene travels in the file:
//!
//! ```text
//! "scene":{"volume_m3":0.0012,"container":"round-pan","lattice":"ring:10","model":"thesis",
//!          "parameters":{"repose_angle_deg":35,"mu_static":0.6,"mu_kinetic":0.5},"seed":1,"hz":120}
//! ```
//!
//! Every field is optional (a missing one keeps the replayer's default); an unknown field,
//! a wrong type or a value the model would refuse is an error naming the field.

use serde_json::{Map, Value};

use crate::base::params::Model;
use crate::heightfield::container::Container;
use crate::heightfield::lattice::LatticeSpec;
use crate::simulation::SimConfig;

/// Limits of a scene's step rate, Hz: the CLI's `--hz` range.
pub const MIN_STEP_HZ: f64 = 10.0;
pub const MAX_STEP_HZ: f64 = 10_000.0;

/// The scene of a recording (each field `None` where the header leaves it out).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RecordedScene {
    /// Rice in the pan at the start, m³.
    pub volume_m3: Option<f64>,
    /// Container preset name (`round-pan`, `square-tray`, `baking-dish`).
    pub container: Option<String>,
    pub lattice: Option<LatticeSpec>,
    pub model: Option<Model>,
    /// Angle of repose θ, degrees.
    pub repose_angle_deg: Option<f64>,
    /// Friction coefficients of the floor (2.1, 2.2), dimensionless.
    pub mu_static: Option<f64>,
    pub mu_kinetic: Option<f64>,
    pub seed: Option<u64>,
    /// Simulation steps per second the recording was made at, Hz.
    pub hz: Option<f64>,
}

/// What is wrong with a header's scene: the field (`scene.lattice`, …) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    pub field: String,
    pub message: String,
}

fn err(field: &str, message: impl Into<String>) -> SceneError {
    SceneError {
        field: format!("scene.{field}"),
        message: message.into(),
    }
}

fn number(map: &Map<String, Value>, key: &str) -> Result<Option<f64>, SceneError> {
    match map.get(key) {
        None => Ok(None),
        Some(v) => v
            .as_f64()
            .filter(|x| x.is_finite())
            .map(Some)
            .ok_or_else(|| err(key, "must be a number")),
    }
}

fn text<'a>(map: &'a Map<String, Value>, key: &str) -> Result<Option<&'a str>, SceneError> {
    match map.get(key) {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s)),
        Some(_) => Err(err(key, "must be a string")),
    }
}

impl RecordedScene {
    /// Reads the header's `"scene"` value.
    pub fn from_json(value: &Value) -> Result<RecordedScene, SceneError> {
        let map = value.as_object().ok_or_else(|| SceneError {
            field: "scene".into(),
            message: "must be a JSON object".into(),
        })?;
        const KEYS: [&str; 7] = [
            "volume_m3",
            "container",
            "lattice",
            "model",
            "parameters",
            "seed",
            "hz",
        ];
        if let Some(k) = map.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(err(
                k,
                format!("is not a scene field (expected one of {})", KEYS.join(", ")),
            ));
        }
        let mut s = RecordedScene {
            volume_m3: number(map, "volume_m3")?,
            ..RecordedScene::default()
        };
        if let Some(v) = s.volume_m3 {
            if v <= 0.0 {
                return Err(err("volume_m3", format!("{v} m³ must be positive")));
            }
        }
        if let Some(c) = text(map, "container")? {
            if Container::preset(c).is_none() {
                return Err(err(
                    "container",
                    format!("{c:?}: expected round-pan, square-tray or baking-dish"),
                ));
            }
            s.container = Some(c.to_string());
        }
        if let Some(l) = text(map, "lattice")? {
            s.lattice = Some(LatticeSpec::parse(l).map_err(|e| err("lattice", e))?);
        }
        if let Some(m) = text(map, "model")? {
            s.model = Some(Model::parse(m).ok_or_else(|| {
                err(
                    "model",
                    format!("{m:?}: expected thesis, thesis-strict or lattice-only"),
                )
            })?);
        }
        match map.get("parameters") {
            None => {}
            Some(Value::Object(p)) => {
                const PARAMS: [&str; 3] = ["repose_angle_deg", "mu_static", "mu_kinetic"];
                if let Some(k) = p.keys().find(|k| !PARAMS.contains(&k.as_str())) {
                    return Err(err(
                        &format!("parameters.{k}"),
                        format!("is not a parameter (expected {})", PARAMS.join(", ")),
                    ));
                }
                let param =
                    |k: &str| number(p, k).map_err(|e| err(&format!("parameters.{k}"), e.message));
                s.repose_angle_deg = param("repose_angle_deg")?;
                s.mu_static = param("mu_static")?;
                s.mu_kinetic = param("mu_kinetic")?;
            }
            Some(_) => return Err(err("parameters", "must be a JSON object")),
        }
        match map.get("seed") {
            None => {}
            Some(v) => {
                s.seed = Some(
                    v.as_u64()
                        .ok_or_else(|| err("seed", "must be a whole number ≥ 0"))?,
                )
            }
        }
        s.hz = number(map, "hz")?;
        if let Some(hz) = s.hz {
            if !(MIN_STEP_HZ..=MAX_STEP_HZ).contains(&hz) {
                return Err(err(
                    "hz",
                    format!("{hz} must be between {MIN_STEP_HZ} and {MAX_STEP_HZ}"),
                ));
            }
        }
        // What only the parameters together can tell (θ in range, μ_k ≤ μ_s, ...).
        let mut config = SimConfig::default();
        s.apply(&mut config);
        config.params.validate().map_err(|e| SceneError {
            field: "scene.parameters".into(),
            message: e,
        })?;
        Ok(s)
    }

    /// The scene as the header's `"scene"` object, in the documented key order.
    pub fn to_json(&self) -> String {
        let mut parts: Vec<String> = Vec::new();
        if let Some(v) = self.volume_m3 {
            parts.push(format!("\"volume_m3\":{v}"));
        }
        if let Some(c) = &self.container {
            parts.push(format!("\"container\":{}", Value::from(c.as_str())));
        }
        if let Some(l) = self.lattice {
            let t = match l {
                LatticeSpec::Ring { rings } => format!("ring:{rings}"),
                LatticeSpec::Square { spacing_m } => format!("square:{spacing_m}"),
            };
            parts.push(format!("\"lattice\":{}", Value::from(t)));
        }
        if let Some(m) = self.model {
            parts.push(format!("\"model\":{}", Value::from(m.name())));
        }
        let params: Vec<String> = [
            ("repose_angle_deg", self.repose_angle_deg),
            ("mu_static", self.mu_static),
            ("mu_kinetic", self.mu_kinetic),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| format!("\"{k}\":{v}")))
        .collect();
        if !params.is_empty() {
            parts.push(format!("\"parameters\":{{{}}}", params.join(",")));
        }
        if let Some(s) = self.seed {
            parts.push(format!("\"seed\":{s}"));
        }
        if let Some(hz) = self.hz {
            parts.push(format!("\"hz\":{hz}"));
        }
        format!("{{{}}}", parts.join(","))
    }

    /// `config` with the scene's fields put in (the others kept).
    pub fn apply(&self, config: &mut SimConfig) {
        if let Some(v) = self.volume_m3 {
            config.volume_m3 = v;
        }
        if let Some(c) = self.container.as_deref().and_then(Container::preset) {
            config.container = c;
        }
        if let Some(l) = self.lattice {
            config.lattice = l;
        }
        if let Some(m) = self.model {
            config.model = m;
        }
        if let Some(d) = self.repose_angle_deg {
            config.params.repose_angle_rad = d.to_radians();
        }
        if let Some(m) = self.mu_static {
            config.params.mu_static = m;
        }
        if let Some(m) = self.mu_kinetic {
            config.params.mu_kinetic = m;
        }
        if let Some(s) = self.seed {
            config.seed = s;
        }
    }
}
