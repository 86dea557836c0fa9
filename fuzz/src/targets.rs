//! The fuzz targets: what runs on one input, and what must hold of the outcome.
//!
//! A target either accepts the input or rejects it with an input error; anything else — a
//! panic, a solver error from a checker that must not solve, a message that does not name the
//! file, a table that does not survive its own round trip — panics, and the driver saves the
//! input as a crash.

use std::path::{Path, PathBuf};

use owc_core::hydro::table::{format_table, parse_table};

use crate::input_files::{self, InputFile};
pub use crate::outcome::{rejected, Outcome};

/// A fuzz target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// The hydrodynamic table parser and its load-time checks (`parse_table` + `check`).
    Table,
    /// The case checker (`CheckedCase::from_toml_str`): parse, validate, read the table,
    /// estimate the work; the section is not solved.
    Case,
    /// The BEM readers on a bundle of files (`==> NAME <==` lines, as `head` prints several
    /// files): WAMIT `.1`, `.3`, `.hst`, `.out`, Nemoh `.tec` and `KH.dat`, or an AQWA `.AH1`,
    /// then the DOF map and the load-time checks.
    Bem,
    /// A tabulated spectrum CSV read by a fixed case (`[sea_state] spectrum = "file"`), whose
    /// spectral solve must then write only finite cells (crate::input_files).
    Spectrum,
    /// A scatter diagram CSV over a fixed case's power matrix, solved likewise.
    Scatter,
    /// A `[validation]` CSV of measured points read by a fixed case.
    Validation,
    /// The driver's own test: panics on `PANIC`, hangs on `HANG`, aborts on `ABORT`, allocates
    /// 1 GiB on `OOM` (to check that each guard catches what it should).
    #[value(hide = true)]
    SelfTest,
}

/// Name the table target gives its input in messages.
pub const TABLE_ORIGIN: &str = "fuzz_table.csv";
/// Name of the case target's input: in `cases/`, so that the shipped table is found.
pub const CASE_FILE_NAME: &str = "fuzz_case.toml";

/// Tolerance of the table's symmetry check: the shipped case's (`cases/lab_buoy.toml`), so that
/// the shipped table is accepted as it is.
const SYMMETRY_TOLERANCE: f64 = 0.10;

/// Longest run of digits a message may hold: a number printed in full (1e300 as 301 digits)
/// is a finding, not a message.
pub const LONGEST_DIGIT_RUN: usize = 40;

impl Target {
    /// Name of the target (the corpus folder `fuzz/corpus/<name>/`).
    pub fn name(self) -> &'static str {
        match self {
            Target::Table => "table",
            Target::Case => "case",
            Target::Bem => "bem",
            Target::Spectrum => "spectrum",
            Target::Scatter => "scatter",
            Target::Validation => "validation",
            Target::SelfTest => "self-test",
        }
    }

    /// File extension of the target's inputs.
    pub fn extension(self) -> &'static str {
        match self {
            Target::Table | Target::Spectrum | Target::Scatter | Target::Validation => "csv",
            Target::Case => "toml",
            Target::Bem => "txt",
            Target::SelfTest => "in",
        }
    }

    /// Runs the target on one input; panics when a property breaks.
    pub fn run(self, input: &str) -> Outcome {
        match self {
            Target::Table => table(input),
            Target::Case => case(input),
            Target::Bem => bem(input),
            Target::Spectrum => input_files::run(InputFile::Spectrum, input),
            Target::Scatter => input_files::run(InputFile::Scatter, input),
            Target::Validation => input_files::run(InputFile::Validation, input),
            Target::SelfTest => self_test(input),
        }
    }
}

/// The file the case target's input stands for.
pub fn case_path() -> PathBuf {
    crate::workspace().join("cases").join(CASE_FILE_NAME)
}

/// The table target: parse and check; an accepted table must come back unchanged from
/// [`format_table`], and a line number in a message must exist in the input.
pub fn table(input: &str) -> Outcome {
    let origin = Path::new(TABLE_ORIGIN);
    let loaded = parse_table(input, origin).and_then(|database| {
        database.check(origin, SYMMETRY_TOLERANCE)?;
        Ok(database)
    });
    match loaded {
        Ok(database) => {
            let written = format_table(&database);
            let back = parse_table(&written, origin).expect("a table owc wrote must parse");
            assert!(
                back == database,
                "the table changed in a round trip through format_table"
            );
            Outcome::Accepted(table_shape(&database))
        }
        Err(error) => {
            let outcome = rejected(error, &[TABLE_ORIGIN]);
            if let Outcome::Rejected(message) = &outcome {
                if let Some(line) = line_number(message) {
                    let lines = input.split('\n').count();
                    assert!(
                        (1..=lines).contains(&line),
                        "the message names line {line} of a {lines}-line input: {message}"
                    );
                }
            }
            outcome
        }
    }
}

/// The case target: the checker, which reads tables and estimates the work but solves nothing.
pub fn case(input: &str) -> Outcome {
    let path = case_path();
    match owc_core::case::CheckedCase::from_toml_str(input, &path) {
        Ok(case) => Outcome::Accepted(format!(
            "{} models, {} frequencies up to 1e{}, {}",
            case.models.len(),
            case.omega_rad_s.len(),
            decade(case.omega_rad_s.iter().copied()),
            case.source.describe()
        )),
        // A table's message names the table, which lies in `cases/` beside the case.
        Err(error) => rejected(
            error,
            &[
                &path.display().to_string(),
                &path.with_file_name("").display().to_string(),
            ],
        ),
    }
}

/// The files of a bundle: `==> NAME <==` starts a file (NAME as given, e.g. `run.1`).
fn bundle_files(input: &str) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = Vec::new();
    for line in input.split('\n') {
        let trimmed = line.trim();
        if let Some(name) = trimmed.strip_prefix("==> ").and_then(|r| r.strip_suffix(" <==")) {
            files.push((name.trim().to_string(), String::new()));
        } else if let Some((_, text)) = files.last_mut() {
            text.push_str(line);
            text.push('\n');
        }
    }
    files
}

/// The BEM target: an AQWA `.AH1` when the bundle holds one ([`aqwa_database`]), WAMIT files
/// when it holds a `.1`, Nemoh files otherwise. The DOF map
/// takes WAMIT's modes 1, 3, 5, 7 (Nemoh's 1–4) that the files have, else their first mode as
/// the piston. A refusal names one of the bundle's files and a line that file has.
pub fn bem(input: &str) -> Outcome {
    use owc_core::hydro::modes::{ImportOptions, ModeMap};
    use owc_core::hydro::{nemoh, wamit};
    use owc_core::Dof;
    let files = bundle_files(input);
    let find = |suffix: &str| files.iter().find(|(name, _)| name.ends_with(suffix));
    let empty = (String::new(), String::new());
    let path = |name: &str| PathBuf::from(format!("fuzz_bem/{name}"));
    if let Some((name, text)) = files.iter().find(|(name, _)| {
        let name = name.to_ascii_lowercase();
        name.ends_with(".ah1") || name.ends_with(".lis")
    }) {
        let database = aqwa_database(text, &path(name));
        return bem_outcome(database, &files);
    }
    let report_only = find(".1").is_none() && find(".out").is_some();
    let wamit_run = find(".1").is_some() || report_only;
    let loaded = if report_only {
        let (name, text) = find(".out").unwrap_or(&empty);
        let out_path = path(name);
        let mut options = wamit::WamitOptions::new(1000.0, 9.81, 10.0);
        let header = wamit::parse_report_header(text);
        if header.length_scale_m.is_none() {
            options.length_scale_m = Some(1.0);
        }
        wamit::report_tables(text, &out_path).and_then(|tables| {
            wamit::parse_wamit(
                &wamit::WamitText {
                    radiation: (&tables.radiation, &out_path),
                    excitation: (&tables.excitation, &out_path),
                    hydrostatics: tables.hydrostatics.as_deref().map(|h| (h, out_path.as_path())),
                    header,
                    report: Some(&out_path),
                },
                &options,
            )
            .map(|table| (table, out_path.clone()))
        })
    } else if wamit_run {
        let one = find(".1").unwrap_or(&empty);
        let three = find(".3").or_else(|| find(".2")).unwrap_or(&empty);
        let (one_path, three_path) = (path(&one.0), path(&three.0));
        let hst = find(".hst").map(|(n, t)| (t.as_str(), path(n)));
        let header = find(".out")
            .map(|(_, t)| wamit::parse_report_header(t))
            .unwrap_or_default();
        let mut options = wamit::WamitOptions::new(1000.0, 9.81, 10.0);
        if header.length_scale_m.is_none() {
            options.length_scale_m = Some(1.0);
        }
        wamit::parse_wamit(
            &wamit::WamitText {
                radiation: (&one.1, &one_path),
                excitation: (&three.1, &three_path),
                hydrostatics: hst.as_ref().map(|(t, p)| (*t, p.as_path())),
                header,
                report: None,
            },
            &options,
        )
        .map(|table| (table, one_path.clone()))
    } else {
        let radiation = find("RadiationCoefficients.tec").unwrap_or(&empty);
        let excitation = find("ExcitationForce.tec").unwrap_or(&empty);
        let (r, x) = (path(&radiation.0), path(&excitation.0));
        let kh = find("KH.dat").map(|(n, t)| (t.as_str(), path(n)));
        nemoh::parse_nemoh(
            (&radiation.1, &r),
            (&excitation.1, &x),
            kh.as_ref().map(|(t, p)| (*t, p.as_path())),
        )
        .map(|table| (table, r.clone()))
    };
    let database = loaded.and_then(|(table, origin)| {
        let wanted: &[(Dof, usize)] = if wamit_run {
            &[(Dof::Surge, 1), (Dof::Heave, 3), (Dof::Pitch, 5), (Dof::Piston, 7)]
        } else {
            &[(Dof::Surge, 1), (Dof::Heave, 2), (Dof::Pitch, 3), (Dof::Piston, 4)]
        };
        let mut entries: Vec<(Dof, usize)> = wanted
            .iter()
            .copied()
            .filter(|(_, m)| table.modes.contains(m))
            .collect();
        if entries.is_empty() {
            entries.extend(table.modes.first().map(|&m| (Dof::Piston, m)));
        }
        let import = ImportOptions {
            modes: ModeMap { entries },
            reference_point_m: [0.0, 0.0],
            heading_deg: 0.0,
            hydrostatic_stiffness: None,
            piston_mode: owc_core::hydro::modes::PistonMode::Absolute,
        };
        let database = table.to_database(&origin, &import)?;
        database.check(&origin, SYMMETRY_TOLERANCE)?;
        Ok(database)
    });
    bem_outcome(database, &files)
}

/// An AQWA `.AH1` (or `.LIS`, by the listing reader) read as a case reads it: structure 1's X, Z,
/// RY as surge, heave and pitch about its COG, structure 2's Z (when there is one) as the piston,
/// then the load-time checks.
fn aqwa_database(text: &str, origin: &Path) -> owc_core::Result<owc_core::HydroDatabase> {
    use owc_core::hydro::aqwa::{is_listing, parse_aqwa};
    use owc_core::hydro::aqwa_lis::parse_aqwa_listing;
    use owc_core::hydro::modes::{ImportOptions, ModeMap, PistonMode};
    use owc_core::Dof;
    let run = if is_listing(origin) {
        parse_aqwa_listing(text, origin)?
    } else {
        parse_aqwa(text, origin)?
    };
    let mut entries = vec![(Dof::Surge, 1), (Dof::Heave, 3), (Dof::Pitch, 5)];
    if run.table.modes.contains(&9) {
        entries.push((Dof::Piston, 9));
    }
    let import = ImportOptions {
        modes: ModeMap { entries },
        reference_point_m: [0.0, 0.0],
        heading_deg: 0.0,
        hydrostatic_stiffness: None,
        piston_mode: PistonMode::Absolute,
    };
    run.check_modes(origin, &import)?;
    let import = ImportOptions {
        reference_point_m: run.reference_point_m(origin, &import, false)?,
        ..import
    };
    let database = run.table.to_database(origin, &import)?;
    database.check(origin, SYMMETRY_TOLERANCE)?;
    Ok(database)
}

/// What the BEM target asserts of a reading: accepted, or refused naming one of the bundle's
/// files and a line that file has.
fn bem_outcome(database: owc_core::Result<owc_core::HydroDatabase>, files: &[(String, String)]) -> Outcome {
    match database {
        Ok(database) => Outcome::Accepted(table_shape(&database)),
        Err(error) => {
            let outcome = rejected(error, &["fuzz_bem/"]);
            if let Outcome::Rejected(message) = &outcome {
                if let Some(line) = line_number(message) {
                    let named = files
                        .iter()
                        .find(|(name, _)| message.starts_with(&format!("fuzz_bem/{name}:")))
                        .map(|(_, text)| text.split('\n').count())
                        .unwrap_or(0);
                    assert!(
                        (1..=named).contains(&line),
                        "the message names line {line} of a {named}-line file: {message}"
                    );
                }
            }
            outcome
        }
    }
}

fn self_test(input: &str) -> Outcome {
    if input.contains("PANIC") {
        panic!("self-test panic");
    }
    if input.contains("HANG") {
        std::thread::sleep(std::time::Duration::from_secs(3600));
    }
    if input.contains("ABORT") {
        std::process::abort();
    }
    if input.contains("OOM") {
        let block = vec![1u8; 1 << 30];
        return Outcome::Rejected(format!(
            "allocated {} bytes",
            block.iter().map(|&b| b as usize).sum::<usize>()
        ));
    }
    Outcome::Accepted("self-test".into())
}

/// The decade of the largest magnitude among `values` (0 for none).
fn decade(values: impl Iterator<Item = f64>) -> i32 {
    let largest = values.map(f64::abs).fold(0.0, f64::max);
    if largest > 0.0 {
        largest.log10().floor() as i32
    } else {
        0
    }
}

/// What an accepted table holds: its DOFs, frequencies, optional parts and the decades of its
/// largest frequency and coefficient.
fn table_shape(database: &owc_core::HydroDatabase) -> String {
    let coefficients = database
        .added_mass
        .iter()
        .chain(&database.radiation_damping)
        .flat_map(|m| m.iter().copied());
    format!(
        "{} DOFs, {} frequencies up to 1e{}, coefficients up to 1e{}, −x excitation {}, A∞ {}",
        database.dofs.len(),
        database.omega_rad_s.len(),
        decade(database.omega_rad_s.iter().copied()),
        decade(coefficients),
        database.excitation_towards_negative_x.is_some(),
        database.added_mass_infinite_frequency.is_some()
    )
}

/// The number after `line ` in a table message, if any.
fn line_number(message: &str) -> Option<usize> {
    let start = message.find("line ")? + "line ".len();
    let digits: String = message[start..].chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// The longest run of ASCII digits in `message`.
pub fn longest_digit_run(message: &str) -> usize {
    message
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// A coarse class of an outcome, for the driver's feedback: the message with numbers, quoted
/// text and line numbers taken out, so that the same rule on other values is the same class.
pub fn outcome_class(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Accepted(shape) => format!("accepted: {shape}"),
        Outcome::Rejected(message) => {
            // The first and the last line: a TOML error's quoted source lines in between vary
            // with every input and say nothing about the rule.
            let first = message.lines().next().unwrap_or_default();
            let last = message.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or_default();
            let summary = if first == last {
                first.to_string()
            } else {
                format!("{first} … {last}")
            };
            let mut class = String::new();
            let mut quoted = false;
            for c in summary.chars() {
                match c {
                    '`' => {
                        quoted = !quoted;
                        class.push('`');
                    }
                    _ if quoted => {}
                    '0'..='9' | '.' | '-' | '+' => {
                        if !class.ends_with('#') {
                            class.push('#');
                        }
                    }
                    _ => class.push(c),
                }
            }
            class.chars().take(160).collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_forget_numbers_and_quoted_text() {
        let a = Outcome::Rejected("f.csv: field `line 12: real`: `abc` is not a number".into());
        let b = Outcome::Rejected("f.csv: field `line 99: real`: `x` is not a number".into());
        assert_eq!(outcome_class(&a), outcome_class(&b));
        assert_eq!(longest_digit_run("ω = 1000000 rad/s, line 12"), 7);
        assert_eq!(line_number("fuzz_table.csv: line 12: 7 fields"), Some(12));
        assert_eq!(line_number("fuzz_table.csv: field `line 3: real`: x"), Some(3));
    }

    /// The AQWA seed reads with the piston of its lid structure; cut short, it is refused naming
    /// the `.AH1` and a line it has.
    #[test]
    fn the_aqwa_seed_is_read_and_a_truncated_one_refused() {
        let seed = std::fs::read_to_string(crate::workspace().join("fuzz/corpus/bem/aqwa_hull_lid.txt"))
            .expect("the AQWA seed");
        assert!(matches!(bem(&seed), Outcome::Accepted(shape) if shape.starts_with("4 DOFs")));
        let cut: String = seed.lines().take(100).collect::<Vec<_>>().join("\n");
        match bem(&cut) {
            Outcome::Rejected(message) => assert!(message.starts_with("fuzz_bem/hull_lid.AH1"), "{message}"),
            other => panic!("{other:?}"),
        }
    }

    /// The AQWA listing seed reads as the database seed does; cut short, it is refused naming
    /// the `.LIS`.
    #[test]
    fn the_aqwa_listing_seed_is_read_and_a_truncated_one_refused() {
        let seed = std::fs::read_to_string(crate::workspace().join("fuzz/corpus/bem/aqwa_hull_lid_listing.txt"))
            .expect("the AQWA listing seed");
        assert!(matches!(bem(&seed), Outcome::Accepted(shape) if shape.starts_with("4 DOFs")));
        let cut: String = seed.lines().take(300).collect::<Vec<_>>().join("\n");
        match bem(&cut) {
            Outcome::Rejected(message) => assert!(message.starts_with("fuzz_bem/hull_lid.LIS"), "{message}"),
            other => panic!("{other:?}"),
        }
    }
}
