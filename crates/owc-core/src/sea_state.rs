//! Irregular seas in the frequency domain (PHYSICS.md §11): the spectral response of a model to
//! a one-sided wave spectrum, with a linear turbine (exact superposition) or an orifice
//! (Gaussian statistical linearization).
//!
//! At each quadrature frequency the pressure enters the motion equations only through f_p, so
//! one factorization of the mechanical impedance Z gives the response for every conductance G
//! (a Schur complement, [`ResponseBasis`]):
//!
//! ```text
//! Z u = X,  Z v = f_p            (once per frequency)
//! ξ̂/a = u + (p̂/a) v,   p̂/a = −iω (f_p·u) / (G + iω (C_a + f_p·v)),   Q̂ = G p̂
//! ```
//!
//! so the orifice's fixed point over the whole spectrum is a scalar equation in G.

use std::f64::consts::PI;

use nalgebra::DVector;
use num_complex::Complex64;

use crate::assembly::CoupledSystem;
use crate::device::PowerTakeOff;
use crate::error::{Error, Result};

/// √(π/8): the Gaussian describing function of p = K_q |Q| Q is G_eq = √(π/8) / (K_q σ_Q).
pub const GAUSSIAN_CONDUCTANCE_FACTOR: f64 = 0.626_657_068_657_750_1;

/// The response of one model at one frequency per unit wave amplitude, for any conductance.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseBasis {
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// u = Z⁻¹ X: the motion per unit amplitude with the chamber open to the air (m/m, rad/m).
    pub excitation_response: DVector<Complex64>,
    /// v = Z⁻¹ f_p: the motion per unit chamber pressure (m/Pa, rad/Pa).
    pub pressure_response: DVector<Complex64>,
    /// f_p·u, m³ per metre of wave amplitude.
    pub excited_volume_m2: Complex64,
    /// f_p·v, m³/Pa.
    pub pressure_volume_m3_pa: Complex64,
    /// Air compliance C_a, m³/Pa.
    pub air_compliance_m3_pa: f64,
    /// f_p on the model's DOFs.
    pub pressure_force: DVector<f64>,
}

impl ResponseBasis {
    /// One LU of Z(ω) with the two right-hand sides X and f_p.
    pub fn new(system: &CoupledSystem) -> Result<ResponseBasis> {
        let omega_rad_s = system.omega_rad_s;
        let lu = system.impedance().lu();
        let forcing = system.pressure_force.map(Complex64::from);
        let singular = || Error::SingularSystem { omega_rad_s };
        let u = lu.solve(&system.excitation).ok_or_else(singular)?;
        let v = lu.solve(&forcing).ok_or_else(singular)?;
        if u.iter()
            .chain(v.iter())
            .any(|x| !(x.re.is_finite() && x.im.is_finite()))
        {
            return Err(singular());
        }
        let dot = |x: &DVector<Complex64>| -> Complex64 {
            system.pressure_force.iter().zip(x.iter()).map(|(f, x)| x * *f).sum()
        };
        Ok(ResponseBasis {
            omega_rad_s,
            excited_volume_m2: dot(&u),
            pressure_volume_m3_pa: dot(&v),
            excitation_response: u,
            pressure_response: v,
            air_compliance_m3_pa: system.air_compliance_m3_pa,
            pressure_force: system.pressure_force.clone(),
        })
    }

    /// p̂/a for a conductance G (m³ s⁻¹ Pa⁻¹), Pa/m.
    pub fn pressure_per_amplitude(&self, conductance_m3_s_pa: f64) -> Complex64 {
        let i_omega = Complex64::new(0.0, self.omega_rad_s);
        -i_omega * self.excited_volume_m2
            / (conductance_m3_s_pa + i_omega * (self.air_compliance_m3_pa + self.pressure_volume_m3_pa))
    }

    /// ξ̂/a for a conductance G, m/m or rad/m.
    pub fn displacement_per_amplitude(&self, conductance_m3_s_pa: f64) -> DVector<Complex64> {
        let p = self.pressure_per_amplitude(conductance_m3_s_pa);
        &self.excitation_response + &self.pressure_response * p
    }

    /// Q̂/a = G p̂/a, m³ s⁻¹ per metre of amplitude.
    pub fn flux_per_amplitude(&self, conductance_m3_s_pa: f64) -> Complex64 {
        self.pressure_per_amplitude(conductance_m3_s_pa) * conductance_m3_s_pa
    }
}

/// Spectral statistics of one model in one sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralResponse {
    /// The turbine's G, or the orifice's Gaussian equivalent G_eq, m³ s⁻¹ Pa⁻¹.
    pub conductance_m3_s_pa: f64,
    /// Evaluations of σ_Q(G) made by the fixed-point iteration (0 for a linear turbine).
    pub iterations: usize,
    /// Mean pneumatic power P̄ = E[p Q], W.
    pub mean_power_w: f64,
    /// Standard deviation of every DOF of the model, m or rad.
    pub displacement_std: DVector<f64>,
    /// Standard deviation of the stroke u = −f_p·ξ / S_w (water column relative to the hull), m.
    pub stroke_std_m: f64,
    /// Standard deviation of the chamber gauge pressure, Pa.
    pub pressure_std_pa: f64,
    /// Standard deviation of the volume flux through the PTO, m³/s.
    pub flux_std_m3_s: f64,
}

/// Solves one model in one sea state. `bases` are the responses at the quadrature frequencies
/// and `weights` the spectral weights S(ω_k) Δω_k (m²) of the same frequencies; the variance of
/// a response r is Σ_k w_k |r̂_k/a|².
pub fn solve(
    bases: &[ResponseBasis],
    weights: &[f64],
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
    free_surface_area_m2: f64,
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<SpectralResponse> {
    let flux_variance = |g: f64| -> f64 {
        bases
            .iter()
            .zip(weights)
            .map(|(b, w)| w * b.flux_per_amplitude(g).norm_sqr())
            .sum()
    };
    let (conductance, iterations) = match *power_take_off {
        PowerTakeOff::LinearTurbine { conductance_m3_s_pa } => (conductance_m3_s_pa, 0),
        PowerTakeOff::Orifice {
            discharge_coefficient,
            area_m2,
        } => {
            let loss = PowerTakeOff::quadratic_loss_coefficient(discharge_coefficient, area_m2, air_density_kg_m3);
            gaussian_fixed_point(bases, &flux_variance, loss, tolerance, maximum_iterations)?
        }
    };
    Ok(statistics(
        bases,
        weights,
        conductance,
        iterations,
        free_surface_area_m2,
        power_take_off,
        air_density_kg_m3,
    ))
}

/// The Gaussian fixed point G = √(π/8) / (K_q σ_Q(G)): the root of ln(G σ_Q(G) K_q / √(π/8))
/// in ln G. G σ_Q(G) rises from 0 (closed chamber, σ_Q ∝ G) to ∞ (open chamber, σ_Q bounded
/// away from 0), so a bracket exists; it is found by expansion and the root by bisection-safe
/// secant steps (Illinois), to |residual| ≤ tolerance.
fn gaussian_fixed_point(
    bases: &[ResponseBasis],
    flux_variance: &impl Fn(f64) -> f64,
    loss_coefficient: f64,
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<(f64, usize)> {
    let omega_rad_s = bases.first().map(|b| b.omega_rad_s).unwrap_or(f64::NAN);
    let target = GAUSSIAN_CONDUCTANCE_FACTOR / loss_coefficient;
    let mut iterations = 0usize;
    let mut residual = |u: f64| -> f64 {
        iterations += 1;
        let g = u.exp();
        (g * flux_variance(g).sqrt() / target).ln()
    };
    let not_converged = |iterations: usize, residual: f64| Error::DescribingFunctionNotConverged {
        omega_rad_s,
        iterations,
        relative_residual: residual.abs(),
    };
    // Start where the pneumatic damping f_p²/G matches the chamber's own scale: G = |f_p·v|⁻¹·…
    // is not known a priori, so start from G = 1e-4 m³/(s·Pa) and expand by e² per step.
    let (mut lower, mut upper) = (-4.0 * std::f64::consts::LN_10, -4.0 * std::f64::consts::LN_10);
    let mut f_lower = residual(lower);
    let mut f_upper = f_lower;
    if !f_lower.is_finite() {
        // No flow at any frequency (a zero spectrum): nothing moves, the orifice is open.
        return Ok((f64::INFINITY, iterations));
    }
    for _ in 0..200 {
        if f_lower <= 0.0 && f_upper >= 0.0 {
            break;
        }
        if f_lower > 0.0 {
            upper = lower;
            f_upper = f_lower;
            lower -= 2.0;
            f_lower = residual(lower);
        } else {
            lower = upper;
            f_lower = f_upper;
            upper += 2.0;
            f_upper = residual(upper);
        }
    }
    if !(f_lower <= 0.0 && f_upper >= 0.0) {
        return Err(not_converged(iterations, f_lower.abs().min(f_upper.abs())));
    }
    // Illinois (regula falsi with the stale end's value halved): superlinear, never leaves the
    // bracket.
    let (mut a, mut fa, mut b, mut fb) = (lower, f_lower, upper, f_upper);
    let mut side = 0i8;
    for _ in 0..maximum_iterations {
        let c = if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        let fc = residual(c);
        if fc.abs() <= tolerance {
            return Ok((c.exp(), iterations));
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() < 1e-15 * (1.0 + a.abs()) {
            return Ok((c.exp(), iterations));
        }
    }
    Err(not_converged(iterations, f64::NAN))
}

fn statistics(
    bases: &[ResponseBasis],
    weights: &[f64],
    conductance: f64,
    iterations: usize,
    free_surface_area_m2: f64,
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
) -> SpectralResponse {
    let n = bases.first().map(|b| b.excitation_response.len()).unwrap_or(0);
    let mut displacement_variance = DVector::<f64>::zeros(n);
    let (mut stroke, mut pressure, mut flux) = (0.0, 0.0, 0.0);
    let open = conductance.is_infinite();
    for (basis, &w) in bases.iter().zip(weights) {
        let (p, x) = if open {
            (Complex64::new(0.0, 0.0), basis.excitation_response.clone())
        } else {
            (
                basis.pressure_per_amplitude(conductance),
                basis.displacement_per_amplitude(conductance),
            )
        };
        for (variance, x) in displacement_variance.iter_mut().zip(x.iter()) {
            *variance += w * x.norm_sqr();
        }
        let volume: Complex64 = basis.pressure_force.iter().zip(x.iter()).map(|(f, x)| x * *f).sum();
        stroke += w * (volume / free_surface_area_m2).norm_sqr();
        pressure += w * p.norm_sqr();
        // Q̂ = G p̂; with the chamber open Q̂ = −iω f_p·ξ̂ (the air leaves as fast as it is pushed).
        let q = if open {
            Complex64::new(0.0, -basis.omega_rad_s) * volume
        } else {
            p * conductance
        };
        flux += w * q.norm_sqr();
    }
    let flux_std = flux.sqrt();
    let mean_power_w = match *power_take_off {
        PowerTakeOff::LinearTurbine { .. } => conductance * pressure,
        PowerTakeOff::Orifice {
            discharge_coefficient,
            area_m2,
        } => {
            // E[pQ] with p = K_q|Q|Q and Q Gaussian: 2√(2/π) K_q σ_Q³.
            let loss = PowerTakeOff::quadratic_loss_coefficient(discharge_coefficient, area_m2, air_density_kg_m3);
            2.0 * (2.0 / PI).sqrt() * loss * flux_std.powi(3)
        }
    };
    SpectralResponse {
        conductance_m3_s_pa: conductance,
        iterations,
        mean_power_w,
        displacement_std: displacement_variance.map(f64::sqrt),
        stroke_std_m: stroke.sqrt(),
        pressure_std_pa: pressure.sqrt(),
        flux_std_m3_s: flux_std,
    }
}
