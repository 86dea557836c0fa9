//! Stage 6's radiation models (docs/TIME_DOMAIN.md, "Radiation memory"): for
//! `radiation = "state_space" | "convolution"`, the [`RadiationModel`] of every model of the case
//! built once from its coefficients, the time steps of its runs checked against the model's poles
//! and kernel, and the memory's cost counted towards `limits.maximum_time_steps`.

use super::checks::Checker;
use crate::assembly::Model;
use crate::error::{Error, Number, Result};
use crate::hydro::HydroDatabase;
use crate::irregular_time_domain::{self, IrregularSettings, IrregularTimeStep};
use crate::radiation::{RadiationModel, RadiationSettings};
use crate::sea_state::SpectralSettings;
use crate::time_domain::irregular::components::{highest_component_rad_s, DEFAULT_ENERGY_FRACTION};
use crate::time_domain::{self as td, memory, RadiationKind, TimeDomainOptions, TimeStep};

/// Operations a time step of the memory-free model costs, as the limit on time steps counts
/// them (≈ 800–950 instructions measured, docs/TIME_DOMAIN.md "The step"): the radiation
/// memory's multiply-adds per step count as this many steps' worth.
pub const OPERATIONS_PER_STEP: f64 = 1000.0;

impl super::CheckedCase {
    /// The radiation model of every model of the case from its coefficients `database` (in the
    /// order of `models`; none for `radiation = "constant"`), with the time steps of the runs
    /// checked against its poles and kernel. [`build`](Self::build) keeps them in the case;
    /// `owc check` builds them to refuse what `owc run` would.
    pub fn radiation_models(&self, database: &HydroDatabase) -> Result<Vec<RadiationModel>> {
        Checker { path: &self.path }.radiation_models(
            self.radiation,
            database,
            &self.models,
            self.time_domain.as_ref().map(|o| (o, self.omega_rad_s.as_slice())),
            self.irregular.as_ref().zip(self.spectral.as_ref()),
            (self.work.time_steps, self.limits.maximum_time_steps),
        )
    }
}
impl Checker<'_> {
    /// The radiation model of every model of the case (in the order of `models`; none for the
    /// constant-coefficient model), built once from the coefficients, and the time steps of the
    /// runs checked against its poles and kernel: refusals name `time_domain.radiation` (a table
    /// that cannot support a kernel) or the field that sets Δt. `(steps, limit)`: the time steps
    /// of every run and `limits.maximum_time_steps`, which the memory's cost counts towards.
    pub(crate) fn radiation_models(
        &self,
        kind: RadiationKind,
        database: &HydroDatabase,
        models: &[Model],
        regular: Option<(&TimeDomainOptions, &[f64])>,
        irregular: Option<(&IrregularSettings, &SpectralSettings)>,
        (steps, limit): (f64, f64),
    ) -> Result<Vec<RadiationModel>> {
        if kind == RadiationKind::Constant {
            return Ok(Vec::new());
        }
        // Every run's Δt against the highest frequency it must resolve: (Δt, that ω, the field
        // that sets Δt, what). Regular waves: the wave frequency; a sea state: its highest component.
        let mut steps_of_runs: Vec<(f64, f64, &str, String)> = Vec::new();
        if let Some((options, omega_rad_s)) = regular {
            let field = match options.time_step {
                TimeStep::Fixed(_) => "time_domain.time_step_s",
                TimeStep::StepsPerPeriod(_) => "time_domain.steps_per_period",
            };
            for &omega in omega_rad_s {
                let period = 2.0 * std::f64::consts::PI / omega;
                steps_of_runs.push((
                    td::time_step_s(options.time_step, period),
                    omega,
                    field,
                    format!("the regular wave of T = {} s", Number::significant(period, 5)),
                ));
            }
        }
        if let Some((settings, spectral)) = irregular {
            let field = match settings.time_step {
                IrregularTimeStep::Fixed(_) => "time_domain.time_step_s",
                IrregularTimeStep::StepsPerPeakPeriod(_) => "time_domain.steps_per_peak_period",
            };
            let band = irregular_time_domain::band_rad_s(spectral);
            for state in irregular_time_domain::sea_states(spectral) {
                let tp = state.spectrum.peak_period_s();
                steps_of_runs.push((
                    settings.time_step_s(tp),
                    highest_component_rad_s(&state.spectrum, DEFAULT_ENERGY_FRACTION, band),
                    field,
                    format!("the sea state of Tp = {} s", Number::significant(tp, 5)),
                ));
            }
        }
        let mut built = Vec::with_capacity(models.len());
        for &model in models {
            let radiation = RadiationModel::build(database, self.path, model.dofs(), &RadiationSettings::default())
                .map_err(|error| match error {
                    Error::Invalid { field, rule, .. } => self.invalid(
                        "time_domain.radiation",
                        format!(
                            "the coefficients cannot support a radiation kernel for model `{}` ({field}: {rule})",
                            model.name()
                        ),
                    ),
                    other => other,
                })?;
            for (dt, omega, field, what) in &steps_of_runs {
                memory::check_time_step(&radiation, kind, *dt, *omega).map_err(|rule| {
                    self.invalid(
                        field,
                        format!(
                            "Δt = {} s of {what}, model `{}`: {rule}",
                            Number::significant(*dt, 5),
                            model.name()
                        ),
                    )
                })?;
            }
            built.push(radiation);
        }
        // The memory's cost per step: the block-diagonal state space about r (4 + 2n)
        // multiply-adds (its 2×2 blocks, B_r ξ̇ and C_r x), the convolution L n² with
        // L = kernel length / Δt at the shortest Δt of the runs.
        let shortest = steps_of_runs.iter().map(|s| s.0).fold(f64::INFINITY, f64::min);
        let per_step: f64 = built
            .iter()
            .map(|radiation| {
                let n = radiation.dofs().len() as f64;
                match kind {
                    RadiationKind::StateSpace => radiation.report.total_order as f64 * (4.0 + 2.0 * n),
                    RadiationKind::Convolution => (radiation.report.kernel_duration_s / shortest).ceil() * n * n,
                    RadiationKind::Constant => 0.0,
                }
            })
            .sum::<f64>()
            / built.len().max(1) as f64;
        let equivalent = steps * (1.0 + per_step / OPERATIONS_PER_STEP);
        if equivalent > limit {
            return Err(self.invalid(
                "time_domain.radiation",
                format!(
                    "the time domain's {} steps with the radiation memory's {} multiply-adds per step cost as much as {} steps of the memory-free model, more than the limit of {} (raise `limits.maximum_time_steps` on purpose, use `state_space` instead of `convolution`, or take fewer or longer steps)",
                    Number::significant(steps, 4),
                    Number::significant(per_step, 4),
                    Number::significant(equivalent, 4),
                    Number(limit)
                ),
            ));
        }
        Ok(built)
    }
}
