//! Physical constants and the environment of a case (water, gravity, air).

/// Default gravitational acceleration, m/s².
pub const GRAVITY_M_S2: f64 = 9.81;
/// Default fresh-water density (laboratory basin), kg/m³.
pub const WATER_DENSITY_KG_M3: f64 = 1000.0;
/// Default air density, kg/m³ (seed eq. 8).
pub const AIR_DENSITY_KG_M3: f64 = 1.225;
/// Default atmospheric pressure, Pa.
pub const ATMOSPHERIC_PRESSURE_PA: f64 = 101_325.0;
/// Default ratio of specific heats of air (isentropic chamber), dimensionless.
pub const ADIABATIC_INDEX: f64 = 1.4;

/// The fluid environment of a device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Water depth h, m (finite and positive).
    pub water_depth_m: f64,
    /// Water density ρ, kg/m³.
    pub water_density_kg_m3: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity_m_s2: f64,
    /// Air density ρ_air, kg/m³.
    pub air_density_kg_m3: f64,
    /// Atmospheric pressure p_atm, Pa.
    pub atmospheric_pressure_pa: f64,
}

impl Environment {
    /// An environment of the given depth (m) with the default constants.
    pub fn with_depth(water_depth_m: f64) -> Self {
        Environment {
            water_depth_m,
            water_density_kg_m3: WATER_DENSITY_KG_M3,
            gravity_m_s2: GRAVITY_M_S2,
            air_density_kg_m3: AIR_DENSITY_KG_M3,
            atmospheric_pressure_pa: ATMOSPHERIC_PRESSURE_PA,
        }
    }
}
