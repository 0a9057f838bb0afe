//! What a step reports and refuses: the value types every stage and every caller shares, and
//! the limits a step's input is checked against. A leaf: it uses nothing of the model.

use core::fmt;

/// Largest accepted |position component|, m: anything beyond is a unit or tracking error.
pub const MAX_POSITION_M: f64 = 1e3;

/// Longest step accepted, s: a tenth of a second, six frames at 60 Hz; past it the explicit
/// sliding and the flow's rate would jump further than one step of rice can move.
pub const MAX_STEP_S: f64 = 0.1;

/// A pose's orientation is accepted (and normalised) when its norm lies in this range: a
/// caller's rounding or a slow drift is forgiven, a zero or garbage quaternion is not.
pub const ORIENTATION_NORM_RANGE: core::ops::RangeInclusive<f64> = 0.5..=2.0;

/// Why a step was refused (the state is left as it was).
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    TimeStep(f64),
    Position([f64; 3]),
    Orientation([f64; 4]),
    Heights(String),
}
impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::TimeStep(dt) => write!(f, "time step {dt} s must be finite and in (0, {MAX_STEP_S}]"),
            StepError::Position(p) => write!(f, "pan position {p:?} m must be finite and within {MAX_POSITION_M} m"),
            StepError::Orientation(q) => write!(f, "pan orientation {q:?} is not a unit quaternion (norm must be within {}..{} and finite)", ORIENTATION_NORM_RANGE.start(), ORIENTATION_NORM_RANGE.end()),
            StepError::Heights(s) => write!(f, "{s}"),
        }
    }
}
impl std::error::Error for StepError {}

/// Volumes of rice, m³. `pan + air + plate + counter = initial` to rounding.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Volumes {
    /// All the rice put in: the serving and every ingredient laid or poured since.
    pub initial_m3: f64,
    /// In the pan's heightfield.
    pub pan_m3: f64,
    /// In free-fall particles, plus what waits at the spill boundary to become one, plus the
    /// airborne rice of a toss (issue 9).
    pub air_m3: f64,
    pub plate_m3: f64,
    pub counter_m3: f64,
    /// On the tool's heap (spatula blade, ladle bowl), `tool_heap.rs`.
    pub tool_m3: f64,
}

impl Volumes {
    pub fn landed_m3(&self) -> f64 {
        self.plate_m3 + self.counter_m3
    }
    /// |pan + tool + air + landed − initial| / initial.
    pub fn closure_rel_error(&self) -> f64 {
        let total = self.pan_m3 + self.air_m3 + self.plate_m3 + self.counter_m3 + self.tool_m3;
        if self.initial_m3 > 0.0 {
            (total - self.initial_m3).abs() / self.initial_m3
        } else {
            total.abs()
        }
    }
}

/// What the last step did, for HUDs, tests and plots.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Semi-major radius `a` of the surface placed this step, 2.11's `a = T − |N'_s|`, m; 0 when
    /// none was placed (no sliding, or the rice rests against the wall). The wall's other
    /// share, the pile limit's, scales the surface's height and the slide, not `a`: it is in
    /// `wall_share`.
    pub semi_major_m: f64,
    /// Height of the surface, m (2.12).
    pub surface_height_m: f64,
    /// Fraction of the wanted motion refused, default models only (0 in `ThesisStrict`): while
    /// sliding, the pile limit's share `1 − λ` (the height-moment cap of
    /// `deformation_surface::plan`, with `sliding::pile_slope`), not 2.6–2.11's, which shrinks
    /// `a` instead; 1 when the rice rests against the wall (`sliding::Sliding::stop_at_wall`,
    /// its resting latch, or `a = 0`).
    pub wall_share: f64,
    /// Group sliding speed, m/s (thesis model).
    pub slide_speed_m_s: f64,
    /// Distance the centroid moved this step, m.
    pub centroid_shift_m: f64,
    /// Tilt `β` of the effective gravity from the floor normal, rad.
    pub tilt_rad: f64,
    pub collapse_sweeps: u32,
    /// Rice that crossed the spill boundary this step, m³.
    pub spilled_m3: f64,
    /// Free-fall rice that fell back into the pan this step, m³.
    pub fell_back_m3: f64,
    /// Rice that left the floor this step (take-off, issue 9), m³.
    pub took_off_m3: f64,
    /// Volume-weighted mean take-off time of this step's take-off, s (0 when none).
    pub takeoff_time_s: f64,
    /// Airborne rice that landed back in the pan this step, m³.
    pub tossed_landed_m3: f64,
    /// Volume-weighted mean flight time of the rice that landed back this step, s (0 when none).
    pub flight_time_s: f64,
}
