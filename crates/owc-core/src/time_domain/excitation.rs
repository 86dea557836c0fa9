//! Sources of wave excitation: the force F_exc(t) on the canonical DOFs and the incident
//! elevation η(t) at the reference point. Regular waves here; an irregular sea, a sum of such
//! components (PHYSICS §11), behind the same trait in [`super::irregular`].

use std::f64::consts::PI;

use nalgebra::Vector4;
use num_complex::Complex64;

use crate::assembly::CoupledSystem;

/// A wave excitation as a function of time.
pub trait Excitation {
    /// F_exc(t) on the canonical DOFs (surge, heave, pitch, piston), N or N·m.
    fn force(&self, time_s: f64) -> Vector4<f64>;
    /// Incident wave elevation η(t) at the reference point x = 0, m.
    fn elevation_m(&self, time_s: f64) -> f64;
    /// The scales of the source for the Newton convergence test: a typical frequency (rad/s)
    /// and amplitude (m) — ω and a of a regular wave, the energy-weighted mean frequency and the
    /// significant amplitude Hm0/2 of an irregular sea.
    fn scales(&self) -> ExcitationScales;
    /// The longest record (s) that holds no repeat of the source: 2π/Δω for equally spaced
    /// components (beyond it the components realign), ∞ when no such limit applies.
    fn repeat_period_s(&self) -> f64 {
        f64::INFINITY
    }
    /// (F_exc, η) at t_n = n Δt for n = 1, 2, … on successive calls: what the integrators use (a
    /// source may step its phases instead of evaluating them, see [`PhaseRotor`]).
    fn sampler_with_elevation(&self, dt: f64) -> impl FnMut() -> (Vector4<f64>, f64) + '_ {
        let mut n = 0usize;
        move || {
            n += 1;
            let time_s = n as f64 * dt;
            (self.force(time_s), self.elevation_m(time_s))
        }
    }
    /// F_exc alone at t_n = n Δt for n = 1, 2, … on successive calls.
    fn sampler(&self, dt: f64) -> impl FnMut() -> Vector4<f64> + '_ {
        let mut sampler = self.sampler_with_elevation(dt);
        move || sampler().0
    }
}

/// The scales of an excitation (see [`Excitation::scales`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcitationScales {
    /// A typical frequency, rad/s.
    pub omega_rad_s: f64,
    /// A typical amplitude, m.
    pub amplitude_m: f64,
}

/// Steps evaluated anew every this many steps by [`PhaseRotor`].
const ROTOR_RESYNC_STEPS: usize = 64;

/// e^{iωt_n} at t_n = n Δt, n = 1, 2, …, by rotation: one complex product a step instead of a
/// sine and a cosine, evaluated exactly every 64 steps so that rounding cannot drift (between
/// two evaluations the phase is off by at most 64 products' rounding, ≈ 1e-14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseRotor {
    omega_rad_s: f64,
    dt: f64,
    step: Complex64,
    phase: Complex64,
    n: usize,
}

impl PhaseRotor {
    /// The rotor of frequency ω (rad/s) and step Δt (s), at t_0 = 0.
    pub fn new(omega_rad_s: f64, dt: f64) -> PhaseRotor {
        PhaseRotor {
            omega_rad_s,
            dt,
            step: Complex64::new(0.0, omega_rad_s * dt).exp(),
            phase: Complex64::new(1.0, 0.0),
            n: 0,
        }
    }

    /// Advances to the next step; returns (t_n in s, e^{iωt_n}).
    #[inline]
    pub fn advance(&mut self) -> (f64, Complex64) {
        self.n += 1;
        let time_s = self.n as f64 * self.dt;
        self.phase = if self.n.is_multiple_of(ROTOR_RESYNC_STEPS) {
            Complex64::new(0.0, self.omega_rad_s * time_s).exp()
        } else {
            self.phase * self.step
        };
        (time_s, self.phase)
    }
}

/// The smooth ramp r(t) = ½(1 − cos(πt/T_r)) for t < T_r, then 1 (T_r = `ramp_s`, s; 0: no
/// ramp), dimensionless: zero value and slope at t = 0, unit value and zero slope at T_r.
#[inline]
pub fn ramp(time_s: f64, ramp_s: f64) -> f64 {
    if time_s >= ramp_s || ramp_s <= 0.0 {
        1.0
    } else {
        0.5 * (1.0 - (PI * time_s / ramp_s).cos())
    }
}

/// A regular wave ramped in smoothly (PHYSICS §6):
/// F_exc(t) = r(t) Re{a X e^{iωt}}, η(t) = r(t) a cos ωt, r(t) = ½(1 − cos(πt/T_r)) for t < T_r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularWave {
    /// Exciting force per unit amplitude X(ω) on the canonical DOFs (zero where fixed), N/m.
    pub excitation: Vector4<Complex64>,
    /// Amplitude a = H/2, m.
    pub amplitude_m: f64,
    /// Frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Ramp length T_r, s (0: no ramp).
    pub ramp_s: f64,
}

impl RegularWave {
    /// The regular wave of the system's frequency.
    pub fn new(system: &CoupledSystem, amplitude_m: f64, ramp_s: f64) -> RegularWave {
        let mut excitation = Vector4::zeros();
        for (i, dof) in system.model.dofs().iter().enumerate() {
            excitation[dof.index()] = system.excitation[i];
        }
        RegularWave {
            excitation,
            amplitude_m,
            omega_rad_s: system.omega_rad_s,
            ramp_s,
        }
    }

    /// The ramp r(t), dimensionless.
    pub fn ramp(&self, time_s: f64) -> f64 {
        ramp(time_s, self.ramp_s)
    }
}

impl RegularWave {
    /// r(t) Re{a X e^{iωt}} for a given phase e^{iωt}.
    #[inline]
    fn force_at_phase(&self, time_s: f64, phase: Complex64) -> Vector4<f64> {
        let ramp = self.ramp(time_s);
        self.excitation.map(|x| (x * phase).re * self.amplitude_m * ramp)
    }
}

impl Excitation for RegularWave {
    #[inline]
    fn force(&self, time_s: f64) -> Vector4<f64> {
        self.force_at_phase(time_s, Complex64::new(0.0, self.omega_rad_s * time_s).exp())
    }

    fn scales(&self) -> ExcitationScales {
        ExcitationScales {
            omega_rad_s: self.omega_rad_s,
            amplitude_m: self.amplitude_m,
        }
    }

    fn sampler_with_elevation(&self, dt: f64) -> impl FnMut() -> (Vector4<f64>, f64) + '_ {
        let mut rotor = PhaseRotor::new(self.omega_rad_s, dt);
        move || {
            let (time_s, phase) = rotor.advance();
            (
                self.force_at_phase(time_s, phase),
                self.ramp(time_s) * self.amplitude_m * phase.re,
            )
        }
    }

    fn elevation_m(&self, time_s: f64) -> f64 {
        self.ramp(time_s) * self.amplitude_m * (self.omega_rad_s * time_s).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wave() -> RegularWave {
        RegularWave {
            excitation: Vector4::new(
                Complex64::new(2.0, -1.0),
                Complex64::new(0.0, 3.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(-1.5, 0.5),
            ),
            amplitude_m: 0.05,
            omega_rad_s: 4.0,
            ramp_s: 10.0,
        }
    }

    #[test]
    fn after_the_ramp_the_force_is_the_real_part_of_a_x_e_iwt() {
        let wave = wave();
        for t in [10.0, 12.3, 40.0] {
            let f = wave.force(t);
            for i in 0..4 {
                let x = wave.excitation[i];
                let expected = 0.05 * (x.re * (4.0 * t).cos() - x.im * (4.0 * t).sin());
                assert!((f[i] - expected).abs() < 1e-14, "t = {t}, DOF {i}");
            }
            assert!((wave.elevation_m(t) - 0.05 * (4.0 * t).cos()).abs() < 1e-15);
        }
    }

    #[test]
    fn the_sampler_steps_the_force_of_every_time() {
        // The rotor's phase against e^{iωt} evaluated at every step, over many resyncs. Both
        // carry rounding: the rotor up to 64 complex products (≈ 2ε each) since its last
        // evaluation, the direct value the rounding of its argument ωt (≈ ωt ε, 628 ε here).
        let wave = wave();
        let dt = 2.0 * PI / 4.0 / 200.0;
        let mut sampler = wave.sampler(dt);
        let scale = wave.excitation.iter().map(|x| x.norm()).fold(0.0, f64::max) * wave.amplitude_m;
        let mut with_elevation = wave.sampler_with_elevation(dt);
        let mut worst: f64 = 0.0;
        let mut worst_elevation: f64 = 0.0;
        for n in 1..=20_000 {
            let stepped = sampler();
            let direct = wave.force(n as f64 * dt);
            worst = worst.max((stepped - direct).amax() / scale);
            let (force, elevation) = with_elevation();
            assert_eq!(force, stepped);
            worst_elevation =
                worst_elevation.max((elevation - wave.elevation_m(n as f64 * dt)).abs() / wave.amplitude_m);
        }
        let bound = 2.0 * (2.0 * 64.0 + 4.0 * 20_000.0 * dt) * f64::EPSILON;
        assert!(worst < bound, "{worst:e} (bound {bound:e})");
        assert!(worst_elevation < bound, "η: {worst_elevation:e} (bound {bound:e})");
    }

    #[test]
    fn the_ramp_rises_smoothly_from_zero() {
        let wave = wave();
        assert_eq!(wave.ramp(0.0), 0.0);
        assert!((wave.ramp(5.0) - 0.5).abs() < 1e-15);
        // Zero slope at both ends: r(t) ≈ (πt/2T_r)² near 0.
        let small = wave.ramp(1e-3);
        assert!((small - (PI * 1e-3 / 20.0).powi(2)).abs() < 1e-12);
        assert!(wave.force(0.0).iter().all(|f| *f == 0.0));
        assert_eq!(wave.elevation_m(0.0), 0.0);
        let no_ramp = RegularWave { ramp_s: 0.0, ..wave };
        assert_eq!(no_ramp.ramp(0.0), 1.0);
    }
}
