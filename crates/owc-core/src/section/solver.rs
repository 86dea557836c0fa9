//! The per-mesh reduction of the boundary-element system to the panels whose boundary condition
//! depends on ω.
//!
//! The system of [`super::bem`] is M(ω) φ = b with
//!     M(ω) = A₀′ − G_C D(ω) E_Cᵀ,   A₀′ = ½I + H + σ G_T E_Tᵀ,
//! C = the free-surface panels F and the truncation panels T, E_C their selection, and
//! D(ω) = diag(K) on F (K = ω²/g) and T(ω) + σI on T (the Dirichlet-to-Neumann maps). A₀′ does
//! not depend on ω: it is the tank with a rigid free surface and the absorbing condition
//! q = −σφ (σ = 1/h) on the truncations, which makes it non-singular (½I + H alone has the
//! constant potential in its kernel). By the Woodbury identity, with W = A₀′⁻¹ G_C, P = E_Cᵀ W and
//! y = A₀′⁻¹ b,
//!     φ = y + W D z,   (I − P D) z = E_Cᵀ y,
//! and the body integrals Qᵀφ (Q = generalized normal × panel length) need only Qᵀy, QᵀW and z.
//! The radiation right-hand sides G q₀ do not depend on ω; the diffraction ones lie in the span of
//! G_T, so their y is W times the source. Per frequency only the |C|×|C| system is factored
//! (|C| ≈ half the panels), instead of the whole boundary. Mirror-symmetric meshes are split into
//! even and odd halves first, as in [`super::bem`]: the same algebra on each half.

use faer::prelude::*;
use num_complex::Complex64;
use rayon::prelude::*;

use super::bem::{FarField, Influence, Mesh, PanelKind};

/// The mirror image of a symmetric half: the partner panel of every block row, and the parity.
struct Mirror {
    partner: Vec<usize>,
    /// +1 for the even half, −1 for the odd one.
    parity: f64,
}

/// One decoupled block: the whole mesh, or its even or odd half.
struct Block {
    /// Panel of each block row.
    rows: Vec<usize>,
    /// For a symmetric split.
    mirror: Option<Mirror>,
    /// Block rows of the free-surface panels (first in the reduced space), then of the truncation
    /// panels.
    free_surface: Vec<usize>,
    truncation: Vec<usize>,
    /// P = E_Cᵀ A₀′⁻¹ G_C, |C|×|C|.
    coupling: Mat<f64>,
    /// Qᵀ A₀′⁻¹ G_C, modes × |C|.
    body_coupling: Mat<f64>,
    /// E_Cᵀ y and Qᵀ y of the radiation right-hand sides (|C| × modes, modes × modes).
    radiation_reduced: Mat<f64>,
    radiation_body: Mat<f64>,
}

impl Block {
    /// The truncation columns (the last |T| of the reduced space) of P or QᵀW.
    fn truncation_columns<'a>(&self, matrix: &'a Mat<f64>) -> MatRef<'a, f64> {
        matrix.as_ref().subcols(self.free_surface.len(), self.truncation.len())
    }
}

/// The frequency-independent part of the solve of one mesh: build once, then
/// [`Solver::body_integrals`] at every frequency.
pub struct Solver {
    /// The mesh it was built for (the truncation panels and the depth are needed per frequency).
    mesh: Mesh,
    blocks: Vec<Block>,
    /// Position of every panel on its truncation boundary: (left?, index along it).
    truncation_position: Vec<Option<(bool, usize)>>,
    /// Number of radiation modes.
    modes: usize,
    /// Absorbing coefficient σ of A₀′, 1/m.
    absorption_1_m: f64,
}

impl Solver {
    /// Factors the frequency-independent system of `mesh` for the radiation modes
    /// `normal_velocity` (N × modes, q per unit velocity; zero off the hull and lid).
    pub fn new(mesh: &Mesh, influence: &Influence, normal_velocity: &Mat<f64>, exploit_symmetry: bool) -> Solver {
        let n = mesh.panels.len();
        let modes = normal_velocity.ncols();
        let sigma = 1.0 / mesh.water_depth_m;
        let g = &influence.single_layer;
        let is_truncation = |j: usize| {
            matches!(
                mesh.panels[j].kind,
                PanelKind::TruncationLeft | PanelKind::TruncationRight
            )
        };
        let a0 = |i: usize, j: usize| -> f64 {
            let mut value = influence.double_layer[(i, j)];
            if i == j {
                value += 0.5;
            }
            if is_truncation(j) {
                value += sigma * g[(i, j)];
            }
            value
        };
        let body_weight = Mat::<f64>::from_fn(n, modes, |i, m| normal_velocity[(i, m)] * mesh.panels[i].length());
        let radiation_rhs = g * normal_velocity;
        let splits: Vec<(Vec<usize>, Option<Mirror>)> = match influence.mirror.as_ref().filter(|_| exploit_symmetry) {
            Some(mirror) => {
                let half: Vec<usize> = (0..n).filter(|&i| i < mirror[i]).collect();
                let partners: Vec<usize> = half.iter().map(|&i| mirror[i]).collect();
                [1.0, -1.0]
                    .into_iter()
                    .map(|parity| {
                        let mirror = Mirror {
                            partner: partners.clone(),
                            parity,
                        };
                        (half.clone(), Some(mirror))
                    })
                    .collect()
            }
            None => vec![((0..n).collect(), None)],
        };
        // The even and odd blocks in parallel (rayon).
        let blocks = splits
            .into_par_iter()
            .map(|(rows, mirror)| {
                // Reduced entry of a full operator f: f(i, j) + s f(i, P j) on a symmetric half.
                let reduce = |f: &dyn Fn(usize, usize) -> f64, a: usize, b: usize| -> f64 {
                    match &mirror {
                        Some(m) => f(rows[a], rows[b]) + m.parity * f(rows[a], m.partner[b]),
                        None => f(rows[a], rows[b]),
                    }
                };
                // Reduced right-hand side and body weights: (v_i + s v_Pi)/2 and Q_i + s Q_Pi.
                let reduce_vector = |v: &Mat<f64>, a: usize, c: usize, half: f64| -> f64 {
                    match &mirror {
                        Some(m) => half * (v[(rows[a], c)] + m.parity * v[(m.partner[a], c)]),
                        None => v[(rows[a], c)],
                    }
                };
                let size = rows.len();
                let free_surface: Vec<usize> = (0..size)
                    .filter(|&a| mesh.panels[rows[a]].kind == PanelKind::FreeSurface)
                    .collect();
                let truncation: Vec<usize> = (0..size).filter(|&a| is_truncation(rows[a])).collect();
                let coupled: Vec<usize> = free_surface.iter().chain(&truncation).copied().collect();
                let system = Mat::<f64>::from_fn(size, size, |a, b| reduce(&a0, a, b));
                let g_of = |i: usize, j: usize| g[(i, j)];
                let g_coupled = Mat::<f64>::from_fn(size, coupled.len(), |a, c| reduce(&g_of, a, coupled[c]));
                let rhs = Mat::<f64>::from_fn(size, modes, |a, m| reduce_vector(&radiation_rhs, a, m, 0.5));
                let weights = Mat::<f64>::from_fn(size, modes, |a, m| reduce_vector(&body_weight, a, m, 1.0));
                let lu = system.partial_piv_lu();
                let w = lu.solve(&g_coupled);
                let y = lu.solve(&rhs);
                let coupling = Mat::<f64>::from_fn(coupled.len(), coupled.len(), |c, d| w[(coupled[c], d)]);
                let body_coupling = weights.transpose() * &w;
                Block {
                    radiation_reduced: Mat::from_fn(coupled.len(), modes, |c, m| y[(coupled[c], m)]),
                    radiation_body: weights.transpose() * &y,
                    rows,
                    mirror,
                    free_surface,
                    truncation,
                    coupling,
                    body_coupling,
                }
            })
            .collect();
        let mut truncation_position = vec![None; n];
        for (left, kind) in [(true, PanelKind::TruncationLeft), (false, PanelKind::TruncationRight)] {
            for (index, panel) in mesh.indices(kind).into_iter().enumerate() {
                truncation_position[panel] = Some((left, index));
            }
        }
        Solver {
            mesh: mesh.clone(),
            blocks,
            truncation_position,
            modes,
            absorption_1_m: sigma,
        }
    }

    /// (rows, size of the per-frequency system) of every block: the panels of the block, and its
    /// free-surface plus truncation panels.
    pub fn block_sizes(&self) -> Vec<(usize, usize)> {
        self.blocks
            .iter()
            .map(|b| (b.rows.len(), b.free_surface.len() + b.truncation.len()))
            .collect()
    }

    /// ∫ φ n_i ds over the hull and lid (per unit width) of every radiation mode (columns
    /// 0..modes) and of the total diffraction potential for waves towards +x and −x (the last two
    /// columns), at ω (rad/s): modes × (modes + 2). Also returns the wavenumber k, rad/m.
    pub fn body_integrals(&self, omega_rad_s: f64, gravity_m_s2: f64) -> (Mat<Complex64>, f64) {
        let far = FarField::new(&self.mesh, omega_rad_s, gravity_m_s2);
        let modes = self.modes;
        let columns = modes + 2;
        let mut integrals = Mat::<Complex64>::zeros(modes, columns);
        // D(i, j) on the full truncation panels: T(ω) + σI, zero between the two boundaries.
        let dtn = |i: usize, j: usize| -> Complex64 {
            match (self.truncation_position[i], self.truncation_position[j]) {
                (Some((true, a)), Some((true, b))) => far.t_left[(a, b)],
                (Some((false, a)), Some((false, b))) => far.t_right[(a, b)],
                _ => Complex64::new(0.0, 0.0),
            }
        };
        let source = |panel: usize, towards_positive_x: bool| -> Complex64 {
            match (self.truncation_position[panel], towards_positive_x) {
                (Some((true, a)), true) => far.source_towards_positive_x[a],
                (Some((false, a)), false) => far.source_towards_negative_x[a],
                _ => Complex64::new(0.0, 0.0),
            }
        };
        let frequency_parameter = far.frequency_parameter;
        for block in &self.blocks {
            let (f_count, t_count) = (block.free_surface.len(), block.truncation.len());
            let c_count = f_count + t_count;
            let panel_t: Vec<usize> = block.truncation.iter().map(|&a| block.rows[a]).collect();
            // D on the truncation panels of the block (reduced as in bem::solve_by_symmetry).
            let d_truncation = Mat::<Complex64>::from_fn(t_count, t_count, |c, d| {
                let mut value = dtn(panel_t[c], panel_t[d]);
                if let Some(m) = &block.mirror {
                    value += dtn(panel_t[c], m.partner[block.truncation[d]]) * m.parity;
                }
                if c == d {
                    value += self.absorption_1_m;
                }
                value
            });
            // Reduced sources of both incident waves on the truncation panels (with the ½ of the
            // symmetric split).
            let reduced_source = Mat::<Complex64>::from_fn(t_count, 2, |c, direction| {
                let towards_positive_x = direction == 0;
                let panel = panel_t[c];
                match &block.mirror {
                    Some(m) => {
                        (source(panel, towards_positive_x)
                            + source(m.partner[block.truncation[c]], towards_positive_x) * m.parity)
                            * 0.5
                    }
                    None => source(panel, towards_positive_x),
                }
            });
            // S = I − P D: free-surface columns −K P, truncation columns −P_T D_T.
            let d_real = Mat::<f64>::from_fn(t_count, t_count, |c, d| d_truncation[(c, d)].re);
            let d_imaginary = Mat::<f64>::from_fn(t_count, t_count, |c, d| d_truncation[(c, d)].im);
            let coupling_truncation = block.truncation_columns(&block.coupling);
            let product_real = coupling_truncation * &d_real;
            let product_imaginary = coupling_truncation * &d_imaginary;
            let system = Mat::<Complex64>::from_fn(c_count, c_count, |r, c| {
                let identity = if r == c { 1.0 } else { 0.0 };
                if c < f_count {
                    Complex64::from(identity - frequency_parameter * block.coupling[(r, c)])
                } else {
                    let t = c - f_count;
                    Complex64::new(identity - product_real[(r, t)], -product_imaginary[(r, t)])
                }
            });
            // Right-hand sides E_Cᵀ y: radiation (precomputed) and P_T s for the waves.
            let wave_reduced = real_times_complex(coupling_truncation, &reduced_source);
            let rhs = Mat::<Complex64>::from_fn(c_count, columns, |r, column| {
                if column < modes {
                    Complex64::from(block.radiation_reduced[(r, column)])
                } else {
                    wave_reduced[(r, column - modes)]
                }
            });
            let z = system.partial_piv_lu().solve(&rhs);
            // D z, then Qᵀφ = Qᵀy + QᵀW D z.
            let d_z_truncation = &d_truncation * z.as_ref().subrows(f_count, t_count);
            let d_z = Mat::<Complex64>::from_fn(c_count, columns, |r, column| {
                if r < f_count {
                    z[(r, column)] * frequency_parameter
                } else {
                    d_z_truncation[(r - f_count, column)]
                }
            });
            let correction = real_times_complex(block.body_coupling.as_ref(), &d_z);
            let wave_body = real_times_complex(block.truncation_columns(&block.body_coupling), &reduced_source);
            for i in 0..modes {
                for column in 0..columns {
                    let direct = if column < modes {
                        Complex64::from(block.radiation_body[(i, column)])
                    } else {
                        wave_body[(i, column - modes)]
                    };
                    integrals[(i, column)] += direct + correction[(i, column)];
                }
            }
        }
        (integrals, far.wavenumber_rad_m)
    }
}

/// Real matrix times complex matrix, as two real products.
fn real_times_complex(real: MatRef<'_, f64>, complex: &Mat<Complex64>) -> Mat<Complex64> {
    let (rows, columns) = (complex.nrows(), complex.ncols());
    let re = Mat::<f64>::from_fn(rows, columns, |i, j| complex[(i, j)].re);
    let im = Mat::<f64>::from_fn(rows, columns, |i, j| complex[(i, j)].im);
    let (product_re, product_im) = (real * &re, real * &im);
    Mat::from_fn(real.nrows(), columns, |i, j| {
        Complex64::new(product_re[(i, j)], product_im[(i, j)])
    })
}
