//! Every tuning constant of the model in one place, with its unit and the equation it feeds.

/// Which equations drive the heightfield.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The thesis's model with the project's readings (model.md) and the repose-collapse
    /// extension: what the app shows by default.
    Thesis,
    /// The equations as printed (2.6–2.12 literally, no repose collapse), to show what they do.
    ThesisStrict,
    /// The old lattice model of reference [14]: no particles, heights below `H_m` gathered into
    /// neighbouring points, no spill.
    LatticeOnly,
}

/// Which stages a model runs: derived once from [`Model`], so that `Simulation::step` asks
/// what to run, not which model it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stages {
    /// Take-off and the airborne sheet (stage 0; issue 9).
    pub toss: bool,
    /// `a` from the printed 2.6–2.11 and `b` from 2.12 (else the default models' sliding).
    pub printed_surface: bool,
    /// The plate-shaped deformation surface of 3.3.2 (the new model's, not reference [14]'s).
    pub plate_surface: bool,
    /// Spill boundaries, the spill and free-fall particles (3.4–3.12); else the old model's
    /// gathering of thin layers, which keeps all the rice in the pan.
    pub spill: bool,
    /// Rice above K drains to the rim at the avalanche's speed, and the rim collects it.
    pub drain_to_rim: bool,
    /// The push's pile limit and the repose collapse as a flow (extension).
    pub repose_collapse: bool,
    /// Existence-probability particles (3.1–3.3); else the mesh alone (reference [14]).
    pub particles: bool,
}

impl Model {
    /// The stages this model runs.
    pub fn stages(self) -> Stages {
        let thesis = self == Model::Thesis;
        let lattice_only = self == Model::LatticeOnly;
        Stages {
            toss: !lattice_only,
            printed_surface: self == Model::ThesisStrict,
            plate_surface: !lattice_only,
            spill: !lattice_only,
            drain_to_rim: thesis,
            repose_collapse: thesis,
            particles: !lattice_only,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Model::Thesis => "thesis",
            Model::ThesisStrict => "thesis-strict",
            Model::LatticeOnly => "lattice-only",
        }
    }
    pub fn parse(s: &str) -> Option<Model> {
        match s {
            "thesis" => Some(Model::Thesis),
            "thesis-strict" => Some(Model::ThesisStrict),
            "lattice-only" => Some(Model::LatticeOnly),
            _ => None,
        }
    }
}

/// Tuning constants. Defaults are stated here once; tests and the CLI refer to them by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Magnitude of gravity, m/s² (world −y).
    pub gravity_m_s2: f64,
    /// Angle of repose `θ` of the rice, rad (3.6, 3.8 and the repose collapse).
    pub repose_angle_rad: f64,
    /// Static friction coefficient of rice on the floor: `F'_s = μ_s · F_n` (2.12).
    pub mu_static: f64,
    /// Kinetic friction coefficient of rice on the floor: `F'_k = μ_k · F_n` (2.12).
    pub mu_kinetic: f64,
    /// Semi-major radius of the deformation surface before the wall takes its share, m:
    /// the constant `T` of 2.11 (`a = T − |N'_s|`).
    pub reach_m: f64,
    /// Wall gain, dimensionless: the constant `T` of 2.9. In the thesis model `|N'_s|` is this
    /// gain × `reach_m` × the fraction of the group pressed into the wall (model.md §7.1).
    pub wall_gain: f64,
    /// Wall gain of 2.9 as printed, used only by [`Model::ThesisStrict`]: large enough that
    /// rice touching the wall all round never moves (model.md §7.1).
    pub strict_wall_gain: f64,
    /// How far a sliding group may pile up against a wall below the angle of repose: the pile
    /// may rise towards the wall at this fraction of `tan β − μ_k` (the drive left after
    /// kinetic friction); past `θ` it may also rise at `tan(β − θ)`, the slope of boundary A.
    pub pile_fraction: f64,
    /// Height gain of 2.12 as printed (`b = T (F − F'_k) √V`), used only by
    /// [`Model::ThesisStrict`], in s⁻¹·m^-1.5 per (m/s²) so that `b` comes out in m per step.
    pub strict_height_gain: f64,
    /// Length of the half-elliptic cylinder across the force direction, m (2.3 "楕円柱の長さ").
    pub cylinder_length_m: f64,
    /// Height of the plate-shaped deformation surface (3.3.2) as a fraction of the bump height
    /// `b`; it never exceeds `H_m`.
    pub plate_fraction: f64,
    /// A point is still (3.3.3) while its height changes by at most this fraction of `H_m`
    /// per 1/60 s.
    pub stillness_fraction: f64,
    /// Convergence of the repose collapse: stop once no slope exceeds `tan θ` by more than this
    /// fraction of `H_m` of height.
    pub collapse_tolerance_fraction: f64,
    /// Upper bound on relaxation sweeps of [`crate::flow::repose_collapse::collapse`] (the
    /// convergence solve that puts a state at rest at once; the step uses the flow below).
    pub collapse_max_sweeps: u32,
    /// Most Gauss–Seidel sweeps of the push's pile limit in one step
    /// (`repose_collapse::limit_pile`: the wall stops the pushed group at once). A fixed,
    /// small bound so that a pushed step costs about what any flowing step costs: with the
    /// collapse's 48 the pushed steps were the slowest of a spilling tilt, 3–5× the mean
    /// (issue 8). Every shipped recording on 331, 2107 and ≈ 10⁴ points gives the same bits
    /// with 12 as with 48 (the later sweeps moved nothing); 6 is too few (the wall pile at 55°
    /// then stands at 32°, tests/repose_collapse.rs).
    pub pile_limit_sweeps: u32,
    /// Depth-averaged speed of the avalanching surface layer of the repose collapse, m/s
    /// (`repose_collapse::flow`). Pouliquen's flow rule (1999, "Scaling laws in granular
    /// flows down rough inclined planes", Phys. Fluids 11), `ū = β √(g h) · h / h_stop` with
    /// β = 0.136, for a layer `h` ≈ 10 grains of rice (d ≈ 3 mm, h = 3 cm) at twice its
    /// stopping depth gives 0.15 m/s; the Bagnold profile's mean (GDR MiDi 2004, "On dense
    /// granular flows", Eur. Phys. J. E 14), `ū = (2/5) β √(g h³) / d`, gives 0.29 m/s for the
    /// same layer. Surface flows in rotating drums run at 0.1–0.5 m/s. With 0.15 m/s a serving
    /// tipped to 70° pours out over a second (`tests/repose_collapse.rs`).
    pub avalanche_speed_m_s: f64,
    /// Thickness of the flowing surface layer, m: a point avalanches with at most this much of
    /// its height per `avalanche_speed · Δt / spacing` of a pass, and rice over boundary A
    /// crosses the rim where this layer reaches the rim's top (`free_fall::emit`). Surface
    /// flows on heaps are a few to ten grains deep (GDR MiDi 2004); 5 mm is two to three grains
    /// of rice across.
    pub flow_depth_m: f64,
    /// Passes of the flow per simulated second, Hz: a step of `dt` runs `ceil(dt · rate)`
    /// passes, so the pile's path does not depend on the step rate (60, 120, 240 Hz all run
    /// the same passes per second).
    pub flow_pass_rate_hz: f64,
    /// Most passes of the flow in one step (bounds the cost of a long step).
    pub flow_max_passes: u32,
    /// Time constant of the low-pass on the pan's measured acceleration and angular velocity, s.
    pub kinematics_filter_s: f64,
    /// Time constant of the low-pass on the force that places spill boundary A and tilts the
    /// effective horizontal of the repose collapse, s: rice needs time to flow, so a brief
    /// shake neither empties the pan nor carries a heap across it in one step. 0.1 s since the
    /// spill drains to the rim at the avalanche's speed (`spill_boundary::drain_towards_rim`,
    /// issue 8), which now carries the spill's time course. The filter, judged against a push
    /// that uses the instantaneous force, makes shaking depend on the lattice: a pan at 50°
    /// shaken 1.5 cm at 3 Hz keeps 0.848 of its serving on 331 points and 0.930 on 2107 with
    /// 0.15 s (ratio 1.096), 0.824 and 0.882 with 0.1 s (1.070), 0.663 and 0.676 with 0.05 s
    /// (1.020). Shorter is not better: at 0.05 s boundary A follows a chef's toss closely
    /// enough to pour 7 % of the serving over the rim (kept 0.927, against 1.000 at 0.1 s).
    pub flow_filter_s: f64,
    /// Speed at which spilled rice runs along the spill boundary to the rim, m/s: the surface
    /// flow's speed, as `avalanche_speed_m_s` (issue 8; it was 0.4).
    pub rim_run_speed_m_s: f64,
    /// Largest number of free-fall particles alive at once.
    pub particle_capacity: usize,
    /// Largest free-fall particle, in particle volumes `A_cell · H_m` (clumps, chapter 5 item 1).
    pub max_clump: u32,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            gravity_m_s2: 9.81,
            repose_angle_rad: 35f64.to_radians(),
            mu_static: 0.36,
            mu_kinetic: 0.30,
            reach_m: 0.06,
            wall_gain: 1.0,
            strict_wall_gain: 10.0,
            pile_fraction: 1.0,
            strict_height_gain: 4.0,
            cylinder_length_m: 0.40,
            plate_fraction: 0.25,
            stillness_fraction: 0.02,
            collapse_tolerance_fraction: 1e-3,
            collapse_max_sweeps: 48,
            pile_limit_sweeps: 12,
            avalanche_speed_m_s: 0.15,
            flow_depth_m: 0.005,
            flow_pass_rate_hz: 480.0,
            flow_max_passes: 16,
            kinematics_filter_s: 0.02,
            flow_filter_s: 0.1,
            rim_run_speed_m_s: 0.15,
            particle_capacity: 20_000,
            max_clump: 3,
        }
    }
}

impl Params {
    /// The rate of the repose collapse's flow for a step of `dt_s` seconds.
    pub fn flow_rate(&self, dt_s: f64) -> FlowRate {
        FlowRate {
            dt_s,
            speed_m_s: self.avalanche_speed_m_s,
            depth_m: self.flow_depth_m,
            pass_rate_hz: self.flow_pass_rate_hz,
            max_passes: self.flow_max_passes,
        }
    }

    /// Checks every field; the message names the field and the value.
    pub fn validate(&self) -> Result<(), String> {
        fn check(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
            if !v.is_finite() || v < lo || v > hi {
                return Err(format!("parameter {name} = {v} is outside [{lo}, {hi}]"));
            }
            Ok(())
        }
        check("gravity_m_s2", self.gravity_m_s2, 0.0, 100.0)?;
        check(
            "repose_angle_rad",
            self.repose_angle_rad,
            1f64.to_radians(),
            80f64.to_radians(),
        )?;
        check("mu_static", self.mu_static, 0.0, 5.0)?;
        check("mu_kinetic", self.mu_kinetic, 0.0, self.mu_static.max(0.0))?;
        check("reach_m", self.reach_m, 1e-4, 10.0)?;
        check("wall_gain", self.wall_gain, 0.0, 100.0)?;
        check("strict_wall_gain", self.strict_wall_gain, 0.0, 1000.0)?;
        check("pile_fraction", self.pile_fraction, 0.0, 1.0)?;
        check("strict_height_gain", self.strict_height_gain, 0.0, 1e6)?;
        check("cylinder_length_m", self.cylinder_length_m, 1e-4, 100.0)?;
        check("plate_fraction", self.plate_fraction, 0.0, 1.0)?;
        check("stillness_fraction", self.stillness_fraction, 0.0, 1.0)?;
        check(
            "collapse_tolerance_fraction",
            self.collapse_tolerance_fraction,
            1e-9,
            1.0,
        )?;
        check(
            "collapse_max_sweeps",
            self.collapse_max_sweeps as f64,
            1.0,
            10_000.0,
        )?;
        check(
            "pile_limit_sweeps",
            self.pile_limit_sweeps as f64,
            1.0,
            10_000.0,
        )?;
        check("avalanche_speed_m_s", self.avalanche_speed_m_s, 1e-3, 100.0)?;
        check("flow_depth_m", self.flow_depth_m, 1e-5, 1.0)?;
        check("flow_pass_rate_hz", self.flow_pass_rate_hz, 1.0, 1e5)?;
        check("flow_max_passes", self.flow_max_passes as f64, 1.0, 1000.0)?;
        check("kinematics_filter_s", self.kinematics_filter_s, 0.0, 1.0)?;
        check("flow_filter_s", self.flow_filter_s, 0.0, 5.0)?;
        check("rim_run_speed_m_s", self.rim_run_speed_m_s, 1e-3, 100.0)?;
        check("particle_capacity", self.particle_capacity as f64, 1.0, 1e7)?;
        check("max_clump", self.max_clump as f64, 1.0, 64.0)?;
        Ok(())
    }
}

/// Step-rate-independent reference frame time for 3.1 (the draw) and for judging a spill's
/// growth (`spill/free_fall.rs`), s.
pub const REFERENCE_FRAME_S: f64 = 1.0 / 60.0;

/// How fast the rice flows (`flow::repose_collapse::flow`): the inputs of the rate, each from
/// [`Params`] ([`Params::flow_rate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowRate {
    /// Time the flow covers, s (the step).
    pub dt_s: f64,
    /// Depth-averaged speed `u` of the flowing surface layer, m/s.
    pub speed_m_s: f64,
    /// Thickness of the flowing surface layer, m: a point flows with at most this much of its
    /// height (a deep pile avalanches in a surface layer, not as a block).
    pub depth_m: f64,
    /// Passes per second of simulated time, Hz: the step runs `ceil(dt · rate)` passes (at
    /// least one, at most `max_passes`), so the work per simulated second — and with it the
    /// result — does not depend on the step rate.
    pub pass_rate_hz: f64,
    pub max_passes: u32,
}
