//! A one-state radiation memory on the piston (tests of the `Memory` hook in regular and
//! irregular runs).
#![allow(dead_code)]

use num_complex::Complex64;
use owc_core::time_domain::plant::Memory;

/// A one-state radiation memory on the piston, ẋ_r = −λ x_r + b ξ̇w, μ = c x_r + d ξ̇w,
/// discretized as docs/TIME_DOMAIN.md ("Radiation memory: how it plugs in") says: the trapezoidal
/// rule on the state, μ_n+1 = μ_known + D_eff ξ̇_n+1. A test of the `Memory` hook, not a
/// radiation model.
pub struct OneStateMemory {
    /// λ, 1/s.
    pub decay: f64,
    /// b.
    pub input: f64,
    /// c, N·s/m per unit b (c b in N/m).
    pub output: f64,
    /// d, N·s/m.
    pub feedthrough: f64,
    /// Δt of the run, s.
    pub dt: f64,
    /// x_r.
    pub state: f64,
}

impl OneStateMemory {
    /// The piston's canonical index.
    pub const PISTON: usize = 3;

    /// g = 1/(1 + ½Δtλ): the trapezoidal rule's (I − ½Δt A_r)⁻¹.
    fn gain(&self) -> f64 {
        1.0 / (1.0 + 0.5 * self.dt * self.decay)
    }

    /// K(iω) = c b / (iω + λ) + d: μ̂ = K ξ̂̇.
    pub fn kernel(&self, omega: f64) -> Complex64 {
        self.output * self.input / Complex64::new(self.decay, omega) + self.feedthrough
    }
}

impl Memory for OneStateMemory {
    const ACTIVE: bool = true;
    fn instantaneous_damping(&self) -> nalgebra::Matrix4<f64> {
        let mut d = nalgebra::Matrix4::zeros();
        d[(Self::PISTON, Self::PISTON)] = self.feedthrough + self.output * self.gain() * 0.5 * self.dt * self.input;
        d
    }
    fn history_force(&self, velocity: &nalgebra::Vector4<f64>) -> nalgebra::Vector4<f64> {
        let mut f = nalgebra::Vector4::zeros();
        f[Self::PISTON] = self.output
            * self.gain()
            * ((1.0 - 0.5 * self.dt * self.decay) * self.state + 0.5 * self.dt * self.input * velocity[Self::PISTON]);
        f
    }
    fn advance(&mut self, velocity: &nalgebra::Vector4<f64>, new_velocity: &nalgebra::Vector4<f64>) {
        let v = velocity[Self::PISTON] + new_velocity[Self::PISTON];
        self.state = self.gain() * ((1.0 - 0.5 * self.dt * self.decay) * self.state + 0.5 * self.dt * self.input * v);
    }
    fn force(&self, velocity: &nalgebra::Vector4<f64>) -> nalgebra::Vector4<f64> {
        let mut f = nalgebra::Vector4::zeros();
        f[Self::PISTON] = self.output * self.state + self.feedthrough * velocity[Self::PISTON];
        f
    }
}
