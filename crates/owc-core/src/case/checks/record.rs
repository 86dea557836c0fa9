//! `[record]`: a measured η(t) (docs/RECORDS.md), read and checked with the case: its file's
//! sampling ([`MeasuredRecord::read`]), where its probe stands, the run's time step, ramp and
//! transient, and the share of its variance inside the coefficients' band.
//!
//! `[record]` is a registered wave input ([`Record`], listed in [`crate::case::wave_inputs`]):
//! its section's mirror is [`RecordSection`] (beside the record in [`crate::waves::record`]), and
//! its check, the files it names and its scaling rules are here.

use super::{Checker, WaveInputContext, WaveInputSection};
use crate::error::{Error, Number, Result};
use crate::froude::{Rule, METRE, SECOND};
use crate::time_domain::RadiationKind;
use crate::waves::record::{read_series, MeasuredRecord, MeasuredSeries, Quantity, RecordSection, RecordSettings};

/// Farthest a probe may stand from the device, m.
pub const MAXIMUM_PROBE_DISTANCE_M: f64 = 1e4;
/// The least share of the record's variance the coefficients' band must hold: the components
/// outside it are left out (the time domain has no X(ω) there).
pub const MINIMUM_FRACTION_IN_BAND: f64 = 0.99;

/// `[record]`, a registered wave input.
pub(crate) struct Record;

impl WaveInputSection for Record {
    type Section = RecordSection;
    type Settings = RecordSettings;
    const SECTIONS: &'static [&'static str] = &["record"];
    const SCALING: &'static [(&'static str, Rule)] = &[
        ("record.file", Rule::Refused(REFUSED_BY_SCALE)),
        ("record.probe_x_m", Rule::Scaled(METRE)),
        ("record.time_step_s", Rule::Scaled(SECOND)),
        ("record.ramp_s", Rule::Scaled(SECOND)),
        ("record.transient_s", Rule::Scaled(SECOND)),
        ("record.validation", Rule::Refused(REFUSED_BY_SCALE)),
    ];

    fn input_files(section: &RecordSection) -> Vec<&str> {
        let validation = section.validation.as_ref();
        [
            Some(section.file.as_str()),
            validation.and_then(|v| v.pressure_pa.as_deref()),
            validation.and_then(|v| v.elevation_m.as_deref()),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn check(check: &Checker<'_>, section: &RecordSection, context: &WaveInputContext<'_>) -> Result<RecordSettings> {
        check.record(section, context)
    }
}

/// Why `owc scale` refuses `record.file` and `record.validation`.
const REFUSED_BY_SCALE: &str = "`owc scale` does not rewrite a measured record (its times would scale by λ^½, its elevations by λ): leave `[record]` out of the case to scale it, and scale the record yourself";

impl Checker<'_> {
    /// The `[record]`: only with the time domain and radiation memory; `context.band_rad_s` is
    /// the coefficients' band.
    fn record(&self, section: &RecordSection, context: &WaveInputContext<'_>) -> Result<RecordSettings> {
        let WaveInputContext {
            time_domain,
            radiation,
            band_rad_s: band,
            environment,
        } = *context;
        if time_domain.is_none() {
            return Err(self.invalid(
                "record",
                "a record drives the time domain: set `solve.time_domain = true`".into(),
            ));
        }
        if radiation == RadiationKind::Constant {
            return Err(self.invalid(
                "time_domain.radiation",
                "a record is a sea of many frequencies, which needs radiation memory: set `radiation = \"state_space\"` or `\"convolution\"`".into(),
            ));
        }
        let folder = self.path.parent().unwrap_or(std::path::Path::new("."));
        let record = MeasuredRecord::read(&folder.join(&section.file))?;
        let probe_x_m = section.probe_x_m;
        if probe_x_m.is_nan() || probe_x_m.abs() > MAXIMUM_PROBE_DISTANCE_M {
            return Err(self.invalid(
                "record.probe_x_m",
                format!(
                    "must be finite and within {} m of the device, is {} m",
                    Number(MAXIMUM_PROBE_DISTANCE_M),
                    Number(probe_x_m)
                ),
            ));
        }
        let duration = record.duration_s();
        let time_step_s = section.time_step_s.unwrap_or(record.time_step_s);
        if !(time_step_s > 0.0 && time_step_s <= record.time_step_s) {
            return Err(self.invalid(
                "record.time_step_s",
                format!(
                    "must be positive and at most the record's sampling interval {} s, is {} s",
                    Number::significant(record.time_step_s, 6),
                    Number(time_step_s)
                ),
            ));
        }
        let ramp_s = section.ramp_s.unwrap_or(duration / 16.0);
        let transient_s = section.transient_s.unwrap_or((duration / 8.0).max(ramp_s));
        if !(ramp_s >= 0.0 && ramp_s <= transient_s && transient_s < duration) {
            return Err(self.invalid(
                "record.transient_s",
                format!(
                    "needs 0 ≤ ramp ({} s) ≤ transient ({} s) < the record's length {} s",
                    Number(ramp_s),
                    Number(transient_s),
                    Number::significant(duration, 6)
                ),
            ));
        }
        let settings = RecordSettings {
            record,
            probe_x_m,
            time_step_s,
            ramp_s,
            transient_s,
            band_rad_s: band,
            validation: Vec::new(),
            validation_bands_rad_s: Vec::new(),
        };
        let at_device =
            settings
                .record
                .components(probe_x_m, band, environment.water_depth_m, environment.gravity_m_s2);
        let fraction = at_device.components.fraction_of_m0;
        if fraction.is_nan() || fraction < MINIMUM_FRACTION_IN_BAND {
            return Err(Error::invalid(
                &settings.record.file,
                "elevation_m",
                format!(
                    "the coefficients' band {}–{} rad/s holds {} % of the record's variance, at least {} % needed: the time domain has no excitation outside it",
                    Number::significant(band.0, 4),
                    Number::significant(band.1, 4),
                    Number::significant(100.0 * fraction, 4),
                    Number(100.0 * MINIMUM_FRACTION_IN_BAND)
                ),
            ));
        }
        let mut settings = settings;
        if let Some(validation) = &section.validation {
            for (quantity, name) in [
                (Quantity::PressurePa, &validation.pressure_pa),
                (Quantity::ElevationM, &validation.elevation_m),
            ] {
                if let Some(name) = name {
                    let series = read_series(&folder.join(name), quantity.name())?;
                    self.overlaps(&settings, quantity, &series)?;
                    settings.validation.push((quantity, series));
                }
            }
            if settings.validation.is_empty() {
                return Err(self.invalid(
                    "record.validation",
                    "names no measured series: give `pressure_pa` or `elevation_m`".into(),
                ));
            }
            let components = &at_device.components;
            let m0: f64 = components.variance_m2();
            let m1: f64 = components
                .omega_rad_s
                .iter()
                .zip(&components.amplitude_m)
                .map(|(w, a)| 0.5 * a * a * w)
                .sum();
            let nyquist = settings
                .validation
                .iter()
                .map(|(_, s)| std::f64::consts::PI / s.time_step_s)
                .fold(f64::INFINITY, f64::min);
            let edges = match &validation.bands_rad_s {
                Some(edges) => edges.clone(),
                None => {
                    let mean = m1 / m0;
                    let mut edges = vec![0.0];
                    edges.extend([0.5, 0.8, 1.25, 2.0].iter().map(|r| r * mean).filter(|&w| w < nyquist));
                    edges.push(nyquist);
                    edges
                }
            };
            if edges.len() < 2
                || edges.iter().any(|w| !w.is_finite() || *w < 0.0)
                || edges.windows(2).any(|e| e[1] <= e[0])
            {
                return Err(self.invalid(
                    "record.validation.bands_rad_s",
                    "must hold at least two finite frequencies ≥ 0 rad/s, strictly increasing".into(),
                ));
            }
            settings.validation_bands_rad_s = edges;
        }
        Ok(settings)
    }

    /// A measured series must hold at least [`crate::waves::record::MINIMUM_SAMPLES`] samples
    /// inside the run's statistics' window on the record's clock.
    fn overlaps(&self, settings: &RecordSettings, quantity: Quantity, series: &MeasuredSeries) -> Result<()> {
        let from = settings.record.start_s + settings.transient_s;
        let to = settings.record.start_s + settings.record.duration_s() - settings.time_step_s;
        let (first, last) = (
            series.start_s,
            series.start_s + (series.values.len() - 1) as f64 * series.time_step_s,
        );
        let inside = series.times_s().iter().filter(|&&t| t >= from && t <= to).count();
        if inside < crate::waves::record::MINIMUM_SAMPLES {
            return Err(self.invalid(
                &format!("record.validation.{}", quantity.name()),
                format!(
                    "{}: the series spans {}–{} s, the run's statistics {}–{} s on the record's clock: at least {} of its samples must lie inside them",
                    series.file.display(),
                    Number::significant(first, 6),
                    Number::significant(last, 6),
                    Number::significant(from, 6),
                    Number::significant(to, 6),
                    crate::waves::record::MINIMUM_SAMPLES
                ),
            ));
        }
        Ok(())
    }
}
