//! End to end: the `owc` command on every shipped case, and every kind of bad input.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{shipped_cases, workspace, write_file};

struct Outcome {
    code: u8,
    stdout: String,
    stderr: String,
}

fn owc(args: &[&str]) -> Outcome {
    let mut stdout = Vec::new();
    let mut stderr = Vec::new();
    let all: Vec<&str> = std::iter::once("owc").chain(args.iter().copied()).collect();
    let code = owc_cli::main_with_args(all, &mut stdout, &mut stderr);
    Outcome {
        code,
        stdout: String::from_utf8_lossy(&stdout).into_owned(),
        stderr: String::from_utf8_lossy(&stderr).into_owned(),
    }
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn header(csv: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(csv).expect("results written");
    text.lines()
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect()
}

fn names<R>(columns: &[owc_core::Column<R>]) -> Vec<String> {
    columns.iter().map(|c| c.name.to_string()).collect()
}

fn data_rows(csv: &Path) -> usize {
    std::fs::read_to_string(csv).expect("read").lines().count() - 1
}

#[test]
fn every_shipped_case_runs_and_writes_every_column() {
    let cases = shipped_cases();
    assert!(!cases.is_empty());
    for case in cases {
        let out = tempfile::tempdir().expect("tempdir");
        let result = owc(&["run", path_str(&case), "--output", path_str(out.path()), "--quiet"]);
        assert_eq!(result.code, 0, "{}: {}", case.display(), result.stderr);
        let loaded = owc_core::Case::from_file(&case).expect("loads");
        let rows = loaded.models.len() * loaded.omega_rad_s.len();
        let frequency = out.path().join("frequency_domain.csv");
        let time = out.path().join("time_domain.csv");
        let comparison = out.path().join("comparison.csv");
        assert_eq!(frequency.exists(), loaded.solve_frequency_domain);
        assert_eq!(time.exists(), loaded.time_domain.is_some());
        assert_eq!(
            comparison.exists(),
            loaded.solve_frequency_domain && loaded.time_domain.is_some()
        );
        if frequency.exists() {
            assert_eq!(header(&frequency), names(&owc_core::frequency_domain_columns()));
            assert_eq!(data_rows(&frequency), rows);
        }
        if time.exists() {
            assert_eq!(header(&time), names(&owc_core::time_domain_columns()));
            assert_eq!(data_rows(&time), rows);
        }
        if comparison.exists() {
            assert_eq!(header(&comparison), names(&owc_core::comparison_columns()));
            assert_eq!(data_rows(&comparison), rows);
        }
        for model in &loaded.models {
            for &omega in &loaded.time_series_omega_rad_s {
                let series = out.path().join(owc_cli::commands::run::time_series_file(*model, omega));
                assert_eq!(
                    header(&series),
                    names(&owc_core::time_series_columns()),
                    "{}",
                    series.display()
                );
                assert!(data_rows(&series) > 100);
            }
        }
        assert!(result.stdout.contains("peak CWR"), "{}", result.stdout);
        assert!(
            result.stderr.is_empty(),
            "quiet and not a terminal: no progress bar: {}",
            result.stderr
        );
    }
}

#[test]
fn a_newton_failure_exits_with_1_and_writes_nothing() {
    let (dir, case) = broken_case(|t| {
        set(
            t,
            "steps_per_period",
            "steps_per_period = 200\nmaximum_newton_iterations = 1",
        )
    });
    let out = dir.path().join("out");
    let result = owc(&["run", path_str(&case), "--output", path_str(&out)]);
    assert_eq!(result.code, 1, "{}", result.stderr);
    assert!(
        result.stderr.contains("Newton did not converge at t ="),
        "{}",
        result.stderr
    );
    assert!(!out.exists());
}

#[test]
fn bad_time_domain_settings_are_rejected() {
    assert_rejected(
        |t| set(t, "steps_per_period", "steps_per_period = 4"),
        &["time_domain.steps_per_period", "≥ 8"],
    );
    assert_rejected(
        |t| set(t, "periods = 80", "periods = 20"),
        &["time_domain.periods", "ramp"],
    );
    assert_rejected(
        |t| set(t, "chamber_law", "chamber_law = \"adiabatic\""),
        &["time_domain.chamber_law", "adiabatic"],
    );
    assert_rejected(
        |t| set(t, "time_series_periods_s", "time_series_periods_s = [1.27]"),
        &["time_domain.time_series_periods_s", "not one of"],
    );
    assert_rejected(
        |t| set(t, "steps_per_period", "steps_per_period = 200\ntime_step_s = 0.001"),
        &["time_domain", "not both"],
    );
    assert_rejected(
        |t| set(t, "steps_per_period", "time_step_s = 0.5"),
        &["time_domain.time_step_s", "fewer than 8"],
    );
    assert_rejected(
        |t| set(t, "ramp_periods", "ramp_periods = -1"),
        &["time_domain.ramp_periods"],
    );
    assert_rejected(
        |t| {
            set(
                t,
                "frequency_domain = true",
                "frequency_domain = false\ntime_domain = false",
            )
            .replace("time_domain = true", "")
        },
        &["solve", "nothing to solve"],
    );
}

#[test]
fn check_validates_without_writing() {
    let case = common::default_case_path();
    let result = owc(&["check", path_str(&case)]);
    assert_eq!(result.code, 0, "{}", result.stderr);
    assert!(result.stdout.contains("valid case"), "{}", result.stdout);
}

#[test]
fn help_explains_every_subcommand_and_option() {
    let top = owc(&["--help"]);
    assert_eq!(top.code, 0);
    for word in ["run", "check", "columns"] {
        assert!(top.stdout.contains(word), "{}", top.stdout);
    }
    let run = owc(&["run", "--help"]);
    assert!(
        run.stdout.contains("--output") && run.stdout.contains("case file"),
        "{}",
        run.stdout
    );
}

#[test]
fn columns_lists_the_documented_table() {
    let result = owc(&["columns"]);
    assert_eq!(result.code, 0);
    let docs = std::fs::read_to_string(workspace().join("docs/CSV_COLUMNS.md")).expect("docs/CSV_COLUMNS.md");
    assert!(
        docs.contains(result.stdout.trim()),
        "docs/CSV_COLUMNS.md must hold the output of `owc columns`"
    );
}

/// A copy of the default case and its table in a fresh folder, with `edit` applied to the TOML.
fn broken_case(edit: impl Fn(&str) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases = workspace().join("cases");
    std::fs::copy(cases.join("lab_buoy_hydro.csv"), dir.path().join("lab_buoy_hydro.csv")).expect("copy table");
    let text = std::fs::read_to_string(cases.join("lab_buoy.toml")).expect("read case");
    let path = write_file(dir.path(), "case.toml", &edit(&text));
    (dir, path)
}

fn assert_rejected(edit: impl Fn(&str) -> String, needles: &[&str]) {
    let (dir, case) = broken_case(edit);
    let out = dir.path().join("out");
    for command in ["run", "check"] {
        let result = if command == "run" {
            owc(&["run", path_str(&case), "--output", path_str(&out)])
        } else {
            owc(&["check", path_str(&case)])
        };
        assert_eq!(result.code, 2, "{command}: exit code; stderr: {}", result.stderr);
        for needle in needles {
            assert!(
                result.stderr.contains(needle),
                "{command}: `{needle}` missing from: {}",
                result.stderr
            );
        }
        assert!(!out.exists(), "nothing may be written for a rejected case");
    }
}

fn set(text: &str, key_line_start: &str, new_line: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with(key_line_start) && !found {
                found = true;
                new_line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "fixture line `{key_line_start}` not found");
    out.join("\n")
}

#[test]
fn malformed_toml_is_rejected_with_its_line() {
    assert_rejected(|t| set(t, "mass_kg", "mass_kg = = 3"), &["case.toml", "line"]);
}

#[test]
fn unknown_and_missing_fields_are_rejected() {
    assert_rejected(
        |t| set(t, "mass_kg", "mass_kg = 31.0\nmas_kg = 31.0"),
        &["case.toml", "unknown field", "mas_kg"],
    );
    assert_rejected(
        |t| set(t, "mass_kg", "# no mass"),
        &["case.toml", "missing field", "mass_kg"],
    );
    assert_rejected(
        |t| set(t, "type = \"orifice\"", "type = \"valve\""),
        &["case.toml", "valve"],
    );
}

#[test]
fn physically_impossible_values_are_rejected() {
    assert_rejected(
        |t| set(t, "mass_kg", "mass_kg = -31.0"),
        &["case.toml", "body.mass_kg", "> 0", "-31"],
    );
    assert_rejected(
        |t| set(t, "water_depth_m = 0.75", "water_depth_m = 0.0"),
        &["environment.water_depth_m", "> 0"],
    );
    assert_rejected(|t| set(t, "area_m2", "area_m2 = 0.0"), &["pto.area_m2", "> 0"]);
    assert_rejected(|t| set(t, "area_m2", "area_m2 = -1e-3"), &["pto.area_m2"]);
    assert_rejected(
        |t| set(t, "discharge_coefficient", "discharge_coefficient = 1.5"),
        &["pto.discharge_coefficient"],
    );
    assert_rejected(|t| set(t, "height_m", "height_m = nan"), &["waves.height_m"]);
    assert_rejected(
        |t| set(t, "adiabatic_index", "adiabatic_index = 0.5"),
        &["chamber.adiabatic_index"],
    );
    // The piston's table stiffness ρ g S_w pins the free-surface area.
    assert_rejected(
        |t| set(t, "free_surface_area_m2", "free_surface_area_m2 = 0.2"),
        &["chamber.free_surface_area_m2", "ρ g S_w"],
    );
    // The table was computed for h = 0.75 m.
    assert_rejected(
        |t| set(t, "water_depth_m = 0.75", "water_depth_m = 0.8"),
        &["environment.water_depth_m", "0.75"],
    );
}

/// Replaces the whole (possibly multi-line) `periods_s = [...]` array by `new`.
fn set_frequencies(text: &str, new: &str) -> String {
    let start = text.find("periods_s").expect("periods_s in the fixture");
    let end = start + text[start..].find(']').expect("closing bracket") + 1;
    format!("{}{new}{}", &text[..start], &text[end..])
}

#[test]
fn bad_frequency_lists_are_rejected() {
    assert_rejected(
        |t| set_frequencies(t, "periods_s = [1.0, 0.9, 1.2]"),
        &["waves.periods_s", "strictly increasing"],
    );
    assert_rejected(
        |t| set_frequencies(t, "periods_s = [1.0, 1.0, 1.2]"),
        &["waves.periods_s", "duplicates"],
    );
    assert_rejected(
        |t| set_frequencies(t, "periods_s = [0.5, 1.0]"),
        &["waves.periods_s", "outside", "table"],
    );
    assert_rejected(|t| set_frequencies(t, "periods_s = []"), &["waves.periods_s", "empty"]);
    assert_rejected(
        |t| set_frequencies(t, "omega_rad_s = [2.0, 3.0]"),
        &["waves.omega_rad_s", "outside"],
    );
    assert_rejected(
        |t| set_frequencies(t, "periods_s = [1.0]\nomega_rad_s = [3.0]"),
        &["waves", "exactly one"],
    );
}

#[test]
fn a_broken_table_is_reported_with_the_table_file() {
    let (dir, case) = broken_case(|t| t.to_string());
    let table = dir.path().join("lab_buoy_hydro.csv");
    let text = std::fs::read_to_string(&table).expect("read");
    let bad = text.replacen(
        "radiation_damping,3.0,heave,heave,",
        "radiation_damping,3.0,heave,heave,NaN,0\n#",
        1,
    );
    std::fs::write(&table, bad).expect("write");
    let result = owc(&["check", path_str(&case)]);
    assert_eq!(result.code, 2, "{}", result.stderr);
    assert!(result.stderr.contains("lab_buoy_hydro.csv"), "{}", result.stderr);
    std::fs::remove_file(&table).expect("remove");
    let result = owc(&["check", path_str(&case)]);
    assert_eq!(result.code, 2);
    assert!(result.stderr.contains("cannot read"), "{}", result.stderr);
}

/// The real binary: exit code and streams through the process boundary.
#[test]
fn the_binary_reports_bad_input_with_exit_code_2() {
    let binary = owc_binary();
    let (dir, case) = broken_case(|t| set(t, "mass_kg", "mass_kg = -1.0"));
    let output = Command::new(&binary)
        .args(["run", path_str(&case), "--output"])
        .arg(dir.path().join("out"))
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("body.mass_kg"));
    assert!(!dir.path().join("out").exists());
    let output = Command::new(&binary).arg("--version").output().expect("runs");
    assert_eq!(output.status.code(), Some(0));
}

/// `target/<profile>/owc`, built on demand (integration tests of this package do not build
/// other packages' binaries).
fn owc_binary() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let profile_dir = exe.parent().and_then(Path::parent).expect("target/<profile>");
    let binary = profile_dir.join(format!("owc{}", std::env::consts::EXE_SUFFIX));
    if !binary.exists() {
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        let mut build = Command::new(env!("CARGO"));
        build.args(["build", "-p", "owc-cli", "--bin", "owc"]);
        if release {
            build.arg("--release");
        }
        assert!(build.status().expect("cargo runs").success());
    }
    binary
}
