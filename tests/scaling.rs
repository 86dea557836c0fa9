//! Froude scaling (`owc scale`, PHYSICS.md §11, docs/SCALING.md): the scaled case must behave as
//! the original does, every result scaled by the exponent of its unit, and the scaled table
//! must be what the built-in solver computes at the scaled geometry.

use crate::common;

use std::path::{Path, PathBuf};

use common::{owc, workspace};

use num_complex::Complex64;
use owc_core::scaling::{self, AirVolumeRule};
use owc_core::{sweep, Case, Dof, HydroDatabase, ResponseRow};

fn case_path(name: &str) -> PathBuf {
    workspace().join("cases").join(name)
}

fn text(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `owc scale CASE --factor λ --output OUT [--air-volume rule]`, which must succeed.
fn scale(case: &Path, factor: f64, output: &Path, rule: &str) {
    let factor = format!("{factor:?}");
    let outcome = owc(&[
        "scale",
        text(case),
        "--factor",
        &factor,
        "--output",
        text(output),
        "--air-volume",
        rule,
    ]);
    assert_eq!(
        outcome.code,
        0,
        "owc scale {}: {}{}",
        case.display(),
        outcome.stdout,
        outcome.stderr
    );
}

/// A copy of the default case (its table by absolute path) with `edit` applied to the text.
fn lab_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let original = std::fs::read_to_string(case_path("lab_buoy.toml")).expect("default case");
    let table = case_path("lab_buoy_hydro.csv");
    let text = original.replace("table = \"lab_buoy_hydro.csv\"", &format!("table = {:?}", text(&table)));
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).expect("write case");
    path
}

/// The default case with the linearized chamber law: under `square` its strokes grow like λ
/// against a constant air column V0/S_w = 0.2 m, and from λ ≈ 5 its linear response fills the
/// chamber, which the isentropic law refuses (tests of the document, not of that law, use this).
fn linearized_lab(dir: &Path) -> PathBuf {
    lab_variant(dir, "lab_buoy.toml", |t| {
        set(t, "chamber_law", "chamber_law = \"linearized\"")
    })
}

/// Replaces the line starting with `start` by `line`.
fn set(text: String, start: &str, line: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with(start) {
                found = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no line starts with {start}");
    out.join("\n") + "\n"
}

/// The frequency domain only, with the chamber and PTO given.
fn frequency_domain_only(text: String, compressible: bool, pto: &str) -> String {
    let text = set(text, "time_domain = ", "time_domain = false");
    let text = set(text, "compressible = ", &format!("compressible = {compressible}"));
    let start = text.find("[pto]").expect("pto");
    let end = text[start..].find("[solve]").expect("solve") + start;
    let text = format!("{}[pto]\n{pto}\n\n{}", &text[..start], &text[end..]);
    // The orifice's fixed point to near round-off, so that similarity is tested, not Brent's stop.
    text.replace("[solve]\n", "[solve]\ndescribing_function_tolerance = 1e-14\n")
}

const LINEAR: &str = "type = \"linear_turbine\"\nconductance_m3_s_pa = 2e-4";
const ORIFICE: &str = "type = \"orifice\"\ndischarge_coefficient = 0.9\narea_m2 = 1.13354e-3";

fn relative(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

fn relative_complex(a: Complex64, b: Complex64) -> f64 {
    let scale = a.norm().max(b.norm());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).norm() / scale
    }
}

/// Largest relative gap between `scaled` and the `original` results scaled by their exponents.
fn similarity_error(original: &[ResponseRow], scaled: &[ResponseRow], lambda: f64) -> f64 {
    assert_eq!(original.len(), scaled.len());
    let mut worst: f64 = 0.0;
    for (a, b) in original.iter().zip(scaled) {
        assert_eq!(a.model, b.model);
        let mut gaps = vec![
            relative(a.omega_rad_s * lambda.powf(-0.5), b.omega_rad_s),
            relative(a.mean_power_w * lambda.powf(3.5), b.mean_power_w),
            relative(a.incident_power_w * lambda.powf(3.5), b.incident_power_w),
            relative(a.capture_width_ratio(), b.capture_width_ratio()),
            relative(a.conductance_m3_s_pa * lambda.powf(1.5), b.conductance_m3_s_pa),
            relative_complex(a.pressure_pa * lambda, b.pressure_pa),
            relative_complex(a.volume_flux_m3_s * lambda.powf(2.5), b.volume_flux_m3_s),
            relative_complex(a.relative_stroke_m * lambda, b.relative_stroke_m),
        ];
        for dof in Dof::ALL {
            let i = dof.index();
            let length = if dof.is_rotation() { 1.0 } else { lambda };
            match (a.displacement[i], b.displacement[i]) {
                (Some(x), Some(y)) => gaps.push(relative_complex(x * length, y)),
                (None, None) => {}
                _ => panic!("{dof:?} solved in one case only"),
            }
        }
        let row_worst = gaps.iter().copied().fold(0.0, f64::max);
        assert!(row_worst.is_finite(), "non-finite gap at ω = {}", a.omega_rad_s);
        worst = worst.max(row_worst);
    }
    worst
}

fn solve(path: &Path) -> Vec<ResponseRow> {
    let case = Case::from_file(path).expect("the case loads");
    sweep::frequency_domain(&case).expect("the frequency domain solves")
}

#[test]
fn an_incompressible_chamber_scales_exactly() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (label, pto) in [("linear", LINEAR), ("orifice", ORIFICE)] {
        let model = lab_variant(dir.path(), &format!("{label}.toml"), |t| {
            frequency_domain_only(t, false, pto)
        });
        let original = solve(&model);
        for lambda in [10.0, 0.37] {
            let prototype = dir.path().join(format!("{label}_{lambda}.toml"));
            scale(&model, lambda, &prototype, "square");
            let scaled = solve(&prototype);
            let error = similarity_error(&original, &scaled, lambda);
            println!("{label}, λ = {lambda}: largest relative gap from exact Froude similarity {error:.2e}");
            assert!(error < 1e-10, "{label}, λ = {lambda}: {error:e}");
            // The cube rule cannot matter without compressibility.
            let cube = dir.path().join(format!("{label}_{lambda}_cube.toml"));
            scale(&model, lambda, &cube, "cube");
            assert!(similarity_error(&original, &solve(&cube), lambda) < 1e-10);
        }
    }
}

#[test]
fn a_compressible_chamber_is_similar_with_the_square_rule_only() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lambda = 20.0;
    for (label, pto) in [("linear", LINEAR), ("orifice", ORIFICE)] {
        let model = lab_variant(dir.path(), &format!("{label}.toml"), |t| {
            frequency_domain_only(t, true, pto)
        });
        let original = solve(&model);
        let square = dir.path().join(format!("{label}_square.toml"));
        scale(&model, lambda, &square, "square");
        let error = similarity_error(&original, &solve(&square), lambda);
        println!("{label}, compressible, square: largest relative gap {error:.2e}");
        assert!(error < 1e-10, "{label} square: {error:e}");

        let cube = dir.path().join(format!("{label}_cube.toml"));
        scale(&model, lambda, &cube, "cube");
        let cube_rows = solve(&cube);
        let error = similarity_error(&original, &cube_rows, lambda);
        let cwr_gap = original
            .iter()
            .zip(&cube_rows)
            .map(|(a, b)| relative(a.capture_width_ratio(), b.capture_width_ratio()))
            .fold(0.0, f64::max);
        println!("{label}, compressible, cube: largest relative gap {error:.2e}, in CWR {cwr_gap:.2e}");
        assert!(
            cwr_gap > 1e-3,
            "{label}: the geometric air volume must change the CWR at λ = {lambda}"
        );
    }
}

/// |a − b| per entry on the scale √|a_ii a_jj| of the entry's row and column (the unit of a_ij).
fn matrix_gap(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let scale = (a[(i, i)] * a[(j, j)]).abs().sqrt().max(a[(i, j)].abs());
            if scale > 0.0 {
                worst = worst.max((a[(i, j)] - b[(i, j)]).abs() / scale);
            } else {
                assert_eq!(b[(i, j)], 0.0);
            }
        }
    }
    worst
}

fn vector_gap(a: &nalgebra::DVector<Complex64>, b: &nalgebra::DVector<Complex64>) -> f64 {
    (0..a.len()).map(|i| relative_complex(a[i], b[i])).fold(0.0, f64::max)
}

/// The largest gap between two databases (A, B, X, C and ω), each quantity on its own scale.
fn database_gap(a: &HydroDatabase, b: &HydroDatabase) -> f64 {
    assert_eq!(a.dofs, b.dofs);
    assert_eq!(a.omega_rad_s.len(), b.omega_rad_s.len());
    let mut worst = matrix_gap(&a.hydrostatic_stiffness, &b.hydrostatic_stiffness);
    for k in 0..a.omega_rad_s.len() {
        worst = worst
            .max(relative(a.omega_rad_s[k], b.omega_rad_s[k]))
            .max(matrix_gap(&a.added_mass[k], &b.added_mass[k]))
            .max(matrix_gap(&a.radiation_damping[k], &b.radiation_damping[k]))
            .max(vector_gap(&a.excitation[k], &b.excitation[k]));
        if let (Some(x), Some(y)) = (&a.excitation_towards_negative_x, &b.excitation_towards_negative_x) {
            worst = worst.max(vector_gap(&x[k], &y[k]));
        }
    }
    if let (Some(x), Some(y)) = (&a.added_mass_infinite_frequency, &b.added_mass_infinite_frequency) {
        worst = worst.max(matrix_gap(x, y));
    }
    worst
}

/// Gap between the scaled coefficients of a section case and those the solver computes for
/// the case scaled by `owc scale`.
fn section_scaling_gap(model: &Path, lambda: f64, dir: &Path) -> (f64, HydroDatabase, HydroDatabase) {
    let prototype = dir.join(format!(
        "{}_prototype.toml",
        model.file_stem().expect("stem").to_string_lossy()
    ));
    scale(model, lambda, &prototype, "square");
    let original = Case::from_file(model).expect("model");
    let scaled = Case::from_file(&prototype).expect("prototype");
    assert!(original.hydrodynamics_computed && scaled.hydrodynamics_computed);
    let expected = scaling::scale_database(&original.hydrodynamics, lambda);
    (
        database_gap(&expected, &scaled.hydrodynamics),
        original.hydrodynamics,
        scaled.hydrodynamics,
    )
}

#[test]
fn the_section_solver_at_the_scaled_geometry_gives_the_scaled_coefficients() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lambda = 4.0;
    let (gap, original, scaled) = section_scaling_gap(&case_path("two_wall_owc.toml"), lambda, dir.path());
    // The same section at a different size is not the scaled one (the comparison can fail).
    let wrong = scaling::scale_database(&original, lambda * 1.01);
    assert!(database_gap(&wrong, &scaled) > 1e-3);
    // The mesh scales exactly with the geometry (same panels, nodes × λ), yet the symmetric
    // modes (heave, piston: a net source) differ at the solver's discretization level: the 2D
    // kernel ln r gains ln λ, which cancels only in the exact problem. A finer mesh shrinks it.
    let fine_text = std::fs::read_to_string(case_path("two_wall_owc.toml"))
        .expect("case")
        .replace("[body]", "[hydrodynamics.mesh]\npanels_per_wavelength = 80\n\n[body]");
    let fine = dir.path().join("two_wall_fine.toml");
    std::fs::write(&fine, fine_text).expect("write");
    let (fine_gap, _, _) = section_scaling_gap(&fine, lambda, dir.path());
    println!(
        "two-wall section, λ = {lambda}: solver at the scaled geometry vs scaled coefficients {gap:.2e} \
         (default mesh), {fine_gap:.2e} (panels_per_wavelength = 80)"
    );
    assert!(gap < 5e-4, "{gap:e}");
    assert!(fine_gap < 0.5 * gap, "{fine_gap:e} vs {gap:e}");
}

/// Every number of `b` equals the number of `a` at the same place to `tolerance` (relative).
fn assert_documents_match(a: &toml::Value, b: &toml::Value, path: &str, tolerance: f64) {
    match (a, b) {
        (toml::Value::Table(x), toml::Value::Table(y)) => {
            let mut keys_x: Vec<&String> = x.keys().collect();
            let mut keys_y: Vec<&String> = y.keys().collect();
            keys_x.sort();
            keys_y.sort();
            assert_eq!(keys_x, keys_y, "keys of {path}");
            for (key, value) in x {
                assert_documents_match(value, &y[key], &format!("{path}.{key}"), tolerance);
            }
        }
        (toml::Value::Array(x), toml::Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "length of {path}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_documents_match(u, v, &format!("{path}[{i}]"), tolerance);
            }
        }
        (toml::Value::Float(_) | toml::Value::Integer(_), toml::Value::Float(_) | toml::Value::Integer(_)) => {
            let number = |v: &toml::Value| v.as_float().or(v.as_integer().map(|n| n as f64)).expect("number");
            let gap = relative(number(a), number(b));
            assert!(gap <= tolerance, "{path}: {a} vs {b} ({gap:e})");
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

fn document(path: &Path) -> toml::Value {
    let text = std::fs::read_to_string(path).expect("read case");
    toml::Value::Table(toml::from_str(&text).expect("toml"))
}

#[test]
fn scaling_by_lambda_then_one_over_lambda_returns_the_case_and_its_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases = tempfile::tempdir().expect("tempdir");
    let lab = linearized_lab(cases.path());
    for name in ["lab_buoy.toml", "two_wall_owc.toml", "bbdb_section.toml"] {
        for rule in ["square", "cube"] {
            let lambda = 7.3;
            let original = if name == "lab_buoy.toml" {
                lab.clone()
            } else {
                case_path(name)
            };
            let there = dir.path().join(format!("there_{rule}_{name}"));
            let back = dir.path().join(format!("back_{rule}_{name}"));
            scale(&original, lambda, &there, rule);
            scale(&there, 1.0 / lambda, &back, rule);
            let mut before = document(&original);
            let after = document(&back);
            // The table is the round-tripped copy, named after the new case.
            if let Some(table) = before.get_mut("hydrodynamics").and_then(|h| h.get_mut("table")) {
                *table = toml::Value::String(format!("back_{rule}_{}_hydro.csv", name.trim_end_matches(".toml")));
                let a = owc_core::hydro::table::read_table(&case_path("lab_buoy_hydro.csv"), 0.1).expect("table");
                let b = owc_core::hydro::table::read_table(&scaling::sibling(&back, "hydro"), 0.1).expect("table");
                let gap = database_gap(&a, &b);
                assert!(gap < 1e-12, "{name} {rule}: table round trip {gap:e}");
                assert_eq!(a.metadata.water_depth_m, Some(0.75));
                assert!(relative(b.metadata.water_depth_m.expect("depth"), 0.75) < 1e-12);
            }
            assert_documents_match(&before, &after, name, 1e-12);
        }
    }
}

#[test]
fn the_scaled_case_holds_the_documented_exponents() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lambda = 9.0;
    let there = dir.path().join("prototype.toml");
    let lab = linearized_lab(dir.path());
    scale(&lab, lambda, &there, "square");
    let a = document(&lab);
    let b = document(&there);
    let get = |d: &toml::Value, section: &str, key: &str| d[section][key].clone();
    let ratio = |section: &str, key: &str| {
        let number = |v: toml::Value| v.as_float().or(v.as_integer().map(|n| n as f64)).expect("number");
        number(get(&b, section, key)) / number(get(&a, section, key))
    };
    for (section, key, exponent) in [
        ("environment", "water_depth_m", 1.0),
        ("environment", "atmospheric_pressure_pa", 0.0),
        ("environment", "water_density_kg_m3", 0.0),
        ("waves", "height_m", 1.0),
        ("waves", "reference_width_m", 1.0),
        ("body", "mass_kg", 3.0),
        ("body", "pitch_inertia_kg_m2", 5.0),
        ("chamber", "free_surface_area_m2", 2.0),
        ("chamber", "air_volume_m3", 2.0),
        ("chamber", "water_depth_m", 1.0),
        ("chamber", "adiabatic_index", 0.0),
        ("pto", "area_m2", 2.0),
        ("pto", "discharge_coefficient", 0.0),
        ("time_domain", "steps_per_period", 0.0),
    ] {
        let r = ratio(section, key);
        assert!(relative(r, lambda.powf(exponent)) < 1e-12, "{section}.{key}: ×{r}");
    }
    let periods = |d: &toml::Value| {
        d["waves"]["periods_s"].as_array().expect("periods")[3]
            .as_float()
            .expect("T")
    };
    assert!(relative(periods(&b) / periods(&a), 3.0) < 1e-12);
    let mooring = |d: &toml::Value| d["body"]["mooring_stiffness"][0][0].as_float().expect("k");
    assert!(relative(mooring(&b) / mooring(&a), lambda * lambda) < 1e-12);
    let table_a = owc_core::hydro::table::read_table(&case_path("lab_buoy_hydro.csv"), 0.1).expect("table");
    let table_b = owc_core::hydro::table::read_table(&scaling::sibling(&there, "hydro"), 0.1).expect("table");
    let (pitch, surge, heave, piston) = (2, 0, 1, 3);
    for (label, x, y, exponent) in [
        (
            "A pitch-pitch",
            table_a.added_mass[4][(pitch, pitch)],
            table_b.added_mass[4][(pitch, pitch)],
            5.0,
        ),
        (
            "A surge-pitch",
            table_a.added_mass[4][(surge, pitch)],
            table_b.added_mass[4][(surge, pitch)],
            4.0,
        ),
        (
            "A piston-piston",
            table_a.added_mass[4][(piston, piston)],
            table_b.added_mass[4][(piston, piston)],
            3.0,
        ),
        (
            "B heave-heave",
            table_a.radiation_damping[4][(heave, heave)],
            table_b.radiation_damping[4][(heave, heave)],
            2.5,
        ),
        (
            "B pitch-pitch",
            table_a.radiation_damping[4][(pitch, pitch)],
            table_b.radiation_damping[4][(pitch, pitch)],
            4.5,
        ),
        (
            "X pitch",
            table_a.excitation[4][pitch].norm(),
            table_b.excitation[4][pitch].norm(),
            3.0,
        ),
        (
            "X piston",
            table_a.excitation[4][piston].norm(),
            table_b.excitation[4][piston].norm(),
            2.0,
        ),
        (
            "C pitch-pitch",
            table_a.hydrostatic_stiffness[(pitch, pitch)],
            table_b.hydrostatic_stiffness[(pitch, pitch)],
            4.0,
        ),
        (
            "C piston-piston",
            table_a.hydrostatic_stiffness[(piston, piston)],
            table_b.hydrostatic_stiffness[(piston, piston)],
            2.0,
        ),
        ("ω", table_a.omega_rad_s[4], table_b.omega_rad_s[4], -0.5),
    ] {
        assert!(relative(y / x, lambda.powf(exponent)) < 1e-12, "{label}: ×{}", y / x);
    }
    let header = std::fs::read_to_string(&there).expect("case");
    assert!(header.starts_with("# Generated by `owc scale` from "), "{header}");
    assert!(header.contains("λ = 9") && header.contains("`square`"));
    assert!(AirVolumeRule::default() == AirVolumeRule::Square);
}

#[test]
fn a_bad_factor_or_case_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let output = out.join("scaled.toml");
    for factor in ["0", "-2", "nan", "inf", "-inf", "x"] {
        let outcome = owc(&[
            "scale",
            text(&case_path("lab_buoy.toml")),
            "--factor",
            factor,
            "--output",
            text(&output),
        ]);
        assert_eq!(outcome.code, 2, "--factor {factor}: {}", outcome.stderr);
        assert!(outcome.stderr.contains("--factor"), "{}", outcome.stderr);
    }
    // λ so large that λ⁵ overflows: the scaled case would not pass its checks.
    let outcome = owc(&[
        "scale",
        text(&case_path("lab_buoy.toml")),
        "--factor",
        "1e70",
        "--output",
        text(&output),
    ]);
    assert_eq!(outcome.code, 2, "{}", outcome.stderr);
    assert!(outcome.stderr.contains("--factor"), "{}", outcome.stderr);
    let left: Vec<_> = std::fs::read_dir(&out).map(|d| d.collect()).unwrap_or_default();
    assert!(left.is_empty(), "left behind: {left:?}");

    let broken = lab_variant(dir.path(), "broken.toml", |t| set(t, "mass_kg", "mass_kg = -31.0"));
    let outcome = owc(&["scale", text(&broken), "--factor", "2", "--output", text(&output)]);
    assert_eq!(outcome.code, 2);
    assert!(outcome.stderr.contains("body.mass_kg"), "{}", outcome.stderr);
    assert!(!output.exists());

    // The output may not replace the case it is made from.
    let copy = lab_variant(dir.path(), "copy.toml", |t| t);
    let outcome = owc(&["scale", text(&copy), "--factor", "2", "--output", text(&copy)]);
    assert_eq!(outcome.code, 2, "{}", outcome.stderr);
    assert!(outcome.stderr.contains("--output"), "{}", outcome.stderr);
}

/// The fields serde lists for a section, from the message of an unknown-field error.
fn accepted_fields(section: &str) -> Vec<String> {
    let base = std::fs::read_to_string(case_path("two_wall_owc.toml")).expect("case");
    let text = format!("{base}\n[{section}]\nzzz_unknown = 1\n");
    // A second table header of an existing section is a TOML error, so insert into it instead.
    let text = if base.contains(&format!("[{section}]\n")) {
        base.replace(&format!("[{section}]\n"), &format!("[{section}]\nzzz_unknown = 1\n"))
    } else {
        text
    };
    let error = owc_core::case::parse_case_file(&text, Path::new("probe.toml"))
        .expect_err("unknown field")
        .to_string();
    let top = section.split('.').next().unwrap_or_default();
    if error.contains(&format!("unknown field `{top}`")) {
        // not a section of the case format (yet): nothing to check
        return Vec::new();
    }
    field_list(&error).unwrap_or_else(|| panic!("[{section}]: no field list in {error}"))
}

/// The names serde lists after "unknown field `zzz_unknown`, expected …" (`a`, `a` or `b`, one of
/// `a`, `b`, …).
fn field_list(error: &str) -> Option<Vec<String>> {
    let list = error.split("unknown field `zzz_unknown`, expected ").nth(1)?;
    let list = list.lines().next().unwrap_or_default();
    Some(list.split('`').skip(1).step_by(2).map(str::to_string).collect())
}

#[test]
fn every_field_the_case_format_accepts_has_a_scaling_rule() {
    // If this fails, a field was added to the case format: give it its rule in
    // owc_core::scaling::RULES (a registered wave input: its SCALING, beside its check) and
    // docs/SCALING.md, or `owc scale` refuses every case using it.
    let mut sections = vec![String::new()];
    sections.extend(scaling::sections().iter().map(|s| s.to_string()));
    for section in sections {
        if section.is_empty() {
            // the top level: every field is a section
            let base = std::fs::read_to_string(case_path("two_wall_owc.toml")).expect("case");
            let error = owc_core::case::parse_case_file(&format!("zzz_unknown = 1\n{base}"), Path::new("p.toml"))
                .expect_err("unknown")
                .to_string();
            let fields = field_list(&error).unwrap_or_else(|| panic!("no field list in {error}"));
            assert!(fields.len() > 5, "{fields:?}");
            for field in fields {
                assert!(
                    scaling::sections().contains(&field.as_str()),
                    "section `{field}` has no scaling rules"
                );
            }
            continue;
        }
        if section == "pto" {
            // an internally tagged enum: probe each type
            let base = std::fs::read_to_string(case_path("two_wall_owc.toml")).expect("case");
            for kind in ["linear_turbine", "orifice", "wells_turbine", "biradial_turbine"] {
                let probe = set(base.clone(), "conductance_m3_s_pa", "").replace(
                    "[pto]\ntype = \"linear_turbine\"\n",
                    &format!("[pto]\ntype = \"{kind}\"\nzzz_unknown = 1\n"),
                );
                let error = owc_core::case::parse_case_file(&probe, Path::new("p.toml"))
                    .expect_err("unknown")
                    .to_string();
                let fields = field_list(&error).unwrap_or_else(|| panic!("no field list in {error}"));
                assert!(!fields.is_empty(), "{error}");
                for field in fields {
                    assert!(
                        scaling::rule_for(&format!("pto.{field}")).is_some(),
                        "`pto.{field}` has no scaling rule"
                    );
                }
            }
            continue;
        }
        for field in accepted_fields(&section) {
            let key = format!("{section}.{field}");
            if scaling::sections().contains(&key.as_str()) {
                continue;
            }
            assert!(scaling::rule_for(&key).is_some(), "`{key}` has no scaling rule");
        }
    }
}

/// The column `name` of a CSV file written by `owc run` (empty cells as `None`).
fn csv_column(path: &Path, name: &str) -> Vec<Option<f64>> {
    let text = std::fs::read_to_string(path).expect("results");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let index = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no {name} in {path:?}"));
    lines
        .map(|l| {
            let cell = l.split(',').nth(index).expect("cell").trim();
            (!cell.is_empty()).then(|| cell.parse().unwrap_or(f64::NAN))
        })
        .collect()
}

#[test]
fn sea_states_power_matrix_and_scatter_scale_with_the_case() {
    let dir = tempfile::tempdir().expect("tempdir");
    let spectrum = dir.path().join("spectrum.csv");
    let mut rows = String::from("# a narrow bump inside the table's band\nfrequency_hz,density_m2_hz\n");
    for i in 0..=80 {
        let f = 0.45 + 0.01 * i as f64;
        rows.push_str(&format!("{f:?},{:?}\n", 2e-4 * (-((f - 0.8) / 0.08f64).powi(2)).exp()));
    }
    std::fs::write(&spectrum, rows).expect("spectrum");
    let scatter = dir.path().join("scatter.csv");
    std::fs::write(
        &scatter,
        "# synthetic, for this test\nhm0_m,te_s,occurrence\n0.02,1.2,0.1\n0.02,1.5,0.2\n0.04,1.2,0.3\n0.04,1.5,0.4\n",
    )
    .expect("scatter");
    let model = lab_variant(dir.path(), "irregular.toml", |t| {
        format!(
            "{}\n[sea_state]\nspectrum = \"file\"\nspectrum_file = {:?}\n\n[power_matrix]\nhm0_m = [0.02, 0.04]\nte_s = [1.2, 1.5]\n\n[scatter]\nfile = {:?}\n",
            frequency_domain_only(t, false, LINEAR).replace("[solve]\n", "[solve]\nallow_energy_outside_band = true\n"),
            text(&spectrum),
            text(&scatter)
        )
    });
    let lambda = 16.0;
    let prototype = dir.path().join("irregular_prototype.toml");
    scale(&model, lambda, &prototype, "square");
    let scaled_scatter = std::fs::read_to_string(scaling::sibling(&prototype, "scatter")).expect("scatter copy");
    assert!(scaled_scatter.starts_with("# synthetic, for this test\nhm0_m,te_s,occurrence\n0.32,4.8,0.1\n"));
    for (case, out) in [(&model, "model"), (&prototype, "prototype")] {
        let outcome = owc(&["run", text(case), "--output", text(&dir.path().join(out)), "--quiet"]);
        assert_eq!(outcome.code, 0, "{}", outcome.stderr);
    }
    for (file, column, exponent) in [
        ("annual_energy.csv", "mean_power_w", 3.5),
        ("annual_energy.csv", "energy_kwh_per_year", 3.5),
        ("annual_energy.csv", "hm0_m", 1.0),
        ("annual_energy.csv", "te_s", 0.5),
        ("annual_energy.csv", "occurrence", 0.0),
        ("sea_states.csv", "mean_power_w", 3.5),
        ("sea_states.csv", "achieved_hm0_m", 1.0),
        ("power_matrix.csv", "mean_power_w", 3.5),
    ] {
        let a = csv_column(&dir.path().join("model").join(file), column);
        let b = csv_column(&dir.path().join("prototype").join(file), column);
        assert_eq!(a.len(), b.len());
        assert!(!a.is_empty(), "{file}");
        for (x, y) in a.iter().zip(&b) {
            match (x, y) {
                (Some(x), Some(y)) => {
                    let gap = relative(x * lambda.powf(exponent), *y);
                    assert!(gap < 1e-10, "{file} {column}: {x} → {y} ({gap:e})");
                }
                (None, None) => {}
                _ => panic!("{file} {column}: a cell empty in one run only"),
            }
        }
    }
}

#[test]
fn the_time_domain_is_similar_with_the_linearized_chamber_only() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut gaps = Vec::new();
    // At λ = 20 the square rule's V0 (×400) is smaller than the volume the water column sweeps
    // (×8000): the isentropic chamber then has no physical state and Newton fails. λ = 4 keeps
    // V0 above it and shows the scale effect.
    for (law, lambda) in [("linearized", 20.0), ("isentropic", 4.0)] {
        let model = lab_variant(dir.path(), &format!("{law}.toml"), |t| {
            let t = frequency_domain_only(t, true, ORIFICE);
            let t = set(t, "time_domain = ", "time_domain = true");
            let t = set(t, "chamber_law = ", &format!("chamber_law = \"{law}\""));
            let t = set(t, "periods = ", "periods = 30");
            let t = set(t, "averaging_periods = ", "averaging_periods = 10");
            let t = set(t, "steps_per_period = ", "steps_per_period = 100");
            let start = t.find("periods_s = [").expect("periods");
            let end = t[start..].find(']').expect("]") + start + 1;
            format!("{}periods_s = [1.0, 1.25, 1.6]{}", &t[..start], &t[end..])
        });
        let prototype = dir.path().join(format!("{law}_prototype.toml"));
        scale(&model, lambda, &prototype, "square");
        let run = |path: &Path| {
            let case = Case::from_file(path).expect("case");
            let options = case.time_domain.expect("time domain");
            sweep::time_domain(&case, &options, &|| {}).expect("runs").rows
        };
        let gap = similarity_error(&run(&model), &run(&prototype), lambda);
        println!("time domain, {law} chamber, λ = {lambda}: largest relative gap {gap:.2e}");
        gaps.push(gap);
    }
    assert!(gaps[0] < 1e-8, "linearized: {:e}", gaps[0]);
    // p/p_atm grows like λ: the nonlinear chamber is not Froude-similar at fixed p_atm.
    assert!(gaps[1] > 5e-4, "isentropic: {:e}", gaps[1]);
}

#[test]
fn the_command_notes_what_will_not_scale() {
    let dir = tempfile::tempdir().expect("tempdir");
    let linearized = linearized_lab(dir.path());
    let notes_of = |case: &Path, factor: &str, rule: &str| {
        let output = dir.path().join(format!("buoy_{factor}_{rule}.toml"));
        let outcome = owc(&[
            "scale",
            text(case),
            "--factor",
            factor,
            "--output",
            text(&output),
            "--air-volume",
            rule,
        ]);
        assert_eq!(outcome.code, 0, "{}", outcome.stderr);
        outcome.stdout
    };
    // The buoy: S_w H = 0.0126 m³ against V0 = 0.0251 m³; under `square` the ratio grows like λ.
    let small = notes_of(&case_path("lab_buoy.toml"), "1.5", "square");
    assert!(small.contains("note: the time domain's isentropic chamber"), "{small}");
    assert!(!small.contains("below S_w·H"), "{small}");
    let large = notes_of(&linearized, "20", "square");
    assert!(
        large.contains("is below S_w·H") && large.contains("--air-volume cube"),
        "{large}"
    );
    assert!(!notes_of(&linearized, "20", "cube").contains("below S_w·H"));
    // With the isentropic law the scaled buoy's linear response fills the chamber (a stroke of
    // 0.21 m against an air column of 0.2 m), which its time domain cannot run: refused.
    let output = dir.path().join("isentropic_20.toml");
    let outcome = owc(&[
        "scale",
        text(&case_path("lab_buoy.toml")),
        "--factor",
        "20",
        "--output",
        text(&output),
    ]);
    assert_eq!(outcome.code, 2, "{}", outcome.stderr);
    assert!(
        outcome.stderr.contains("chamber.air_volume_m3")
            && outcome.stderr.contains("the water column would fill the chamber"),
        "{}",
        outcome.stderr
    );
    assert!(!output.exists());
}

/// Two catenary lines (one elastic) appended to the `[body]` of a case.
const CATENARY_LINES: &str = "
[[body.catenary]]
line_length_m = 1.23
submerged_weight_n_per_m = 1.5
fairlead_m = [-0.27, -0.30]
anchor_m = [-1.2, -0.75]

[[body.catenary]]
line_length_m = 1.23
submerged_weight_n_per_m = 1.5
fairlead_m = [0.27, -0.30]
anchor_m = [1.15, -0.75]
axial_stiffness_n = 5e4
";

#[test]
fn catenary_lines_scale_with_the_case_and_so_does_their_stiffness() {
    let dir = tempfile::tempdir().expect("tempdir");
    let original = lab_variant(dir.path(), "moored.toml", |t| {
        t.replace("\n[chamber]", &format!("{CATENARY_LINES}\n[chamber]"))
    });
    let scaled = dir.path().join("moored_x4.toml");
    let lambda: f64 = 4.0;
    scale(&original, lambda, &scaled, "square");
    let mooring = |path: &Path| {
        owc_core::CheckedCase::from_file(path)
            .expect("checks")
            .settings
            .catenary
            .expect("lines")
            .linearization
    };
    let (a, b) = (mooring(&original), mooring(&scaled));
    assert!(((b.mean_surge_offset_m / a.mean_surge_offset_m) - lambda).abs() < 1e-9 * lambda);
    for i in 0..3 {
        for j in 0..3 {
            let body = [Dof::Surge, Dof::Heave, Dof::Pitch];
            let exponent = scaling::stiffness_unit(body[i], body[j]).froude_exponent();
            let (ka, kb) = (a.stiffness[(i, j)], b.stiffness[(i, j)]);
            let expected = ka * lambda.powf(exponent);
            // Entries that vanish by symmetry are rounding-sized: compare against the largest.
            let scale = b.stiffness.abs().max();
            assert!((kb - expected).abs() < 1e-9 * scale, "K[{i}][{j}]: {kb} vs {expected}");
        }
    }
    for (la, lb) in a.lines.iter().zip(&b.lines) {
        let ratio = lb.fairlead_tension_n / la.fairlead_tension_n;
        assert!((ratio - lambda.powi(3)).abs() < 1e-9 * ratio, "tension ratio {ratio}");
    }
}

#[test]
fn a_factor_that_overflows_a_scaled_value_names_the_key() {
    // Before: λ = 1e300 was refused by the checks of the scaled table, naming a line of a
    // staging file (`.owc-scale-<pid>/scaled_hydro.csv`) instead of the case's key.
    let dir = tempfile::tempdir().expect("tempdir");
    let output = dir.path().join("out").join("scaled.toml");
    let case = case_path("lab_buoy.toml");
    let outcome = owc(&["scale", text(&case), "--factor", "1e300", "--output", text(&output)]);
    assert_eq!(outcome.code, 2, "{}", outcome.stderr);
    assert!(
        outcome
            .stderr
            .contains(&format!("{}: field `body.mass_kg`", case.display()))
            && outcome.stderr.contains("is not a finite 64-bit float"),
        "{}",
        outcome.stderr
    );
    assert!(!outcome.stderr.contains(".owc-scale-"), "{}", outcome.stderr);
    assert!(!output.exists());
}
