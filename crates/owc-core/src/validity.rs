//! The range of a linear answer (docs/CASE_FORMAT.md, `[validity]`): limits on the amplitudes
//! beyond which linear potential flow and the fixed-geometry chamber stop describing the device,
//! and the check of one response against them. A row beyond a limit is still reported (the
//! linear answer is what it is), with its ratios in the CSV, a count in the run's summary and a
//! mark on `owc plot`'s figures.
//!
//! - pitch: |ξ̂_pitch| ≤ `maximum_pitch_rad` (default 0.25 rad ≈ 14°: small-angle hydrostatics
//!   and a body-fixed waterplane; the seed's Fig. 13 device reached 3.8 rad in linear theory);
//! - relative stroke: |f_p·ξ̂| / S_w ≤ `maximum_relative_stroke_m` (default: the air column's
//!   height V₀/S_w — the water would reach the roof; give the duct mouth's or front wall's
//!   submergence if smaller, where air would escape under the wall);
//! - heave: |ξ̂_heave| ≤ `maximum_heave_m` (no default: the draft is not known to owc for a table;
//!   e.g. half the draft keeps the hull from emerging).

/// Default largest pitch amplitude of a linear answer, rad.
pub const DEFAULT_MAXIMUM_PITCH_RAD: f64 = 0.25;

/// The limits of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidityLimits {
    /// Largest pitch amplitude, rad.
    pub maximum_pitch_rad: f64,
    /// Largest amplitude of the water surface relative to the chamber, m.
    pub maximum_relative_stroke_m: f64,
    /// Largest heave amplitude, m (`None`: not checked).
    pub maximum_heave_m: Option<f64>,
}

/// How far one response goes towards each limit: amplitude over limit (> 1: beyond it);
/// `None` where the model holds the DOF fixed or the limit is not set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidityRatios {
    /// |ξ̂_pitch| / maximum_pitch_rad.
    pub pitch: Option<f64>,
    /// |stroke| / maximum_relative_stroke_m.
    pub relative_stroke: f64,
    /// |ξ̂_heave| / maximum_heave_m.
    pub heave: Option<f64>,
}

impl ValidityLimits {
    /// The ratios of a response: pitch and heave amplitudes (rad, m; `None` where fixed) and the
    /// relative stroke amplitude (m).
    pub fn ratios(&self, pitch_rad: Option<f64>, heave_m: Option<f64>, relative_stroke_m: f64) -> ValidityRatios {
        ValidityRatios {
            pitch: pitch_rad.map(|p| p / self.maximum_pitch_rad),
            relative_stroke: relative_stroke_m / self.maximum_relative_stroke_m,
            heave: heave_m.zip(self.maximum_heave_m).map(|(h, limit)| h / limit),
        }
    }
}

impl ValidityRatios {
    /// The names of the limits exceeded (`pitch`, `stroke`, `heave`), in that order.
    pub fn exceeded(&self) -> Vec<&'static str> {
        let mut names = Vec::new();
        if self.pitch.is_some_and(|r| r > 1.0) {
            names.push("pitch");
        }
        if self.relative_stroke > 1.0 {
            names.push("stroke");
        }
        if self.heave.is_some_and(|r| r > 1.0) {
            names.push("heave");
        }
        names
    }

    /// [`exceeded`](Self::exceeded) joined by `;` (empty within every limit).
    pub fn label(&self) -> &'static str {
        match (
            self.pitch.is_some_and(|r| r > 1.0),
            self.relative_stroke > 1.0,
            self.heave.is_some_and(|r| r > 1.0),
        ) {
            (false, false, false) => "",
            (true, false, false) => "pitch",
            (false, true, false) => "stroke",
            (false, false, true) => "heave",
            (true, true, false) => "pitch;stroke",
            (true, false, true) => "pitch;heave",
            (false, true, true) => "stroke;heave",
            (true, true, true) => "pitch;stroke;heave",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_and_the_limits_exceeded() {
        let limits = ValidityLimits {
            maximum_pitch_rad: 0.25,
            maximum_relative_stroke_m: 0.3,
            maximum_heave_m: None,
        };
        let within = limits.ratios(Some(0.2), Some(5.0), 0.15);
        assert_eq!(within.pitch, Some(0.8));
        assert_eq!(within.relative_stroke, 0.5);
        assert_eq!(within.heave, None);
        assert!(within.exceeded().is_empty());
        let beyond = limits.ratios(Some(3.8), None, 0.45);
        assert_eq!(beyond.exceeded(), ["pitch", "stroke"]);
        assert_eq!(beyond.label(), "pitch;stroke");
        assert_eq!(within.label(), "");
        let heave = ValidityLimits {
            maximum_heave_m: Some(0.1),
            ..limits
        };
        assert_eq!(heave.ratios(None, Some(0.2), 0.0).exceeded(), ["heave"]);
    }
}
