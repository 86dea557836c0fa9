//! The coefficients of a case on their own, for `owc convert` and `owc check
//! --hydrodynamics-only`: the environment and the coefficient source of a case file through their
//! checks ([`super::checks`], [`super::source`]), the table or BEM files read and checked, and
//! nothing else — a hull without a piston, `[chamber]`, `[pto]` or models is a valid source of
//! coefficients. A section goes through [`super::SectionCase`] instead (it must be solved).

use std::path::{Path, PathBuf};

use super::checks::Checker;
use super::file::{parse_case_file, read_case_text, CaseFile};
use super::inputs::case_input_files;
use super::settings::case_name;
use super::source::CoefficientSource;
use crate::environment::Environment;
use crate::error::Result;
use crate::hydro::HydroDatabase;

/// A case's table or BEM files, read and checked without the device.
#[derive(Debug, Clone)]
pub struct HydrodynamicsCase {
    /// File the case came from.
    pub path: PathBuf,
    /// Every file the case names, the case file first ([`case_input_files`]).
    pub input_files: Vec<PathBuf>,
    /// Case name.
    pub name: String,
    /// The water the coefficients belong to (checked against the files' metadata).
    pub environment: Environment,
    /// How messages name the source (`the table …`, `the wamit file …`).
    pub source: String,
    /// The main file of the source (the table, the `.1` or `.out`, `RadiationCoefficients.tec`).
    pub origin: PathBuf,
    /// The coefficients, read and checked.
    pub database: HydroDatabase,
    /// What the hygiene stage changed in the coefficients (docs/HYDRO_FORMATS.md, "Hygiene").
    pub hygiene: crate::hydro::hygiene::HygieneReport,
}

impl HydrodynamicsCase {
    /// Reads and checks the coefficient parts of a case file; `symmetry_tolerance` replaces the
    /// case's `hydrodynamics.symmetry_tolerance` when given.
    pub fn from_file(path: &Path, symmetry_tolerance: Option<f64>) -> Result<HydrodynamicsCase> {
        let mut file = parse_case_file(&read_case_text(path)?, path)?;
        if symmetry_tolerance.is_some() {
            file.hydrodynamics.symmetry_tolerance = symmetry_tolerance;
        }
        HydrodynamicsCase::from_case_file(&file, path)
    }

    /// Checks a parsed document's environment and coefficient source, a table or BEM files (a
    /// section is refused: it is solved through [`super::SectionCase`]).
    pub fn from_case_file(file: &CaseFile, path: &Path) -> Result<HydrodynamicsCase> {
        let check = Checker { path };
        let environment = check.environment(&file.environment)?;
        check.limits(&file.limits)?;
        let symmetry_tolerance = check.symmetry_tolerance(&file.hydrodynamics)?;
        let hydro = &file.hydrodynamics;
        let section = || {
            check.invalid(
                "hydrodynamics",
                "a section is solved, not read: its coefficients come from the section solver (`owc hydro`)".into(),
            )
        };
        if hydro.two_wall.is_some() || hydro.polygons.is_some() {
            return Err(section());
        }
        let (source, hygiene) = CoefficientSource::choose(&check, file, &environment, symmetry_tolerance, None)?;
        source.check_metadata(&check, &environment)?;
        let description = source.describe();
        let (origin, database) = match source {
            CoefficientSource::Table { path, database } | CoefficientSource::Bem { path, database, .. } => {
                (path, database)
            }
            CoefficientSource::Database(database) => (path.to_path_buf(), database),
            CoefficientSource::Section(_) => return Err(section()),
        };
        Ok(HydrodynamicsCase {
            path: path.to_path_buf(),
            input_files: case_input_files(file, path),
            name: case_name(file, path),
            environment,
            source: description,
            origin,
            database,
            hygiene,
        })
    }
}
