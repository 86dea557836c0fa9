//! Frequency-domain solution of the coupled system (PHYSICS.md §5): linear turbine directly,
//! orifice by the describing function iterated to its fixed point.

use std::f64::consts::PI;

use nalgebra::DVector;
use num_complex::Complex64;

use crate::assembly::CoupledSystem;
use crate::device::PowerTakeOff;
use crate::error::{Error, Result};

/// Options of the frequency-domain solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyDomainOptions {
    /// Fixed point reached when |G / G_eq − 1| is below this, dimensionless.
    pub describing_function_tolerance: f64,
    /// Cap on the describing-function iterations (linear solves).
    pub maximum_describing_function_iterations: usize,
}

impl Default for FrequencyDomainOptions {
    fn default() -> Self {
        FrequencyDomainOptions {
            describing_function_tolerance: 1e-10,
            maximum_describing_function_iterations: 200,
        }
    }
}

/// Steady harmonic response of one model at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Complex amplitudes ξ̂ (m or rad), the model's DOFs.
    pub displacement: DVector<Complex64>,
    /// Chamber gauge pressure p̂, Pa.
    pub pressure_pa: Complex64,
    /// Volume flux through the turbine Q̂ = G p̂, m³/s.
    pub volume_flux_m3_s: Complex64,
    /// Turbine conductance G, or the orifice's equivalent G_eq, m³ s⁻¹ Pa⁻¹.
    pub conductance_m3_s_pa: f64,
    /// Mean pneumatic power P̄ = ½ G |p̂|², W.
    pub mean_power_w: f64,
    /// Linear solves made by the describing-function iteration (1 for a linear turbine).
    pub describing_function_iterations: usize,
}

/// Solves the coupled system for regular waves of amplitude a = H/2 (m).
pub fn solve(
    system: &CoupledSystem,
    wave_amplitude_m: f64,
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
    options: &FrequencyDomainOptions,
) -> Result<FrequencyResponse> {
    match *power_take_off {
        PowerTakeOff::LinearTurbine { conductance_m3_s_pa } => {
            let linear = system.solve_linear(wave_amplitude_m, conductance_m3_s_pa)?;
            Ok(response(
                linear.displacement,
                linear.pressure_pa,
                conductance_m3_s_pa,
                1,
            ))
        }
        PowerTakeOff::Orifice {
            discharge_coefficient,
            area_m2,
        } => {
            let loss = PowerTakeOff::quadratic_loss_coefficient(discharge_coefficient, area_m2, air_density_kg_m3);
            solve_orifice(system, wave_amplitude_m, loss, options)
        }
    }
}

fn response(
    displacement: DVector<Complex64>,
    pressure_pa: Complex64,
    conductance: f64,
    iterations: usize,
) -> FrequencyResponse {
    FrequencyResponse {
        displacement,
        pressure_pa,
        volume_flux_m3_s: pressure_pa * conductance,
        conductance_m3_s_pa: conductance,
        mean_power_w: 0.5 * conductance * pressure_pa.norm_sqr(),
        describing_function_iterations: iterations,
    }
}

/// Orifice p = K_q |Q| Q linearized by its describing function for harmonic flow:
/// G_eq = 3π / (8 K_q |Q̂|). The fixed point G = G_eq(|Q̂(G)|) is the root of
/// φ(u) = ln(G |Q̂(G)| / c), u = ln G, c = 3π/(8 K_q): G|Q̂| grows from 0 (closed chamber) to ∞
/// (open chamber), so a bracket always exists and Brent's method finds the root.
fn solve_orifice(
    system: &CoupledSystem,
    wave_amplitude_m: f64,
    loss_coefficient: f64,
    options: &FrequencyDomainOptions,
) -> Result<FrequencyResponse> {
    let omega_rad_s = system.omega_rad_s;
    if system.excitation.iter().all(|x| x.norm() == 0.0) || wave_amplitude_m == 0.0 {
        // No flow: the orifice offers no resistance at Q = 0 (G_eq → ∞) and nothing moves.
        let n = system.dof_count();
        return Ok(response(DVector::zeros(n), Complex64::new(0.0, 0.0), f64::INFINITY, 0));
    }
    let target = 3.0 * PI / (8.0 * loss_coefficient);
    let mut iterations = 0usize;
    let mut evaluate = |u: f64| -> Result<f64> {
        iterations += 1;
        let g = u.exp();
        let linear = system.solve_linear(wave_amplitude_m, g)?;
        let flux = linear.pressure_pa.norm() * g;
        Ok((g * flux / target).ln())
    };
    // Starting guess: the pneumatic damping |f_p|²/G matching the largest radiation damping.
    let damping_scale = system
        .radiation_damping
        .diagonal()
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut lower = (system.pressure_force.norm_squared() / damping_scale).max(1e-30).ln();
    let mut upper = lower;
    let mut f_lower = evaluate(lower)?;
    let mut f_upper = f_lower;
    let not_converged = |iterations: usize, residual: f64| Error::DescribingFunctionNotConverged {
        omega_rad_s,
        iterations,
        relative_residual: residual.abs(),
    };
    // Expand the bracket geometrically (factor e² in G per step).
    for _ in 0..100 {
        if f_lower <= 0.0 && f_upper >= 0.0 {
            break;
        }
        if f_lower > 0.0 {
            upper = lower;
            f_upper = f_lower;
            lower -= 2.0;
            f_lower = evaluate(lower)?;
        } else {
            lower = upper;
            f_lower = f_upper;
            upper += 2.0;
            f_upper = evaluate(upper)?;
        }
    }
    if !(f_lower <= 0.0 && f_upper >= 0.0) {
        return Err(not_converged(iterations, f_lower.abs().min(f_upper.abs())));
    }
    let tolerance = options.describing_function_tolerance;
    let maximum = options.maximum_describing_function_iterations;
    let root = brent(&mut evaluate, (lower, f_lower), (upper, f_upper), tolerance, maximum)?;
    let (u, residual) = root.ok_or_else(|| not_converged(maximum, f64::NAN))?;
    if residual.abs() > tolerance {
        return Err(not_converged(iterations, residual));
    }
    let g = u.exp();
    let linear = system.solve_linear(wave_amplitude_m, g)?;
    Ok(response(linear.displacement, linear.pressure_pa, g, iterations + 1))
}

/// Brent's root finder on a sign-changing bracket; stops when |f| ≤ `tolerance`.
/// Returns `None` when the iteration cap is hit first.
fn brent(
    f: &mut impl FnMut(f64) -> Result<f64>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<Option<(f64, f64)>> {
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut bisected = true;
    for _ in 0..maximum_iterations {
        if fb.abs() <= tolerance {
            return Ok(Some((b, fb)));
        }
        let mut s = if fa != fc && fb != fc {
            a * fb * fc / ((fa - fb) * (fa - fc))
                + b * fa * fc / ((fb - fa) * (fb - fc))
                + c * fa * fb / ((fc - fa) * (fc - fb))
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let between = (s - (3.0 * a + b) / 4.0) * (s - b) < 0.0;
        let step_small = if bisected {
            (s - b).abs() < (b - c).abs() / 2.0
        } else {
            (s - b).abs() < (c - d).abs() / 2.0
        };
        if !between || !step_small || (b - a).abs() < 1e-15 {
            s = 0.5 * (a + b);
            bisected = true;
        } else {
            bisected = false;
        }
        let fs = f(s)?;
        d = c;
        c = b;
        fc = fb;
        if fa * fs < 0.0 {
            b = s;
            fb = fs;
        } else {
            a = s;
            fa = fs;
        }
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
    }
    Ok(None)
}
