//! The state-space memory's step in its fast layout: the discrete model of
//! [`super::discrete::Discretization`] (the same P, Q, C P, C Q and D, so the same states to the
//! last bit as [`super::DenseStateSpaceMemory`]), stored and stepped so that a step costs one
//! pass over the states.
//!
//! **One output product per step.** With s_n = ξ̇_n + ξ̇_n+1 and x_n+1 = P x_n + Q s_n,
//!     μ_known,n+1 = (C P) x_n + (C Q) ξ̇_n          (history force, before ξ̇_n+1 is known),
//!     C x_n+1 = (C P) x_n + (C Q) s_n               (the force at t_n+1, without D ξ̇),
//! so m_n = (C P) x_n, computed once in the pass that makes x_n (the pass that makes x_n+1 from
//! x_n also yields m_n+1), serves both: the history force adds (C Q) ξ̇_n, the force adds
//! (C Q) s_n + D ξ̇ (n² each). The previous realization formed (C P) x, Q s and C x as three r×n
//! products; this forms one.
//!
//! **Each state driven by one DOF.** The shared-pole realization
//! (`radiation::state_space::assemble`) drives every block of A by one velocity ξ̇_j, so its row
//! of Q has one non-zero entry: the update is q_b s_j per state, not an n-long product. A block
//! driven by several DOFs (other realizations) is carried once per DOF, which is exact by
//! linearity (the copies' states sum to the block's).
//!
//! **Layout.** Structure of arrays: per block (a 1×1 block is a 2×2 one with a zero second
//! state) its two states, P's four entries and q's two in flat vectors, the blocks grouped by
//! their input DOF and each group padded with zero blocks to a multiple of four. The update is an
//! element-wise loop per group (its s_j a scalar); the
//! output sums run over chunks of four blocks with four independent partial sums per output (no
//! serial reduction chain; the lanes are added at the end), C P stored per output DOF in chunks
//! of four blocks. Everything is on the canonical four DOFs: gathering the model's DOFs into an
//! array and reading it back as packed vectors stalls store forwarding (18 % of an SDOF run).
//! Slices of known length, so no bounds checks in the loops; nothing allocated per step. The order of the additions differs from the dense products: the forces agree with
//! [`super::DenseStateSpaceMemory`]'s to rounding (tests/time_domain_memory.rs).

use nalgebra::{Matrix4, Vector4};

use super::discrete::Discretization;
use super::{canonical_indices, check_step};
use crate::error::{Error, Result};
use crate::radiation::{RadiationModel, RadiationStateSpace};
use crate::time_domain::plant::Memory;

/// `Err` unless `dofs` are at most four distinct canonical indices.
pub(super) fn check_dofs(dofs: &[usize]) -> Result<()> {
    let distinct = dofs.iter().enumerate().all(|(k, d)| !dofs[..k].contains(d));
    if dofs.len() > 4 || dofs.iter().any(|&d| d >= 4) || !distinct {
        return Err(Error::invalid(
            "<memory>",
            "radiation model DOFs",
            "must be at most four distinct canonical DOFs",
        ));
    }
    Ok(())
}

/// One block as driven by one DOF: (P, q, first state, size 1 or 2).
type BlockCopy = ([f64; 4], [f64; 2], usize, usize);

/// Blocks per chunk of the output sums (independent partial sums per output).
const LANES: usize = 4;

/// The state-space memory discretized by the trapezoidal rule at a fixed Δt (module docs of
/// [`super`] for the scheme, of this file for the layout).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceMemory {
    /// Number of states r of the continuous realization.
    order: usize,
    /// Per input DOF that drives any block: (its canonical index, first block, end block); each
    /// range a whole number of chunks of [`LANES`] blocks.
    groups: Vec<(usize, usize, usize)>,
    /// First state of each block (padding blocks stay 0).
    first: Vec<f64>,
    /// Second state of each block (0 for a real pole's and padding blocks).
    second: Vec<f64>,
    /// P per block, entry (0, 0).
    p00: Vec<f64>,
    /// P per block, entry (0, 1).
    p01: Vec<f64>,
    /// P per block, entry (1, 0).
    p10: Vec<f64>,
    /// P per block, entry (1, 1).
    p11: Vec<f64>,
    /// q per block (the non-zero column of Q), first state.
    q0: Vec<f64>,
    /// q per block, second state.
    q1: Vec<f64>,
    /// C P per canonical output DOF i (zero for a DOF the model does not hold) and chunk of
    /// [`LANES`] blocks: the chunk's first states' coefficients, then its second states';
    /// `[4][chunk][2 × LANES]`, flat (filled chunk-major, then transposed).
    output_rows: Vec<f64>,
    /// Per block, the states of the continuous realization its two states are copies of
    /// (`usize::MAX`: none).
    origin: Vec<[usize; 2]>,
    /// C Q on the canonical DOFs (zero for a DOF the model does not hold).
    output_input: Matrix4<f64>,
    /// D on the canonical DOFs.
    feedthrough: Matrix4<f64>,
    /// D_eff = D + C Q on the canonical DOFs.
    instantaneous: Matrix4<f64>,
    /// m_n = (C P) x_n on the canonical DOFs.
    propagated: Vector4<f64>,
    /// C x_n on the canonical DOFs.
    current: Vector4<f64>,
}

impl StateSpaceMemory {
    /// Discretizes `model.state_space` at Δt = `time_step_s` (s), states at rest. `Err` when Δt is
    /// not positive, or A is not block diagonal with 1×1 and 2×2 blocks, or a block of I − ½ΔtA is
    /// singular (never for stable poles).
    pub fn new(model: &RadiationModel, time_step_s: f64) -> Result<Self> {
        check_step(time_step_s)?;
        let dofs = canonical_indices(model)?;
        Self::from_realization(&model.state_space, &dofs, time_step_s)
    }

    /// The same from a realization on the DOFs of canonical indices `dofs` (distinct, < 4, the
    /// realization's n = `dofs.len()` inputs and outputs in that order).
    pub fn from_realization(system: &RadiationStateSpace, dofs: &[usize], time_step_s: f64) -> Result<Self> {
        check_step(time_step_s)?;
        check_dofs(dofs)?;
        let discrete = Discretization::new(system, dofs.len(), time_step_s)?;
        let n = discrete.dofs;
        let r = discrete.order;
        // Per input DOF, the blocks it drives.
        let mut copies: Vec<Vec<BlockCopy>> = vec![Vec::new(); n];
        for (&(start, size), &p) in discrete.blocks.iter().zip(&discrete.propagation) {
            for (j, group) in copies.iter_mut().enumerate() {
                let q0 = discrete.input[start * n + j];
                let q1 = if size == 2 {
                    discrete.input[(start + 1) * n + j]
                } else {
                    0.0
                };
                if q0 != 0.0 || q1 != 0.0 {
                    group.push((p, [q0, q1], start, size));
                }
            }
        }
        let mut memory = StateSpaceMemory {
            order: r,
            groups: Vec::new(),
            first: Vec::new(),
            second: Vec::new(),
            p00: Vec::new(),
            p01: Vec::new(),
            p10: Vec::new(),
            p11: Vec::new(),
            q0: Vec::new(),
            q1: Vec::new(),
            output_rows: Vec::new(),
            origin: Vec::new(),
            output_input: canonical(&discrete.output_input, dofs),
            feedthrough: canonical(&discrete.feedthrough, dofs),
            instantaneous: canonical(&discrete.instantaneous(), dofs),
            propagated: Vector4::zeros(),
            current: Vector4::zeros(),
        };
        for (input, group) in copies.iter().enumerate() {
            if group.is_empty() {
                continue;
            }
            let begin = memory.p00.len();
            let padded = group.len().div_ceil(LANES) * LANES;
            for k in 0..padded {
                // A padding block: P = 0, q = 0, C P = 0; its states stay 0.
                let (p, q, start, size) = group.get(k).copied().unwrap_or(([0.0; 4], [0.0; 2], usize::MAX, 0));
                let second = size == 2;
                memory.p00.push(p[0]);
                memory.p01.push(if second { p[1] } else { 0.0 });
                memory.p10.push(if second { p[2] } else { 0.0 });
                memory.p11.push(if second { p[3] } else { 0.0 });
                memory.q0.push(q[0]);
                memory.q1.push(if second { q[1] } else { 0.0 });
                memory.origin.push([start, if second { start + 1 } else { usize::MAX }]);
            }
            for chunk in 0..padded / LANES {
                for dof in 0..4 {
                    let row = dofs.iter().position(|&d| d == dof);
                    for state in 0..2 {
                        for l in 0..LANES {
                            let value = match (row, group.get(chunk * LANES + l)) {
                                (Some(i), Some(&(_, _, start, size))) if state < size => {
                                    discrete.output_propagated[i * r + start + state]
                                }
                                _ => 0.0,
                            };
                            memory.output_rows.push(value);
                        }
                    }
                }
            }
            memory.groups.push((dofs[input], begin, begin + padded));
        }
        let blocks = memory.p00.len();
        let per_output = 2 * blocks;
        let chunk_major = std::mem::take(&mut memory.output_rows);
        memory.output_rows = (0..4)
            .flat_map(|dof| {
                let chunk_major = &chunk_major;
                (0..blocks / LANES).flat_map(move |chunk| {
                    let at = (chunk * 4 + dof) * 2 * LANES;
                    chunk_major[at..at + 2 * LANES].iter().copied()
                })
            })
            .collect();
        debug_assert_eq!(memory.output_rows.len(), 4 * per_output);
        memory.first = vec![0.0; blocks];
        memory.second = vec![0.0; blocks];
        Ok(memory)
    }

    /// Number of states r of the continuous realization.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of states stepped: two per block copy, padding included (≥ r).
    pub fn stepped_states(&self) -> usize {
        2 * self.p00.len()
    }

    /// The states x (r) of the continuous realization, unit of the pair's K times m (or rad):
    /// the copies of a block driven by several DOFs summed.
    pub fn states(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.order];
        for ((from, a), b) in self.origin.iter().zip(&self.first).zip(&self.second) {
            for (&index, &value) in from.iter().zip([a, b]) {
                if index != usize::MAX {
                    x[index] += value;
                }
            }
        }
        x
    }

    /// x ← P x + q s_input, block by block: an element-wise loop over each input's blocks.
    #[inline]
    fn update(&mut self, s: &Vector4<f64>) {
        for &(input, begin, end) in &self.groups {
            let drive = s[input];
            let first = &mut self.first[begin..end];
            let len = first.len();
            let second = &mut self.second[begin..begin + len];
            let (p00, p01) = (&self.p00[begin..begin + len], &self.p01[begin..begin + len]);
            let (p10, p11) = (&self.p10[begin..begin + len], &self.p11[begin..begin + len]);
            let (q0, q1) = (&self.q0[begin..begin + len], &self.q1[begin..begin + len]);
            for k in 0..len {
                let (a, b) = (first[k], second[k]);
                first[k] = p00[k] * a + p01[k] * b + q0[k] * drive;
                second[k] = p10[k] * a + p11[k] * b + q1[k] * drive;
            }
        }
    }

    /// (C P) x on the canonical DOFs: per output one pass over the states with [`LANES`]
    /// independent partial sums.
    #[inline]
    fn propagated_output(&self) -> Vector4<f64> {
        let per_output = 2 * self.first.len();
        let mut out = [0.0; 4];
        for (value, rows) in out.iter_mut().zip(self.output_rows.chunks_exact(per_output.max(1))) {
            let mut sum = [0.0; LANES];
            let chunks = self
                .first
                .chunks_exact(LANES)
                .zip(self.second.chunks_exact(LANES))
                .zip(rows.chunks_exact(2 * LANES));
            for ((a, b), row) in chunks {
                for l in 0..LANES {
                    sum[l] += row[l] * a[l] + row[LANES + l] * b[l];
                }
            }
            *value = (sum[0] + sum[1]) + (sum[2] + sum[3]);
        }
        Vector4::from(out)
    }
}

/// The n×n row-major `m` on the model DOFs of canonical indices `dofs`, placed in a 4×4.
fn canonical(m: &[f64], dofs: &[usize]) -> Matrix4<f64> {
    let n = dofs.len();
    let mut out = Matrix4::zeros();
    for (i, &di) in dofs.iter().enumerate() {
        for (j, &dj) in dofs.iter().enumerate() {
            out[(di, dj)] = m[i * n + j];
        }
    }
    out
}

impl Memory for StateSpaceMemory {
    const ACTIVE: bool = true;

    fn instantaneous_damping(&self) -> Matrix4<f64> {
        self.instantaneous
    }

    /// μ_known = m_n + (C Q) ξ̇_n, m_n = (C P) x_n kept from the last pass.
    #[inline]
    fn history_force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        self.propagated + self.output_input * velocity
    }

    /// x_n+1 = P x_n + Q (ξ̇_n + ξ̇_n+1), with C x_n+1 = m_n + (C Q)(ξ̇_n + ξ̇_n+1) and
    /// m_n+1 = (C P) x_n+1 from the states just made.
    #[inline]
    fn advance(&mut self, velocity: &Vector4<f64>, new_velocity: &Vector4<f64>) {
        let s = velocity + new_velocity;
        self.current = self.propagated + self.output_input * s;
        self.update(&s);
        self.propagated = self.propagated_output();
    }

    /// μ = C x + D ξ̇.
    #[inline]
    fn force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        self.current + self.feedthrough * velocity
    }
}

#[cfg(test)]
mod tests {
    use super::super::DenseStateSpaceMemory;
    use super::*;
    use nalgebra::DMatrix;

    /// A realization no fit produces: a real pole and two complex pairs, every block driven by
    /// all three DOFs (B dense), C dense, a feedthrough; on the canonical DOFs surge, pitch and
    /// piston.
    fn dense_realization() -> RadiationStateSpace {
        let mut a = DMatrix::zeros(5, 5);
        a[(0, 0)] = -0.7;
        for (k, re, im) in [(1, -0.2, 1.3), (3, -0.05, 2.9)] {
            a[(k, k)] = re;
            a[(k, k + 1)] = im;
            a[(k + 1, k)] = -im;
            a[(k + 1, k + 1)] = re;
        }
        let entry = |i: usize, j: usize, salt: f64| ((i * 7 + j * 3) as f64 * 0.37 + salt).sin();
        RadiationStateSpace {
            a,
            b: DMatrix::from_fn(5, 3, |i, j| entry(i, j, 0.1)),
            c: DMatrix::from_fn(3, 5, |i, j| 10.0 * entry(i, j, 0.9)),
            d: DMatrix::from_fn(3, 3, |i, j| if i == j { 0.3 } else { 0.0 }),
        }
    }

    #[test]
    fn a_block_driven_by_several_dofs_is_carried_once_per_dof_with_the_same_forces() {
        // By linearity the copies of a block, each driven by one velocity, sum to the block's
        // states; the forces and states must match the dense realization to rounding.
        let system = dense_realization();
        let dofs = [0, 2, 3];
        let dt = 0.05;
        let mut fast = StateSpaceMemory::from_realization(&system, &dofs, dt).expect("discretizes");
        let mut dense = DenseStateSpaceMemory::from_realization(&system, &dofs, dt).expect("discretizes");
        assert_eq!(fast.order(), 5);
        // Each block copied for each of the 3 DOFs, one chunk per DOF (three blocks, padded).
        assert_eq!(fast.stepped_states(), 3 * 2 * LANES);
        assert_eq!(fast.states(), vec![0.0; 5]);
        assert_eq!(fast.instantaneous_damping(), dense.instantaneous_damping());
        let velocity = |t: f64| Vector4::new((0.9 * t).sin(), 7.0, 0.3 * (2.1 * t).cos(), (0.4 * t).sin() - 0.2);
        let mut v = velocity(0.0);
        let (mut worst_force, mut worst_state) = (0.0f64, 0.0f64);
        for n in 1..=2000 {
            let next = velocity(n as f64 * dt);
            let scale = |f: &Vector4<f64>| f.amax().max(1e-300);
            let (h_fast, h_dense) = (fast.history_force(&v), dense.history_force(&v));
            worst_force = worst_force.max((h_fast - h_dense).amax() / scale(&h_dense));
            fast.advance(&v, &next);
            dense.advance(&v, &next);
            let (f_fast, f_dense) = (fast.force(&next), dense.force(&next));
            worst_force = worst_force.max((f_fast - f_dense).amax() / scale(&f_dense));
            let x = fast.states();
            let x_scale = dense.states().iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (a, b) in x.iter().zip(dense.states()) {
                worst_state = worst_state.max((a - b).abs() / x_scale);
            }
            // The canonical heave (index 1) is no model DOF: no force.
            assert_eq!(f_fast[1], 0.0);
            v = next;
        }
        assert!(worst_force < 1e-13, "force {worst_force:e}");
        assert!(worst_state < 1e-13, "states {worst_state:e}");
    }

    #[test]
    fn model_dofs_must_be_distinct_canonical_indices() {
        let system = dense_realization();
        for dofs in [&[0, 0, 3][..], &[0, 2, 4], &[0, 1]] {
            assert!(
                StateSpaceMemory::from_realization(&system, dofs, 0.1).is_err(),
                "{dofs:?}"
            );
        }
        assert!(StateSpaceMemory::from_realization(&system, &[0, 2, 3], 0.0).is_err());
    }
}
