//! Case files (docs/CASE_FORMAT.md), in the order the data flows:
//!
//! 1. [`file`]: the serde mirror of the TOML, as written;
//! 2. [`checks`](crate::case::checks): every field checked and turned into domain types, naming the file, the full
//!    field path and the rule broken;
//! 3. [`CoefficientSource`](crate::case::CoefficientSource): where the coefficients come from (a table read now, a database
//!    handed in, or a section to be solved), known well enough to check the rest of the case
//!    against it without solving anything;
//! 4. [`limits`](crate::case::limits): the work and memory of the case, estimated before anything is allocated;
//! 5. [`CheckedCase`] → [`CheckedCase::build`] → [`Case`]: the section solved (if any) and the
//!    validated case, ready for the sweeps.
//!
//! `owc check` stops after step 4; `owc run` goes on.

pub mod checks;
pub mod file;
pub mod formats;
pub mod limits;
pub mod spectral;
pub mod time_domain;

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

pub use checks::MINIMUM_STEPS_PER_PERIOD;
pub use file::*;
pub use limits::{Limits, WorkEstimate};

use crate::assembly::Model;
use crate::device::Device;
use crate::dof::Dof;
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::frequency::FrequencyDomainOptions;
use crate::hydro::{table, HydroDatabase};
use crate::irregular_time_domain::IrregularSettings;
use crate::mooring::CatenaryMooring;
use crate::sea_state::SpectralSettings;
use crate::section::SectionModel;
use crate::time_domain::{RadiationKind, TimeDomainOptions, TimeStep};
use crate::validation::Validation;
use checks::Checker;
use limits::Bytes;

/// Where a case's coefficients come from.
#[derive(Debug, Clone)]
pub enum CoefficientSource {
    /// A table file, read and checked.
    Table {
        /// The table file.
        path: PathBuf,
        /// Its contents.
        database: HydroDatabase,
    },
    /// A database handed in by code (arrays, a Capytaine dataset), checked like a table.
    Database(HydroDatabase),
    /// WAMIT or Nemoh output, read, mapped to owc's DOFs and reference point, and checked.
    Bem {
        /// The format.
        format: formats::BemFormat,
        /// The main file (`.1`, `RadiationCoefficients.tec`).
        path: PathBuf,
        /// Its contents in owc's DOFs.
        database: HydroDatabase,
    },
    /// A 2D section, solved by the built-in solver in [`CheckedCase::build`].
    Section(SectionModel),
}

impl CoefficientSource {
    /// The DOFs the coefficients will hold.
    pub fn dofs(&self) -> Vec<Dof> {
        match self {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => database.dofs.clone(),
            CoefficientSource::Section(model) => model.dofs(),
        }
    }

    /// The hydrostatic stiffness over [`dofs`](Self::dofs), SI.
    pub fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        match self {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => database.hydrostatic_stiffness.clone(),
            CoefficientSource::Section(model) => model.hydrostatic_stiffness(),
        }
    }

    /// The tabulated frequencies (rad/s), or `None` for a section (solved at the case's).
    pub fn table_frequencies(&self) -> Option<&[f64]> {
        match self {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => Some(&database.omega_rad_s),
            CoefficientSource::Section(_) => None,
        }
    }

    /// How messages name the source.
    pub fn describe(&self) -> String {
        match self {
            CoefficientSource::Table { path, .. } => format!("the table {}", path.display()),
            CoefficientSource::Bem { format, path, .. } => format!("the {} file {}", format.name(), path.display()),
            CoefficientSource::Database(_) => "the database given".into(),
            CoefficientSource::Section(_) => "the section".into(),
        }
    }
}

/// A case whose every field is checked and whose cost is estimated, with nothing solved yet.
#[derive(Debug, Clone)]
pub struct CheckedCase {
    /// File the case came from.
    pub path: PathBuf,
    /// Case name (file stem if not given).
    pub name: String,
    /// Water and air.
    pub environment: Environment,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Reference width B, m.
    pub reference_width_m: f64,
    /// Wave frequencies ω, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Where the coefficients come from.
    pub source: CoefficientSource,
    /// Relative tolerance of the A and B symmetry check.
    pub symmetry_tolerance: f64,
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
    /// The irregular runs of the time domain, when it is asked for and the case has sea states.
    pub irregular: Option<IrregularSettings>,
    /// The `[[body.catenary]]` lines and their linearization (already added to the body's
    /// mooring stiffness).
    pub catenary: Option<CatenaryMooring>,
    /// The `[validation]` points, read and checked.
    pub validation: Option<Validation>,
    /// The limits in force.
    pub limits: Limits,
    /// What the case will cost.
    pub work: WorkEstimate,
}

/// A validated case, ready to solve.
#[derive(Debug, Clone)]
pub struct Case {
    /// File the case came from.
    pub path: PathBuf,
    /// Case name (file stem if not given).
    pub name: String,
    /// Water and air.
    pub environment: Environment,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Reference width B, m.
    pub reference_width_m: f64,
    /// Wave frequencies ω, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Hydrodynamic coefficients.
    pub hydrodynamics: HydroDatabase,
    /// True when the built-in section solver computed them (false: read from a table).
    pub hydrodynamics_computed: bool,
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
    /// The irregular runs of the time domain, when it is asked for and the case has sea states.
    pub irregular: Option<IrregularSettings>,
    /// The radiation model of each of `models` (built once; empty for `radiation = "constant"`).
    pub radiation_models: Vec<crate::radiation::RadiationModel>,
    /// The `[[body.catenary]]` lines and their linearization (already in the body's mooring
    /// stiffness).
    pub catenary: Option<CatenaryMooring>,
    /// The `[validation]` points, read and checked.
    pub validation: Option<Validation>,
}

/// Reads a case file as text (a UTF-8 byte-order mark is dropped).
fn read_case_text(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// Parses case text into the mirror.
pub fn parse_case_file(text: &str, path: &Path) -> Result<CaseFile> {
    toml::from_str(text.strip_prefix('\u{feff}').unwrap_or(text)).map_err(|e| Error::Parse {
        file: path.to_path_buf(),
        message: crate::error::compact_numbers(&e.to_string()),
    })
}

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
    pub fn from_case_file(file: CaseFile, path: &Path, database: Option<HydroDatabase>) -> Result<CheckedCase> {
        let check = Checker { path };
        let environment = check.environment(&file.environment)?;
        let limits = check.limits(&file.limits)?;
        let symmetry_tolerance = check.symmetry_tolerance(&file.hydrodynamics)?;
        let source = coefficient_source(&check, &file, &environment, symmetry_tolerance, database)?;
        check_metadata(&check, &environment, &source)?;

        let omega_rad_s = check.frequencies(&file.waves, source.table_frequencies())?;
        let wave_height_m = check.wave_height(&file.waves, &omega_rad_s, &environment)?;
        let reference_width_m = check.positive("waves.reference_width_m", file.waves.reference_width_m, "m")?;
        // A section source was built for the whole frequency list only now known.
        let source = match source {
            CoefficientSource::Section(_) => CoefficientSource::Section(check.section_model(
                &file.hydrodynamics,
                &environment,
                &file.body,
                &omega_rad_s,
            )?),
            other => other,
        };
        let dofs = source.dofs();
        let models = check.models(&file.solve, &dofs, &source.describe())?;
        let section = match &source {
            CoefficientSource::Section(model) => Some(&model.section),
            _ => None,
        };
        let mut body = check.body(&file.body, &environment, section)?;
        let catenary = check.catenary(&file.body, &environment)?;
        if let Some(lines) = &catenary {
            body.mooring_stiffness += lines.linearization.stiffness;
        }
        let chamber = check.chamber(
            file.chamber.as_ref(),
            &environment,
            checks::piston_stiffness(&dofs, &source.hydrostatic_stiffness()),
        )?;
        let power_take_off = check.power_take_off(file.pto.as_ref())?;
        let frequency_domain = check.frequency_domain(&file.solve)?;
        let solve_frequency_domain = file.solve.frequency_domain.unwrap_or(true);
        let solve_time_domain = file.solve.time_domain.unwrap_or(false);
        if !solve_frequency_domain && !solve_time_domain {
            return Err(check.invalid(
                "solve",
                "`frequency_domain` and `time_domain` are both false: nothing to solve".into(),
            ));
        }
        let (time_domain, time_series_omega_rad_s) = if solve_time_domain {
            let (options, series) = check.time_domain(&file.time_domain, &omega_rad_s)?;
            (Some(options), series)
        } else {
            (None, Vec::new())
        };
        let band = match source.table_frequencies() {
            Some(table) => (table[0], table[table.len() - 1]),
            None => (
                omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
                omega_rad_s.iter().copied().fold(0.0, f64::max),
            ),
        };
        let spectral = check.spectral(&file, &environment, band)?;
        let (radiation, irregular) = check.memory_and_irregular(&file, solve_time_domain, spectral.as_ref(), band)?;
        let validation = file
            .validation
            .as_ref()
            .map(|section| {
                let spec = crate::validation::ValidationSpec {
                    file: &section.file,
                    source: &section.source,
                    label: section.label.as_deref(),
                };
                crate::validation::read(&spec, path)
            })
            .transpose()?;
        let name = file.case.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let mut case = CheckedCase {
            path: path.to_path_buf(),
            name,
            environment,
            wave_height_m,
            reference_width_m,
            omega_rad_s,
            source,
            symmetry_tolerance,
            device: Device {
                body,
                chamber,
                power_take_off,
            },
            models,
            frequency_domain,
            solve_frequency_domain,
            time_domain,
            time_series_omega_rad_s,
            spectral,
            radiation,
            irregular,
            catenary,
            validation,
            limits,
            work: WorkEstimate::default(),
        };
        case.work = case.estimate();
        check_work(
            &check,
            &case.work,
            &case.limits,
            case.models.len() * case.omega_rad_s.len(),
        )?;
        Ok(case)
    }

    /// What the case will cost (see [`WorkEstimate`]).
    pub fn estimate(&self) -> WorkEstimate {
        let mut work = match &self.source {
            CoefficientSource::Section(model) => section_work(model, self.omega_rad_s.len()),
            _ => WorkEstimate::default(),
        };
        work.frequency_domain_points = self.models.len() * self.omega_rad_s.len();
        if let Some(options) = &self.time_domain {
            let steps_per_run = |omega: f64| time_steps(options, omega);
            // fold from +0 (an empty f64 sum is −0).
            let per_model = self.omega_rad_s.iter().fold(0.0, |sum, &w| sum + steps_per_run(w));
            work.time_steps = per_model * self.models.len() as f64;
            let recorded = self
                .time_series_omega_rad_s
                .iter()
                .fold(0.0, |sum, &w| sum + steps_per_run(w) + 1.0);
            work.time_series_samples = recorded * self.models.len() as f64;
        }
        if let (Some(irregular), Some(spectral)) = (&self.irregular, &self.spectral) {
            let (steps, recorded) = irregular.work(spectral);
            work.time_steps += steps * self.models.len() as f64;
            work.time_series_samples += recorded * self.models.len() as f64;
        }
        work
    }

    /// Computes the coefficients (solving the section, if any) and checks them.
    pub fn build(self) -> Result<Case> {
        let (hydrodynamics, hydrodynamics_computed) = match self.source {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => (database, false),
            CoefficientSource::Section(model) => {
                let (database, _) = model.database_with_error(&self.omega_rad_s)?;
                database.check(&self.path, self.symmetry_tolerance)?;
                (database, true)
            }
        };
        let radiation_models = Checker { path: &self.path }.radiation_models(
            self.radiation,
            &hydrodynamics,
            &self.models,
            self.time_domain.as_ref().map(|o| (o, self.omega_rad_s.as_slice())),
            self.irregular.as_ref().zip(self.spectral.as_ref()),
            (self.work.time_steps, self.limits.maximum_time_steps),
        )?;
        Ok(Case {
            path: self.path,
            name: self.name,
            environment: self.environment,
            wave_height_m: self.wave_height_m,
            reference_width_m: self.reference_width_m,
            omega_rad_s: self.omega_rad_s,
            hydrodynamics,
            hydrodynamics_computed,
            device: self.device,
            models: self.models,
            frequency_domain: self.frequency_domain,
            solve_frequency_domain: self.solve_frequency_domain,
            time_domain: self.time_domain,
            time_series_omega_rad_s: self.time_series_omega_rad_s,
            spectral: self.spectral,
            radiation: self.radiation,
            irregular: self.irregular,
            radiation_models,
            catenary: self.catenary,
            validation: self.validation,
        })
    }
}

/// Refuses work beyond a limit, naming the field that drives the estimate; `runs` is the number of
/// time-domain runs (models × frequencies).
fn check_work(check: &Checker<'_>, work: &WorkEstimate, limits: &Limits, runs: usize) -> Result<()> {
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
fn section_work(model: &SectionModel, frequencies: usize) -> WorkEstimate {
    let estimate = model.work_estimate(frequencies);
    WorkEstimate {
        section_panels_per_level: estimate.panels_per_level,
        section_memory_bytes: estimate.peak_memory_bytes as f64,
        ..WorkEstimate::default()
    }
}

/// The coefficient source of `[hydrodynamics]` (or the database handed in). A section is
/// checked here for the geometry alone; its mesh is set once the frequencies are known.
fn coefficient_source(
    check: &Checker<'_>,
    file: &CaseFile,
    environment: &Environment,
    symmetry_tolerance: f64,
    database: Option<HydroDatabase>,
) -> Result<CoefficientSource> {
    let hydro = &file.hydrodynamics;
    let given = [
        hydro.table.is_some(),
        hydro.files.is_some(),
        hydro.two_wall.is_some(),
        hydro.polygons.is_some(),
    ]
    .iter()
    .filter(|&&s| s)
    .count();
    if let Some(database) = database {
        if given != 0 {
            return Err(check.invalid(
                "hydrodynamics",
                "the coefficients are given as a database: leave out `table`, `files`, `two_wall` and `polygons`"
                    .into(),
            ));
        }
        database.check(check.path, symmetry_tolerance)?;
        return Ok(CoefficientSource::Database(database));
    }
    if given != 1 {
        return Err(check.invalid(
            "hydrodynamics",
            "give exactly one of `table`, `files` (with `format`), `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`".into(),
        ));
    }
    if hydro.files.is_none() {
        if let Some(field) = formats::bem_fields_given(hydro).first() {
            return Err(check.invalid(
                &format!("hydrodynamics.{field}"),
                "belongs to BEM files (`files` with `format = \"wamit\"` or `\"nemoh\"`)".into(),
            ));
        }
        if let Some(format) = hydro.format.as_deref().filter(|f| *f != "owc" || hydro.table.is_none()) {
            return Err(check.invalid(
                "hydrodynamics.format",
                format!(
                    "`{}` needs its files: `format = \"owc\"` goes with `table`, `wamit` and `nemoh` with `files`",
                    format.chars().take(40).collect::<String>()
                ),
            ));
        }
    }
    if hydro.files.is_some() {
        if hydro.mesh.is_some() || hydro.width_m.is_some() {
            return Err(check.invalid(
                "hydrodynamics",
                "`mesh` and `width_m` belong to a section (`two_wall` or `polygons`), not to BEM files".into(),
            ));
        }
        let source = formats::bem_source(check, hydro, environment)?;
        let (path, database) = formats::read_bem_source(check, &source, symmetry_tolerance)?;
        return Ok(CoefficientSource::Bem {
            format: source.format,
            path,
            database,
        });
    }
    if let Some(table) = &hydro.table {
        if hydro.mesh.is_some() || hydro.width_m.is_some() {
            return Err(check.invalid(
                "hydrodynamics",
                "`mesh` and `width_m` belong to a section (`two_wall` or `polygons`), not to a table".into(),
            ));
        }
        let path = check.path.parent().unwrap_or(Path::new("")).join(table);
        let database = table::read_table(&path, symmetry_tolerance).map_err(|error| match error {
            Error::Read { file, source } => check.invalid(
                "hydrodynamics.table",
                format!("cannot read the table {}: {source}", file.display()),
            ),
            other => other,
        })?;
        return Ok(CoefficientSource::Table { path, database });
    }
    // The geometry is checked now, with a provisional frequency list; the model is rebuilt
    // for the case's frequencies once they are checked.
    let provisional = check.frequencies(&file.waves, None)?;
    Ok(CoefficientSource::Section(check.section_model(
        hydro,
        environment,
        &file.body,
        &provisional,
    )?))
}

/// A table's water depth, density and gravity must be the case's.
fn check_metadata(check: &Checker<'_>, environment: &Environment, source: &CoefficientSource) -> Result<()> {
    let (CoefficientSource::Table { database, .. }
    | CoefficientSource::Bem { database, .. }
    | CoefficientSource::Database(database)) = source
    else {
        return Ok(());
    };
    let metadata = &database.metadata;
    for (field, case_value, table_value, unit) in [
        (
            "environment.water_depth_m",
            environment.water_depth_m,
            metadata.water_depth_m,
            "m",
        ),
        (
            "environment.water_density_kg_m3",
            environment.water_density_kg_m3,
            metadata.water_density_kg_m3,
            "kg/m³",
        ),
        (
            "environment.gravity_m_s2",
            environment.gravity_m_s2,
            metadata.gravity_m_s2,
            "m/s²",
        ),
    ] {
        if let Some(t) = table_value {
            if ((case_value - t) / t).abs() > 1e-9 {
                return Err(check.invalid(
                    field,
                    format!(
                        "{} {unit} differs from the {} {unit} {} was computed for",
                        Number(case_value),
                        Number(t),
                        source.describe()
                    ),
                ));
            }
        }
    }
    Ok(())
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

    /// Validates a parsed document whose coefficients come from `database` (see
    /// [`CheckedCase::from_case_file`]).
    pub fn from_case_file_with_database(file: CaseFile, path: &Path, database: Option<HydroDatabase>) -> Result<Case> {
        CheckedCase::from_case_file(file, path, database)?.build()
    }
}

/// A section to be solved on its own (`owc hydro`): the environment, the frequencies and the
/// geometry of a case, checked; the chamber, PTO and models are not needed (a plain hull).
#[derive(Debug, Clone)]
pub struct SectionCase {
    /// File the case came from.
    pub path: PathBuf,
    /// Case name.
    pub name: String,
    /// The section and its mesh.
    pub model: SectionModel,
    /// Frequencies, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Relative tolerance of the A and B symmetry check.
    pub symmetry_tolerance: f64,
    /// What the solve will cost.
    pub work: WorkEstimate,
}

impl SectionCase {
    /// Reads and checks the section parts of a case file.
    pub fn from_file(path: &Path) -> Result<SectionCase> {
        let file = parse_case_file(&read_case_text(path)?, path)?;
        let check = Checker { path };
        let environment = check.environment(&file.environment)?;
        let limits = check.limits(&file.limits)?;
        let symmetry_tolerance = check.symmetry_tolerance(&file.hydrodynamics)?;
        let hydro = &file.hydrodynamics;
        let given = [
            hydro.table.is_some(),
            hydro.files.is_some(),
            hydro.two_wall.is_some(),
            hydro.polygons.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(check.invalid(
                "hydrodynamics",
                "give exactly one of `table`, `files` (with `format`), `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`".into(),
            ));
        }
        if hydro.table.is_some() || hydro.files.is_some() {
            return Err(check.invalid(
                "hydrodynamics.table",
                "`owc hydro` needs a section (`[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`), not a table"
                    .into(),
            ));
        }
        let omega_rad_s = check.frequencies(&file.waves, None)?;
        let model = check.section_model(hydro, &environment, &file.body, &omega_rad_s)?;
        check.body(&file.body, &environment, Some(&model.section))?;
        let work = section_work(&model, omega_rad_s.len());
        let name = file.case.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let case = SectionCase {
            path: path.to_path_buf(),
            name,
            model,
            omega_rad_s,
            symmetry_tolerance,
            work,
        };
        check_work(&check, &case.work, &limits, 0)?;
        Ok(case)
    }

    /// Solves the section and checks its coefficients.
    pub fn solve(&self) -> Result<HydroDatabase> {
        let (database, _) = self.model.database_with_error(&self.omega_rad_s)?;
        database.check(&self.path, self.symmetry_tolerance)?;
        Ok(database)
    }
}
