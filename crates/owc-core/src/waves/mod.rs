//! # Waves — the layer below the solvers
//!
//! What drives the device, in one place: linear dispersion ([`dispersion`], re-exported here),
//! spectra ([`spectrum`]), the sea states of a case ([`sea_states`]), a spectrum cut into seeded
//! components for the time domain ([`components`], [`spectral`]), regular waves ([`regular`])
//! and measured records ([`record`]: η(t) from a probe, moved to the device). [`WaveInput`] is one wave input of a run, whatever its kind: it gives the
//! components η(t) = Σ a_k cos(ω_k t + φ_k) at the device (x = 0) the time domain synthesizes its
//! excitation from, and the label of its result rows and files. The frequency domain reads a
//! regular wave's amplitude ([`regular::amplitude_m`]), the spectral solve a sea state's
//! weights ([`sea_states::spectral_weights`]).
//!
//! The layer imports nothing of owc but the error type: the solvers, the case and the results
//! sit above it.
//!
//! A new kind of wave input is its own file here, implementing [`WaveInput`] (and its `pub mod`
//! line below); see docs/ARCHITECTURE.md, "Layers". A measured record's case section as written
//! ([`record::RecordSection`]) sits beside the record: the case file's mirror names it, and the
//! layer still imports nothing of owc but the error type.

pub mod components;
pub mod dispersion;
pub mod record;
pub mod regular;
pub mod sea_states;
pub mod spectral;
pub mod spectrum;

pub use dispersion::*;

/// The heading of the sea states, the irregular runs and the records, degrees from +x: waves
/// towards +x ([`regular::DEFAULT_HEADING_DEG`]); `waves.heading_deg` turns the regular waves
/// only (docs/CASE_FORMAT.md). Their result tables write it in `heading_deg`.
pub const IRREGULAR_HEADING_DEG: f64 = regular::DEFAULT_HEADING_DEG;

use crate::error::Result;
use components::WaveComponents;

/// One wave input of a run, whatever its kind: a regular wave ([`regular::RegularWave`]), a
/// spectral realization ([`spectral::SpectralRealization`]), a measured record at the device
/// ([`record::RecordAtDevice`]). Each kind implements it in its own file, so a new kind adds no
/// arm here.
pub trait WaveInput {
    /// The components of the input at the device, η(t) = Σ a_k cos(ω_k t + φ_k).
    fn components(&self) -> Result<WaveComponents>;

    /// The label of its result rows and files: `omega_4.9867`, `sea_state_0_seed_1`, `record`.
    fn label(&self) -> String;
}
