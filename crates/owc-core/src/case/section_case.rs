//! `owc hydro`'s case: a section solved on its own, without a device — the environment, the
//! frequencies and the geometry of a case file through their checks ([`super::checks`],
//! [`super::source::section`]) and the work estimate ([`super::limits`]), then the solver.

use std::path::{Path, PathBuf};

use super::checks::Checker;
use super::file::{parse_case_file, read_case_text};
use super::inputs::case_input_files;
use super::limits::{check_work, section_work, WorkEstimate};
use super::settings::case_name;
use super::source::exactly_one_source;
use super::source::section::solve;
use crate::error::Result;
use crate::hydro::HydroDatabase;
use crate::section::SectionModel;

/// A section to be solved on its own (`owc hydro`): the environment, the frequencies and the
/// geometry of a case, checked; the chamber, PTO and models are not needed (a plain hull).
#[derive(Debug, Clone)]
pub struct SectionCase {
    /// File the case came from.
    pub path: PathBuf,
    /// Every file the case names, the case file first ([`case_input_files`]).
    pub input_files: Vec<PathBuf>,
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
        exactly_one_source(&check, hydro)?;
        if hydro.table.is_some() || hydro.files.is_some() {
            return Err(check.invalid(
                "hydrodynamics.table",
                "`owc hydro` needs a section (`[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`), not a table"
                    .into(),
            ));
        }
        let omega_rad_s = check.frequencies(check.waves_section(&file)?, None)?;
        let body = check.body_section(&file)?;
        let model = check.section_model(hydro, &environment, body, &omega_rad_s)?;
        check.body(body, &environment, Some(&model.section))?;
        let work = section_work(&model, omega_rad_s.len());
        let case = SectionCase {
            path: path.to_path_buf(),
            input_files: case_input_files(&file, path),
            name: case_name(&file, path),
            model,
            omega_rad_s,
            symmetry_tolerance,
            work,
        };
        check_work(&check, &case.work, &limits, &file)?;
        Ok(case)
    }

    /// Solves the section and checks its coefficients.
    pub fn solve(&self) -> Result<HydroDatabase> {
        solve(&self.model, &self.omega_rad_s, &self.path, self.symmetry_tolerance)
    }
}
