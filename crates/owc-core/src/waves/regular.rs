//! Regular waves: height H, frequency ω and heading β, η(t) = (H/2) cos ωt at the device
//! (x = 0). The amplitude H/2 is taken here and nowhere else ([`amplitude_m`]).
//!
//! The heading β is the direction the waves travel, in degrees from +x (the convention of the
//! coefficient files, docs/HYDRO_FORMATS.md, "Heading"). owc's coefficients hold the excitation
//! at two headings only, 0° (`excitation`) and 180° (`excitation_towards_negative_x`,
//! docs/HYDRO_TABLE.md): a regular wave takes one of those ([`HEADINGS_DEG`]), and the
//! excitation is that heading's, never interpolated between them (the model lives in the x–z
//! plane; an oblique wave's excitation is not in the table).

use super::components::WaveComponents;

/// The amplitude a = H/2 (m) of a regular wave of height H (m): the one place the factor is
/// taken (the frequency domain, the time domain, the power bounds and the stroke check call it).
pub fn amplitude_m(height_m: f64) -> f64 {
    height_m / 2.0
}

/// The headings a regular wave may take, degrees from +x: towards +x (the default) and towards
/// −x.
pub const HEADINGS_DEG: [f64; 2] = [0.0, 180.0];

/// The default heading, degrees: waves travelling towards +x.
pub const DEFAULT_HEADING_DEG: f64 = 0.0;

/// Whether the heading (degrees from +x) is the one towards −x, whose excitation is the
/// coefficients' `excitation_towards_negative_x`.
pub fn towards_negative_x(heading_deg: f64) -> bool {
    heading_deg == HEADINGS_DEG[1]
}

/// One regular wave of a case: its height, frequency and heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularWave {
    /// Wave height H, m.
    pub height_m: f64,
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Direction of travel β, degrees from +x: one of [`HEADINGS_DEG`]. It picks the excitation
    /// of the coefficients; η(t) at the device is the same.
    pub heading_deg: f64,
}

impl RegularWave {
    /// Its amplitude H/2, m.
    pub fn amplitude_m(&self) -> f64 {
        amplitude_m(self.height_m)
    }

    /// The label of its results (time-series file names): `omega_<ω to 4 decimals>`.
    pub fn label(&self) -> String {
        label(self.omega_rad_s)
    }

    /// The wave as one component of phase 0: η(t) = a cos ωt.
    pub fn components(&self) -> WaveComponents {
        WaveComponents {
            omega_rad_s: vec![self.omega_rad_s],
            amplitude_m: vec![self.amplitude_m()],
            phase_rad: vec![0.0],
            fraction_of_m0: 1.0,
            repeat_period_s: 2.0 * std::f64::consts::PI / self.omega_rad_s,
            band_rad_s: (self.omega_rad_s, self.omega_rad_s),
            frequency_step_rad_s: 0.0,
        }
    }
}

impl super::WaveInput for RegularWave {
    fn components(&self) -> crate::error::Result<WaveComponents> {
        Ok(RegularWave::components(self))
    }

    fn label(&self) -> String {
        RegularWave::label(self)
    }
}

/// The label of the regular wave of frequency ω (rad/s): `omega_<ω to 4 decimals>`.
pub fn label(omega_rad_s: f64) -> String {
    format!("omega_{omega_rad_s:.4}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_component_of_half_the_height() {
        let wave = RegularWave {
            height_m: 0.08,
            omega_rad_s: 4.98674,
            heading_deg: DEFAULT_HEADING_DEG,
        };
        let c = wave.components();
        assert_eq!(c.amplitude_m, vec![0.04]);
        assert!((c.variance_m2() - 0.08 * 0.08 / 8.0).abs() < 1e-18);
        assert_eq!(wave.label(), "omega_4.9867");
    }
}
