//! The power take-off (PHYSICS.md §4, §12): the law relating the chamber's gauge pressure p
//! (Pa) to the volume flux Q (m³/s) out through the turbine, in the form each solver needs.
//!
//! A case describes its PTO by a [`PowerTakeOff`] (the data of `[pto]`); at an air density it
//! becomes a [`Law`], which every solver uses through [`PneumaticLaw`]:
//!
//! ```text
//! PowerTakeOff ──law(ρ_air)──► Law: PneumaticLaw
//!   time domain  (time_domain::step)  pressure_and_flux(s), unknown_of_pressure(p), step_unknown
//!   frequency    (frequency)          linear_conductance | square_law_loss | harmonic_residual
//!   spectral     (sea_state)          linear_conductance | gaussian_residual, gaussian_mean_power
//!                                     (through a per-sea-state GaussianMemo: gaussian_residual_memo,
//!                                     gaussian_statistics; across sea states, a law's own
//!                                     gaussian_fixed_point with its SpeedTable: spectral_rotor)
//!   rotor state  (time_domain::step)  has_state, initial_state, dynamic_pressure_and_flux
//!   output                            label, instant_chain, harmonic/gaussian_power_chain
//! ```
//!
//! One file per law ([`linear`], [`orifice`], [`turbine`]; the turbine's rotor in [`rotor`] and
//! its spectral fixed point in [`spectral_rotor`]). [`Law`] is an enum with one variant
//! per law and dispatches by a `match` in this file (enum dispatch: the time-domain step calls
//! `pressure_and_flux` in its Newton loop, and a `match` inlines where a `dyn` call would not). Nothing outside this module matches on the law; docs/ARCHITECTURE.md
//! ("PTO layer") lists what a new law touches.

pub mod control;
pub mod curve;
pub mod generator;
pub mod linear;
pub mod orifice;
pub mod rotor;
pub mod spectral_rotor;
pub mod turbine;

pub use control::Rotor;
pub use generator::{EfficiencyCurve, Generator};
pub use linear::LinearTurbine;
pub use orifice::Orifice;
pub use spectral_rotor::SpeedTable;
pub use turbine::{CurveTurbine, ReliefValve, TurbineCurve, TurbineKind};

/// Power take-off as a case gives it: the law relating the volume flux Q out of the chamber to
/// its gauge pressure p, with its parameters.
// A turbine's curve is held inline (turbine::MAXIMUM_CURVE_POINTS), so the type stays `Copy`
// plain data, as the case and the time-domain inputs use it; the size (1.6 kB) is copied once
// per solve, never in a loop.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PowerTakeOff {
    /// Wells-type turbine, Q = G p.
    LinearTurbine {
        /// Conductance G ≥ 0, m³/(s·Pa).
        conductance_m3_s_pa: f64,
    },
    /// Impulse-type turbine or orifice, Q = C_d A_o sign(p) √(2|p|/ρ_air) (seed eq. 8).
    Orifice {
        /// Discharge coefficient C_d, dimensionless.
        discharge_coefficient: f64,
        /// Orifice area A_o, m².
        area_m2: f64,
    },
    /// Wells or biradial turbine of a dimensionless curve Ψ(Φ), Π(Φ) at rotor diameter D and
    /// constant speed Ω, with an optional relief valve ([`turbine`]).
    Turbine {
        /// Wells or biradial.
        kind: TurbineKind,
        /// The characteristic curve.
        curve: TurbineCurve,
        /// Rotor diameter D, m.
        rotor_diameter_m: f64,
        /// Rotor speed Ω, rad/s.
        rotor_speed_rad_s: f64,
        /// The relief valve, if any.
        relief_valve: Option<ReliefValve>,
        /// The generator on the rotor's shaft.
        generator: Generator,
        /// The rotor's inertia and the generator's speed control ([`rotor`]); `None`: the
        /// speed is held at `rotor_speed_rad_s` (then its initial speed).
        rotor: Option<Rotor>,
    },
}

impl PowerTakeOff {
    /// Orifice pressure-loss coefficient K_q = ρ_air / (2 C_d² A_o²), Pa·s²/m⁶ (p = K_q |Q| Q).
    pub fn quadratic_loss_coefficient(discharge_coefficient: f64, area_m2: f64, air_density_kg_m3: f64) -> f64 {
        orifice::loss_coefficient(discharge_coefficient, area_m2, air_density_kg_m3)
    }

    /// The law in air of density ρ_air (kg/m³): what the solvers use.
    pub fn law(&self, air_density_kg_m3: f64) -> Law {
        match *self {
            PowerTakeOff::LinearTurbine { conductance_m3_s_pa } => Law::Linear(LinearTurbine { conductance_m3_s_pa }),
            PowerTakeOff::Orifice {
                discharge_coefficient,
                area_m2,
            } => Law::Orifice(Orifice::new(discharge_coefficient, area_m2, air_density_kg_m3)),
            PowerTakeOff::Turbine {
                kind,
                curve,
                rotor_diameter_m,
                rotor_speed_rad_s,
                relief_valve,
                generator,
                rotor,
            } => Law::Turbine(CurveTurbine::new(
                kind,
                curve,
                rotor_diameter_m,
                rotor_speed_rad_s,
                air_density_kg_m3,
                relief_valve,
                generator,
                rotor,
            )),
        }
    }

    /// The law's name as outputs and messages write it (`linear_turbine`, `orifice`,
    /// `wells_turbine`, `biradial_turbine`).
    pub fn label(&self) -> &'static str {
        // The label does not depend on the air density.
        self.law(1.0).label()
    }

    /// The curve and rotor of a turbine of a curve, for reading (`turbine_table` samples the
    /// curve); `None` for the other laws.
    pub fn turbine_curve(&self) -> Option<TurbineCurveView<'_>> {
        match self {
            PowerTakeOff::Turbine {
                curve,
                rotor_diameter_m,
                rotor_speed_rad_s,
                ..
            } => Some(TurbineCurveView {
                curve,
                rotor_diameter_m: *rotor_diameter_m,
                rotor_speed_rad_s: *rotor_speed_rad_s,
            }),
            PowerTakeOff::LinearTurbine { .. } | PowerTakeOff::Orifice { .. } => None,
        }
    }
}

/// A turbine's curve with the rotor it runs at ([`PowerTakeOff::turbine_curve`]).
#[derive(Debug, Clone, Copy)]
pub struct TurbineCurveView<'a> {
    /// The characteristic curve Ψ(Φ), Π(Φ).
    pub curve: &'a TurbineCurve,
    /// Rotor diameter D, m.
    pub rotor_diameter_m: f64,
    /// Rotor speed Ω (constant, or initial under a control law), rad/s.
    pub rotor_speed_rad_s: f64,
}

/// Which quantity the time-domain step solves for (its pneumatic unknown s).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepUnknown {
    /// s = p, Pa: laws whose Q(p) is smooth.
    Pressure,
    /// s = Q, m³/s: laws whose Q(p) has an infinite slope somewhere (p(Q) is then smooth).
    Flux,
}

/// What a pneumatic PTO law provides to the solvers. Every function is pure; the law's
/// parameters (at the case's air density) are in the implementing value.
pub trait PneumaticLaw {
    /// The law's name in outputs and messages (snake_case, as the case file's `pto.type`).
    fn label(&self) -> &'static str;

    // --- time domain (time_domain::step) ---

    /// The unknown s the step's Newton iteration solves for.
    fn step_unknown(&self) -> StepUnknown;
    /// (p, dp/ds, Q, dQ/ds) at the unknown s: Pa, m³/s and their slopes. Both p(s) and Q(s)
    /// must increase with s (the step brackets its root on that).
    fn pressure_and_flux(&self, s: f64) -> (f64, f64, f64, f64);
    /// The unknown s of a pressure p (Pa): the inverse of p(s) (with a state: at its initial
    /// value).
    fn unknown_of_pressure(&self, pressure_pa: f64) -> f64;
    /// Whether the law carries a state from step to step (a turbine's rotor): then the step
    /// calls [`PneumaticLaw::dynamic_pressure_and_flux`] instead of
    /// [`PneumaticLaw::pressure_and_flux`].
    fn has_state(&self) -> bool {
        false
    }
    /// The state at the start of a run whose unknown is s.
    fn initial_state(&self, _s: f64) -> PtoState {
        PtoState::default()
    }
    /// (p, dp/ds, Q, dQ/ds) at t_n+1 for the unknown s there, the law's state at t_n
    /// (`previous`) and the step Δt (s), with the state at t_n+1 it implies; the slopes are
    /// total (the state's dependence on s included). `speed_guess_rad_s` starts the state's
    /// own solve (≤ 0: from `previous`); the state's equation is solved by Newton to within a
    /// correction the step's own Newton iteration then tests ([`DynamicEvaluation`]).
    fn dynamic_pressure_and_flux(
        &self,
        s: f64,
        previous: &PtoState,
        _time_step_s: f64,
        _speed_guess_rad_s: f64,
    ) -> DynamicEvaluation {
        DynamicEvaluation {
            law: self.pressure_and_flux(s),
            state: *previous,
            state_slope: PtoState::default(),
            relative_correction: 0.0,
        }
    }
    /// The chain beyond the chamber at one instant of the time domain; `None` for a law with
    /// no turbine model.
    fn instant_chain(&self, _s: f64, _state: &PtoState) -> Option<ChainInstant> {
        None
    }

    // --- frequency domain, regular waves (frequency) ---

    /// G (m³ s⁻¹ Pa⁻¹) when the law is linear, Q = G p: then no describing function is iterated.
    fn linear_conductance(&self) -> Option<f64>;
    /// K_q (Pa s² m⁻⁶) when the law is exactly p = K_q |Q| Q: the solvers' closed-form fixed
    /// points (frequency's Schur Newton) apply.
    fn square_law_loss(&self) -> Option<f64>;
    /// The equivalent conductance when nothing flows (Q̂ → 0), m³ s⁻¹ Pa⁻¹ (∞ for an orifice).
    fn conductance_without_flow(&self) -> f64;
    /// The describing-function residual φ = ln(G / G_eq(|Q̂|)) of a trial conductance G
    /// (m³ s⁻¹ Pa⁻¹) whose harmonic flux has amplitude |Q̂| (m³/s); G_eq = |Q̂| / |p̂₁|, p̂₁ the
    /// first harmonic of the law's pressure for Q = |Q̂| cos θ. It increases with G|Q̂|.
    fn harmonic_residual(&self, conductance_m3_s_pa: f64, flux_amplitude_m3_s: f64) -> f64;

    // --- spectral (sea_state) ---

    /// The Gaussian-linearization residual φ = ln(G / G_eq(σ_Q)) of a trial conductance G whose
    /// flux has standard deviation σ_Q (m³/s), G_eq = E[Q²]/E[Q p(Q)] (minimum mean-square
    /// error, PHYSICS §11).
    fn gaussian_residual(&self, conductance_m3_s_pa: f64, flux_std_m3_s: f64) -> f64;
    /// A conductance (m³ s⁻¹ Pa⁻¹) near the Gaussian fixed point's, where its iteration starts
    /// by secant steps; `None`: the iteration expands a bracket from 1e-4 m³/(s·Pa) by factors
    /// e² (the orifice's, unchanged).
    fn gaussian_start(&self) -> Option<f64> {
        None
    }
    /// E[p Q] (W) of a zero-mean Gaussian flux of standard deviation σ_Q (m³/s) through the law,
    /// linearized to G (m³ s⁻¹ Pa⁻¹) with pressure variance σ_p² (Pa²).
    fn gaussian_mean_power(&self, conductance_m3_s_pa: f64, pressure_variance_pa2: f64, flux_std_m3_s: f64) -> f64;

    // --- the chain beyond the chamber (turbine shaft, generator) ---

    /// Mean shaft and electrical power of a harmonic flux out of the chamber of amplitude
    /// |Q̂| (m³/s); `None` for a law with no turbine model (the pneumatic power is all it gives).
    fn harmonic_power_chain(&self, _flux_amplitude_m3_s: f64) -> Option<PowerChain> {
        None
    }
    /// The same for a zero-mean Gaussian flux of standard deviation σ_Q (m³/s).
    fn gaussian_power_chain(&self, _flux_std_m3_s: f64) -> Option<PowerChain> {
        None
    }

    // --- one sea state's fixed point with a memo (sea_state) ---

    /// [`PneumaticLaw::gaussian_residual`] with what the law keeps between the residuals of
    /// one sea state's fixed point (`memo`, fresh for each sea state, so a result depends on
    /// its sea state alone): the turbine keeps its settled-speed walk and its last residual's
    /// powers ([`GaussianMemo`]).
    fn gaussian_residual_memo(&self, conductance_m3_s_pa: f64, flux_std_m3_s: f64, _memo: &mut GaussianMemo) -> f64 {
        self.gaussian_residual(conductance_m3_s_pa, flux_std_m3_s)
    }
    /// ([`PneumaticLaw::gaussian_mean_power`], [`PneumaticLaw::gaussian_power_chain`]) at the
    /// fixed point, with the memo of its residuals.
    fn gaussian_statistics(
        &self,
        conductance_m3_s_pa: f64,
        pressure_variance_pa2: f64,
        flux_std_m3_s: f64,
        _memo: &mut GaussianMemo,
    ) -> (f64, Option<PowerChain>) {
        (
            self.gaussian_mean_power(conductance_m3_s_pa, pressure_variance_pa2, flux_std_m3_s),
            self.gaussian_power_chain(flux_std_m3_s),
        )
    }
    /// One sea state's Gaussian fixed point by the law's own method, where it has one (a turbine
    /// on a rotor: [`spectral_rotor`]), with a table kept across sea states: `flux(G)` gives
    /// σ_Q (m³/s) and d ln σ_Q/d ln G of a trial G (m³ s⁻¹ Pa⁻¹). `Some((G, residuals))` only
    /// where the law's exact residual ([`PneumaticLaw::gaussian_residual_memo`], left in
    /// `memo`) at G is within `tolerance`; `None`: the generic fixed point (sea_state).
    fn gaussian_fixed_point(
        &self,
        _flux: &dyn Fn(f64) -> (f64, f64),
        _tolerance: f64,
        _table: &mut SpeedTable,
        _memo: &mut GaussianMemo,
    ) -> Option<(f64, usize)> {
        None
    }
}

/// What a law keeps between the Gaussian residuals of one sea state's fixed point
/// ([`PneumaticLaw::gaussian_residual_memo`]); plain data, empty at the start of each sea state.
#[derive(Debug, Clone, Default)]
pub struct GaussianMemo {
    /// The settled-speed search's walk of the last residuals (a turbine on a rotor).
    pub(crate) walk: rotor::SpeedWalk,
    /// The last residual's pass: its conductance and what the statistics need.
    pub(crate) last: Option<turbine::LastGaussian>,
}

/// Mean powers beyond the chamber: the turbine's shaft and the generator's output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowerChain {
    /// Mean turbine shaft power P̄_t, W.
    pub shaft_power_w: f64,
    /// Mean electrical power P̄_e, W.
    pub electrical_power_w: f64,
    /// The rotor's speed, rad/s: the constant speed, or the one its control settles to.
    pub rotor_speed_rad_s: f64,
}

/// The state a PTO law carries from step to step in the time domain: a turbine's rotor (zero
/// for the laws without one), with the chain's instantaneous terms at that state (so that the
/// recorder need not evaluate the curve again).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PtoState {
    /// Rotor speed Ω, rad/s.
    pub rotor_speed_rad_s: f64,
    /// Net torque T_t − T_gen on the rotor, N m.
    pub net_torque_n_m: f64,
    /// The turbine's torque T_t, N m.
    pub turbine_torque_n_m: f64,
    /// The generator control's torque T_c (converted to electricity), N m.
    pub control_torque_n_m: f64,
    /// The overspeed brake's torque T_b = T_gen − T_c, N m.
    pub brake_torque_n_m: f64,
    /// Flux through the relief valve Q_v, m³/s (0 without one).
    pub valve_flux_m3_s: f64,
}

impl PtoState {
    /// The state plus `slope` × δs, field by field: a state carried along its equation's root
    /// by a change δs of the step's unknown (to first order; the rest is O(δs²)).
    #[inline]
    pub fn advanced(&self, slope: &PtoState, ds: f64) -> PtoState {
        PtoState {
            rotor_speed_rad_s: self.rotor_speed_rad_s + slope.rotor_speed_rad_s * ds,
            net_torque_n_m: self.net_torque_n_m + slope.net_torque_n_m * ds,
            turbine_torque_n_m: self.turbine_torque_n_m + slope.turbine_torque_n_m * ds,
            control_torque_n_m: self.control_torque_n_m + slope.control_torque_n_m * ds,
            brake_torque_n_m: self.brake_torque_n_m + slope.brake_torque_n_m * ds,
            valve_flux_m3_s: self.valve_flux_m3_s + slope.valve_flux_m3_s * ds,
        }
    }
}

/// One evaluation of a law with a state at t_n+1
/// ([`PneumaticLaw::dynamic_pressure_and_flux`]): the step's Newton iteration on s and the
/// state's own Newton (a rotor's speed) together are Newton's method on the pair (s, Ω), the
/// speed eliminated by its linearization (docs/PTO.md "Rotor and control").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicEvaluation {
    /// (p, dp/ds, Q, dQ/ds): Pa, m³/s and their total slopes in s.
    pub law: (f64, f64, f64, f64),
    /// The state at t_n+1 for this s, after the state's last Newton correction (applied to
    /// first order).
    pub state: PtoState,
    /// d/ds of every field of `state` along the root of the state's equation (per unit of s;
    /// its `rotor_speed_rad_s` is dΩ_n+1/ds): the next evaluation at s' starts the speed from
    /// Ω + (s' − s) dΩ/ds, the pair's Newton update, and the step's converged state is
    /// `state` carried to its final s to first order ([`PtoState::advanced`]).
    pub state_slope: PtoState,
    /// |δΩ|/Ω of that last correction (dimensionless): the step's convergence test includes
    /// it beside its own scaled correction of s (0 for a law without a state).
    pub relative_correction: f64,
}

/// The chain beyond the chamber at one instant of the time domain.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainInstant {
    /// Turbine shaft power P_t = T_t Ω, W.
    pub shaft_power_w: f64,
    /// The generator's mechanical input T_c Ω (at constant speed: P_t), W.
    pub generator_input_w: f64,
    /// Power of the overspeed brake T_b Ω, W.
    pub brake_power_w: f64,
    /// Electrical power P_e, W.
    pub electrical_power_w: f64,
    /// Rotor speed Ω, rad/s.
    pub rotor_speed_rad_s: f64,
    /// ½ I Ω², J (0 at constant speed).
    pub rotor_kinetic_energy_j: f64,
    /// Flux through the relief valve Q_v, m³/s (0 without one).
    pub valve_flux_m3_s: f64,
}

/// A PTO law at the case's air density: one variant per law (the module's registry).
#[allow(clippy::large_enum_variant)] // as PowerTakeOff: the curve inline, the type `Copy`
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// [`linear`].
    Linear(LinearTurbine),
    /// [`orifice`].
    Orifice(Orifice),
    /// [`turbine`].
    Turbine(CurveTurbine),
}

impl Law {
    /// [`PowerTakeOff::law`].
    pub fn new(power_take_off: PowerTakeOff, air_density_kg_m3: f64) -> Law {
        power_take_off.law(air_density_kg_m3)
    }
}

/// Calls the same method on whichever law `$law` holds.
macro_rules! dispatch {
    ($law:expr, $inner:ident => $call:expr) => {
        match $law {
            Law::Linear($inner) => $call,
            Law::Orifice($inner) => $call,
            Law::Turbine($inner) => $call,
        }
    };
}

impl PneumaticLaw for Law {
    fn label(&self) -> &'static str {
        dispatch!(self, l => l.label())
    }
    #[inline]
    fn step_unknown(&self) -> StepUnknown {
        dispatch!(self, l => l.step_unknown())
    }
    #[inline]
    fn pressure_and_flux(&self, s: f64) -> (f64, f64, f64, f64) {
        dispatch!(self, l => l.pressure_and_flux(s))
    }
    #[inline]
    fn unknown_of_pressure(&self, pressure_pa: f64) -> f64 {
        dispatch!(self, l => l.unknown_of_pressure(pressure_pa))
    }
    #[inline]
    fn has_state(&self) -> bool {
        dispatch!(self, l => l.has_state())
    }
    fn initial_state(&self, s: f64) -> PtoState {
        dispatch!(self, l => l.initial_state(s))
    }
    #[inline]
    fn dynamic_pressure_and_flux(
        &self,
        s: f64,
        previous: &PtoState,
        time_step_s: f64,
        speed_guess_rad_s: f64,
    ) -> DynamicEvaluation {
        dispatch!(self, l => l.dynamic_pressure_and_flux(s, previous, time_step_s, speed_guess_rad_s))
    }
    #[inline]
    fn instant_chain(&self, s: f64, state: &PtoState) -> Option<ChainInstant> {
        dispatch!(self, l => l.instant_chain(s, state))
    }
    fn linear_conductance(&self) -> Option<f64> {
        dispatch!(self, l => l.linear_conductance())
    }
    fn square_law_loss(&self) -> Option<f64> {
        dispatch!(self, l => l.square_law_loss())
    }
    fn conductance_without_flow(&self) -> f64 {
        dispatch!(self, l => l.conductance_without_flow())
    }
    #[inline]
    fn harmonic_residual(&self, conductance_m3_s_pa: f64, flux_amplitude_m3_s: f64) -> f64 {
        dispatch!(self, l => l.harmonic_residual(conductance_m3_s_pa, flux_amplitude_m3_s))
    }
    #[inline]
    fn gaussian_residual(&self, conductance_m3_s_pa: f64, flux_std_m3_s: f64) -> f64 {
        dispatch!(self, l => l.gaussian_residual(conductance_m3_s_pa, flux_std_m3_s))
    }
    fn gaussian_start(&self) -> Option<f64> {
        dispatch!(self, l => l.gaussian_start())
    }
    fn gaussian_mean_power(&self, conductance_m3_s_pa: f64, pressure_variance_pa2: f64, flux_std_m3_s: f64) -> f64 {
        dispatch!(self, l => l.gaussian_mean_power(conductance_m3_s_pa, pressure_variance_pa2, flux_std_m3_s))
    }
    fn harmonic_power_chain(&self, flux_amplitude_m3_s: f64) -> Option<PowerChain> {
        dispatch!(self, l => l.harmonic_power_chain(flux_amplitude_m3_s))
    }
    fn gaussian_power_chain(&self, flux_std_m3_s: f64) -> Option<PowerChain> {
        dispatch!(self, l => l.gaussian_power_chain(flux_std_m3_s))
    }
    #[inline]
    fn gaussian_residual_memo(&self, conductance_m3_s_pa: f64, flux_std_m3_s: f64, memo: &mut GaussianMemo) -> f64 {
        dispatch!(self, l => l.gaussian_residual_memo(conductance_m3_s_pa, flux_std_m3_s, memo))
    }
    fn gaussian_statistics(
        &self,
        conductance_m3_s_pa: f64,
        pressure_variance_pa2: f64,
        flux_std_m3_s: f64,
        memo: &mut GaussianMemo,
    ) -> (f64, Option<PowerChain>) {
        dispatch!(self, l => l.gaussian_statistics(conductance_m3_s_pa, pressure_variance_pa2, flux_std_m3_s, memo))
    }
    fn gaussian_fixed_point(
        &self,
        flux: &dyn Fn(f64) -> (f64, f64),
        tolerance: f64,
        table: &mut SpeedTable,
        memo: &mut GaussianMemo,
    ) -> Option<(f64, usize)> {
        dispatch!(self, l => l.gaussian_fixed_point(flux, tolerance, table, memo))
    }
}
