//! Measured records: an incident-wave elevation η(t) measured by a probe (a basin's wave gauge),
//! read from a CSV file and turned into the components at the device that drive the time
//! domain (docs/RECORDS.md).
//!
//! ## From the probe to the device
//!
//! PHYSICS.md's convention is e^{+iωt}, with waves travelling towards +x: a component of complex
//! amplitude A at x = 0 is η(x, t) = Re[A e^{i(ωt − kx)}], k the propagating wavenumber of ω
//! (ω² = g k tanh kh). The record is periodic over its length T = N Δt, so its discrete Fourier
//! transform gives, at ω_j = 2πj/T (0 < j < N/2), the complex amplitude at the probe,
//! A_probe,j = (2/N) Σ_n η_n e^{−iω_j t_n}. With the probe at x_p (m, along the direction the
//! waves travel, relative to the device's x = 0), A_probe = A_device e^{−ik x_p}, so
//!
//!   A_device,j = A_probe,j e^{+ik_j x_p} = A_probe,j e^{−ik_j x},   x = −x_p,
//!
//! x being the device's position relative to the probe: a component reaches the device kx/ω
//! later than the probe when the probe is upwave (x_p < 0). The components are a_j = |A_j|,
//! φ_j = arg A_j: η_device(t) = Σ a_j cos(ω_j t + φ_j), as [`super::components`]. Only the
//! components inside the coefficients' band are kept (the time domain needs X(ω) at each); the
//! share of the record's variance they hold is reported (`fraction_of_m0`). The time domain ramps
//! them in as it does a spectral sea.
//!
//! The record's one-sided spectral density at ω_j is S_j = a_j²/(2Δω), Δω = 2π/T, m²·s/rad:
//! [`MeasuredRecord::spectral_density`], written beside the model's spectrum.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use num_complex::Complex64;
use rustfft::FftPlanner;
use serde::Deserialize;

use super::components::WaveComponents;
use super::dispersion;
use crate::error::{Error, Number, Result};

/// Fewest samples a record may have: 8 periods of its shortest component at 4 samples each.
pub const MINIMUM_SAMPLES: usize = 32;
/// How far a sample time may lie from the uniform grid t_0 + nΔt, in units of Δt.
pub const SAMPLING_TOLERANCE: f64 = 1e-6;

/// `[record]`: a measured η(t) driving the time domain (docs/RECORDS.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSection {
    /// CSV `time_s,elevation_m` (uniform sampling), relative to the case file.
    pub file: String,
    /// The probe's position x_p relative to the device, along the waves' direction (+x), m:
    /// negative upwave.
    pub probe_x_m: f64,
    /// Time step of the run, s (default: the record's sampling interval).
    pub time_step_s: Option<f64>,
    /// Excitation ramp ½(1 − cos πt/T_r) from the record's start, s (default: 1/16 of the
    /// record).
    pub ramp_s: Option<f64>,
    /// Start of the run discarded before the statistics, s (default: 1/8 of the record; at
    /// least the ramp).
    pub transient_s: Option<f64>,
    /// Measured series to compare the run with.
    pub validation: Option<RecordValidationSection>,
}

/// `[record] validation = { … }`: measured series on the record's clock (docs/RECORDS.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordValidationSection {
    /// CSV `time_s,pressure_pa`: the measured chamber pressure, relative to the case file.
    pub pressure_pa: Option<String>,
    /// CSV `time_s,elevation_m`: a measured incident elevation at the device.
    pub elevation_m: Option<String>,
    /// Edges of the bands of the spectral comparison, rad/s, increasing (default: 0, ½, 0.8,
    /// 1.25 and 2 times the record's mean frequency, and the measured Nyquist frequency).
    pub bands_rad_s: Option<Vec<f64>>,
}

/// A measured elevation record: uniform samples η(t_n), t_n = t_0 + nΔt.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRecord {
    /// The CSV file it was read from.
    pub file: PathBuf,
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling interval Δt, s.
    pub time_step_s: f64,
    /// Elevations η_n, m.
    pub elevation_m: Vec<f64>,
}

/// A case's `[record]`: the record, where its probe stands and the run's time step.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSettings {
    /// The record.
    pub record: MeasuredRecord,
    /// The probe's position x_p relative to the device along the waves' direction, m.
    pub probe_x_m: f64,
    /// Time step of the run, s.
    pub time_step_s: f64,
    /// Excitation ramp from the record's start, s.
    pub ramp_s: f64,
    /// Start of the run discarded before the statistics, s (≥ the ramp, < the record).
    pub transient_s: f64,
    /// The coefficients' band, rad/s: the components kept.
    pub band_rad_s: (f64, f64),
    /// Measured series to compare the run with (`validation`), on the record's clock.
    pub validation: Vec<(Quantity, MeasuredSeries)>,
    /// Edges of the bands of the spectral comparison, rad/s, increasing.
    pub validation_bands_rad_s: Vec<f64>,
}

/// A measured quantity a record run is compared on (`[record] validation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The chamber pressure p, Pa.
    PressurePa,
    /// The incident elevation η at the device, m.
    ElevationM,
}

impl Quantity {
    /// The name of the quantity in cases, files and result rows (`pressure_pa`, `elevation_m`).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::PressurePa => "pressure_pa",
            Quantity::ElevationM => "elevation_m",
        }
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::PressurePa => "Pa",
            Quantity::ElevationM => "m",
        }
    }
}

/// The label of a record's results (time-series file names): `record`.
pub const LABEL: &str = "record";

/// A record at the device: its components and the record's own spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordComponents {
    /// The components inside the band, at the device (x = 0).
    pub components: WaveComponents,
    /// Every discrete frequency ω_j = 2πj/T, 0 < j < N/2, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// The record's one-sided spectral density at ω_j, m²·s/rad.
    pub spectral_density_m2_s_rad: Vec<f64>,
}

/// A case's record moved from its probe to the device (a [`super::WaveInput`]).
#[derive(Debug, Clone, Copy)]
pub struct RecordAtDevice<'a> {
    /// The record, its probe and band.
    pub settings: &'a RecordSettings,
    /// Water depth h, m.
    pub water_depth_m: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
}

impl super::WaveInput for RecordAtDevice<'_> {
    fn components(&self) -> Result<WaveComponents> {
        let settings = self.settings;
        Ok(settings
            .record
            .components(
                settings.probe_x_m,
                settings.band_rad_s,
                self.water_depth_m,
                self.gravity_m_s2,
            )
            .components)
    }

    fn label(&self) -> String {
        LABEL.to_string()
    }
}

impl MeasuredRecord {
    /// Reads `time_s,elevation_m` rows (a header first; `#` lines are comments) from `path`.
    pub fn read(path: &Path) -> Result<MeasuredRecord> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// Parses the text of a record file (`path` names it in errors).
    pub fn parse(path: &Path, text: &str) -> Result<MeasuredRecord> {
        let series = parse_series(path, text, "elevation_m")?;
        Ok(MeasuredRecord {
            file: series.file,
            start_s: series.start_s,
            time_step_s: series.time_step_s,
            elevation_m: series.values,
        })
    }

    /// Length T = N Δt of the record (its period as a sum of components), s.
    pub fn duration_s(&self) -> f64 {
        self.elevation_m.len() as f64 * self.time_step_s
    }

    /// Frequency step Δω = 2π/T, rad/s.
    pub fn frequency_step_rad_s(&self) -> f64 {
        2.0 * PI / self.duration_s()
    }

    /// The record at the device: components at ω_j = jΔω inside `band_rad_s` (rad/s), moved from
    /// the probe at `probe_x_m` (m, relative to the device, along the waves' direction) by
    /// e^{+ik_j x_p} (module docs), in water of depth `water_depth_m` (m) and gravity
    /// `gravity_m_s2` (m/s²). The time origin is the first sample's.
    pub fn components(
        &self,
        probe_x_m: f64,
        band_rad_s: (f64, f64),
        water_depth_m: f64,
        gravity_m_s2: f64,
    ) -> RecordComponents {
        let n = self.elevation_m.len();
        let mut spectrum: Vec<Complex64> = self.elevation_m.iter().map(|&e| Complex64::new(e, 0.0)).collect();
        FftPlanner::new().plan_fft_forward(n).process(&mut spectrum);
        let step = self.frequency_step_rad_s();
        let mut omega_rad_s = Vec::with_capacity(n / 2);
        let mut spectral_density_m2_s_rad = Vec::with_capacity(n / 2);
        let mut kept = WaveComponents {
            omega_rad_s: Vec::new(),
            amplitude_m: Vec::new(),
            phase_rad: Vec::new(),
            fraction_of_m0: 0.0,
            repeat_period_s: self.duration_s(),
            band_rad_s,
            frequency_step_rad_s: step,
        };
        let (mut total, mut inside) = (0.0, 0.0);
        // j < N/2 strictly: the Nyquist bin has no phase to move.
        for (j, &coefficient) in spectrum.iter().enumerate().take(n.div_ceil(2)).skip(1) {
            let omega = j as f64 * step;
            let at_probe = coefficient * (2.0 / n as f64);
            let amplitude = at_probe.norm();
            let variance = 0.5 * amplitude * amplitude;
            omega_rad_s.push(omega);
            spectral_density_m2_s_rad.push(variance / step);
            total += variance;
            if omega < band_rad_s.0 || omega > band_rad_s.1 {
                continue;
            }
            inside += variance;
            let k = dispersion::wavenumber(omega, water_depth_m, gravity_m_s2);
            let at_device = at_probe * Complex64::from_polar(1.0, k * probe_x_m);
            kept.omega_rad_s.push(omega);
            kept.amplitude_m.push(amplitude);
            kept.phase_rad.push(at_device.arg().rem_euclid(2.0 * PI));
        }
        kept.fraction_of_m0 = if total > 0.0 { inside / total } else { 0.0 };
        RecordComponents {
            components: kept,
            omega_rad_s,
            spectral_density_m2_s_rad,
        }
    }
}

/// A measured series sampled uniformly: `values[n]` at `start_s + n time_step_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredSeries {
    /// The CSV file it was read from.
    pub file: PathBuf,
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling interval, s.
    pub time_step_s: f64,
    /// The samples, in the column's unit.
    pub values: Vec<f64>,
}

impl MeasuredSeries {
    /// The sample times, s.
    pub fn times_s(&self) -> Vec<f64> {
        (0..self.values.len())
            .map(|n| self.start_s + n as f64 * self.time_step_s)
            .collect()
    }
}

/// Reads a uniformly sampled series `time_s,<column>` from `path` (the rules of a record file).
pub fn read_series(path: &Path, column: &str) -> Result<MeasuredSeries> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    parse_series(path, &text, column)
}

/// Parses `time_s,<column>` rows (a header first; `#` lines are comments): at least
/// [`MINIMUM_SAMPLES`] finite samples, uniformly spaced in time to [`SAMPLING_TOLERANCE`].
pub fn parse_series(path: &Path, text: &str, column: &str) -> Result<MeasuredSeries> {
    let mut rows: Vec<(usize, f64, f64)> = Vec::new();
    let mut header = false;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        if !header {
            if fields.len() < 2 || fields[0] != "time_s" || fields[1] != column {
                return Err(Error::invalid(
                    path,
                    format!("line {number}"),
                    format!("the header must start with `time_s,{column}`, found `{trimmed}`"),
                ));
            }
            header = true;
            continue;
        }
        let value = |k: usize, name: &str| -> Result<f64> {
            let field = fields.get(k).copied().unwrap_or("");
            let x: f64 = field.parse().map_err(|_| {
                Error::invalid(
                    path,
                    format!("line {number}: {name}"),
                    format!("`{field}` is not a number"),
                )
            })?;
            if !x.is_finite() {
                return Err(Error::invalid(
                    path,
                    format!("line {number}: {name}"),
                    format!("must be finite, is {field}"),
                ));
            }
            Ok(x)
        };
        rows.push((number, value(0, "time_s")?, value(1, column)?));
    }
    if rows.len() < MINIMUM_SAMPLES {
        return Err(Error::invalid(
            path,
            column,
            format!(
                "a record needs at least {MINIMUM_SAMPLES} samples, the file has {}",
                rows.len()
            ),
        ));
    }
    let (first, last) = (rows[0].1, rows[rows.len() - 1].1);
    let time_step_s = (last - first) / (rows.len() - 1) as f64;
    if time_step_s <= 0.0 {
        return Err(Error::invalid(
            path,
            format!("line {}: time_s", rows[rows.len() - 1].0),
            format!(
                "times must increase: the last sample ({} s) is not after the first ({} s)",
                Number(last),
                Number(first)
            ),
        ));
    }
    for (n, &(number, t, _)) in rows.iter().enumerate() {
        let expected = first + n as f64 * time_step_s;
        if (t - expected).abs() > SAMPLING_TOLERANCE * time_step_s {
            return Err(Error::invalid(
                path,
                format!("line {number}: time_s"),
                format!(
                    "the sampling must be uniform (Δt = {} s from the first and last samples): t = {} s, expected {} s",
                    Number::significant(time_step_s, 6),
                    Number(t),
                    Number::significant(expected, 9)
                ),
            ));
        }
    }
    Ok(MeasuredSeries {
        file: path.to_path_buf(),
        start_s: first,
        time_step_s,
        values: rows.into_iter().map(|r| r.2).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(rows: &[(f64, f64)]) -> String {
        let mut s = String::from("# a record\ntime_s,elevation_m\n");
        for (t, e) in rows {
            s.push_str(&format!("{t},{e}\n"));
        }
        s
    }

    /// Components on the record's grid come back exactly (to rounding), moved to the device by
    /// e^{+ik x_p}: a probe 2 m upwave sees each component k·2 m of phase later.
    #[test]
    fn components_are_recovered_and_moved_to_the_device() {
        let n = 256;
        let dt = 0.05;
        let step = 2.0 * PI / (n as f64 * dt);
        let (h, g, x_p) = (0.75, 9.81, -2.0);
        let truth = [(20usize, 0.01, 0.3), (31, 0.004, 2.0), (45, 0.002, 5.5)];
        let rows: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let e = truth
                    .iter()
                    .map(|&(j, a, phi)| {
                        let w = j as f64 * step;
                        let k = dispersion::wavenumber(w, h, g);
                        a * (w * t - k * x_p + phi).cos()
                    })
                    .sum::<f64>();
                (t, e)
            })
            .collect();
        let record = MeasuredRecord::parse(Path::new("eta.csv"), &text(&rows)).expect("record");
        assert!((record.time_step_s - dt).abs() < 1e-15);
        let at_device = record.components(x_p, (0.0, 100.0), h, g);
        for &(j, a, phi) in &truth {
            let c = &at_device.components;
            assert!((c.amplitude_m[j - 1] - a).abs() < 1e-14, "{}", c.amplitude_m[j - 1]);
            let phase_error = (c.phase_rad[j - 1] - phi + PI).rem_euclid(2.0 * PI) - PI;
            assert!(phase_error.abs() < 1e-11, "{phase_error}");
        }
        let variance: f64 = truth.iter().map(|&(_, a, _)| 0.5 * a * a).sum();
        assert!((at_device.components.variance_m2() / variance - 1.0).abs() < 1e-12);
        let density: f64 = at_device.spectral_density_m2_s_rad.iter().sum::<f64>() * step;
        assert!((density / variance - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_records_name_the_line_and_the_rule() {
        let uniform: Vec<(f64, f64)> = (0..40).map(|i| (0.1 * i as f64, 0.0)).collect();
        let mut skewed = uniform.clone();
        skewed[10].0 += 0.01;
        let error = MeasuredRecord::parse(Path::new("eta.csv"), &text(&skewed))
            .expect_err("refused")
            .to_string();
        assert!(
            error.contains("eta.csv") && error.contains("line 13") && error.contains("uniform"),
            "{error}"
        );
        let error = MeasuredRecord::parse(Path::new("eta.csv"), &text(&uniform[..10]))
            .expect_err("refused")
            .to_string();
        assert!(error.contains("at least 32 samples"), "{error}");
        let mut infinite = text(&uniform);
        infinite = infinite.replacen("0.5,0", "0.5,inf", 1);
        let error = MeasuredRecord::parse(Path::new("eta.csv"), &infinite)
            .expect_err("refused")
            .to_string();
        assert!(
            error.contains("line 8: elevation_m") && error.contains("finite"),
            "{error}"
        );
        let error = MeasuredRecord::parse(Path::new("eta.csv"), "t,eta\n")
            .expect_err("refused")
            .to_string();
        assert!(
            error.contains("line 1") && error.contains("time_s,elevation_m"),
            "{error}"
        );
    }
}
