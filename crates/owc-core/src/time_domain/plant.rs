//! The plant: the linear mechanics of the run (M + A, B, C + C_moor, f_p on the four canonical
//! DOFs), the water-column drag, and the hook for radiation memory states.
//!
//! Every model is integrated as the four canonical DOFs; a DOF the model holds fixed gets unit
//! inertia and nothing else, so its acceleration stays exactly zero and every matrix is a fixed
//! 4×4 on the stack.

use nalgebra::{Matrix4, Vector4};

use crate::assembly::CoupledSystem;
use crate::radiation::RadiationModel;

/// The linear part of the equations of motion, constant for a run (PHYSICS §6):
/// (M + A) ξ̈ + B ξ̇ + (C + C_moor) ξ = F_exc(t) + f_p p (+ memory, − drag).
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// M + A on the canonical DOFs (unit diagonal on fixed DOFs), kg, kg·m, kg·m².
    pub inertia: Matrix4<f64>,
    /// Damping B + B_add (radiation, or none with memory, plus the hull's additional linear
    /// damping), N·s/m (and the rotational units).
    pub damping: Matrix4<f64>,
    /// Hydrostatic plus mooring stiffness C + C_moor, N/m (and the rotational units).
    pub stiffness: Matrix4<f64>,
    /// Force per unit gauge pressure f_p, m² (m³ for pitch).
    pub pressure_force: Vector4<f64>,
    /// Air compliance C_a = V0/(γ p_atm), m³/Pa (0: incompressible air).
    pub compliance_m3_pa: f64,
}

impl Plant {
    /// The constant-coefficient plant of a coupled system: A and B of its wave frequency.
    pub fn constant_coefficients(system: &CoupledSystem) -> Plant {
        let mut plant = Plant {
            inertia: Matrix4::identity(),
            damping: Matrix4::zeros(),
            stiffness: Matrix4::zeros(),
            pressure_force: Vector4::zeros(),
            compliance_m3_pa: system.air_compliance_m3_pa,
        };
        let dofs = system.model.dofs();
        for (i, di) in dofs.iter().enumerate() {
            for (j, dj) in dofs.iter().enumerate() {
                let (r, c) = (di.index(), dj.index());
                plant.inertia[(r, c)] = system.mass[(i, j)] + system.added_mass[(i, j)];
                plant.damping[(r, c)] = system.radiation_damping[(i, j)] + system.additional_damping[(i, j)];
                plant.stiffness[(r, c)] = system.stiffness[(i, j)];
            }
            plant.pressure_force[di.index()] = system.pressure_force[i];
        }
        plant
    }

    /// The plant of Cummins' equation (PHYSICS §6): inertia M + A∞ (A∞ of `model`), no damping
    /// (the radiation force beyond −A∞ ξ̈ is the memory's μ), the stiffness and f_p of the
    /// system. `model.dofs()` must be `system.model.dofs()` (`simulate_with_memory` checks it);
    /// A∞ is placed by DOF, so a DOF the radiation model lacks gets none.
    pub fn cummins(system: &CoupledSystem, model: &RadiationModel) -> Plant {
        debug_assert_eq!(model.dofs(), system.model.dofs());
        let mut plant = Plant::constant_coefficients(system);
        // The radiation damping is the memory's; the hull's additional damping stays.
        plant.damping = Matrix4::zeros();
        let dofs = system.model.dofs();
        for (i, di) in dofs.iter().enumerate() {
            for (j, dj) in dofs.iter().enumerate() {
                plant.damping[(di.index(), dj.index())] = system.additional_damping[(i, j)];
            }
        }
        let position = |d| model.dofs().iter().position(|m| *m == d);
        for (i, &di) in dofs.iter().enumerate() {
            for (j, &dj) in dofs.iter().enumerate() {
                let infinite = match (position(di), position(dj)) {
                    (Some(a), Some(b)) => model.added_mass_infinite[(a, b)],
                    _ => 0.0,
                };
                plant.inertia[(di.index(), dj.index())] = system.mass[(i, j)] + infinite;
            }
        }
        plant
    }

    /// Whether the chamber air is compressible (C_a > 0).
    pub fn compressible(&self) -> bool {
        self.compliance_m3_pa > 0.0
    }
}

/// Quadratic drag of the water column relative to the hull (docs/TIME_DOMAIN.md): on the stroke
/// u = −f_p·ξ̇ / S_w a force ½ ρ C_D S_w |u| u, whose generalized force is along f_p:
/// −c |u| u (−f_p / S_w). So drag acts on the motions exactly as an extra chamber pressure
/// c |u| u / S_w does, which is what lets the step eliminate it (step.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterColumnDrag {
    /// c = ½ ρ C_D S_w, kg/m (0: no drag).
    pub coefficient_kg_m: f64,
    /// S_w, m².
    pub free_surface_area_m2: f64,
}

impl WaterColumnDrag {
    /// Whether there is any drag.
    pub fn is_on(&self) -> bool {
        self.coefficient_kg_m != 0.0
    }

    /// The stroke u = −f_p·ξ̇ / S_w, m/s, from f_p·ξ̇, m³/s.
    pub fn stroke_m_s(&self, volume_rate_m3_s: f64) -> f64 {
        -volume_rate_m3_s / self.free_surface_area_m2
    }

    /// The pressure that acts on the motions as the drag does, c |u| u / S_w, Pa.
    pub fn equivalent_pressure_pa(&self, stroke_m_s: f64) -> f64 {
        self.coefficient_kg_m * stroke_m_s.abs() * stroke_m_s / self.free_surface_area_m2
    }

    /// Dissipated power c |u|³, W.
    pub fn power_w(&self, stroke_m_s: f64) -> f64 {
        self.coefficient_kg_m * stroke_m_s.abs() * stroke_m_s * stroke_m_s
    }
}

/// Quadratic drag of the hull on its own velocities (crate::drag): a force −c_j |ξ̇_j| ξ̇_j on
/// surge, heave and pitch (the piston has none). Unlike the water column's it is not along f_p,
/// so the step iterates on it (step.rs); a DOF the model holds fixed never moves and feels none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HullDrag {
    /// c on (surge, heave, pitch, piston): kg/m, kg/m, kg·m², 0.
    pub coefficients: Vector4<f64>,
}

impl HullDrag {
    /// The drag of coefficients c (surge kg/m, heave kg/m, pitch kg·m²).
    pub fn new(coefficients: [f64; 3]) -> HullDrag {
        HullDrag {
            coefficients: Vector4::new(coefficients[0], coefficients[1], coefficients[2], 0.0),
        }
    }

    /// Whether any DOF has drag.
    pub fn is_on(&self) -> bool {
        self.coefficients.iter().any(|&c| c != 0.0)
    }

    /// The generalized drag force c_j |ξ̇_j| ξ̇_j (it acts as its negative), N and N·m.
    pub fn force(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        Vector4::from_fn(|j, _| self.coefficients[j] * velocity[j].abs() * velocity[j])
    }

    /// The diagonal of the force's Jacobian, 2 c_j |ξ̇_j|, N·s/m and N·m·s/rad.
    pub fn jacobian_diagonal(&self, velocity: &Vector4<f64>) -> Vector4<f64> {
        Vector4::from_fn(|j, _| 2.0 * self.coefficients[j] * velocity[j].abs())
    }

    /// Dissipated power Σ c_j |ξ̇_j|³, W.
    pub fn power_w(&self, velocity: &Vector4<f64>) -> f64 {
        (0..4)
            .map(|j| self.coefficients[j] * velocity[j].abs() * velocity[j] * velocity[j])
            .sum()
    }
}

/// Radiation memory states integrated with the motions: the hook through which Cummins'
/// equation (PHYSICS §6) enters the step. A state-space model ẋ_r = A_r x_r + B_r ξ̇,
/// μ = C_r x_r + D_r ξ̇ (F_rad = −A∞ ξ̈ − μ, the plant's inertia then holding M + A∞ and its
/// damping zero) integrated by the trapezoidal rule, the same implicit scheme as the motions,
/// gives
///     (I − ½Δt A_r) x_r,n+1 = (I + ½Δt A_r) x_r,n + ½Δt B_r (ξ̇_n + ξ̇_n+1),
///     μ_n+1 = μ_known + D_eff ξ̇_n+1,   D_eff = D_r + ½Δt C_r (I − ½Δt A_r)⁻¹ B_r,
/// with μ_known from x_r,n and ξ̇_n. D_eff is constant for a run and joins the damping in the
/// factored Newmark matrix; μ_known joins the step's known force; the states are advanced once
/// ξ̇_n+1 is known. So memory adds matrix–vector products per step, not Newton unknowns.
pub trait Memory {
    /// Whether the model has memory states (`false` lets the step skip every call).
    const ACTIVE: bool;
    /// D_eff: the part of μ_n+1 proportional to ξ̇_n+1, for the run's Δt, N·s/m.
    fn instantaneous_damping(&self) -> Matrix4<f64>;
    /// μ_known: the part of μ_n+1 fixed by the states at t_n and ξ̇_n, N.
    fn history_force(&self, velocity: &Vector4<f64>) -> Vector4<f64>;
    /// Advances the states from t_n to t_n+1 once ξ̇_n+1 is known.
    fn advance(&mut self, velocity: &Vector4<f64>, new_velocity: &Vector4<f64>);
    /// μ at the current time for the current velocity, N (the energy balance, the first step).
    fn force(&self, velocity: &Vector4<f64>) -> Vector4<f64>;
}

/// The constant-coefficient model of regular waves: no memory states.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoMemory;

impl Memory for NoMemory {
    const ACTIVE: bool = false;
    fn instantaneous_damping(&self) -> Matrix4<f64> {
        Matrix4::zeros()
    }
    fn history_force(&self, _velocity: &Vector4<f64>) -> Vector4<f64> {
        Vector4::zeros()
    }
    fn advance(&mut self, _velocity: &Vector4<f64>, _new_velocity: &Vector4<f64>) {}
    fn force(&self, _velocity: &Vector4<f64>) -> Vector4<f64> {
        Vector4::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::Model;
    use crate::dof::Dof;
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64;

    #[test]
    fn fixed_dofs_get_unit_inertia_and_nothing_else() {
        let system = CoupledSystem {
            model: Model::Sdof,
            omega_rad_s: 4.0,
            mass: DMatrix::from_element(1, 1, 0.0),
            added_mass: DMatrix::from_element(1, 1, 3.0),
            radiation_damping: DMatrix::from_element(1, 1, 0.5),
            additional_damping: DMatrix::zeros(1, 1),
            stiffness: DMatrix::from_element(1, 1, 70.0),
            excitation: DVector::from_element(1, Complex64::new(1.0, 2.0)),
            pressure_force: DVector::from_element(1, -0.02),
            air_compliance_m3_pa: 1e-7,
        };
        let plant = Plant::constant_coefficients(&system);
        let w = Dof::Piston.index();
        for i in 0..4 {
            for j in 0..4 {
                let inertia = if (i, j) == (w, w) {
                    3.0
                } else if i == j {
                    1.0
                } else {
                    0.0
                };
                assert_eq!(plant.inertia[(i, j)], inertia);
                assert_eq!(plant.damping[(i, j)], if (i, j) == (w, w) { 0.5 } else { 0.0 });
                assert_eq!(plant.stiffness[(i, j)], if (i, j) == (w, w) { 70.0 } else { 0.0 });
            }
            assert_eq!(plant.pressure_force[i], if i == w { -0.02 } else { 0.0 });
        }
        assert!(plant.compressible());
    }

    #[test]
    fn drag_is_an_equivalent_pressure_along_f_p() {
        // Generalized drag force −c|u|u ∂u/∂ξ̇ = c|u|u f_p / S_w = f_p · (c|u|u/S_w).
        let drag = WaterColumnDrag {
            coefficient_kg_m: 3.0,
            free_surface_area_m2: 0.2,
        };
        let u = drag.stroke_m_s(-0.1);
        assert!((u - 0.5).abs() < 1e-15);
        assert!((drag.equivalent_pressure_pa(u) - 3.0 * 0.25 / 0.2).abs() < 1e-12);
        assert!((drag.equivalent_pressure_pa(-u) + 3.0 * 0.25 / 0.2).abs() < 1e-12);
        assert!((drag.power_w(-u) - 3.0 * 0.125).abs() < 1e-15);
    }
}
