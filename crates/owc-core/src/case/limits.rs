//! Work and memory of a case, estimated from the checked settings and the coefficient source
//! before anything is allocated, and the limits it must stay within (docs/RELIABILITY.md). A
//! case beyond a limit is refused with the field that drives the estimate, the estimate and the
//! limit; `[limits]` raises them.

use std::fmt;
use std::mem::size_of;

use super::checks::Checker;
use super::file::LimitsSection;
use super::settings::CaseSettings;
use super::source::CoefficientSource;
pub use crate::error::{Bytes, Count};
use crate::error::{Number, Result};
use crate::results::ResponseRow;
use crate::section::SectionModel;
use crate::time_domain::{Sample, TimeDomainOptions, TimeStep};

/// Default largest estimated peak memory, bytes.
pub const DEFAULT_MAXIMUM_MEMORY_BYTES: f64 = 4e9;
/// Default most panels on one mesh level of the section solver.
pub const DEFAULT_MAXIMUM_PANELS_PER_MESH: usize = 10_000;
/// Default most time steps over all time-domain runs (about 10 min on two cores at ≈ 1 M
/// Newton-converged steps per second per core).
pub const DEFAULT_MAXIMUM_TIME_STEPS: f64 = 1e9;

/// The limits a case must stay within.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest estimated peak memory, bytes.
    pub maximum_memory_bytes: f64,
    /// Most panels on one mesh level.
    pub maximum_panels_per_mesh: usize,
    /// Most time steps over all time-domain runs.
    pub maximum_time_steps: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            maximum_memory_bytes: DEFAULT_MAXIMUM_MEMORY_BYTES,
            maximum_panels_per_mesh: DEFAULT_MAXIMUM_PANELS_PER_MESH,
            maximum_time_steps: DEFAULT_MAXIMUM_TIME_STEPS,
        }
    }
}

/// What a case will cost, estimated before anything is allocated. Counts are `f64` so that an
/// absurd case (1e15 steps per period) is represented, compared and printed without overflow.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WorkEstimate {
    /// Panels of each mesh level of the section solver (empty when the coefficients are read).
    pub section_panels_per_level: Vec<usize>,
    /// Peak memory of the section solver, bytes.
    pub section_memory_bytes: f64,
    /// Frequency-domain points: models × wave frequencies.
    pub frequency_domain_points: usize,
    /// Time steps over all time-domain runs.
    pub time_steps: f64,
    /// Samples kept for the time series that are written.
    pub time_series_samples: f64,
}

impl WorkEstimate {
    /// Result rows of the frequency and time domains, bytes.
    pub fn result_bytes(&self) -> f64 {
        2.0 * self.frequency_domain_points as f64 * size_of::<ResponseRow>() as f64
    }

    /// Time-series samples in memory, bytes.
    pub fn time_series_bytes(&self) -> f64 {
        self.time_series_samples * size_of::<Sample>() as f64
    }

    /// Estimated peak memory, bytes: the section solver runs before the sweeps, so the peak is the
    /// larger of the two stages.
    pub fn peak_memory_bytes(&self) -> f64 {
        self.section_memory_bytes
            .max(self.result_bytes() + self.time_series_bytes())
    }
}

impl fmt::Display for WorkEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.section_panels_per_level.is_empty() {
            let levels: Vec<String> = self.section_panels_per_level.iter().map(|n| n.to_string()).collect();
            write!(
                f,
                "section mesh levels of {} panels ({} of solver memory); ",
                levels.join(", "),
                Bytes(self.section_memory_bytes)
            )?;
        }
        write!(f, "{} frequency-domain points", self.frequency_domain_points)?;
        if self.time_steps > 0.0 {
            write!(
                f,
                "; {} time steps, {} time-series samples",
                Count(self.time_steps),
                Count(self.time_series_samples)
            )?;
        }
        write!(f, "; peak memory ≈ {}", Bytes(self.peak_memory_bytes()))
    }
}

impl Checker<'_> {
    /// `[limits]`, each limit defaulting to the `DEFAULT_MAXIMUM_*` above.
    pub(crate) fn limits(&self, section: &LimitsSection) -> Result<Limits> {
        let defaults = Limits::default();
        let maximum_panels_per_mesh = match section.maximum_panels_per_mesh {
            None => defaults.maximum_panels_per_mesh,
            Some(n) => self.count("limits.maximum_panels_per_mesh", n, 1, usize::MAX, "(panels)")?,
        };
        Ok(Limits {
            maximum_memory_bytes: self.positive(
                "limits.maximum_memory_bytes",
                section.maximum_memory_bytes.unwrap_or(defaults.maximum_memory_bytes),
                "bytes",
            )?,
            maximum_panels_per_mesh,
            maximum_time_steps: self.positive(
                "limits.maximum_time_steps",
                section.maximum_time_steps.unwrap_or(defaults.maximum_time_steps),
                "(steps)",
            )?,
        })
    }
}

/// What a case of `settings` whose coefficients come from `source` will cost.
pub(crate) fn estimate(settings: &CaseSettings, source: &CoefficientSource) -> WorkEstimate {
    let mut work = match source {
        CoefficientSource::Section(model) => section_work(model, settings.omega_rad_s.len()),
        _ => WorkEstimate::default(),
    };
    work.frequency_domain_points = settings.models.len() * settings.omega_rad_s.len();
    if let Some(options) = &settings.time_domain {
        let steps_per_run = |omega: f64| time_steps(options, omega);
        // fold from +0 (an empty f64 sum is −0).
        let per_model = settings.omega_rad_s.iter().fold(0.0, |sum, &w| sum + steps_per_run(w));
        work.time_steps = per_model * settings.models.len() as f64;
        let recorded = settings
            .time_series_omega_rad_s
            .iter()
            .fold(0.0, |sum, &w| sum + steps_per_run(w) + 1.0);
        work.time_series_samples = recorded * settings.models.len() as f64;
    }
    if let (Some(irregular), Some(spectral)) = (&settings.irregular, &settings.spectral) {
        let (steps, recorded) = irregular.work(spectral);
        work.time_steps += steps * settings.models.len() as f64;
        work.time_series_samples += recorded * settings.models.len() as f64;
    }
    work
}

/// Refuses work beyond a limit, naming the field that drives the estimate; `runs` is the number of
/// time-domain runs (models × frequencies).
pub(crate) fn check_work(check: &Checker<'_>, work: &WorkEstimate, limits: &Limits, runs: usize) -> Result<()> {
    if let Some(&panels) = work.section_panels_per_level.iter().max() {
        if panels > limits.maximum_panels_per_mesh {
            return Err(check.invalid(
                "hydrodynamics.mesh",
                format!(
                    "the section's finest mesh level would have {panels} panels, more than the limit of {} (raise `limits.maximum_panels_per_mesh` on purpose, or coarsen the mesh: panels_per_wavelength, panels_per_feature, minimum_panels_per_edge, truncation_distance_m, or the highest wave frequency)",
                    limits.maximum_panels_per_mesh
                ),
            ));
        }
    }
    if work.time_steps > limits.maximum_time_steps {
        return Err(check.invalid(
            "time_domain",
            format!(
                "the time domain would take {} steps over its {runs} runs, more than the limit of {} (raise `limits.maximum_time_steps` on purpose, or reduce periods, steps_per_period or time_step_s; for irregular runs duration_s, the seeds or steps_per_peak_period)",
                Number(work.time_steps),
                Number(limits.maximum_time_steps)
            ),
        ));
    }
    let peak = work.peak_memory_bytes();
    if peak > limits.maximum_memory_bytes {
        let driver = if work.section_memory_bytes >= work.result_bytes() + work.time_series_bytes() {
            "hydrodynamics.mesh"
        } else if work.time_series_bytes() > work.result_bytes() {
            "time_domain.time_series_periods_s"
        } else {
            "waves"
        };
        return Err(check.invalid(
            driver,
            format!(
                "the run would need about {} of memory ({work}), more than the limit of {} (raise `limits.maximum_memory_bytes` on purpose)",
                Bytes(peak),
                Bytes(limits.maximum_memory_bytes)
            ),
        ));
    }
    Ok(())
}

/// Time steps of one run at ω (rad/s), as f64 (no overflow for absurd inputs).
fn time_steps(options: &TimeDomainOptions, omega_rad_s: f64) -> f64 {
    let period = crate::waves::period_from_omega(omega_rad_s);
    match options.time_step {
        TimeStep::StepsPerPeriod(n) => options.periods as f64 * n as f64,
        TimeStep::Fixed(dt) => (options.periods as f64 * period / dt).round(),
    }
}

/// The section solver's share of the estimate ([`SectionModel::work_estimate`]).
pub(crate) fn section_work(model: &SectionModel, frequencies: usize) -> WorkEstimate {
    let estimate = model.work_estimate(frequencies);
    WorkEstimate {
        section_panels_per_level: estimate.panels_per_level,
        section_memory_bytes: estimate.peak_memory_bytes as f64,
        ..WorkEstimate::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_print_with_prefixes() {
        assert_eq!(Bytes(512.0).to_string(), "512.000 B");
        assert_eq!(Bytes(1.5e9).to_string(), "1.500 GB");
        assert_eq!(Bytes(1.9e16).to_string(), "19000 TB");
        assert_eq!(Bytes(1e40).to_string(), "1e28 TB");
        assert_eq!(Count(16001.0).to_string(), "16001");
        assert_eq!(Count(4.000000002e9).to_string(), "4.000e9");
    }
}
