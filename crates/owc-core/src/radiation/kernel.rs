//! The retardation kernel K(t) = (2/π) ∫₀^∞ B(ω) cos ωt dω (PHYSICS.md §6, §11) of the extended
//! damping, its samples on a time grid, and the transforms back to the frequency domain
//! (Ogilvie's relations) that check it against the table.
//!
//! For B piecewise linear in ω the cosine integral is exact per segment [a, b] (width h = 2H,
//! centre c): ∫ (f_c + s (ω − c)) cos ωt dω = h f_c cos(ct) sinc(Ht) − 2H² g(Ht) s sin(ct), with
//! g(x) = (sin x − x cos x)/x², so K(t) is evaluated at any t without quadrature error.
//!
//! Back to frequency (e^{+iωt}, PHYSICS.md §1): K̃(ω) = ∫₀^∞ K(t) e^{−iωt} dt = B(ω) + iω (A(ω) − A∞),
//! so B(ω) = ∫ K cos ωt dt and A(ω) = A∞ − (1/ω) ∫ K sin ωt dt (Ogilvie 1964). On the samples both
//! integrals are taken by the trapezoidal rule with the Euler–Maclaurin end correction at t = 0
//! (the integrand's slope there is K'(0) = 0 for the cosine, ω K(0) for the sine); the kernel has
//! decayed at the end of the grid.

use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::extension::ExtendedDamping;
use crate::dof::Dof;
use crate::error::{Error, Number, Result};

/// Samples of the kernel K(t) on a uniform time grid from t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelSamples {
    /// Times t_k = k Δt, s.
    pub time_s: Vec<f64>,
    /// K(t_k) (n×n), unit of the DOF pair's B per second: N/m, N, N/rad, N·m/rad.
    pub values: Vec<DMatrix<f64>>,
}

impl KernelSamples {
    /// Sample spacing Δt, s (0 for fewer than two samples).
    pub fn time_step_s(&self) -> f64 {
        if self.time_s.len() < 2 {
            0.0
        } else {
            self.time_s[1] - self.time_s[0]
        }
    }

    /// ∫₀^T K(t) cos ωt dt (n×n), the damping B(ω) the samples carry.
    pub fn cosine_transform(&self, omega_rad_s: f64) -> DMatrix<f64> {
        self.transform(omega_rad_s, f64::cos, 0.0)
    }

    /// ∫₀^T K(t) sin ωt dt (n×n) = ω (A∞ − A(ω)).
    pub fn sine_transform(&self, omega_rad_s: f64) -> DMatrix<f64> {
        self.transform(omega_rad_s, f64::sin, omega_rad_s)
    }

    /// K̃(ω) = ∫₀^T K(t) e^{−iωt} dt (n×n): B(ω) + iω (A(ω) − A∞).
    pub fn frequency_response(&self, omega_rad_s: f64) -> DMatrix<Complex64> {
        let c = self.cosine_transform(omega_rad_s);
        let s = self.sine_transform(omega_rad_s);
        DMatrix::from_fn(c.nrows(), c.ncols(), |i, j| Complex64::new(c[(i, j)], -s[(i, j)]))
    }

    /// Trapezoidal ∫ K(t) w(ωt) dt with the end correction (h²/12) f'(0), f'(0) = K(0) slope.
    fn transform(&self, omega_rad_s: f64, weight: fn(f64) -> f64, start_slope_factor: f64) -> DMatrix<f64> {
        let n = self.values.first().map_or(0, |v| v.nrows());
        let mut sum = DMatrix::zeros(n, n);
        let count = self.values.len();
        if count < 2 {
            return sum;
        }
        let h = self.time_step_s();
        for (k, (&t, value)) in self.time_s.iter().zip(&self.values).enumerate() {
            let end = if k == 0 || k == count - 1 { 0.5 } else { 1.0 };
            sum += value * (end * h * weight(omega_rad_s * t));
        }
        // Euler–Maclaurin: ∫ f = trapezoid − (h²/12)(f'(T) − f'(0)); f'(T) ≈ 0 (decayed).
        sum += &self.values[0] * (h * h / 12.0 * start_slope_factor);
        sum
    }
}

/// sinc x = sin x / x.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-3 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// g(x) = (sin x − x cos x) / x², ≈ x/3 for small x.
fn g(x: f64) -> f64 {
    if x.abs() < 0.05 {
        let x2 = x * x;
        x * (1.0 / 3.0 - x2 / 30.0 + x2 * x2 / 840.0)
    } else {
        (x.sin() - x * x.cos()) / (x * x)
    }
}

/// Weights w_j(t) of the node values v_j in (π/2) K(t) = Σ_j w_j v_j for a function piecewise
/// linear through `nodes` (zero beyond the last node).
fn node_weights(nodes: &[f64], t: f64, weights: &mut [f64]) {
    weights.iter_mut().for_each(|w| *w = 0.0);
    for s in 0..nodes.len() - 1 {
        let h = nodes[s + 1] - nodes[s];
        let half = 0.5 * h;
        let centre = nodes[s] + half;
        let (sin_ct, cos_ct) = (centre * t).sin_cos();
        let alpha = h * cos_ct * sinc(half * t);
        let beta = 2.0 * half * half * g(half * t) * sin_ct / h;
        weights[s] += 0.5 * alpha + beta;
        weights[s + 1] += 0.5 * alpha - beta;
    }
}

/// Evaluates the kernel of an [`ExtendedDamping`] at any time.
#[derive(Debug, Clone)]
pub struct KernelEvaluator {
    nodes: Vec<f64>,
    damping: Vec<DMatrix<f64>>,
}

impl KernelEvaluator {
    /// The evaluator of `extended`'s kernel.
    pub fn new(extended: &ExtendedDamping) -> Self {
        KernelEvaluator {
            nodes: extended.omega_rad_s.clone(),
            damping: extended.damping.clone(),
        }
    }

    /// K(t) (n×n), exact for the piecewise-linear B.
    pub fn at(&self, time_s: f64, weights: &mut Vec<f64>) -> DMatrix<f64> {
        weights.resize(self.nodes.len(), 0.0);
        node_weights(&self.nodes, time_s, weights);
        let n = self.damping[0].nrows();
        let mut k = DMatrix::zeros(n, n);
        for (w, b) in weights.iter().zip(&self.damping) {
            if *w != 0.0 {
                k += b * *w;
            }
        }
        k * std::f64::consts::FRAC_2_PI
    }

    /// K(k Δt) for k = 0 … count − 1.
    pub fn samples(&self, time_step_s: f64, count: usize) -> KernelSamples {
        let mut weights = Vec::new();
        let time_s: Vec<f64> = (0..count).map(|k| k as f64 * time_step_s).collect();
        let values = time_s.iter().map(|&t| self.at(t, &mut weights)).collect();
        KernelSamples { time_s, values }
    }
}

/// The kernel sampled at Δt until it has decayed: after each window of `window_s`, the largest
/// |K_ij(t)| over the window, relative to √(K_ii(0) K_jj(0)), is compared with `tolerance`;
/// sampling stops after the first window below it. Returns the samples and that ratio.
#[allow(clippy::too_many_arguments)]
pub fn decayed_samples(
    evaluator: &KernelEvaluator,
    time_step_s: f64,
    window_s: f64,
    tolerance: f64,
    maximum_samples: usize,
    dofs: &[Dof],
    origin: &Path,
) -> Result<(KernelSamples, f64)> {
    let window = ((window_s / time_step_s).ceil() as usize).max(2);
    let mut weights = Vec::new();
    let mut samples = KernelSamples {
        time_s: Vec::new(),
        values: Vec::new(),
    };
    let n = dofs.len();
    loop {
        let start = samples.values.len();
        for k in start..start + window {
            let t = k as f64 * time_step_s;
            samples.time_s.push(t);
            samples.values.push(evaluator.at(t, &mut weights));
        }
        let k0 = &samples.values[0];
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let scale = (k0[(i, i)] * k0[(j, j)]).abs().sqrt();
                if scale == 0.0 {
                    continue;
                }
                for value in &samples.values[start..] {
                    worst = worst.max(value[(i, j)].abs() / scale);
                }
            }
        }
        if start > 0 && worst <= tolerance {
            return Ok((samples, worst));
        }
        if samples.values.len() + window > maximum_samples {
            return Err(Error::invalid(
                origin,
                "radiation_damping",
                format!(
                    "the radiation kernel K(t) does not decay below {} of K(0) within {} s ({} samples of {} s): \
                     B(ω) has structure too sharp for the band (its largest |K| over the last {} s is {} of K(0))",
                    Number(tolerance),
                    Number::significant(samples.values.len() as f64 * time_step_s, 4),
                    samples.values.len(),
                    Number::significant(time_step_s, 4),
                    Number::significant(window_s, 4),
                    Number::significant(worst, 3)
                ),
            ));
        }
    }
}

/// A∞ by least squares from Ogilvie's relation over the table frequencies, weighted by ω²:
/// minimizes Σ_k |ω_k (A(ω_k) − A∞ + S(ω_k)/ω_k)|², the error of K̃'s imaginary part (the
/// reactive memory force per unit velocity), so that low frequencies, where A − A∞ is large and
/// the extension below the band matters most, do not dominate. `sine[k]` = ∫K sin ω_k t dt.
/// Entry (i, j) uses the frequencies up to the lower of the two DOFs' tops (`tops`, indices into
/// `omega_rad_s`, as [`super::extension::extend`] takes them): where both B are data.
pub fn added_mass_infinite_least_squares(
    omega_rad_s: &[f64],
    added_mass: &[DMatrix<f64>],
    sine: &[DMatrix<f64>],
    tops: &[usize],
) -> DMatrix<f64> {
    let n = added_mass[0].nrows();
    let mut numerator = DMatrix::zeros(n, n);
    let mut denominator = DMatrix::zeros(n, n);
    for (k, ((&w, a), s)) in omega_rad_s.iter().zip(added_mass).zip(sine).enumerate() {
        for i in 0..n {
            for j in 0..n {
                // Only where both DOFs' B are data.
                if k <= tops[i].min(tops[j]) {
                    numerator[(i, j)] += (a[(i, j)] + s[(i, j)] / w) * (w * w);
                    denominator[(i, j)] += w * w;
                }
            }
        }
    }
    let estimate = numerator.component_div(&denominator);
    (&estimate + estimate.transpose()) * 0.5
}

/// Chooses the low-frequency exponent m_i ∈ [0, 3] of each DOF (B_ii ∝ ω^m below the band) that
/// makes Ogilvie's relation reproduce the table's A_ii best (ω²-weighted residual, with A∞_ii
/// from the table or by least squares): Kramers–Kronig ties A in the band to B outside it.
///
/// K_ii is linear in the node values, so the kernel is split into a fixed part (the band and the
/// tail, with zero below the band) and one hat function per low-frequency node.
pub fn choose_low_frequency_exponents(
    band_and_tail: &ExtendedDamping,
    omega_rad_s: &[f64],
    added_mass: &[DMatrix<f64>],
    added_mass_infinite: Option<&DMatrix<f64>>,
    time_step_s: f64,
    count: usize,
) -> Vec<f64> {
    let nodes = &band_and_tail.omega_rad_s;
    let low = band_and_tail.band_start;
    let n = band_and_tail.damping[0].nrows();
    let times: Vec<f64> = (0..count).map(|k| k as f64 * time_step_s).collect();
    let mut weights = vec![0.0; nodes.len()];
    // fixed[i][t], hat[j][t]: kernel contributions on the grid.
    let mut fixed = vec![vec![0.0; count]; n];
    let mut hat = vec![vec![0.0; count]; low];
    for (k, &t) in times.iter().enumerate() {
        node_weights(nodes, t, &mut weights);
        for (j, row) in hat.iter_mut().enumerate() {
            row[k] = std::f64::consts::FRAC_2_PI * weights[j];
        }
        for (i, row) in fixed.iter_mut().enumerate() {
            row[k] = std::f64::consts::FRAC_2_PI
                * weights[low..]
                    .iter()
                    .zip(&band_and_tail.damping[low..])
                    .map(|(w, b)| w * b[(i, i)])
                    .sum::<f64>();
        }
    }
    let sine = |f: &[f64], w: f64| -> f64 {
        let h = time_step_s;
        let last = f.len() - 1;
        let trapezoid: f64 = f
            .iter()
            .zip(&times)
            .enumerate()
            .map(|(k, (v, &t))| if k == 0 || k == last { 0.5 } else { 1.0 } * v * (w * t).sin())
            .sum::<f64>()
            * h;
        trapezoid + h * h / 12.0 * w * f[0]
    };
    let hat_sine: Vec<Vec<f64>> = hat
        .iter()
        .map(|f| omega_rad_s.iter().map(|&w| sine(f, w)).collect())
        .collect();
    (0..n)
        .map(|i| {
            let b_min = band_and_tail.damping[low][(i, i)];
            if b_min <= 0.0 {
                return 1.0;
            }
            let fixed_sine: Vec<f64> = omega_rad_s.iter().map(|&w| sine(&fixed[i], w)).collect();
            let residual = |m: f64| -> f64 {
                let rebuilt: Vec<f64> = omega_rad_s
                    .iter()
                    .enumerate()
                    .map(|(k, &w)| {
                        let low_sine: f64 = (0..low)
                            .map(|j| {
                                let ratio = nodes[j] / nodes[low];
                                let value = if j == 0 && m > 0.0 { 0.0 } else { ratio.powf(m) };
                                value * hat_sine[j][k]
                            })
                            .sum::<f64>()
                            * b_min;
                        -(fixed_sine[k] + low_sine) / w
                    })
                    .collect();
                let a_inf = added_mass_infinite.map(|a| a[(i, i)]).unwrap_or_else(|| {
                    let (num, den) = omega_rad_s
                        .iter()
                        .zip(added_mass)
                        .zip(&rebuilt)
                        .fold((0.0, 0.0), |(num, den), ((&w, a), r)| {
                            (num + w * w * (a[(i, i)] - r), den + w * w)
                        });
                    num / den
                });
                omega_rad_s
                    .iter()
                    .zip(added_mass)
                    .zip(&rebuilt)
                    .map(|((&w, a), r)| (w * (a[(i, i)] - r - a_inf)).powi(2))
                    .sum()
            };
            let mut best = (f64::INFINITY, 1.0);
            for step in 0..=60 {
                let m = 0.05 * step as f64;
                let r = residual(m);
                if r < best.0 {
                    best = (r, m);
                }
            }
            best.1
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// B(ω) = b₀ on [0, W], zero above: K(t) = (2/π) b₀ sin(Wt)/t.
    #[test]
    fn kernel_of_a_box_is_a_sinc() {
        let nodes: Vec<f64> = (0..=10).map(|k| 0.3 * k as f64).collect();
        let mut damping: Vec<DMatrix<f64>> = nodes.iter().map(|_| DMatrix::from_element(1, 1, 2.0)).collect();
        // A narrow ramp down to zero after W = 3 (the last segment).
        damping.push(DMatrix::from_element(1, 1, 0.0));
        let mut all_nodes = nodes.clone();
        all_nodes.push(3.0 + 1e-9);
        let extended = ExtendedDamping {
            omega_rad_s: all_nodes,
            damping,
            band_start: 0,
            band_end: 10,
            data_end: vec![10],
        };
        let evaluator = KernelEvaluator::new(&extended);
        let mut weights = Vec::new();
        for &t in &[0.0f64, 0.01, 0.7, 2.0, 13.3] {
            let exact = if t == 0.0 { 2.0 * 3.0 } else { 2.0 * (3.0 * t).sin() / t } * std::f64::consts::FRAC_2_PI;
            let k = evaluator.at(t, &mut weights)[(0, 0)];
            assert!((k - exact).abs() < 1e-8, "t = {t}: {k} vs {exact}");
        }
    }

    /// K(t) = e^{−at}: K̃ = 1/(a + iω), so ∫K cos = a/(a²+ω²) and ∫K sin = ω/(a²+ω²).
    #[test]
    fn transforms_of_sampled_exponential_match_closed_forms() {
        let a = 1.3;
        let h = 0.01;
        let count = 4000;
        let samples = KernelSamples {
            time_s: (0..count).map(|k| k as f64 * h).collect(),
            values: (0..count)
                .map(|k| DMatrix::from_element(1, 1, (-a * k as f64 * h).exp()))
                .collect(),
        };
        for &w in &[0.3, 1.0, 4.0] {
            let d = a * a + w * w;
            let c = samples.cosine_transform(w)[(0, 0)];
            let s = samples.sine_transform(w)[(0, 0)];
            // Cosine: trapezoid error (h²/12) f'(0) = −(h²/12) a (not corrected: K'(0) ≠ 0 here).
            assert!((c - a / d).abs() < 2e-5, "{c} vs {}", a / d);
            assert!((s - w / d).abs() < 1e-7, "{s} vs {}", w / d);
        }
    }
}
