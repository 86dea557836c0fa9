//! The fuzz driver end to end: every seed is accepted, runs are deterministic from the seed,
//! and a crashing input is saved and reported with a non-zero exit code.

use std::path::{Path, PathBuf};
use std::process::Command;

use owc_fuzz::targets::{Outcome, Target};

fn seeds(target: Target) -> Vec<PathBuf> {
    let dir = owc_fuzz::workspace().join("fuzz/corpus").join(target.name());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("corpus folder")
        .map(|e| e.expect("entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no seeds", dir.display());
    files
}

#[test]
fn every_seed_is_accepted() {
    for target in [
        Target::Table,
        Target::Case,
        Target::Bem,
        Target::Spectrum,
        Target::Scatter,
        Target::Validation,
    ] {
        for seed in seeds(target) {
            let text = std::fs::read_to_string(&seed).expect("read");
            let outcome = target.run(&text);
            assert!(
                matches!(outcome, Outcome::Accepted(_)),
                "{}: {outcome:?}",
                seed.display()
            );
        }
    }
}

fn fuzz(args: &[&str], crashes: &Path) -> (i32, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_owc-fuzz"))
        .args(args)
        .arg("--crashes")
        .arg(crashes)
        .arg("--findings")
        .arg(crashes.join("findings"))
        .output()
        .expect("owc-fuzz runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
    )
}

/// The summary line without its timings.
fn counts(summary: &str) -> String {
    let (_, after) = summary.split_once(" s (").expect("summary");
    let (_, rest) = after.split_once("inputs/s), ").expect("summary");
    rest.trim().to_string()
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let dir = tempfile_dir("same_seed");
    let run = || {
        fuzz(
            &["run", "table", "--inputs", "300", "--seconds", "600", "--seed", "5"],
            &dir,
        )
    };
    let (code_a, a) = run();
    let (code_b, b) = run();
    assert_eq!((code_a, code_b), (0, 0), "{a}\n{b}");
    assert!(a.contains("300 inputs"), "{a}");
    assert_eq!(counts(&a), counts(&b));
}

/// Runs the self-test target on a one-seed corpus holding `marker`; returns the exit code, the
/// summary and the names of the saved files.
fn self_test(marker: &str, extra: &[&str]) -> (i32, String, Vec<String>) {
    let dir = tempfile_dir(&marker.to_lowercase());
    let corpus = dir.join("corpus");
    std::fs::create_dir_all(&corpus).expect("mkdir");
    std::fs::write(corpus.join("seed.in"), format!("{marker}\n{marker}\n{marker}\n")).expect("write");
    let crashes = dir.join("crashes");
    let mut args = vec![
        "run",
        "self-test",
        "--inputs",
        "5",
        "--corpus",
        corpus.to_str().expect("utf-8"),
    ];
    args.extend(extra);
    let (code, summary) = fuzz(&args, &crashes);
    let mut saved: Vec<String> = std::fs::read_dir(&crashes)
        .map(|entries| {
            entries
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".in"))
                .collect()
        })
        .unwrap_or_default();
    saved.sort();
    (code, summary, saved)
}

#[test]
fn a_panic_is_saved_and_fails_the_run() {
    let (code, summary, saved) = self_test("PANIC", &[]);
    assert_eq!(code, 1, "{summary}");
    assert!(
        saved.iter().all(|n| n.starts_with("self-test-panic-")) && !saved.is_empty(),
        "{saved:?}"
    );
}

#[test]
fn a_hang_is_saved_and_fails_the_run() {
    let start = std::time::Instant::now();
    let (code, summary, saved) = self_test("HANG", &["--input-seconds", "1", "--seconds", "4"]);
    assert_eq!(code, 1, "{summary}");
    assert!(saved.iter().any(|n| n.starts_with("self-test-hang-")), "{saved:?}");
    assert!(start.elapsed().as_secs_f64() < 30.0, "a hang must not hold the run");
}

#[test]
fn an_abort_and_an_allocation_beyond_the_memory_limit_are_saved() {
    let (code, summary, saved) = self_test("ABORT", &[]);
    assert_eq!(code, 1, "{summary}");
    assert!(saved.iter().any(|n| n.starts_with("self-test-abort-")), "{saved:?}");
    let (code, summary, saved) = self_test("OOM", &["--memory-mib", "512"]);
    assert_eq!(code, 1, "{summary}");
    assert!(saved.iter().any(|n| n.starts_with("self-test-abort-")), "{saved:?}");
}

fn tempfile_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("owc-fuzz-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("mkdir");
    dir
}

/// A case whose table is refused is rejected with the table's message (which names the table,
/// not the case): a refusal, not a crash of the target.
#[test]
fn a_case_refused_for_its_table_is_a_rejection() {
    let text = std::fs::read_to_string(owc_fuzz::workspace().join("cases/lab_buoy.toml")).expect("read");
    let strict = text.replace("symmetry_tolerance = 0.10", "symmetry_tolerance = 0.05");
    assert_ne!(strict, text, "the fixture sets the tolerance");
    match Target::Case.run(&strict) {
        Outcome::Rejected(message) => assert!(message.contains("lab_buoy_hydro.csv"), "{message}"),
        outcome => panic!("expected a rejection, got {outcome:?}"),
    }
}
