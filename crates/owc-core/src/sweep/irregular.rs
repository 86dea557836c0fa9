//! The irregular runs of a case (PHYSICS.md §6, §11; docs/TIME_DOMAIN.md): every model × sea
//! state × seed, in parallel over all cores. Each realization's components come from the sea
//! state's spectrum and the seed (`time_domain::irregular::discretize`), X(ω_k) from the same
//! interpolation of the table as every other solve ([`super::system`]), the plant is Cummins'
//! (M + A∞ and the radiation model the case built once per model), and beside each run the
//! spectral frequency-domain answer of the same model and sea state ([`super::sea_states`]).

use nalgebra::Vector4;
use num_complex::Complex64;
use rayon::prelude::*;

use crate::assembly::Model;
use crate::case::Case;
use crate::error::{Error, Number, Result};
use crate::irregular_time_domain::IrregularRow;
use crate::radiation::RadiationModel;
use crate::sea_state::SeaStateRow;
use crate::time_domain::irregular::{
    integrate_irregular, IrregularOptions, IrregularRun, IrregularWave, WaveComponents,
};
use crate::time_domain::memory::{KernelMemory, StateSpaceMemory};
use crate::time_domain::plant::Plant;
use crate::time_domain::{InitialState, RadiationKind, Sample};
use crate::waves::spectral::SpectralRealization;
use crate::waves::spectral::{self as irregular_time_domain, IrregularSettings};
use crate::waves::WaveInput;

/// The irregular results of a case.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IrregularResults {
    /// Per model, sea state and seed, then (with two seeds or more) the mean over the seeds.
    pub rows: Vec<IrregularRow>,
    /// The recorded runs of the sea states the case names.
    pub series: Vec<IrregularSeries>,
}

/// Every step of one recorded irregular run.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularSeries {
    /// The model.
    pub model: Model,
    /// Index of the sea state (`irregular_time_domain::sea_states`).
    pub sea_state_index: usize,
    /// The seed of the phases.
    pub seed: u64,
    /// The samples, one per step from t = 0 (with the incident elevation η).
    pub samples: Vec<Sample>,
}

/// Irregular runs of the case (models × sea states × seeds; 0 without irregular runs).
pub fn run_count(case: &Case) -> usize {
    match (&case.irregular, &case.spectral) {
        (Some(settings), Some(spectral)) => {
            case.models.len() * irregular_time_domain::sea_states(spectral).len() * settings.seeds.len()
        }
        _ => 0,
    }
}

/// One realization of a sea state: its components, shared by the models.
struct Realization {
    sea_state_index: usize,
    seed: u64,
    components: WaveComponents,
}

/// Runs every irregular run of the case in parallel; `progress` is called once per finished run
/// (from any thread). Empty results for a case without irregular runs.
pub fn irregular(case: &Case, progress: &(dyn Fn() + Sync)) -> Result<IrregularResults> {
    let (Some(settings), Some(spectral)) = (&case.irregular, &case.spectral) else {
        return Ok(IrregularResults::default());
    };
    let states = irregular_time_domain::sea_states(spectral);
    let band = irregular_time_domain::band_rad_s(spectral);
    let mut realizations = Vec::with_capacity(states.len() * settings.seeds.len());
    for (k, state) in states.iter().enumerate() {
        for &seed in &settings.seeds {
            // The record against the repeat period was checked with the case.
            let wave = SpectralRealization {
                sea_state_index: k,
                sea_state: state,
                discretization: settings.discretization(seed),
                band_rad_s: band,
            };
            let components = wave
                .components()
                .map_err(|e| irregular_time_domain::in_case_file(&case.path, e))?;
            realizations.push(Realization {
                sea_state_index: k,
                seed,
                components,
            });
        }
    }
    let spectral_results = super::sea_states(case)?;
    let per_model_sea_states = spectral.sea_states.len();
    let per_model_bins = spectral.power_matrix.as_ref().map_or(0, |m| m.bins.len());
    let spectral_row = |m: usize, k: usize| -> &SeaStateRow {
        if k < per_model_sea_states {
            &spectral_results.sea_states[m * per_model_sea_states + k]
        } else {
            &spectral_results.power_matrix[m * per_model_bins + k - per_model_sea_states]
        }
    };
    let mut plants = Vec::with_capacity(case.models.len());
    for &model in &case.models {
        let radiation = super::radiation_model(case, model).ok_or_else(|| {
            Error::invalid(
                &case.path,
                "time_domain.radiation",
                "irregular runs need radiation memory (`state_space` or `convolution`)",
            )
        })?;
        plants.push((
            model,
            Plant::cummins(&super::system(case, model, band.0)?, radiation),
            radiation,
        ));
    }
    let tasks: Vec<(usize, &Realization)> = (0..case.models.len())
        .flat_map(|m| realizations.iter().map(move |r| (m, r)))
        .collect();
    let runs: Vec<(IrregularRow, Option<IrregularSeries>)> = tasks
        .into_par_iter()
        .map(|(m, realization)| {
            let (model, plant, radiation) = &plants[m];
            let state = states[realization.sea_state_index];
            let record = settings.time_series_sea_states.contains(&realization.sea_state_index);
            let run = run_one(
                case,
                settings,
                *model,
                plant,
                radiation,
                state.spectrum.peak_period_s(),
                realization,
                record,
            )
            .map_err(|e| {
                super::in_run(
                    case,
                    || {
                        format!(
                            "the {} model in sea state {} (Hm0 = {} m, Tp = {} s), seed {}, in the irregular time domain",
                            model.name(),
                            realization.sea_state_index,
                            Number::significant(state.spectrum.target_hm0_m(), 5),
                            Number::significant(state.spectrum.peak_period_s(), 5),
                            realization.seed
                        )
                    },
                    e,
                )
            })?;
            let row = row(
                *model,
                settings,
                state.spectrum.peak_period_s(),
                realization,
                &run,
                spectral_row(m, realization.sea_state_index),
            );
            progress();
            Ok((
                row,
                run.samples.map(|samples| IrregularSeries {
                    model: *model,
                    sea_state_index: realization.sea_state_index,
                    seed: realization.seed,
                    samples,
                }),
            ))
        })
        .collect::<Result<_>>()?;
    let (seed_rows, series): (Vec<_>, Vec<_>) = runs.into_iter().unzip();
    let seeds = settings.seeds.len();
    let mut rows = Vec::with_capacity(seed_rows.len() + seed_rows.len() / seeds);
    for group in seed_rows.chunks(seeds) {
        rows.extend_from_slice(group);
        if seeds > 1 {
            rows.push(IrregularRow::mean(group));
        }
    }
    Ok(IrregularResults {
        rows,
        series: series.into_iter().flatten().collect(),
    })
}

/// One run: X(ω_k) of the model at each component, the plant and memory, the integration.
#[allow(clippy::too_many_arguments)]
fn run_one(
    case: &Case,
    settings: &IrregularSettings,
    model: Model,
    plant: &Plant,
    radiation: &RadiationModel,
    peak_period_s: f64,
    realization: &Realization,
    record: bool,
) -> Result<IrregularRun> {
    let excitation_per_amplitude = excitation_per_amplitude(case, model, &realization.components)?;
    let wave = IrregularWave::new(&realization.components, &excitation_per_amplitude, settings.ramp_s);
    let options = options(
        case,
        settings.time_step_s(peak_period_s),
        settings.duration_s,
        settings.transient_s,
    );
    integrate(case, plant, radiation, &wave, &options, record)
}

/// The options of an irregular run of the case with time step Δt (s), duration (s) and
/// transient (s); the rest from `[time_domain]`.
pub(crate) fn options(case: &Case, time_step_s: f64, duration_s: f64, transient_s: f64) -> IrregularOptions {
    let regular = case.time_domain.unwrap_or_default();
    IrregularOptions {
        time_step_s,
        duration_s,
        transient_s,
        chamber_law: regular.chamber_law,
        newton_tolerance: regular.newton_tolerance,
        maximum_newton_iterations: regular.maximum_newton_iterations,
        water_column_drag_coefficient: regular.water_column_drag_coefficient,
    }
}

/// X(ω_k) of `model` at each component (N/m on the canonical DOFs).
pub(crate) fn excitation_per_amplitude(
    case: &Case,
    model: Model,
    components: &WaveComponents,
) -> Result<Vec<Vector4<Complex64>>> {
    components
        .omega_rad_s
        .iter()
        .map(|&omega| {
            let system = super::system(case, model, omega)?;
            let mut x = Vector4::zeros();
            for (i, dof) in system.model.dofs().iter().enumerate() {
                x[dof.index()] = system.excitation[i];
            }
            Ok(x)
        })
        .collect()
}

/// Integrates `plant` with the case's radiation memory under `wave`.
pub(crate) fn integrate(
    case: &Case,
    plant: &Plant,
    radiation: &RadiationModel,
    wave: &IrregularWave,
    options: &IrregularOptions,
    record: bool,
) -> Result<IrregularRun> {
    let time_step_s = options.time_step_s;
    let inputs = super::time_domain_inputs(case);
    let initial = InitialState::default();
    let run = match case.radiation {
        RadiationKind::StateSpace => {
            let mut memory = StateSpaceMemory::new(radiation, time_step_s)?;
            integrate_irregular(plant, &mut memory, wave, &inputs, options, &initial, record)
        }
        RadiationKind::Convolution => {
            let mut memory = KernelMemory::new(radiation, time_step_s)?;
            integrate_irregular(plant, &mut memory, wave, &inputs, options, &initial, record)
        }
        RadiationKind::Constant => Err(Error::invalid(
            &case.path,
            "time_domain.radiation",
            "irregular runs need radiation memory (`state_space` or `convolution`)",
        )),
    };
    run.map_err(|e| irregular_time_domain::in_case_file(&case.path, e))
}

/// The row of one run.
fn row(
    model: Model,
    settings: &IrregularSettings,
    peak_period_s: f64,
    realization: &Realization,
    run: &IrregularRun,
    spectral: &SeaStateRow,
) -> IrregularRow {
    let mut significant_amplitude = [None; 4];
    for dof in model.dofs() {
        significant_amplitude[dof.index()] = Some(run.significant_amplitude[dof.index()]);
    }
    let steps = run.newton.steps.max(1) as f64;
    IrregularRow {
        model,
        row: "seed",
        sea_state_index: realization.sea_state_index,
        seed: Some(realization.seed),
        realizations: 1,
        time_step_s: settings.time_step_s(peak_period_s),
        duration_s: settings.duration_s,
        transient_s: settings.transient_s,
        components: realization.components.omega_rad_s.len(),
        fraction_of_m0: realization.components.fraction_of_m0,
        repeat_period_s: realization.components.repeat_period_s,
        simulated_hm0_m: 4.0 * run.elevation_m0_m2.sqrt(),
        mean_power_w: run.mean_power_w,
        power_std_w: run.power_std_w,
        mean_power_standard_error_w: run.mean_power_standard_error_w,
        peak_pressure_pa: run.peak_pressure_pa,
        pressure_std_pa: run.pressure_std_pa,
        significant_amplitude,
        significant_stroke_m: run.significant_stroke_m,
        mean_newton_iterations: run.newton.iterations as f64 / steps,
        maximum_newton_iterations: run.newton.maximum_iterations_per_step,
        energy: run.energy,
        spectral: spectral.clone(),
        chain: run.chain,
    }
}
