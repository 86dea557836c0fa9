//! The trapezoidal discretization of a block-diagonal radiation state space at a fixed Δt, shared
//! by both realizations of the step ([`super::StateSpaceMemory`], [`super::DenseStateSpaceMemory`]),
//! so that their states are the same numbers.
//!
//! With h = Δt/2: P = (I − hA)⁻¹(I + hA) and (I − hA)⁻¹ per 1×1 or 2×2 block of A,
//! Q = h (I − hA)⁻¹ B (r×n), C P (n×r), C Q and D (n×n).

use nalgebra::Matrix2;

use crate::error::{Error, Result};
use crate::radiation::RadiationStateSpace;

/// The discrete model on the model's n DOFs; matrices row-major.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Discretization {
    /// Number of DOFs n.
    pub dofs: usize,
    /// Number of states r.
    pub order: usize,
    /// The blocks of A: (first state, size 1 or 2).
    pub blocks: Vec<(usize, usize)>,
    /// P per block, [p00, p01, p10, p11] ([p, 0, 0, 0] for a 1×1 block).
    pub propagation: Vec<[f64; 4]>,
    /// Q = h (I − hA)⁻¹ B, r×n.
    pub input: Vec<f64>,
    /// C, n×r.
    pub output: Vec<f64>,
    /// C P, n×r.
    pub output_propagated: Vec<f64>,
    /// C Q, n×n.
    pub output_input: Vec<f64>,
    /// D, n×n.
    pub feedthrough: Vec<f64>,
}

impl Discretization {
    /// Discretizes `system` (n DOFs) at Δt = `time_step_s` (s, > 0, checked by the caller).
    /// `Err` when the shapes are not r×r, r×n, n×r, n×n, A is not block diagonal with 1×1 and
    /// 2×2 blocks, a block of I − hA is singular (never for stable poles), or the result is not
    /// finite.
    pub fn new(system: &RadiationStateSpace, n: usize, time_step_s: f64) -> Result<Self> {
        let r = system.order();
        let h = 0.5 * time_step_s;
        let structure = |rule: &str| Error::invalid("<memory>", "radiation state space A", rule.to_string());
        if system.b.shape() != (r, n) || system.c.shape() != (n, r) || system.d.shape() != (n, n) {
            return Err(structure("B, C, D must be r×n, n×r, n×n"));
        }
        let blocks = blocks_of(system, r)?;
        // P and (I − hA)⁻¹ per block; Q = h (I − hA)⁻¹ B.
        let mut input = vec![0.0; r * n];
        let mut propagation = Vec::with_capacity(blocks.len());
        for &(start, size) in &blocks {
            if size == 1 {
                let a = system.a[(start, start)];
                let denominator = 1.0 - h * a;
                if denominator == 0.0 || !denominator.is_finite() {
                    return Err(structure("I − ½Δt A must be invertible"));
                }
                propagation.push([(1.0 + h * a) / denominator, 0.0, 0.0, 0.0]);
                for j in 0..n {
                    input[start * n + j] = h * system.b[(start, j)] / denominator;
                }
            } else {
                let a = Matrix2::new(
                    system.a[(start, start)],
                    system.a[(start, start + 1)],
                    system.a[(start + 1, start)],
                    system.a[(start + 1, start + 1)],
                );
                let inverse = (Matrix2::identity() - a * h)
                    .try_inverse()
                    .ok_or_else(|| structure("I − ½Δt A must be invertible"))?;
                let p = inverse * (Matrix2::identity() + a * h);
                propagation.push([p[(0, 0)], p[(0, 1)], p[(1, 0)], p[(1, 1)]]);
                for j in 0..n {
                    let (b0, b1) = (system.b[(start, j)], system.b[(start + 1, j)]);
                    input[start * n + j] = h * (inverse[(0, 0)] * b0 + inverse[(0, 1)] * b1);
                    input[(start + 1) * n + j] = h * (inverse[(1, 0)] * b0 + inverse[(1, 1)] * b1);
                }
            }
        }
        // C P: column block by column block.
        let output: Vec<f64> = (0..n).flat_map(|i| (0..r).map(move |k| system.c[(i, k)])).collect();
        let mut output_propagated = vec![0.0; n * r];
        for (&(start, size), p) in blocks.iter().zip(&propagation) {
            for i in 0..n {
                if size == 1 {
                    output_propagated[i * r + start] = output[i * r + start] * p[0];
                } else {
                    let (c0, c1) = (output[i * r + start], output[i * r + start + 1]);
                    output_propagated[i * r + start] = c0 * p[0] + c1 * p[2];
                    output_propagated[i * r + start + 1] = c0 * p[1] + c1 * p[3];
                }
            }
        }
        let mut output_input = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                output_input[i * n + j] = (0..r).map(|k| output[i * r + k] * input[k * n + j]).sum();
            }
        }
        let feedthrough: Vec<f64> = (0..n).flat_map(|i| (0..n).map(move |j| system.d[(i, j)])).collect();
        let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
        if !(finite(&input) && finite(&output_propagated) && finite(&output_input) && finite(&feedthrough)) {
            return Err(structure("gives a non-finite discrete model"));
        }
        Ok(Discretization {
            dofs: n,
            order: r,
            blocks,
            propagation,
            input,
            output,
            output_propagated,
            output_input,
            feedthrough,
        })
    }

    /// D_eff = D + C Q (n×n, row-major).
    pub fn instantaneous(&self) -> Vec<f64> {
        self.feedthrough
            .iter()
            .zip(&self.output_input)
            .map(|(d, cq)| d + cq)
            .collect()
    }
}

/// The 1×1 and 2×2 diagonal blocks of A (first state, size), checked to be all of it.
fn blocks_of(system: &RadiationStateSpace, r: usize) -> Result<Vec<(usize, usize)>> {
    let mut blocks = Vec::new();
    let mut k = 0;
    while k < r {
        let size = if k + 1 < r && (system.a[(k, k + 1)] != 0.0 || system.a[(k + 1, k)] != 0.0) {
            2
        } else {
            1
        };
        blocks.push((k, size));
        k += size;
    }
    let mut block_of = vec![0; r];
    for (b, &(start, size)) in blocks.iter().enumerate() {
        block_of[start..start + size].fill(b);
    }
    for i in 0..r {
        for j in 0..r {
            if block_of[i] != block_of[j] && system.a[(i, j)] != 0.0 {
                return Err(Error::invalid(
                    "<memory>",
                    "radiation state space A",
                    "must be block diagonal with 1×1 and 2×2 blocks",
                ));
            }
        }
    }
    Ok(blocks)
}
