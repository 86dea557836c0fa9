//! The hydrodynamic table format: round trip, interpolation and every load-time check.

mod common;

use std::path::Path;

use common::{synthetic_database, Rng};
use owc_core::hydro::table::{format_table, parse_table};
use owc_core::{Error, HydroDatabase};

fn origin() -> &'static Path {
    Path::new("fixture.csv")
}

fn database() -> HydroDatabase {
    synthetic_database(&mut Rng::new(11), &[1.0, 1.5, 2.25, 4.0])
}

fn load(text: &str) -> Result<HydroDatabase, Error> {
    let db = parse_table(text, origin())?;
    db.check(origin(), 0.05)?;
    Ok(db)
}

/// Asserts that loading `text` fails with an input error whose message holds every `needle`.
fn rejects(text: &str, needles: &[&str]) {
    let error = load(text).expect_err("the table must be rejected");
    assert!(error.is_input_error(), "{error}");
    let message = error.to_string();
    assert!(
        message.starts_with("fixture.csv"),
        "the message names the file: {message}"
    );
    for needle in needles {
        assert!(message.contains(needle), "`{needle}` missing from: {message}");
    }
}

#[test]
fn round_trip_is_exact() {
    let db = database();
    let text = format_table(&db);
    let back = load(&text).expect("a written table loads");
    assert_eq!(back, db);
    assert_eq!(format_table(&back), text);
}

#[test]
fn shipped_table_survives_a_round_trip() {
    let case = common::default_case();
    let text = format_table(&case.hydrodynamics);
    let back = parse_table(&text, origin()).expect("parses");
    assert_eq!(back, case.hydrodynamics);
}

#[test]
fn interpolation_is_linear_and_exact_at_table_points() {
    let db = database();
    for (k, &w) in db.omega_rad_s.iter().enumerate() {
        let c = db.coefficients_at(w).expect("inside");
        assert_eq!(c.added_mass, db.added_mass[k]);
        assert_eq!(c.excitation, db.excitation[k]);
    }
    let (w0, w1) = (db.omega_rad_s[1], db.omega_rad_s[2]);
    let t = 0.3;
    let c = db.coefficients_at(w0 + t * (w1 - w0)).expect("inside");
    let expected = &db.radiation_damping[1] * (1.0 - t) + &db.radiation_damping[2] * t;
    assert!((c.radiation_damping - expected).norm() < 1e-12);
    let x = db.excitation[1][2] * (1.0 - t) + db.excitation[2][2] * t;
    assert!((c.excitation[2] - x).norm() < 1e-12);
}

#[test]
fn outside_the_table_is_an_error_not_an_extrapolation() {
    let db = database();
    for w in [0.999, 4.001, f64::NAN] {
        assert!(
            matches!(db.coefficients_at(w), Err(Error::OutsideTable { .. })),
            "ω = {w}"
        );
    }
}

fn replace_line(text: &str, starts_with: &str, new: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.starts_with(starts_with) {
                done = true;
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn rejects_nan() {
    let text = format_table(&database());
    let bad = replace_line(&text, "added_mass,1.5,heave,heave", "added_mass,1.5,heave,heave,NaN,0");
    rejects(&bad, &["added_mass", "1.5", "NaN"]);
    let bad = replace_line(&text, "excitation,2.25,pitch", "excitation,2.25,pitch,,1.0,nan");
    rejects(&bad, &["excitation", "NaN"]);
}

#[test]
fn rejects_asymmetric_added_mass_and_damping() {
    let mut db = database();
    db.radiation_damping[2][(0, 3)] *= 1.2;
    rejects(
        &format_table(&db),
        &["radiation_damping(surge, piston)", "2.25", "symmetric"],
    );
    let mut db = database();
    db.added_mass[0][(2, 1)] += 0.2 * (db.added_mass[0][(1, 1)] * db.added_mass[0][(2, 2)]).sqrt();
    rejects(&format_table(&db), &["added_mass(heave, pitch)", "symmetric"]);
}

#[test]
fn rejects_damping_that_is_not_positive_semidefinite() {
    let mut db = database();
    db.radiation_damping[1][(1, 1)] = -1.0;
    rejects(&format_table(&db), &["radiation_damping", "positive semi-definite"]);
    // Positive diagonal, but a coupling stronger than √(B_ii B_jj) allows.
    let mut db = database();
    let b = &mut db.radiation_damping[3];
    let coupling = 1.5 * (b[(0, 0)] * b[(3, 3)]).sqrt();
    b[(0, 3)] = coupling;
    b[(3, 0)] = coupling;
    rejects(
        &format_table(&db),
        &["radiation_damping at ω = 4", "positive semi-definite"],
    );
}

#[test]
fn rejects_non_increasing_and_duplicate_frequencies() {
    let mut db = database();
    db.omega_rad_s.swap(1, 2);
    rejects(&format_table(&db), &["omega_rad_s", "strictly increasing"]);
    let text = format_table(&database());
    let duplicated = format!("{text}added_mass,1.0,surge,surge,1.0,0\n");
    rejects(&duplicated, &["duplicate entry", "added_mass"]);
}

#[test]
fn rejects_missing_entries_and_unknown_names() {
    let text = format_table(&database());
    let without: String = text
        .lines()
        .filter(|l| !l.starts_with("radiation_damping,2.25,pitch,heave"))
        .flat_map(|l| [l, "\n"])
        .collect();
    rejects(&without, &["radiation_damping(pitch, heave) at ω = 2.25", "missing"]);
    rejects(
        &replace_line(&text, "added_mass,1.0,surge,surge", "added_mass,1.0,sway,surge,1,0"),
        &["dof_i", "sway"],
    );
    rejects(
        &replace_line(&text, "added_mass,1.0,surge,surge", "added_mas,1.0,surge,surge,1,0"),
        &["quantity", "added_mas"],
    );
    rejects(
        &replace_line(&text, "added_mass,1.0,surge,surge", "added_mass,1.0,surge,surge,1,2"),
        &["imag", "real"],
    );
    rejects(
        &replace_line(&text, "added_mass,1.0,surge,surge", "added_mass,1.0,surge,surge,abc,0"),
        &["real", "abc"],
    );
}

#[test]
fn rejects_a_file_without_the_format_line_or_header() {
    rejects(
        "quantity,omega_rad_s,dof_i,dof_j,real,imag\n",
        &["line 1", "owc hydrodynamic table"],
    );
    let text = format_table(&database());
    rejects(
        &replace_line(&text, "quantity,", "quantity,omega,dof_i,dof_j,real,imag"),
        &["header"],
    );
}
