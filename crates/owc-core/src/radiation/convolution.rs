//! The memory force by direct convolution of the velocity history with kernel samples at the
//! run's time step (the trapezoidal rule):
//!
//! μ_n = Δt [½ K₀ ξ̇_n + Σ_{k=1}^{m−1} K_k ξ̇_{n−k} + ½ K_m ξ̇_{n−m}],  m = min(n, L − 1),
//!
//! with K_k = K(kΔt), k < L (K is zero beyond the kernel's truncation), and μ₀ = 0. The first
//! term is implicit in ξ̇_n: a step adds ½ Δt K₀ to its damping matrix and the rest,
//! [`ConvolutionMemory::history_force`], is known from earlier steps. Error O(Δt²), leading term
//! (Δt²/12) K(0) ξ̈_n (Euler–Maclaurin; the kernel's slope at t = 0 is zero).
//! Allocation-free per step: the history is a ring buffer of L − 1 velocities.

use nalgebra::{DMatrix, DVector};

use super::kernel::KernelSamples;

/// Velocity history and kernel samples of a convolution run.
#[derive(Debug, Clone)]
pub struct ConvolutionMemory {
    n: usize,
    time_step_s: f64,
    /// Number of kernel samples L.
    lags: usize,
    /// K_k, k = 0 … L − 1, flat: entry (i, j) of lag k at (k n + i) n + j.
    kernel: Vec<f64>,
    /// The last L − 1 velocities in a ring of `capacity` slots of n values, written twice (slot s
    /// and s + capacity) so that any `capacity` consecutive slots are contiguous: ξ̇ stored b
    /// steps before the newest sits in slot newest + capacity − b.
    history: Vec<f64>,
    /// Slots of the ring (L − 1, at least 1).
    capacity: usize,
    /// Slot of the newest stored velocity.
    newest: usize,
    /// Velocities stored so far (n at step n).
    steps: usize,
    instantaneous: DMatrix<f64>,
}

impl ConvolutionMemory {
    /// Memory for kernel samples spaced by the run's time step (see
    /// [`super::RadiationModel::kernel_at_time_step`]).
    pub fn new(kernel: &KernelSamples) -> Self {
        let n = kernel.values.first().map_or(0, |k| k.nrows());
        let time_step_s = kernel.time_step_s();
        let capacity = kernel.values.len().saturating_sub(1).max(1);
        ConvolutionMemory {
            n,
            time_step_s,
            lags: kernel.values.len(),
            kernel: kernel
                .values
                .iter()
                .flat_map(|k| (0..n).flat_map(move |i| (0..n).map(move |j| k[(i, j)])))
                .collect(),
            history: vec![0.0; 2 * capacity * n],
            capacity,
            newest: capacity - 1,
            steps: 0,
            instantaneous: kernel
                .values
                .first()
                .map(|k| k * (0.5 * time_step_s))
                .unwrap_or_else(|| DMatrix::zeros(n, n)),
        }
    }

    /// ½ Δt K(0) (n×n): the part of μ_n proportional to the current velocity ξ̇_n, unit of B
    /// (N·s/m …). It applies from the second step on (μ₀ = 0), see
    /// [`ConvolutionMemory::instantaneous_applies`].
    pub fn instantaneous_matrix(&self) -> &DMatrix<f64> {
        &self.instantaneous
    }

    /// Whether the current step has the instantaneous part (false at t = 0, where μ₀ = 0).
    pub fn instantaneous_applies(&self) -> bool {
        self.steps > 0
    }

    /// The part of μ_n from stored velocities ξ̇_0 … ξ̇_{n−1}, written into `out` (n).
    pub fn history_force(&self, out: &mut DVector<f64>) {
        self.lagged_sum(None, out.as_mut_slice());
    }

    /// As [`ConvolutionMemory::history_force`], into a slice of n values; allocation-free.
    pub fn history_force_into(&self, out: &mut [f64]) {
        self.lagged_sum(None, out);
    }

    /// The part of μ_{n+1} known at t_n: the lags k ≥ 1 of the next step, with the current
    /// velocity ξ̇_n (`current`, n values, not yet stored) as lag 1 and the stored ξ̇_{n−1} … as
    /// the older ones; written into `out` (n values). Allocation-free (the time-domain step's
    /// `Memory::history_force`).
    pub fn history_force_ahead(&self, current: &[f64], out: &mut [f64]) {
        self.lagged_sum(Some(current), out);
    }

    /// Σ_{k=1}^{m} w_k K_k ξ̇_{n−k} (trapezoidal weights), with `current` taken as the newest
    /// velocity when given (the sum of the next step), else the stored ones only.
    fn lagged_sum(&self, current: Option<&[f64]>, out: &mut [f64]) {
        out.fill(0.0);
        let (n, lags) = (self.n, self.lags);
        let steps = self.steps + usize::from(current.is_some());
        if steps == 0 || lags < 2 || n == 0 {
            return;
        }
        let m = steps.min(lags - 1);
        // Lag k of the stored history is slot `base − k` of the doubled ring.
        let (first, base) = match current {
            Some(v) => {
                let weight = if m == 1 { 0.5 } else { 1.0 };
                let kernel = &self.kernel[n * n..2 * n * n];
                for (i, row) in kernel.chunks_exact(n).enumerate() {
                    out[i] += weight * row.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
                }
                (2, self.newest + self.capacity + 2)
            }
            None => (1, self.newest + self.capacity + 1),
        };
        match n {
            1 => self.accumulate::<1>(first, m, base, out),
            2 => self.accumulate::<2>(first, m, base, out),
            3 => self.accumulate::<3>(first, m, base, out),
            4 => self.accumulate::<4>(first, m, base, out),
            _ => {
                for k in first..=m {
                    let weight = if k == m { 0.5 } else { 1.0 };
                    let slot = base - k;
                    let velocity = &self.history[slot * n..(slot + 1) * n];
                    let kernel = &self.kernel[k * n * n..(k + 1) * n * n];
                    for (i, row) in kernel.chunks_exact(n).enumerate() {
                        out[i] += weight * row.iter().zip(velocity).map(|(a, v)| a * v).sum::<f64>();
                    }
                }
            }
        }
        for value in out.iter_mut() {
            *value *= self.time_step_s;
        }
    }

    /// The stored lags first ..= m (the last with weight ½) for N DOFs, unrolled.
    #[inline]
    fn accumulate<const N: usize>(&self, first: usize, m: usize, base: usize, out: &mut [f64]) {
        if first > m {
            return;
        }
        let mut sum = [0.0; N];
        let term = |k: usize, sum: &mut [f64; N], weight: f64| {
            let slot = base - k;
            let velocity = &self.history[slot * N..(slot + 1) * N];
            let kernel = &self.kernel[k * N * N..(k + 1) * N * N];
            for i in 0..N {
                let mut row = 0.0;
                for j in 0..N {
                    row += kernel[i * N + j] * velocity[j];
                }
                sum[i] += weight * row;
            }
        };
        for k in first..m {
            term(k, &mut sum, 1.0);
        }
        term(m, &mut sum, 0.5);
        for i in 0..N {
            out[i] += sum[i];
        }
    }

    /// Number of DOFs n.
    pub fn dof_count(&self) -> usize {
        self.n
    }

    /// μ_n for the current velocity ξ̇_n (n), before it is stored.
    pub fn memory_force(&self, velocity: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(self.n);
        self.history_force(&mut out);
        if self.instantaneous_applies() {
            out += &self.instantaneous * velocity;
        }
        out
    }

    /// Stores ξ̇_n at the end of step n.
    pub fn push(&mut self, velocity: &DVector<f64>) {
        self.push_slice(velocity.as_slice());
    }

    /// Stores ξ̇_n (n values) at the end of step n; allocation-free.
    pub fn push_slice(&mut self, velocity: &[f64]) {
        let (n, capacity) = (self.n, self.capacity);
        self.newest = (self.newest + 1) % capacity;
        let twin = self.newest + capacity;
        self.history[self.newest * n..(self.newest + 1) * n].copy_from_slice(velocity);
        self.history[twin * n..(twin + 1) * n].copy_from_slice(velocity);
        self.steps += 1;
    }
}
