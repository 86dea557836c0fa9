//! One time step: Newmark-β for the motions, the trapezoidal rule for the chamber pressure, and
//! the nonlinear solve reduced to one scalar unknown (docs/TIME_DOMAIN.md, "Integration").
//!
//! With Δt fixed the Newmark effective matrix S = M + A + γΔt B + βΔt² C is constant, so it is
//! inverted once per run. The motion equation at t_n+1 is linear in ξ̈_n+1 but for the pressure
//! and the drag, and both act along f_p (plant.rs), so
//!     ξ̈_n+1 = a₀ + w p_e,   a₀ = S⁻¹(F − B ξ̇* − C ξ* − μ*),   w = S⁻¹ f_p,
//! with p_e = p + c|u|u/S_w the pressure plus the drag's equivalent pressure. Then
//!     f_p·ξ̇_n+1 = f_p·ξ̇₀ + γΔt φ p_e,   f_p·ξ_n+1 = f_p·ξ₀ + βΔt² φ p_e,   φ = f_p·S⁻¹f_p,
//! and the pressure equation becomes a scalar equation R(s) = 0 in the pneumatic unknown s
//! (p for a turbine, Q for an orifice). The drag's stroke u solves k|u|u + u = r in closed form.
//! R is solved by Newton's method kept inside a bracket by bisection (`solve_pressure`).

use nalgebra::{Matrix4, Vector4};

use super::chamber::{Chamber, Pneumatic};
use super::plant::{HullDrag, Memory, Plant, WaterColumnDrag};
use super::{NEWMARK_BETA, NEWMARK_GAMMA};
use crate::error::{Error, Result};
use crate::pto::{DynamicEvaluation, PneumaticLaw, PtoState};
use std::cell::Cell;

/// The state at t_n: what Newmark and the trapezoidal rule carry from step to step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Displacements ξ, m or rad.
    pub displacement: Vector4<f64>,
    /// Velocities ξ̇, m/s or rad/s.
    pub velocity: Vector4<f64>,
    /// Accelerations ξ̈, m/s² or rad/s².
    pub acceleration: Vector4<f64>,
    /// The pneumatic unknown s (p in Pa for a turbine, Q in m³/s for an orifice).
    pub unknown: f64,
    /// Chamber gauge pressure p, Pa.
    pub pressure_pa: f64,
    /// Volume flux out through the turbine Q, m³/s.
    pub volume_flux_m3_s: f64,
    /// dp/dt of the isentropic law at this state, Pa/s (0 for the other laws).
    pub pressure_rate_pa_s: f64,
    /// s at t_n−1 and t_n−2 (the starting value's extrapolation; s(0) before the run).
    pub previous_unknowns: [f64; 2],
    /// The PTO law's own state (a turbine's rotor; crate::pto::PtoState), zero without one.
    pub pto: PtoState,
}

/// Scales of the scaled corrections of the convergence test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionScales {
    /// ω² a, m/s²: added to ‖ξ̈‖∞.
    pub acceleration: f64,
    /// ρ g a (Pa, turbine) or ω a S_w (m³/s, orifice): added to |s|.
    pub pneumatic: f64,
}

/// How the nonlinear solve stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Converged when both scaled corrections are below this.
    pub tolerance: f64,
    /// Iteration cap per step.
    pub maximum_iterations: usize,
    /// The scales.
    pub scales: CorrectionScales,
}

/// The step of a run: everything constant for Δt fixed, factored once.
#[derive(Debug, Clone, PartialEq)]
pub struct NewmarkStep {
    dt: f64,
    inverse_dt: f64,
    beta_dt2: f64,
    gamma_dt: f64,
    /// B + D_eff (the memory's instantaneous damping), N·s/m.
    damping: Matrix4<f64>,
    stiffness: Matrix4<f64>,
    pressure_force: Vector4<f64>,
    /// S = M + A + γΔt B + βΔt² C.
    effective: Matrix4<f64>,
    /// S⁻¹.
    effective_inverse: Matrix4<f64>,
    /// w = S⁻¹ f_p: ξ̈ per unit pressure.
    pressure_response: Vector4<f64>,
    /// ‖w‖∞.
    pressure_response_max: f64,
    /// φ = f_p·S⁻¹f_p, m⁴ s² kg⁻¹ (volume per unit pressure per s²).
    pressure_coupling: f64,
    drag: WaterColumnDrag,
    /// k = γΔt φ c / S_w² of the stroke equation k|u|u + u = r, s/m.
    drag_stroke_coefficient: f64,
    hull_drag: HullDrag,
    pneumatic: Pneumatic,
    chamber: Chamber,
    newton: NewtonSettings,
}

/// One evaluation of the scalar pressure equation.
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    residual: f64,
    slope: f64,
    /// p_e = p + c|u|u/S_w, Pa, and dp_e/ds.
    effective_pressure: f64,
    effective_slope: f64,
    /// dp/dt of the isentropic law, Pa/s, and its slope in s (0 for the other laws).
    rate: f64,
    rate_slope: f64,
    /// The law's state's last relative Newton correction (a rotor's |δΩ|/Ω; 0 without one).
    state_correction: f64,
}

/// The scalar pressure equation R(s) = 0 of one step.
struct PressureEquation<'a> {
    step: &'a NewmarkStep,
    /// f_p·ξ̇ and f_p·ξ at t_n+1 for p_e = 0, m³/s and m³.
    volume_rate_known: f64,
    volume_change_known: f64,
    /// What the trapezoidal rule keeps from t_n: p_n, (f_p·ξ̇ + Q)_n, (dp/dt)_n.
    pressure: f64,
    outflow: f64,
    pressure_rate: f64,
    /// Whether the law has a state (a rotor), its value at t_n, and the law's last evaluation
    /// with its s (`None`: none yet). The next evaluation at s' starts the rotor's Newton from
    /// Ω + (s' − s) dΩ/ds, Newton's update of the pair (s, Ω), within O(δ²) of its root; the
    /// step's converged state is the last evaluation carried to the root to first order.
    dynamic: bool,
    pto_before: PtoState,
    last_dynamic: Cell<Option<(f64, DynamicEvaluation)>>,
}

impl NewmarkStep {
    /// Factors the step of `plant` with memory `memory` for the time step `dt` (s).
    #[allow(clippy::too_many_arguments)]
    pub fn new<M: Memory>(
        plant: &Plant,
        memory: &M,
        drag: WaterColumnDrag,
        hull_drag: HullDrag,
        pneumatic: Pneumatic,
        chamber: Chamber,
        dt: f64,
        newton: NewtonSettings,
    ) -> Option<NewmarkStep> {
        let (beta_dt2, gamma_dt) = (NEWMARK_BETA * dt * dt, NEWMARK_GAMMA * dt);
        let damping = if M::ACTIVE {
            plant.damping + memory.instantaneous_damping()
        } else {
            plant.damping
        };
        let effective = plant.inertia + damping * gamma_dt + plant.stiffness * beta_dt2;
        let effective_inverse = effective.lu().try_inverse()?;
        let pressure_response = effective_inverse * plant.pressure_force;
        let pressure_coupling = plant.pressure_force.dot(&pressure_response);
        let area = drag.free_surface_area_m2;
        Some(NewmarkStep {
            dt,
            inverse_dt: 1.0 / dt,
            beta_dt2,
            gamma_dt,
            damping,
            stiffness: plant.stiffness,
            pressure_force: plant.pressure_force,
            effective,
            effective_inverse,
            pressure_response,
            pressure_response_max: pressure_response.amax(),
            pressure_coupling,
            drag,
            drag_stroke_coefficient: gamma_dt * pressure_coupling * drag.coefficient_kg_m / (area * area),
            hull_drag,
            pneumatic,
            chamber,
            newton,
        })
    }

    /// Time step Δt, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The accelerations of a state at rest in the equations of motion at time t: M ξ̈ =
    /// F − B ξ̇ − C ξ − μ + f_p p − f_drag (the plant's own inertia, not S).
    pub fn initial_acceleration<M: Memory>(
        plant: &Plant,
        memory: &M,
        drag: &WaterColumnDrag,
        hull_drag: &HullDrag,
        force: &Vector4<f64>,
        state: &State,
    ) -> Option<Vector4<f64>> {
        let stroke = drag.stroke_m_s(plant.pressure_force.dot(&state.velocity));
        let effective_pressure = state.pressure_pa + drag.equivalent_pressure_pa(stroke);
        let mut right = force + plant.pressure_force * effective_pressure
            - plant.damping * state.velocity
            - plant.stiffness * state.displacement
            - hull_drag.force(&state.velocity);
        if M::ACTIVE {
            right -= memory.force(&state.velocity);
        }
        plant.inertia.lu().solve(&right)
    }

    /// The state at t_n with its pneumatic quantities and pressure rate from ξ, ξ̇, ξ̈ and p.
    pub fn state(
        &self,
        displacement: Vector4<f64>,
        velocity: Vector4<f64>,
        acceleration: Vector4<f64>,
        pressure_pa: f64,
    ) -> State {
        let unknown = self.pneumatic.unknown_of_pressure(pressure_pa);
        let (p, _, flux, _) = self.pneumatic.pressure_and_flux(unknown);
        let mut state = State {
            displacement,
            velocity,
            acceleration,
            unknown,
            pressure_pa: p,
            volume_flux_m3_s: flux,
            pressure_rate_pa_s: 0.0,
            previous_unknowns: [unknown; 2],
            pto: self.pneumatic.initial_state(unknown),
        };
        state.pressure_rate_pa_s = self.pressure_rate(&state);
        state
    }

    fn pressure_rate(&self, state: &State) -> f64 {
        if self.chamber.is_isentropic() {
            let fp = &self.pressure_force;
            self.chamber
                .isentropic_rate(
                    fp.dot(&state.displacement),
                    fp.dot(&state.velocity),
                    state.pressure_pa,
                    state.volume_flux_m3_s,
                )
                .0
        } else {
            0.0
        }
    }

    /// The drag's stroke u at t_n+1 for a pressure p (Pa), and p_e with its slope dp_e/dp:
    /// f_p·ξ̇ = −S_w u = f_p·ξ̇₀ + γΔt φ (p + c|u|u/S_w) gives k|u|u + u = r,
    /// r = −(f_p·ξ̇₀ + γΔt φ p)/S_w, whose one root is u = 2r / (1 + √(1 + 4k|r|)) (k ≥ 0).
    #[inline]
    fn effective_pressure(&self, volume_rate_known: f64, p: f64) -> (f64, f64) {
        if !self.drag.is_on() {
            return (p, 1.0);
        }
        let k = self.drag_stroke_coefficient;
        let r = -(volume_rate_known + self.gamma_dt * self.pressure_coupling * p) / self.drag.free_surface_area_m2;
        let u = 2.0 * r / (1.0 + (1.0 + 4.0 * k * r.abs()).sqrt());
        // dp_e/dp = 1 + (2c|u|/S_w) du/dp, du/dp = −(γΔt φ/S_w)/(1 + 2k|u|): = 1/(1 + 2k|u|).
        (p + self.drag.equivalent_pressure_pa(u), 1.0 / (1.0 + 2.0 * k * u.abs()))
    }

    /// The chain beyond the chamber at a state (a turbine of a curve), else `None`.
    #[inline]
    pub fn chain(&self, state: &State) -> Option<crate::pto::ChainInstant> {
        self.pneumatic.instant_chain(state.unknown, &state.pto)
    }

    /// The hull drag of the step.
    pub fn hull_drag(&self) -> &HullDrag {
        &self.hull_drag
    }

    /// Advances `state` from t_n to t_n+1 = `time_s` under the force F(t_n+1); returns the
    /// number of iterations of the scalar pressure equation (summed over the hull-drag Newton
    /// iterations when the hull has drag).
    ///
    /// With hull drag the motion equation holds −c|ξ̇|ξ̇ on the hull's own velocities, which is
    /// not along f_p: it is linearized about the current iterate v₀ of ξ̇_n+1,
    /// c|v|v ≈ c|v₀|v₀ + J (v − v₀), J = diag(2c|v₀|), and with v = v* + γΔt ξ̈ the step's matrix
    /// becomes S + γΔt J (a 4×4 inverse per iteration) and its known force gains
    /// −c|v₀|v₀ − J (v* − v₀). Each iteration solves the scalar pressure equation exactly, so this
    /// is Newton's method on the hull velocities; it stops when the scaled correction of the
    /// dragged DOFs' accelerations is below the tolerance (one more iteration above √ε, as the
    /// pressure equation does).
    pub fn advance<M: Memory>(
        &self,
        state: &mut State,
        memory: &mut M,
        force: &Vector4<f64>,
        time_s: f64,
    ) -> Result<usize> {
        let dt = self.dt;
        let (beta, gamma) = (NEWMARK_BETA, NEWMARK_GAMMA);
        let x_known = state.displacement + state.velocity * dt + state.acceleration * ((0.5 - beta) * dt * dt);
        let v_known = state.velocity + state.acceleration * ((1.0 - gamma) * dt);
        let mut right = force - self.damping * v_known - self.stiffness * x_known;
        if M::ACTIVE {
            right -= memory.history_force(&state.velocity);
        }
        let solved = if self.hull_drag.is_on() {
            self.solve_with_hull_drag(state, &x_known, &v_known, &right, time_s)?
        } else {
            self.solve_known(state, &x_known, &v_known, &right, time_s)?
        };
        if M::ACTIVE {
            memory.advance(&state.velocity, &solved.velocity);
        }
        let s1 = state.previous_unknowns[0];
        state.displacement = solved.displacement;
        state.velocity = solved.velocity;
        state.acceleration = solved.acceleration;
        state.previous_unknowns = [state.unknown, s1];
        state.unknown = solved.unknown;
        state.pressure_pa = solved.pressure_pa;
        state.volume_flux_m3_s = solved.volume_flux_m3_s;
        state.pressure_rate_pa_s = solved.pressure_rate_pa_s;
        state.pto = solved.pto;
        Ok(solved.iterations)
    }

    /// Newton's method on the hull drag (see [`NewmarkStep::advance`]).
    fn solve_with_hull_drag(
        &self,
        state: &State,
        x_known: &Vector4<f64>,
        v_known: &Vector4<f64>,
        right: &Vector4<f64>,
        time_s: f64,
    ) -> Result<Solved> {
        let settings = &self.newton;
        // Start from ξ̈_n+1 = ξ̈_n: v₀ = v* + γΔt ξ̈_n.
        let mut v0 = v_known + state.acceleration * self.gamma_dt;
        let mut iterations = 0;
        let mut polished = false;
        let dragged = self.hull_drag.coefficients.map(|c| if c != 0.0 { 1.0 } else { 0.0 });
        for _ in 0..settings.maximum_iterations {
            let jacobian = self.hull_drag.jacobian_diagonal(&v0);
            let linearized = self
                .linearized(&jacobian)
                .ok_or(Error::SingularSystem { omega_rad_s: f64::NAN })?;
            let known = right - self.hull_drag.force(&v0) - jacobian.component_mul(&(v_known - v0));
            let solved = linearized.solve_known(state, x_known, v_known, &known, time_s)?;
            iterations += solved.iterations;
            let correction = (solved.velocity - v0).component_mul(&dragged).amax() / self.gamma_dt;
            let scaled = correction / (solved.acceleration.amax() + settings.scales.acceleration);
            v0 = solved.velocity;
            if scaled < settings.tolerance {
                if scaled <= POLISH_BELOW || polished {
                    return Ok(Solved { iterations, ..solved });
                }
                polished = true;
            }
        }
        Err(not_converged(time_s, settings.maximum_iterations, f64::INFINITY))
    }

    /// The step with the hull drag's Jacobian diag(J) added to the damping: S + γΔt J factored.
    fn linearized(&self, jacobian: &Vector4<f64>) -> Option<NewmarkStep> {
        let mut effective = self.effective;
        for i in 0..4 {
            effective[(i, i)] += self.gamma_dt * jacobian[i];
        }
        let effective_inverse = effective.lu().try_inverse()?;
        let pressure_response = effective_inverse * self.pressure_force;
        let pressure_coupling = self.pressure_force.dot(&pressure_response);
        let area = self.drag.free_surface_area_m2;
        Some(NewmarkStep {
            effective,
            effective_inverse,
            pressure_response,
            pressure_response_max: pressure_response.amax(),
            pressure_coupling,
            drag_stroke_coefficient: self.gamma_dt * pressure_coupling * self.drag.coefficient_kg_m / (area * area),
            ..self.clone()
        })
    }

    /// The step's state at t_n+1 for the known part `right` = F − B v* − C x* (− μ*, − the hull
    /// drag's linearization) of S ξ̈_n+1 = right + f_p p_e.
    fn solve_known(
        &self,
        state: &State,
        x_known: &Vector4<f64>,
        v_known: &Vector4<f64>,
        right: &Vector4<f64>,
        time_s: f64,
    ) -> Result<Solved> {
        let acceleration_known = self.effective_inverse * right;
        let fp = &self.pressure_force;
        let equation = PressureEquation {
            step: self,
            volume_rate_known: fp.dot(&(v_known + acceleration_known * self.gamma_dt)),
            volume_change_known: fp.dot(&(x_known + acceleration_known * self.beta_dt2)),
            pressure: state.pressure_pa,
            outflow: fp.dot(&state.velocity) + state.volume_flux_m3_s,
            pressure_rate: state.pressure_rate_pa_s,
            dynamic: self.pneumatic.has_state(),
            pto_before: state.pto,
            last_dynamic: Cell::new(None),
        };
        // Start from the quadratic extrapolation of s_n, s_n−1, s_n−2 (s is smooth: the
        // pressure for a turbine, the flux for an orifice): an O(Δt³) guess.
        let [s1, s2] = state.previous_unknowns;
        let start = 3.0 * (state.unknown - s1) + s2;
        let solution = equation.solve(start, &acceleration_known, time_s)?;
        let unknown = solution.unknown;

        let (p, flux, pto) = match equation.last_dynamic.get() {
            Some((evaluated, last)) if equation.dynamic => {
                // A law with a state: the last evaluation carried from its s to the root by the
                // last correction δ to first order, instead of solving the rotor at the root
                // again. The step returns δ below √ε (scaled) or a polish's, O(δ_prev²), so what
                // is left, O(δ²), is rounding (as for the pressure rate, `Solution::at`).
                let ds = unknown - evaluated;
                let (p, dp, q, dq) = last.law;
                (p + dp * ds, q + dq * ds, last.state.advanced(&last.state_slope, ds))
            }
            _ => {
                let ((p, _, flux, _), pto, _) = equation.law(unknown);
                (p, flux, pto)
            }
        };
        let (effective_pressure, _) = self.effective_pressure(equation.volume_rate_known, p);
        let acceleration = acceleration_known + self.pressure_response * effective_pressure;
        Ok(Solved {
            displacement: x_known + acceleration * self.beta_dt2,
            velocity: v_known + acceleration * self.gamma_dt,
            acceleration,
            unknown,
            pressure_pa: p,
            volume_flux_m3_s: flux,
            pressure_rate_pa_s: solution.pressure_rate,
            iterations: solution.iterations,
            pto,
        })
    }
}

/// The state at t_n+1 a step found, before it is committed.
#[derive(Debug, Clone, Copy)]
struct Solved {
    displacement: Vector4<f64>,
    velocity: Vector4<f64>,
    acceleration: Vector4<f64>,
    unknown: f64,
    pressure_pa: f64,
    volume_flux_m3_s: f64,
    pressure_rate_pa_s: f64,
    iterations: usize,
    pto: PtoState,
}

impl PressureEquation<'_> {
    /// The PTO law at s for t_n+1, with the law's state there (the state at t_n for a law
    /// without one) and the state's last relative Newton correction (0 without one).
    #[inline]
    fn law(&self, s: f64) -> ((f64, f64, f64, f64), PtoState, f64) {
        let pneumatic = &self.step.pneumatic;
        if self.dynamic {
            let guess = match self.last_dynamic.get() {
                Some((evaluated, last)) => {
                    last.state.rotor_speed_rad_s + last.state_slope.rotor_speed_rad_s * (s - evaluated)
                }
                None => 0.0,
            };
            let e = pneumatic.dynamic_pressure_and_flux(s, &self.pto_before, self.step.dt, guess);
            self.last_dynamic.set(Some((s, e)));
            (e.law, e.state, e.relative_correction)
        } else {
            (pneumatic.pressure_and_flux(s), self.pto_before, 0.0)
        }
    }

    /// R(s) and dR/ds; `None` outside the isentropic law's domain (p_atm + p ≤ 0 or V ≤ 0),
    /// which lies below every root (both bounds are lower bounds on s).
    #[inline]
    fn evaluate(&self, s: f64) -> Option<Evaluation> {
        let step = self.step;
        let ((p, dp_ds, q, dq_ds), _, state_correction) = self.law(s);
        let (effective_pressure, de_dp) = step.effective_pressure(self.volume_rate_known, p);
        let effective_slope = de_dp * dp_ds;
        let fp_v = self.volume_rate_known + step.gamma_dt * step.pressure_coupling * effective_pressure;
        let dfp_v = step.gamma_dt * step.pressure_coupling * effective_slope;
        let chamber = &step.chamber;
        let (residual, slope, rate, rate_slope) = if !chamber.compressible {
            // Incompressible: the constraint f_p·ξ̇ + Q = 0 at t_n+1.
            (fp_v + q, dfp_v + dq_ds, 0.0, 0.0)
        } else if chamber.law == super::ChamberLaw::Isentropic {
            let fp_x = self.volume_change_known + step.beta_dt2 * step.pressure_coupling * effective_pressure;
            if chamber.atmospheric + p <= 0.0 || chamber.air_volume + fp_x <= 0.0 {
                return None;
            }
            let dfp_x = step.beta_dt2 * step.pressure_coupling * effective_slope;
            let (rate, d_x, d_v, d_p, d_q) = chamber.isentropic_rate(fp_x, fp_v, p, q);
            let rate_slope = d_x * dfp_x + d_v * dfp_v + d_p * dp_ds + d_q * dq_ds;
            (
                (p - self.pressure) * step.inverse_dt - 0.5 * (self.pressure_rate + rate),
                dp_ds * step.inverse_dt - 0.5 * rate_slope,
                rate,
                rate_slope,
            )
        } else {
            // Linearized: C_a (p_n+1 − p_n)/Δt = −½ (f_p·ξ̇ + Q)_n − ½ (f_p·ξ̇ + Q)_n+1.
            (
                chamber.compliance * (p - self.pressure) * step.inverse_dt + 0.5 * self.outflow + 0.5 * (fp_v + q),
                chamber.compliance * dp_ds * step.inverse_dt + 0.5 * (dfp_v + dq_ds),
                0.0,
                0.0,
            )
        };
        Some(Evaluation {
            residual,
            slope,
            effective_pressure,
            effective_slope,
            rate,
            rate_slope,
            state_correction,
        })
    }

    /// Newton's method on R(s) = 0 from `start`, kept inside a bracket [lower, upper] by
    /// bisection (R increases with s; the bracket grows geometrically until R changes sign).
    /// Converged when the scaled corrections of s and of ξ̈ = a₀ + w p_e are both below the
    /// tolerance, as in the full Newton.
    fn solve(&self, start: f64, acceleration_known: &Vector4<f64>, time_s: f64) -> Result<Solution> {
        let step = self.step;
        let settings = &step.newton;
        let scales = &settings.scales;
        let mut lower = f64::NEG_INFINITY;
        let mut upper = f64::INFINITY;
        let mut s = start;
        let mut iterations = 0;
        let mut polished = false;
        loop {
            iterations += 1;
            let Some(e) = self.evaluate(s) else {
                // Below the isentropic law's domain: the root is above.
                lower = s;
                s = bracket_step(lower, upper, scales.pneumatic);
                if iterations >= settings.maximum_iterations {
                    return Err(not_converged(time_s, iterations, f64::INFINITY));
                }
                continue;
            };
            if e.residual < 0.0 {
                lower = s;
            } else if e.residual > 0.0 {
                upper = s;
            }
            let newton = s - e.residual / e.slope;
            if newton == s || !e.residual.is_finite() {
                if !e.residual.is_finite() {
                    return Err(not_converged(time_s, iterations, f64::INFINITY));
                }
                if self.dynamic && e.state_correction > POLISH_BELOW && iterations < settings.maximum_iterations {
                    // s is at its root for the state's corrected value, which the state's own
                    // Newton has not confirmed yet: evaluate again at s from it.
                    continue;
                }
                // A correction below one ulp of s (or R(s) = 0 exactly): R(s) is rounding.
                return Ok(Solution::at(s, 0.0, iterations, &e));
            }
            let next = if e.slope > 0.0 && newton > lower && newton < upper {
                newton
            } else {
                bracket_step(lower, upper, scales.pneumatic)
            };
            let correction = next - s;
            if !next.is_finite() {
                return Err(not_converged(time_s, iterations, f64::INFINITY));
            }
            let mut scaled = correction.abs() / (next.abs() + scales.pneumatic);
            if self.dynamic {
                // Newton on the pair (s, Ω): the rotor's correction must pass as well.
                scaled = scaled.max(e.state_correction);
            }
            if scaled < settings.tolerance {
                // ξ̈ = a₀ + w p_e moves by w δp_e, δp_e ≈ (dp_e/ds) δs; ‖ξ̈‖∞ is only needed
                // once the pneumatic correction has passed.
                let effective_correction = e.effective_slope * correction;
                let acceleration =
                    acceleration_known + step.pressure_response * (e.effective_pressure + effective_correction);
                let scaled_motion = step.pressure_response_max * effective_correction.abs()
                    / (acceleration.amax() + scales.acceleration);
                scaled = scaled.max(scaled_motion);
            }
            if scaled < settings.tolerance {
                // Converged. Newton leaves an error of order the correction squared; a correction
                // above √ε would leave more than rounding, so one more update makes the step
                // equations hold to rounding whatever the tolerance (the 5×5 Newton of the
                // reference stopped there, up to 2e-9 of P̄ away from its converged answer).
                if scaled <= POLISH_BELOW || polished || iterations >= settings.maximum_iterations {
                    return Ok(Solution::at(next, correction, iterations, &e));
                }
                polished = true;
            } else if iterations >= settings.maximum_iterations {
                return Err(not_converged(time_s, iterations, scaled));
            }
            s = next;
        }
    }
}

/// The root of one step's pressure equation.
#[derive(Debug, Clone, Copy)]
struct Solution {
    unknown: f64,
    iterations: usize,
    /// dp/dt of the isentropic law at s_n+1, Pa/s: the last evaluation's, carried over the last
    /// correction δ to first order (its error is O(δ²), below rounding once converged).
    pressure_rate: f64,
}

impl Solution {
    fn at(unknown: f64, correction: f64, iterations: usize, last: &Evaluation) -> Solution {
        Solution {
            unknown,
            iterations,
            pressure_rate: last.rate + last.rate_slope * correction,
        }
    }
}

fn not_converged(time_s: f64, iterations: usize, scaled_correction: f64) -> Error {
    Error::NewtonNotConverged {
        time_s,
        iterations,
        scaled_correction,
    }
}

/// A converged correction above this (√ε) gets one more Newton update.
const POLISH_BELOW: f64 = 1.5e-8;

/// The next iterate when Newton's step leaves the bracket: its midpoint once both ends are
/// known, else a step beyond the known end that doubles (at least) each time.
fn bracket_step(lower: f64, upper: f64, scale: f64) -> f64 {
    match (lower.is_finite(), upper.is_finite()) {
        (true, true) => 0.5 * (lower + upper),
        (true, false) => lower + (lower.abs() + scale),
        (false, true) => upper - (upper.abs() + scale),
        (false, false) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::device::PowerTakeOff;
    use crate::pto::StepUnknown;
    use crate::time_domain::plant::NoMemory;
    use crate::time_domain::ChamberLaw;
    use nalgebra::Matrix4;

    const ATMOSPHERIC: f64 = 101_325.0;
    const AREA: f64 = 0.3;
    const VOLUME: f64 = 0.06;

    /// A fully coupled 4-DOF plant of laboratory size (symmetric, positive definite M + A).
    fn plant(compliance: f64) -> Plant {
        let inertia = Matrix4::new(
            90.0, 4.0, -6.0, 2.0, 4.0, 110.0, 3.0, 8.0, -6.0, 3.0, 12.0, -1.0, 2.0, 8.0, -1.0, 40.0,
        );
        let damping = Matrix4::new(
            20.0, 1.0, -2.0, 0.5, 1.0, 35.0, 1.5, 4.0, -2.0, 1.5, 3.0, -0.2, 0.5, 4.0, -0.2, 15.0,
        );
        let stiffness = Matrix4::from_diagonal(&Vector4::new(50.0, 3000.0, 400.0, 2900.0));
        Plant {
            inertia,
            damping,
            stiffness,
            pressure_force: Vector4::new(0.0, AREA, -0.02, -AREA),
            compliance_m3_pa: compliance,
        }
    }

    fn step(plant: &Plant, pto: PowerTakeOff, law: ChamberLaw, drag_coefficient: f64, dt: f64) -> NewmarkStep {
        let drag = WaterColumnDrag {
            coefficient_kg_m: drag_coefficient,
            free_surface_area_m2: AREA,
        };
        let newton = NewtonSettings {
            tolerance: 1e-6,
            maximum_iterations: 60,
            scales: CorrectionScales {
                acceleration: 1.0,
                pneumatic: match pto.law(1.225).step_unknown() {
                    StepUnknown::Pressure => 500.0,
                    StepUnknown::Flux => 0.05,
                },
            },
        };
        let chamber = Chamber::new(law, plant.compliance_m3_pa, VOLUME, 1.4, ATMOSPHERIC);
        NewmarkStep::new(
            plant,
            &NoMemory,
            drag,
            HullDrag::default(),
            Pneumatic::new(pto, 1.225),
            chamber,
            dt,
            newton,
        )
        .expect("regular")
    }

    const PTOS: [PowerTakeOff; 2] = [
        PowerTakeOff::LinearTurbine {
            conductance_m3_s_pa: 2e-4,
        },
        PowerTakeOff::Orifice {
            discharge_coefficient: 0.9,
            area_m2: 2e-3,
        },
    ];

    /// Every chamber and PTO, with and without drag: (PTO, law, C_a, c).
    fn variants() -> Vec<(PowerTakeOff, ChamberLaw, f64, f64)> {
        let compliance = VOLUME / (1.4 * ATMOSPHERIC);
        let mut list = Vec::new();
        for pto in PTOS {
            for (law, c_a) in [
                (ChamberLaw::Linearized, compliance),
                (ChamberLaw::Isentropic, compliance),
                (ChamberLaw::Linearized, 0.0),
            ] {
                for drag in [0.0, 150.0] {
                    list.push((pto, law, c_a, drag));
                }
            }
        }
        list
    }

    /// A state in motion: the water rising into the chamber, some inflow.
    fn moving(step: &NewmarkStep, pressure_pa: f64) -> State {
        step.state(
            Vector4::new(0.004, -0.01, 0.02, 0.015),
            Vector4::new(-0.02, 0.05, -0.1, 0.12),
            Vector4::new(0.3, -0.8, 0.5, -1.1),
            pressure_pa,
        )
    }

    #[test]
    fn the_reduced_step_solves_the_coupled_equations() {
        // The state after a step satisfies the motion equation with the pressure and the drag
        // (the elimination of the linear mechanics is exact) and the chamber's trapezoidal rule,
        // each written out as the reference's 5×5 Newton writes its residuals.
        let dt = 0.006;
        let force = Vector4::new(12.0, -40.0, 3.0, 35.0);
        for (pto, law, compliance, drag_coefficient) in variants() {
            let plant = plant(compliance);
            let step = step(&plant, pto, law, drag_coefficient, dt);
            let before = moving(&step, -150.0);
            let mut after = before;
            step.advance(&mut after, &mut NoMemory, &force, dt).expect("converges");
            let fp = plant.pressure_force;
            let drag = step.drag;
            let stroke = drag.stroke_m_s(fp.dot(&after.velocity));
            let motion = plant.inertia * after.acceleration
                + plant.damping * after.velocity
                + plant.stiffness * after.displacement
                - force
                - fp * (after.pressure_pa + drag.equivalent_pressure_pa(stroke));
            assert!(
                motion.amax() < 1e-11 * force.amax(),
                "{pto:?} {law:?} C_a {compliance}: {motion}"
            );
            let chamber = step.chamber;
            let outflow = |s: &State| fp.dot(&s.velocity) + s.volume_flux_m3_s;
            let rate = |s: &State| {
                chamber
                    .isentropic_rate(
                        fp.dot(&s.displacement),
                        fp.dot(&s.velocity),
                        s.pressure_pa,
                        s.volume_flux_m3_s,
                    )
                    .0
            };
            let (residual, scale) = if compliance == 0.0 {
                (outflow(&after), after.volume_flux_m3_s.abs())
            } else if law == ChamberLaw::Isentropic {
                (
                    (after.pressure_pa - before.pressure_pa) / dt - 0.5 * (rate(&before) + rate(&after)),
                    rate(&after).abs(),
                )
            } else {
                (
                    compliance * (after.pressure_pa - before.pressure_pa) / dt
                        + 0.5 * (outflow(&before) + outflow(&after)),
                    after.volume_flux_m3_s.abs(),
                )
            };
            assert!(
                residual.abs() < 1e-10 * scale,
                "{pto:?} {law:?} C_a {compliance}: {residual:e} of {scale:e}"
            );
            // The stored pressure rate is that of the new state (to rounding).
            if law == ChamberLaw::Isentropic && compliance > 0.0 {
                assert!((after.pressure_rate_pa_s - rate(&after)).abs() < 1e-10 * rate(&after).abs());
            }
        }
    }

    #[test]
    fn the_bracketed_newton_finds_the_root_from_any_start() {
        // Starting values far on either side, and below the isentropic law's domain
        // (p < −p_atm), reach the same step as the extrapolated start.
        let dt = 0.006;
        let force = Vector4::new(12.0, -40.0, 3.0, 35.0);
        for (pto, law, compliance, drag_coefficient) in variants() {
            let plant = plant(compliance);
            let step = step(&plant, pto, law, drag_coefficient, dt);
            let before = moving(&step, 80.0);
            let mut expected = before;
            step.advance(&mut expected, &mut NoMemory, &force, dt)
                .expect("converges");
            let s = before.unknown;
            let far_below = step.pneumatic.unknown_of_pressure(-1.5 * ATMOSPHERIC);
            let far_above = step.pneumatic.unknown_of_pressure(1e7);
            for start in [far_below, far_above, -s, 0.0] {
                // The start is 3(s_n − s_n−1) + s_n−2.
                let mut state = State {
                    previous_unknowns: [s, start],
                    ..before
                };
                let iterations = step.advance(&mut state, &mut NoMemory, &force, dt).expect("converges");
                let gap = (state.pressure_pa - expected.pressure_pa).abs();
                assert!(
                    gap <= 1e-9 * expected.pressure_pa.abs(),
                    "{pto:?} {law:?} C_a {compliance} start {start}: p {} vs {} ({iterations} iterations)",
                    state.pressure_pa,
                    expected.pressure_pa
                );
            }
        }
    }

    #[test]
    fn a_linear_step_converges_in_two_iterations() {
        // Linear turbine, linearized chamber, no drag: R(s) is linear, so the first Newton
        // update is the root and the second confirms it.
        let plant = plant(VOLUME / (1.4 * ATMOSPHERIC));
        let step = step(&plant, PTOS[0], ChamberLaw::Linearized, 0.0, 0.006);
        let mut state = moving(&step, -150.0);
        let iterations = step
            .advance(&mut state, &mut NoMemory, &Vector4::new(12.0, -40.0, 3.0, 35.0), 0.006)
            .expect("converges");
        assert!(iterations <= 2, "{iterations}");
    }
}
