//! The targets of the files a case reads besides its table: a spectrum CSV (`[sea_state]
//! spectrum = "file"`), a scatter diagram (`[scatter]`) and measured points (`[validation]`).
//!
//! The fuzzed text is written as that file into a folder of the worker process's own, beside a
//! fixed case (the shipped full-scale BBDB's device and table, frequency domain only) that reads
//! it; the case is checked (`CheckedCase::from_toml_str`, as `owc check` does) and, when it is
//! accepted, its spectral solve is run: every cell of `sea_states.csv`, `power_matrix.csv` and
//! `annual_energy.csv` must be finite, since a legal run never writes NaN or inf. A refusal
//! must be an input error naming the fuzzed file or the case.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use owc_core::case::CheckedCase;
use owc_core::{annual_energy_columns, sea_state_columns, sweep, Case, Cell, Column};

use crate::outcome::{rejected, Outcome};

/// The three kinds of file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFile {
    /// A tabulated spectrum: `frequency_hz,density_m2_hz` or `omega_rad_s,density_m2_s_rad`.
    Spectrum,
    /// A scatter diagram over the case's power matrix: `hm0_m,te_s,occurrence|hours_per_year`.
    Scatter,
    /// Measured capture width ratios: `period_s,capture_width_ratio[,source]`.
    Validation,
}

impl InputFile {
    /// The file's name in the worker's folder, as the case names it.
    pub fn file_name(self) -> &'static str {
        match self {
            InputFile::Spectrum => "fuzz_spectrum.csv",
            InputFile::Scatter => "fuzz_scatter.csv",
            InputFile::Validation => "fuzz_validation.csv",
        }
    }

    /// The case sections that make the case read the file.
    fn sections(self) -> &'static str {
        match self {
            InputFile::Spectrum => "[sea_state]\nspectrum = \"file\"\nspectrum_file = \"fuzz_spectrum.csv\"\n",
            // A 2 × 3 matrix: small, so that the fuzzer spends its time on the file, not the solve.
            InputFile::Scatter => concat!(
                "[power_matrix]\nhm0_m = [1.5, 2.5]\n",
                "te_s = [7.0, 8.0, 9.0]\nspectrum = \"jonswap\"\n",
                "[scatter]\nfile = \"fuzz_scatter.csv\"\n"
            ),
            InputFile::Validation => "[validation]\nfile = \"fuzz_validation.csv\"\nsource = \"owc-fuzz seed\"\n",
        }
    }
}

/// The worker's folder for the fuzzed files (made once per process).
fn folder() -> &'static Path {
    static FOLDER: OnceLock<PathBuf> = OnceLock::new();
    FOLDER.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("owc-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("the fuzzer's temporary folder can be made");
        dir
    })
}

/// The fixed case that reads `file`: the full-scale BBDB of cases/bbdb_prototype.toml (device,
/// table by its absolute path), frequency domain only, one wave period.
fn case_text(file: InputFile) -> String {
    let table = crate::workspace().join("cases/bbdb_prototype_hydro.csv");
    format!(
        r#"[case]
name = "fuzz_{name}"
[environment]
water_depth_m = 22.5
[waves]
height_m = 2.0
reference_width_m = 30.0
periods_s = [9.0]
[hydrodynamics]
table = {table:?}
[body]
mass_kg = 3336749.1
centre_of_gravity_m = [-5.586, -4.5]
pitch_inertia_kg_m2 = 187693200.0
mooring_stiffness = [[45000.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
[chamber]
free_surface_area_m2 = 450.0
air_volume_m3 = 3375.0
water_depth_m = 9.0
[pto]
type = "orifice"
discharge_coefficient = 0.9
area_m2 = 2.25
[solve]
models = ["sdof", "mdof"]
{sections}"#,
        name = file.file_name().trim_end_matches(".csv"),
        table = table.display().to_string(),
        sections = file.sections(),
    )
}

/// The target: write the file, check the case that reads it, solve its sea states.
pub fn run(file: InputFile, input: &str) -> Outcome {
    let dir = folder();
    let path = dir.join(file.file_name());
    std::fs::write(&path, input).expect("the fuzzed file can be written");
    let case_path = dir.join("fuzz_case.toml");
    let checked = match CheckedCase::from_toml_str(&case_text(file), &case_path) {
        Ok(checked) => checked,
        Err(error) => return rejected(error, &[&path.display().to_string(), &case_path.display().to_string()]),
    };
    let case = checked
        .build()
        .expect("a checked case with a table builds (nothing is solved)");
    Outcome::Accepted(solved_shape(file, &case))
}

/// Solves the case's sea states and asserts that every cell the CLI would write is finite; the
/// shape of what was accepted is the outcome's class.
fn solved_shape(file: InputFile, case: &Case) -> String {
    let results = sweep::sea_states(case).expect("an accepted case's spectral solve succeeds");
    assert_finite("sea_states.csv", &sea_state_columns(), &results.sea_states);
    assert_finite("power_matrix.csv", &sea_state_columns(), &results.power_matrix);
    assert_finite("annual_energy.csv", &annual_energy_columns(), &results.annual_energy);
    match file {
        InputFile::Validation => format!(
            "{} measured points",
            case.validation.as_ref().map_or(0, |v| v.points.len())
        ),
        _ => format!(
            "{} sea states, {} power-matrix bins, {} scatter rows",
            results.sea_states.len(),
            results.power_matrix.len(),
            results.annual_energy.len()
        ),
    }
}

/// Every cell of `rows` under `columns` is finite or empty (the documented "undefined" cell).
fn assert_finite<R>(file: &str, columns: &[Column<R>], rows: &[R]) {
    for (index, row) in rows.iter().enumerate() {
        for column in columns {
            if let Cell::Number(value) = (column.value)(row) {
                assert!(
                    value.is_finite(),
                    "{file}: row {index}, column {}: {value} from an accepted input",
                    column.name
                );
            }
        }
    }
}
