//! Vector fitting (Gustavsen & Semlyen 1999) of one strictly proper rational function
//! f(s) ≈ Σ_j c_j φ_j(s) to complex samples f(iω_k), with real coefficients: per real pole p,
//! φ = 1/(s − p); per complex pair p, p̄, φ₁ = 1/(s − p) + 1/(s − p̄) and
//! φ₂ = i/(s − p) − i/(s − p̄). Poles are relocated by the zeros of the weight
//! σ(s) = 1 + Σ c̃_j φ_j(s), unstable ones flipped to the left half plane (Re p < 0 enforced).
//!
//! Realization (the same basis): a real pole is the 1×1 block [p], b = 1; a pair p = α + iβ is
//! the block [[α, β], [−β, α]], b = (2, 0); c = the coefficients, so c (sI − A)⁻¹ b = Σ c_j φ_j.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A pole of the fit, rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pole {
    /// A real pole p < 0.
    Real(f64),
    /// A complex pair re ± i im, re < 0, im > 0.
    Pair {
        /// Real part, rad/s.
        re: f64,
        /// Imaginary part, rad/s.
        im: f64,
    },
}

/// One sample of the function to fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitPoint {
    /// ω, rad/s.
    pub omega_rad_s: f64,
    /// f(iω).
    pub value: Complex64,
    /// Weight of this sample's equations (1/scale of the data).
    pub weight: f64,
}

/// A strictly proper rational function in pole–residue form with real coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalFit {
    /// Poles (real, or complex pairs stored once).
    pub poles: Vec<Pole>,
    /// One real coefficient per basis function (one per real pole, two per pair).
    pub coefficients: Vec<f64>,
}

/// Basis values φ_j(s), one per real unknown.
fn basis(poles: &[Pole], s: Complex64, out: &mut Vec<Complex64>) {
    out.clear();
    for pole in poles {
        match *pole {
            Pole::Real(p) => out.push(1.0 / (s - p)),
            Pole::Pair { re, im } => {
                let a = 1.0 / (s - Complex64::new(re, im));
                let b = 1.0 / (s - Complex64::new(re, -im));
                out.push(a + b);
                out.push(Complex64::i() * (a - b));
            }
        }
    }
}

fn order_of(poles: &[Pole]) -> usize {
    poles
        .iter()
        .map(|p| match p {
            Pole::Real(_) => 1,
            Pole::Pair { .. } => 2,
        })
        .sum()
}

/// Least squares with columns scaled to unit norm; `None` if the solve fails.
fn least_squares(matrix: DMatrix<f64>, rhs: DVector<f64>) -> Option<DVector<f64>> {
    let mut matrix = matrix;
    let scales: Vec<f64> = (0..matrix.ncols())
        .map(|j| {
            let norm = matrix.column(j).norm();
            if norm > 0.0 {
                1.0 / norm
            } else {
                1.0
            }
        })
        .collect();
    for (j, &scale) in scales.iter().enumerate() {
        matrix.column_mut(j).scale_mut(scale);
    }
    let solution = matrix.svd(true, true).solve(&rhs, 1e-13).ok()?;
    Some(DVector::from_fn(solution.len(), |j, _| solution[j] * scales[j]))
}

impl RationalFit {
    /// Number of states (poles counted with multiplicity of the pair).
    pub fn order(&self) -> usize {
        order_of(&self.poles)
    }

    /// f(s).
    pub fn evaluate(&self, s: Complex64) -> Complex64 {
        let mut phi = Vec::with_capacity(self.coefficients.len());
        basis(&self.poles, s, &mut phi);
        phi.iter().zip(&self.coefficients).map(|(p, c)| p * c).sum()
    }

    /// The impulse response f(t) = Σ residues e^{pt}: a real pole r e^{pt}; a pair
    /// 2 e^{αt} (c₁ cos βt − c₂ sin βt).
    pub fn impulse_response(&self, time_s: f64) -> f64 {
        let mut sum = 0.0;
        let mut k = 0;
        for pole in &self.poles {
            match *pole {
                Pole::Real(p) => {
                    sum += self.coefficients[k] * (p * time_s).exp();
                    k += 1;
                }
                Pole::Pair { re, im } => {
                    let (sin, cos) = (im * time_s).sin_cos();
                    sum += 2.0 * (re * time_s).exp() * (self.coefficients[k] * cos - self.coefficients[k + 1] * sin);
                    k += 2;
                }
            }
        }
        sum
    }

    /// The poles as complex numbers (both members of a pair).
    pub fn complex_poles(&self) -> Vec<Complex64> {
        self.poles
            .iter()
            .flat_map(|pole| match *pole {
                Pole::Real(p) => vec![Complex64::new(p, 0.0)],
                Pole::Pair { re, im } => vec![Complex64::new(re, im), Complex64::new(re, -im)],
            })
            .collect()
    }

    /// (A, b, c): ẋ = A x + b u, y = c·x, block diagonal A.
    pub fn realization(&self) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
        let (a, b) = block_diagonal(&self.poles);
        (a, b, DVector::from_column_slice(&self.coefficients))
    }
}

/// The real block-diagonal A and input vector b of a pole set.
fn block_diagonal(poles: &[Pole]) -> (DMatrix<f64>, DVector<f64>) {
    let order = order_of(poles);
    let mut a = DMatrix::zeros(order, order);
    let mut b = DVector::zeros(order);
    let mut k = 0;
    for pole in poles {
        match *pole {
            Pole::Real(p) => {
                a[(k, k)] = p;
                b[k] = 1.0;
                k += 1;
            }
            Pole::Pair { re, im } => {
                a[(k, k)] = re;
                a[(k, k + 1)] = im;
                a[(k + 1, k)] = -im;
                a[(k + 1, k + 1)] = re;
                b[k] = 2.0;
                k += 2;
            }
        }
    }
    (a, b)
}

/// Poles from eigenvalues, unstable ones flipped; `None` if any is not finite.
fn poles_from_eigenvalues(eigenvalues: &[Complex64], floor_rad_s: f64) -> Option<Vec<Pole>> {
    let mut poles = Vec::new();
    for &lambda in eigenvalues {
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return None;
        }
        // Stability: flip into the left half plane, and keep a margin from the axis.
        let re = -lambda.re.abs().max(floor_rad_s);
        if lambda.im.abs() <= 1e-9 * lambda.norm().max(floor_rad_s) {
            poles.push(Pole::Real(re));
        } else if lambda.im > 0.0 {
            poles.push(Pole::Pair { re, im: lambda.im });
        }
    }
    Some(poles)
}

/// Equations of one sample, real and imaginary parts, into rows `row`, `row + 1`.
fn fill_rows(
    matrix: &mut DMatrix<f64>,
    rhs: &mut DVector<f64>,
    row: usize,
    phi: &[Complex64],
    point: &FitPoint,
    with_weight_function: bool,
) {
    let w = point.weight;
    let order = phi.len();
    for (j, p) in phi.iter().enumerate() {
        matrix[(row, j)] = w * p.re;
        matrix[(row + 1, j)] = w * p.im;
        if with_weight_function {
            let q = -point.value * p;
            matrix[(row, order + j)] = w * q.re;
            matrix[(row + 1, order + j)] = w * q.im;
        }
    }
    rhs[row] = w * point.value.re;
    rhs[row + 1] = w * point.value.im;
}

/// The starting poles of a fit of `order` to `data`: `order / 2` lightly damped pairs spread
/// evenly over the data's band (its bottom held at 1e-3 of its top), and the floor (1/s) below
/// which a pole's real part is held off the imaginary axis (a stability margin).
fn starting_poles(data: &[FitPoint], order: usize) -> (Vec<Pole>, f64) {
    let (lo, hi) = data.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
        (lo.min(p.omega_rad_s), hi.max(p.omega_rad_s))
    });
    let lo = lo.max(1e-3 * hi);
    let pairs = (order / 2).max(1);
    let poles = (0..pairs)
        .map(|k| {
            let im = if pairs == 1 {
                (lo * hi).sqrt()
            } else {
                lo + (hi - lo) * k as f64 / (pairs - 1) as f64
            };
            Pole::Pair { re: -0.01 * im, im }
        })
        .collect();
    (poles, 1e-6 * hi)
}

/// Fits `order` poles (an even number: `order / 2` starting pairs) to `data` with `iterations`
/// pole relocations. `None` if a least-squares solve or an eigenvalue problem fails.
pub fn vector_fit(data: &[FitPoint], order: usize, iterations: usize) -> Option<RationalFit> {
    let (mut poles, floor) = starting_poles(data, order);
    let rows = 2 * data.len();
    let mut phi = Vec::new();
    for _ in 0..iterations {
        let n = order_of(&poles);
        let mut matrix = DMatrix::zeros(rows, 2 * n);
        let mut rhs = DVector::zeros(rows);
        for (k, point) in data.iter().enumerate() {
            basis(&poles, Complex64::new(0.0, point.omega_rad_s), &mut phi);
            fill_rows(&mut matrix, &mut rhs, 2 * k, &phi, point, true);
        }
        let solution = least_squares(matrix, rhs)?;
        let c_tilde = solution.rows(n, n);
        let (a, b) = block_diagonal(&poles);
        let h = a - &b * c_tilde.transpose();
        let eigenvalues: Vec<Complex64> = h.complex_eigenvalues().iter().copied().collect();
        let relocated = poles_from_eigenvalues(&eigenvalues, floor)?;
        let change = pole_change(&poles, &relocated);
        poles = relocated;
        if change < 1e-10 {
            break;
        }
    }
    residues(data, &poles)
}

/// Fits several responses sampled at the same frequencies with one pole set (`order` poles, an
/// even number) and their own coefficients: vector fitting with the weight σ shared (Gustavsen &
/// Semlyen 1999), its unknowns solved as in fast vector fitting (Deschrijver et al. 2008): per
/// response the QR factor of [Φ | −fΦ | f], whose rows for the weight's unknowns no longer
/// involve the response's own coefficients, stacked over the responses. One fit per response,
/// all with the same poles; `None` if a solve or an eigenvalue problem fails.
pub fn vector_fit_shared(responses: &[Vec<FitPoint>], order: usize, iterations: usize) -> Option<Vec<RationalFit>> {
    let (mut poles, floor) = starting_poles(responses.first()?, order);
    let mut phi = Vec::new();
    for _ in 0..iterations {
        let n = order_of(&poles);
        let mut stacked = DMatrix::zeros(n * responses.len(), n);
        let mut stacked_rhs = DVector::zeros(n * responses.len());
        for (e, data) in responses.iter().enumerate() {
            let rows = 2 * data.len();
            let mut matrix = DMatrix::zeros(rows, 2 * n + 1);
            let mut rhs = DVector::zeros(rows);
            for (k, point) in data.iter().enumerate() {
                basis(&poles, Complex64::new(0.0, point.omega_rad_s), &mut phi);
                fill_rows(&mut matrix, &mut rhs, 2 * k, &phi, point, true);
            }
            matrix.set_column(2 * n, &rhs);
            let r = matrix.qr().r();
            if r.nrows() < 2 * n + 1 {
                return None;
            }
            stacked.view_mut((e * n, 0), (n, n)).copy_from(&r.view((n, n), (n, n)));
            stacked_rhs
                .rows_mut(e * n, n)
                .copy_from(&r.view((n, 2 * n), (n, 1)).column(0));
        }
        let c_tilde = least_squares(stacked, stacked_rhs)?;
        let (a, b) = block_diagonal(&poles);
        let h = a - &b * c_tilde.transpose();
        let eigenvalues: Vec<Complex64> = h.complex_eigenvalues().iter().copied().collect();
        let relocated = poles_from_eigenvalues(&eigenvalues, floor)?;
        let change = pole_change(&poles, &relocated);
        poles = relocated;
        if change < 1e-10 {
            break;
        }
    }
    responses.iter().map(|data| residues(data, &poles)).collect()
}

/// The coefficients of `data` on fixed `poles` by least squares.
fn residues(data: &[FitPoint], poles: &[Pole]) -> Option<RationalFit> {
    let n = order_of(poles);
    let rows = 2 * data.len();
    let mut matrix = DMatrix::zeros(rows, n);
    let mut rhs = DVector::zeros(rows);
    let mut phi = Vec::new();
    for (k, point) in data.iter().enumerate() {
        basis(poles, Complex64::new(0.0, point.omega_rad_s), &mut phi);
        fill_rows(&mut matrix, &mut rhs, 2 * k, &phi, point, false);
    }
    let coefficients = least_squares(matrix, rhs)?;
    Some(RationalFit {
        poles: poles.to_vec(),
        coefficients: coefficients.iter().copied().collect(),
    })
}

/// Largest relative move of the sorted poles (∞ when the structure changed).
fn pole_change(old: &[Pole], new: &[Pole]) -> f64 {
    if old.len() != new.len() {
        return f64::INFINITY;
    }
    let sorted = |poles: &[Pole]| {
        let mut values: Vec<Complex64> = poles
            .iter()
            .map(|p| match *p {
                Pole::Real(p) => Complex64::new(p, 0.0),
                Pole::Pair { re, im } => Complex64::new(re, im),
            })
            .collect();
        values.sort_by(|a, b| {
            (a.im, a.re)
                .partial_cmp(&(b.im, b.re))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        values
    };
    sorted(old)
        .iter()
        .zip(sorted(new).iter())
        .map(|(a, b)| (a - b).norm() / a.norm().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_rational_function_exactly() {
        // f(s) = Σ two bandpass terms 2 a g s / ((s + a)² + b²) (poles −a ± ib).
        let terms = [(0.3, 1.1, 2.0), (0.6, 2.7, 0.8)];
        let f = |s: Complex64| -> Complex64 {
            terms
                .iter()
                .map(|&(a, b, g)| 2.0 * a * g * s / ((s + a) * (s + a) + b * b))
                .sum()
        };
        let data: Vec<FitPoint> = (1..=80)
            .map(|k| {
                let w = 0.05 * k as f64;
                FitPoint {
                    omega_rad_s: w,
                    value: f(Complex64::new(0.0, w)),
                    weight: 1.0,
                }
            })
            .collect();
        let fit = vector_fit(&data, 4, 30).expect("fit");
        let mut poles = fit.complex_poles();
        poles.sort_by(|a, b| a.im.partial_cmp(&b.im).expect("finite"));
        let expected = [(-0.6, -2.7), (-0.3, -1.1), (-0.3, 1.1), (-0.6, 2.7)];
        for (p, (re, im)) in poles.iter().zip(expected) {
            assert!((p - Complex64::new(re, im)).norm() < 1e-8, "{p} vs {re} {im}");
        }
        for t in [0.0, 0.5, 3.0] {
            let exact: f64 = terms
                .iter()
                .map(|&(a, b, g)| 2.0 * a * g * (-a * t).exp() * ((b * t).cos() - a / b * (b * t).sin()))
                .sum();
            assert!((fit.impulse_response(t) - exact).abs() < 1e-8, "t = {t}");
        }
        let (a, b, c) = fit.realization();
        let s = Complex64::new(0.0, 1.7);
        let resolvent = (DMatrix::<Complex64>::identity(4, 4) * s - a.map(Complex64::from))
            .try_inverse()
            .expect("invertible");
        let value = (c.map(Complex64::from).transpose() * resolvent * b.map(Complex64::from))[(0, 0)];
        assert!((value - f(s)).norm() < 1e-10);
    }
}
