//! The checked case: every field of the mirror through its check ([`super::checks`]), the
//! coefficient source chosen and read ([`super::source`]) and the work estimated
//! ([`super::limits`]), with nothing solved yet. [`CheckedCase::build`] then turns the source into
//! the coefficients and gives the [`Case`].

use std::path::Path;

use super::checks::{Checker, WaveInputContext};
use super::file::{parse_case_file, read_case_text, CaseFile};
use super::inputs::case_input_files;
use super::limits::{self, Limits, WorkEstimate};
use super::settings::{case_name, CaseSettings};
use super::source::CoefficientSource;
use super::wave_inputs;
use super::Case;
use crate::error::Result;
use crate::hydro::hygiene::HygieneReport;
use crate::hydro::HydroDatabase;
use crate::mooring::CatenaryMooring;
use crate::validation::Validation;

/// A case whose every field is checked and whose cost is estimated, with nothing solved yet.
#[derive(Debug, Clone)]
pub struct CheckedCase {
    /// The checked settings (also read as `checked.omega_rad_s` etc.).
    pub settings: CaseSettings,
    /// Where the coefficients come from.
    pub source: CoefficientSource,
    /// Relative tolerance of the A and B symmetry check.
    pub symmetry_tolerance: f64,
    /// The limits in force.
    pub limits: Limits,
    /// What the case will cost.
    pub work: WorkEstimate,
}

/// `Deref` and `DerefMut` to the [`CaseSettings`] of a type that holds them in `settings`, so
/// that `case.omega_rad_s` reads the same on a [`CheckedCase`] and on a [`Case`].
macro_rules! settings_deref {
    ($holder:ty) => {
        impl std::ops::Deref for $holder {
            type Target = CaseSettings;
            fn deref(&self) -> &CaseSettings {
                &self.settings
            }
        }

        impl std::ops::DerefMut for $holder {
            fn deref_mut(&mut self) -> &mut CaseSettings {
                &mut self.settings
            }
        }
    };
}

settings_deref!(CheckedCase);
settings_deref!(Case);

impl CheckedCase {
    /// Reads, parses and checks a case file (and the table it references), solving nothing.
    pub fn from_file(path: &Path) -> Result<CheckedCase> {
        CheckedCase::from_toml_str(&read_case_text(path)?, path)
    }

    /// Parses and checks case text; `path` names the file and anchors relative table paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<CheckedCase> {
        CheckedCase::from_case_file(parse_case_file(text, path)?, path, None)
    }

    /// Checks a parsed document. With `database`, the coefficients come from it (built in
    /// memory, e.g. from arrays or a Capytaine dataset) instead of the `[hydrodynamics]`
    /// sources, which must then be absent; it is checked like a table file.
    ///
    /// The order of the checks is the order of the stages: the environment and limits, the
    /// coefficient source (read now unless a section), the waves against its band, the device
    /// and models against its DOFs (with the weight term of its pitch stiffness, the weight–buoyancy
    /// balance and the device's static stability), the solve options, the sea states, `[validation]`, and last
    /// the work estimate against the limits.
    pub fn from_case_file(file: CaseFile, path: &Path, database: Option<HydroDatabase>) -> Result<CheckedCase> {
        CheckedCase::check(file, path, Coefficients::Choose(database.map(Box::new)))
    }

    /// What the checks of a parsed document read from files or solve at length, for a document
    /// edited many times (`crate::tuning`): its coefficient source (the `[hydrodynamics]` files
    /// read, through the hygiene stage and checked; a section checked, not solved) with the
    /// hygiene's report, and its `[[body.catenary]]` lines solved and linearized.
    pub fn reusable_inputs(file: &CaseFile, path: &Path) -> Result<ReusableInputs> {
        let check = Checker { path };
        let environment = check.environment(&file.environment)?;
        let symmetry_tolerance = check.symmetry_tolerance(&file.hydrodynamics)?;
        let (source, hygiene) = CoefficientSource::choose(&check, file, &environment, symmetry_tolerance, None)?;
        let lines = check.catenary(check.body_section(file)?, &environment)?;
        Ok(ReusableInputs {
            source,
            hygiene,
            lines: Some(lines),
        })
    }

    /// Checks a parsed document with `reused` inputs, computed by
    /// [`reusable_inputs`](Self::reusable_inputs) from a document with the same `[environment]`
    /// and `[hydrodynamics]` (and the same `[[body.catenary]]` where `reused.lines` is given):
    /// every other check runs as in [`from_case_file`](Self::from_case_file).
    pub fn from_case_file_with_inputs(file: CaseFile, path: &Path, reused: &ReusableInputs) -> Result<CheckedCase> {
        CheckedCase::check(file, path, Coefficients::Reused(reused))
    }

    fn check(file: CaseFile, path: &Path, coefficients: Coefficients<'_>) -> Result<CheckedCase> {
        let check = Checker { path };
        let environment = check.environment(&file.environment)?;
        let limits = check.limits(&file.limits)?;
        let symmetry_tolerance = check.symmetry_tolerance(&file.hydrodynamics)?;
        let (source, hygiene, solved_lines) = match coefficients {
            Coefficients::Choose(database) => {
                let (source, hygiene) =
                    CoefficientSource::choose(&check, &file, &environment, symmetry_tolerance, database.map(|d| *d))?;
                (source, hygiene, None)
            }
            Coefficients::Reused(reused) => (reused.source.clone(), reused.hygiene.clone(), reused.lines.as_ref()),
        };
        source.check_metadata(&check, &environment)?;

        let waves = check.waves(check.waves_section(&file)?, &environment, source.table_frequencies())?;
        let mut source = source.for_frequencies(&check, &file, &environment, &waves.omega_rad_s)?;
        if let Some(database) = source.database() {
            check.heading_in_coefficients(waves.heading_deg, database, &source.describe())?;
        }
        let models = check.models(&file.solve, &source.dofs(), &source.describe())?;
        let (device, catenary) = check.device(
            &file,
            &environment,
            source.section(),
            source.piston_stiffness(),
            &waves.omega_rad_s,
            solved_lines,
        )?;
        check.weight_and_buoyancy(&mut source, &file, &device, catenary.as_ref(), &environment)?;
        check.static_stability(&device, catenary.as_ref(), &source, &models)?;
        let solve = check.solve_options(&file.solve, &file.time_domain, &waves.omega_rad_s)?;
        let band = spectral_band(&source, &waves.omega_rad_s);
        let spectral = check.spectral(&file, &environment, band, &limits)?;
        let (radiation, irregular) =
            check.memory_and_irregular(&file, solve.time_domain.is_some(), spectral.as_ref(), band)?;
        let radiation_settings = check.radiation_settings(&file, radiation, band)?;
        let validation = validation(&file, path)?;
        let validity = check.validity(file.validity.as_ref(), &device)?;
        let wave_inputs = wave_inputs::check(
            &check,
            &file,
            &WaveInputContext {
                time_domain: solve.time_domain.as_ref(),
                radiation,
                band_rad_s: band,
                environment: &environment,
            },
        )?;
        let settings = CaseSettings {
            path: path.to_path_buf(),
            input_files: case_input_files(&file, path),
            name: case_name(&file, path),
            environment,
            wave_height_m: waves.height_m,
            wave_heading_deg: waves.heading_deg,
            reference_width_m: waves.reference_width_m,
            omega_rad_s: waves.omega_rad_s,
            device,
            models,
            frequency_domain: solve.frequency_domain,
            solve_frequency_domain: solve.solve_frequency_domain,
            time_domain: solve.time_domain,
            time_series_omega_rad_s: solve.time_series_omega_rad_s,
            spectral,
            radiation,
            radiation_settings,
            irregular,
            catenary,
            validation,
            hygiene,
            validity,
            wave_inputs,
        };
        if let Some(database) = source.database() {
            check.isentropic_stroke(&settings, database)?;
        }
        let work = limits::estimate(&settings, &source);
        limits::check_work(&check, &work, &limits, &file)?;
        Ok(CheckedCase {
            settings,
            source,
            symmetry_tolerance,
            limits,
            work,
        })
    }

    /// What the case will cost (see [`WorkEstimate`]).
    pub fn estimate(&self) -> WorkEstimate {
        limits::estimate(&self.settings, &self.source)
    }

    /// Computes the coefficients (solving the section, if any) and checks them, then builds the
    /// radiation model of each model when the time domain asks for memory.
    pub fn build(self) -> Result<Case> {
        let (hydrodynamics, hydrodynamics_computed) =
            self.source
                .into_database(&self.settings.omega_rad_s, &self.settings.path, self.symmetry_tolerance)?;
        let settings = &self.settings;
        let check = Checker { path: &settings.path };
        if hydrodynamics_computed {
            check.heading_in_coefficients(settings.wave_heading_deg, &hydrodynamics, "the section's coefficients")?;
            check.isentropic_stroke(settings, &hydrodynamics)?;
        }
        let radiation_models = check.radiation_models(
            settings,
            &hydrodynamics,
            (self.work.time_steps, self.limits.maximum_time_steps),
        )?;
        Ok(Case {
            settings: self.settings,
            hydrodynamics,
            hydrodynamics_computed,
            radiation_models,
        })
    }
}

/// Where [`CheckedCase::check`] takes the coefficient source (and the lines) from.
enum Coefficients<'a> {
    /// `[hydrodynamics]` (or the database handed in), read now; the lines solved now.
    Choose(Option<Box<HydroDatabase>>),
    /// Computed before, by [`CheckedCase::reusable_inputs`].
    Reused(&'a ReusableInputs),
}

/// The inputs [`CheckedCase::from_case_file_with_inputs`] reuses.
#[derive(Debug, Clone)]
pub struct ReusableInputs {
    /// The coefficient source, read and checked.
    pub source: CoefficientSource,
    /// What the hygiene stage changed in it.
    pub hygiene: HygieneReport,
    /// The `[[body.catenary]]` lines solved and linearized (`Some(None)`: no lines); `None`
    /// solves them again at every check (when they are edited between uses).
    pub lines: Option<Option<CatenaryMooring>>,
}

/// The band (rad/s) the sea states must fall in: the table's, or a section's frequencies.
fn spectral_band(source: &CoefficientSource, omega_rad_s: &[f64]) -> (f64, f64) {
    match source.table_frequencies() {
        Some(table) => (table[0], table[table.len() - 1]),
        None => (
            omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
            omega_rad_s.iter().copied().fold(0.0, f64::max),
        ),
    }
}

/// The `[validation]` points, read and checked (`None` without the section).
fn validation(file: &CaseFile, path: &Path) -> Result<Option<Validation>> {
    file.validation
        .as_ref()
        .map(|section| {
            let spec = crate::validation::ValidationSpec {
                file: &section.file,
                source: &section.source,
                label: section.label.as_deref(),
            };
            crate::validation::read(&spec, path)
        })
        .transpose()
}
