//! One-sided wave spectra of irregular seas (PHYSICS.md §11): Pierson–Moskowitz (Bretschneider),
//! JONSWAP and a tabulated spectrum; spectral moments, the periods Te and Tp, Hm0, the wave power
//! flux J, and the share of the energy inside a frequency band.
//!
//! Spectra are one-sided densities S(f) in m²/Hz; S(ω) = S(f)/2π in m²·s/rad. The parametric
//! shapes are normalized numerically so that 4√m0 equals the target Hm0 exactly: the usual
//! closed-form JONSWAP factor 1 − 0.287 ln γ is only an approximation of that normalization
//! ([`Spectrum::normalization_error_of_closed_form`](crate::spectrum::Spectrum::normalization_error_of_closed_form) reports how far it is off).

use std::f64::consts::PI;

use crate::waves;

/// Peak width σ of JONSWAP below the peak frequency.
pub const JONSWAP_SIGMA_BELOW_PEAK: f64 = 0.07;
/// Peak width σ of JONSWAP above the peak frequency.
pub const JONSWAP_SIGMA_ABOVE_PEAK: f64 = 0.09;
/// Lower end of the integration grid of a parametric spectrum, in units of f_p: below it the
/// factor exp(−(5/4)(f_p/f)⁴) is under e^−3900 (exactly zero in f64).
const GRID_START_OVER_PEAK: f64 = 0.15;
/// Upper end of the integration grid, in units of f_p; beyond it the f⁻⁵ tail is integrated in
/// closed form (the JONSWAP factor is 1 to 1e-300 there).
const GRID_END_OVER_PEAK: f64 = 12.0;
/// Simpson intervals of the integration grid (even).
const GRID_INTERVALS: usize = 4_000;

/// The shape of a spectrum.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Pierson–Moskowitz / Bretschneider in (Hm0, Tp).
    PiersonMoskowitz,
    /// JONSWAP with peak enhancement factor γ ∈ [1, 20].
    Jonswap {
        /// Peak enhancement factor γ, dimensionless.
        peak_enhancement: f64,
    },
    /// A tabulated S(f), linear between its points and zero outside them.
    Tabulated(TabulatedSpectrum),
}

/// A spectrum given as points (f, S(f)).
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedSpectrum {
    /// Frequencies f, Hz, strictly increasing, ≥ 0.
    pub frequency_hz: Vec<f64>,
    /// Densities S(f), m²/Hz, ≥ 0.
    pub density_m2_hz: Vec<f64>,
}

impl TabulatedSpectrum {
    fn density(&self, f: f64) -> f64 {
        let fs = &self.frequency_hz;
        if fs.is_empty() || f < fs[0] || f > fs[fs.len() - 1] {
            return 0.0;
        }
        let k = fs.partition_point(|&x| x <= f).clamp(1, fs.len() - 1);
        let (f0, f1) = (fs[k - 1], fs[k]);
        let (s0, s1) = (self.density_m2_hz[k - 1], self.density_m2_hz[k]);
        if f1 == f0 {
            return s1;
        }
        s0 + (s1 - s0) * (f - f0) / (f1 - f0)
    }

    /// ∫ w(f) S(f) df over the table, S linear between points, by Simpson on each interval
    /// split in `pieces` (w smooth).
    fn integrate(&self, weight: impl Fn(f64) -> f64) -> f64 {
        let fs = &self.frequency_hz;
        let pieces = 16;
        let mut total = 0.0;
        for k in 1..fs.len() {
            let (a, b) = (fs[k - 1], fs[k]);
            total += simpson(|f| weight(f) * self.density(f), a, b, pieces);
        }
        total
    }
}

/// A one-sided wave spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Its shape.
    pub shape: Shape,
    /// Peak period Tp, s (for a table: the period of its largest density).
    pub peak_period_s: f64,
    /// The factor that makes 4√m0 equal the target Hm0 (parametric shapes; 1 for a table).
    normalization: f64,
    /// The target significant wave height, m.
    target_hm0_m: f64,
}

/// The default JONSWAP γ of IEC TS 62600-2 / DNV-RP-C205 from Tp/√Hm0 (s/√m):
/// 5 up to 3.6, exp(5.75 − 1.15 Tp/√Hm0) up to 5, 1 above.
pub fn default_peak_enhancement(hm0_m: f64, tp_s: f64) -> f64 {
    let ratio = tp_s / hm0_m.sqrt();
    if ratio <= 3.6 {
        5.0
    } else if ratio <= 5.0 {
        (5.75 - 1.15 * ratio).exp()
    } else {
        1.0
    }
}

/// Pierson–Moskowitz S(f) (m²/Hz) of height Hm0 (m) and peak frequency f_p (Hz).
fn pierson_moskowitz(f: f64, hm0_m: f64, peak_hz: f64) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    let ratio = peak_hz / f;
    let ratio4 = ratio * ratio * ratio * ratio;
    5.0 / 16.0 * hm0_m * hm0_m * ratio4 / f * (-1.25 * ratio4).exp()
}

/// The JONSWAP peak factor γ^r(f).
fn peak_factor(f: f64, peak_hz: f64, gamma: f64) -> f64 {
    if gamma == 1.0 {
        return 1.0;
    }
    let sigma = if f <= peak_hz {
        JONSWAP_SIGMA_BELOW_PEAK
    } else {
        JONSWAP_SIGMA_ABOVE_PEAK
    };
    let x = (f - peak_hz) / (sigma * peak_hz);
    gamma.powf((-0.5 * x * x).exp())
}

/// Composite Simpson rule of `f` on [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = n + n % 2;
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

impl Spectrum {
    /// Pierson–Moskowitz of significant height Hm0 (m) and peak period Tp (s).
    pub fn pierson_moskowitz(hm0_m: f64, tp_s: f64) -> Spectrum {
        Spectrum::parametric(Shape::PiersonMoskowitz, hm0_m, tp_s)
    }

    /// JONSWAP of Hm0 (m), Tp (s) and peak enhancement γ.
    pub fn jonswap(hm0_m: f64, tp_s: f64, peak_enhancement: f64) -> Spectrum {
        Spectrum::parametric(Shape::Jonswap { peak_enhancement }, hm0_m, tp_s)
    }

    /// A tabulated spectrum (taken as it is: its Hm0 is 4√m0 of the table).
    pub fn tabulated(table: TabulatedSpectrum) -> Spectrum {
        let peak = table
            .frequency_hz
            .iter()
            .zip(&table.density_m2_hz)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(&f, _)| f)
            .unwrap_or(f64::NAN);
        let mut spectrum = Spectrum {
            shape: Shape::Tabulated(table),
            peak_period_s: 1.0 / peak,
            normalization: 1.0,
            target_hm0_m: 0.0,
        };
        spectrum.target_hm0_m = spectrum.significant_wave_height_m();
        spectrum
    }

    /// A parametric shape (not a table) given its energy period Te (s) instead of Tp: Tp follows
    /// from the shape's own ratio Te/Tp, computed, not assumed.
    pub fn from_energy_period(shape: Shape, hm0_m: f64, te_s: f64) -> Spectrum {
        let unit = Spectrum::parametric(shape.clone(), 1.0, 1.0);
        let ratio = unit.energy_period_s();
        Spectrum::parametric(shape, hm0_m, te_s / ratio)
    }

    fn parametric(shape: Shape, hm0_m: f64, tp_s: f64) -> Spectrum {
        let mut spectrum = Spectrum {
            shape,
            peak_period_s: tp_s,
            normalization: 1.0,
            target_hm0_m: hm0_m,
        };
        let raw_m0 = spectrum.moment(0);
        spectrum.normalization = hm0_m * hm0_m / 16.0 / raw_m0;
        spectrum
    }

    /// Peak frequency f_p = 1/Tp, Hz.
    pub fn peak_frequency_hz(&self) -> f64 {
        1.0 / self.peak_period_s
    }

    /// The target Hm0, m.
    pub fn target_hm0_m(&self) -> f64 {
        self.target_hm0_m
    }

    /// The JONSWAP γ (1 for Pierson–Moskowitz, `None` for a table).
    pub fn peak_enhancement(&self) -> Option<f64> {
        match self.shape {
            Shape::PiersonMoskowitz => Some(1.0),
            Shape::Jonswap { peak_enhancement } => Some(peak_enhancement),
            Shape::Tabulated(_) => None,
        }
    }

    /// S(f), m²/Hz.
    pub fn density_hz(&self, f_hz: f64) -> f64 {
        let peak = self.peak_frequency_hz();
        match &self.shape {
            Shape::PiersonMoskowitz => self.normalization * pierson_moskowitz(f_hz, self.target_hm0_m, peak),
            Shape::Jonswap { peak_enhancement } => {
                self.normalization
                    * pierson_moskowitz(f_hz, self.target_hm0_m, peak)
                    * peak_factor(f_hz, peak, *peak_enhancement)
            }
            Shape::Tabulated(table) => table.density(f_hz),
        }
    }

    /// S(ω) = S(f)/2π, m²·s/rad.
    pub fn density_rad(&self, omega_rad_s: f64) -> f64 {
        self.density_hz(omega_rad_s / (2.0 * PI)) / (2.0 * PI)
    }

    /// ∫ w(f) S(f) df over all f, for a weight w that behaves like c fⁿ (n < 4) at high f, with
    /// `(c, n)` = `tail_power`: beyond the grid the f⁻⁵ tail is integrated in closed form, with
    /// the first-order term of exp(−α f⁻⁴) (α = (5/4) f_p⁴), so the tail's error is O(α² F⁻⁸).
    fn integrate(&self, weight: impl Fn(f64) -> f64, tail_power: (f64, i32)) -> f64 {
        match &self.shape {
            Shape::Tabulated(table) => table.integrate(weight),
            _ => {
                let peak = self.peak_frequency_hz();
                let (a, b) = (GRID_START_OVER_PEAK * peak, GRID_END_OVER_PEAK * peak);
                let body = simpson(|f| weight(f) * self.density_hz(f), a, b, GRID_INTERVALS);
                let hm0 = self.target_hm0_m;
                let tail_scale = self.normalization * 5.0 / 16.0 * hm0 * hm0 * peak.powi(4);
                let (c, n) = tail_power;
                let alpha = 1.25 * peak.powi(4);
                // ∫_F^∞ fⁿ⁻⁵ (1 − α f⁻⁴) df = F^(n−4)/(4 − n) − α F^(n−8)/(8 − n).
                let tail = b.powi(n - 4) / (4 - n) as f64 - alpha * b.powi(n - 8) / (8 - n) as f64;
                body + tail_scale * c * tail
            }
        }
    }

    /// Spectral moment m_n = ∫ fⁿ S(f) df, m²·Hzⁿ, for n = −1, 0, 1, 2.
    pub fn moment(&self, n: i32) -> f64 {
        self.integrate(|f| f.powi(n), (1.0, n))
    }

    /// Significant wave height Hm0 = 4√m0, m.
    pub fn significant_wave_height_m(&self) -> f64 {
        4.0 * self.moment(0).sqrt()
    }

    /// Energy period Te = m₋₁/m0, s.
    pub fn energy_period_s(&self) -> f64 {
        self.moment(-1) / self.moment(0)
    }

    /// Mean wave power flux per metre of crest J = ρ g ∫ S(f) c_g(f) df in depth h, W/m.
    pub fn power_flux_w_m(&self, water_depth_m: f64, water_density_kg_m3: f64, gravity_m_s2: f64) -> f64 {
        let group_velocity = |f: f64| {
            if f <= 0.0 {
                return 0.0;
            }
            let omega = 2.0 * PI * f;
            let k = waves::wavenumber(omega, water_depth_m, gravity_m_s2);
            waves::group_velocity(omega, k, water_depth_m)
        };
        // At 12 f_p the water is deep unless the sea is extremely shallow: c_g = g/(4π f) there;
        // otherwise c_g → √(gh).
        let end = GRID_END_OVER_PEAK * self.peak_frequency_hz();
        let deep = waves::wavenumber(2.0 * PI * end, water_depth_m, gravity_m_s2) * water_depth_m > 10.0;
        let tail = if deep {
            (gravity_m_s2 / (4.0 * PI), -1)
        } else {
            ((gravity_m_s2 * water_depth_m).sqrt(), 0)
        };
        water_density_kg_m3 * gravity_m_s2 * self.integrate(group_velocity, tail)
    }

    /// The share of m0 between the frequencies ω_lo and ω_hi (rad/s), dimensionless.
    pub fn fraction_within(&self, omega_lo_rad_s: f64, omega_hi_rad_s: f64) -> f64 {
        let (lo, hi) = (omega_lo_rad_s / (2.0 * PI), omega_hi_rad_s / (2.0 * PI));
        let inside = match &self.shape {
            Shape::Tabulated(table) => {
                let clipped = TabulatedSpectrum {
                    frequency_hz: std::iter::once(lo)
                        .chain(table.frequency_hz.iter().copied().filter(|&f| f > lo && f < hi))
                        .chain(std::iter::once(hi))
                        .collect(),
                    density_m2_hz: Vec::new(),
                };
                let mut total = 0.0;
                for k in 1..clipped.frequency_hz.len() {
                    total += simpson(
                        |f| table.density(f),
                        clipped.frequency_hz[k - 1],
                        clipped.frequency_hz[k],
                        16,
                    );
                }
                total
            }
            _ => simpson(|f| self.density_hz(f), lo, hi, GRID_INTERVALS),
        };
        inside / self.moment(0)
    }

    /// |N_closed / N − 1|: how far the closed-form JONSWAP normalization 1 − 0.287 ln γ is from
    /// the exact one (0 for Pierson–Moskowitz; `None` for a table).
    pub fn normalization_error_of_closed_form(&self) -> Option<f64> {
        match self.shape {
            Shape::PiersonMoskowitz => Some((self.normalization - 1.0).abs()),
            Shape::Jonswap { peak_enhancement } => {
                Some(((1.0 - 0.287 * peak_enhancement.ln()) / self.normalization - 1.0).abs())
            }
            Shape::Tabulated(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gamma_function(x: f64) -> f64 {
        // Lanczos (g = 7, n = 9), accurate to ~1e-15 for x > 0.5.
        const C: [f64; 9] = [
            0.999_999_999_999_809_9,
            676.520_368_121_885_1,
            -1_259.139_216_722_402_8,
            771.323_428_777_653_1,
            -176.615_029_162_140_6,
            12.507_343_278_686_905,
            -0.138_571_095_265_720_12,
            9.984_369_578_019_572e-6,
            1.505_632_735_149_311_6e-7,
        ];
        let x = x - 1.0;
        let t = x + 7.5;
        let mut a = C[0];
        for (i, c) in C.iter().enumerate().skip(1) {
            a += c / (x + i as f64);
        }
        (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }

    #[test]
    fn pierson_moskowitz_energy_period_has_its_closed_form() {
        // m_n ∝ Γ(1 − n/4) α^((n−4)/4) with α = (5/4) f_p⁴, so Te/Tp = (4/5)^¼ Γ(5/4) = 0.8572.
        let expected = 0.8f64.powf(0.25) * gamma_function(1.25);
        for (hm0, tp) in [(1.0, 1.0), (2.5, 9.0), (0.1, 1.3)] {
            let s = Spectrum::pierson_moskowitz(hm0, tp);
            assert!(
                (s.energy_period_s() / tp - expected).abs() < 1e-9,
                "{}",
                s.energy_period_s() / tp
            );
            // PM needs no renormalization: its closed form is exact.
            assert!(s.normalization_error_of_closed_form().expect("parametric") < 1e-9);
        }
        assert!((expected - 0.857_2).abs() < 1e-4);
    }

    #[test]
    fn achieved_hm0_equals_the_target_and_the_closed_form_normalization_is_approximate() {
        for gamma in [1.0, 2.0, 3.3, 7.0, 20.0] {
            let s = Spectrum::jonswap(2.0, 8.0, gamma);
            assert!((s.significant_wave_height_m() / 2.0 - 1.0).abs() < 1e-12);
            let error = s.normalization_error_of_closed_form().expect("parametric");
            // 1 − 0.287 ln γ is a fit (Goda); it is good to a few per cent up to γ ≈ 10.
            if gamma <= 7.0 {
                assert!(error < 0.03, "γ = {gamma}: {error}");
            }
        }
    }

    #[test]
    fn jonswap_with_gamma_one_is_pierson_moskowitz() {
        let (j, p) = (Spectrum::jonswap(1.5, 7.0, 1.0), Spectrum::pierson_moskowitz(1.5, 7.0));
        for k in 1..200 {
            let f = 0.01 * k as f64;
            assert!((j.density_hz(f) - p.density_hz(f)).abs() <= 1e-14 * p.density_hz(f).max(1e-300));
        }
    }

    #[test]
    fn deep_water_power_flux_matches_the_closed_form() {
        let (rho, g) = (1025.0, 9.81);
        for s in [Spectrum::pierson_moskowitz(2.0, 8.0), Spectrum::jonswap(3.0, 10.0, 3.3)] {
            let te = s.energy_period_s();
            let hm0 = s.significant_wave_height_m();
            let closed = rho * g * g * hm0 * hm0 * te / (64.0 * PI);
            let j = s.power_flux_w_m(5000.0, rho, g);
            assert!((j / closed - 1.0).abs() < 1e-6, "{j} vs {closed}");
            // In shallower water c_g < its deep-water value near the peak: J is smaller … but at
            // kh ≈ 1.4 the group velocity exceeds the deep value; check only that it differs.
            assert!((s.power_flux_w_m(20.0, rho, g) / closed - 1.0).abs() > 1e-3);
        }
    }

    #[test]
    fn a_tabulated_copy_gives_the_same_moments() {
        let built_in = Spectrum::jonswap(1.0, 6.0, 3.3);
        let f: Vec<f64> = (0..=8000).map(|k| 0.02 + k as f64 * 0.0005).collect();
        let table = TabulatedSpectrum {
            density_m2_hz: f.iter().map(|&x| built_in.density_hz(x)).collect(),
            frequency_hz: f,
        };
        let copy = Spectrum::tabulated(table);
        assert!((copy.significant_wave_height_m() / built_in.significant_wave_height_m() - 1.0).abs() < 1e-5);
        assert!((copy.energy_period_s() / built_in.energy_period_s() - 1.0).abs() < 1e-5);
        // The table's peak is its largest point: within half a grid step (0.00025 Hz) of f_p.
        assert!((1.0 / copy.peak_period_s - 1.0 / 6.0).abs() <= 0.00025 + 1e-12);
    }

    #[test]
    fn from_energy_period_uses_the_shapes_own_ratio() {
        for gamma in [1.0, 3.3, 10.0] {
            let s = Spectrum::from_energy_period(
                Shape::Jonswap {
                    peak_enhancement: gamma,
                },
                2.0,
                7.5,
            );
            assert!((s.energy_period_s() / 7.5 - 1.0).abs() < 1e-10);
        }
        // The ratio moves with γ: a peakier spectrum has Te closer to Tp.
        let ratio = |g: f64| Spectrum::jonswap(1.0, 1.0, g).energy_period_s();
        assert!(ratio(1.0) < ratio(3.3) && ratio(3.3) < ratio(10.0));
    }

    #[test]
    fn the_default_gamma_follows_the_iec_rule() {
        assert_eq!(default_peak_enhancement(1.0, 3.0), 5.0);
        assert!((default_peak_enhancement(1.0, 4.5) - (5.75f64 - 1.15 * 4.5).exp()).abs() < 1e-15);
        assert_eq!(default_peak_enhancement(1.0, 6.0), 1.0);
    }

    #[test]
    fn the_band_fraction_is_one_over_everything_and_small_far_away() {
        let s = Spectrum::jonswap(1.0, 8.0, 3.3);
        let w_p = 2.0 * PI / 8.0;
        assert!((s.fraction_within(0.1 * w_p, 12.0 * w_p) - 1.0).abs() < 1e-3);
        assert!(s.fraction_within(3.0 * w_p, 12.0 * w_p) < 0.02);
    }
}
