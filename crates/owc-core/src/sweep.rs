//! Sweeps of a case: every model at every wave frequency, in the frequency domain (serial: a
//! sweep takes under a millisecond) and in the time domain (in parallel over all cores).

use rayon::prelude::*;

use crate::assembly::{CoupledSystem, Model};
use crate::case::Case;
use crate::error::{Error, Result};
use crate::frequency;
use crate::results::{ComparisonRow, ResponseRow, RowContext};
use crate::time_domain::{self, InitialState, Sample, TimeDomainInputs, TimeDomainOptions, TimeDomainRun};
use crate::waves;

/// Time-domain results of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDomainResults {
    /// One row per model and frequency, ordered by model then frequency.
    pub rows: Vec<ResponseRow>,
    /// The recorded runs of the frequencies the case names.
    pub series: Vec<TimeSeries>,
}

/// Every step of one recorded run.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// The model.
    pub model: Model,
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// The samples, one per step from t = 0.
    pub samples: Vec<Sample>,
}

/// The (model, ω) pairs of a case, in output order.
pub fn tasks(case: &Case) -> Vec<(Model, f64)> {
    case.models
        .iter()
        .flat_map(|&m| case.omega_rad_s.iter().map(move |&w| (m, w)))
        .collect()
}

/// The coupled system of one model at one frequency of the case.
pub fn system(case: &Case, model: Model, omega_rad_s: f64) -> Result<CoupledSystem> {
    let coefficients = case.hydrodynamics.coefficients_at(omega_rad_s)?;
    CoupledSystem::assemble(
        &case.device,
        &coefficients,
        model,
        case.environment.atmospheric_pressure_pa,
    )
    .ok_or_else(|| {
        Error::invalid(
            &case.path,
            "solve.models",
            format!("the table lacks a DOF of `{}`", model.name()),
        )
    })
}

/// What the rows of a case at one frequency share: the wave and the scales.
fn row_context(case: &Case, omega_rad_s: f64) -> RowContext {
    let env = &case.environment;
    let k = waves::wavenumber(omega_rad_s, env.water_depth_m, env.gravity_m_s2);
    let cg = waves::group_velocity(omega_rad_s, k, env.water_depth_m);
    RowContext {
        wavenumber_rad_m: k,
        water_depth_m: env.water_depth_m,
        wave_height_m: case.wave_height_m,
        incident_power_w: waves::incident_power(
            case.wave_height_m,
            case.reference_width_m,
            env.water_density_kg_m3,
            env.gravity_m_s2,
            cg,
        ),
        free_surface_area_m2: case.device.chamber.free_surface_area_m2,
        chamber_water_depth_m: case.device.chamber.water_depth_m,
        water_density_kg_m3: env.water_density_kg_m3,
        gravity_m_s2: env.gravity_m_s2,
    }
}

/// Solves the frequency domain of every model of the case at every frequency.
pub fn frequency_domain(case: &Case) -> Result<Vec<ResponseRow>> {
    let env = &case.environment;
    tasks(case)
        .into_iter()
        .map(|(model, omega)| {
            let system = system(case, model, omega)?;
            let response = frequency::solve(
                &system,
                case.wave_height_m / 2.0,
                &case.device.power_take_off,
                env.air_density_kg_m3,
                &case.frequency_domain,
            )?;
            Ok(ResponseRow::new(&system, &response, &row_context(case, omega)))
        })
        .collect()
}

/// The physical inputs of a time-domain run of the case.
pub fn time_domain_inputs(case: &Case) -> TimeDomainInputs {
    let env = &case.environment;
    TimeDomainInputs {
        wave_amplitude_m: case.wave_height_m / 2.0,
        power_take_off: case.device.power_take_off,
        air_volume_m3: case.device.chamber.air_volume_m3,
        adiabatic_index: case.device.chamber.adiabatic_index,
        atmospheric_pressure_pa: env.atmospheric_pressure_pa,
        air_density_kg_m3: env.air_density_kg_m3,
        water_density_kg_m3: env.water_density_kg_m3,
        gravity_m_s2: env.gravity_m_s2,
        free_surface_area_m2: case.device.chamber.free_surface_area_m2,
    }
}

/// Runs the time domain of every model at every frequency of the case, in parallel;
/// `progress` is called once per finished run (from any thread).
pub fn time_domain(
    case: &Case,
    options: &TimeDomainOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<TimeDomainResults> {
    let inputs = time_domain_inputs(case);
    let runs: Vec<(ResponseRow, Option<TimeSeries>)> = tasks(case)
        .into_par_iter()
        .map(|(model, omega)| {
            let system = system(case, model, omega)?;
            let record = case.time_series_omega_rad_s.contains(&omega);
            let run: TimeDomainRun =
                time_domain::simulate(&system, &inputs, options, &InitialState::default(), record)?;
            let row = ResponseRow::from_time_domain(&system, &run, &row_context(case, omega));
            progress();
            Ok((
                row,
                run.samples.map(|samples| TimeSeries {
                    model,
                    omega_rad_s: omega,
                    samples,
                }),
            ))
        })
        .collect::<Result<_>>()?;
    let (rows, series): (Vec<_>, Vec<_>) = runs.into_iter().unzip();
    Ok(TimeDomainResults {
        rows,
        series: series.into_iter().flatten().collect(),
    })
}

/// Pairs frequency- and time-domain rows of the same model and frequency.
pub fn compare(frequency_domain: &[ResponseRow], time_domain: &[ResponseRow]) -> Vec<ComparisonRow> {
    frequency_domain
        .iter()
        .zip(time_domain)
        .filter(|(f, t)| f.model == t.model && f.omega_rad_s == t.omega_rad_s)
        .map(|(f, t)| ComparisonRow {
            frequency_domain: f.clone(),
            time_domain: t.clone(),
        })
        .collect()
}
