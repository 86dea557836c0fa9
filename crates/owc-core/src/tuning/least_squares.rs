//! Bounded nonlinear least squares: a projected Levenberg–Marquardt method on the unit box.
//!
//! The parameters are scaled to u ∈ [0, 1]ᵖ (each free parameter's box). Each iteration builds
//! the forward-difference Jacobian J of the residuals, frees the parameters that are not held at
//! a bound by the gradient g = Jᵀr (one at its lower bound with g > 0, or at its upper bound
//! with g < 0, is held), solves (JᵀJ + λ diag JᵀJ) δ = −g over the free ones and projects
//! u + δ onto the box (Kanzow, Yamashita & Fukushima, J. Comput. Appl. Math. 172 (2004)).
//! A step that does not lower the cost raises λ; one that does lowers it. Projection rather than
//! a transformation (u = sin² θ) keeps the Jacobian at the optimum the problem's own, which the
//! fit's statistics need, and lets a parameter rest exactly on its bound.
//!
//! A residual function returns `None` where the case is refused (a combination outside what a
//! case accepts): the step is rejected as if its cost were infinite.

use nalgebra::{DMatrix, DVector};

use crate::error::Result;

/// A residual function on the unit box: `None` where the point is refused.
pub type Residuals<'a> = dyn FnMut(&[f64]) -> Result<Option<Vec<f64>>> + 'a;

/// Options of [`minimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastSquaresOptions {
    /// Iterations at most (each one Jacobian and one or more trial steps).
    pub maximum_iterations: usize,
    /// Converged when an accepted step lowers the cost by less than this fraction of it.
    pub cost_tolerance: f64,
    /// Converged when the step's largest entry (in the unit box) is below this.
    pub step_tolerance: f64,
    /// Forward-difference step in the unit box.
    pub difference_step: f64,
}

impl Default for LeastSquaresOptions {
    fn default() -> Self {
        LeastSquaresOptions {
            maximum_iterations: 200,
            cost_tolerance: 1e-12,
            step_tolerance: 1e-10,
            difference_step: 1e-6,
        }
    }
}

/// Why [`minimize`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The cost fell by less than `cost_tolerance` of itself.
    CostConverged,
    /// The step fell below `step_tolerance`.
    StepConverged,
    /// The projected gradient vanished (every parameter at a bound it is pushed against, or a
    /// zero residual).
    GradientVanished,
    /// No step lowered the cost, even with the largest damping.
    NoDescent,
    /// `maximum_iterations` was reached.
    MaximumIterations,
}

impl Termination {
    /// How reports name it.
    pub fn describe(self) -> &'static str {
        match self {
            Termination::CostConverged => "converged (cost change below tolerance)",
            Termination::StepConverged => "converged (step below tolerance)",
            Termination::GradientVanished => "converged (projected gradient zero)",
            Termination::NoDescent => "stopped: no step lowers the cost (a local minimum to the differences' accuracy)",
            Termination::MaximumIterations => "stopped: maximum iterations reached",
        }
    }
}

/// Where [`minimize`] ended.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquaresSolution {
    /// The parameters in the unit box.
    pub u: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// The cost ½ Σ r².
    pub cost: f64,
    /// Iterations made.
    pub iterations: usize,
    /// Why it stopped.
    pub termination: Termination,
}

/// ½ Σ r².
pub fn cost(residuals: &[f64]) -> f64 {
    0.5 * residuals.iter().map(|r| r * r).sum::<f64>()
}

/// The forward-difference Jacobian ∂r/∂u at `u` (a step into the box at an upper bound);
/// `None` if a neighbour is refused.
pub fn jacobian(residuals: &mut Residuals<'_>, u: &[f64], r: &[f64], step: f64) -> Result<Option<DMatrix<f64>>> {
    let mut jac = DMatrix::zeros(r.len(), u.len());
    for j in 0..u.len() {
        let h = if u[j] + step <= 1.0 { step } else { -step };
        let mut v = u.to_vec();
        v[j] += h;
        let Some(rv) = residuals(&v)? else {
            return Ok(None);
        };
        for i in 0..r.len() {
            jac[(i, j)] = (rv[i] - r[i]) / h;
        }
    }
    Ok(Some(jac))
}

/// The central-difference Jacobian ∂r/∂u (one-sided at a bound): the fit's statistics.
pub fn central_jacobian(
    residuals: &mut Residuals<'_>,
    u: &[f64],
    r: &[f64],
    step: f64,
) -> Result<Option<DMatrix<f64>>> {
    let mut jac = DMatrix::zeros(r.len(), u.len());
    for j in 0..u.len() {
        let up = (u[j] + step).min(1.0);
        let down = (u[j] - step).max(0.0);
        let mut v = u.to_vec();
        v[j] = up;
        let r_up = if up > u[j] { residuals(&v)? } else { Some(r.to_vec()) };
        v[j] = down;
        let r_down = if down < u[j] { residuals(&v)? } else { Some(r.to_vec()) };
        let (Some(r_up), Some(r_down)) = (r_up, r_down) else {
            return Ok(None);
        };
        for i in 0..r.len() {
            jac[(i, j)] = (r_up[i] - r_down[i]) / (up - down);
        }
    }
    Ok(Some(jac))
}

/// Minimizes ½ Σ r(u)² over the unit box from `start` (which must be accepted: `residuals`
/// returns `Some` there; else the result is `None`).
pub fn minimize(
    residuals: &mut Residuals<'_>,
    start: &[f64],
    options: &LeastSquaresOptions,
) -> Result<Option<LeastSquaresSolution>> {
    let mut u: Vec<f64> = start.iter().map(|x| x.clamp(0.0, 1.0)).collect();
    let Some(mut r) = residuals(&u)? else {
        return Ok(None);
    };
    let mut current = cost(&r);
    let mut lambda = 1e-3;
    let p = u.len();
    for iteration in 1..=options.maximum_iterations {
        let Some(jac) = jacobian(residuals, &u, &r, options.difference_step)? else {
            // A neighbour is refused: difference into the box the other way is not worth the
            // complexity; stop here.
            return Ok(Some(solution(u, r, iteration, Termination::NoDescent)));
        };
        let g = jac.transpose() * DVector::from_column_slice(&r);
        let held: Vec<bool> = (0..p)
            .map(|j| (u[j] <= 0.0 && g[j] > 0.0) || (u[j] >= 1.0 && g[j] < 0.0))
            .collect();
        let free: Vec<usize> = (0..p).filter(|&j| !held[j]).collect();
        let gradient_norm = free.iter().map(|&j| g[j].abs()).fold(0.0, f64::max);
        if free.is_empty() || gradient_norm <= 1e-300 || current == 0.0 {
            return Ok(Some(solution(u, r, iteration, Termination::GradientVanished)));
        }
        let jtj = jac.transpose() * &jac;
        let scale = free.iter().map(|&j| jtj[(j, j)]).fold(0.0, f64::max).max(1e-300);
        loop {
            let n = free.len();
            let mut a = DMatrix::zeros(n, n);
            let mut b = DVector::zeros(n);
            for (a_row, &i) in free.iter().enumerate() {
                b[a_row] = -g[i];
                for (a_col, &j) in free.iter().enumerate() {
                    a[(a_row, a_col)] = jtj[(i, j)];
                }
                a[(a_row, a_row)] += lambda * jtj[(i, i)].max(1e-12 * scale);
            }
            let step = a.lu().solve(&b);
            let Some(step) = step else {
                lambda *= 10.0;
                if lambda > 1e16 {
                    return Ok(Some(solution(u, r, iteration, Termination::NoDescent)));
                }
                continue;
            };
            let mut trial = u.clone();
            for (k, &j) in free.iter().enumerate() {
                trial[j] = (u[j] + step[k]).clamp(0.0, 1.0);
            }
            let moved = trial.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            if moved < options.step_tolerance {
                return Ok(Some(solution(u, r, iteration, Termination::StepConverged)));
            }
            let trial_r = residuals(&trial)?;
            let trial_cost = trial_r.as_deref().map_or(f64::INFINITY, cost);
            if trial_cost < current {
                let reduction = (current - trial_cost) / current;
                u = trial;
                r = trial_r.unwrap_or_default();
                current = trial_cost;
                lambda = (lambda / 3.0).max(1e-12);
                if reduction < options.cost_tolerance {
                    return Ok(Some(solution(u, r, iteration, Termination::CostConverged)));
                }
                break;
            }
            lambda *= 4.0;
            if lambda > 1e16 {
                return Ok(Some(solution(u, r, iteration, Termination::NoDescent)));
            }
        }
    }
    Ok(Some(solution(
        u,
        r,
        options.maximum_iterations,
        Termination::MaximumIterations,
    )))
}

fn solution(u: Vec<f64>, residuals: Vec<f64>, iterations: usize, termination: Termination) -> LeastSquaresSolution {
    LeastSquaresSolution {
        cost: cost(&residuals),
        u,
        residuals,
        iterations,
        termination,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley as residuals (10(u1 − u0²), 1 − u0) scaled into the box, and a
    /// problem whose minimum lies outside the box (held at the bound).
    #[test]
    fn finds_the_minimum_inside_and_on_a_bound() {
        let mut rosenbrock = |u: &[f64]| -> Result<Option<Vec<f64>>> {
            let (x, y) = (4.0 * u[0] - 2.0, 4.0 * u[1] - 2.0);
            Ok(Some(vec![10.0 * (y - x * x), 1.0 - x]))
        };
        let s = minimize(&mut rosenbrock, &[0.1, 0.9], &LeastSquaresOptions::default())
            .expect("test")
            .expect("test");
        assert!((s.u[0] - 0.75).abs() < 1e-6 && (s.u[1] - 0.75).abs() < 1e-6, "{s:?}");
        let mut outside = |u: &[f64]| -> Result<Option<Vec<f64>>> { Ok(Some(vec![u[0] - 1.5, u[1] - 0.25])) };
        let s = minimize(&mut outside, &[0.5, 0.5], &LeastSquaresOptions::default())
            .expect("test")
            .expect("test");
        assert_eq!(s.u[0], 1.0);
        assert!((s.u[1] - 0.25).abs() < 1e-9, "{s:?}");
    }
}
