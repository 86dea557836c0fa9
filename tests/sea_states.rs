//! Irregular seas in the frequency domain (PHYSICS.md §11): the Schur-complement response basis
//! against the full coupled solve, spectral power against the regular-wave quadrature, the
//! narrow-band limit, and the Gaussian orifice fixed point.

mod common;

use std::f64::consts::PI;

use common::{device, relative_difference, synthetic_database, Rng};
use owc_core::sea_state::{self, ResponseBasis, GAUSSIAN_CONDUCTANCE_FACTOR};
use owc_core::spectrum::{Spectrum, TabulatedSpectrum};
use owc_core::{frequency, CoupledSystem, FrequencyDomainOptions, HydroDatabase, Model, PowerTakeOff};

const P_ATM: f64 = 101_325.0;
const RHO_AIR: f64 = 1.225;
const AREA: f64 = 0.125_663_7;

fn database() -> HydroDatabase {
    // A wide band, so that a laboratory sea state (ω_p ≈ 3–5 rad/s) lies inside it.
    let frequencies: Vec<f64> = (0..60).map(|k| 0.5 + 0.33 * k as f64).collect();
    synthetic_database(&mut Rng::new(11), &frequencies)
}

fn system(db: &HydroDatabase, model: Model, omega: f64, pto: PowerTakeOff) -> CoupledSystem {
    let coefficients = db.coefficients_at(omega).expect("inside the band");
    CoupledSystem::assemble(&device(pto, true), &coefficients, model, P_ATM).expect("dofs")
}

/// A uniform trapezoidal grid on [lo, hi] with `n` nodes: (ω_k, Δω_k).
fn grid(lo: f64, hi: f64, n: usize) -> Vec<(f64, f64)> {
    let step = (hi - lo) / (n - 1) as f64;
    (0..n)
        .map(|k| {
            (
                lo + step * k as f64,
                if k == 0 || k == n - 1 { 0.5 * step } else { step },
            )
        })
        .collect()
}

fn linear(g: f64) -> PowerTakeOff {
    PowerTakeOff::LinearTurbine { conductance_m3_s_pa: g }
}

fn orifice() -> PowerTakeOff {
    PowerTakeOff::Orifice {
        discharge_coefficient: 0.9,
        area_m2: 1.133_54e-3,
    }
}

#[test]
fn the_response_basis_equals_the_full_coupled_solve() {
    let db = database();
    for model in Model::ALL {
        for omega in [1.0, 3.3, 7.7, 15.0] {
            let s = system(&db, model, omega, linear(0.0));
            let basis = ResponseBasis::new(&s).expect("Z invertible");
            for g in [0.0, 1e-6, 2e-4, 0.1, 1e3] {
                let full = s.solve_linear(1.0, g).expect("solvable");
                let p = basis.pressure_per_amplitude(g);
                assert!((p - full.pressure_pa).norm() <= 1e-12 * full.pressure_pa.norm().max(1e-300) + 1e-300);
                let x = basis.displacement_per_amplitude(g);
                let scale = full.displacement.norm();
                assert!(
                    (x - &full.displacement).norm() <= 1e-12 * scale,
                    "{model:?} ω = {omega}, G = {g}"
                );
            }
        }
    }
}

#[test]
fn spectral_power_of_a_linear_turbine_is_the_quadrature_of_the_regular_wave_power() {
    let db = database();
    let spectrum = Spectrum::jonswap(0.08, 1.6, 3.3);
    let g = 2e-4;
    let amplitude = 0.05;
    for model in Model::ALL {
        let nodes = grid(0.5, 19.97, 300);
        let systems: Vec<CoupledSystem> = nodes.iter().map(|&(w, _)| system(&db, model, w, linear(g))).collect();
        let bases: Vec<ResponseBasis> = systems.iter().map(|s| ResponseBasis::new(s).expect("basis")).collect();
        let weights: Vec<f64> = nodes.iter().map(|&(w, dw)| spectrum.density_rad(w) * dw).collect();
        let spectral = sea_state::solve(&bases, &weights, &linear(g), RHO_AIR, AREA, 1e-12, 200).expect("solves");
        // Σ_k (2 S_k Δω_k / a²) P̄_regular(ω_k; a), each P̄_regular from the (n+1) system.
        let quadrature: f64 = systems
            .iter()
            .zip(&weights)
            .map(|(s, w)| {
                let regular = frequency::solve(s, amplitude, &linear(g), RHO_AIR, &FrequencyDomainOptions::default())
                    .expect("regular");
                2.0 * w / (amplitude * amplitude) * regular.mean_power_w
            })
            .sum();
        let difference = relative_difference(spectral.mean_power_w, quadrature);
        assert!(difference < 1e-12, "{model:?}: {difference:e}");
        assert!(spectral.mean_power_w > 0.0);
    }
}

#[test]
fn a_very_narrow_spectrum_is_the_regular_wave_of_equal_energy() {
    // A triangle of half-width δ around ω0 holding m0: the spectral P̄ tends to the regular P̄
    // at a = √(2 m0) as δ → 0, with an error O(δ²) from the curvature of |p̂(ω)|².
    let db = database();
    let (omega0, m0, g): (f64, f64, f64) = (4.2, 1.0e-3, 3e-4);
    let amplitude = (2.0 * m0).sqrt();
    for model in Model::ALL {
        let s0 = system(&db, model, omega0, linear(g));
        let regular = frequency::solve(&s0, amplitude, &linear(g), RHO_AIR, &FrequencyDomainOptions::default())
            .expect("regular")
            .mean_power_w;
        let mut errors = Vec::new();
        for half_width in [0.04, 0.02, 0.01] {
            let f0 = omega0 / (2.0 * PI);
            let df = half_width / (2.0 * PI);
            let peak = m0 / df; // ∫ triangle = peak × df
            let spectrum = Spectrum::tabulated(TabulatedSpectrum {
                frequency_hz: vec![f0 - df, f0, f0 + df],
                density_m2_hz: vec![0.0, peak, 0.0],
            });
            assert!((spectrum.moment(0) / m0 - 1.0).abs() < 1e-12);
            let nodes = grid(omega0 - half_width, omega0 + half_width, 201);
            let bases: Vec<ResponseBasis> = nodes
                .iter()
                .map(|&(w, _)| ResponseBasis::new(&system(&db, model, w, linear(g))).expect("basis"))
                .collect();
            let weights: Vec<f64> = nodes.iter().map(|&(w, dw)| spectrum.density_rad(w) * dw).collect();
            let spectral = sea_state::solve(&bases, &weights, &linear(g), RHO_AIR, AREA, 1e-12, 200).expect("solves");
            errors.push(relative_difference(spectral.mean_power_w, regular));
        }
        // Second order: halving δ twice divides the error by ≈ 16 (measured 15.9 and 15.8 for
        // SDOF and MDOF; 3.1e-4 and 1.4e-5 at δ = 0.01 rad/s).
        eprintln!("{model:?}: narrow-band errors {errors:?}");
        assert!(errors[2] < 1e-3, "{model:?}: {errors:?}");
        assert!(errors[0] / errors[2] > 12.0, "{model:?}: not second order: {errors:?}");
    }
}

#[test]
fn the_gaussian_orifice_reaches_its_fixed_point() {
    let db = database();
    let loss = PowerTakeOff::quadratic_loss_coefficient(0.9, 1.133_54e-3, RHO_AIR);
    for (hm0, tp) in [(0.02, 1.4), (0.08, 1.6), (0.15, 2.2)] {
        let spectrum = Spectrum::jonswap(hm0, tp, 3.3);
        for model in Model::ALL {
            let nodes = grid(0.5, 19.97, 300);
            let bases: Vec<ResponseBasis> = nodes
                .iter()
                .map(|&(w, _)| ResponseBasis::new(&system(&db, model, w, orifice())).expect("basis"))
                .collect();
            let weights: Vec<f64> = nodes.iter().map(|&(w, dw)| spectrum.density_rad(w) * dw).collect();
            let response = sea_state::solve(&bases, &weights, &orifice(), RHO_AIR, AREA, 1e-13, 200).expect("solves");
            let g = response.conductance_m3_s_pa;
            let sigma_q = response.flux_std_m3_s;
            // σ_Q is the flux of the linearized system at G: recompute it independently.
            let recomputed: f64 = bases
                .iter()
                .zip(&weights)
                .map(|(b, w)| w * b.flux_per_amplitude(g).norm_sqr())
                .sum::<f64>()
                .sqrt();
            assert!(relative_difference(sigma_q, recomputed) < 1e-14);
            let fixed_point = GAUSSIAN_CONDUCTANCE_FACTOR / (loss * sigma_q);
            assert!(
                (g / fixed_point - 1.0).abs() < 1e-10,
                "{model:?}: {}",
                g / fixed_point - 1.0
            );
            // E[pQ] = 2√(2/π) K_q σ_Q³, and for the linearized law the same σ_Q²/G_eq.
            let closed = 2.0 * (2.0 / PI).sqrt() * loss * sigma_q.powi(3);
            assert!(relative_difference(response.mean_power_w, closed) < 1e-14);
            assert!(relative_difference(response.mean_power_w, sigma_q * sigma_q / g) < 1e-9);
            assert!(response.iterations < 60, "{}", response.iterations);
        }
    }
}
