//! The memory force as one MIMO state-space system assembled from per-pair rational fits, and
//! its passivity check and enforcement.
//!
//! The pairs (i, j) share their poles (one MIMO fit): per pole and per input DOF j one block of
//! states driven by ξ̇_j and read into every μ_i with pair (i, j)'s coefficients, so n states
//! per pole and K̃ symmetric. Passivity (no energy created by the memory force): the Hermitian
//! part of K̃(iω) = C (iωI − A)⁻¹ B + D must be positive semi-definite at every ω; it is checked
//! on a dense grid after scaling by S = diag(1/√max B_ii) (DOFs of different units compare), and
//! a violation −λ is removed by the feedthrough D = λ S⁻² (a damping δ·max B_ii on each DOF),
//! which lifts every eigenvalue of S K̃_H S by λ.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::fit::RationalFit;

/// ẋ = A x + B ξ̇, μ = C x + D ξ̇: the memory force μ(t) = ∫₀ᵗ K(t − τ) ξ̇(τ) dτ.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationStateSpace {
    /// A (r×r), 1/s; block diagonal, every eigenvalue with Re < 0.
    pub a: DMatrix<f64>,
    /// B (r×n), maps the DOF velocities to the state derivatives.
    pub b: DMatrix<f64>,
    /// C (n×r), maps the states to the memory forces (unit of the pair's K).
    pub c: DMatrix<f64>,
    /// D (n×n), feedthrough damping added for passivity, unit of B (0 when none was needed).
    pub d: DMatrix<f64>,
}

impl RadiationStateSpace {
    /// Number of states r.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }
}

/// The rational fit of one DOF pair (i ≤ j), indices into the model's DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct PairFit {
    /// Row (force) DOF index.
    pub i: usize,
    /// Column (motion) DOF index.
    pub j: usize,
    /// The fit of K̃_ij, `None` for a pair held at zero (negligible coupling).
    pub fit: Option<RationalFit>,
}

/// K̃_fit(iω) without feedthrough (n×n).
pub fn fitted_response(fits: &[PairFit], n: usize, omega_rad_s: f64) -> DMatrix<Complex64> {
    let s = Complex64::new(0.0, omega_rad_s);
    let mut k = DMatrix::zeros(n, n);
    for pair in fits {
        if let Some(fit) = &pair.fit {
            let value = fit.evaluate(s);
            k[(pair.i, pair.j)] = value;
            k[(pair.j, pair.i)] = value;
        }
    }
    k
}

/// K_fit(t) without feedthrough (n×n).
pub fn fitted_kernel(fits: &[PairFit], n: usize, time_s: f64) -> DMatrix<f64> {
    let mut k = DMatrix::zeros(n, n);
    for pair in fits {
        if let Some(fit) = &pair.fit {
            let value = fit.impulse_response(time_s);
            k[(pair.i, pair.j)] = value;
            k[(pair.j, pair.i)] = value;
        }
    }
    k
}

/// Assembles the MIMO realization (D = 0) of fits that share their poles (a shared-pole fit; fits
/// with different poles form groups of their own). Per pole block (1 or 2 states) and per input
/// DOF j that any fitted pair (·, j) uses, one block of states driven by ξ̇_j alone and read into
/// every μ_i with the coefficients of pair (i, j): n states per pole, A block diagonal, each row of
/// B one velocity, C dense. K̃ stays symmetric: (i, j) and (j, i) read the same fit.
pub fn assemble(fits: &[PairFit], n: usize) -> RadiationStateSpace {
    let fitted: Vec<(usize, usize, &RationalFit)> = fits
        .iter()
        .filter_map(|pair| pair.fit.as_ref().map(|fit| (pair.i, pair.j, fit)))
        .collect();
    let mut groups: Vec<Vec<(usize, usize, &RationalFit)>> = Vec::new();
    for entry in fitted {
        match groups.iter_mut().find(|g| g[0].2.poles == entry.2.poles) {
            Some(group) => group.push(entry),
            None => groups.push(vec![entry]),
        }
    }
    // (group, input DOF) blocks with the outputs they feed: (output i, fit).
    let mut blocks = Vec::new();
    for group in &groups {
        for input in 0..n {
            let outputs: Vec<(usize, &RationalFit)> = group
                .iter()
                .filter_map(|&(i, j, fit)| {
                    if j == input {
                        Some((i, fit))
                    } else if i == input {
                        Some((j, fit))
                    } else {
                        None
                    }
                })
                .collect();
            if !outputs.is_empty() {
                blocks.push((input, outputs));
            }
        }
    }
    let order: usize = blocks.iter().map(|(_, outputs)| outputs[0].1.order()).sum();
    let mut a = DMatrix::zeros(order, order);
    let mut b = DMatrix::zeros(order, n);
    let mut c = DMatrix::zeros(n, order);
    let mut offset = 0;
    for (input, outputs) in blocks {
        let (block_a, block_b, _) = outputs[0].1.realization();
        let r = block_a.nrows();
        a.view_mut((offset, offset), (r, r)).copy_from(&block_a);
        for k in 0..r {
            b[(offset + k, input)] = block_b[k];
        }
        for (output, fit) in outputs {
            for k in 0..r {
                c[(output, offset + k)] = fit.coefficients[k];
            }
        }
        offset += r;
    }
    RadiationStateSpace {
        a,
        b,
        c,
        d: DMatrix::zeros(n, n),
    }
}

/// The smallest eigenvalue of the Hermitian matrix S H S, H = (K + Kᴴ)/2.
pub fn smallest_scaled_hermitian_eigenvalue(k: &DMatrix<Complex64>, scale: &[f64]) -> f64 {
    let n = k.nrows();
    // Real embedding [[Re H, −Im H], [Im H, Re H]]: the eigenvalues of H, each twice.
    let mut embedding = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            let h = 0.5 * (k[(i, j)] + k[(j, i)].conj()) * (scale[i] * scale[j]);
            embedding[(i, j)] = h.re;
            embedding[(n + i, n + j)] = h.re;
            embedding[(i, n + j)] = -h.im;
            embedding[(n + i, j)] = h.im;
        }
    }
    embedding
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// The passivity check grid: 0 … 3 ω_max densely (1200 points), then geometrically to
/// 100 max(ω_max, fastest pole), plus every pole's frequency.
pub fn passivity_grid(omega_max_rad_s: f64, fits: &[PairFit]) -> Vec<f64> {
    let poles: Vec<f64> = fits
        .iter()
        .filter_map(|pair| pair.fit.as_ref())
        .flat_map(|fit| fit.complex_poles())
        .map(|p| p.im.abs())
        .collect();
    let fastest = fits
        .iter()
        .filter_map(|pair| pair.fit.as_ref())
        .flat_map(|fit| fit.complex_poles())
        .map(|p| p.norm())
        .fold(omega_max_rad_s, f64::max);
    let dense_top = 3.0 * omega_max_rad_s;
    let mut grid: Vec<f64> = (0..=1200).map(|k| dense_top * k as f64 / 1200.0).collect();
    let far_top = 100.0 * fastest;
    let ratio = (far_top / dense_top).powf(1.0 / 200.0);
    let mut w = dense_top;
    for _ in 0..200 {
        w *= ratio;
        grid.push(w);
    }
    grid.extend(poles);
    grid.sort_by(|a, b| a.total_cmp(b));
    grid
}

/// Result of the passivity check on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Passivity {
    /// Smallest eigenvalue of S K̃_H S over the grid before enforcement (dimensionless, relative
    /// to each DOF's peak damping).
    pub minimum_eigenvalue_before: f64,
    /// ω at which it occurs, rad/s.
    pub worst_omega_rad_s: f64,
    /// δ of the feedthrough D = δ diag(max B_ii) added (0 when already passive).
    pub feedthrough_fraction: f64,
    /// Smallest eigenvalue over the grid after enforcement (≥ 0).
    pub minimum_eigenvalue_after: f64,
    /// Smallest Re K̃_ii(iω) / max B_ii over the grid per DOF, after enforcement.
    pub minimum_diagonal: Vec<f64>,
    /// Grid points checked.
    pub grid_points: usize,
    /// Highest frequency checked, rad/s.
    pub grid_top_rad_s: f64,
}

/// Checks passivity on `grid` and enforces it through D; returns D and the figures.
pub fn enforce_passivity(fits: &[PairFit], peak_damping: &[f64], grid: &[f64]) -> (DMatrix<f64>, Passivity) {
    let n = peak_damping.len();
    let scale: Vec<f64> = peak_damping
        .iter()
        .map(|&b| if b > 0.0 { 1.0 / b.sqrt() } else { 0.0 })
        .collect();
    let mut worst = (f64::INFINITY, 0.0);
    let mut diagonal = vec![f64::INFINITY; n];
    for &w in grid {
        let k = fitted_response(fits, n, w);
        let lambda = smallest_scaled_hermitian_eigenvalue(&k, &scale);
        if lambda < worst.0 {
            worst = (lambda, w);
        }
        for i in 0..n {
            diagonal[i] = diagonal[i].min(k[(i, i)].re * scale[i] * scale[i]);
        }
    }
    // A margin of 1e-9 keeps the lifted minimum at or above zero despite rounding.
    let fraction = if worst.0 < 0.0 {
        -worst.0 * (1.0 + 1e-6) + 1e-12
    } else {
        0.0
    };
    let d = DMatrix::from_fn(n, n, |i, j| {
        if i == j && scale[i] > 0.0 {
            fraction * peak_damping[i]
        } else {
            0.0
        }
    });
    let passivity = Passivity {
        minimum_eigenvalue_before: worst.0,
        worst_omega_rad_s: worst.1,
        feedthrough_fraction: fraction,
        minimum_eigenvalue_after: worst.0 + fraction,
        minimum_diagonal: diagonal.iter().map(|&v| v + fraction).collect(),
        grid_points: grid.len(),
        grid_top_rad_s: grid.last().copied().unwrap_or(0.0),
    };
    (d, passivity)
}

/// K̃(iω) = C (iωI − A)⁻¹ B + D of a realization, by a dense solve (for checks).
pub fn realization_response(system: &RadiationStateSpace, omega_rad_s: f64) -> Option<DMatrix<Complex64>> {
    let r = system.order();
    let shifted =
        DMatrix::<Complex64>::identity(r, r) * Complex64::new(0.0, omega_rad_s) - system.a.map(Complex64::from);
    let x = shifted.lu().solve(&system.b.map(Complex64::from))?;
    Some(system.c.map(Complex64::from) * x + system.d.map(Complex64::from))
}
