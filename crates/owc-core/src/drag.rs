//! Quadratic drag losses (docs/TIME_DOMAIN.md, "Quadratic drag in every domain"): the water
//! column relative to the hull and the hull's surge, heave and pitch, exactly in the time domain
//! and by an equivalent linear damping in the frequency domain (the describing function of a
//! harmonic) and in the spectral solve (the Gaussian linearization).
//!
//! Each drag is a *channel*: a coefficient c and a direction d on the model's DOFs, the force
//! being −c |u| u d on the velocity u = d·ξ̇ of the channel. The water column's direction is
//! d = −f_p / S_w, so that u is the stroke (the column relative to the hull, as the time domain
//! defines it, `time_domain::plant::WaterColumnDrag`); a hull channel's is the unit vector of its
//! DOF. The equivalent linear damping of a channel is b d dᵀ, with
//! - harmonic u = Re(û e^{iωt}): b = (8/(3π)) c |û| (the fundamental of c|u|u, exactly);
//! - Gaussian u of standard deviation σ_u: b = √(8/π) c σ_u (the least-squares linear fit,
//!   which gives E[u · c|u|u] = E[u · b u], the mean dissipation, exactly).
//!
//! Both b depend on the response, so they are a fixed point ([`linearization_fixed_point`]).

use std::f64::consts::PI;

use nalgebra::DMatrix;

use crate::dof::Dof;
use crate::error::{Error, Result};

/// 8/(3π): the describing function of c|u|u for a harmonic u of amplitude |û| is the damping
/// (8/(3π)) c |û|.
pub const HARMONIC_DRAG_FACTOR: f64 = 8.0 / (3.0 * PI);

/// √(8/π): the Gaussian linearization of c|u|u for a zero-mean Gaussian u of standard deviation
/// σ_u is the damping √(8/π) c σ_u.
pub const GAUSSIAN_DRAG_FACTOR: f64 = 1.595_769_121_605_730_7;

/// The quadratic drag coefficients of a device, SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QuadraticDrag {
    /// c_w = ½ ρ C_D S_w of the water column on its stroke u = −f_p·ξ̇ / S_w, kg/m (N·s²/m²).
    pub water_column_kg_m: f64,
    /// c of the hull on surge (½ ρ C_D A, kg/m), heave (½ ρ C_D A, kg/m) and pitch (kg·m²,
    /// N·m·s²/rad²), each on its own velocity.
    pub hull: [f64; 3],
}

impl QuadraticDrag {
    /// Whether any drag is on.
    pub fn is_on(&self) -> bool {
        self.water_column_kg_m != 0.0 || self.hull.iter().any(|&c| c != 0.0)
    }

    /// Whether a hull drag is on (the time domain's step then iterates on the hull velocities).
    pub fn hull_is_on(&self) -> bool {
        self.hull.iter().any(|&c| c != 0.0)
    }

    /// The channels of a model (its DOFs `dofs`, its f_p on them, m², and S_w, m²), always four:
    /// water column, surge, heave, pitch; a hull channel whose DOF the model holds fixed has no
    /// direction (zero) and takes no damping.
    pub fn channels(&self, dofs: &[Dof], pressure_force: &[f64], free_surface_area_m2: f64) -> [DragChannel; 4] {
        let n = dofs.len();
        let column = DragChannel {
            coefficient: self.water_column_kg_m,
            direction: pressure_force.iter().map(|f| -f / free_surface_area_m2).collect(),
        };
        let hull = |dof: Dof| DragChannel {
            coefficient: self.hull[dof.index()],
            direction: (0..n).map(|i| if dofs[i] == dof { 1.0 } else { 0.0 }).collect(),
        };
        [column, hull(Dof::Surge), hull(Dof::Heave), hull(Dof::Pitch)]
    }
}

/// One quadratic drag: force −c |u| u d on u = d·ξ̇.
#[derive(Debug, Clone, PartialEq)]
pub struct DragChannel {
    /// c: kg/m on a translation or the stroke, kg·m² on pitch.
    pub coefficient: f64,
    /// d on the model's DOFs (dimensionless; m/rad-free for a unit DOF vector).
    pub direction: Vec<f64>,
}

impl DragChannel {
    /// Whether this channel acts (a coefficient and a direction).
    pub fn is_on(&self) -> bool {
        self.coefficient != 0.0 && self.direction.iter().any(|&d| d != 0.0)
    }

    /// d·x for a complex amplitude vector x on the model's DOFs.
    pub fn project(&self, x: impl Iterator<Item = num_complex::Complex64>) -> num_complex::Complex64 {
        self.direction.iter().zip(x).map(|(d, x)| x * *d).sum()
    }
}

/// Σ_k b_k d_k d_kᵀ on the model's DOFs: the equivalent linear damping of the channels, SI.
pub fn damping_matrix(channels: &[DragChannel], dampings: &[f64]) -> DMatrix<f64> {
    let n = channels.first().map_or(0, |c| c.direction.len());
    let mut matrix = DMatrix::zeros(n, n);
    for (channel, &b) in channels.iter().zip(dampings) {
        if b == 0.0 {
            continue;
        }
        for i in 0..n {
            for j in 0..n {
                matrix[(i, j)] += b * channel.direction[i] * channel.direction[j];
            }
        }
    }
    matrix
}

/// The equivalent linear dampings found and the work it took.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragLinearization {
    /// b of the water column (on the stroke, N·s/m), surge (N·s/m), heave (N·s/m) and pitch
    /// (N·m·s/rad); 0 for a channel that is off.
    pub dampings: [f64; 4],
    /// Fixed-point iterations (each one solve of the linearized system).
    pub iterations: usize,
}

/// The fixed point b_k = factor · c_k · A_k(b) of the channels, where `amplitude(b)` solves the
/// system linearized with the dampings b and returns each channel's velocity measure A_k (|û_k|
/// for a harmonic, σ_k for a Gaussian; m/s or rad/s). `start` is A(0), the response without
/// drag (or any positive scale).
///
/// The iteration is in ln b, channel by channel: ln b ← ln b + r / (1 − s), r = ln(h/b) the
/// residual, h = factor c A(b), s = d ln h / d ln b estimated by the secant of the last two
/// iterates and clamped to [−1, 0]. For one channel on a passive system |û| = |û₀| / |1 + b y|
/// with Re y ≥ 0 (the mobility d·(iω Z⁻¹)d is positive real), so s ∈ [−1, 0] exactly and the
/// first step (s = −1, the geometric mean of b and h) already contracts by at least ½; the
/// secant makes it superlinear. Converged when every |r| ≤ `tolerance`; otherwise, after
/// `maximum_iterations`, [`Error::DragLinearizationNotConverged`] at `omega_rad_s` (NaN for a
/// sea state).
pub fn linearization_fixed_point(
    channels: &[DragChannel],
    factor: f64,
    start: [f64; 4],
    mut amplitude: impl FnMut(&[f64; 4]) -> Result<[f64; 4]>,
    tolerance: f64,
    maximum_iterations: usize,
    omega_rad_s: f64,
) -> Result<DragLinearization> {
    let on: Vec<bool> = channels.iter().map(DragChannel::is_on).collect();
    let target = |a: &[f64; 4]| -> [f64; 4] {
        std::array::from_fn(|k| {
            if on[k] {
                factor * channels[k].coefficient * a[k]
            } else {
                0.0
            }
        })
    };
    let mut b = target(&start);
    let mut slope = [-1.0f64; 4];
    let mut previous: Option<([f64; 4], [f64; 4])> = None;
    let mut largest = f64::INFINITY;
    for iteration in 1..=maximum_iterations {
        let h = target(&amplitude(&b)?);
        let mut next = b;
        largest = 0.0f64;
        for k in 0..4 {
            if !on[k] || (b[k] == 0.0 && h[k] == 0.0) {
                continue;
            }
            if !(h[k].is_finite() && b[k].is_finite()) {
                largest = f64::INFINITY;
                continue;
            }
            if b[k] == 0.0 || h[k] == 0.0 {
                // A channel at rest (or brought to rest): restart it from its target.
                next[k] = h[k];
                largest = f64::INFINITY;
                continue;
            }
            let residual = (h[k] / b[k]).ln();
            largest = largest.max(residual.abs());
            if let Some((b_old, h_old)) = previous {
                let (db, dh) = ((b[k] / b_old[k]).ln(), (h[k] / h_old[k]).ln());
                if b_old[k] > 0.0 && h_old[k] > 0.0 && db.abs() > 1e-14 {
                    slope[k] = (dh / db).clamp(-1.0, 0.0);
                }
            }
            next[k] = b[k] * (residual / (1.0 - slope[k])).exp();
        }
        if largest <= tolerance {
            return Ok(DragLinearization {
                dampings: b,
                iterations: iteration,
            });
        }
        previous = Some((b, h));
        b = next;
    }
    Err(Error::DragLinearizationNotConverged {
        omega_rad_s,
        iterations: maximum_iterations,
        relative_residual: largest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gaussian_factor_is_the_square_root_of_8_over_pi() {
        assert!((GAUSSIAN_DRAG_FACTOR - (8.0 / PI).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn one_channel_reaches_the_quadratic_fixed_point() {
        // |û| = F / |k + b| (a damper in series with a real impedance k): b = κ F/(k + b),
        // b² + k b − κ F = 0.
        let channels = [
            DragChannel {
                coefficient: 2.0,
                direction: vec![1.0],
            },
            DragChannel {
                coefficient: 0.0,
                direction: vec![0.0],
            },
            DragChannel {
                coefficient: 0.0,
                direction: vec![0.0],
            },
            DragChannel {
                coefficient: 0.0,
                direction: vec![0.0],
            },
        ];
        let (k, force) = (3.0, 50.0);
        let kappa = HARMONIC_DRAG_FACTOR * 2.0;
        let found = linearization_fixed_point(
            &channels,
            HARMONIC_DRAG_FACTOR,
            [force / k, 0.0, 0.0, 0.0],
            |b| Ok([force / (k + b[0]), 0.0, 0.0, 0.0]),
            1e-12,
            100,
            1.0,
        )
        .expect("converges");
        let exact = 0.5 * (-k + (k * k + 4.0 * kappa * force).sqrt());
        assert!((found.dampings[0] / exact - 1.0).abs() < 1e-11, "{found:?} vs {exact}");
        assert!(found.iterations < 15, "{found:?}");
    }
}
