//! The frequency sweep of a case: every model at every wave frequency.

use crate::assembly::CoupledSystem;
use crate::case::Case;
use crate::error::{Error, Result};
use crate::frequency;
use crate::results::FrequencyDomainRow;
use crate::waves;

/// Solves the frequency domain of every model of the case at every frequency; rows are ordered
/// by model, then by frequency.
pub fn frequency_domain(case: &Case) -> Result<Vec<FrequencyDomainRow>> {
    let env = &case.environment;
    let chamber = &case.device.chamber;
    let mut rows = Vec::with_capacity(case.models.len() * case.omega_rad_s.len());
    for &model in &case.models {
        for &omega in &case.omega_rad_s {
            let coefficients = case.hydrodynamics.coefficients_at(omega)?;
            let system = CoupledSystem::assemble(
                &case.device,
                &coefficients,
                model,
                env.atmospheric_pressure_pa,
            )
            .ok_or_else(|| {
                Error::invalid(
                    &case.path,
                    "solve.models",
                    format!("the table lacks a DOF of `{}`", model.name()),
                )
            })?;
            let response = frequency::solve(
                &system,
                case.wave_height_m / 2.0,
                &case.device.power_take_off,
                env.air_density_kg_m3,
                &case.frequency_domain,
            )?;
            let k = waves::wavenumber(omega, env.water_depth_m, env.gravity_m_s2);
            let cg = waves::group_velocity(omega, k, env.water_depth_m);
            let incident = waves::incident_power(
                case.wave_height_m,
                case.reference_width_m,
                env.water_density_kg_m3,
                env.gravity_m_s2,
                cg,
            );
            rows.push(FrequencyDomainRow::new(
                &system,
                &response,
                k,
                env.water_depth_m,
                case.wave_height_m,
                incident,
                chamber.free_surface_area_m2,
                chamber.water_depth_m,
                env.water_density_kg_m3,
                env.gravity_m_s2,
            ));
        }
    }
    Ok(rows)
}
