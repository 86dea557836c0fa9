//! Checks of the irregular-sea sections (`[sea_state]`, `[power_matrix]`, `[scatter]`) and the
//! files they name (a spectrum CSV, a scatter CSV), PHYSICS.md §11.

use std::path::{Path, PathBuf};

use super::{Checker, DEPTH_LIMITED_HEIGHT_RATIO};
use crate::case::file::{CaseFile, PowerMatrixSection, SeaStateSection};
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::sea_state::{self, PowerMatrix, ScatterBin, SeaState, SpectralSettings, HOURS_PER_YEAR};
use crate::spectrum::{self, Shape, Spectrum, TabulatedSpectrum};

/// Default quadrature nodes of the spectral solve.
pub const DEFAULT_SPECTRAL_FREQUENCIES: usize = 200;
/// Largest share of m0 a sea state may have outside the coefficients' band, unless allowed.
pub const MAXIMUM_ENERGY_OUTSIDE_BAND: f64 = 0.01;
/// Accepted range of the JONSWAP γ.
pub const PEAK_ENHANCEMENT_RANGE: (f64, f64) = (1.0, 20.0);
/// Occurrence fractions must sum to 1 within this.
pub const OCCURRENCE_SUM_TOLERANCE: f64 = 1e-6;
/// Hours per year of a scatter diagram must sum to the mean year within this fraction.
pub const HOURS_SUM_TOLERANCE: f64 = 0.01;

impl Checker<'_> {
    /// The spectral settings of the case, or `None` when it names no sea state. `band` is the
    /// coefficients' frequency band (rad/s).
    pub(crate) fn spectral(
        &self,
        file: &CaseFile,
        env: &Environment,
        band: (f64, f64),
    ) -> Result<Option<SpectralSettings>> {
        if file.sea_state.is_none() && file.power_matrix.is_none() {
            if file.scatter.is_some() {
                return Err(self.invalid("scatter", "a scatter diagram needs a `[power_matrix]`".into()));
            }
            for (given, field) in [
                (file.solve.spectral_frequencies.is_some(), "solve.spectral_frequencies"),
                (
                    file.solve.allow_energy_outside_band.is_some(),
                    "solve.allow_energy_outside_band",
                ),
            ] {
                if given {
                    return Err(self.invalid(
                        field,
                        "belongs to a spectral solve: give `[sea_state]` or `[power_matrix]`".into(),
                    ));
                }
            }
            return Ok(None);
        }
        let sea_states = match &file.sea_state {
            None => Vec::new(),
            Some(section) => vec![self.sea_state(section, env)?],
        };
        let power_matrix = match &file.power_matrix {
            None => None,
            Some(section) => Some(self.power_matrix(section, env)?),
        };
        let scatter = match (&file.scatter, &power_matrix) {
            (None, _) => None,
            (Some(section), Some(matrix)) => {
                let path = self.path.parent().unwrap_or(Path::new("")).join(&section.file);
                let bins = read_scatter(&path, matrix, self)?;
                Some((path, bins))
            }
            (Some(_), None) => {
                return Err(self.invalid("scatter", "a scatter diagram needs a `[power_matrix]`".into()));
            }
        };
        let nodes = match file.solve.spectral_frequencies {
            None => DEFAULT_SPECTRAL_FREQUENCIES,
            Some(n) => self.count("solve.spectral_frequencies", n, 10, 100_000, "(quadrature nodes)")?,
        };
        let allow_outside = file.solve.allow_energy_outside_band.unwrap_or(false);
        let (lo, hi) = band;
        let outside = |state: &SeaState| 1.0 - state.spectrum.fraction_within(lo, hi);
        if !allow_outside {
            for state in &sea_states {
                let fraction = outside(state);
                if fraction > MAXIMUM_ENERGY_OUTSIDE_BAND {
                    return Err(self.invalid("sea_state", band_message(fraction, band)));
                }
            }
            if let Some(matrix) = &power_matrix {
                for (k, state) in matrix.bins.iter().enumerate() {
                    let fraction = outside(state);
                    if fraction > MAXIMUM_ENERGY_OUTSIDE_BAND {
                        let (i, j) = (k / matrix.te_s.len(), k % matrix.te_s.len());
                        return Err(self.invalid(
                            "power_matrix",
                            format!(
                                "bin Hm0 = {} m, Te = {} s: {}",
                                Number(matrix.hm0_m[i]),
                                Number(matrix.te_s[j]),
                                band_message(fraction, band)
                            ),
                        ));
                    }
                }
            }
        }
        Ok(Some(SpectralSettings {
            sea_states,
            power_matrix,
            scatter,
            quadrature: sea_state::quadrature(lo, hi, nodes),
        }))
    }

    fn sea_state(&self, section: &SeaStateSection, env: &Environment) -> Result<SeaState> {
        let shape_name = match section.spectrum.as_str() {
            "jonswap" => "jonswap",
            "pierson_moskowitz" => "pierson_moskowitz",
            "file" => "file",
            other => {
                return Err(self.invalid(
                    "sea_state.spectrum",
                    format!("unknown spectrum `{other}`; expected `jonswap`, `pierson_moskowitz` or `file`"),
                ))
            }
        };
        if shape_name == "file" {
            for (given, field) in [
                (section.hm0_m.is_some(), "sea_state.hm0_m"),
                (section.tp_s.is_some(), "sea_state.tp_s"),
                (section.te_s.is_some(), "sea_state.te_s"),
                (section.gamma.is_some(), "sea_state.gamma"),
            ] {
                if given {
                    return Err(self.invalid(field, "a file spectrum defines itself: leave this out".into()));
                }
            }
            let Some(name) = &section.spectrum_file else {
                return Err(self.invalid(
                    "sea_state.spectrum_file",
                    "missing: `spectrum = \"file\"` needs the CSV spectrum".into(),
                ));
            };
            let path = self.path.parent().unwrap_or(Path::new("")).join(name);
            let table = read_spectrum(&path, self)?;
            let spectrum = Spectrum::tabulated(table);
            self.depth_limited("sea_state.spectrum_file", spectrum.significant_wave_height_m(), env)?;
            return Ok(SeaState {
                spectrum,
                target_energy_period_s: None,
                shape_name,
            });
        }
        if section.spectrum_file.is_some() {
            return Err(self.invalid("sea_state.spectrum_file", "belongs to `spectrum = \"file\"`".into()));
        }
        let hm0 = match section.hm0_m {
            Some(h) => self.positive("sea_state.hm0_m", h, "m")?,
            None => return Err(self.invalid("sea_state.hm0_m", "missing: the significant wave height".into())),
        };
        self.depth_limited("sea_state.hm0_m", hm0, env)?;
        let gamma = self.peak_enhancement(shape_name, section.gamma, "sea_state.gamma")?;
        match (section.tp_s, section.te_s) {
            (Some(_), Some(_)) => Err(self.invalid("sea_state", "give `tp_s` or `te_s`, not both".into())),
            (None, None) => Err(self.invalid(
                "sea_state",
                "give the peak period `tp_s` or the energy period `te_s`".into(),
            )),
            (Some(tp), None) => {
                let tp = self.positive("sea_state.tp_s", tp, "s")?;
                Ok(SeaState {
                    spectrum: build(shape_name, hm0, Period::Peak(tp), gamma),
                    target_energy_period_s: None,
                    shape_name,
                })
            }
            (None, Some(te)) => {
                let te = self.positive("sea_state.te_s", te, "s")?;
                Ok(SeaState {
                    spectrum: build(shape_name, hm0, Period::Energy(te), gamma),
                    target_energy_period_s: Some(te),
                    shape_name,
                })
            }
        }
    }

    fn power_matrix(&self, section: &PowerMatrixSection, env: &Environment) -> Result<PowerMatrix> {
        let shape_name = match section.spectrum.as_deref() {
            None | Some("jonswap") => "jonswap",
            Some("pierson_moskowitz") => "pierson_moskowitz",
            Some(other) => {
                return Err(self.invalid(
                    "power_matrix.spectrum",
                    format!("unknown spectrum `{other}`; expected `jonswap` or `pierson_moskowitz`"),
                ))
            }
        };
        let gamma = self.peak_enhancement(shape_name, section.gamma, "power_matrix.gamma")?;
        for (field, values, unit) in [
            ("power_matrix.hm0_m", &section.hm0_m, "m"),
            ("power_matrix.te_s", &section.te_s, "s"),
        ] {
            self.increasing(field, values, unit, "bins")?;
        }
        let largest = section.hm0_m[section.hm0_m.len() - 1];
        self.depth_limited(
            &format!("power_matrix.hm0_m[{}]", section.hm0_m.len() - 1),
            largest,
            env,
        )?;
        let mut bins = Vec::with_capacity(section.hm0_m.len() * section.te_s.len());
        for &hm0 in &section.hm0_m {
            for &te in &section.te_s {
                bins.push(SeaState {
                    spectrum: build(shape_name, hm0, Period::Energy(te), gamma),
                    target_energy_period_s: Some(te),
                    shape_name,
                });
            }
        }
        Ok(PowerMatrix {
            hm0_m: section.hm0_m.clone(),
            te_s: section.te_s.clone(),
            bins,
        })
    }

    /// γ of a JONSWAP spectrum (`None`: the IEC rule per sea state); refused for PM.
    fn peak_enhancement(&self, shape_name: &str, gamma: Option<f64>, field: &str) -> Result<Option<f64>> {
        match gamma {
            None => Ok(None),
            Some(_) if shape_name != "jonswap" => {
                Err(self.invalid(field, "γ belongs to `spectrum = \"jonswap\"`".into()))
            }
            Some(g) => Ok(Some(self.within(
                field,
                g,
                PEAK_ENHANCEMENT_RANGE,
                "(JONSWAP peak enhancement)",
            )?)),
        }
    }

    /// An irregular sea of Hm0 ≥ 0.78 h is past depth-limited breaking.
    fn depth_limited(&self, field: &str, hm0: f64, env: &Environment) -> Result<()> {
        let limit = DEPTH_LIMITED_HEIGHT_RATIO * env.water_depth_m;
        if hm0 >= limit {
            return Err(self.invalid(
                field,
                format!(
                    "Hm0 = {} m breaks in h = {} m of water: depth-limited breaking at Hm0 ≥ 0.78 h = {} m",
                    Number(hm0),
                    Number(env.water_depth_m),
                    Number(limit)
                ),
            ));
        }
        Ok(())
    }
}

fn band_message(fraction: f64, (lo, hi): (f64, f64)) -> String {
    format!(
        "{:.2} % of the spectrum's m0 lies outside the coefficients' band [{}, {}] rad/s (at most 1 %; set `solve.allow_energy_outside_band = true` to accept the truncation on purpose, or extend the table)",
        100.0 * fraction,
        Number(lo),
        Number(hi)
    )
}

enum Period {
    Peak(f64),
    Energy(f64),
}

/// A parametric spectrum; γ `None` is the IEC rule from Tp/√Hm0 (with Te given, Tp follows from
/// the shape's own Te/Tp, iterated since γ depends on Tp).
fn build(shape_name: &str, hm0: f64, period: Period, gamma: Option<f64>) -> Spectrum {
    let shape_for = |tp: f64| match shape_name {
        "pierson_moskowitz" => Shape::PiersonMoskowitz,
        _ => Shape::Jonswap {
            peak_enhancement: gamma.unwrap_or_else(|| spectrum::default_peak_enhancement(hm0, tp)),
        },
    };
    match period {
        Period::Peak(tp) => match shape_for(tp) {
            Shape::PiersonMoskowitz => Spectrum::pierson_moskowitz(hm0, tp),
            Shape::Jonswap { peak_enhancement } => Spectrum::jonswap(hm0, tp, peak_enhancement),
            Shape::Tabulated(_) => unreachable!("parametric"),
        },
        Period::Energy(te) => {
            // γ(Tp) and Tp(γ, Te): a fixed point; γ is piecewise smooth and Te/Tp varies slowly
            // with γ, so a few passes settle it (to the last digit of Tp).
            let mut spectrum = Spectrum::from_energy_period(shape_for(te / 0.857), hm0, te);
            for _ in 0..20 {
                let next = Spectrum::from_energy_period(shape_for(spectrum.peak_period_s), hm0, te);
                let settled = (next.peak_period_s - spectrum.peak_period_s).abs() <= 1e-13 * te;
                spectrum = next;
                if settled {
                    break;
                }
            }
            spectrum
        }
    }
}

/// Reads a CSV spectrum: `#` comment lines, a header `frequency_hz,density_m2_hz` or
/// `omega_rad_s,density_m2_s_rad`, then rows; frequencies strictly increasing and ≥ 0,
/// densities finite and ≥ 0, not all zero.
pub(crate) fn read_spectrum(path: &Path, check: &Checker<'_>) -> Result<TabulatedSpectrum> {
    let rows = read_csv_rows(path, check, "sea_state.spectrum_file")?;
    let in_omega = header_layout(
        path,
        &rows,
        [&["frequency_hz", "density_m2_hz"], &["omega_rad_s", "density_m2_s_rad"]],
        "the header must name the units: `frequency_hz,density_m2_hz` or `omega_rad_s,density_m2_s_rad`",
    )?;
    let mut table = TabulatedSpectrum {
        frequency_hz: Vec::new(),
        density_m2_hz: Vec::new(),
    };
    for (line, fields) in &rows[1..] {
        let at = |column: &str| format!("line {line}, column `{column}`");
        let (frequency_column, density_column) = if in_omega {
            ("omega_rad_s", "density_m2_s_rad")
        } else {
            ("frequency_hz", "density_m2_hz")
        };
        if fields.len() != 2 {
            return Err(Error::invalid(
                path,
                format!("line {line}"),
                format!("needs 2 fields, got {}", fields.len()),
            ));
        }
        let parse = |text: &str, column: &str| -> Result<f64> {
            let value: f64 = text
                .trim()
                .parse()
                .map_err(|_| Error::invalid(path, at(column), format!("`{}` is not a number", shorten(text))))?;
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::invalid(
                    path,
                    at(column),
                    format!("must be finite and ≥ 0, got {}", Number(value)),
                ));
            }
            Ok(value)
        };
        let x = parse(&fields[0], frequency_column)?;
        let density = parse(&fields[1], density_column)?;
        let (f, s) = if in_omega {
            (x / (2.0 * std::f64::consts::PI), density * 2.0 * std::f64::consts::PI)
        } else {
            (x, density)
        };
        if let Some(&previous) = table.frequency_hz.last() {
            if f <= previous {
                return Err(Error::invalid(
                    path,
                    at(frequency_column),
                    format!(
                        "frequencies must be strictly increasing: {} follows {}",
                        Number(x),
                        Number(if in_omega {
                            previous * 2.0 * std::f64::consts::PI
                        } else {
                            previous
                        })
                    ),
                ));
            }
        }
        table.frequency_hz.push(f);
        table.density_m2_hz.push(s);
    }
    if table.frequency_hz.len() < 2 {
        return Err(Error::invalid(
            path,
            "rows",
            "a spectrum needs at least 2 rows".to_string(),
        ));
    }
    if table.density_m2_hz.iter().all(|&s| s == 0.0) {
        return Err(Error::invalid(path, "rows", "every density is 0: no sea".to_string()));
    }
    Ok(table)
}

/// Reads a scatter diagram: `#` comment lines, a header `hm0_m,te_s,occurrence` or
/// `hm0_m,te_s,hours_per_year`, then one row per bin of the power matrix that occurs.
pub(crate) fn read_scatter(path: &Path, matrix: &PowerMatrix, check: &Checker<'_>) -> Result<Vec<ScatterBin>> {
    let rows = read_csv_rows(path, check, "scatter.file")?;
    let hours = header_layout(
        path,
        &rows,
        [&["hm0_m", "te_s", "occurrence"], &["hm0_m", "te_s", "hours_per_year"]],
        "the header must be `hm0_m,te_s,occurrence` or `hm0_m,te_s,hours_per_year`",
    )?;
    let weight_column = if hours { "hours_per_year" } else { "occurrence" };
    let matches = |bins: &[f64], v: f64| bins.iter().position(|&b| (b - v).abs() <= 1e-9 * b.abs().max(1.0));
    let mut bins: Vec<ScatterBin> = Vec::new();
    let mut total = 0.0;
    for (line, fields) in &rows[1..] {
        if fields.len() != 3 {
            return Err(Error::invalid(
                path,
                format!("line {line}"),
                format!("needs 3 fields, got {}", fields.len()),
            ));
        }
        let at = |column: &str| format!("line {line}, column `{column}`");
        let parse = |text: &str, column: &str| -> Result<f64> {
            let value: f64 = text
                .trim()
                .parse()
                .map_err(|_| Error::invalid(path, at(column), format!("`{}` is not a number", shorten(text))))?;
            if !value.is_finite() {
                return Err(Error::invalid(
                    path,
                    at(column),
                    format!("must be finite, got {}", Number(value)),
                ));
            }
            Ok(value)
        };
        let hm0 = parse(&fields[0], "hm0_m")?;
        let te = parse(&fields[1], "te_s")?;
        let weight = parse(&fields[2], weight_column)?;
        if weight < 0.0 {
            return Err(Error::invalid(
                path,
                at(weight_column),
                format!("must be ≥ 0, got {}", Number(weight)),
            ));
        }
        let (Some(i), Some(j)) = (matches(&matrix.hm0_m, hm0), matches(&matrix.te_s, te)) else {
            return Err(Error::invalid(
                path,
                format!("line {line}"),
                format!(
                    "the bin Hm0 = {} m, Te = {} s is not a bin of the case's `[power_matrix]`",
                    Number(hm0),
                    Number(te)
                ),
            ));
        };
        let matrix_bin = i * matrix.te_s.len() + j;
        if bins.iter().any(|b| b.matrix_bin == matrix_bin) {
            return Err(Error::invalid(
                path,
                format!("line {line}"),
                format!("the bin Hm0 = {} m, Te = {} s is listed twice", Number(hm0), Number(te)),
            ));
        }
        total += weight;
        bins.push(ScatterBin {
            hm0_m: matrix.hm0_m[i],
            te_s: matrix.te_s[j],
            matrix_bin,
            hours_per_year: if hours { weight } else { weight * HOURS_PER_YEAR },
        });
    }
    if bins.is_empty() {
        return Err(Error::invalid(path, "rows", "the scatter diagram holds no bin"));
    }
    check_scatter_total(path, hours, total)?;
    Ok(bins)
}

/// The weights of a scatter diagram must sum to a year (`hours`) or to 1 (occurrences).
fn check_scatter_total(path: &Path, hours: bool, total: f64) -> Result<()> {
    if hours {
        if ((total - HOURS_PER_YEAR) / HOURS_PER_YEAR).abs() > HOURS_SUM_TOLERANCE {
            return Err(Error::invalid(
                path,
                "hours_per_year",
                format!(
                    "the hours sum to {} h, not a year ({HOURS_PER_YEAR} h within 1 %)",
                    Number(total)
                ),
            ));
        }
    } else if (total - 1.0).abs() > OCCURRENCE_SUM_TOLERANCE {
        return Err(Error::invalid(
            path,
            "occurrence",
            format!("the occurrences sum to {}, not 1 (within 1e-6)", Number(total)),
        ));
    }
    Ok(())
}

/// Which of the two `layouts` the header (the first row of `rows`) of `path` is (false: the
/// first, true: the second); `rule` says what the header must be.
fn header_layout(path: &Path, rows: &[(usize, Vec<String>)], layouts: [&[&str]; 2], rule: &str) -> Result<bool> {
    let Some((header_line, header)) = rows.first() else {
        return Err(Error::invalid(path, "header", "the file holds no header and no data"));
    };
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    if names == layouts[0] {
        Ok(false)
    } else if names == layouts[1] {
        Ok(true)
    } else {
        Err(Error::invalid(
            path,
            format!("line {header_line}"),
            format!("{rule}, got `{}`", names.join(",")),
        ))
    }
}

fn shorten(text: &str) -> String {
    let cut: String = text.chars().take(40).collect();
    if cut.len() < text.len() {
        format!("{cut}…")
    } else {
        cut
    }
}

/// The rows of a small CSV file with their physical line numbers, without `#` comment lines
/// and blank lines; a UTF-8 BOM is dropped. A file that cannot be read is an error of the case
/// field that names it.
fn read_csv_rows(path: &Path, check: &Checker<'_>, field: &str) -> Result<Vec<(usize, Vec<String>)>> {
    let text = std::fs::read_to_string(path).map_err(|source| {
        check.invalid(
            field,
            format!("cannot read {}: {source}", PathBuf::from(path).display()),
        )
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    Ok(text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(k, l)| (k + 1, l.split(',').map(|f| f.trim().to_string()).collect()))
        .collect())
}
