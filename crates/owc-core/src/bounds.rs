//! Upper bounds on the mean power a device can absorb at one frequency (docs/BOUNDS.md).
//!
//! Three bounds per unit wave amplitude squared, each for the model's own DOFs (SDOF: the water
//! column alone; MDOF: surge, heave, pitch and the water column):
//! - **all modes, optimal control**: P = (1/8) Xᴴ B⁺ X, a force on every DOF chosen freely
//!   (B⁺ the pseudo-inverse over B's radiating eigenvectors: a mode that does not radiate cannot
//!   be excited either, by Haskind's relation, and absorbs nothing);
//! - **the chamber PTO, reactive**: the one pneumatic PTO with the best complex conductance
//!   Λ = Y*, P = |q|² / (8 Re Y);
//! - **the chamber PTO, passive**: the best real conductance G = |Y| ≥ 0, P = |q|² / (4 (|Y| + Re Y)).
//!
//! Here q = ω |f_pᵀ Z⁻¹ X| is the volume flux the wave drives through an open chamber
//! (p̂ = 0), and Y = iω (f_pᵀ Z⁻¹ f_p + C_a) the chamber's admittance: with a conductance Λ the
//! pressure is p̂ = −i q̂ a / (Λ + Y), from the system  Z ξ̂ − f_p p̂ = a X,
//! iω f_p·ξ̂ + (Λ + iω C_a) p̂ = 0  that [`CoupledSystem::solve_linear`] solves.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use num_complex::Complex64;

use crate::assembly::CoupledSystem;

/// Eigenvalues of B below this fraction of its largest are treated as not radiating. A BEM table
/// satisfies Haskind's relation to 1–4 % (the lab buoy's Capytaine table: 1.5–4 %), so X has
/// components of that relative size δ along B's null directions, whose eigenvalues are noise of
/// order ε ≈ 1e-5 of the largest; δ²/ε would then add several times the true bound. Dropping
/// directions below 1e-3 keeps every mode that radiates a thousandth of the strongest.
const RADIATING_EIGENVALUE_FRACTION: f64 = 1e-3;

/// A chamber loss Re Y at or below this fraction of |Y| is lossless: no PTO can absorb power
/// through it (and a finite flux q would make the bound infinite: no value is given then).
const LOSSLESS_ADMITTANCE_FRACTION: f64 = 1e-12;

/// The three bounds of one model at one frequency, per unit wave amplitude squared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitPowerBounds {
    /// (1/8) Xᴴ B⁺ X, W/m².
    pub all_modes_w_m2: f64,
    /// The chamber PTO with the optimal complex conductance, W/m² (`None`: infinite or undefined).
    pub reactive_pto_w_m2: Option<f64>,
    /// The chamber PTO with the best real conductance, W/m² (`None`: infinite or undefined).
    pub passive_pto_w_m2: Option<f64>,
    /// That best real conductance |Y|, m³ s⁻¹ Pa⁻¹ (`None` where Y is not finite).
    pub passive_conductance_m3_s_pa: Option<f64>,
    /// Open-chamber volume flux per unit amplitude q = ω |f_pᵀ Z⁻¹ X|, m³ s⁻¹ m⁻¹.
    pub open_chamber_flux_m2_s: f64,
    /// Chamber admittance Y = iω (f_pᵀ Z⁻¹ f_p + C_a), m³ s⁻¹ Pa⁻¹.
    pub admittance_m3_s_pa: Complex64,
}

impl UnitPowerBounds {
    /// The bounds of `system` (NaN fields where Z is singular: a lossless resonance).
    pub fn of(system: &CoupledSystem) -> UnitPowerBounds {
        let radiating = RadiatingModes::of(&system.radiation_damping);
        let all_modes_w_m2 = radiating.inverse_form(&system.excitation) / 8.0;
        let (open_chamber_flux_m2_s, admittance_m3_s_pa, chamber_motion) = chamber_flux_and_admittance(system);
        let q2 = open_chamber_flux_m2_s * open_chamber_flux_m2_s;
        let y = admittance_m3_s_pa;
        let finite = y.re.is_finite() && y.im.is_finite() && q2.is_finite();
        // Re Y = ω² wᴴ B w (w = Z⁻¹ f_p, Z symmetric): the chamber's radiation loss, taken over
        // B's radiating modes so that noise in B cannot make it zero or negative.
        let w = system.omega_rad_s;
        let loss = w * w * radiating.quadratic_form(&chamber_motion);
        // Without loss: zero if nothing is driven, else unbounded (no value).
        let lossless = (q2 == 0.0).then_some(0.0);
        let reactive = if !finite {
            None
        } else if loss > LOSSLESS_ADMITTANCE_FRACTION * y.norm() {
            Some(q2 / (8.0 * loss))
        } else {
            lossless
        };
        // The passive optimum is reached by the solver itself, so it uses Y as solved.
        let passive = if !finite {
            None
        } else if y.norm() + y.re > LOSSLESS_ADMITTANCE_FRACTION * y.norm() {
            Some(q2 / (4.0 * (y.norm() + y.re)))
        } else {
            lossless
        };
        UnitPowerBounds {
            all_modes_w_m2,
            reactive_pto_w_m2: reactive,
            passive_pto_w_m2: passive,
            passive_conductance_m3_s_pa: finite.then(|| y.norm()),
            open_chamber_flux_m2_s,
            admittance_m3_s_pa,
        }
    }

    /// Mean power with a real conductance G ≥ 0 through the chamber PTO, per unit amplitude
    /// squared, W/m²: ½ G q² / |G + Y|².
    pub fn linear_pto_w_m2(&self, conductance_m3_s_pa: f64) -> f64 {
        let q2 = self.open_chamber_flux_m2_s * self.open_chamber_flux_m2_s;
        let denominator = (Complex64::from(conductance_m3_s_pa) + self.admittance_m3_s_pa).norm_sqr();
        if conductance_m3_s_pa == 0.0 {
            0.0
        } else {
            0.5 * conductance_m3_s_pa * q2 / denominator
        }
    }

    /// The bounds for a wave amplitude a (m): each times a².
    pub fn at_amplitude(&self, wave_amplitude_m: f64) -> PowerBounds {
        let a2 = wave_amplitude_m * wave_amplitude_m;
        PowerBounds {
            all_modes_w: self.all_modes_w_m2 * a2,
            reactive_pto_w: self.reactive_pto_w_m2.map(|p| p * a2),
            passive_pto_w: self.passive_pto_w_m2.map(|p| p * a2),
            passive_conductance_m3_s_pa: self.passive_conductance_m3_s_pa,
        }
    }
}

/// The bounds of a regular wave or a sea state, W.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerBounds {
    /// All modes with optimal control, W.
    pub all_modes_w: f64,
    /// The chamber PTO, optimal complex conductance, W.
    pub reactive_pto_w: Option<f64>,
    /// The chamber PTO, best real conductance, W.
    pub passive_pto_w: Option<f64>,
    /// The best real conductance, m³ s⁻¹ Pa⁻¹ (in a sea state: the one G best over the spectrum).
    pub passive_conductance_m3_s_pa: Option<f64>,
}

/// The bounds in a sea state: each frequency's bound times its component's squared amplitude
/// a_k² (m²), summed (optimal control follows each frequency), and for the passive PTO the one
/// real conductance best over the whole spectrum ([`best_passive_conductance`]).
pub fn spectral_bounds(bounds: &[UnitPowerBounds], amplitudes_m2: &[f64]) -> PowerBounds {
    let sum = |bound: fn(&UnitPowerBounds) -> Option<f64>| -> Option<f64> {
        bounds
            .iter()
            .zip(amplitudes_m2)
            .map(|(b, a2)| bound(b).map(|p| p * a2))
            .sum()
    };
    let passive = best_passive_conductance(bounds, amplitudes_m2);
    PowerBounds {
        all_modes_w: sum(|b| Some(b.all_modes_w_m2)).unwrap_or(f64::NAN),
        reactive_pto_w: sum(|b| b.reactive_pto_w_m2),
        passive_pto_w: passive.map(|(_, p)| p),
        passive_conductance_m3_s_pa: passive.map(|(g, _)| g),
    }
}

/// B's radiating modes: the eigenvectors of its symmetric part whose eigenvalues exceed
/// [`RADIATING_EIGENVALUE_FRACTION`] of the largest.
struct RadiatingModes {
    modes: Vec<(f64, DVector<f64>)>,
}

impl RadiatingModes {
    fn of(radiation_damping: &DMatrix<f64>) -> RadiatingModes {
        // B is symmetric in theory; its symmetric part is what dissipates (xᴴ B x = xᴴ B_s x).
        let symmetric = (radiation_damping + radiation_damping.transpose()) * 0.5;
        let eigen = SymmetricEigen::new(symmetric);
        let largest = eigen.eigenvalues.iter().cloned().fold(0.0, f64::max);
        let modes = eigen
            .eigenvalues
            .iter()
            .enumerate()
            .filter(|&(_, &lambda)| largest > 0.0 && lambda > RADIATING_EIGENVALUE_FRACTION * largest)
            .map(|(k, &lambda)| (lambda, eigen.eigenvectors.column(k).into_owned()))
            .collect();
        RadiatingModes { modes }
    }

    /// |vᵀ x|² of one mode.
    fn projection(mode: &DVector<f64>, x: &DVector<Complex64>) -> f64 {
        mode.iter()
            .zip(x.iter())
            .map(|(v, x)| x * *v)
            .sum::<Complex64>()
            .norm_sqr()
    }

    /// xᴴ B⁺ x over the radiating modes.
    fn inverse_form(&self, x: &DVector<Complex64>) -> f64 {
        self.modes
            .iter()
            .map(|(lambda, v)| Self::projection(v, x) / lambda)
            .sum()
    }

    /// xᴴ B x over the radiating modes.
    fn quadratic_form(&self, x: &DVector<Complex64>) -> f64 {
        self.modes
            .iter()
            .map(|(lambda, v)| Self::projection(v, x) * lambda)
            .sum()
    }
}

/// q = ω |f_pᵀ Z⁻¹ X| (m² s⁻¹), Y = iω (f_pᵀ Z⁻¹ f_p + C_a) (m³ s⁻¹ Pa⁻¹) and the motion per
/// unit pressure w = Z⁻¹ f_p; NaN where Z is singular.
fn chamber_flux_and_admittance(system: &CoupledSystem) -> (f64, Complex64, DVector<Complex64>) {
    let w = system.omega_rad_s;
    let n = system.dof_count();
    let nan = Complex64::new(f64::NAN, f64::NAN);
    let mut rhs = DMatrix::<Complex64>::zeros(n, 2);
    for i in 0..n {
        rhs[(i, 0)] = system.excitation[i];
        rhs[(i, 1)] = Complex64::from(system.pressure_force[i]);
    }
    let Some(solution) = system.impedance().lu().solve(&rhs) else {
        return (f64::NAN, nan, DVector::from_element(n, nan));
    };
    let project =
        |column: usize| -> Complex64 { (0..n).map(|i| solution[(i, column)] * system.pressure_force[i]).sum() };
    let flux = w * project(0).norm();
    let admittance = Complex64::new(0.0, w) * (project(1) + system.air_compliance_m3_pa);
    (flux, admittance, solution.column(1).into_owned())
}

/// The real conductance G ≥ 0 that maximizes Σ_k c_k P_k(G) over several frequencies (a sea
/// state: c_k = 2 w_k, the squared amplitude of component k), and that maximum, W.
///
/// Each P_k(G) = ½ G q_k² / |G + Y_k|² rises from 0 to its peak at |Y_k| and falls as 1/G; the
/// sum is scanned on a logarithmic grid over [min |Y_k| / 100, max |Y_k| · 100] and refined by
/// golden-section search around the best grid point (to 1e-8 in log G).
pub fn best_passive_conductance(bounds: &[UnitPowerBounds], weights_m2: &[f64]) -> Option<(f64, f64)> {
    let total = |g: f64| -> f64 {
        bounds
            .iter()
            .zip(weights_m2)
            .map(|(b, &c)| c * b.linear_pto_w_m2(g))
            .sum()
    };
    let magnitudes: Vec<f64> = bounds
        .iter()
        .map(|b| b.admittance_m3_s_pa.norm())
        .filter(|y| y.is_finite() && *y > 0.0)
        .collect();
    if magnitudes.len() != bounds.len() || magnitudes.is_empty() {
        return None;
    }
    let lo = magnitudes.iter().cloned().fold(f64::INFINITY, f64::min).ln() - 100f64.ln();
    let hi = magnitudes.iter().cloned().fold(0.0, f64::max).ln() + 100f64.ln();
    const GRID: usize = 48;
    let step = (hi - lo) / GRID as f64;
    let (mut best, mut best_value) = (lo, f64::NEG_INFINITY);
    for i in 0..=GRID {
        let x = lo + step * i as f64;
        let value = total(x.exp());
        if value > best_value {
            (best, best_value) = (x, value);
        }
    }
    // Golden section on [best − step, best + step] in x = ln G.
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (best - step, best + step);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (total(c.exp()), total(d.exp()));
    while b - a > 1e-8 {
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = total(c.exp());
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = total(d.exp());
        }
    }
    let x = 0.5 * (a + b);
    let value = total(x.exp()).max(best_value);
    value.is_finite().then(|| (x.exp(), value))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-DOF water column: Z = −ω² A + iω B + C, f_p = −S (pressure pushes the surface
    /// down), X given.
    fn column(omega: f64, added_mass: f64, damping: f64, stiffness: f64, excitation: Complex64) -> CoupledSystem {
        CoupledSystem {
            model: crate::assembly::Model::Sdof,
            omega_rad_s: omega,
            mass: DMatrix::zeros(1, 1),
            added_mass: DMatrix::from_element(1, 1, added_mass),
            radiation_damping: DMatrix::from_element(1, 1, damping),
            additional_damping: DMatrix::zeros(1, 1),
            stiffness: DMatrix::from_element(1, 1, stiffness),
            excitation: DVector::from_element(1, excitation),
            pressure_force: DVector::from_element(1, -4.0),
            air_compliance_m3_pa: 4.0 / (1.4 * 101_325.0),
        }
    }

    /// With one DOF the chamber PTO controls it fully: the reactive bound is |X|²/(8B) exactly,
    /// whatever the air's compliance and the column's stiffness and inertia.
    #[test]
    fn the_reactive_pto_of_a_single_column_reaches_the_all_modes_bound() {
        for &(omega, a, b, c) in &[
            (0.5, 3.0e3, 800.0, 3.9e4),
            (2.0, 1.0e4, 20.0, 3.9e4),
            (6.0, 50.0, 5.0e3, 1.0),
        ] {
            let system = column(omega, a, b, c, Complex64::new(1.2e4, -3.0e3));
            let bounds = UnitPowerBounds::of(&system);
            let exact = (1.2e4f64.powi(2) + 3.0e3f64.powi(2)) / (8.0 * b);
            assert!((bounds.all_modes_w_m2 / exact - 1.0).abs() < 1e-13);
            let reactive = bounds.reactive_pto_w_m2.expect("finite");
            assert!((reactive / exact - 1.0).abs() < 1e-9, "{reactive} vs {exact}");
            assert!(bounds.passive_pto_w_m2.expect("finite") <= reactive * (1.0 + 1e-12));
        }
    }

    /// The passive bound is the largest ½ G |p̂|² the full (n+1) solve gives over real G, and it
    /// is reached at G = |Y|.
    #[test]
    fn the_passive_bound_is_the_best_the_linear_solve_gives() {
        let system = column(1.3, 2.0e3, 600.0, 3.9e4, Complex64::new(9.0e3, 2.0e3));
        let bounds = UnitPowerBounds::of(&system);
        let power = |g: f64| 0.5 * g * system.solve_linear(1.0, g).expect("solves").pressure_pa.norm_sqr();
        let best = bounds.passive_conductance_m3_s_pa.expect("finite");
        let at_best = power(best);
        assert!((at_best / bounds.passive_pto_w_m2.expect("finite") - 1.0).abs() < 1e-10);
        for factor in [0.5, 0.9, 0.99, 1.01, 1.1, 2.0] {
            assert!(power(best * factor) < at_best);
        }
        assert!((bounds.linear_pto_w_m2(0.3 * best) / power(0.3 * best) - 1.0).abs() < 1e-10);
    }

    /// A mode that does not radiate neither absorbs nor makes the bound infinite.
    #[test]
    fn a_mode_that_does_not_radiate_adds_nothing() {
        let damping = DMatrix::from_row_slice(2, 2, &[300.0, 0.0, 0.0, 0.0]);
        let excitation = DVector::from_row_slice(&[Complex64::new(0.0, 600.0), Complex64::new(1e-12, 0.0)]);
        let bound = RadiatingModes::of(&damping).inverse_form(&excitation) / 8.0;
        assert!((bound - 600.0f64.powi(2) / (8.0 * 300.0)).abs() < 1e-9);
    }

    /// A lossless chamber (no radiation damping) absorbs nothing, and nothing is excited.
    #[test]
    fn a_lossless_column_gives_zero_not_nan() {
        let system = column(1.0, 1.0e3, 0.0, 3.9e4, Complex64::new(0.0, 0.0));
        let bounds = UnitPowerBounds::of(&system);
        assert_eq!(bounds.all_modes_w_m2, 0.0);
        assert_eq!(bounds.reactive_pto_w_m2, Some(0.0));
        assert_eq!(bounds.passive_pto_w_m2, Some(0.0));
    }

    /// The best single conductance over several frequencies: for one frequency it is |Y|; for
    /// two, no grid point of G does better than the search's answer.
    #[test]
    fn the_best_conductance_over_a_spectrum_beats_every_other() {
        let one = UnitPowerBounds::of(&column(1.0, 2.0e3, 600.0, 3.9e4, Complex64::new(9.0e3, 0.0)));
        let (g, p) = best_passive_conductance(&[one], &[2.0]).expect("a best conductance");
        assert!((g / one.passive_conductance_m3_s_pa.expect("finite") - 1.0).abs() < 1e-6);
        assert!((p / (2.0 * one.passive_pto_w_m2.expect("finite")) - 1.0).abs() < 1e-12);
        let two = UnitPowerBounds::of(&column(2.5, 1.0e3, 2000.0, 3.9e4, Complex64::new(4.0e3, 1.0e3)));
        let (g, p) = best_passive_conductance(&[one, two], &[1.0, 3.0]).expect("a best conductance");
        for k in 0..400 {
            let trial = g * 10f64.powf((k as f64 - 200.0) / 100.0);
            assert!(one.linear_pto_w_m2(trial) + 3.0 * two.linear_pto_w_m2(trial) <= p * (1.0 + 1e-12));
        }
    }
}
