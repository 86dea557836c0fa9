//! Case files (docs/CASE_FORMAT.md). The modules are the stages a case goes through, in order:
//!
//! 1. [`file`]: the case file read and parsed into the serde mirror of the TOML, as written;
//! 2. [`checks`]: every field checked and turned into domain types, naming the file, the full
//!    field path and the rule broken (one file per part of the case);
//! 3. [`source`]: where the coefficients come from — owc's table, WAMIT or Nemoh files
//!    ([`source::bem`]), a database handed in, or a 2D section ([`source::section`]) — read and
//!    checked, or for a section checked for its geometry and mesh without solving anything;
//! 4. [`limits`]: the work and memory of the case, estimated before anything is allocated;
//! 5. [`checked`]: the [`CheckedCase`], the stages 2–4 run in order on one file, with its
//!    [`CaseSettings`] ([`settings`]: what every stage after the checks reads; `owc check` stops
//!    here);
//! 6. [`Case`], built by [`CheckedCase::build`]: the source turned into a [`HydroDatabase`] (the
//!    section solved, if any) beside the same settings, ready for the sweeps (`owc run`).
//!
//!    With radiation memory, [`radiation`] builds the radiation model of each model from that
//!    database and checks the runs' time steps against it (`owc check` runs it too).
//!
//! [`wave_inputs`] registers the wave inputs that are case sections of their own (`[record]`):
//! each one's mirror, check, settings, files and scaling rules come from its own file, and the
//! stages above go over the registry instead of naming each input.
//!
//! [`inputs`] lists the files a case reads (kept in [`CaseSettings::input_files`]) and tells
//! whether two paths name the same file, so that no command writes over its inputs.
//!
//! [`section_case`] is `owc hydro`'s shorter path through the same stages: a section's
//! environment, frequencies and geometry checked, its work estimated, and the solver run.
//! [`hydrodynamics_case`] is the same for a table or BEM files (`owc convert`, `owc check
//! --hydrodynamics-only`): the environment and the source, without device, models or waves.

pub mod checked;
pub mod checks;
pub mod file;
pub mod hydrodynamics_case;
pub mod inputs;
pub mod limits;
pub mod radiation;
pub mod section_case;
pub mod settings;
pub mod source;
pub mod wave_inputs;

use std::path::Path;

pub use checked::{CheckedCase, ReusableInputs};
pub use checks::MINIMUM_STEPS_PER_PERIOD;
pub use file::*;
pub use hydrodynamics_case::HydrodynamicsCase;
pub use limits::{Limits, WorkEstimate};
pub use radiation::radiation_power_error;
pub use section_case::SectionCase;
pub use settings::CaseSettings;
pub use source::CoefficientSource;

use crate::error::Result;
use crate::hydro::HydroDatabase;

/// A validated case, ready to solve: its checked settings (read as its own fields,
/// `case.omega_rad_s`, through `Deref`; see [`checked`]) and its coefficients.
#[derive(Debug, Clone)]
pub struct Case {
    /// The checked settings.
    pub settings: CaseSettings,
    /// Hydrodynamic coefficients.
    pub hydrodynamics: HydroDatabase,
    /// True when the built-in section solver computed them (false: read from a table).
    pub hydrodynamics_computed: bool,
    /// The radiation model of each of `models` (built once; empty for `radiation = "constant"`).
    pub radiation_models: Vec<crate::radiation::RadiationModel>,
}

impl Case {
    /// Reads, parses and validates a case file (and the table it references), and solves its
    /// section if it has one.
    pub fn from_file(path: &Path) -> Result<Case> {
        CheckedCase::from_file(path)?.build()
    }

    /// Parses and validates case text; `path` names the file and anchors relative table paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Case> {
        CheckedCase::from_toml_str(text, path)?.build()
    }

    /// Validates a parsed document.
    pub fn from_case_file(file: CaseFile, path: &Path) -> Result<Case> {
        CheckedCase::from_case_file(file, path, None)?.build()
    }

    /// The coefficients the case's regular waves see: [`Case::hydrodynamics`] with the
    /// excitation of `waves.heading_deg` ([`HydroDatabase::towards_heading`]; borrowed, unchanged,
    /// for the default heading 0). The frequency domain and the regular time domain solve with
    /// them; the sea states, irregular runs and records with [`Case::hydrodynamics`] (waves
    /// towards +x).
    pub fn regular_wave_hydrodynamics(&self) -> Result<std::borrow::Cow<'_, HydroDatabase>> {
        self.hydrodynamics
            .towards_heading(self.settings.wave_heading_deg)
            .ok_or_else(|| {
                crate::error::Error::invalid(
                    &self.settings.path,
                    "waves.heading_deg",
                    "waves travelling towards −x (heading 180) need the coefficients' `excitation_towards_negative_x`, which they lack",
                )
            })
    }

    /// Validates a parsed document whose coefficients come from `database` (see
    /// [`CheckedCase::from_case_file`]).
    pub fn from_case_file_with_database(file: CaseFile, path: &Path, database: Option<HydroDatabase>) -> Result<Case> {
        CheckedCase::from_case_file(file, path, database)?.build()
    }
}
