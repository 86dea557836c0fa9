//! Assembly of the coupled body–water-column–chamber system at one frequency (PHYSICS.md §5).

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector};
use num_complex::Complex64;

use crate::device::Device;
use crate::dof::Dof;
use crate::error::{Error, Result};
use crate::hydro::{self, HydroCoefficients, HydroDatabase};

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
    /// The hull's additional linear damping B_add (`body.additional_damping`: viscous and
    /// other losses, not radiation; zero on the piston), SI of the DOF pair.
    pub additional_damping: DMatrix<f64>,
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

/// Entry (i, j) of a body matrix (inertia or mooring) on the DOFs i, j: the body DOFs are surge,
/// heave, pitch at canonical indices 0..3; the piston has no mass and no mooring.
fn body_entry(m: &Matrix3<f64>, i: Dof, j: Dof) -> f64 {
    if i == Dof::Piston || j == Dof::Piston {
        0.0
    } else {
        m[(i.index(), j.index())]
    }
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
        let mass = DMatrix::from_fn(n, n, |i, j| body_entry(&body_mass, dofs[i], dofs[j]));
        let additional_damping = DMatrix::from_fn(n, n, |i, j| {
            body_entry(&device.body.additional_damping, dofs[i], dofs[j])
        });
        let stiffness =
            &hydro.hydrostatic_stiffness + DMatrix::from_fn(n, n, |i, j| body_entry(&mooring, dofs[i], dofs[j]));
        let pressure_force = DVector::from_fn(n, |i, _| device.chamber.pressure_force_vector_m2[dofs[i].index()]);
        Some(CoupledSystem {
            model,
            omega_rad_s: coefficients.omega_rad_s,
            mass,
            added_mass: hydro.added_mass,
            radiation_damping: hydro.radiation_damping,
            additional_damping,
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

    /// Mechanical impedance Z(ω) = −ω²(M + A) + iω(B + B_add) + C (seed eq. 14/21, without the
    /// air; B_add the hull's additional linear damping).
    pub fn impedance(&self) -> DMatrix<Complex64> {
        let w = self.omega_rad_s;
        let n = self.dof_count();
        DMatrix::from_fn(n, n, |i, j| {
            Complex64::new(
                -w * w * (self.mass[(i, j)] + self.added_mass[(i, j)]) + self.stiffness[(i, j)],
                w * (self.radiation_damping[(i, j)] + self.additional_damping[(i, j)]),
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

/// One model's system, prepared once per case for assembly at any frequency without allocating:
/// the frequency-independent parts (M, C + C_moor, f_p, C_a) and the table's A, B and X already
/// restricted to the model's DOFs at every table frequency, on the stack. `N` is the model's DOF
/// count (1 for SDOF, 4 for MDOF). [`ModelTemplate::at`] gives the same numbers as
/// [`HydroDatabase::coefficients_at`] followed by [`CoupledSystem::assemble`] (the same
/// operations in the same order).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelTemplate<const N: usize> {
    model: Model,
    omega_table: Vec<f64>,
    added_mass: Vec<SMatrix<f64, N, N>>,
    radiation_damping: Vec<SMatrix<f64, N, N>>,
    excitation: Vec<SVector<Complex64, N>>,
    mass: SMatrix<f64, N, N>,
    additional_damping: SMatrix<f64, N, N>,
    stiffness: SMatrix<f64, N, N>,
    pressure_force: SVector<f64, N>,
    air_compliance_m3_pa: f64,
}

impl<const N: usize> ModelTemplate<N> {
    /// Prepares `model` (`None` when the model does not have `N` DOFs or the table lacks one).
    pub fn new(
        device: &Device,
        database: &HydroDatabase,
        model: Model,
        atmospheric_pressure_pa: f64,
    ) -> Option<ModelTemplate<N>> {
        let dofs = model.dofs();
        if dofs.len() != N {
            return None;
        }
        let mut index = [0usize; N];
        for (slot, dof) in index.iter_mut().zip(dofs) {
            *slot = database.dof_index(*dof)?;
        }
        let pick = |m: &DMatrix<f64>| SMatrix::<f64, N, N>::from_fn(|i, j| m[(index[i], index[j])]);
        let body = |m: &Matrix3<f64>| SMatrix::<f64, N, N>::from_fn(|i, j| body_entry(m, dofs[i], dofs[j]));
        Some(ModelTemplate {
            model,
            omega_table: database.omega_rad_s.clone(),
            added_mass: database.added_mass.iter().map(pick).collect(),
            radiation_damping: database.radiation_damping.iter().map(pick).collect(),
            excitation: database
                .excitation
                .iter()
                .map(|x| SVector::<Complex64, N>::from_fn(|i, _| x[index[i]]))
                .collect(),
            mass: body(&device.body.mass_matrix()),
            additional_damping: body(&device.body.additional_damping),
            stiffness: pick(&database.hydrostatic_stiffness) + body(&device.body.mooring_stiffness),
            pressure_force: SVector::<f64, N>::from_fn(|i, _| device.chamber.pressure_force_vector_m2[dofs[i].index()]),
            air_compliance_m3_pa: device.chamber.air_compliance_m3_pa(atmospheric_pressure_pa),
        })
    }

    /// The model.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The system at ω (rad/s), coefficients linear in ω between table points; a frequency
    /// outside the table is an error.
    pub fn at(&self, omega_rad_s: f64) -> Result<FixedSystem<N>> {
        let (lo, hi, t) = hydro::interpolation_weights(&self.omega_table, omega_rad_s)?;
        let blend = |a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>| a * (1.0 - t) + b * t;
        Ok(FixedSystem {
            model: self.model,
            omega_rad_s,
            mass: self.mass,
            added_mass: blend(&self.added_mass[lo], &self.added_mass[hi]),
            radiation_damping: blend(&self.radiation_damping[lo], &self.radiation_damping[hi]),
            additional_damping: self.additional_damping,
            stiffness: self.stiffness,
            excitation: self.excitation[lo].map(|x| x * (1.0 - t)) + self.excitation[hi].map(|x| x * t),
            pressure_force: self.pressure_force,
            air_compliance_m3_pa: self.air_compliance_m3_pa,
        })
    }
}

/// [`CoupledSystem`] with its `N` DOFs in fixed-size stack matrices (no allocation); the same
/// fields and meaning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedSystem<const N: usize> {
    /// The model.
    pub model: Model,
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Rigid-body inertia M on the model's DOFs.
    pub mass: SMatrix<f64, N, N>,
    /// Added mass A(ω).
    pub added_mass: SMatrix<f64, N, N>,
    /// Radiation damping B(ω).
    pub radiation_damping: SMatrix<f64, N, N>,
    /// The hull's additional linear damping B_add.
    pub additional_damping: SMatrix<f64, N, N>,
    /// Hydrostatic plus mooring stiffness C + C_moor.
    pub stiffness: SMatrix<f64, N, N>,
    /// Exciting force per unit wave amplitude X(ω), e^{+iωt}.
    pub excitation: SVector<Complex64, N>,
    /// Force per unit gauge pressure f_p on the model's DOFs.
    pub pressure_force: SVector<f64, N>,
    /// Air compliance C_a = V0/(γ p_atm), m³/Pa.
    pub air_compliance_m3_pa: f64,
}

impl<const N: usize> FixedSystem<N> {
    /// Mechanical impedance Z(ω) = −ω²(M + A) + iω(B + B_add) + C, as
    /// [`CoupledSystem::impedance`].
    pub fn impedance(&self) -> SMatrix<Complex64, N, N> {
        let w = self.omega_rad_s;
        SMatrix::<Complex64, N, N>::from_fn(|i, j| {
            Complex64::new(
                -w * w * (self.mass[(i, j)] + self.added_mass[(i, j)]) + self.stiffness[(i, j)],
                w * (self.radiation_damping[(i, j)] + self.additional_damping[(i, j)]),
            )
        })
    }

    /// Complex amplitude of the chamber volume change f_p·ξ̂ (m³), as
    /// [`CoupledSystem::volume_change`].
    pub fn volume_change(&self, displacement: &SVector<Complex64, N>) -> Complex64 {
        self.pressure_force
            .iter()
            .zip(displacement.iter())
            .map(|(f, x)| x * *f)
            .sum()
    }

    /// The same system with heap matrices.
    pub fn to_coupled(&self) -> CoupledSystem {
        let dynamic = |m: &SMatrix<f64, N, N>| DMatrix::from_fn(N, N, |i, j| m[(i, j)]);
        CoupledSystem {
            model: self.model,
            omega_rad_s: self.omega_rad_s,
            mass: dynamic(&self.mass),
            added_mass: dynamic(&self.added_mass),
            radiation_damping: dynamic(&self.radiation_damping),
            additional_damping: dynamic(&self.additional_damping),
            stiffness: dynamic(&self.stiffness),
            excitation: DVector::from_fn(N, |i, _| self.excitation[i]),
            pressure_force: DVector::from_fn(N, |i, _| self.pressure_force[i]),
            air_compliance_m3_pa: self.air_compliance_m3_pa,
        }
    }
}
