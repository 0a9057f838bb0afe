//! The bodies' thermal properties and the heat flows' coefficients, SI, each with its source
//! (PLAUSIBILITY.md, "Heat", has the table with what was read).
//!
//! Temperatures are in °C (the field names say `_c`); stored energy is counted from 0 °C, so
//! the energy book's terms are sensible heats above 0 °C. Radiation uses kelvin.

/// Stefan–Boltzmann constant, W/(m² K⁴).
pub const STEFAN_BOLTZMANN_W_M2_K4: f64 = 5.670_374_419e-8;
/// 0 °C in kelvin.
pub const ZERO_C_IN_K: f64 = 273.15;
/// Molar gas constant, J/(mol K).
pub const GAS_CONSTANT_J_MOL_K: f64 = 8.314_462_618;
/// Molar mass of water, kg/mol.
pub const WATER_MOLAR_MASS_KG_MOL: f64 = 0.018_015;

/// Most a burner may be set to, W: a wok burner of a restaurant is 5–15 kW; a home ring ~3 kW.
pub const MAX_BURNER_W: f64 = 15_000.0;
/// Temperatures a setting may take, °C (a freezer's food to a pan past its smoke point).
pub const TEMPERATURE_RANGE_C: core::ops::RangeInclusive<f64> = -40.0..=400.0;

/// Every parameter of the heat model (issue 19). Defaults: a home gas ring under the thesis's
/// carbon-steel frying pan, cooked japonica rice.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatParams {
    // --- The burner ---
    /// Share of the burner's power that reaches the pan, dimensionless: a home gas hob
    /// delivers about 40 % (36–56 % in standard tests), induction 80–90 %.
    pub burner_efficiency: f64,

    // --- The pan: one temperature (a lumped body) ---
    /// Wall thickness of the pan, m (a 2 mm carbon-steel frying pan); the pan's mass is its
    /// floor and wall area × this × density.
    pub pan_thickness_m: f64,
    /// Density of the pan's metal, kg/m³ (carbon steel 7850; aluminium 2700).
    pub pan_density_kg_m3: f64,
    /// Specific heat of the pan's metal, J/(kg K) (carbon steel 490; aluminium 900).
    pub pan_specific_heat_j_kg_k: f64,
    /// Natural-convection coefficient from the pan to the room, W/(m² K) (a hot plate in still
    /// air, 5–15).
    pub pan_convection_w_m2_k: f64,
    /// Emissivity of the pan's surface, dimensionless (oxidised, seasoned steel 0.6–0.8).
    pub pan_emissivity: f64,

    // --- The food (rice and what is stir-fried into it share these) ---
    /// Dry solids per m³ of the rice bed, kg/m³ (a loose bed of cooked rice, 790 kg/m³ — USDA's
    /// 186 g per cup — at 65 % water: day-old rice, a little drier than USDA's 68.5 %).
    pub food_solids_kg_m3: f64,
    /// Water per m³ of the rice bed at the start, kg/m³ (65 % of 790 kg/m³).
    pub food_water_kg_m3: f64,
    /// Specific heat of the dry solids (starch, protein), J/(kg K).
    pub solids_specific_heat_j_kg_k: f64,
    /// Specific heat of liquid water, J/(kg K).
    pub water_specific_heat_j_kg_k: f64,
    /// Thermal conductivity of the rice bed, W/(m K) (grains, water and the air between).
    pub food_conductivity_w_m_k: f64,
    /// Contact coefficient between the pan's floor and the grains touching it, W/(m² K): the
    /// first resistance of the penetration model (Schlünder 1984), what limits the flux into
    /// a layer just laid.
    pub contact_w_m2_k: f64,
    /// Convection from the rice's top to the room, W/(m² K) (natural convection).
    pub food_convection_w_m2_k: f64,
    /// Convection from rice in flight, W/(m² K) (a column moving at ~2 m/s through air).
    pub flight_convection_w_m2_k: f64,
    /// Thickness of the sheet tossed rice flies as, m: its faces are `2 V / d` whatever slices
    /// the take-off lifts it in (a step's take-off may lift a thin layer; the sheet is the
    /// bed's depth, about a centimetre).
    pub flight_sheet_m: f64,

    // --- Water ---
    /// Latent heat of vaporisation at the boiling point, J/kg.
    pub latent_heat_j_kg: f64,
    /// Boiling point, °C (sea level).
    pub boiling_c: f64,
    /// Relative humidity of the room, dimensionless.
    pub room_humidity: f64,
    /// Density of air, kg/m³, and its specific heat, J/(kg K): the Lewis analogy turns the
    /// top's convection coefficient into its mass-transfer coefficient `β = h / (ρ c_p)`.
    pub air_density_kg_m3: f64,
    pub air_specific_heat_j_kg_k: f64,

    // --- Browning (Maillard) and the egg ---
    /// Activation energy of browning, J/mol (Arrhenius; Zanoni, Peri & Bruno 1995: dried
    /// bread crumb on a hot plate, 140–250 °C).
    pub browning_activation_j_mol: f64,
    /// Pre-exponential factor of the browning rate, 1/s (the same fit).
    pub browning_preexponential_per_s: f64,
    /// Browning index from which rice is golden, and from which it is burnt. The index is the
    /// first-order fit's progress `B = ∫k dt`, the colour change being `ΔE∞ (1 − e^(−B))`:
    /// golden at B = 0.5 (ΔE ≈ 20 of Zanoni's ΔE∞ = 52), burnt at B = 2 (86 % of the way to
    /// the darkest).
    pub golden_index: f64,
    pub burnt_index: f64,
    /// Egg sets at and above this, °C (whole egg coagulates at 70–80 °C).
    pub egg_sets_c: f64,
    /// Food at or above this is hot through, °C (the reheating guideline, "steaming hot").
    pub hot_c: f64,
}

impl Default for HeatParams {
    fn default() -> Self {
        HeatParams {
            burner_efficiency: 0.40,
            pan_thickness_m: 0.002,
            pan_density_kg_m3: 7870.0,
            pan_specific_heat_j_kg_k: 460.0,
            pan_convection_w_m2_k: 8.0,
            pan_emissivity: 0.75,
            food_solids_kg_m3: 276.5,
            food_water_kg_m3: 513.5,
            solids_specific_heat_j_kg_k: 1600.0,
            water_specific_heat_j_kg_k: 4186.0,
            food_conductivity_w_m_k: 0.35,
            contact_w_m2_k: 500.0,
            food_convection_w_m2_k: 10.0,
            flight_convection_w_m2_k: 25.0,
            flight_sheet_m: 0.01,
            latent_heat_j_kg: 2.257e6,
            boiling_c: 100.0,
            room_humidity: 0.5,
            air_density_kg_m3: 1.2,
            air_specific_heat_j_kg_k: 1006.0,
            browning_activation_j_mol: 64_151.0,
            browning_preexponential_per_s: 42_000.0,
            golden_index: 0.5,
            burnt_index: 2.0,
            egg_sets_c: 73.0,
            hot_c: 75.0,
        }
    }
}

/// The first of `params` (name, value) that breaks `ok`, as "heat parameter NAME = V RULE".
fn check(params: &[(&str, f64)], ok: impl Fn(f64) -> bool, rule: &str) -> Result<(), String> {
    match params.iter().find(|(_, v)| !ok(*v)) {
        Some((name, v)) => Err(format!("heat parameter {name} = {v} {rule}")),
        None => Ok(()),
    }
}

impl HeatParams {
    /// Refuses a parameter that would make the heat model meaningless, naming it.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("pan_thickness_m", self.pan_thickness_m),
            ("pan_density_kg_m3", self.pan_density_kg_m3),
            ("pan_specific_heat_j_kg_k", self.pan_specific_heat_j_kg_k),
            ("food_solids_kg_m3", self.food_solids_kg_m3),
            (
                "solids_specific_heat_j_kg_k",
                self.solids_specific_heat_j_kg_k,
            ),
            (
                "water_specific_heat_j_kg_k",
                self.water_specific_heat_j_kg_k,
            ),
            ("food_conductivity_w_m_k", self.food_conductivity_w_m_k),
            ("flight_sheet_m", self.flight_sheet_m),
            ("contact_w_m2_k", self.contact_w_m2_k),
            ("latent_heat_j_kg", self.latent_heat_j_kg),
            ("air_density_kg_m3", self.air_density_kg_m3),
            ("air_specific_heat_j_kg_k", self.air_specific_heat_j_kg_k),
            ("browning_activation_j_mol", self.browning_activation_j_mol),
            ("golden_index", self.golden_index),
        ];
        check(
            &positive,
            |v| v.is_finite() && v > 0.0,
            "must be finite and > 0",
        )?;
        let non_negative = [
            ("pan_convection_w_m2_k", self.pan_convection_w_m2_k),
            ("food_water_kg_m3", self.food_water_kg_m3),
            ("food_convection_w_m2_k", self.food_convection_w_m2_k),
            ("flight_convection_w_m2_k", self.flight_convection_w_m2_k),
            (
                "browning_preexponential_per_s",
                self.browning_preexponential_per_s,
            ),
        ];
        check(
            &non_negative,
            |v| v.is_finite() && v >= 0.0,
            "must be finite and ≥ 0",
        )?;
        let unit = [
            ("burner_efficiency", self.burner_efficiency),
            ("pan_emissivity", self.pan_emissivity),
            ("room_humidity", self.room_humidity),
        ];
        check(&unit, |v| (0.0..=1.0).contains(&v), "must be in [0, 1]")?;
        let temperatures = [
            ("boiling_c", self.boiling_c),
            ("egg_sets_c", self.egg_sets_c),
            ("hot_c", self.hot_c),
        ];
        check(
            &temperatures,
            |v| TEMPERATURE_RANGE_C.contains(&v),
            &format!("°C must be within {TEMPERATURE_RANGE_C:?} °C"),
        )?;
        if !(self.burnt_index.is_finite() && self.burnt_index > self.golden_index) {
            return Err(format!(
                "heat parameter burnt_index = {} must be finite and above golden_index = {}",
                self.burnt_index, self.golden_index
            ));
        }
        Ok(())
    }

    /// Heat capacity of the food's solids per m³ of bed, J/(m³ K) (water adds its own).
    #[inline]
    pub fn solids_capacity_j_m3_k(&self) -> f64 {
        self.food_solids_kg_m3 * self.solids_specific_heat_j_kg_k
    }

    /// Volumetric heat capacity of the bed at its starting water, J/(m³ K).
    #[inline]
    pub fn wet_capacity_j_m3_k(&self) -> f64 {
        self.solids_capacity_j_m3_k() + self.food_water_kg_m3 * self.water_specific_heat_j_kg_k
    }

    /// Water vapour's density over liquid water at `t_c` (°C), kg/m³, saturated: Buck's (1981)
    /// vapour pressure, ideal gas.
    pub fn saturated_vapour_kg_m3(t_c: f64) -> f64 {
        let p_pa = 611.21 * libm::exp((18.678 - t_c / 234.5) * t_c / (257.14 + t_c));
        p_pa * WATER_MOLAR_MASS_KG_MOL / (GAS_CONSTANT_J_MOL_K * (t_c + ZERO_C_IN_K))
    }

    /// d ln ρ_sat / dT at `t_c` (°C), 1/K (Buck's exponent's derivative less the ideal gas's
    /// 1/T).
    pub fn saturated_vapour_log_slope_per_k(t_c: f64) -> f64 {
        let (a, b, c) = (18.678, 234.5, 257.14);
        let num = (a - 2.0 * t_c / b) * (c + t_c) - (a * t_c - t_c * t_c / b);
        num / ((c + t_c) * (c + t_c)) - 1.0 / (t_c + ZERO_C_IN_K)
    }

    /// The top's mass-transfer coefficient for water vapour, m/s (Lewis analogy, Le ≈ 1).
    #[inline]
    pub fn vapour_transfer_m_s(&self, convection_w_m2_k: f64) -> f64 {
        convection_w_m2_k / (self.air_density_kg_m3 * self.air_specific_heat_j_kg_k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope the evaporation's linearisation uses is the derivative of the log of the
    /// saturated vapour density it linearises: against a central difference of
    /// `ln saturated_vapour_kg_m3` from the freezing point to a pan's 200 °C.
    #[test]
    fn saturated_vapour_log_slope_is_the_derivative_of_the_log_density() {
        let h = 1e-4;
        for t in [0.0, 20.0, 60.0, 100.0, 150.0, 200.0] {
            let ln = |t: f64| libm::log(HeatParams::saturated_vapour_kg_m3(t));
            let numeric = (ln(t + h) - ln(t - h)) / (2.0 * h);
            let slope = HeatParams::saturated_vapour_log_slope_per_k(t);
            assert!(
                (slope / numeric - 1.0).abs() < 1e-7,
                "{t} °C: slope {slope}, central difference {numeric}"
            );
        }
    }
}
