//! Sweeps of a case: every model at every wave frequency, in the frequency domain (serial: a
//! sweep takes under a millisecond) and in the time domain (in parallel over all cores); the
//! time domain's irregular runs are [`irregular`]'s.

pub mod irregular;
pub mod record;

use rayon::prelude::*;

use num_complex::Complex64;

use crate::assembly::{CoupledSystem, FixedSystem, Model, ModelTemplate};
use crate::bounds::UnitPowerBounds;
use crate::case::Case;
use crate::error::{Error, Number, Result};
use crate::frequency::{self, FixedResponse, SchurBasis};
use crate::pto::{PneumaticLaw, SpeedTable};
use crate::results::{ComparisonRow, ResponseRow, RowContext};
use crate::sea_state::{
    self, AnnualEnergyRow, BandEnergy, ResponseBasis, SeaState, SeaStateRow, SpectralResults, HOURS_PER_YEAR,
};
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

/// The coupled system of one model at one frequency of the case, with the excitation towards +x
/// (the sea states', irregular runs' and records' waves).
pub fn system(case: &Case, model: Model, omega_rad_s: f64) -> Result<CoupledSystem> {
    system_with(case, &case.hydrodynamics, model, omega_rad_s)
}

/// The coupled system of one model at one frequency from `database` (the case's coefficients,
/// or those of its regular waves' heading, [`Case::regular_wave_hydrodynamics`]).
fn system_with(case: &Case, database: &crate::HydroDatabase, model: Model, omega_rad_s: f64) -> Result<CoupledSystem> {
    let coefficients = database.coefficients_at(omega_rad_s)?;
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

/// A solver failure of one run of `case`, in context: the case file, the run (`run()`: the
/// model and frequency, or the sea state) and the fields most likely at fault. Input errors pass
/// unchanged: they name their file and field already.
pub(crate) fn in_run(case: &Case, run: impl FnOnce() -> String, error: Error) -> Error {
    let fields = match &error {
        Error::NewtonNotConverged { .. } => {
            "the device's stability and drive first: `body.mooring_stiffness`, `body.catenary` and the coefficients' hydrostatic stiffness (a negative or asymmetric stiffness makes the motion grow), `waves.height_m` and `chamber.air_volume_m3` (the water column must not fill the chamber), `pto`; then the integration: `time_domain.steps_per_period` (or `time_step_s`), `time_domain.newton_tolerance`, `time_domain.maximum_newton_iterations`"
        }
        Error::SingularSystem { .. } => {
            "`body.mooring_stiffness`, `body.catenary`, `body.mass_kg` and the coefficients' hydrostatic stiffness and added mass (the hull's impedance has no inverse at this frequency), then `chamber` and `pto`"
        }
        Error::DescribingFunctionNotConverged { .. } => {
            "`solve.describing_function_tolerance`, `solve.maximum_describing_function_iterations`, then the orifice (`pto.discharge_coefficient`, `pto.area_m2`)"
        }
        Error::DragLinearizationNotConverged { .. } => {
            "`solve.describing_function_tolerance`, `solve.maximum_describing_function_iterations`, then the drags (`time_domain.water_column_drag_coefficient`, `body.surge_drag_coefficient`, `body.heave_drag_coefficient`, `body.pitch_drag_coefficient_n_m_s2`)"
        }
        _ => return error,
    };
    Error::SolveFailed {
        file: case.path.clone(),
        run: run(),
        fields: fields.into(),
        source: Box::new(error),
    }
}

/// "the `model` model at ω = … rad/s (T = … s) in the `domain`", for [`in_run`].
fn run_at(model: Model, omega_rad_s: f64, domain: &str) -> String {
    format!(
        "the {} model at ω = {} rad/s (T = {} s) in the {domain}",
        model.name(),
        Number::significant(omega_rad_s, 6),
        Number::significant(waves::period_from_omega(omega_rad_s), 5)
    )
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
        wave_heading_deg: case.wave_heading_deg,
        incident_power_w: waves::incident_power(
            case.wave_height_m,
            case.reference_width_m,
            env.water_density_kg_m3,
            env.gravity_m_s2,
            cg,
        ),
        reference_width_m: case.reference_width_m,
        free_surface_area_m2: case.device.chamber.free_surface_area_m2,
        chamber_water_depth_m: case.device.chamber.water_depth_m,
        water_density_kg_m3: env.water_density_kg_m3,
        gravity_m_s2: env.gravity_m_s2,
        validity_limits: case.validity,
        power_take_off: case.device.power_take_off.law(env.air_density_kg_m3),
    }
}

/// Solves the frequency domain of every model of the case at every frequency; rows ordered by
/// model then frequency.
///
/// Each model is prepared once ([`ModelTemplate`]: its table coefficients on the stack), then
/// each frequency is assembled, factorized once ([`SchurBasis`]) and solved by
/// [`frequency::solve_fixed`] without allocating. The answer is that of
/// [`frequency_domain_reference`] to rounding for a linear turbine, and for the orifice the same
/// fixed point found by another root finder, to the describing-function tolerance
/// (tests/frequency_domain.rs); a frequency where the mechanical impedance Z alone is singular
/// (the full system need not be) is solved by the reference path.
pub fn frequency_domain(case: &Case) -> Result<Vec<ResponseRow>> {
    let contexts: Vec<RowContext> = case.omega_rad_s.iter().map(|&w| row_context(case, w)).collect();
    let env = &case.environment;
    let database = case.regular_wave_hydrodynamics()?;
    let database = database.as_ref();
    let mut rows = Vec::with_capacity(case.models.len() * case.omega_rad_s.len());
    for &model in &case.models {
        let p_atm = env.atmospheric_pressure_pa;
        if case.device.drag.is_on() {
            // The drags' fixed point solves a re-damped system per iteration: the general path.
            solve_model_reference(case, database, model, &mut rows)?;
            continue;
        }
        match model {
            Model::Sdof => match ModelTemplate::<1>::new(&case.device, database, model, p_atm) {
                Some(template) => solve_model(case, &template, &contexts, &mut rows)?,
                None => solve_model_reference(case, database, model, &mut rows)?,
            },
            Model::Mdof => match ModelTemplate::<4>::new(&case.device, database, model, p_atm) {
                Some(template) => solve_model(case, &template, &contexts, &mut rows)?,
                None => solve_model_reference(case, database, model, &mut rows)?,
            },
        }
    }
    Ok(rows)
}

/// [`frequency_domain`] through the general path: per (model, ω) the interpolated table
/// ([`crate::HydroDatabase::coefficients_at`]), [`CoupledSystem::assemble`] and
/// [`frequency::solve`] (one (n+1)×(n+1) LU per describing-function evaluation). The reference
/// the fast path is tested and benchmarked against.
pub fn frequency_domain_reference(case: &Case) -> Result<Vec<ResponseRow>> {
    let database = case.regular_wave_hydrodynamics()?;
    let mut rows = Vec::with_capacity(case.models.len() * case.omega_rad_s.len());
    for &model in &case.models {
        solve_model_reference(case, database.as_ref(), model, &mut rows)?;
    }
    Ok(rows)
}

fn solve_model_reference(
    case: &Case,
    database: &crate::HydroDatabase,
    model: Model,
    rows: &mut Vec<ResponseRow>,
) -> Result<()> {
    for &omega in &case.omega_rad_s {
        let system = system_with(case, database, model, omega)?;
        let row = solve_reference(case, &system, &row_context(case, omega))
            .map_err(|e| in_run(case, || run_at(model, omega, "frequency domain"), e))?;
        rows.push(row);
    }
    Ok(())
}

fn solve_reference(case: &Case, system: &CoupledSystem, context: &RowContext) -> Result<ResponseRow> {
    let (response, drag) = frequency::solve_with_drag(
        system,
        &case.device.drag,
        case.device.chamber.free_surface_area_m2,
        waves::regular::amplitude_m(case.wave_height_m),
        &case.device.power_take_off,
        case.environment.air_density_kg_m3,
        &case.frequency_domain,
    )?;
    let mut row = ResponseRow::new(system, &response, context);
    row.drag_damping = drag.dampings;
    Ok(row)
}

fn solve_model<const N: usize>(
    case: &Case,
    template: &ModelTemplate<N>,
    contexts: &[RowContext],
    rows: &mut Vec<ResponseRow>,
) -> Result<()> {
    for (&omega, context) in case.omega_rad_s.iter().zip(contexts) {
        let system = template.at(omega)?;
        let in_context = |e| in_run(case, || run_at(system.model, omega, "frequency domain"), e);
        let row = match SchurBasis::new(&system) {
            Ok(basis) => {
                let response = frequency::solve_fixed(
                    &system,
                    &basis,
                    waves::regular::amplitude_m(case.wave_height_m),
                    &case.device.power_take_off,
                    case.environment.air_density_kg_m3,
                    &case.frequency_domain,
                )
                .map_err(in_context)?;
                fixed_row(&system, &response, context)
            }
            Err(_) => solve_reference(case, &system.to_coupled(), context).map_err(in_context)?,
        };
        rows.push(row);
    }
    Ok(())
}

/// [`ResponseRow::new`] for a stack system and response (the same quantities, no allocation).
fn fixed_row<const N: usize>(
    system: &FixedSystem<N>,
    response: &FixedResponse<N>,
    context: &RowContext,
) -> ResponseRow {
    let mut displacement: [Option<Complex64>; 4] = [None; 4];
    let mut added_mass = [None; 4];
    let mut radiation_damping = [None; 4];
    for (i, dof) in system.model.dofs().iter().enumerate() {
        displacement[dof.index()] = Some(response.displacement[i]);
        added_mass[dof.index()] = Some(system.added_mass[(i, i)]);
        radiation_damping[dof.index()] = Some(system.radiation_damping[(i, i)]);
    }
    ResponseRow {
        model: system.model,
        omega_rad_s: system.omega_rad_s,
        wavenumber_rad_m: context.wavenumber_rad_m,
        water_depth_m: context.water_depth_m,
        wave_height_m: context.wave_height_m,
        wave_heading_deg: context.wave_heading_deg,
        displacement,
        relative_stroke_m: -system.volume_change(&response.displacement) / context.free_surface_area_m2,
        pressure_pa: response.pressure_pa,
        volume_flux_m3_s: response.volume_flux_m3_s,
        conductance_m3_s_pa: response.conductance_m3_s_pa,
        mean_power_w: response.mean_power_w,
        incident_power_w: context.incident_power_w,
        reference_width_m: context.reference_width_m,
        power_bounds: UnitPowerBounds::of(&system.to_coupled())
            .at_amplitude(waves::regular::amplitude_m(context.wave_height_m)),
        validity_limits: context.validity_limits,
        added_mass,
        radiation_damping,
        chamber_water_depth_m: context.chamber_water_depth_m,
        water_density_kg_m3: context.water_density_kg_m3,
        gravity_m_s2: context.gravity_m_s2,
        describing_function_iterations: response.describing_function_iterations,
        drag_damping: [0.0; 4],
        time_domain: None,
        pto_law: context.power_take_off.label(),
        power_chain: context
            .power_take_off
            .harmonic_power_chain(response.volume_flux_m3_s.norm()),
    }
}

/// The physical inputs of a time-domain run of the case.
pub fn time_domain_inputs(case: &Case) -> TimeDomainInputs {
    let env = &case.environment;
    TimeDomainInputs {
        wave_amplitude_m: waves::regular::amplitude_m(case.wave_height_m),
        power_take_off: case.device.power_take_off,
        air_volume_m3: case.device.chamber.air_volume_m3,
        adiabatic_index: case.device.chamber.adiabatic_index,
        atmospheric_pressure_pa: env.atmospheric_pressure_pa,
        air_density_kg_m3: env.air_density_kg_m3,
        water_density_kg_m3: env.water_density_kg_m3,
        gravity_m_s2: env.gravity_m_s2,
        free_surface_area_m2: case.device.chamber.free_surface_area_m2,
        hull_drag: case.device.drag.hull,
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
    let database = case.regular_wave_hydrodynamics()?;
    let database = database.as_ref();
    let runs: Vec<(ResponseRow, Option<TimeSeries>)> = tasks(case)
        .into_par_iter()
        .map(|(model, omega)| {
            let system = system_with(case, database, model, omega)?;
            let record = case.time_series_omega_rad_s.contains(&omega);
            let initial = InitialState::default();
            let run: TimeDomainRun = match radiation_model(case, model) {
                None => time_domain::simulate(&system, &inputs, options, &initial, record),
                Some(radiation) => time_domain::simulate_with_memory(
                    &system,
                    radiation,
                    case.radiation,
                    &inputs,
                    options,
                    &initial,
                    record,
                ),
            }
            .map_err(|e| in_run(case, || run_at(model, omega, "time domain"), e))?;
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

/// The radiation model of `model` (built with the case), or `None` for the constant-coefficient
/// model.
pub fn radiation_model(case: &Case, model: Model) -> Option<&crate::radiation::RadiationModel> {
    case.models
        .iter()
        .position(|&m| m == model)
        .and_then(|k| case.radiation_models.get(k))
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

/// Solves every sea state of the case for every model (in parallel over the sea states; the
/// order of the rows and every number are those of a serial run). Each sea state's weights, band
/// energy and power flux are computed once for all models; a row with a number that is not
/// finite is refused, naming the sea state, rather than written.
pub fn sea_states(case: &Case) -> Result<SpectralResults> {
    let Some(settings) = &case.spectral else {
        return Ok(SpectralResults::default());
    };
    let states: Vec<&SeaState> = settings
        .sea_states
        .iter()
        .chain(settings.power_matrix.iter().flat_map(|m| m.bins.iter()))
        .collect();
    // Per model and quadrature node: the response basis and the power bounds (and, with drag,
    // the system, which each sea state re-damps).
    let with_drag = case.device.drag.is_on();
    let nodes: Vec<Vec<(ResponseBasis, UnitPowerBounds, Option<CoupledSystem>)>> = case
        .models
        .iter()
        .map(|&model| {
            settings
                .quadrature
                .par_iter()
                .map(|&(omega, _)| {
                    let system = system(case, model, omega)?;
                    let basis = ResponseBasis::new(&system)
                        .map_err(|e| in_run(case, || run_at(model, omega, "sea states' quadrature"), e))?;
                    let bounds = UnitPowerBounds::of(&system);
                    Ok((basis, bounds, with_drag.then_some(system)))
                })
                .collect::<Result<_>>()
        })
        .collect::<Result<_>>()?;
    let mut bases = Vec::with_capacity(nodes.len());
    let mut bounds = Vec::with_capacity(nodes.len());
    let mut systems = Vec::with_capacity(nodes.len());
    for model in nodes {
        let (mut b, mut u, mut s) = (Vec::new(), Vec::new(), Vec::new());
        for (basis, bound, system) in model {
            b.push(basis);
            u.push(bound);
            s.extend(system);
        }
        bases.push(b);
        bounds.push(u);
        systems.push(s);
    }
    let quadrature = Quadrature {
        bases: &bases,
        bounds: &bounds,
        systems: &systems,
    };
    // Per sea state, the row of each model.
    // Each thread keeps the PTO's table across its sea states (a turbine on a rotor:
    // sea_state::solve_cached); a row does not depend on what the table held before.
    let rows: Vec<Vec<SeaStateRow>> = (0..states.len())
        .into_par_iter()
        .map_init(SpeedTable::default, |table, index| {
            sea_state_rows(case, settings, states[index], index, &quadrature, table)
        })
        .collect::<Result<_>>()?;
    let count = settings.sea_states.len();
    let mut results = SpectralResults::default();
    for (m, &model) in case.models.iter().enumerate() {
        results
            .sea_states
            .extend(rows[..count].iter().map(|per_model| per_model[m].clone()));
        if settings.power_matrix.is_none() {
            continue;
        }
        let matrix: Vec<SeaStateRow> = rows[count..].iter().map(|per_model| per_model[m].clone()).collect();
        if let Some((_, scatter)) = &settings.scatter {
            annual_energy(model, &matrix, scatter, &mut results.annual_energy);
        }
        results.power_matrix.extend(matrix);
    }
    Ok(results)
}

/// Per model (outer) and quadrature node (inner): what every sea state's solve shares.
struct Quadrature<'a> {
    bases: &'a [Vec<ResponseBasis>],
    bounds: &'a [Vec<UnitPowerBounds>],
    /// The nodes' systems with drag on (each sea state re-damps them); empty without.
    systems: &'a [Vec<CoupledSystem>],
}

/// The rows of one sea state (the `index`-th of the case: the `[sea_state]`, then the bins),
/// one per model with its response bases at the quadrature nodes.
fn sea_state_rows(
    case: &Case,
    settings: &sea_state::SpectralSettings,
    state: &SeaState,
    index: usize,
    quadrature: &Quadrature,
    table: &mut SpeedTable,
) -> Result<Vec<SeaStateRow>> {
    let Quadrature { bases, bounds, systems } = *quadrature;
    let env = &case.environment;
    let weights = sea_state::spectral_weights(&state.spectrum, &settings.quadrature);
    let energy = BandEnergy::new(&state.spectrum, &settings.quadrature, &weights);
    let inverse: f64 = settings
        .quadrature
        .iter()
        .zip(&weights)
        .map(|(&(omega, _), w)| w / omega)
        .sum();
    let power_flux_w_m = state
        .spectrum
        .power_flux_w_m(env.water_depth_m, env.water_density_kg_m3, env.gravity_m_s2);
    // Component k's squared amplitude a_k² = 2 w_k: the bounds' weights.
    let amplitudes_m2: Vec<f64> = weights.iter().map(|w| 2.0 * w).collect();
    case.models
        .iter()
        .zip(bases)
        .zip(bounds)
        .enumerate()
        .map(|(m, ((&model, bases), bounds))| {
            let area = case.device.chamber.free_surface_area_m2;
            let tolerance = case.frequency_domain.describing_function_tolerance;
            let maximum = case.frequency_domain.maximum_describing_function_iterations;
            let pto = &case.device.power_take_off;
            let model_systems = systems.get(m).filter(|s| !s.is_empty());
            let response = match model_systems {
                None => sea_state::solve_cached(
                    bases,
                    &weights,
                    pto,
                    env.air_density_kg_m3,
                    area,
                    tolerance,
                    maximum,
                    Some(table),
                ),
                Some(systems) => {
                    let channels = case.device.drag.channels(
                        model.dofs(),
                        systems[0].pressure_force.as_slice(),
                        area,
                    );
                    sea_state::solve_with_drag(
                        systems,
                        &channels,
                        &weights,
                        pto,
                        env.air_density_kg_m3,
                        area,
                        tolerance,
                        maximum,
                    )
                }
            }
            .map_err(|e| {
                in_run(
                    case,
                    || {
                        format!(
                            "the {} model in the sea state Hm0 = {} m, Tp = {} s",
                            model.name(),
                            Number::significant(state.spectrum.target_hm0_m(), 5),
                            Number::significant(state.spectrum.peak_period_s(), 5)
                        )
                    },
                    e,
                )
            })?;
            let mut displacement_std = [None; 4];
            for (k, dof) in model.dofs().iter().enumerate() {
                displacement_std[dof.index()] = Some(response.displacement_std[k]);
            }
            let row = SeaStateRow {
                model,
                shape_name: state.shape_name,
                target_hm0_m: state.spectrum.target_hm0_m(),
                achieved_hm0_m: 4.0 * energy.inside_m2.sqrt(),
                target_te_s: state.target_energy_period_s,
                achieved_te_s: 2.0 * std::f64::consts::PI * inverse / energy.inside_m2,
                tp_s: state.spectrum.peak_period_s(),
                gamma: state.spectrum.peak_enhancement(),
                band_energy_fraction: energy.fraction_inside(),
                power_flux_w_m,
                reference_width_m: case.reference_width_m,
                response,
                displacement_std,
                power_bounds: crate::bounds::spectral_bounds(bounds, &amplitudes_m2),
            };
            if let Some((column, value)) = row.first_non_finite() {
                return Err(Error::invalid(
                    &case.path,
                    if index < settings.sea_states.len() { "sea_state" } else { "power_matrix" },
                    format!(
                        "sea state {index} (Hm0 = {} m, Tp = {} s), model `{}`: its `{column}` came out {}, not a finite number",
                        Number(row.target_hm0_m),
                        Number::significant(row.tp_s, 4),
                        model.name(),
                        Number(value)
                    ),
                ));
            }
            Ok(row)
        })
        .collect()
}

/// The annual energy of one model: a row per scatter bin from its power-matrix rows, then the
/// total.
fn annual_energy(
    model: Model,
    matrix: &[SeaStateRow],
    scatter: &[sea_state::ScatterBin],
    out: &mut Vec<AnnualEnergyRow>,
) {
    let mut total_energy = 0.0;
    let mut total_hours = 0.0;
    // The electrical energy, where every bin's PTO gives its electrical power (a turbine).
    let mut total_electrical = Some(0.0);
    for bin in scatter {
        let response = &matrix[bin.matrix_bin].response;
        let power = response.mean_power_w;
        let energy = power * bin.hours_per_year / 1000.0;
        let electrical = response.power_chain.map(|c| c.electrical_power_w);
        let electrical_energy = electrical.map(|p| p * bin.hours_per_year / 1000.0);
        total_energy += energy;
        total_hours += bin.hours_per_year;
        total_electrical = total_electrical.zip(electrical_energy).map(|(t, e)| t + e);
        out.push(AnnualEnergyRow {
            model,
            row: "bin",
            hm0_m: Some(bin.hm0_m),
            te_s: Some(bin.te_s),
            hours_per_year: bin.hours_per_year,
            occurrence: bin.hours_per_year / HOURS_PER_YEAR,
            mean_power_w: power,
            energy_kwh_per_year: energy,
            mean_electrical_power_w: electrical,
            electrical_energy_kwh_per_year: electrical_energy,
        });
    }
    out.push(AnnualEnergyRow {
        model,
        row: "total",
        hm0_m: None,
        te_s: None,
        hours_per_year: total_hours,
        occurrence: total_hours / HOURS_PER_YEAR,
        mean_power_w: total_energy * 1000.0 / HOURS_PER_YEAR,
        energy_kwh_per_year: total_energy,
        mean_electrical_power_w: total_electrical.map(|e| e * 1000.0 / HOURS_PER_YEAR),
        electrical_energy_kwh_per_year: total_electrical,
    });
}
