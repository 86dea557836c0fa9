//! Built-in hydrodynamics of 2D floating OWC sections (issue 4): geometry → A(ω), B(ω), X(ω), C
//! per unit width (times the section's width), for surge, heave, pitch about the origin and the
//! chamber piston, by the boundary element method of [`bem`](crate::section::bem), reduced per
//! frequency by [`solver`](crate::section::solver). Method and verification:
//! docs/SECTION_SOLVER.md.

pub mod bem;
pub mod estimate;
pub mod geometry;
pub mod richardson;
pub mod solver;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::dof::Dof;
use crate::error::{Error, Number, Result};
use crate::hydro::{HydroDatabase, TableMetadata};
pub use bem::{Mesh, MeshOptions, PanelKind};
pub use estimate::{work_estimate, WorkEstimate};
pub use geometry::{Section, TwoWall};
pub use richardson::ErrorEstimate;

/// A(ω), B(ω), X(ω) towards +x and towards −x at one frequency.
pub type Coefficients = (DMatrix<f64>, DMatrix<f64>, DVector<Complex64>, DVector<Complex64>);

/// Default panels per shortest wavelength.
pub const DEFAULT_PANELS_PER_WAVELENGTH: f64 = 40.0;
/// Default panels across each local feature (edge length, wall thickness, gap).
pub const DEFAULT_PANELS_PER_FEATURE: f64 = 1.0;
/// Default fewest panels on a straight edge.
pub const DEFAULT_MINIMUM_PANELS_PER_EDGE: usize = 4;

/// A section with everything needed to compute its coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionModel {
    /// The geometry.
    pub section: Section,
    /// Width of the device along the crests, m (coefficients are per unit width × width).
    pub width_m: f64,
    /// Body mass for the hydrostatic pitch stiffness, kg (for the whole width).
    pub mass_kg: f64,
    /// Centre of gravity z_G for the hydrostatic pitch stiffness, m.
    pub centre_of_gravity_z_m: f64,
    /// Mesh resolution.
    pub mesh: MeshOptions,
    /// Water density, kg/m³.
    pub water_density_kg_m3: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
}

/// The default mesh of a section for the shortest wavelength λ_min (m) it will see.
pub fn default_mesh_options(section: &Section, shortest_wavelength_m: f64) -> MeshOptions {
    let (x_min, x_max) = section.x_range();
    let far_field = shortest_wavelength_m / DEFAULT_PANELS_PER_WAVELENGTH;
    MeshOptions {
        panel_size_m: far_field,
        // Small features refine the mesh locally (bem::plan_edges), not the whole hull.
        body_panel_size_m: far_field,
        truncation_distance_m: (0.5 * section.water_depth_m).max(0.25 * (x_max - x_min)),
        minimum_panels_per_edge: DEFAULT_MINIMUM_PANELS_PER_EDGE,
        grading: 2.0,
        panels_per_feature: DEFAULT_PANELS_PER_FEATURE,
        subdivisions: 1,
        richardson_extrapolation: true,
        exploit_symmetry: true,
    }
}

impl SectionModel {
    /// The DOFs: surge, heave, pitch, and the piston when there is a chamber.
    pub fn dofs(&self) -> Vec<Dof> {
        if self.section.chamber.is_some() {
            Dof::ALL.to_vec()
        } else {
            vec![Dof::Surge, Dof::Heave, Dof::Pitch]
        }
    }

    /// Hydrostatic stiffness from the geometry (PHYSICS §3): heave ρ g L_wp on the outer
    /// waterplane, heave–pitch −ρ g ∫x, pitch ρ g ∫x² + ρ g A z_B − m g z_G, piston ρ g S_w;
    /// all per unit width times the width.
    pub fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        let rho_g = self.water_density_kg_m3 * self.gravity_m_s2;
        let (mut length, mut first, mut second) = (0.0, 0.0, 0.0);
        for (_, w) in self.section.waterlines() {
            let (a, b) = (w.start_x_m, w.end_x_m);
            length += b - a;
            first += (b * b - a * a) / 2.0;
            second += (b * b * b - a * a * a) / 3.0;
        }
        let (area, [_, z_b]) = self.section.displaced_area();
        let dofs = self.dofs();
        let mut c = DMatrix::zeros(dofs.len(), dofs.len());
        c[(1, 1)] = rho_g * length * self.width_m;
        c[(1, 2)] = -rho_g * first * self.width_m;
        c[(2, 1)] = c[(1, 2)];
        c[(2, 2)] = (rho_g * second + rho_g * area * z_b) * self.width_m
            - self.mass_kg * self.gravity_m_s2 * self.centre_of_gravity_z_m;
        if let Some((start, end)) = self.section.chamber {
            c[(3, 3)] = rho_g * (end - start) * self.width_m;
        }
        c
    }

    /// The mesh of this model.
    pub fn build_mesh(&self) -> Mesh {
        Mesh::new(&self.section, &self.mesh)
    }

    /// Generalized normals n_j of every panel (N × n): surge n_x, heave n_z, pitch z n_x − x n_z
    /// on the hull, 1 on the lid for the piston.
    pub fn normal_velocities(&self, mesh: &Mesh) -> faer::Mat<f64> {
        let dofs = self.dofs();
        faer::Mat::from_fn(mesh.panels.len(), dofs.len(), |i, j| {
            let panel = &mesh.panels[i];
            let [nx, nz] = panel.normal();
            let [x, z] = panel.midpoint();
            match (panel.kind, dofs[j]) {
                (PanelKind::Hull, Dof::Surge) => nx,
                (PanelKind::Hull, Dof::Heave) => nz,
                (PanelKind::Hull, Dof::Pitch) => z * nx - x * nz,
                (PanelKind::Lid, Dof::Piston) => 1.0,
                _ => 0.0,
            }
        })
    }

    /// The work of [`Self::database`] for `frequencies` frequencies, from the geometry and the
    /// mesh options alone (nothing is built).
    pub fn work_estimate(&self, frequencies: usize) -> WorkEstimate {
        estimate::work_estimate(&self.section, &self.mesh, frequencies)
    }

    /// Computes the database at the given frequencies (rad/s, increasing), in parallel over the
    /// frequencies; with Richardson extrapolation from three nested mesh levels (docs/SECTION_SOLVER.md).
    ///
    /// # Panics
    /// When memory for the meshes runs out (absurd mesh options): check
    /// [`Self::work_estimate`] first, or call [`Self::database_with_error`].
    pub fn database(&self, omega_rad_s: &[f64]) -> HydroDatabase {
        match self.database_with_error(omega_rad_s) {
            Ok((database, _)) => database,
            Err(error) => panic!("{error}"),
        }
    }

    /// [`Self::database`] with the estimated discretization error of every entry (absolute,
    /// same units and shape as A, B and X; `None` without Richardson extrapolation, where one
    /// mesh level gives no estimate). The worst relative error is summarized in the database's
    /// notes. Allocation failures of the per-panel and per-frequency buffers are errors naming
    /// the section's file; the dense N×N matrices (faer `Mat`) are not fallible — the case
    /// checker bounds them with [`Self::work_estimate`] first.
    pub fn database_with_error(&self, omega_rad_s: &[f64]) -> Result<(HydroDatabase, Option<ErrorEstimate>)> {
        let levels = self.mesh.levels();
        let allocation_error = |what: &str, count: usize| {
            Error::invalid(
                &self.section.origin,
                self.section.field.clone(),
                format!("cannot allocate {what} ({} entries)", Number(count as f64)),
            )
        };
        let mut results: Vec<Vec<Coefficients>> = Vec::new();
        results
            .try_reserve_exact(levels.len())
            .map_err(|_| allocation_error("the mesh levels", levels.len()))?;
        let mut panel_counts = Vec::new();
        for options in &levels {
            let mesh = Mesh::try_new(&self.section, options)?;
            let solver = self.solver(&mesh);
            panel_counts.push(mesh.panels.len());
            let mut per_frequency: Vec<Coefficients> = Vec::new();
            per_frequency
                .try_reserve_exact(omega_rad_s.len())
                .map_err(|_| allocation_error("the coefficients of every frequency", omega_rad_s.len()))?;
            omega_rad_s
                .par_iter()
                .map(|&omega| self.coefficients(&solver, omega))
                .collect_into_vec(&mut per_frequency);
            results.push(per_frequency);
        }
        let (combined, error) = match results.as_slice() {
            [single] => (single.clone(), None),
            [coarse, fine, finest] => {
                let (values, error) = richardson::extrapolate(coarse, fine, finest);
                (values, Some(error))
            }
            _ => unreachable!("MeshOptions::levels gives one or three levels"),
        };
        let resolution = match panel_counts.as_slice() {
            [single] => format!("{single} panels"),
            counts => format!(
                "Richardson-extrapolated from {} panels (observed order per entry)",
                counts.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ")
            ),
        };
        let mut notes = vec![(
            "source".into(),
            format!(
                "owc built-in 2D section solver, {resolution} (panel size {} m far, at most {} m on the body, {} per feature), width {} m",
                Number(self.mesh.panel_size_m),
                Number(self.mesh.body_panel_size_m),
                Number(self.mesh.panels_per_feature),
                Number(self.width_m)
            ),
        )];
        // What the hydrostatic stiffness holds (hydro::weight): a converted table says so.
        notes.extend(
            crate::hydro::weight::HydrostaticsBasis {
                gravity: crate::hydro::weight::GravityTerm::Included {
                    mass_kg: self.mass_kg,
                    centre_of_gravity_z_m: self.centre_of_gravity_z_m,
                },
                displacement_m3: Some(self.section.displaced_area().0 * self.width_m),
            }
            .notes(),
        );
        if let Some(error) = &error {
            let [a, b, x] = error.worst_relative_errors(&combined);
            notes.push((
                "discretization_error".into(),
                format!(
                    "estimated worst relative error of the entries above 1 % of their largest magnitude over the frequencies: A {:.2} %, B {:.2} %, X {:.2} %",
                    100.0 * a,
                    100.0 * b,
                    100.0 * x
                ),
            ));
        }
        let mut database = HydroDatabase {
            dofs: self.dofs(),
            omega_rad_s: omega_rad_s.to_vec(),
            added_mass: Vec::new(),
            radiation_damping: Vec::new(),
            excitation: Vec::new(),
            excitation_towards_negative_x: Some(Vec::new()),
            hydrostatic_stiffness: self.hydrostatic_stiffness(),
            added_mass_infinite_frequency: None,
            metadata: TableMetadata {
                water_depth_m: Some(self.section.water_depth_m),
                water_density_kg_m3: Some(self.water_density_kg_m3),
                gravity_m_s2: Some(self.gravity_m_s2),
                notes,
            },
        };
        for (a, b, x_pos, x_neg) in combined {
            database.added_mass.push(a);
            database.radiation_damping.push(b);
            database.excitation.push(x_pos);
            if let Some(list) = database.excitation_towards_negative_x.as_mut() {
                list.push(x_neg);
            }
        }
        Ok((database, error))
    }

    /// The frequency-independent factorization of a mesh of this model (influence matrices,
    /// the reduction of [`solver`]).
    pub fn solver(&self, mesh: &Mesh) -> solver::Solver {
        let influence = bem::Influence::new(mesh);
        solver::Solver::new(
            mesh,
            &influence,
            &self.normal_velocities(mesh),
            self.mesh.exploit_symmetry,
        )
    }

    /// A(ω), B(ω) and X(ω) for waves towards +x and −x, at one frequency (rad/s).
    pub fn coefficients(&self, solver: &solver::Solver, omega: f64) -> Coefficients {
        let (integrals, _) = solver.body_integrals(omega, self.gravity_m_s2);
        self.coefficients_from_integrals(&integrals, omega)
    }

    /// The same by one dense solve of the whole boundary ([`bem::solve`]): the reference the
    /// reduced solve is tested against.
    pub fn coefficients_by_dense_solve(&self, mesh: &Mesh, omega: f64) -> Coefficients {
        let influence = bem::Influence::new(mesh);
        let normals = self.normal_velocities(mesh);
        let solution = bem::solve(
            mesh,
            &influence,
            &normals,
            omega,
            self.gravity_m_s2,
            self.mesh.exploit_symmetry,
        );
        // ∫ φ n_i ds over the hull and lid, per unit width.
        let integrals = faer::Mat::<Complex64>::from_fn(normals.ncols(), solution.potential.ncols(), |i, column| {
            mesh.panels
                .iter()
                .enumerate()
                .map(|(p, panel)| solution.potential[(p, column)] * normals[(p, i)] * panel.length())
                .sum()
        });
        self.coefficients_from_integrals(&integrals, omega)
    }

    /// A, B, X from the body integrals ∫ φ n_i ds (modes × (modes + 2): radiation modes, then the
    /// diffraction potentials towards +x and −x).
    fn coefficients_from_integrals(&self, integrals: &faer::Mat<Complex64>, omega: f64) -> Coefficients {
        let n = integrals.nrows();
        let rho = self.water_density_kg_m3;
        let width = self.width_m;
        let mut added_mass = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                // F_i = ω² ρ ∫ φ_j n_i ξ_j = −(−ω² A_ij + iω B_ij) ξ_j  ⇒  A − iB/ω = ρ ∫ φ_j n_i.
                let value = integrals[(i, j)] * rho * width;
                added_mass[(i, j)] = value.re;
                damping[(i, j)] = -omega * value.im;
            }
        }
        // X_i = −iωρ ∫ φ_D n_i dS per unit incident amplitude.
        let force = |column: usize| {
            DVector::from_fn(n, |i, _| {
                Complex64::new(0.0, -omega * rho * width) * integrals[(i, column)]
            })
        };
        (added_mass, damping, force(n), force(n + 1))
    }
}
