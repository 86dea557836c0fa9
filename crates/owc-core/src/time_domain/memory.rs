//! Radiation memory in the time-domain step (Cummins' equation, PHYSICS §6): the model's state
//! space or its kernel, discretized at the run's Δt, behind the [`Memory`] hook of the step.
//!
//! Both map the model's DOFs (SDOF: piston; MDOF: surge, heave, pitch, piston) to the canonical
//! four as [`super::plant::Plant::constant_coefficients`] does; a DOF the model does not hold gets
//! no memory force.
//!
//! **State space** ([`StateSpaceMemory`]): ẋ = A x + B ξ̇, μ = C x + D ξ̇ by the trapezoidal
//! rule (docs/TIME_DOMAIN.md, "Radiation memory: how it plugs in"), with h = Δt/2,
//!     x_n+1 = P x_n + Q (ξ̇_n + ξ̇_n+1),   P = (I − hA)⁻¹(I + hA),   Q = h (I − hA)⁻¹ B,
//!     μ_n+1 = (C P) x_n + (C Q) ξ̇_n + D_eff ξ̇_n+1,   D_eff = D + C Q.
//! A is block diagonal (1×1 blocks for real poles, 2×2 for complex pairs), so P is too, and each
//! block of the shared-pole realization is driven by one DOF, so each row of Q has one entry: a
//! step costs one pass over the states, x ← P x + q s_j and m = (C P) x in the same pass,
//! ≈ r (3 + n) multiply-adds (r states, n DOFs), never O(r²); m serves both the next history
//! force and the force C x = m + (C Q) s (`state_space.rs` gives the layout).
//! [`DenseStateSpaceMemory`] keeps the previous realization (dense products with Q, C P and C,
//! ≈ 3 r n) as the reference the tests compare with: the same states to the last bit, the forces
//! to rounding.
//!
//! **Convolution** ([`KernelMemory`]): μ_n+1 = Δt [½K₀ ξ̇_n+1 + Σ K_k ξ̇_n+1−k + ½K_m ξ̇_n+1−m]
//! with K sampled at the run's own Δt (`RadiationModel::kernel_at_time_step`); D_eff = ½Δt K₀
//! in every step (μ₀ = 0: the integral over [0, 0] is empty; μ₁ = Δt [½K₀ ξ̇₁ + ½K₁ ξ̇₀]).

mod dense;
mod discrete;
mod state_space;

use nalgebra::{Matrix4, Vector4};

pub use dense::DenseStateSpaceMemory;
pub use state_space::StateSpaceMemory;

use super::plant::Memory;
use super::RadiationKind;
use crate::error::{Error, Number, Result};
use crate::radiation::{ConvolutionMemory, RadiationModel};

/// Frequencies (rad/s) at which [`state_space_warp_error`] compares the responses: uniform on
/// (0, ω_top].
const WARP_CHECK_POINTS: usize = 64;

/// The error the trapezoidal rule adds to the state space's response at the wave components
/// (the rule [`check_time_step`] applies). The whole step (average acceleration, the chamber's
/// and the memory's trapezoidal rules) is the bilinear map of the continuous system, so under
/// e^{iωt} the discrete memory responds exactly as the fitted K̃ at the warped frequency
/// ω' = (2/Δt) tan(ωΔt/2) (tests/time_domain_memory.rs and the unit test below check it to
/// 1e-10). The error at ω is therefore |K̃_fit(iω') − K̃_fit(iω)|: it grows with ωΔt (ω' − ω ≈
/// ω(ωΔt)²/12) and with the slope of K̃ there, which a lightly damped pole in or near the band
/// makes steep. It is evaluated over (0, ω_top], ω_top the highest wave component of the run,
/// entry by entry relative to √(s_i s_j), s_i = max |K̃_ii| over the table's band
/// ([`crate::radiation::RadiationReport::response_scale`]); the largest is returned. A pole far
/// above the waves moves by (|λ|Δt)²/12 under the same map but changes the response at the
/// components by what this measures only: the waves, not the table's top or the fastest pole,
/// set Δt.
pub fn state_space_warp_error(model: &RadiationModel, time_step_s: f64, highest_frequency_rad_s: f64) -> f64 {
    let scale = &model.report.response_scale;
    let n = scale.len();
    let mut worst = 0.0f64;
    for k in 1..=WARP_CHECK_POINTS {
        let omega = highest_frequency_rad_s * k as f64 / WARP_CHECK_POINTS as f64;
        let warped = 2.0 / time_step_s * (0.5 * omega * time_step_s).tan();
        if !warped.is_finite() || warped <= 0.0 {
            return f64::INFINITY;
        }
        let difference = model.fitted_response(warped) - model.fitted_response(omega);
        for i in 0..n {
            for j in 0..n {
                let s = (scale[i] * scale[j]).sqrt();
                if s > 0.0 {
                    worst = worst.max(difference[(i, j)].norm() / s);
                }
            }
        }
    }
    worst
}

/// The largest Δt (s) whose [`state_space_warp_error`] up to `highest_frequency_rad_s` stays within
/// the time step's error target ε (`RadiationReport::time_step_error_target`): bisection on ω_top Δt ∈ (0, π)
/// (the error grows with the warp), to 0.1 %.
pub fn largest_state_space_time_step_s(model: &RadiationModel, highest_frequency_rad_s: f64) -> f64 {
    let target = model.report.time_step_error_target;
    let (mut lo, mut hi) = (0.0, std::f64::consts::PI / highest_frequency_rad_s);
    while hi - lo > 1e-3 * hi {
        let mid = 0.5 * (lo + hi);
        if state_space_warp_error(model, mid, highest_frequency_rad_s) <= target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The rule [`check_time_step`] applies to the convolution: the trapezoidal sum
/// Δt Σ' K_k e^{−iωkΔt} is the transform of the sampled kernel, which folds B(2π/Δt − ω) (and the
/// further images) into B(ω). At the highest wave component ω_top the nearest image must lie
/// above the table's band, 2π/Δt − ω_top ≥ ω_max, so that what folds onto any component comes from
/// the continuation beyond the band only (its share of ∫B dω is in the report); finer steps reduce
/// the rule's O(Δt²) error (Δt²/12) iω K(0) further.
pub fn largest_convolution_time_step_s(model: &RadiationModel, highest_frequency_rad_s: f64) -> f64 {
    2.0 * std::f64::consts::PI / (model.report.band_rad_s.1 + highest_frequency_rad_s)
}

/// Whether Δt (s) resolves the radiation memory's response up to the highest wave component
/// `highest_frequency_rad_s` of the run (the wave frequency of a regular run): the state space
/// by the rule of [`state_space_warp_error`], the convolution by the rule of
/// [`largest_convolution_time_step_s`]. `Err` states the rule broken with the numbers; the caller
/// adds file and field. [`RadiationKind::Constant`] needs nothing.
pub fn check_time_step(
    model: &RadiationModel,
    kind: RadiationKind,
    time_step_s: f64,
    highest_frequency_rad_s: f64,
) -> std::result::Result<(), String> {
    if !(time_step_s.is_finite() && time_step_s > 0.0) {
        return Err(format!(
            "the time step must be finite and > 0 s, got {}",
            Number(time_step_s)
        ));
    }
    if !(highest_frequency_rad_s.is_finite() && highest_frequency_rad_s > 0.0) {
        return Err(format!(
            "the highest wave component must be finite and > 0 rad/s, got {}",
            Number(highest_frequency_rad_s)
        ));
    }
    let n4 = |x: f64| Number::significant(x, 4);
    match kind {
        RadiationKind::Constant => Ok(()),
        RadiationKind::StateSpace => {
            let target = model.report.time_step_error_target;
            let error = if highest_frequency_rad_s * time_step_s < std::f64::consts::PI {
                state_space_warp_error(model, time_step_s, highest_frequency_rad_s)
            } else {
                f64::INFINITY
            };
            if error <= target {
                return Ok(());
            }
            Err(format!(
                "Δt = {} s is too large for the radiation state space at the highest wave component ω = {} rad/s: \
                 the trapezoidal rule gives the memory the fitted response at the warped frequency (2/Δt) tan(ωΔt/2), \
                 which differs from it by {} of max |K̃| (at most the time step's error target ε = {}); Δt ≤ {} s",
                n4(time_step_s),
                n4(highest_frequency_rad_s),
                Number::significant(error, 3),
                Number::significant(target, 3),
                n4(largest_state_space_time_step_s(model, highest_frequency_rad_s))
            ))
        }
        RadiationKind::Convolution => {
            let largest = largest_convolution_time_step_s(model, highest_frequency_rad_s);
            if time_step_s <= largest {
                Ok(())
            } else {
                Err(format!(
                    "Δt = {} s is too large for the radiation convolution: the sampled kernel folds B(2π/Δt − ω) onto the \
                     highest wave component ω = {} rad/s, which must come from above the table's band ω_max = {} rad/s \
                     (2π/Δt ≥ ω_max + ω), i.e. Δt ≤ {} s",
                    n4(time_step_s),
                    n4(highest_frequency_rad_s),
                    n4(model.report.band_rad_s.1),
                    n4(largest)
                ))
            }
        }
    }
}

/// Canonical index of each of the model's DOFs.
fn canonical_indices(model: &RadiationModel) -> Result<Vec<usize>> {
    let indices: Vec<usize> = model.dofs().iter().map(|d| d.index()).collect();
    if indices.len() > 4 || indices.windows(2).any(|w| w[0] >= w[1]) {
        return Err(Error::invalid(
            "<memory>",
            "radiation model DOFs",
            "must be distinct canonical DOFs in canonical order",
        ));
    }
    Ok(indices)
}

fn check_step(time_step_s: f64) -> Result<()> {
    if time_step_s.is_finite() && time_step_s > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "<memory>",
            "time_step_s",
            format!("must be finite and > 0 s, got {}", Number(time_step_s)),
        ))
    }
}

/// The memory force by direct convolution with the kernel sampled at the run's Δt (module docs),
/// wrapping [`ConvolutionMemory`]. Cost L n² per step (L samples).
#[derive(Debug, Clone)]
pub struct KernelMemory {
    dofs: Vec<usize>,
    convolution: ConvolutionMemory,
    instantaneous: Matrix4<f64>,
}

impl KernelMemory {
    /// Samples the model's kernel at Δt = `time_step_s` (s) (exactly, from the extended B) and
    /// starts with no history.
    pub fn new(model: &RadiationModel, time_step_s: f64) -> Result<Self> {
        check_step(time_step_s)?;
        let dofs = canonical_indices(model)?;
        let kernel = model.kernel_at_time_step(time_step_s)?;
        let convolution = ConvolutionMemory::new(&kernel);
        let mut instantaneous = Matrix4::zeros();
        let half = convolution.instantaneous_matrix();
        for (i, &di) in dofs.iter().enumerate() {
            for (j, &dj) in dofs.iter().enumerate() {
                instantaneous[(di, dj)] = half[(i, j)];
            }
        }
        Ok(KernelMemory {
            dofs,
            convolution,
            instantaneous,
        })
    }

    #[inline]
    fn gather(&self, velocity: &Vector4<f64>) -> [f64; 4] {
        let mut v = [0.0; 4];
        for (slot, &dof) in v.iter_mut().zip(&self.dofs) {
            *slot = velocity[dof];
        }
        v
    }

    #[inline]
    fn scatter(&self, values: &[f64; 4]) -> Vector4<f64> {
        let mut out = Vector4::zeros();
        for (value, &dof) in values.iter().zip(&self.dofs) {
            out[dof] = *value;
        }
        out
    }
}

impl Memory for KernelMemory {
    const ACTIVE: bool = true;

    /// ½ Δt K(0).
    fn instantaneous_damping(&self) -> Matrix4<f64> {
        self.instantaneous
    }

    /// The lags k ≥ 1 of μ_n+1: ξ̇_n (given) and the stored history.
    fn history_force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        let n = self.dofs.len();
        let v = self.gather(velocity);
        let mut out = [0.0; 4];
        self.convolution.history_force_ahead(&v[..n], &mut out[..n]);
        self.scatter(&out)
    }

    /// Stores ξ̇_n; ξ̇_n+1 joins the history at the next step.
    fn advance(&mut self, velocity: &Vector4<f64>, _new_velocity: &Vector4<f64>) {
        let n = self.dofs.len();
        let v = self.gather(velocity);
        self.convolution.push_slice(&v[..n]);
    }

    /// μ_n = (stored lags) + ½ΔtK₀ ξ̇_n (0 at t = 0).
    fn force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        let n = self.dofs.len();
        let v = self.gather(velocity);
        let mut out = [0.0; 4];
        self.convolution.history_force_into(&mut out[..n]);
        if self.convolution.instantaneous_applies() {
            let half = self.convolution.instantaneous_matrix();
            for i in 0..n {
                for j in 0..n {
                    out[i] += half[(i, j)] * v[j];
                }
            }
        }
        self.scatter(&out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dof::Dof;
    use crate::hydro::{HydroDatabase, TableMetadata};
    use crate::radiation::state_space::realization_response;
    use crate::radiation::RadiationSettings;
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64;

    /// K̃(s) = 2as/((s + a)² + b²) on the piston (a damped oscillator's memory, passive, B(0) = 0)
    /// sampled into a table 0.1–30 rad/s, A∞ = 5 kg given.
    fn piston_model(a: f64, b: f64) -> RadiationModel {
        let response = |w: f64| {
            let s = Complex64::new(0.0, w);
            2.0 * a * s / ((s + a) * (s + a) + b * b)
        };
        let mut omega: Vec<f64> = (2..120).map(|k| 0.05 * k as f64).collect();
        omega.extend((30..=150).map(|k| 0.2 * k as f64));
        let database = HydroDatabase {
            dofs: vec![Dof::Piston],
            excitation: omega.iter().map(|_| DVector::zeros(1)).collect(),
            added_mass: omega
                .iter()
                .map(|&w| DMatrix::from_element(1, 1, 5.0 + response(w).im / w))
                .collect(),
            radiation_damping: omega
                .iter()
                .map(|&w| DMatrix::from_element(1, 1, response(w).re))
                .collect(),
            omega_rad_s: omega,
            excitation_towards_negative_x: None,
            hydrostatic_stiffness: DMatrix::zeros(1, 1),
            added_mass_infinite_frequency: Some(DMatrix::from_element(1, 1, 5.0)),
            metadata: TableMetadata::default(),
        };
        RadiationModel::build(
            &database,
            std::path::Path::new("table.csv"),
            &[Dof::Piston],
            &RadiationSettings::default(),
        )
        .expect("the analytic table builds")
    }

    fn piston(v: f64) -> Vector4<f64> {
        Vector4::new(0.0, 0.0, 0.0, v)
    }

    #[test]
    fn state_space_steady_state_is_the_fit_at_the_trapezoidal_warped_frequency() {
        // The trapezoidal rule is the bilinear map s = (2/Δt)(z − 1)/(z + 1): in steady state under
        // ξ̇ = Re{e^{iωt}} the discrete μ is exactly Re{K̃_fit(iω') e^{iωt}} with
        // ω' = (2/Δt) tan(ωΔt/2), whatever Δt. A coarse Δt (ωΔt = 0.5, warp 2 %) makes that
        // distinguishable from K̃_fit(iω) itself; the transients decay as e^{−0.6 t}, so after
        // 80 s they are < 1e-20.
        let model = piston_model(0.6, 2.0);
        let w = Dof::Piston.index();
        for omega in [0.7, 2.0, 4.0] {
            let dt = 0.5 / omega;
            let mut memory = StateSpaceMemory::new(&model, dt).expect("discretizes");
            let warped = 2.0 / dt * (0.5 * omega * dt).tan();
            let exact = realization_response(&model.state_space, warped).expect("solves")[(0, 0)];
            let unwarped = realization_response(&model.state_space, omega).expect("solves")[(0, 0)];
            let steps = (80.0 / dt) as usize;
            let mut worst = 0.0f64;
            let mut velocity = piston(1.0);
            for n in 1..=steps + 200 {
                let t = n as f64 * dt;
                let new_velocity = piston((omega * t).cos());
                let predicted =
                    memory.history_force(&velocity)[w] + memory.instantaneous_damping()[(w, w)] * new_velocity[w];
                memory.advance(&velocity, &new_velocity);
                let after = memory.force(&new_velocity)[w];
                assert!(
                    (predicted - after).abs() <= 1e-12 * (1.0 + after.abs()),
                    "μ_known + D_eff ξ̇ = μ"
                );
                velocity = new_velocity;
                if n > steps {
                    let expected = (exact * Complex64::new(0.0, omega * t).exp()).re;
                    worst = worst.max((after - expected).abs() / exact.norm());
                }
            }
            assert!(worst < 1e-10, "ω = {omega}: {worst:e}");
            assert!((exact - unwarped).norm() > 1e-3 * exact.norm(), "the warp is visible");
        }
    }

    #[test]
    fn kernel_memory_is_the_trapezoidal_convolution() {
        // The hook's split (history at t_n with ξ̇_n given, then ξ̇_n+1 with ½ΔtK₀) must equal the
        // convolution sum written out: μ_n = Δt [½K₀ξ̇_n + Σ_{k=1}^{n−1} K_k ξ̇_{n−k} + ½K_n ξ̇_0]
        // while n < L.
        let model = piston_model(0.6, 2.0);
        let dt = 0.05;
        let kernel = model.kernel_at_time_step(dt).expect("samples");
        let mut memory = KernelMemory::new(&model, dt).expect("builds");
        let w = Dof::Piston.index();
        let velocities: Vec<f64> = (0..200)
            .map(|n| (0.3 * n as f64).sin() + 0.1 * (n as f64).cos())
            .collect();
        assert_eq!(memory.force(&piston(velocities[0]))[w], 0.0, "μ₀ = 0");
        for n in 1..velocities.len() {
            let predicted = memory.history_force(&piston(velocities[n - 1]))[w]
                + memory.instantaneous_damping()[(w, w)] * velocities[n];
            memory.advance(&piston(velocities[n - 1]), &piston(velocities[n]));
            let force = memory.force(&piston(velocities[n]))[w];
            let k = |lag: usize| kernel.values[lag][(0, 0)];
            let mut sum = 0.5 * k(0) * velocities[n] + 0.5 * k(n) * velocities[0];
            for lag in 1..n {
                sum += k(lag) * velocities[n - lag];
            }
            let expected = dt * sum;
            assert!(
                (force - expected).abs() < 1e-12 * k(0),
                "n = {n}: {force} vs {expected}"
            );
            assert!((predicted - force).abs() < 1e-12 * k(0), "n = {n}");
        }
    }

    /// The steady-state response of the discrete memory to ξ̇ = cos ωt on the piston, measured
    /// after the transients (decaying at ≥ 0.6/s) have gone: the complex amplitude of μ.
    fn discrete_response(model: &RadiationModel, dt: f64, omega: f64) -> Complex64 {
        let mut memory = StateSpaceMemory::new(model, dt).expect("discretizes");
        let w = Dof::Piston.index();
        let settle = (80.0 / dt).ceil() as usize;
        let mut velocity = piston(1.0);
        // μ sampled at the steps, fitted by Re{c e^{iωt}} in least squares (two unknowns): the
        // steady state is exactly such a sinusoid.
        let (mut cc, mut cs, mut ss, mut rc, mut rs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let total = settle + 8000;
        for n in 1..=total {
            let t = n as f64 * dt;
            let new_velocity = piston((omega * t).cos());
            memory.advance(&velocity, &new_velocity);
            velocity = new_velocity;
            if n > settle {
                let (c, s) = ((omega * t).cos(), (omega * t).sin());
                let mu = memory.force(&velocity)[w];
                cc += c * c;
                cs += c * s;
                ss += s * s;
                rc += mu * c;
                rs += mu * s;
            }
        }
        // μ = x c − y s for μ = Re{(x + iy) e^{iωt}}.
        let det = cc * ss - cs * cs;
        let x = (rc * ss + rs * cs) / det;
        let y = -(rs * cc + rc * cs) / det;
        Complex64::new(x, y)
    }

    #[test]
    fn the_state_space_time_step_follows_the_wave_components_not_the_fastest_pole() {
        // Waves at ω ≤ 0.5 rad/s, four times below the fit's resonance |−0.6 ± 2i| = 2.09 rad/s.
        // The rule of the fastest pole, |λ|Δt ≤ √(12ε) (ε = 1e-2), would need Δt ≤ 0.166 s; what
        // the run sees is the response at the waves, which the trapezoidal rule gives as the
        // fit's at the warped frequency. At the largest Δt the new rule allows, the discrete
        // memory's measured steady-state response is within ε of the continuous fit's at every
        // wave frequency up to the top, and that Δt is several times the pole rule's.
        let model = piston_model(0.6, 2.0);
        let top = 0.5;
        let fastest = model.report.fastest_pole_rad_s;
        assert!(fastest > 1.9, "the fit holds the pole |−0.6 ± 2i| = 2.09: {fastest}");
        let pole_rule = (12.0 * model.report.time_step_error_target).sqrt() / fastest;
        let limit = largest_state_space_time_step_s(&model, top);
        assert!(
            limit > 5.0 * pole_rule,
            "limit {limit} s vs the pole rule's {pole_rule} s"
        );
        assert!(check_time_step(&model, RadiationKind::StateSpace, 0.99 * limit, top).is_ok());
        let refused = check_time_step(&model, RadiationKind::StateSpace, 1.01 * limit, top).expect_err("refused");
        assert!(
            refused.contains("highest wave component") && refused.contains("Δt ≤"),
            "{refused}"
        );
        let scale = model.report.response_scale[0];
        let target = model.report.time_step_error_target;
        let mut worst = 0.0f64;
        for omega in [0.125, 0.25, 0.375, 0.5] {
            let measured = discrete_response(&model, limit, omega);
            let fitted = model.fitted_response(omega)[(0, 0)];
            worst = worst.max((measured - fitted).norm() / scale);
        }
        eprintln!("limit {limit} s, pole rule {pole_rule} s, measured error at the limit {worst:e}");
        assert!(worst <= 1.001 * target, "error {worst:e} at the limit, target {target}");
        assert!(worst > 0.3 * target, "the limit is not far inside the rule: {worst:e}");
        // The same Δt for waves up to the pole is refused.
        assert!(check_time_step(&model, RadiationKind::StateSpace, limit, fastest).is_err());
    }

    #[test]
    fn time_step_rules_refuse_steps_that_do_not_resolve_the_components_or_fold_the_band_onto_them() {
        let model = piston_model(0.6, 2.0);
        let top = 3.0;
        let w_max = model.report.band_rad_s.1;
        let fold_limit = 2.0 * std::f64::consts::PI / (w_max + top);
        assert!(check_time_step(&model, RadiationKind::Convolution, fold_limit, top).is_ok());
        let refused = check_time_step(&model, RadiationKind::Convolution, 1.01 * fold_limit, top).expect_err("refused");
        assert!(
            refused.contains("ω_max") && refused.contains("highest wave component"),
            "{refused}"
        );
        assert!(check_time_step(&model, RadiationKind::Constant, 10.0, top).is_ok());
        // A step at or beyond the component's Nyquist limit is refused whatever the fit.
        assert!(check_time_step(&model, RadiationKind::StateSpace, std::f64::consts::PI / top, top).is_err());
        for bad in [0.0, -1.0, f64::NAN] {
            assert!(check_time_step(&model, RadiationKind::StateSpace, bad, top).is_err());
            assert!(check_time_step(&model, RadiationKind::StateSpace, 0.01, bad).is_err());
            assert!(StateSpaceMemory::new(&model, bad).is_err());
            assert!(KernelMemory::new(&model, bad).is_err());
        }
    }

    #[test]
    fn state_space_memory_maps_the_model_dofs_to_the_canonical_four() {
        let model = piston_model(0.6, 2.0);
        let mut memory = StateSpaceMemory::new(&model, 0.01).expect("builds");
        let d = memory.instantaneous_damping();
        let w = Dof::Piston.index();
        for i in 0..4 {
            for j in 0..4 {
                assert_eq!(d[(i, j)] != 0.0, (i, j) == (w, w), "({i}, {j})");
            }
        }
        // Surge, heave and pitch velocities drive nothing and receive nothing.
        memory.advance(&Vector4::new(1.0, 2.0, 3.0, 0.0), &Vector4::new(1.0, 2.0, 3.0, 0.0));
        assert!(memory.states().iter().all(|&x| x == 0.0));
        memory.advance(&piston(1.0), &piston(1.0));
        let f = memory.force(&piston(1.0));
        assert!(f[w] != 0.0 && f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0);
    }
}
