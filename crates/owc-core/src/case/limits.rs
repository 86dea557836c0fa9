//! Work and memory of a case, estimated from the checked settings before anything is allocated,
//! and the limits it must stay within (docs/RELIABILITY.md). A case beyond a limit is refused
//! with the field that drives the estimate, the estimate and the limit; `[limits]` raises them.

use std::fmt;
use std::mem::size_of;

pub use crate::error::{Bytes, Count};
use crate::results::ResponseRow;
use crate::time_domain::Sample;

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
