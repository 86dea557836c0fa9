//! Richardson extrapolation of the section coefficients from three nested mesh levels h, h/2,
//! h/4, with the order observed per entry and an error estimate per entry
//! (docs/SECTION_SOLVER.md, "Accuracy").
//!
//! Every real component c (an entry of A or B, the real or imaginary part of an entry of X) is
//! taken from its values c₁, c₂, c₄ on the three levels. With d₁ = c₁ − c₂ and d₂ = c₂ − c₄, a
//! power law c(h) = c* + a h^p gives d₁/d₂ = 2^p: the observed order is p = log₂(d₁/d₂), and
//! c* = c₄ − d₂/(2^p − 1).
//!
//! Measured on four sections (two-wall OWCs symmetric and not, at 2.5–10 rad/s, and a BBDB),
//! the observed order drifts upwards with refinement — median 1.75 from h, h/2, h/4, 1.85 from
//! h/2, h/4, h/8 and 1.88 from h/4, h/8, h/16 — towards the order 2 of constant panels with
//! midpoint collocation on the graded meshes: the coarse level is not yet asymptotic, and the
//! raw observed order under-corrects. So the value uses the two finest levels with the observed
//! order clamped to [`ASYMPTOTIC_ORDERS`], and the error estimate is the spread of the
//! extrapolations over the orders the entry may really have: from the smaller of the observed
//! order and the band's lower end to the larger of it and the band's upper end,
//!     e = |d₂| (1/(2^p_lo − 1) − 1/(2^p_hi − 1)) + noise.
//! The observed order means nothing when the two differences change sign or p lies outside
//! [`MEANINGFUL_ORDERS`] (rounding, or an entry passing through zero): then the value uses
//! [`super::bem::RICHARDSON_ORDER`] and the error estimate is inflated to the largest
//! level-to-level change max(|d₁|, |d₂|). `noise` is [`NOISE_FRACTION`] of the entry's natural
//! scale (√|M_ii M_jj| for A and B, the larger |X_j| of the two wave directions for X): the level
//! of the non-asymptotic scatter between levels h/4 … h/16.
//!
//! Against references from levels h/4, h/8, h/16 (the same rule one more level up), the
//! estimate bounds the actual error of every entry above 1 % of its largest magnitude, being
//! 4–8 times the actual error in the median (docs/SECTION_SOLVER.md, "Accuracy").

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::bem::RICHARDSON_ORDER;
use super::Coefficients;

/// Orders an observed order is clamped to for the value (the asymptotic range of the method).
pub const ASYMPTOTIC_ORDERS: (f64, f64) = (1.8, 2.0);
/// Observed orders outside this range are not meaningful: the entry falls back.
pub const MEANINGFUL_ORDERS: (f64, f64) = (1.0, 3.0);
/// Non-asymptotic scatter of the levels, as a fraction of an entry's natural scale.
pub const NOISE_FRACTION: f64 = 5e-5;

/// The estimated absolute discretization error of every entry of a database, per frequency: the
/// same shapes and units as the entries of A, B and |X| it belongs to (|ΔX| for the complex X).
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorEstimate {
    /// Error of A(ω), per frequency.
    pub added_mass: Vec<DMatrix<f64>>,
    /// Error of B(ω), per frequency.
    pub radiation_damping: Vec<DMatrix<f64>>,
    /// Error |ΔX| of X(ω) for waves towards +x, per frequency.
    pub excitation: Vec<DVector<f64>>,
    /// Error |ΔX| of X(ω) for waves towards −x, per frequency.
    pub excitation_towards_negative_x: Vec<DVector<f64>>,
    /// Real components whose observed order was not meaningful (fell back to the fixed order).
    pub fallbacks: usize,
    /// Real components extrapolated.
    pub components: usize,
}

/// One extrapolated real component from its values on h, h/2, h/4, with the noise floor of
/// its entry: value, error estimate, whether it fell back.
fn component(c1: f64, c2: f64, c4: f64, noise: f64) -> (f64, f64, bool) {
    let (d1, d2) = (c1 - c2, c2 - c4);
    let correction = |order: f64| d2 / (2f64.powf(order) - 1.0);
    let observed = if d1 * d2 > 0.0 { (d1 / d2).log2() } else { f64::NAN };
    if (MEANINGFUL_ORDERS.0..=MEANINGFUL_ORDERS.1).contains(&observed) {
        let (low, high) = ASYMPTOTIC_ORDERS;
        let value = c4 - correction(observed.clamp(low, high));
        let spread = (correction(observed.min(low)) - correction(observed.max(high))).abs();
        (value, spread + noise, false)
    } else {
        (c4 - correction(RICHARDSON_ORDER), d1.abs().max(d2.abs()) + noise, true)
    }
}

/// Extrapolates every frequency's coefficients from the coarse, fine and finest levels.
pub(crate) fn extrapolate(
    coarse: &[Coefficients],
    fine: &[Coefficients],
    finest: &[Coefficients],
) -> (Vec<Coefficients>, ErrorEstimate) {
    let mut estimate = ErrorEstimate {
        added_mass: Vec::new(),
        radiation_damping: Vec::new(),
        excitation: Vec::new(),
        excitation_towards_negative_x: Vec::new(),
        fallbacks: 0,
        components: 0,
    };
    let mut values = Vec::with_capacity(finest.len());
    let count = |fell_back: bool, estimate: &mut ErrorEstimate| {
        estimate.components += 1;
        if fell_back {
            estimate.fallbacks += 1;
        }
    };
    for ((c1, c2), c4) in coarse.iter().zip(fine).zip(finest) {
        let mut matrices = Vec::new();
        for (m1, m2, m4) in [(&c1.0, &c2.0, &c4.0), (&c1.1, &c2.1, &c4.1)] {
            let mut value = m4.clone();
            let mut error = DMatrix::zeros(m4.nrows(), m4.ncols());
            for i in 0..m4.nrows() {
                for j in 0..m4.ncols() {
                    let noise = NOISE_FRACTION * (m4[(i, i)] * m4[(j, j)]).abs().sqrt();
                    let (v, e, fell_back) = component(m1[(i, j)], m2[(i, j)], m4[(i, j)], noise);
                    value[(i, j)] = v;
                    error[(i, j)] = e;
                    count(fell_back, &mut estimate);
                }
            }
            matrices.push((value, error));
        }
        let mut forces = Vec::new();
        for (x1, x2, x4) in [(&c1.2, &c2.2, &c4.2), (&c1.3, &c2.3, &c4.3)] {
            let mut value = x4.clone();
            let mut error = DVector::zeros(x4.len());
            for k in 0..x4.len() {
                let noise = NOISE_FRACTION * c4.2[k].norm().max(c4.3[k].norm());
                let (re, error_re, fell_back_re) = component(x1[k].re, x2[k].re, x4[k].re, noise);
                let (im, error_im, fell_back_im) = component(x1[k].im, x2[k].im, x4[k].im, noise);
                value[k] = Complex64::new(re, im);
                error[k] = error_re.hypot(error_im);
                count(fell_back_re, &mut estimate);
                count(fell_back_im, &mut estimate);
            }
            forces.push((value, error));
        }
        let (b, b_error) = matrices.pop().expect("two matrices");
        let (a, a_error) = matrices.pop().expect("two matrices");
        let (x_neg, x_neg_error) = forces.pop().expect("two directions");
        let (x_pos, x_pos_error) = forces.pop().expect("two directions");
        estimate.added_mass.push(a_error);
        estimate.radiation_damping.push(b_error);
        estimate.excitation.push(x_pos_error);
        estimate.excitation_towards_negative_x.push(x_neg_error);
        values.push((a, b, x_pos, x_neg));
    }
    (values, estimate)
}

/// Entries that count for the accuracy criterion: larger than this fraction of the largest
/// magnitude of the same entry over the frequencies.
pub const SIGNIFICANT_FRACTION: f64 = 0.01;

impl ErrorEstimate {
    /// The worst estimated relative error (error / |value|) of A, B and X over the entries
    /// larger than [`SIGNIFICANT_FRACTION`] of the same entry's largest magnitude over the
    /// frequencies (both wave directions for X).
    pub fn worst_relative_errors(&self, values: &[Coefficients]) -> [f64; 3] {
        let worst = |value: &dyn Fn(usize, usize) -> f64, error: &dyn Fn(usize, usize) -> f64, entries: usize| {
            let mut worst: f64 = 0.0;
            for entry in 0..entries {
                let largest = (0..values.len()).map(|k| value(k, entry)).fold(0.0f64, f64::max);
                for k in 0..values.len() {
                    let magnitude = value(k, entry);
                    if magnitude > SIGNIFICANT_FRACTION * largest {
                        worst = worst.max(error(k, entry) / magnitude);
                    }
                }
            }
            worst
        };
        let Some(first) = values.first() else {
            return [0.0; 3];
        };
        let (matrix_entries, dofs) = (first.0.len(), first.2.len());
        let a = worst(
            &|k, e| values[k].0[e].abs(),
            &|k, e| self.added_mass[k][e],
            matrix_entries,
        );
        let b = worst(
            &|k, e| values[k].1[e].abs(),
            &|k, e| self.radiation_damping[k][e],
            matrix_entries,
        );
        let x = worst(
            &|k, e| {
                if e < dofs {
                    values[k].2[e].norm()
                } else {
                    values[k].3[e - dofs].norm()
                }
            },
            &|k, e| {
                if e < dofs {
                    self.excitation[k][e]
                } else {
                    self.excitation_towards_negative_x[k][e - dofs]
                }
            },
            2 * dofs,
        );
        [a, b, x]
    }
}
