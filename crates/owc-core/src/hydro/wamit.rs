//! WAMIT numeric output: `.1` (added mass and damping), `.3` or `.2` (excitation, diffraction or
//! Haskind), `.hst` (hydrostatics) and the header of the `.out` report (gravity, ULEN, depth);
//! and a writer of the same files (docs/HYDRO_FORMATS.md).
//!
//! WAMIT writes nondimensional values (WAMIT User Manual v7.4, §4.1–4.3 and Chapter 3): with ρ, g,
//! the length scale L = ULEN and unit wave amplitude,
//! - A_ij = Ā_ij ρ L^k, B_ij = B̄_ij ρ L^k ω, k = 3 (both modes translational), 4 (one
//!   rotational), 5 (both rotational);
//! - X_i = X̄_i ρ g L^m, m = 2 (translational), 3 (rotational);
//! - C_ij = C̄_ij ρ g L^k, k = 2, 3, 4 (one less than for A: C_33 is N/m = ρ g L²).
//!
//! Modes 4, 5, 6 (roll, pitch, yaw) are rotational; generalized modes (≥ 7, Chapter 9) are
//! normalized as translational modes, their displacement (u_j, v_j, w_j) carrying the unit of
//! length; for several bodies the rotational modes are named in [`WamitOptions::rotational_modes`].
//! Rows with PER = −1 are the ω = 0 limit (their added mass is read and checked, then dropped with a
//! note: owc has no use for it) and PER = 0 the ω = ∞ limit (A∞); WAMIT's time factor is e^{+iωt},
//! owc's.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::modes::{
    check_size, excerpt, line_error, mode_field, normalized_heading_deg, number_field, numbered_lines,
    sane_coefficient, starts_with_number, HeadingExcitation, ModeTable,
};
use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Number, Result};

/// Accepted length scales ULEN, m: a millimetre-scale laboratory model to a structure 10 km
/// long; values are re-dimensionalized by up to ULEN⁵, which stays meaningful within it.
pub const LENGTH_SCALE_RANGE_M: (f64, f64) = (1e-3, 1e4);

/// What the first column of `.1`, `.2` and `.3` holds (WAMIT's IPEROUT).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FirstColumn {
    /// IPEROUT = 1 (WAMIT's default): the wave period, s.
    Period,
    /// IPEROUT = 2: the frequency ω, rad/s.
    Frequency,
    /// IPEROUT = 3: the infinite-depth wavenumber K L = ω² L / g, nondimensional.
    InfiniteDepthWavenumber,
    /// IPEROUT = 4: the finite-depth wavenumber k L (ω² = g k tanh kh), nondimensional.
    FiniteDepthWavenumber,
}

impl FirstColumn {
    /// From WAMIT's IPEROUT code.
    pub fn from_iperout(code: u64) -> Option<FirstColumn> {
        match code {
            1 => Some(FirstColumn::Period),
            2 => Some(FirstColumn::Frequency),
            3 => Some(FirstColumn::InfiniteDepthWavenumber),
            4 => Some(FirstColumn::FiniteDepthWavenumber),
            _ => None,
        }
    }
}

/// How to read a set of WAMIT files.
#[derive(Debug, Clone, PartialEq)]
pub struct WamitOptions {
    /// ULEN, m; `None`: from the `.out` file (an error if there is none).
    pub length_scale_m: Option<f64>,
    /// Water density ρ used to re-dimensionalize, kg/m³.
    pub water_density_kg_m3: f64,
    /// Gravity g used to re-dimensionalize, m/s².
    pub gravity_m_s2: f64,
    /// Water depth, m (for IPEROUT = 4; `f64::INFINITY` for deep water).
    pub water_depth_m: f64,
    /// What the first column holds.
    pub first_column: FirstColumn,
    /// The rotational modes (default 4, 5, 6; for several bodies list each body's).
    pub rotational_modes: Vec<usize>,
}

impl WamitOptions {
    /// Period in the first column, modes 4–6 rotational, ULEN from the `.out`.
    pub fn new(water_density_kg_m3: f64, gravity_m_s2: f64, water_depth_m: f64) -> WamitOptions {
        WamitOptions {
            length_scale_m: None,
            water_density_kg_m3,
            gravity_m_s2,
            water_depth_m,
            first_column: FirstColumn::Period,
            rotational_modes: vec![4, 5, 6],
        }
    }
}

/// The files of one WAMIT run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WamitFiles {
    /// `.1`: added mass and damping.
    pub radiation: PathBuf,
    /// `.3` (diffraction) or `.2` (Haskind): excitation.
    pub excitation: PathBuf,
    /// `.hst`, if there is one.
    pub hydrostatics: Option<PathBuf>,
    /// `.out`, if there is one (for gravity, ULEN and depth).
    pub report: Option<PathBuf>,
}

impl WamitFiles {
    /// The files of a stem (`runs/buoy` → `runs/buoy.1`, `.3` or else `.2`, `.hst` and `.out` if
    /// they exist). A stem given with one of these extensions is taken without it.
    pub fn from_stem(stem: &Path) -> WamitFiles {
        let stem = match stem.extension().and_then(|e| e.to_str()) {
            Some("1" | "2" | "3" | "hst" | "out") => stem.with_extension(""),
            _ => stem.to_path_buf(),
        };
        let with = |ext: &str| {
            let mut s = stem.clone().into_os_string();
            s.push(".");
            s.push(ext);
            PathBuf::from(s)
        };
        let excitation = if !with("3").exists() && with("2").exists() {
            with("2")
        } else {
            with("3")
        };
        WamitFiles {
            radiation: with("1"),
            excitation,
            hydrostatics: Some(with("hst")).filter(|p| p.exists()),
            report: Some(with("out")).filter(|p| p.exists()),
        }
    }
}

/// What the header of a `.out` report says.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReportHeader {
    /// `Gravity:`, m/s² (in WAMIT's length unit, metres assumed).
    pub gravity_m_s2: Option<f64>,
    /// `Length scale:` (ULEN), m.
    pub length_scale_m: Option<f64>,
    /// `Water depth:`, m; `Some(INFINITY)` for `infinite`.
    pub water_depth_m: Option<f64>,
}

/// The number after `label` on a line, if any (`infinite` reads as +∞).
fn value_after(line: &str, label: &str) -> Option<f64> {
    let rest = &line[line.find(label)? + label.len()..];
    let token = rest.split_whitespace().next()?;
    if token.eq_ignore_ascii_case("infinite") {
        return Some(f64::INFINITY);
    }
    super::modes::parse_fortran_number(token)
}

/// Reads gravity, ULEN and depth from a `.out` report (the first of each).
pub fn parse_report_header(text: &str) -> ReportHeader {
    let mut header = ReportHeader::default();
    for (_, line) in numbered_lines(text) {
        if header.gravity_m_s2.is_none() {
            header.gravity_m_s2 = value_after(line, "Gravity:").filter(|g| g.is_finite() && *g > 0.0);
        }
        if header.length_scale_m.is_none() {
            header.length_scale_m = value_after(line, "Length scale:").filter(|l| l.is_finite() && *l > 0.0);
        }
        if header.water_depth_m.is_none() {
            header.water_depth_m = value_after(line, "Water depth:").filter(|h| *h > 0.0);
        }
    }
    header
}

/// A frequency of a row: a finite ω > 0, or one of the two limits.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RowFrequency {
    /// PER = −1: ω = 0.
    Zero,
    /// PER = 0: ω = ∞.
    Infinite,
    /// ω, rad/s.
    Finite(f64),
}

/// Converts the first column to a frequency; `None` for a value that is no frequency.
fn row_frequency(value: f64, options: &WamitOptions, length_m: f64) -> Option<RowFrequency> {
    // The limits keep WAMIT's period codes whatever IPEROUT says (manual §3.9, §4.2).
    if value == -1.0 {
        return Some(RowFrequency::Zero);
    }
    if value == 0.0 {
        return Some(RowFrequency::Infinite);
    }
    if value <= 0.0 {
        return None;
    }
    let g = options.gravity_m_s2;
    let omega = match options.first_column {
        FirstColumn::Period => 2.0 * PI / value,
        FirstColumn::Frequency => value,
        FirstColumn::InfiniteDepthWavenumber => (value * g / length_m).sqrt(),
        FirstColumn::FiniteDepthWavenumber => {
            let k = value / length_m;
            if options.water_depth_m.is_finite() {
                (g * k * (k * options.water_depth_m).tanh()).sqrt()
            } else {
                (g * k).sqrt()
            }
        }
    };
    (omega.is_finite() && omega > 0.0).then_some(RowFrequency::Finite(omega))
}

/// The data rows of a file: (line, fields), skipping blank lines and header lines before the first
/// row. A non-numeric line after the first row is an error.
fn data_rows<'a>(text: &'a str, origin: &Path) -> Result<Vec<(usize, Vec<&'a str>)>> {
    let mut rows = Vec::new();
    for (line, content) in numbered_lines(text) {
        if content.trim().is_empty() {
            continue;
        }
        if !starts_with_number(content) {
            if rows.is_empty() {
                continue; // header line
            }
            return Err(line_error(
                origin,
                line,
                format!(
                    "`{}` is not a data row (header lines may appear only before the first row)",
                    excerpt(content.trim())
                ),
            ));
        }
        rows.push((line, content.split_whitespace().collect()));
    }
    Ok(rows)
}

fn column_count_error(origin: &Path, line: usize, found: usize, expected: &str) -> Error {
    line_error(origin, line, format!("{found} columns, expected {expected}"))
}

/// Nondimensional power of L for A, B (k) of a mode pair; X and C use one less.
fn length_power(options: &WamitOptions, i: usize, j: usize) -> i32 {
    let rotational = |m: usize| i32::from(options.rotational_modes.contains(&m));
    3 + rotational(i) + rotational(j)
}

/// Reads a WAMIT run into a table over its modes, in SI units.
pub fn read_wamit(files: &WamitFiles, options: &WamitOptions) -> Result<ModeTable> {
    let read = |path: &Path| {
        std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })
    };
    let header = match &files.report {
        Some(path) => parse_report_header(&read(path)?),
        None => ReportHeader::default(),
    };
    if !files.radiation.exists() {
        if let Some(report) = &files.report {
            // Only the report was kept: read its tables.
            let text = read(report)?;
            let tables = report_tables(&text, report)?;
            return parse_wamit(
                &WamitText {
                    radiation: (&tables.radiation, report),
                    excitation: (&tables.excitation, report),
                    hydrostatics: files
                        .hydrostatics
                        .as_deref()
                        .map(read)
                        .transpose()?
                        .as_deref()
                        .zip(files.hydrostatics.as_deref())
                        .or(tables.hydrostatics.as_deref().map(|h| (h, report.as_path()))),
                    header,
                    report: Some(report),
                },
                options,
            );
        }
    }
    let radiation = read(&files.radiation)?;
    let excitation = read(&files.excitation)?;
    let hydrostatics = files.hydrostatics.as_deref().map(read).transpose()?;
    parse_wamit(
        &WamitText {
            radiation: (&radiation, &files.radiation),
            excitation: (&excitation, &files.excitation),
            hydrostatics: hydrostatics.as_deref().zip(files.hydrostatics.as_deref()),
            header,
            report: files.report.as_deref(),
        },
        options,
    )
}

/// The tables of a `.out` report rewritten as `.1`, `.3` and `.hst` texts, each `.1`/`.3` row on
/// the line of the report it came from (other lines blank), so that messages name report lines.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportTables {
    /// `PER I J A [B]` rows from the `ADDED-MASS AND DAMPING COEFFICIENTS` tables and, for the
    /// ω = 0 and ω = ∞ blocks, the `ADDED-MASS COEFFICIENTS` tables.
    pub radiation: String,
    /// `PER β I Mod Pha Re Im` rows from the `DIFFRACTION EXCITING FORCES AND MOMENTS` tables
    /// (the Haskind tables if the report has no diffraction ones).
    pub excitation: String,
    /// `I J C` rows from the `Hydrostatic and gravitational restoring coefficients` lines (rigid
    /// modes 3–6 of the first body only), if the report has them.
    pub hydrostatics: Option<String>,
}

/// True for the title of a radiation table in a `.out` report: `ADDED-MASS AND DAMPING
/// COEFFICIENTS` above a finite period's rows, `ADDED-MASS COEFFICIENTS` above the rows of the
/// `Wave period = infinite` (ω = 0) and `zero` (ω = ∞) blocks, which hold A alone.
fn is_radiation_title(line: &str) -> bool {
    let title = line.trim();
    title == "ADDED-MASS AND DAMPING COEFFICIENTS" || title == "ADDED-MASS COEFFICIENTS"
}

/// Reads the coefficient tables of a WAMIT `.out` report (see [`ReportTables`]); `origin` names
/// the report in messages.
pub fn report_tables(text: &str, origin: &Path) -> Result<ReportTables> {
    let lines: Vec<&str> = numbered_lines(text).map(|(_, l)| l).collect();
    let excitation_title = if lines
        .iter()
        .any(|l| l.contains("DIFFRACTION EXCITING FORCES AND MOMENTS"))
    {
        "DIFFRACTION EXCITING FORCES AND MOMENTS"
    } else {
        "HASKIND EXCITING FORCES AND MOMENTS"
    };
    #[derive(PartialEq)]
    enum Section {
        None,
        Radiation,
        Excitation,
    }
    let mut radiation = vec![String::new(); lines.len()];
    let mut excitation = vec![String::new(); lines.len()];
    let mut hydrostatics: Vec<String> = Vec::new();
    let mut period: Option<String> = None;
    let mut heading: Option<String> = None;
    let mut section = Section::None;
    for (k, line) in lines.iter().enumerate() {
        if line.contains("Wave period = infinite") {
            period = Some("-1".into());
        } else if line.contains("Wave period = zero") {
            period = Some("0".into());
        } else if let Some(at) = line.find("Wave period (sec)") {
            let token = line[at..]
                .split_once('=')
                .and_then(|(_, rest)| rest.split_whitespace().next())
                .unwrap_or_default();
            if super::modes::parse_fortran_number(token).is_none() {
                return Err(line_error(
                    origin,
                    k + 1,
                    format!(
                        "`Wave period (sec) =` must be followed by a number, got `{}`",
                        excerpt(token)
                    ),
                ));
            }
            period = Some(token.to_string());
        }
        if is_radiation_title(line) {
            section = Section::Radiation;
            continue;
        }
        if line.contains(excitation_title) {
            section = Section::Excitation;
            heading = None;
            continue;
        }
        if line.contains("****")
            || line.contains("FORCES")
            || line.contains("OPERATORS")
            || line.contains("COEFFICIENTS")
        {
            section = Section::None;
        }
        if let Some(at) = line.find("Wave Heading (deg)") {
            heading = line[at..]
                .split_once(':')
                .and_then(|(_, rest)| rest.split_whitespace().next())
                .map(str::to_string);
            continue;
        }
        if let Some((label, values)) = line.split_once(':') {
            let label = label.trim();
            let pairs: &[(usize, usize)] = match label {
                "C(3,3),C(3,4),C(3,5)" => &[(3, 3), (3, 4), (3, 5)],
                "C(4,4),C(4,5),C(4,6)" => &[(4, 4), (4, 5), (4, 6)],
                "C(5,5),C(5,6)" => &[(5, 5), (5, 6)],
                _ => &[],
            };
            for (&(i, j), value) in pairs.iter().zip(values.split_whitespace()) {
                hydrostatics.push(format!("{i} {j} {value}"));
                if i != j {
                    hydrostatics.push(format!("{j} {i} {value}"));
                }
            }
        }
        if !starts_with_number(line) {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        match (&section, &period) {
            (Section::Radiation, Some(per)) => radiation[k] = format!("{per} {}", fields.join(" ")),
            (Section::Excitation, Some(per)) => {
                let beta = heading.clone().unwrap_or_else(|| "?".into());
                excitation[k] = match fields.as_slice() {
                    [mode, modulus, phase] => {
                        let (m, p) = (
                            super::modes::parse_fortran_number(modulus),
                            super::modes::parse_fortran_number(phase),
                        );
                        match (m, p) {
                            (Some(m), Some(p)) => {
                                let v = Complex64::from_polar(m, p.to_radians());
                                format!("{per} {beta} {mode} {modulus} {phase} {:e} {:e}", v.re, v.im)
                            }
                            _ => format!("{per} {beta} {mode} {modulus} {phase} ? ?"),
                        }
                    }
                    // A malformed row keeps its fields, so that the reader names it.
                    _ => format!("{per} {beta} {}", fields.join(" ")),
                };
            }
            _ => {}
        }
    }
    Ok(ReportTables {
        radiation: radiation.join("\n"),
        excitation: excitation.join("\n"),
        hydrostatics: (!hydrostatics.is_empty()).then(|| hydrostatics.join("\n")),
    })
}

/// The texts of a WAMIT run, each with the path that names it in messages.
#[derive(Debug, Clone, Copy)]
pub struct WamitText<'a> {
    /// `.1` text and path.
    pub radiation: (&'a str, &'a Path),
    /// `.3` or `.2` text and path.
    pub excitation: (&'a str, &'a Path),
    /// `.hst` text and path.
    pub hydrostatics: Option<(&'a str, &'a Path)>,
    /// What the `.out` header says.
    pub header: ReportHeader,
    /// The `.out` path, if any (for messages).
    pub report: Option<&'a Path>,
}

/// Parses the texts of a WAMIT run (see [`read_wamit`]).
pub fn parse_wamit(text: &WamitText<'_>, options: &WamitOptions) -> Result<ModeTable> {
    let (radiation_text, radiation_path) = text.radiation;
    // ULEN from the case, else from the .out report: named as the file that gives it.
    let (length_m, length_origin) = match (options.length_scale_m, text.header.length_scale_m) {
        (Some(l), _) => (l, radiation_path),
        (None, Some(l)) => (l, text.report.unwrap_or(radiation_path)),
        (None, None) => {
            return Err(Error::invalid(
                radiation_path,
                "length_scale_m",
                "WAMIT's length scale ULEN is unknown: give `hydrodynamics.length_scale_m` or keep the run's .out file beside the .1".to_string(),
            ))
        }
    };
    let (shortest, longest) = LENGTH_SCALE_RANGE_M;
    if !(length_m.is_finite() && (shortest..=longest).contains(&length_m)) {
        return Err(Error::invalid(
            length_origin,
            "length_scale_m",
            format!(
                "ULEN must lie in [{}, {}] m (a millimetre model to a 10 km structure), got {}",
                Number(shortest),
                Number(longest),
                Number(length_m)
            ),
        ));
    }
    let scaled_by = |what: &str| format!(" (the file's value times {what}, ULEN = {} m)", Number(length_m));
    let rho = options.water_density_kg_m3;
    let g = options.gravity_m_s2;

    // .1: PER I J Ā B̄ (PER = −1 or 0: PER I J Ā).
    let rows = data_rows(radiation_text, radiation_path)?;
    let mut modes: Vec<usize> = Vec::new();
    let mut frequencies: Vec<f64> = Vec::new();
    struct RadiationRow {
        line: usize,
        frequency: RowFrequency,
        i: usize,
        j: usize,
        a: f64,
        b: f64,
    }
    let mut parsed = Vec::with_capacity(rows.len());
    for (line, fields) in &rows {
        let line = *line;
        let value = number_field(radiation_path, line, fields, 0, "PER")?;
        let frequency = row_frequency(value, options, length_m).ok_or_else(|| {
            line_error(
                radiation_path,
                line,
                format!(
                    "column 1 (PER): {} is neither a frequency nor one of the limits −1 (ω = 0) and 0 (ω = ∞)",
                    Number(value)
                ),
            )
        })?;
        let limit = !matches!(frequency, RowFrequency::Finite(_));
        if !(fields.len() == 5 || (limit && fields.len() == 4)) {
            return Err(column_count_error(
                radiation_path,
                line,
                fields.len(),
                if limit {
                    "4 (PER I J A) or 5 on a PER = −1 or 0 row"
                } else {
                    "5 (PER I J A B)"
                },
            ));
        }
        let i = mode_field(radiation_path, line, fields, 1, "I")?;
        let j = mode_field(radiation_path, line, fields, 2, "J")?;
        let a = number_field(radiation_path, line, fields, 3, "A")?;
        let b = if limit {
            0.0
        } else {
            number_field(radiation_path, line, fields, 4, "B")?
        };
        for m in [i, j] {
            if let Err(k) = modes.binary_search(&m) {
                modes.insert(k, m);
            }
        }
        if let RowFrequency::Finite(w) = frequency {
            if !frequencies.contains(&w) {
                frequencies.push(w);
            }
        }
        parsed.push(RadiationRow {
            line,
            frequency,
            i,
            j,
            a,
            b,
        });
    }
    if parsed.is_empty() {
        return Err(Error::Parse {
            file: radiation_path.to_path_buf(),
            message: "no data rows (PER I J A B)".into(),
        });
    }
    frequencies.sort_by(f64::total_cmp);
    if frequencies.is_empty() {
        return Err(Error::Parse {
            file: radiation_path.to_path_buf(),
            message: "no row at a finite, non-zero frequency (only the PER = −1 and 0 limits)".into(),
        });
    }
    check_size(radiation_path, modes.len(), frequencies.len() + 1)?;
    let n = modes.len();
    let nw = frequencies.len();
    let index_of = |m: usize| modes.binary_search(&m).unwrap_or(0);
    let frequency_index = |w: f64| frequencies.binary_search_by(|v| v.total_cmp(&w)).unwrap_or(0);
    let mut added_mass = vec![DMatrix::<Option<f64>>::from_element(n, n, None); nw];
    let mut radiation_damping = added_mass.clone();
    let mut infinite: Option<DMatrix<Option<f64>>> = None;
    let mut zero_frequency_rows = 0_usize;
    let mut seen: BTreeMap<(u64, usize, usize), (usize, f64)> = BTreeMap::new();
    for row in &parsed {
        let key = match row.frequency {
            RowFrequency::Zero => u64::MAX,
            RowFrequency::Infinite => u64::MAX - 1,
            RowFrequency::Finite(w) => w.to_bits(),
        };
        if let Some(&(first, a)) = seen.get(&(key, row.i, row.j)) {
            // WAMIT repeats the ω = 0 block when the run lists PER = −1 twice (WEC-Sim's
            // moonpool report has two identical ones): a repeat of the same value is no conflict.
            if !matches!(row.frequency, RowFrequency::Finite(_)) && a == row.a {
                continue;
            }
            return Err(line_error(
                radiation_path,
                row.line,
                format!(
                    "modes ({}, {}) at this frequency were already given on line {first}",
                    row.i, row.j
                ),
            ));
        }
        seen.insert((key, row.i, row.j), (row.line, row.a));
        let k = length_power(options, row.i, row.j);
        let scale = rho * length_m.powi(k);
        let omega = match row.frequency {
            RowFrequency::Finite(w) => w,
            _ => 1.0,
        };
        let modes = format!("({}, {})", row.i, row.j);
        let a = sane_coefficient(
            radiation_path,
            row.line,
            &format!("column 4: the added mass A{modes}"),
            row.a * scale,
            &scaled_by(&format!("ρ ULEN^{k}")),
        )?;
        let b = sane_coefficient(
            radiation_path,
            row.line,
            &format!("column 5: the radiation damping B{modes}"),
            row.b * scale * omega,
            &scaled_by(&format!("ρ ULEN^{k} ω")),
        )?;
        let (ii, jj) = (index_of(row.i), index_of(row.j));
        match row.frequency {
            RowFrequency::Zero => zero_frequency_rows += 1,
            RowFrequency::Infinite => {
                infinite.get_or_insert_with(|| DMatrix::from_element(n, n, None))[(ii, jj)] = Some(a);
            }
            RowFrequency::Finite(w) => {
                let f = frequency_index(w);
                added_mass[f][(ii, jj)] = Some(a);
                radiation_damping[f][(ii, jj)] = Some(b);
            }
        }
    }

    // .3 / .2: PER BETA I |X| arg X Re Im.
    let (excitation_text, excitation_path) = text.excitation;
    let mut headings: Vec<HeadingExcitation> = Vec::new();
    let mut covered = vec![false; nw];
    let mut seen: BTreeMap<(usize, u64, usize), usize> = BTreeMap::new();
    for (line, fields) in data_rows(excitation_text, excitation_path)? {
        if fields.len() != 7 {
            return Err(column_count_error(
                excitation_path,
                line,
                fields.len(),
                "7 (PER BETA I Mod Pha Re Im)",
            ));
        }
        let value = number_field(excitation_path, line, &fields, 0, "PER")?;
        let frequency = row_frequency(value, options, length_m).ok_or_else(|| {
            line_error(
                excitation_path,
                line,
                format!("column 1 (PER): {} is not a frequency", Number(value)),
            )
        })?;
        let RowFrequency::Finite(w) = frequency else {
            continue; // no excitation at the limits
        };
        let beta = normalized_heading_deg(number_field(excitation_path, line, &fields, 1, "BETA")?);
        let mode = mode_field(excitation_path, line, &fields, 2, "I")?;
        let re = number_field(excitation_path, line, &fields, 5, "Re")?;
        let im = number_field(excitation_path, line, &fields, 6, "Im")?;
        for (column, name) in [(3, "Mod"), (4, "Pha")] {
            number_field(excitation_path, line, &fields, column, name)?;
        }
        let f = frequencies
            .iter()
            .position(|&v| ((v - w) / v).abs() <= 1e-6)
            .ok_or_else(|| {
                line_error(
                    excitation_path,
                    line,
                    format!(
                        "ω = {} rad/s (column 1 = {}) is not among the frequencies of {}: the two files must hold the same frequencies",
                        Number::significant(w, 6),
                        Number(value),
                        radiation_path.display()
                    ),
                )
            })?;
        let m = modes.binary_search(&mode).map_err(|_| {
            line_error(
                excitation_path,
                line,
                format!(
                    "mode {mode} is not a mode of {} (its modes are {})",
                    radiation_path.display(),
                    modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        let h = match headings.iter().position(|h| h.heading_deg == beta) {
            Some(h) => h,
            None => {
                check_size(excitation_path, n, nw * (headings.len() + 1))?;
                headings.push(HeadingExcitation {
                    heading_deg: beta,
                    values: vec![vec![None; n]; nw],
                });
                headings.len() - 1
            }
        };
        if let Some(first) = seen.insert((f, beta.to_bits(), mode), line) {
            return Err(line_error(
                excitation_path,
                line,
                format!("mode {mode} at this frequency and heading was already given on line {first}"),
            ));
        }
        let power = 2 + i32::from(options.rotational_modes.contains(&mode));
        let value = Complex64::new(re, im) * (rho * g * length_m.powi(power));
        for (column, part) in [(6, value.re), (7, value.im)] {
            sane_coefficient(
                excitation_path,
                line,
                &format!("column {column}: the excitation X{mode}"),
                part,
                &scaled_by(&format!("ρ g ULEN^{power}")),
            )?;
        }
        headings[h].values[f][m] = Some(value);
        covered[f] = true;
    }
    if headings.is_empty() {
        return Err(Error::Parse {
            file: excitation_path.to_path_buf(),
            message: "no data rows (PER BETA I Mod Pha Re Im)".into(),
        });
    }
    if let Some(f) = covered.iter().position(|c| !c) {
        return Err(Error::invalid(
            excitation_path,
            "excitation",
            format!(
                "no row at ω = {} rad/s (period {} s), a frequency of {}: the two files must hold the same frequencies",
                Number::significant(frequencies[f], 6),
                Number::significant(2.0 * PI / frequencies[f], 6),
                radiation_path.display()
            ),
        ));
    }
    headings.sort_by(|a, b| a.heading_deg.total_cmp(&b.heading_deg));

    // .hst: I J C̄.
    let hydrostatic_stiffness = match text.hydrostatics {
        None => None,
        Some((hst_text, hst_path)) => {
            let mut c = DMatrix::zeros(n, n);
            let mut seen: BTreeMap<(usize, usize), usize> = BTreeMap::new();
            for (line, fields) in data_rows(hst_text, hst_path)? {
                if fields.len() != 3 {
                    return Err(column_count_error(hst_path, line, fields.len(), "3 (I J C)"));
                }
                let i = mode_field(hst_path, line, &fields, 0, "I")?;
                let j = mode_field(hst_path, line, &fields, 1, "J")?;
                let value = number_field(hst_path, line, &fields, 2, "C")?;
                if let Some(first) = seen.insert((i, j), line) {
                    return Err(line_error(
                        hst_path,
                        line,
                        format!("modes ({i}, {j}) were already given on line {first}"),
                    ));
                }
                let (Ok(ii), Ok(jj)) = (modes.binary_search(&i), modes.binary_search(&j)) else {
                    if value == 0.0 {
                        continue; // a zero row for a mode the run did not radiate (e.g. sway)
                    }
                    return Err(line_error(
                        hst_path,
                        line,
                        format!(
                            "modes ({i}, {j}): not modes of {} (its modes are {})",
                            radiation_path.display(),
                            modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
                        ),
                    ));
                };
                let power = length_power(options, i, j) - 1;
                c[(ii, jj)] = sane_coefficient(
                    hst_path,
                    line,
                    &format!("column 3: the hydrostatic stiffness C({i}, {j})"),
                    value * rho * g * length_m.powi(power),
                    &scaled_by(&format!("ρ g ULEN^{power}")),
                )?;
            }
            Some(c)
        }
    };

    let mut metadata = TableMetadata {
        water_depth_m: text.header.water_depth_m.filter(|h| h.is_finite()),
        water_density_kg_m3: None,
        gravity_m_s2: text.header.gravity_m_s2,
        notes: vec![(
            "source".into(),
            format!(
                "WAMIT {} (ULEN = {} m{})",
                radiation_path.display(),
                Number(length_m),
                match (options.length_scale_m, text.report) {
                    (Some(_), _) => ", from the case".to_string(),
                    (None, Some(out)) => format!(", from {}", out.display()),
                    (None, None) => String::new(),
                }
            ),
        )],
    };
    if zero_frequency_rows > 0 {
        metadata.notes.push((
            "added_mass_zero_frequency".into(),
            format!("{zero_frequency_rows} PER = −1 (ω = 0) rows read and checked, not kept (owc uses A(ω) in its band and A∞)"),
        ));
    }
    if let Some(a) = &infinite {
        metadata.notes.push((
            "added_mass_infinite_frequency".into(),
            format!(
                "{} PER = 0 (ω = ∞) entries, kept as A∞",
                a.iter().filter(|v| v.is_some()).count()
            ),
        ));
    }
    if text.header.water_depth_m == Some(f64::INFINITY) {
        metadata
            .notes
            .push(("water_depth".into(), "infinite (WAMIT .out)".into()));
    }
    Ok(ModeTable {
        modes,
        omega_rad_s: frequencies,
        added_mass,
        radiation_damping,
        excitation: headings,
        hydrostatic_stiffness,
        added_mass_infinite_frequency: infinite,
        metadata,
        absent_off_diagonal_is_zero: true,
        excitation_file: Some(excitation_path.to_path_buf()),
    })
}

/// owc's DOFs as WAMIT modes when writing: surge 1, heave 3, pitch 5, piston 7 (a generalized
/// mode).
pub fn wamit_mode(dof: Dof) -> usize {
    match dof {
        Dof::Surge => 1,
        Dof::Heave => 3,
        Dof::Pitch => 5,
        Dof::Piston => 7,
    }
}

/// The texts of a WAMIT run written by owc.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WamitOutput {
    /// `.1`.
    pub radiation: String,
    /// `.3`.
    pub excitation: String,
    /// `.hst`.
    pub hydrostatics: String,
    /// `.out`: the header BEMIO reads (gravity, ULEN, depth) and the coefficient tables.
    pub report: String,
    /// `.cfg`: the configuration lines BEMIO reads (`NEWMDS`: the piston as a generalized mode).
    pub configuration: String,
    /// `.mmx`: the external force matrices BEMIO reads for generalized modes ([`format_mmx`]).
    pub mass_matrices: String,
}

/// A number as the files write it: shortest round-trip scientific notation.
fn sci(v: f64) -> String {
    format!("{v:.16E}")
}

/// Writes a database as WAMIT files with ULEN = 1 m (the nondimensional values are then ρ- and
/// g-normalized SI values), modes by [`wamit_mode`], period in the first column (IPEROUT = 1).
/// `description` goes into the `.out` header (e.g. "2D section, per metre of width").
pub fn format_wamit(
    database: &HydroDatabase,
    water_density_kg_m3: f64,
    gravity_m_s2: f64,
    water_depth_m: Option<f64>,
    description: &str,
) -> WamitOutput {
    let rho = water_density_kg_m3;
    let g = gravity_m_s2;
    // ULEN = 1 m: every power of L is 1, so the values are ρ- (and g-, ω-) normalized SI values.
    let modes: Vec<usize> = database.dofs.iter().map(|&d| wamit_mode(d)).collect();
    let n = modes.len();
    let mut radiation = String::new();
    if let Some(a) = &database.added_mass_infinite_frequency {
        for j in 0..n {
            for i in 0..n {
                let _ = writeln!(
                    radiation,
                    "{} {:5} {:5} {}",
                    sci(0.0),
                    modes[i],
                    modes[j],
                    sci(a[(i, j)] / rho)
                );
            }
        }
    }
    let mut excitation = String::new();
    let mut headings = vec![(0.0, &database.excitation)];
    if let Some(x) = &database.excitation_towards_negative_x {
        headings.push((180.0, x));
    }
    for (f, &w) in database.omega_rad_s.iter().enumerate() {
        let period = 2.0 * PI / w;
        for j in 0..n {
            for i in 0..n {
                let _ = writeln!(
                    radiation,
                    "{} {:5} {:5} {} {}",
                    sci(period),
                    modes[i],
                    modes[j],
                    sci(database.added_mass[f][(i, j)] / rho),
                    sci(database.radiation_damping[f][(i, j)] / (rho * w))
                );
            }
        }
        for (beta, x) in &headings {
            for i in 0..n {
                let v = x[f][i] / (rho * g);
                let _ = writeln!(
                    excitation,
                    "{} {:12.6} {:5} {} {:12.6} {} {}",
                    sci(period),
                    beta,
                    modes[i],
                    sci(v.norm()),
                    v.arg().to_degrees(),
                    sci(v.re),
                    sci(v.im)
                );
            }
        }
    }
    let mut hydrostatics = String::new();
    for i in 0..n {
        for j in 0..n {
            let _ = writeln!(
                hydrostatics,
                "{:5} {:5} {}",
                modes[i],
                modes[j],
                sci(database.hydrostatic_stiffness[(i, j)] / (rho * g))
            );
        }
    }
    let report = format_report(database, &modes, rho, g, water_depth_m, description);
    WamitOutput {
        radiation,
        excitation,
        hydrostatics,
        report,
        configuration: format_cfg(database),
        mass_matrices: format_mmx(database, g),
    }
}

/// Generalized modes of owc's export: 1 (mode 7, the piston) when the database has the piston.
fn generalized_modes(database: &HydroDatabase) -> usize {
    usize::from(database.dofs.contains(&Dof::Piston))
}

/// The `.cfg` of owc's export: IPEROUT = 1 (periods), no header lines, IALTFRC = 2 (external
/// force matrices in the `.mmx`) and `NEWMDS`, the number of generalized modes, which is how
/// BEMIO's readWAMIT counts a body's DOFs (6 + NEWMDS) and finds the piston as mode 7.
pub fn format_cfg(database: &HydroDatabase) -> String {
    format!(
        "! owc {}: configuration of a WAMIT-format export (not a WAMIT run); modes 1-6 rigid body, 7 = owc's water-column piston\n IPEROUT=1\n NUMHDR=0\n IALTFRC=2\n NEWMDS={}\n",
        env!("CARGO_PKG_VERSION"),
        generalized_modes(database)
    )
}

/// The `.mmx` of owc's export, as WAMIT writes it with IALTFRC = 2: the header (gravity, ULEN =
/// 1 m, one body) and the "External force matrices" table I, J, MASS, DAMP, STIF over every mode
/// 1 … 6 + NEWMDS. owc's piston is massless, undamped and without external stiffness (its
/// restoring ρ g S_w is hydrostatic, in the `.hst`), and owc adds no external matrices to the
/// rigid-body modes, so every entry is 0: BEMIO's generalized-mode mass, damping and stiffness.
pub fn format_mmx(database: &HydroDatabase, gravity_m_s2: f64) -> String {
    let modes = 6 + generalized_modes(database);
    let mut out = String::new();
    let _ = writeln!(
        out,
        " WAMIT -- Force Output File -- written by owc {} (not by WAMIT)",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        " Gravity:     {}                Length scale:        {}",
        sci(gravity_m_s2),
        sci(1.0)
    );
    let _ = writeln!(out);
    let _ = writeln!(out, " NBODY =     1       IALTFRC = 2");
    let _ = writeln!(out);
    let _ = writeln!(out, " WAMIT  Ouputs for body N =     1    IALTFRCN = 2");
    let _ = writeln!(out);
    let _ = writeln!(out, " External force matrices:");
    let _ = writeln!(out, "     I     J      MASS(I,J)      DAMP(I,C)      STIF(I,J)");
    for i in 1..=modes {
        for j in 1..=modes {
            let _ = writeln!(out, " {i:5} {j:5}   {}   {}   {}", sci(0.0), sci(0.0), sci(0.0));
        }
    }
    out
}

/// The `.out` report: the lines WEC-Sim's BEMIO (readWAMIT.m) looks for — `Gravity:` and
/// `Length scale:`, `Water depth:`, `XBODY =`, the hydrostatic restoring lines, and per period the
/// added-mass and damping table and the diffraction exciting forces per heading.
fn format_report(
    database: &HydroDatabase,
    modes: &[usize],
    rho: f64,
    g: f64,
    water_depth_m: Option<f64>,
    description: &str,
) -> String {
    let n = modes.len();
    let stars = " ************************************************************************";
    let mut out = String::new();
    let _ = writeln!(
        out,
        " WAMIT-format report written by owc {} (not by WAMIT)",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(out, " {description}");
    let _ = writeln!(
        out,
        " Modes: {} (7 = owc's water-column piston, a generalized mode)",
        modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(" ")
    );
    let _ = writeln!(out, " Water density (owc, not read by BEMIO): {} kg/m^3", sci(rho));
    let _ = writeln!(out);
    let _ = writeln!(out, " Input from Geometric Data File:    owc.gdf");
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        " Gravity:     {}                Length scale:        {}",
        sci(g),
        sci(1.0)
    );
    match water_depth_m {
        Some(h) => {
            let _ = writeln!(
                out,
                " Water depth:        {}    Water density:      {}",
                sci(h),
                sci(rho)
            );
        }
        None => {
            let _ = writeln!(out, " Water depth:        infinite    Water density:      {}", sci(rho));
        }
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        " Body number: N=   1   Total panels:     0    Patches:    0    Symmetries: none"
    );
    let _ = writeln!(
        out,
        " XBODY =    0.0000 YBODY =    0.0000 ZBODY =    0.0000 PHIBODY =   0.0"
    );
    let c = &database.hydrostatic_stiffness;
    let entry = |mi: usize, mj: usize| -> f64 {
        match (modes.iter().position(|&m| m == mi), modes.iter().position(|&m| m == mj)) {
            (Some(i), Some(j)) => c[(i, j)] / (rho * g),
            _ => 0.0,
        }
    };
    let _ = writeln!(out, " Hydrostatic and gravitational restoring coefficients:");
    let _ = writeln!(
        out,
        " C(3,3),C(3,4),C(3,5): {} {} {}",
        sci(entry(3, 3)),
        sci(entry(3, 4)),
        sci(entry(3, 5))
    );
    let _ = writeln!(
        out,
        " C(4,4),C(4,5),C(4,6): {} {} {}",
        sci(entry(4, 4)),
        sci(entry(4, 5)),
        sci(entry(4, 6))
    );
    let _ = writeln!(out, " C(5,5),C(5,6):        {} {}", sci(entry(5, 5)), sci(entry(5, 6)));
    let _ = writeln!(out);
    let table = |out: &mut String, a: &DMatrix<f64>, b: Option<(&DMatrix<f64>, f64)>| {
        let _ = writeln!(out, "    ADDED-MASS AND DAMPING COEFFICIENTS");
        let _ = writeln!(out, "     I     J         A(I,J)         B(I,J)");
        let _ = writeln!(out);
        for i in 0..n {
            for j in 0..n {
                match b {
                    Some((b, w)) => {
                        let _ = writeln!(
                            out,
                            " {:5} {:5}  {}  {}",
                            modes[i],
                            modes[j],
                            sci(a[(i, j)] / rho),
                            sci(b[(i, j)] / (rho * w))
                        );
                    }
                    None => {
                        let _ = writeln!(out, " {:5} {:5}  {}", modes[i], modes[j], sci(a[(i, j)] / rho));
                    }
                }
            }
        }
        let _ = writeln!(out);
    };
    if let Some(a) = &database.added_mass_infinite_frequency {
        let _ = writeln!(out, "{stars}");
        let _ = writeln!(out);
        let _ = writeln!(out, " Wave period = zero");
        let _ = writeln!(out, "{stars}");
        let _ = writeln!(out);
        table(&mut out, a, None);
    }
    let mut headings = vec![(0.0, &database.excitation)];
    if let Some(x) = &database.excitation_towards_negative_x {
        headings.push((180.0, x));
    }
    for (f, &w) in database.omega_rad_s.iter().enumerate() {
        let _ = writeln!(out, "{stars}");
        let _ = writeln!(out);
        let _ = writeln!(out, " Wave period (sec) = {}", sci(2.0 * PI / w));
        let _ = writeln!(out, "{stars}");
        let _ = writeln!(out);
        table(
            &mut out,
            &database.added_mass[f],
            Some((&database.radiation_damping[f], w)),
        );
        let _ = writeln!(out, "    DIFFRACTION EXCITING FORCES AND MOMENTS");
        let _ = writeln!(out);
        for (beta, x) in &headings {
            let _ = writeln!(out, "  Wave Heading (deg) :     {beta:.6}");
            let _ = writeln!(out);
            let _ = writeln!(out, "     I     Mod[Xh(I)]     Pha[Xh(I)]");
            let _ = writeln!(out);
            for i in 0..n {
                let v = x[f][i] / (rho * g);
                let _ = writeln!(out, " {:5}  {}  {:.9}", modes[i], sci(v.norm()), v.arg().to_degrees());
            }
            let _ = writeln!(out);
        }
    }
    let _ = writeln!(out, "{stars}");
    out
}
