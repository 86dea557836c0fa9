//! The synthesis of equally spaced components by Bluestein's chirp-z transform (exact, no
//! interpolation; docs/TIME_DOMAIN.md, "Irregular seas").
//!
//! With ω_k = ω_0 + kΔω (k = 0 … K−1), a block of L steps from step n_0 is, for m = 0 … L−1,
//!
//! ```text
//! Σ_k c_k e^{iω_k (n_0 + m)Δt} = e^{iω_0 mΔt} Σ_k d_k w^{km},  d_k = c_k e^{iω_k n_0 Δt},  w = e^{iθ}, θ = ΔωΔt,
//! ```
//!
//! for any θ (no grid condition ΔωΔt = 2π/M is needed). With km = (k² + m² − (m−k)²)/2 and the
//! chirp χ_j = e^{iθj²/2}, Σ_k d_k w^{km} = χ_m Σ_k (d_k χ_k) χ̄_{m−k}: a linear convolution of
//! K terms with L + K − 1 chirp values, done by one forward and one inverse FFT of a length
//! N ≥ K + L − 1 (zero padding: no wrap-around). The block start's phases e^{iω_k n_0 Δt} are
//! evaluated directly (with the product's rounding error carried: [`phase_factor`]), so nothing
//! drifts from block to block; the chirps and the kernel's FFT are computed once per run.
//!
//! Rounding: a radix-2ᵖ FFT's error is O(ε log₂N) of the ℓ² norm of its input, so each output is
//! within ≈ ε log₂N √N ‖d‖₂ ≤ ε log₂N √N Σ|c_k| (√N from the unit-modulus kernel of length N),
//! ≈ 1.3e-13 of Σ|c_k| for N = 8192; the phases (block start, chirps, e^{iω_0 mΔt}) are exact to
//! a few ε of 1 rad each. Cost per step: 2 FFTs of N per channel per L steps, O(log N).

use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

/// The smallest transform length (short seas: a block of at least N − K + 1 ≥ N/2 steps).
const MINIMUM_TRANSFORM_LENGTH: usize = 256;

/// The product a·b as an unevaluated sum hi + lo, exactly (fused multiply–add).
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let hi = a * b;
    (hi, a.mul_add(b, -hi))
}

/// e^{iω nΔt} with the phase ω·n·Δt taken as the exact product of the three numbers (n an
/// integer below 2⁵³): the roundings of nΔt and of ω(nΔt) are carried to first order, so the
/// phase is exact to a few ε of 1 rad however large t is (the naive ω·(n·Δt) is off by ≈ ε ω t).
pub(super) fn phase_factor(omega_rad_s: f64, steps: f64, dt: f64) -> Complex64 {
    let (time_hi, time_lo) = two_product(steps, dt);
    let (phase_hi, phase_lo) = two_product(omega_rad_s, time_hi);
    let correction = phase_lo + omega_rad_s * time_lo;
    let (sin, cos) = phase_hi.sin_cos();
    // e^{i(φ + δ)} = e^{iφ}(1 + iδ) + O(δ²), |δ| ≤ 2ε|φ|.
    Complex64::new(cos - sin * correction, sin + cos * correction)
}

/// The chirp-z synthesizer of one run: per block of `block_steps` steps, Σ_k c_k e^{iω_k t_n}
/// for every channel.
pub(super) struct ChirpZ {
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    /// L, steps per block.
    block_steps: usize,
    /// ω_k, rad/s (the block-start phases use them as they are).
    omega_rad_s: Vec<f64>,
    dt: f64,
    /// χ_k, k = 0 … K−1.
    chirp: Vec<Complex64>,
    /// FFT of the kernel χ̄_j (j = 0 … L−1 at j, j = −(K−1) … −1 at N + j), divided by N.
    kernel_spectrum: Vec<Complex64>,
    /// χ_m e^{iω_0 mΔt}, m = 0 … L−1.
    output_factor: Vec<Complex64>,
    /// e^{iω_k n_0 Δt} χ_k of the current block.
    start: Vec<Complex64>,
    work: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl ChirpZ {
    /// The synthesizer of the components ω_k = ω_0 + kΔω (`omega_rad_s`, K ≥ 1) at the step
    /// Δt = `dt` (s); `frequency_step_rad_s` = Δω.
    pub(super) fn new(omega_rad_s: &[f64], frequency_step_rad_s: f64, dt: f64) -> ChirpZ {
        let count = omega_rad_s.len();
        let length = (2 * count).next_power_of_two().max(MINIMUM_TRANSFORM_LENGTH);
        let block_steps = length - count + 1;
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(length);
        let inverse = planner.plan_fft_inverse(length);
        // θ = ΔωΔt as hi + lo; χ_j's phase θ j²/2 with j²/2 exact.
        let (theta_hi, theta_lo) = two_product(frequency_step_rad_s, dt);
        let chirp_of = |j: i64| {
            let half_square = (j * j) as f64 * 0.5;
            let (phase_hi, phase_lo) = two_product(theta_hi, half_square);
            let correction = phase_lo + theta_lo * half_square;
            let (sin, cos) = phase_hi.sin_cos();
            Complex64::new(cos - sin * correction, sin + cos * correction)
        };
        let chirp: Vec<Complex64> = (0..count as i64).map(chirp_of).collect();
        let mut kernel_spectrum = vec![Complex64::new(0.0, 0.0); length];
        for (j, value) in kernel_spectrum[..block_steps].iter_mut().enumerate() {
            *value = chirp_of(j as i64).conj();
        }
        for j in 1..count {
            kernel_spectrum[length - j] = chirp_of(j as i64).conj();
        }
        let mut scratch =
            vec![Complex64::new(0.0, 0.0); forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len())];
        forward.process_with_scratch(&mut kernel_spectrum, &mut scratch);
        let scale = 1.0 / length as f64;
        for value in &mut kernel_spectrum {
            *value *= scale;
        }
        let omega_0 = omega_rad_s[0];
        let output_factor = (0..block_steps)
            .map(|m| chirp_of(m as i64) * phase_factor(omega_0, m as f64, dt))
            .collect();
        ChirpZ {
            forward,
            inverse,
            block_steps,
            omega_rad_s: omega_rad_s.to_vec(),
            dt,
            chirp,
            kernel_spectrum,
            output_factor,
            start: vec![Complex64::new(0.0, 0.0); count],
            work: vec![Complex64::new(0.0, 0.0); length],
            scratch,
        }
    }

    /// L, steps per block.
    pub(super) fn block_steps(&self) -> usize {
        self.block_steps
    }

    /// Sets the block starting at step `first_step` (t = first_step Δt).
    pub(super) fn start_block(&mut self, first_step: usize) {
        for ((start, &omega), chirp) in self.start.iter_mut().zip(&self.omega_rad_s).zip(&self.chirp) {
            *start = phase_factor(omega, first_step as f64, self.dt) * chirp;
        }
    }

    /// Writes Re Σ_k c_k e^{iω_k t} for the L steps of the current block into `out[m][slot]`,
    /// c_k = `re[k]` + i `im[k]` (at least K of each).
    pub(super) fn synthesize_channel(&mut self, re: &[f64], im: &[f64], slot: usize, out: &mut [[f64; 5]]) {
        let count = self.start.len();
        for k in 0..count {
            self.work[k] = self.start[k] * Complex64::new(re[k], im[k]);
        }
        for value in &mut self.work[count..] {
            *value = Complex64::new(0.0, 0.0);
        }
        self.forward.process_with_scratch(&mut self.work, &mut self.scratch);
        for (value, kernel) in self.work.iter_mut().zip(&self.kernel_spectrum) {
            *value *= kernel;
        }
        self.inverse.process_with_scratch(&mut self.work, &mut self.scratch);
        for ((sample, value), factor) in out.iter_mut().zip(&self.work).zip(&self.output_factor) {
            sample[slot] = (value * factor).re;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phase_factor_is_exact_far_from_zero() {
        // e^{iω(n1+n2)Δt} = e^{iωn1Δt} e^{iωn2Δt}: the naive ω·(nΔt) breaks this by ≈ ε ω t
        // (3e-11 at ω t = 3e5 rad); the carried product keeps it to a few ε (bound 1e-14).
        let (omega, dt) = (2.345_678_9, 0.071_3);
        for (n1, n2) in [(1_234_567.0, 765_431.0), (3.0, 2_000_001.0), (999_999.0, 1.0)] {
            let product = phase_factor(omega, n1, dt) * phase_factor(omega, n2, dt);
            let whole = phase_factor(omega, n1 + n2, dt);
            assert!(
                (product - whole).norm() < 1e-14,
                "{n1} + {n2}: {:e}",
                (product - whole).norm()
            );
            assert!((whole.norm() - 1.0).abs() < 1e-15);
        }
    }
}
