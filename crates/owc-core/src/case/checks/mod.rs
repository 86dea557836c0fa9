//! Stage 2 of a case, the checks: each function turns one part of the mirror
//! ([`super::file`]) into domain types, or names the file, the full field path and the rule
//! broken. One file per part of the case, in the order [`super::checked`] calls them:
//!
//! - [`environment`]: `[environment]` and `[waves]` (frequencies, wave height against breaking);
//! - [`device`]: `[body]` (with its `[[body.catenary]]` lines), `[chamber]` and `[pto]` (a
//!   turbine's curve file in [`turbine`]), and the device's static stability against the
//!   coefficients' hydrostatic stiffness;
//! - [`solve`]: `[solve]` (models, frequency-domain options) and `[time_domain]`;
//! - [`spectral`]: `[sea_state]`, `[power_matrix]`, `[scatter]` and the files they name;
//! - [`time_domain`]: `[time_domain]`'s `radiation` and the fields of irregular runs;
//! - [`record`]: `[record]`, a measured η(t) and where its probe stands (a registered wave
//!   input: [`WaveInputSection`], listed in [`super::wave_inputs`]);
//! - [`weight`]: the weight term of the coefficients' pitch stiffness and the weight–buoyancy
//!   balance against `[body]`;
//! - [`stroke`]: an isentropic time domain against the linear response (the water column must
//!   not fill the chamber), once the coefficients are known.
//!
//! Nothing here computes coefficients: the `[hydrodynamics]` fields are checked by the
//! coefficient source ([`super::source`]), and the checks that need the source take what they
//! need of it (its DOFs, its piston stiffness, its band); `[limits]` is checked beside the work
//! estimate ([`super::limits`]).

use std::path::Path;

use super::file::WholeNumber;
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::froude::Rule;
use crate::time_domain::{RadiationKind, TimeDomainOptions};

pub mod device;
pub mod environment;
pub mod record;
pub mod solve;
pub mod spectral;
pub mod stroke;
pub mod time_domain;
pub mod turbine;
pub mod weight;

pub use device::{
    CATENARY_SYMMETRY_TOLERANCE, CATENARY_WEIGHT_RANGE_N_PER_M, MAXIMUM_CATENARY_LENGTH_RATIO,
    MAXIMUM_CONDUCTANCE_RATIO, MOORING_SYMMETRY_TOLERANCE, STATIC_STABILITY_TOLERANCE,
};
pub use environment::{
    AIR_DENSITY_RANGE_KG_M3, ATMOSPHERIC_PRESSURE_RANGE_PA, DEPTH_LIMITED_HEIGHT_RATIO, GRAVITY_RANGE_M_S2,
    MICHE_STEEPNESS, MINIMUM_WAVE_HEIGHT_M, REFERENCE_WIDTH_RANGE_M, WATER_DENSITY_RANGE_KG_M3, WATER_DEPTH_RANGE_M,
};
pub use solve::{
    DESCRIBING_FUNCTION_TOLERANCE_RANGE, MAXIMUM_DESCRIBING_FUNCTION_ITERATIONS, MAXIMUM_NEWTON_ITERATIONS,
    MINIMUM_STEPS_PER_PERIOD, NEWTON_TOLERANCE_RANGE,
};
pub use weight::{MASS_BALANCE_TOLERANCE, WEIGHT_TERM_TOLERANCE};

/// What the check of a registered wave input ([`WaveInputSection`]) is given besides its
/// section: the parts of the case checked before it.
pub(crate) struct WaveInputContext<'a> {
    /// The time-domain options, when the case asks for the time domain.
    pub(crate) time_domain: Option<&'a TimeDomainOptions>,
    /// The radiation force of the time domain (`time_domain.radiation`).
    pub(crate) radiation: RadiationKind,
    /// The coefficients' band, rad/s.
    pub(crate) band_rad_s: (f64, f64),
    /// Water and air.
    pub(crate) environment: &'a Environment,
}

/// A wave input that is a case section of its own (`[record]`), registered once in
/// [`super::wave_inputs`]: everything the case layer needs of it, in its own file — the mirror
/// of its section (`Section`, deserialized as the case file's field of the registered name), its
/// check into its settings, the files it names and how `owc scale` treats its keys.
pub(crate) trait WaveInputSection {
    /// Its section as written (serde mirror, `deny_unknown_fields`).
    type Section;
    /// Its checked settings (`case.record`).
    type Settings;
    /// Its sections of the case file, dotted from the top (`owc scale` writes them in this
    /// order, after the built-in ones).
    const SECTIONS: &'static [&'static str];
    /// How `owc scale` treats each of its keys (dotted from the top, in the order written).
    const SCALING: &'static [(&'static str, Rule)];
    /// The files its section names, as written (relative to the case file).
    fn input_files(section: &Self::Section) -> Vec<&str>;
    /// Its check, run after every built-in section's (so the first error of a case is the same
    /// whatever is registered): the settings, or an error naming the file, field and rule.
    fn check(check: &Checker<'_>, section: &Self::Section, context: &WaveInputContext<'_>) -> Result<Self::Settings>;
}

/// Validation helpers that name the case file.
pub(crate) struct Checker<'a> {
    pub(crate) path: &'a Path,
}

impl Checker<'_> {
    pub(crate) fn invalid(&self, field: &str, rule: String) -> Error {
        Error::invalid(self.path, field, rule)
    }

    pub(crate) fn finite(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(
                field,
                format!("must be a finite number of {unit}, got {}", Number(value)),
            ))
        }
    }

    pub(crate) fn positive(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite and > 0 {unit}, got {}", Number(value))))
        }
    }

    pub(crate) fn non_negative(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite and ≥ 0 {unit}, got {}", Number(value))))
        }
    }

    /// A value in the closed range [lo, hi].
    pub(crate) fn within(&self, field: &str, value: f64, (lo, hi): (f64, f64), why: &str) -> Result<f64> {
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(value)
        } else {
            Err(self.invalid(
                field,
                format!(
                    "must lie in [{}, {}] {why}, got {}",
                    Number(lo),
                    Number(hi),
                    Number(value)
                ),
            ))
        }
    }

    /// A value > 0 (refused as [`positive`](Self::positive) says otherwise) within [lo, hi].
    pub(crate) fn positive_within(
        &self,
        field: &str,
        unit: &str,
        value: f64,
        range: (f64, f64),
        why: &str,
    ) -> Result<f64> {
        self.positive(field, value, unit)?;
        self.within(field, value, range, why)
    }

    /// An integer count in [lo, hi].
    pub(crate) fn count(&self, field: &str, value: WholeNumber, lo: usize, hi: usize, why: &str) -> Result<usize> {
        let value = value.0;
        match usize::try_from(value) {
            Ok(n) if (lo..=hi).contains(&n) => Ok(n),
            _ if hi == usize::MAX => Err(self.invalid(field, format!("must be ≥ {lo} {why}, got {value}"))),
            _ => Err(self.invalid(field, format!("must lie in [{lo}, {hi}] {why}, got {value}"))),
        }
    }

    /// A list of exactly `N` finite numbers (a point, a vector).
    pub(crate) fn array<const N: usize>(&self, field: &str, values: &[f64], meaning: &str) -> Result<[f64; N]> {
        if values.len() != N {
            return Err(self.invalid(
                field,
                format!("must be exactly {N} numbers {meaning}, got {}", values.len()),
            ));
        }
        let mut out = [0.0; N];
        for (k, (slot, &v)) in out.iter_mut().zip(values).enumerate() {
            *slot = self.finite(&format!("{field}[{k}]"), v, "(see the field's unit)")?;
        }
        Ok(out)
    }

    /// A non-empty list of finite, positive, strictly increasing values (`noun` names them in
    /// messages: `values`, `bins`).
    pub(crate) fn increasing(&self, field: &str, values: &[f64], unit: &str, noun: &str) -> Result<()> {
        if values.is_empty() {
            return Err(self.invalid(field, "the list is empty".into()));
        }
        for (k, &v) in values.iter().enumerate() {
            self.positive(&format!("{field}[{k}]"), v, unit)?;
            if k > 0 && v <= values[k - 1] {
                return Err(self.invalid(
                    &format!("{field}[{k}]"),
                    format!(
                        "{noun} must be strictly increasing (no duplicates): {} {unit} follows {} {unit}",
                        Number(v),
                        Number(values[k - 1])
                    ),
                ));
            }
        }
        Ok(())
    }
}
