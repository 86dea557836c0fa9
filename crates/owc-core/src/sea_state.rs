//! Irregular seas in the frequency domain (PHYSICS.md §11): the spectral response of a model to
//! a one-sided wave spectrum, with a linear turbine (exact superposition) or an orifice
//! (Gaussian statistical linearization).
//!
//! At each quadrature frequency the pressure enters the motion equations only through f_p, so
//! one factorization of the mechanical impedance Z gives the response for every conductance G
//! (a Schur complement, [`ResponseBasis`](crate::sea_state::ResponseBasis)):
//!
//! ```text
//! Z u = X,  Z v = f_p            (once per frequency)
//! ξ̂/a = u + (p̂/a) v,   p̂/a = −iω (f_p·u) / (G + iω (C_a + f_p·v)),   Q̂ = G p̂
//! ```
//!
//! so the orifice's fixed point over the whole spectrum is a scalar equation in G.

use nalgebra::DVector;
use num_complex::Complex64;

use crate::assembly::CoupledSystem;
use crate::device::PowerTakeOff;
use crate::drag::{self, DragChannel};
use crate::error::{Error, Result};
use crate::pto::{GaussianMemo, Law, PneumaticLaw, SpeedTable};

/// √(π/8): the Gaussian describing function of p = K_q |Q| Q is G_eq = √(π/8) / (K_q σ_Q).
pub use crate::pto::orifice::GAUSSIAN_CONDUCTANCE_FACTOR;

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
    /// Equivalent linear damping √(8/π) c σ_u of the quadratic drags by the Gaussian
    /// linearization (crate::drag): water column on the stroke (N·s/m), surge (N·s/m), heave
    /// (N·s/m), pitch (N·m·s/rad); zero where a drag is off.
    pub drag_damping: [f64; 4],
    /// Iterations of the drags' fixed point (each one orifice fixed point over the spectrum);
    /// 0 without drag.
    pub drag_iterations: usize,
    /// Mean turbine shaft and electrical power over the Gaussian flux (a turbine of a curve;
    /// crate::pto), W; `None` for the other laws.
    pub power_chain: Option<crate::pto::PowerChain>,
}

/// [`solve`] with the device's quadratic drags by the Gaussian linearization (crate::drag): each
/// channel's damping √(8/π) c σ_u d dᵀ (σ_u the standard deviation of its velocity over the
/// spectrum, Σ_k w_k ω_k² |d·ξ̂_k/a|²) is added to B_add of every quadrature node's system
/// (`systems`, the nodes of `weights`), the bases are factored anew and the orifice's own
/// Gaussian fixed point is found again, until the dampings are a fixed point to `tolerance`
/// ([`drag::linearization_fixed_point`]). With no channel on this is [`solve`] on the bases of
/// `systems`.
#[allow(clippy::too_many_arguments)]
pub fn solve_with_drag(
    systems: &[CoupledSystem],
    channels: &[DragChannel; 4],
    weights: &[f64],
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
    free_surface_area_m2: f64,
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<SpectralResponse> {
    let respond = |dampings: &[f64; 4]| -> Result<(SpectralResponse, [f64; 4])> {
        let bases: Vec<ResponseBasis> = systems
            .iter()
            .map(|system| {
                let mut linearized = system.clone();
                linearized.additional_damping += drag::damping_matrix(channels, dampings);
                ResponseBasis::new(&linearized)
            })
            .collect::<Result<_>>()?;
        let response = solve(
            &bases,
            weights,
            power_take_off,
            air_density_kg_m3,
            free_surface_area_m2,
            tolerance,
            maximum_iterations,
        )?;
        let g = response.conductance_m3_s_pa;
        let mut variance = [0.0f64; 4];
        for (basis, &w) in bases.iter().zip(weights) {
            let x = if g.is_infinite() {
                basis.excitation_response.clone()
            } else {
                basis.displacement_per_amplitude(g)
            };
            let omega2 = basis.omega_rad_s * basis.omega_rad_s;
            for (k, channel) in channels.iter().enumerate() {
                variance[k] += w * omega2 * channel.project(x.iter().copied()).norm_sqr();
            }
        }
        Ok((response, variance.map(f64::sqrt)))
    };
    let (undamped, start) = respond(&[0.0; 4])?;
    if !channels.iter().any(DragChannel::is_on) {
        return Ok(undamped);
    }
    let mut last: Option<SpectralResponse> = None;
    let linearization = drag::linearization_fixed_point(
        channels,
        drag::GAUSSIAN_DRAG_FACTOR,
        start,
        |dampings| {
            let (response, sigma) = respond(dampings)?;
            last = Some(response);
            Ok(sigma)
        },
        tolerance,
        maximum_iterations,
        f64::NAN,
    )?;
    let mut response = last.ok_or(Error::DragLinearizationNotConverged {
        omega_rad_s: f64::NAN,
        iterations: 0,
        relative_residual: f64::INFINITY,
    })?;
    response.drag_damping = linearization.dampings;
    response.drag_iterations = linearization.iterations;
    Ok(response)
}

/// Solves one model in one sea state. `bases` are the responses at the quadrature frequencies
/// and `weights` the spectral weights w_k (m², [`spectral_weights`]) of the same frequencies;
/// the variance of a response r is Σ_k w_k |r̂_k/a|².
pub fn solve(
    bases: &[ResponseBasis],
    weights: &[f64],
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
    free_surface_area_m2: f64,
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<SpectralResponse> {
    solve_cached(
        bases,
        weights,
        power_take_off,
        air_density_kg_m3,
        free_surface_area_m2,
        tolerance,
        maximum_iterations,
        None,
    )
}

/// [`solve`] for one of many sea states of the same case: `table` (kept by the caller across
/// them, one per thread) holds what a law's own fixed point shares between sea states — a
/// turbine on a rotor's settled-speed table ([`crate::pto::spectral_rotor`]: Newton on the
/// conductance and the speed together, accepted only where the exact residual is within
/// `tolerance`); `None` is [`solve`]. The result does not depend on what the table held before;
/// it is a root of the same residual as [`solve`]'s to the same tolerance (not bit for bit the
/// same root).
#[allow(clippy::too_many_arguments)]
pub fn solve_cached(
    bases: &[ResponseBasis],
    weights: &[f64],
    power_take_off: &PowerTakeOff,
    air_density_kg_m3: f64,
    free_surface_area_m2: f64,
    tolerance: f64,
    maximum_iterations: usize,
    table: Option<&mut SpeedTable>,
) -> Result<SpectralResponse> {
    // |Q̂_k/a|² = G² ω_k² |f_p·u_k|² / |G + D_k|², D_k = iω_k (C_a + f_p·v_k) = α_k + iβ_k: the
    // flux variance is G² Σ_k c_k / ((G + α_k)² + β_k²), c_k = w_k ω_k² |f_p·u_k|² (the same
    // quantity as Σ_k w_k |flux_per_amplitude(G)|², without a complex division per term).
    let terms: Vec<[f64; 3]> = bases
        .iter()
        .zip(weights)
        .map(|(b, w)| {
            let omega = b.omega_rad_s;
            [
                w * omega * omega * b.excited_volume_m2.norm_sqr(),
                -omega * b.pressure_volume_m3_pa.im,
                omega * (b.air_compliance_m3_pa + b.pressure_volume_m3_pa.re),
            ]
        })
        .collect();
    let flux_variance = |g: f64| -> f64 {
        let sum: f64 = terms
            .iter()
            .map(|&[c, alpha, beta]| {
                let real = g + alpha;
                c / (real * real + beta * beta)
            })
            .sum();
        g * g * sum
    };
    let law = power_take_off.law(air_density_kg_m3);
    // Fresh for this sea state: its result depends on it alone.
    let mut memo = GaussianMemo::default();
    // σ_Q(G) and d ln σ_Q/d ln G = 1 − G Σ c_k (G + α_k)/den_k² / Σ c_k/den_k, for a law's own
    // fixed point (the variance as `flux_variance` sums it, to rounding).
    let flux_and_slope = |g: f64| -> (f64, f64) {
        let (sum, weighted) = terms.iter().fold((0.0, 0.0), |(sum, weighted), &[c, alpha, beta]| {
            let real = g + alpha;
            let inverse = 1.0 / (real * real + beta * beta);
            let term = c * inverse;
            (sum + term, weighted + term * real * inverse)
        });
        ((g * g * sum).sqrt(), 1.0 - g * weighted / sum)
    };
    let (conductance, iterations) = match law.linear_conductance() {
        Some(conductance_m3_s_pa) => (conductance_m3_s_pa, 0),
        None => match table.and_then(|t| law.gaussian_fixed_point(&flux_and_slope, tolerance, t, &mut memo)) {
            Some(root) => root,
            None => {
                memo = GaussianMemo::default();
                gaussian_fixed_point(bases, &flux_variance, &law, &mut memo, tolerance, maximum_iterations)?
            }
        },
    };
    Ok(statistics(
        bases,
        weights,
        conductance,
        iterations,
        free_surface_area_m2,
        &law,
        &mut memo,
    ))
}

/// The Gaussian fixed point G = G_eq(σ_Q(G)) of a nonlinear law: the root of
/// [`PneumaticLaw::gaussian_residual`] in ln G (for the orifice, G_eq = √(π/8) / (K_q σ_Q), the
/// root of ln(G σ_Q(G) K_q / √(π/8))). G σ_Q(G) rises from 0 (closed chamber, σ_Q ∝ G) to ∞ (open chamber, σ_Q bounded
/// away from 0), so a bracket exists; it is found by expansion and the root by bisection-safe
/// secant steps (Illinois), to |residual| ≤ tolerance.
fn gaussian_fixed_point(
    bases: &[ResponseBasis],
    flux_variance: &impl Fn(f64) -> f64,
    law: &Law,
    memo: &mut GaussianMemo,
    tolerance: f64,
    maximum_iterations: usize,
) -> Result<(f64, usize)> {
    let omega_rad_s = bases.first().map(|b| b.omega_rad_s).unwrap_or(f64::NAN);
    let mut iterations = 0usize;
    let mut residual = |u: f64| -> f64 {
        iterations += 1;
        let g = u.exp();
        law.gaussian_residual_memo(g, flux_variance(g).sqrt(), memo)
    };
    let not_converged = |iterations: usize, residual: f64| Error::DescribingFunctionNotConverged {
        omega_rad_s,
        iterations,
        relative_residual: residual.abs(),
    };
    let (mut lower, mut f_lower, mut upper, mut f_upper);
    if let Some(start) = law.gaussian_start() {
        // From the law's estimate, secant steps in ln G (the first with slope 1: φ = ln G +
        // ln(E[Qp]/E[Q²]) rises with slope 1 where the law is linear) until the residual is
        // within the tolerance or changes sign; then the bracket's Illinois below.
        let mut a = start.ln();
        let mut fa = residual(a);
        if !fa.is_finite() {
            return Ok((f64::INFINITY, iterations));
        }
        if fa.abs() <= tolerance {
            return Ok((a.exp(), iterations));
        }
        let mut slope = 1.0;
        let (mut b, mut fb) = (a, fa);
        for _ in 0..200 {
            let step = (-fa / slope).clamp(-2.0, 2.0);
            b = a + step;
            fb = residual(b);
            if !fb.is_finite() {
                return Err(not_converged(iterations, fb));
            }
            if fb.abs() <= tolerance {
                return Ok((b.exp(), iterations));
            }
            if (fb > 0.0) != (fa > 0.0) {
                break;
            }
            let secant = (fb - fa) / (b - a);
            // φ rises with ln G; a secant that does not (rounding near a flat stretch) gives
            // way to the slope-1 step.
            slope = if secant > 0.0 && secant.is_finite() {
                secant
            } else {
                1.0
            };
            (a, fa) = (b, fb);
        }
        if fa <= fb {
            (lower, f_lower, upper, f_upper) = (a, fa, b, fb);
        } else {
            (lower, f_lower, upper, f_upper) = (b, fb, a, fa);
        }
    } else {
        // Start where the pneumatic damping f_p²/G matches the chamber's own scale: G =
        // |f_p·v|⁻¹·… is not known a priori, so start from G = 1e-4 m³/(s·Pa) and expand by e²
        // per step.
        (lower, upper) = (-4.0 * std::f64::consts::LN_10, -4.0 * std::f64::consts::LN_10);
        f_lower = residual(lower);
        f_upper = f_lower;
        if !f_lower.is_finite() {
            // No flow at any frequency (a zero spectrum): nothing moves, the orifice is open.
            return Ok((f64::INFINITY, iterations));
        }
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
    law: &Law,
    memo: &mut GaussianMemo,
) -> SpectralResponse {
    let n = bases.first().map(|b| b.excitation_response.len()).unwrap_or(0);
    let mut displacement_variance = DVector::<f64>::zeros(n);
    let (mut stroke, mut pressure, mut flux) = (0.0, 0.0, 0.0);
    let open = conductance.is_infinite();
    for (basis, &w) in bases.iter().zip(weights) {
        // ξ̂/a = u + (p̂/a) v (`displacement_per_amplitude`), formed DOF by DOF without allocating.
        let p = if open {
            Complex64::new(0.0, 0.0)
        } else {
            basis.pressure_per_amplitude(conductance)
        };
        let mut volume = Complex64::new(0.0, 0.0);
        for (k, variance) in displacement_variance.iter_mut().enumerate() {
            let u = basis.excitation_response[k];
            let x = if open { u } else { u + basis.pressure_response[k] * p };
            *variance += w * x.norm_sqr();
            volume += x * basis.pressure_force[k];
        }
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
    let (mean_power_w, power_chain) = law.gaussian_statistics(conductance, pressure, flux_std, memo);
    SpectralResponse {
        conductance_m3_s_pa: conductance,
        iterations,
        mean_power_w,
        displacement_std: displacement_variance.map(f64::sqrt),
        stroke_std_m: stroke.sqrt(),
        pressure_std_pa: pressure.sqrt(),
        flux_std_m3_s: flux_std,
        drag_damping: [0.0; 4],
        drag_iterations: 0,
        power_chain,
    }
}

pub use crate::waves::sea_states::{
    quadrature, quadrature_with_rows, spectral_weights, BandEnergy, PowerMatrix, ScatterBin, SeaState,
    SpectralSettings, HOURS_PER_YEAR,
};

/// Spectral results of one model in one sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaStateRow {
    /// The model.
    pub model: crate::assembly::Model,
    /// The spectrum's shape (`jonswap`, `pierson_moskowitz`, `file`).
    pub shape_name: &'static str,
    /// Target Hm0, m.
    pub target_hm0_m: f64,
    /// Hm0 of the spectrum inside the coefficients' band, 4√(Σ w_k), m.
    pub achieved_hm0_m: f64,
    /// Target Te, s (`None` when the case gave Tp or a file).
    pub target_te_s: Option<f64>,
    /// Te inside the band, 2π Σ (w_k/ω_k) / Σ w_k, s.
    pub achieved_te_s: f64,
    /// Peak period Tp of the spectrum, s.
    pub tp_s: f64,
    /// JONSWAP γ (`None` for a file spectrum).
    pub gamma: Option<f64>,
    /// Share of the energy inside the band ([`BandEnergy::fraction_inside`]), dimensionless.
    pub band_energy_fraction: f64,
    /// Wave power flux J of the whole spectrum, W/m.
    pub power_flux_w_m: f64,
    /// Reference width B, m.
    pub reference_width_m: f64,
    /// The spectral response.
    pub response: SpectralResponse,
    /// Standard deviation of each canonical DOF (`None` where the model holds it fixed), m or rad.
    pub displacement_std: [Option<f64>; 4],
    /// What the model could absorb in this sea state over the band (crate::bounds).
    pub power_bounds: crate::bounds::PowerBounds,
}

impl SeaStateRow {
    /// The first of the row's numbers (by its sea_states.csv column) that is not finite, if any.
    /// The orifice's conductance is infinite, legitimately, when nothing flows (written empty).
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        let response = &self.response;
        let mut values = vec![
            ("achieved_hm0_m", self.achieved_hm0_m),
            ("achieved_te_s", self.achieved_te_s),
            ("tp_s", self.tp_s),
            ("band_energy_fraction", self.band_energy_fraction),
            ("power_flux_w_m", self.power_flux_w_m),
            ("mean_power_w", response.mean_power_w),
            ("capture_width_ratio", self.capture_width_ratio()),
            ("stroke_std_m", response.stroke_std_m),
            ("pressure_std_pa", response.pressure_std_pa),
            ("flux_std_m3_s", response.flux_std_m3_s),
        ];
        values.extend(self.displacement_std.iter().flatten().map(|&s| ("displacement_std", s)));
        values.into_iter().find(|(_, v)| !v.is_finite())
    }

    /// Capture width CW = P̄ / J, m.
    pub fn capture_width_m(&self) -> f64 {
        self.response.mean_power_w / self.power_flux_w_m
    }

    /// CW / B, dimensionless.
    pub fn capture_width_ratio(&self) -> f64 {
        self.capture_width_m() / self.reference_width_m
    }

    /// Capture width of a power P (W): P / J, m.
    pub fn capture_width_of_m(&self, power_w: f64) -> f64 {
        power_w / self.power_flux_w_m
    }

    /// Capture width ratio of a power P (W): P / (J B), dimensionless.
    pub fn capture_width_ratio_of(&self, power_w: f64) -> f64 {
        self.capture_width_of_m(power_w) / self.reference_width_m
    }
}

/// Annual energy of one model in one scatter bin, or its total over the year.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnualEnergyRow {
    /// The model.
    pub model: crate::assembly::Model,
    /// `bin` or `total`.
    pub row: &'static str,
    /// Hm0 bin centre, m (`None` for the total).
    pub hm0_m: Option<f64>,
    /// Te bin centre, s (`None` for the total).
    pub te_s: Option<f64>,
    /// Hours per year, h.
    pub hours_per_year: f64,
    /// Occurrence: hours / 8766 h, dimensionless.
    pub occurrence: f64,
    /// Mean pneumatic power in the bin, or over the year for the total, W.
    pub mean_power_w: f64,
    /// Energy per year, kWh.
    pub energy_kwh_per_year: f64,
    /// Mean electrical power in the bin, or over the year, W (a turbine with its generator;
    /// `None` for the other PTO laws).
    pub mean_electrical_power_w: Option<f64>,
    /// Electrical energy per year, kWh (`None` as the power).
    pub electrical_energy_kwh_per_year: Option<f64>,
}

/// Everything the spectral frequency domain of a case gives.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpectralResults {
    /// The `[sea_state]`, per model.
    pub sea_states: Vec<SeaStateRow>,
    /// The power matrix, per model then bin (Hm0-major).
    pub power_matrix: Vec<SeaStateRow>,
    /// The annual energy, per model: the scatter bins, then the total.
    pub annual_energy: Vec<AnnualEnergyRow>,
}
