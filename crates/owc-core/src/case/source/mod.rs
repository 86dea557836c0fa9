//! Stage 3 of a case, the coefficient source: the `[hydrodynamics]` fields (or a database handed
//! in by code) checked and turned into a [`CoefficientSource`], and, once the case is checked, the
//! source turned into a [`HydroDatabase`] ([`CoefficientSource::into_database`]). One home per
//! kind of source:
//!
//! - owc's own table (`table`, docs/HYDRO_TABLE.md), read here by [`table::read_table`];
//! - WAMIT and Nemoh output (`files` with `format`), [`bem`];
//! - the built-in section solver (`[hydrodynamics.two_wall]` or `.polygons`), [`section`]: the
//!   only place the solver is run.
//!
//! A table or BEM files are read while the case is checked, so the rest of the case is checked
//! against them; a section is only checked then (geometry and mesh) and solved last.

pub mod bem;
pub mod hygiene;
pub mod section;

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use super::checks::Checker;
use super::file::{CaseFile, HydrodynamicsSection};
use crate::dof::Dof;
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::hydro::hygiene::{self as cleaning, HygieneOptions, HygieneOrigin, HygieneReport};
use crate::hydro::{table, HydroDatabase, DEFAULT_SYMMETRY_TOLERANCE};
use crate::section::{Section, SectionModel};

/// Accepted range of `hydrodynamics.symmetry_tolerance` (relative; above 1 the check is void).
pub const SYMMETRY_TOLERANCE_RANGE: (f64, f64) = (1e-12, 1.0);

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
        format: bem::BemFormat,
        /// The main file (`.1`, `RadiationCoefficients.tec`).
        path: PathBuf,
        /// The file the water depth and gravity come from (WAMIT's `.out`), if not `path`.
        metadata_file: Option<PathBuf>,
        /// Its contents in owc's DOFs.
        database: HydroDatabase,
    },
    /// A 2D section, solved by [`CoefficientSource::into_database`].
    Section(SectionModel),
}

impl CoefficientSource {
    /// The coefficients already read (`None` for a section, not solved yet).
    pub fn database(&self) -> Option<&HydroDatabase> {
        match self {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => Some(database),
            CoefficientSource::Section(_) => None,
        }
    }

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

    /// The section's geometry, when the source is a section.
    pub fn section(&self) -> Option<&Section> {
        match self {
            CoefficientSource::Section(model) => Some(&model.section),
            _ => None,
        }
    }

    /// The piston's hydrostatic stiffness (N/m), when the coefficients hold the piston.
    pub fn piston_stiffness(&self) -> Option<f64> {
        let dofs = self.dofs();
        let stiffness = self.hydrostatic_stiffness();
        dofs.iter().position(|&d| d == Dof::Piston).map(|k| stiffness[(k, k)])
    }

    /// The tabulated frequencies (rad/s), or `None` for a section (solved at the case's).
    pub fn table_frequencies(&self) -> Option<&[f64]> {
        self.database().map(|database| database.omega_rad_s.as_slice())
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

    /// The coefficient source of `[hydrodynamics]` (or the database handed in), read, through
    /// the hygiene stage ([`cleaning::apply`]) and checked, with the report of what the hygiene
    /// changed. A section is checked here for the geometry alone, with a provisional frequency
    /// list; its mesh is set by [`for_frequencies`](Self::for_frequencies) once the frequencies
    /// are known.
    pub(crate) fn choose(
        check: &Checker<'_>,
        file: &CaseFile,
        environment: &Environment,
        symmetry_tolerance: f64,
        database: Option<HydroDatabase>,
    ) -> Result<(CoefficientSource, HygieneReport)> {
        let hydro = &file.hydrodynamics;
        let hygiene = check.hygiene_options(hydro, symmetry_tolerance)?;
        if let Some(database) = database {
            return handed_in(check, hydro, database, &hygiene, symmetry_tolerance);
        }
        exactly_one_source(check, hydro)?;
        if hydro.files.is_none() {
            no_bem_fields(check, hydro)?;
        }
        if hydro.files.is_some() {
            no_section_fields(check, hydro, "BEM files")?;
            let source = bem::bem_source(check, hydro, environment, file.chamber.as_ref())?;
            let (path, database, report) = bem::read_bem_source(check, &source, &hygiene, symmetry_tolerance)?;
            let source = CoefficientSource::Bem {
                format: source.format,
                path,
                metadata_file: source.metadata_file(),
                database,
            };
            return Ok((source, report));
        }
        if let Some(table) = &hydro.table {
            no_section_fields(check, hydro, "a table")?;
            return read_table_source(check, table, &hygiene, symmetry_tolerance);
        }
        if let Some(field) = hygiene::hygiene_fields_given(hydro).first() {
            return Err(check.invalid(
                &format!("hydrodynamics.{field}"),
                "belongs to coefficients read from files (a table or BEM files), not to a section, which owc solves at the case's frequencies".into(),
            ));
        }
        let provisional = check.frequencies(check.waves_section(file)?, None)?;
        let section = check.section_model(hydro, environment, check.body_section(file)?, &provisional)?;
        Ok((CoefficientSource::Section(section), HygieneReport::default()))
    }

    /// The source for the case's checked frequencies (rad/s): a section's mesh is rebuilt for
    /// the whole list, only now known; any other source is returned as it is.
    pub(crate) fn for_frequencies(
        self,
        check: &Checker<'_>,
        file: &CaseFile,
        environment: &Environment,
        omega_rad_s: &[f64],
    ) -> Result<CoefficientSource> {
        match self {
            CoefficientSource::Section(_) => Ok(CoefficientSource::Section(check.section_model(
                &file.hydrodynamics,
                environment,
                check.body_section(file)?,
                omega_rad_s,
            )?)),
            other => Ok(other),
        }
    }

    /// A table's (or BEM run's) water depth, density and gravity must be the case's.
    pub(crate) fn check_metadata(&self, check: &Checker<'_>, environment: &Environment) -> Result<()> {
        let Some(database) = self.database() else {
            return Ok(());
        };
        let metadata = &database.metadata;
        let origin = match self {
            CoefficientSource::Bem {
                format,
                metadata_file: Some(file),
                ..
            } => format!("the {} report {}", format.name(), file.display()),
            _ => self.describe(),
        };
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
                            origin
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The coefficients at the case's frequencies ω (rad/s), and whether owc computed them: a
    /// section is solved now ([`section::solve`], checked against `path`'s symmetry tolerance);
    /// a table, BEM files or a database were read and checked already.
    pub fn into_database(
        self,
        omega_rad_s: &[f64],
        path: &Path,
        symmetry_tolerance: f64,
    ) -> Result<(HydroDatabase, bool)> {
        match self {
            CoefficientSource::Table { database, .. }
            | CoefficientSource::Bem { database, .. }
            | CoefficientSource::Database(database) => Ok((database, false)),
            CoefficientSource::Section(model) => {
                Ok((section::solve(&model, omega_rad_s, path, symmetry_tolerance)?, true))
            }
        }
    }
}

impl Checker<'_> {
    /// `hydrodynamics.symmetry_tolerance`: how far A and B may be from symmetric (relative).
    pub(crate) fn symmetry_tolerance(&self, hydro: &HydrodynamicsSection) -> Result<f64> {
        self.within(
            "hydrodynamics.symmetry_tolerance",
            hydro.symmetry_tolerance.unwrap_or(DEFAULT_SYMMETRY_TOLERANCE),
            SYMMETRY_TOLERANCE_RANGE,
            "(relative asymmetry of A and B)",
        )
    }
}

/// How many of the sources `table`, `files`, `two_wall` and `polygons` are given.
fn sources_given(hydro: &HydrodynamicsSection) -> usize {
    [
        hydro.table.is_some(),
        hydro.files.is_some(),
        hydro.two_wall.is_some(),
        hydro.polygons.is_some(),
    ]
    .iter()
    .filter(|&&given| given)
    .count()
}

/// `[hydrodynamics]` must name exactly one source.
pub(crate) fn exactly_one_source(check: &Checker<'_>, hydro: &HydrodynamicsSection) -> Result<()> {
    if sources_given(hydro) != 1 {
        return Err(check.invalid(
            "hydrodynamics",
            "give exactly one of `table`, `files` (with `format`), `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`".into(),
        ));
    }
    Ok(())
}

/// A database handed in by code: `[hydrodynamics]` must name no source of its own.
fn handed_in(
    check: &Checker<'_>,
    hydro: &HydrodynamicsSection,
    database: HydroDatabase,
    hygiene: &HygieneOptions,
    symmetry_tolerance: f64,
) -> Result<(CoefficientSource, HygieneReport)> {
    if sources_given(hydro) != 0 {
        return Err(check.invalid(
            "hydrodynamics",
            "the coefficients are given as a database: leave out `table`, `files`, `two_wall` and `polygons`".into(),
        ));
    }
    let (database, report) = clean_and_check(check, check.path, database, hygiene, symmetry_tolerance)?;
    Ok((CoefficientSource::Database(database), report))
}

/// The hygiene stage, then the database checks: the one path every source read from data takes
/// (`data` names the coefficients' file in messages).
pub(crate) fn clean_and_check(
    check: &Checker<'_>,
    data: &Path,
    database: HydroDatabase,
    hygiene: &HygieneOptions,
    symmetry_tolerance: f64,
) -> Result<(HydroDatabase, HygieneReport)> {
    let origin = HygieneOrigin {
        case: Some(check.path),
        data,
    };
    let (database, report) = cleaning::apply(database, origin, hygiene)?;
    database.check(data, symmetry_tolerance)?;
    Ok((database, report))
}

/// Without `files`, neither the BEM fields nor a BEM `format` may be given.
fn no_bem_fields(check: &Checker<'_>, hydro: &HydrodynamicsSection) -> Result<()> {
    if let Some(field) = bem::bem_fields_given(hydro).first() {
        return Err(check.invalid(
            &format!("hydrodynamics.{field}"),
            "belongs to BEM files (`files` with `format = \"wamit\"`, `\"nemoh\"` or another BEM format)".into(),
        ));
    }
    if let Some(format) = hydro.format.as_deref().filter(|f| *f != "owc" || hydro.table.is_none()) {
        return Err(check.invalid(
            "hydrodynamics.format",
            format!(
                "`{}` needs its files: `format = \"owc\"` goes with `table`, BEM formats (`wamit`, `nemoh`, `capytaine` …) with `files`",
                format.chars().take(40).collect::<String>()
            ),
        ));
    }
    Ok(())
}

/// `mesh` and `width_m` belong to a section, not to `what` (a table, BEM files).
fn no_section_fields(check: &Checker<'_>, hydro: &HydrodynamicsSection, what: &str) -> Result<()> {
    if hydro.mesh.is_some() || hydro.width_m.is_some() {
        return Err(check.invalid(
            "hydrodynamics",
            format!("`mesh` and `width_m` belong to a section (`two_wall` or `polygons`), not to {what}"),
        ));
    }
    Ok(())
}

/// owc's table `table` (relative to the case file), read, cleaned and checked; a file that cannot
/// be read is named with its case field.
fn read_table_source(
    check: &Checker<'_>,
    table: &str,
    hygiene: &HygieneOptions,
    symmetry_tolerance: f64,
) -> Result<(CoefficientSource, HygieneReport)> {
    let path = check.path.parent().unwrap_or(Path::new("")).join(table);
    let database = table::read_table_unchecked(&path).map_err(|error| match error {
        Error::Read { file, source } => check.invalid(
            "hydrodynamics.table",
            format!("cannot read the table {}: {source}", file.display()),
        ),
        other => other,
    })?;
    let (database, report) = clean_and_check(check, &path, database, hygiene, symmetry_tolerance)?;
    Ok((CoefficientSource::Table { path, database }, report))
}
