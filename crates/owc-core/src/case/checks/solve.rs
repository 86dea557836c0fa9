//! Checks of `[solve]` (the models against the coefficients' DOFs, the frequency-domain
//! options) and `[time_domain]` (step, windows, Newton, the recorded frequencies).

use super::Checker;
use crate::assembly::Model;
use crate::case::file::{SolveSection, TimeDomainSection};
use crate::dof::Dof;
use crate::error::{Number, Result};
use crate::frequency::FrequencyDomainOptions;
use crate::time_domain::{ChamberLaw, TimeDomainOptions, TimeStep};
use crate::waves;

/// Fewest time steps per wave period a case may ask for.
pub const MINIMUM_STEPS_PER_PERIOD: usize = 8;
/// Accepted range of `solve.describing_function_tolerance`: P̄ moves by about the tolerance, so
/// above 1e-3 the answer is no longer the fixed point; below 1e-14 rounding prevents convergence.
pub const DESCRIBING_FUNCTION_TOLERANCE_RANGE: (f64, f64) = (1e-14, 1e-3);
/// Accepted range of `time_domain.newton_tolerance` (scaled corrections).
pub const NEWTON_TOLERANCE_RANGE: (f64, f64) = (1e-13, 1e-2);
/// Most describing-function iterations a case may ask for.
pub const MAXIMUM_DESCRIBING_FUNCTION_ITERATIONS: usize = 10_000;
/// Most Newton iterations per time step a case may ask for.
pub const MAXIMUM_NEWTON_ITERATIONS: usize = 1_000;

/// The checked `[solve]` and `[time_domain]` options of a case.
pub(crate) struct SolveOptions {
    /// Frequency-domain solver options.
    pub(crate) frequency_domain: FrequencyDomainOptions,
    /// Whether to solve the frequency domain.
    pub(crate) solve_frequency_domain: bool,
    /// Time-domain options, when the time domain is asked for.
    pub(crate) time_domain: Option<TimeDomainOptions>,
    /// Frequencies (rad/s) whose time series are written.
    pub(crate) time_series_omega_rad_s: Vec<f64>,
}

impl Checker<'_> {
    /// What to solve and how: the frequency-domain options, and `[time_domain]` when the time
    /// domain is asked for; `omega_rad_s` are the case's wave frequencies.
    pub(crate) fn solve_options(
        &self,
        solve: &SolveSection,
        time_domain: &TimeDomainSection,
        omega_rad_s: &[f64],
    ) -> Result<SolveOptions> {
        let frequency_domain = self.frequency_domain(solve)?;
        let solve_frequency_domain = solve.frequency_domain.unwrap_or(true);
        let solve_time_domain = solve.time_domain.unwrap_or(false);
        if !solve_frequency_domain && !solve_time_domain {
            return Err(self.invalid(
                "solve",
                "`frequency_domain` and `time_domain` are both false: nothing to solve".into(),
            ));
        }
        let (time_domain, time_series_omega_rad_s) = if solve_time_domain {
            let (options, series) = self.time_domain(time_domain, omega_rad_s)?;
            (Some(options), series)
        } else {
            (None, Vec::new())
        };
        Ok(SolveOptions {
            frequency_domain,
            solve_frequency_domain,
            time_domain,
            time_series_omega_rad_s,
        })
    }

    /// The models to solve; each must find its DOFs among `dofs` (those of `source`).
    pub(crate) fn models(&self, solve: &SolveSection, dofs: &[Dof], source: &str) -> Result<Vec<Model>> {
        let models = match &solve.models {
            None => Model::ALL.to_vec(),
            Some(names) => {
                if names.is_empty() {
                    return Err(self.invalid("solve.models", "name at least one model (`sdof`, `mdof`)".into()));
                }
                let mut models = Vec::new();
                for (k, name) in names.iter().enumerate() {
                    let field = format!("solve.models[{k}]");
                    let model = Model::from_name(name).ok_or_else(|| {
                        self.invalid(&field, format!("unknown model `{name}`; expected `sdof` or `mdof`"))
                    })?;
                    if models.contains(&model) {
                        return Err(self.invalid(&field, format!("`{name}` is listed twice")));
                    }
                    models.push(model);
                }
                models
            }
        };
        for model in &models {
            for dof in model.dofs() {
                if !dofs.contains(dof) {
                    return Err(self.invalid(
                        "solve.models",
                        format!(
                            "model `{}` needs the {dof} DOF, which {source} does not hold",
                            model.name()
                        ),
                    ));
                }
            }
        }
        Ok(models)
    }

    pub(crate) fn frequency_domain(&self, solve: &SolveSection) -> Result<FrequencyDomainOptions> {
        let defaults = FrequencyDomainOptions::default();
        Ok(FrequencyDomainOptions {
            describing_function_tolerance: self.within(
                "solve.describing_function_tolerance",
                solve
                    .describing_function_tolerance
                    .unwrap_or(defaults.describing_function_tolerance),
                DESCRIBING_FUNCTION_TOLERANCE_RANGE,
                "(relative; P̄ moves by about the tolerance)",
            )?,
            maximum_describing_function_iterations: match solve.maximum_describing_function_iterations {
                Some(n) => self.count(
                    "solve.maximum_describing_function_iterations",
                    n,
                    1,
                    MAXIMUM_DESCRIBING_FUNCTION_ITERATIONS,
                    "(iterations)",
                )?,
                None => defaults.maximum_describing_function_iterations,
            },
        })
    }

    /// `[time_domain]`: the options of every run and the frequencies (rad/s, among the case's
    /// `omega_rad_s`) whose time series are written.
    pub(crate) fn time_domain(
        &self,
        section: &TimeDomainSection,
        omega_rad_s: &[f64],
    ) -> Result<(TimeDomainOptions, Vec<f64>)> {
        let defaults = TimeDomainOptions::default();
        let time_step = self.time_step(section, omega_rad_s)?;
        let (periods, ramp_periods, averaging_periods) = self.time_windows(section)?;
        let chamber_law = self.chamber_law(section)?;
        let newton_tolerance = self.within(
            "time_domain.newton_tolerance",
            section.newton_tolerance.unwrap_or(defaults.newton_tolerance),
            NEWTON_TOLERANCE_RANGE,
            "(scaled corrections)",
        )?;
        let maximum_newton_iterations = match section.maximum_newton_iterations {
            Some(n) => self.count(
                "time_domain.maximum_newton_iterations",
                n,
                1,
                MAXIMUM_NEWTON_ITERATIONS,
                "(iterations per step)",
            )?,
            None => defaults.maximum_newton_iterations,
        };
        let water_column_drag_coefficient = self.non_negative(
            "time_domain.water_column_drag_coefficient",
            section.water_column_drag_coefficient.unwrap_or(0.0),
            "(dimensionless)",
        )?;
        let series = self.time_series_frequencies(section, omega_rad_s)?;
        Ok((
            TimeDomainOptions {
                time_step,
                periods,
                ramp_periods,
                averaging_periods,
                chamber_law,
                newton_tolerance,
                maximum_newton_iterations,
                water_column_drag_coefficient,
            },
            series,
        ))
    }

    /// `steps_per_period` or `time_step_s` (at least [`MINIMUM_STEPS_PER_PERIOD`] steps in the
    /// shortest period of `omega_rad_s`).
    fn time_step(&self, section: &TimeDomainSection, omega_rad_s: &[f64]) -> Result<TimeStep> {
        let shortest_period = waves::period_from_omega(omega_rad_s.iter().copied().fold(0.0, f64::max));
        Ok(match (section.steps_per_period, section.time_step_s) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "time_domain",
                    "give `steps_per_period` or `time_step_s`, not both".into(),
                ))
            }
            (Some(n), None) => TimeStep::StepsPerPeriod(self.count(
                "time_domain.steps_per_period",
                n,
                MINIMUM_STEPS_PER_PERIOD,
                usize::MAX,
                "(at least 8 to resolve the wave)",
            )?),
            (None, Some(dt)) => {
                self.positive("time_domain.time_step_s", dt, "s")?;
                if dt > shortest_period / MINIMUM_STEPS_PER_PERIOD as f64 {
                    return Err(self.invalid(
                        "time_domain.time_step_s",
                        format!(
                            "{} s leaves fewer than {MINIMUM_STEPS_PER_PERIOD} steps in the shortest period {} s",
                            Number(dt),
                            Number::significant(shortest_period, 5)
                        ),
                    ));
                }
                TimeStep::Fixed(dt)
            }
            (None, None) => TimeDomainOptions::default().time_step,
        })
    }

    /// The run's length, ramp and averaging window, in wave periods: `(periods, ramp_periods,
    /// averaging_periods)`, the run long enough for the ramp and two averaging windows.
    fn time_windows(&self, section: &TimeDomainSection) -> Result<(usize, f64, usize)> {
        let defaults = TimeDomainOptions::default();
        let periods = match section.periods {
            Some(n) => self.count("time_domain.periods", n, 1, usize::MAX, "(wave periods)")?,
            None => defaults.periods,
        };
        let ramp_periods = self.non_negative(
            "time_domain.ramp_periods",
            section.ramp_periods.unwrap_or(defaults.ramp_periods),
            "periods",
        )?;
        let averaging_periods = match section.averaging_periods {
            Some(n) => self.count("time_domain.averaging_periods", n, 1, usize::MAX, "(wave periods)")?,
            None => defaults.averaging_periods,
        };
        if (periods as f64) < ramp_periods + 2.0 * averaging_periods as f64 {
            return Err(self.invalid(
                "time_domain.periods",
                format!(
                    "{periods} periods cannot hold the ramp ({}) and two averaging windows (2 × {averaging_periods}) after it",
                    Number(ramp_periods)
                ),
            ));
        }
        Ok((periods, ramp_periods, averaging_periods))
    }

    /// `time_domain.chamber_law`: `linearized` (the default) or `isentropic`.
    fn chamber_law(&self, section: &TimeDomainSection) -> Result<ChamberLaw> {
        match section.chamber_law.as_deref() {
            None | Some("linearized") => Ok(ChamberLaw::Linearized),
            Some("isentropic") => Ok(ChamberLaw::Isentropic),
            Some(other) => Err(self.invalid(
                "time_domain.chamber_law",
                format!("unknown law `{other}`; expected `linearized` or `isentropic`"),
            )),
        }
    }

    /// The frequencies (rad/s) of `time_series_periods_s` or `time_series_omega_rad_s`, each one
    /// of the case's `omega_rad_s` (within 1e-9 relative) and listed once.
    fn time_series_frequencies(&self, section: &TimeDomainSection, omega_rad_s: &[f64]) -> Result<Vec<f64>> {
        let (field, requested): (&str, Vec<f64>) =
            match (&section.time_series_periods_s, &section.time_series_omega_rad_s) {
                (Some(_), Some(_)) => {
                    return Err(self.invalid(
                        "time_domain",
                        "give `time_series_periods_s` or `time_series_omega_rad_s`, not both".into(),
                    ))
                }
                (Some(t), None) => (
                    "time_domain.time_series_periods_s",
                    t.iter().map(|&t| waves::omega_from_period(t)).collect(),
                ),
                (None, Some(w)) => ("time_domain.time_series_omega_rad_s", w.clone()),
                (None, None) => ("", Vec::new()),
            };
        let mut series: Vec<f64> = Vec::new();
        for (k, w) in requested.into_iter().enumerate() {
            let field = format!("{field}[{k}]");
            let matched = omega_rad_s
                .iter()
                .copied()
                .find(|&c| ((c - w) / c).abs() < 1e-9)
                .ok_or_else(|| {
                    self.invalid(
                        &field,
                        format!(
                            "ω = {} rad/s is not one of the case's wave frequencies",
                            Number::significant(w, 7)
                        ),
                    )
                })?;
            if series.contains(&matched) {
                return Err(self.invalid(
                    &field,
                    format!("ω = {} rad/s is listed twice", Number::significant(matched, 7)),
                ));
            }
            series.push(matched);
        }
        Ok(series)
    }
}
