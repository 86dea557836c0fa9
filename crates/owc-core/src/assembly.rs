//! Assembly of the coupled body–water-column–chamber system at one frequency (PHYSICS.md §5).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::device::Device;
use crate::dof::Dof;
use crate::error::{Error, Result};
use crate::hydro::HydroCoefficients;

/// Which generalized coordinates are free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// Water column alone, body held fixed: ξw.
    Sdof,
    /// Body and water column: surge, heave, pitch, ξw.
    Mdof,
}

impl Model {
    /// Both models, SDOF first.
    pub const ALL: [Model; 2] = [Model::Sdof, Model::Mdof];

    /// The free DOFs, canonical order.
    pub fn dofs(self) -> &'static [Dof] {
        match self {
            Model::Sdof => &[Dof::Piston],
            Model::Mdof => &Dof::ALL,
        }
    }

    /// `sdof` or `mdof`.
    pub fn name(self) -> &'static str {
        match self {
            Model::Sdof => "sdof",
            Model::Mdof => "mdof",
        }
    }

    /// Parses a name written by [`Model::name`].
    pub fn from_name(name: &str) -> Option<Model> {
        Model::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The linear system of one model at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledSystem {
    /// The model.
    pub model: Model,
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Rigid-body inertia M on the model's DOFs (the piston is massless).
    pub mass: DMatrix<f64>,
    /// Added mass A(ω).
    pub added_mass: DMatrix<f64>,
    /// Radiation damping B(ω).
    pub radiation_damping: DMatrix<f64>,
    /// Hydrostatic plus mooring stiffness C + C_moor.
    pub stiffness: DMatrix<f64>,
    /// Exciting force per unit wave amplitude X(ω), e^{+iωt}.
    pub excitation: DVector<Complex64>,
    /// Force per unit gauge pressure f_p on the model's DOFs.
    pub pressure_force: DVector<f64>,
    /// Air compliance C_a = V0/(γ p_atm), m³/Pa.
    pub air_compliance_m3_pa: f64,
}

/// Solution of the linear (n+1) system for a given turbine conductance.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearResponse {
    /// Complex amplitudes ξ̂ of the model's DOFs (m or rad).
    pub displacement: DVector<Complex64>,
    /// Complex amplitude p̂ of the chamber gauge pressure, Pa.
    pub pressure_pa: Complex64,
}

impl CoupledSystem {
    /// Builds the system of `model` from the device and the table coefficients at ω
    /// (which must contain the model's DOFs).
    pub fn assemble(
        device: &Device,
        coefficients: &HydroCoefficients,
        model: Model,
        atmospheric_pressure_pa: f64,
    ) -> Option<CoupledSystem> {
        let dofs = model.dofs();
        let hydro = coefficients.select(dofs)?;
        let n = dofs.len();
        let body_mass = device.body.mass_matrix();
        let mooring = device.body.mooring_stiffness;
        // Body DOFs are surge, heave, pitch at canonical indices 0..3; the piston has no mass.
        let body_entry = |m: &nalgebra::Matrix3<f64>, i: Dof, j: Dof| {
            if i == Dof::Piston || j == Dof::Piston {
                0.0
            } else {
                m[(i.index(), j.index())]
            }
        };
        let mass = DMatrix::from_fn(n, n, |i, j| body_entry(&body_mass, dofs[i], dofs[j]));
        let stiffness =
            &hydro.hydrostatic_stiffness + DMatrix::from_fn(n, n, |i, j| body_entry(&mooring, dofs[i], dofs[j]));
        let pressure_force = DVector::from_fn(n, |i, _| device.chamber.pressure_force_vector_m2[dofs[i].index()]);
        Some(CoupledSystem {
            model,
            omega_rad_s: coefficients.omega_rad_s,
            mass,
            added_mass: hydro.added_mass,
            radiation_damping: hydro.radiation_damping,
            stiffness,
            excitation: hydro.excitation,
            pressure_force,
            air_compliance_m3_pa: device.chamber.air_compliance_m3_pa(atmospheric_pressure_pa),
        })
    }

    /// Number of mechanical DOFs n.
    pub fn dof_count(&self) -> usize {
        self.mass.nrows()
    }

    /// Mechanical impedance Z(ω) = −ω²(M + A) + iωB + C (seed eq. 14/21, without the air).
    pub fn impedance(&self) -> DMatrix<Complex64> {
        let w = self.omega_rad_s;
        let n = self.dof_count();
        DMatrix::from_fn(n, n, |i, j| {
            Complex64::new(
                -w * w * (self.mass[(i, j)] + self.added_mass[(i, j)]) + self.stiffness[(i, j)],
                w * self.radiation_damping[(i, j)],
            )
        })
    }

    /// Solves  Z ξ̂ − f_p p̂ = a X,  iω f_p·ξ̂ + (G + iω C_a) p̂ = 0  for a wave amplitude a (m)
    /// and a conductance G (m³ s⁻¹ Pa⁻¹).
    pub fn solve_linear(&self, wave_amplitude_m: f64, conductance_m3_s_pa: f64) -> Result<LinearResponse> {
        let n = self.dof_count();
        let w = self.omega_rad_s;
        let impedance = self.impedance();
        let mut matrix = DMatrix::<Complex64>::zeros(n + 1, n + 1);
        matrix.view_mut((0, 0), (n, n)).copy_from(&impedance);
        for i in 0..n {
            matrix[(i, n)] = Complex64::from(-self.pressure_force[i]);
            matrix[(n, i)] = Complex64::new(0.0, w * self.pressure_force[i]);
        }
        matrix[(n, n)] = Complex64::new(conductance_m3_s_pa, w * self.air_compliance_m3_pa);
        let mut rhs = DVector::<Complex64>::zeros(n + 1);
        rhs.rows_mut(0, n)
            .copy_from(&self.excitation.map(|x| x * wave_amplitude_m));
        let solution = matrix
            .lu()
            .solve(&rhs)
            .ok_or(Error::SingularSystem { omega_rad_s: w })?;
        if solution.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
            return Err(Error::SingularSystem { omega_rad_s: w });
        }
        Ok(LinearResponse {
            displacement: solution.rows(0, n).into_owned(),
            pressure_pa: solution[n],
        })
    }

    /// Complex amplitude of the chamber volume change f_p·ξ̂ (m³): V = V0 + f_p·ξ (PHYSICS §4).
    pub fn volume_change(&self, displacement: &DVector<Complex64>) -> Complex64 {
        self.pressure_force
            .iter()
            .zip(displacement.iter())
            .map(|(f, x)| x * *f)
            .sum()
    }
}
