//! The previous realization of the state-space memory, kept as the reference the tests and the
//! benchmarks compare [`super::StateSpaceMemory`] with: the states in the order of the continuous
//! realization, and per step the dense products (C P) x_n + (C Q) ξ̇_n for the history force,
//! Q (ξ̇_n + ξ̇_n+1) over all r×n entries for the update and C x for the force, each a serial
//! sum (≈ 3 r n multiply-adds per step where the force is recorded).

use nalgebra::{Matrix4, Vector4};

use super::discrete::Discretization;
use super::{canonical_indices, check_step};
use crate::error::Result;
use crate::radiation::{RadiationModel, RadiationStateSpace};
use crate::time_domain::plant::Memory;

/// The state-space memory with dense r×n products (module docs); the same discrete model as
/// [`super::StateSpaceMemory`].
#[derive(Debug, Clone, PartialEq)]
pub struct DenseStateSpaceMemory {
    /// Canonical index of each model DOF (n ≤ 4).
    dofs: Vec<usize>,
    /// States x (r).
    state: Vec<f64>,
    /// 1×1 blocks of P: (state index, p).
    singles: Vec<(usize, f64)>,
    /// 2×2 blocks of P: (first state index, [p00, p01, p10, p11]).
    pairs: Vec<(usize, [f64; 4])>,
    /// The discrete matrices (Q, C, C P, C Q, D).
    discrete: Discretization,
    /// D_eff = D + C Q on the canonical DOFs.
    instantaneous: Matrix4<f64>,
}

impl DenseStateSpaceMemory {
    /// Discretizes `model.state_space` at Δt = `time_step_s` (s), states at rest; `Err` as
    /// [`super::StateSpaceMemory::new`].
    pub fn new(model: &RadiationModel, time_step_s: f64) -> Result<Self> {
        check_step(time_step_s)?;
        let dofs = canonical_indices(model)?;
        Self::from_realization(&model.state_space, &dofs, time_step_s)
    }

    /// The same from a realization on the DOFs of canonical indices `dofs`; `Err` as
    /// [`super::StateSpaceMemory::from_realization`].
    pub fn from_realization(system: &RadiationStateSpace, dofs: &[usize], time_step_s: f64) -> Result<Self> {
        check_step(time_step_s)?;
        super::state_space::check_dofs(dofs)?;
        let dofs = dofs.to_vec();
        let discrete = Discretization::new(system, dofs.len(), time_step_s)?;
        let mut singles = Vec::new();
        let mut pairs = Vec::new();
        for (&(start, size), &p) in discrete.blocks.iter().zip(&discrete.propagation) {
            if size == 1 {
                singles.push((start, p[0]));
            } else {
                pairs.push((start, p));
            }
        }
        let n = dofs.len();
        let effective = discrete.instantaneous();
        let mut instantaneous = Matrix4::zeros();
        for i in 0..n {
            for j in 0..n {
                instantaneous[(dofs[i], dofs[j])] = effective[i * n + j];
            }
        }
        Ok(DenseStateSpaceMemory {
            dofs,
            state: vec![0.0; discrete.order],
            singles,
            pairs,
            discrete,
            instantaneous,
        })
    }

    /// The states x (r), in the order of the continuous realization.
    pub fn states(&self) -> &[f64] {
        &self.state
    }

    #[inline]
    fn gather(&self, velocity: &Vector4<f64>) -> [f64; 4] {
        let mut v = [0.0; 4];
        for (slot, &dof) in v.iter_mut().zip(&self.dofs) {
            *slot = velocity[dof];
        }
        v
    }

    /// Σ_k rows(matrix)·x + square·v on the model DOFs, scattered to the canonical four.
    #[inline]
    fn read(&self, states_matrix: &[f64], square: &[f64], v: &[f64; 4]) -> Vector4<f64> {
        let (n, r) = (self.dofs.len(), self.state.len());
        let mut out = Vector4::zeros();
        for i in 0..n {
            let row = &states_matrix[i * r..(i + 1) * r];
            let mut sum: f64 = row.iter().zip(&self.state).map(|(c, x)| c * x).sum();
            for j in 0..n {
                sum += square[i * n + j] * v[j];
            }
            out[self.dofs[i]] = sum;
        }
        out
    }
}

impl Memory for DenseStateSpaceMemory {
    const ACTIVE: bool = true;

    fn instantaneous_damping(&self) -> Matrix4<f64> {
        self.instantaneous
    }

    /// μ_known = (C P) x_n + (C Q) ξ̇_n.
    fn history_force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        let v = self.gather(velocity);
        self.read(&self.discrete.output_propagated, &self.discrete.output_input, &v)
    }

    /// x_n+1 = P x_n + Q (ξ̇_n + ξ̇_n+1).
    fn advance(&mut self, velocity: &Vector4<f64>, new_velocity: &Vector4<f64>) {
        let (v0, v1) = (self.gather(velocity), self.gather(new_velocity));
        let n = self.dofs.len();
        let mut sum = [0.0; 4];
        for j in 0..n {
            sum[j] = v0[j] + v1[j];
        }
        for &(k, p) in &self.singles {
            self.state[k] *= p;
        }
        for &(k, p) in &self.pairs {
            let (x0, x1) = (self.state[k], self.state[k + 1]);
            self.state[k] = p[0] * x0 + p[1] * x1;
            self.state[k + 1] = p[2] * x0 + p[3] * x1;
        }
        for (x, row) in self.state.iter_mut().zip(self.discrete.input.chunks_exact(n.max(1))) {
            *x += row.iter().zip(&sum).map(|(q, v)| q * v).sum::<f64>();
        }
    }

    /// μ = C x + D ξ̇.
    fn force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        let v = self.gather(velocity);
        self.read(&self.discrete.output, &self.discrete.feedthrough, &v)
    }
}
