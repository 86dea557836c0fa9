//! Nemoh output (v2 and v3, and Capytaine's `export_dataset(..., format="nemoh")`):
//! `RadiationCoefficients.tec`, `ExcitationForce.tec` and `KH.dat` (docs/HYDRO_FORMATS.md).
//!
//! The `.tec` files are Tecplot text: header lines (`VARIABLES=…` and the column names; `...` in
//! Capytaine's export), then one zone per radiating mode (a `Zone t="Motion of body 1 in DoF 1"…`
//! line, or the dof name in Capytaine's export) or per wave heading (`Zone t="Diffraction force -
//! beta = 0.000 deg"…`, or `angle=0.0` in radians in Capytaine's export), each followed by rows
//! `ω  A_1j B_1j  A_2j B_2j …` (SI: kg…, N·s/m…) or `ω  |X_1| arg X_1  |X_2| arg X_2 …` (N/m…,
//! radians). Modes are numbered by their zone (and column) order, 1-based. Nemoh's time factor
//! is e^{−iωt}: the excitation is conjugated into owc's e^{+iωt}. `KH.dat` is the n×n
//! hydrostatic stiffness over the same modes.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::modes::{
    check_size, excerpt, line_error, normalized_heading_deg, number_field, numbered_lines, parse_fortran_number,
    sane_coefficient, starts_with_number, HeadingExcitation, ModeTable,
};
use super::TableMetadata;
use crate::error::{Error, Number, Result};

/// The files of one Nemoh run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NemohFiles {
    /// `RadiationCoefficients.tec`.
    pub radiation: PathBuf,
    /// `ExcitationForce.tec`.
    pub excitation: PathBuf,
    /// `KH.dat`, if found.
    pub hydrostatics: Option<PathBuf>,
}

impl NemohFiles {
    /// The files of a run directory: the `.tec` files in it or in its `results/`, `KH.dat` in it,
    /// its `mesh/` or its `results/`.
    pub fn from_directory(directory: &Path) -> NemohFiles {
        let find = |name: &str, subdirectories: &[&str]| -> Option<PathBuf> {
            std::iter::once(directory.join(name))
                .chain(subdirectories.iter().map(|s| directory.join(s).join(name)))
                .find(|p| p.exists())
        };
        NemohFiles {
            radiation: find("RadiationCoefficients.tec", &["results"])
                .unwrap_or_else(|| directory.join("RadiationCoefficients.tec")),
            excitation: find("ExcitationForce.tec", &["results"])
                .unwrap_or_else(|| directory.join("ExcitationForce.tec")),
            hydrostatics: find("KH.dat", &["mesh", "results"]),
        }
    }
}

/// A zone of a `.tec` file: its title line and its rows.
struct Zone<'a> {
    title: Option<(usize, &'a str)>,
    rows: Vec<(usize, Vec<&'a str>)>,
}

/// Splits a `.tec` text into zones: each run of data rows, with the last non-data line before it.
fn zones<'a>(text: &'a str) -> Vec<Zone<'a>> {
    let mut zones: Vec<Zone<'a>> = Vec::new();
    let mut title: Option<(usize, &'a str)> = None;
    let mut in_rows = false;
    for (line, content) in numbered_lines(text) {
        let trimmed = content.trim();
        if trimmed.is_empty() {
            continue;
        }
        if starts_with_number(trimmed) {
            if !in_rows {
                zones.push(Zone {
                    title: title.take(),
                    rows: Vec::new(),
                });
                in_rows = true;
            }
            if let Some(zone) = zones.last_mut() {
                zone.rows.push((line, trimmed.split_whitespace().collect()));
            }
        } else {
            title = Some((line, trimmed));
            in_rows = false;
        }
    }
    zones
}

/// The heading of an excitation zone title, degrees: `beta = 30.0 deg` (Nemoh) or `angle=0.52`
/// (radians, Capytaine's export).
fn zone_heading_deg(title: &str) -> Option<f64> {
    let number_after = |key: &str| -> Option<f64> {
        let at = title.find(key)? + key.len();
        let rest = title[at..]
            .trim_start()
            .strip_prefix('=')
            .unwrap_or(&title[at..])
            .trim_start();
        let token: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E' | 'd' | 'D'))
            .collect();
        // A heading too large for f64 (`beta = 1e999`) is no heading: refused as missing.
        parse_fortran_number(&token).filter(|v| v.is_finite())
    };
    if let Some(beta) = number_after("beta") {
        let radians = title.contains("rad") && !title.contains("deg");
        return Some(if radians { beta.to_degrees() } else { beta });
    }
    number_after("angle=").map(f64::to_degrees)
}

/// Reads a Nemoh run into a table over its modes (SI, e^{+iωt}).
pub fn read_nemoh(files: &NemohFiles) -> Result<ModeTable> {
    let read = |path: &Path| {
        std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })
    };
    let radiation = read(&files.radiation)?;
    let excitation = read(&files.excitation)?;
    let hydrostatics = files.hydrostatics.as_deref().map(read).transpose()?;
    parse_nemoh(
        (&radiation, &files.radiation),
        (&excitation, &files.excitation),
        hydrostatics.as_deref().zip(files.hydrostatics.as_deref()),
    )
}

/// Parses the texts of a Nemoh run (see [`read_nemoh`]).
pub fn parse_nemoh(
    radiation: (&str, &Path),
    excitation: (&str, &Path),
    hydrostatics: Option<(&str, &Path)>,
) -> Result<ModeTable> {
    let (radiation_text, radiation_path) = radiation;
    let radiating = zones(radiation_text);
    let n = radiating.len();
    if n == 0 {
        return Err(Error::Parse {
            file: radiation_path.to_path_buf(),
            message: "no data rows (ω A B …)".into(),
        });
    }
    let mut frequencies: Vec<f64> = radiating[0]
        .rows
        .iter()
        .map(|(line, fields)| {
            let w = number_field(radiation_path, *line, fields, 0, "ω")?;
            if w <= 0.0 {
                return Err(line_error(
                    radiation_path,
                    *line,
                    format!("column 1 (ω): frequencies must be > 0 rad/s, got {}", Number(w)),
                ));
            }
            Ok(w)
        })
        .collect::<Result<_>>()?;
    frequencies.sort_by(f64::total_cmp);
    if let Some(pair) = frequencies.windows(2).find(|p| p[0] == p[1]) {
        return Err(Error::invalid(
            radiation_path,
            "ω",
            format!("frequency {} rad/s appears twice in the first zone", Number(pair[0])),
        ));
    }
    let nw = frequencies.len();
    check_size(radiation_path, n, nw)?;
    let frequency_index = |path: &Path, line: usize, w: f64, what: &str| -> Result<usize> {
        frequencies
            .iter()
            .position(|&v| ((v - w) / v).abs() <= 1e-6)
            .ok_or_else(|| {
                line_error(
                    path,
                    line,
                    format!(
                        "ω = {} rad/s is not a frequency of {what} (the first zone of {}): every zone must hold the same frequencies",
                        Number(w),
                        radiation_path.display()
                    ),
                )
            })
    };
    let mut added_mass = vec![DMatrix::<Option<f64>>::from_element(n, n, None); nw];
    let mut radiation_damping = added_mass.clone();
    for (j, zone) in radiating.iter().enumerate() {
        for (line, fields) in &zone.rows {
            let line = *line;
            if fields.len() != 1 + 2 * n {
                return Err(line_error(
                    radiation_path,
                    line,
                    format!(
                        "{} columns, expected {} (ω and A, B for each of the {n} modes: one zone per mode)",
                        fields.len(),
                        1 + 2 * n
                    ),
                ));
            }
            let w = number_field(radiation_path, line, fields, 0, "ω")?;
            let f = frequency_index(radiation_path, line, w, "the radiation coefficients")?;
            if added_mass[f][(0, j)].is_some() {
                return Err(line_error(
                    radiation_path,
                    line,
                    format!("ω = {} rad/s appears twice in zone {}", Number(w), j + 1),
                ));
            }
            for i in 0..n {
                let coefficient = |column: usize, name: &str| -> Result<f64> {
                    let value = number_field(radiation_path, line, fields, column, name)?;
                    sane_coefficient(
                        radiation_path,
                        line,
                        &format!("column {}: {name}({}, {})", column + 1, i + 1, j + 1),
                        value,
                        "",
                    )
                };
                added_mass[f][(i, j)] = Some(coefficient(1 + 2 * i, "A")?);
                radiation_damping[f][(i, j)] = Some(coefficient(2 + 2 * i, "B")?);
            }
        }
    }
    for (j, zone) in radiating.iter().enumerate() {
        if zone.rows.len() != nw {
            let line = zone.title.map(|t| t.0).unwrap_or(zone.rows[0].0);
            return Err(line_error(
                radiation_path,
                line,
                format!(
                    "zone {} (mode {}) holds {} frequencies, the first zone {nw}: every zone must hold the same frequencies",
                    j + 1,
                    j + 1,
                    zone.rows.len()
                ),
            ));
        }
    }

    let (excitation_text, excitation_path) = excitation;
    let mut headings: Vec<HeadingExcitation> = Vec::new();
    for zone in zones(excitation_text) {
        let first_line = zone.rows[0].0;
        let (title_line, title) = zone.title.unwrap_or((first_line, ""));
        let heading = zone_heading_deg(title).map(normalized_heading_deg).ok_or_else(|| {
            line_error(
                excitation_path,
                title_line,
                format!(
                    "a zone title must name its heading (`beta = 0.0 deg` or `angle=0.0` in radians), got `{}`",
                    excerpt(title)
                ),
            )
        })?;
        if headings.iter().any(|h| h.heading_deg == heading) {
            return Err(line_error(
                excitation_path,
                title_line,
                format!("heading {}° appears twice", Number(heading)),
            ));
        }
        let mut values = vec![vec![None; n]; nw];
        for (line, fields) in &zone.rows {
            let line = *line;
            if fields.len() != 1 + 2 * n {
                return Err(line_error(
                    excitation_path,
                    line,
                    format!(
                        "{} columns, expected {} (ω and |X|, arg X for each of the {n} modes of {})",
                        fields.len(),
                        1 + 2 * n,
                        radiation_path.display()
                    ),
                ));
            }
            let w = number_field(excitation_path, line, fields, 0, "ω")?;
            let f = frequency_index(excitation_path, line, w, "the radiation coefficients")?;
            if values[f][0].is_some() {
                return Err(line_error(
                    excitation_path,
                    line,
                    format!("ω = {} rad/s appears twice at heading {}°", Number(w), Number(heading)),
                ));
            }
            for (i, value) in values[f].iter_mut().enumerate() {
                let modulus = sane_coefficient(
                    excitation_path,
                    line,
                    &format!("column {}: |X|({})", 2 + 2 * i, i + 1),
                    number_field(excitation_path, line, fields, 1 + 2 * i, "|X|")?,
                    "",
                )?;
                let phase = number_field(excitation_path, line, fields, 2 + 2 * i, "arg X")?;
                // e^{−iωt} → e^{+iωt}: conjugate.
                *value = Some(Complex64::from_polar(modulus, -phase));
            }
        }
        if let Some(f) = values.iter().position(|v| v[0].is_none()) {
            return Err(line_error(
                excitation_path,
                title_line,
                format!(
                    "heading {}° has no row at ω = {} rad/s, a frequency of {}",
                    Number(heading),
                    Number(frequencies[f]),
                    radiation_path.display()
                ),
            ));
        }
        headings.push(HeadingExcitation {
            heading_deg: heading,
            values,
        });
    }
    if headings.is_empty() {
        return Err(Error::Parse {
            file: excitation_path.to_path_buf(),
            message: "no data rows (ω |X| arg X …)".into(),
        });
    }
    headings.sort_by(|a, b| a.heading_deg.total_cmp(&b.heading_deg));

    let hydrostatic_stiffness = hydrostatics
        .map(|(text, path)| parse_stiffness_matrix(text, path, n))
        .transpose()?;
    Ok(ModeTable {
        modes: (1..=n).collect(),
        omega_rad_s: frequencies,
        added_mass,
        radiation_damping,
        excitation: headings,
        hydrostatic_stiffness,
        added_mass_infinite_frequency: None,
        metadata: TableMetadata {
            notes: vec![("source".into(), format!("Nemoh {}", radiation_path.display()))],
            ..TableMetadata::default()
        },
        absent_off_diagonal_is_zero: false,
        excitation_file: Some(excitation_path.to_path_buf()),
    })
}

/// An n×n matrix written as n rows of n numbers (`KH.dat`).
pub fn parse_stiffness_matrix(text: &str, origin: &Path, n: usize) -> Result<DMatrix<f64>> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (line, content) in numbered_lines(text) {
        let fields: Vec<&str> = content.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if fields.len() != n {
            return Err(line_error(
                origin,
                line,
                format!(
                    "{} columns, expected {n} (one per mode of the radiation coefficients)",
                    fields.len()
                ),
            ));
        }
        if rows.len() == n {
            return Err(line_error(origin, line, format!("more than {n} rows (one per mode)")));
        }
        let row = rows.len();
        rows.push(
            (0..n)
                .map(|c| {
                    let value = number_field(origin, line, &fields, c, "C")?;
                    sane_coefficient(
                        origin,
                        line,
                        &format!("column {}: C({}, {})", c + 1, row + 1, c + 1),
                        value,
                        "",
                    )
                })
                .collect::<Result<_>>()?,
        );
    }
    if rows.len() != n {
        return Err(Error::Parse {
            file: origin.to_path_buf(),
            message: format!(
                "{} rows, expected {n} (one per mode of the radiation coefficients)",
                rows.len()
            ),
        });
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}

#[cfg(test)]
mod tests {
    use super::zone_heading_deg;

    #[test]
    fn zone_titles_give_finite_headings_or_none() {
        assert_eq!(zone_heading_deg("beta = 30.0 deg"), Some(30.0));
        assert_eq!(zone_heading_deg("angle=0.0"), Some(0.0));
        // Before: NaN° reached the messages ("its headings are NaN°").
        assert_eq!(zone_heading_deg("beta = 1e999 deg"), None);
        assert_eq!(zone_heading_deg("angle=1d400"), None);
    }
}
