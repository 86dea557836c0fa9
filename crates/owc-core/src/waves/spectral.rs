//! Spectral wave input of the time domain: what a case asks of its irregular runs (seeds,
//! duration, time step, components), the order of its sea states and the band their components
//! span.

use super::components::{DiscretizationSettings, DEFAULT_ENERGY_FRACTION};
use super::sea_states::{SeaState, SpectralSettings};
use crate::error::Error;

/// Default time steps per peak period of an irregular run.
pub const DEFAULT_STEPS_PER_PEAK_PERIOD: usize = 100;
/// Fewest wave components of the default discretization.
pub const MINIMUM_DEFAULT_COMPONENTS: usize = 200;

/// The time step of the irregular runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IrregularTimeStep {
    /// Δt given, s (`time_domain.time_step_s`).
    Fixed(f64),
    /// Δt = Tp / n (`time_domain.steps_per_peak_period`).
    StepsPerPeakPeriod(usize),
}

/// The `[time_domain]` settings of a case's irregular runs (docs/TIME_DOMAIN.md).
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularSettings {
    /// One realization per seed of the random phases.
    pub seeds: Vec<u64>,
    /// Simulated duration from t = 0, s.
    pub duration_s: f64,
    /// Start discarded before the statistics, s (< duration).
    pub transient_s: f64,
    /// Excitation ramp ½(1 − cos πt/T_r), s (≤ the transient).
    pub ramp_s: f64,
    /// The time step.
    pub time_step: IrregularTimeStep,
    /// Wave components per realization.
    pub component_count: usize,
    /// Whether each component's frequency is drawn within its bin (no repeat period).
    pub randomize_frequencies: bool,
    /// Sea states (indices into [`sea_states`]) whose runs are written step by step.
    pub time_series_sea_states: Vec<usize>,
}

impl IrregularSettings {
    /// Δt of a sea state of peak period Tp (s), s.
    pub fn time_step_s(&self, peak_period_s: f64) -> f64 {
        match self.time_step {
            IrregularTimeStep::Fixed(dt) => dt,
            IrregularTimeStep::StepsPerPeakPeriod(n) => peak_period_s / n as f64,
        }
    }

    /// Time steps of one run in a sea state of peak period Tp (s), as f64 (no overflow for absurd
    /// inputs).
    pub fn steps(&self, peak_period_s: f64) -> f64 {
        (self.duration_s / self.time_step_s(peak_period_s)).round()
    }

    /// Time steps of every irregular run of one model, and the samples kept for the time series
    /// written (steps + 1 per recorded run).
    pub fn work(&self, spectral: &SpectralSettings) -> (f64, f64) {
        let seeds = self.seeds.len() as f64;
        let mut steps = 0.0;
        let mut recorded = 0.0;
        for (k, state) in sea_states(spectral).iter().enumerate() {
            let per_run = self.steps(state.spectrum.peak_period_s());
            steps += per_run * seeds;
            if self.time_series_sea_states.contains(&k) {
                recorded += (per_run + 1.0) * seeds;
            }
        }
        (steps, recorded)
    }

    /// The discretization of the realization of `seed`.
    pub fn discretization(&self, seed: u64) -> DiscretizationSettings {
        DiscretizationSettings {
            seed,
            component_count: self.component_count,
            randomize_frequencies: self.randomize_frequencies,
            energy_fraction: DEFAULT_ENERGY_FRACTION,
        }
    }

    /// The record the statistics are taken over, s.
    pub fn record_s(&self) -> f64 {
        self.duration_s - self.transient_s
    }
}

/// The label of the realization of sea state `sea_state_index` with `seed` (time-series file
/// names): `sea_state_<index>_seed_<seed>`.
pub fn label(sea_state_index: usize, seed: u64) -> String {
    format!("sea_state_{sea_state_index}_seed_{seed}")
}

/// One realization of a sea state: its spectrum cut into components over a band, with the seed
/// of the phases (a [`super::WaveInput`]).
#[derive(Debug, Clone, Copy)]
pub struct SpectralRealization<'a> {
    /// Index of the sea state ([`sea_states`]).
    pub sea_state_index: usize,
    /// The sea state.
    pub sea_state: &'a SeaState,
    /// How it is cut into components (with the seed).
    pub discretization: DiscretizationSettings,
    /// The band the components may span (the coefficients'), rad/s.
    pub band_rad_s: (f64, f64),
}

impl super::WaveInput for SpectralRealization<'_> {
    fn components(&self) -> crate::error::Result<super::components::WaveComponents> {
        super::components::discretize(&self.sea_state.spectrum, self.band_rad_s, &self.discretization)
    }

    fn label(&self) -> String {
        label(self.sea_state_index, self.discretization.seed)
    }
}

/// The sea states of a case in the order of `irregular_time_domain.csv`: the `[sea_state]`,
/// then the `[power_matrix]` bins, Hm0-major.
pub fn sea_states(settings: &SpectralSettings) -> Vec<&SeaState> {
    settings
        .sea_states
        .iter()
        .chain(settings.power_matrix.iter().flat_map(|m| m.bins.iter()))
        .collect()
}

/// An error of the irregular engine (`time_domain::irregular`, which names `<memory>` and its
/// option, e.g. `component_count`) as the case file's `time_domain` field.
pub(crate) fn in_case_file(path: &std::path::Path, error: Error) -> Error {
    match error {
        Error::Invalid { field, rule, file } if file.as_os_str() == "<memory>" => {
            Error::invalid(path, format!("time_domain.{field}"), rule)
        }
        other => other,
    }
}

/// The band the components span, rad/s: the spectral quadrature's ends (the coefficients' band).
pub fn band_rad_s(spectral: &SpectralSettings) -> (f64, f64) {
    let first = spectral.quadrature.first().map_or(0.0, |q| q.0);
    let last = spectral.quadrature.last().map_or(0.0, |q| q.0);
    (first, last)
}
