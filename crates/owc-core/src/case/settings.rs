//! The checked settings of a case ([`CaseSettings`]: everything but its coefficients) and its
//! name: what every later stage reads — the work estimate ([`super::limits`]), the section source
//! ([`super::source::section`]), the [`CheckedCase`](super::CheckedCase) and the
//! [`Case`](super::Case). It takes nothing from those stages.

use std::path::{Path, PathBuf};

use super::file::CaseFile;
use super::wave_inputs::WaveInputSettings;
use crate::assembly::Model;
use crate::device::Device;
use crate::environment::Environment;
use crate::frequency::FrequencyDomainOptions;
use crate::hydro::hygiene::HygieneReport;
use crate::mooring::CatenaryMooring;
use crate::time_domain::{RadiationKind, TimeDomainOptions};
use crate::validation::Validation;
use crate::validity::ValidityLimits;
use crate::waves::sea_states::SpectralSettings;
use crate::waves::spectral::IrregularSettings;

/// The checked settings of a case: everything but its coefficients. A [`CheckedCase`](super::CheckedCase) holds them
/// beside the coefficient source, a [`Case`](super::Case) beside the coefficients; both read them as their own
/// fields (`case.omega_rad_s`) through `Deref`.
#[derive(Debug, Clone)]
pub struct CaseSettings {
    /// File the case came from.
    pub path: PathBuf,
    /// Every file the case reads, the case file first ([`super::inputs::case_input_files`]):
    /// what a command must not write over.
    pub input_files: Vec<PathBuf>,
    /// Case name (file stem if not given).
    pub name: String,
    /// Water and air.
    pub environment: Environment,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Direction the regular waves travel, degrees from +x: 0 or 180 (`waves.heading_deg`;
    /// [`crate::waves::regular::HEADINGS_DEG`]).
    pub wave_heading_deg: f64,
    /// Reference width B, m.
    pub reference_width_m: f64,
    /// Wave frequencies ω, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// The device.
    pub device: Device,
    /// Models to solve.
    pub models: Vec<Model>,
    /// Frequency-domain solver options.
    pub frequency_domain: FrequencyDomainOptions,
    /// Whether to solve the frequency domain.
    pub solve_frequency_domain: bool,
    /// Time-domain options, when the time domain is asked for.
    pub time_domain: Option<TimeDomainOptions>,
    /// Frequencies (rad/s, among `omega_rad_s`) whose time series are written.
    pub time_series_omega_rad_s: Vec<f64>,
    /// Irregular sea states, when the case names any.
    pub spectral: Option<SpectralSettings>,
    /// The radiation force of the time domain (`time_domain.radiation`).
    pub radiation: RadiationKind,
    /// How the radiation kernels are built (`time_domain.radiation_damping_top_rad_s`).
    pub radiation_settings: crate::radiation::RadiationSettings,
    /// The irregular runs of the time domain, when it is asked for and the case has sea states.
    pub irregular: Option<IrregularSettings>,
    /// The `[[body.catenary]]` lines and their linearization (already added to the body's
    /// mooring stiffness).
    pub catenary: Option<CatenaryMooring>,
    /// The `[validation]` points, read and checked.
    pub validation: Option<Validation>,
    /// What the hygiene stage changed in the coefficients read (band, irregular frequencies,
    /// repairs; empty for a section and when nothing changed).
    pub hygiene: HygieneReport,
    /// The range of a linear answer (`[validity]`).
    pub validity: ValidityLimits,
    /// The registered wave inputs' settings ([`super::wave_inputs`]: `[record]`), read as the
    /// case's own fields (`case.record`) through `Deref`.
    pub wave_inputs: WaveInputSettings,
}

/// The registered wave inputs' settings read as fields of the case (`case.record`), as the case
/// reads its settings.
impl std::ops::Deref for CaseSettings {
    type Target = WaveInputSettings;
    fn deref(&self) -> &WaveInputSettings {
        &self.wave_inputs
    }
}

/// The case's name: `case.name`, or the file stem.
pub(crate) fn case_name(file: &CaseFile, path: &Path) -> String {
    file.case.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    })
}
