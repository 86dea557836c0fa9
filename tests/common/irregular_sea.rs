//! A full-scale floating OWC with frequency-INDEPENDENT coefficients (the irregular-sea tests and
//! the time-domain benchmark): M, A, B, C, X and f_p do not depend on ω, so the
//! constant-coefficient plant is the exact model at every frequency and no memory is needed.
//! Surge–pitch and heave–piston are coupled; the hull's chamber roof takes +S_w p in heave, the
//! water column −S_w p (stroke u = ξw − ξh).
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Vector4};
use num_complex::Complex64;
use owc_core::time_domain::TimeDomainInputs;
use owc_core::{CoupledSystem, Model, PowerTakeOff};

/// Inner free-surface area S_w, m².
pub const FREE_SURFACE_AREA_M2: f64 = 100.0;
/// Mean air volume V0, m³.
pub const AIR_VOLUME_M3: f64 = 1000.0;
/// γ of air.
pub const ADIABATIC_INDEX: f64 = 1.4;
/// p_atm, Pa.
pub const ATMOSPHERIC_PRESSURE_PA: f64 = 101_325.0;
/// A linear turbine whose pneumatic damping S_w²/G (5e5 N s/m) is of the order of the
/// column's radiation damping, m³ s⁻¹ Pa⁻¹.
pub const CONDUCTANCE_M3_S_PA: f64 = 0.02;

/// The coupled system at frequency ω (rad/s): the same matrices at every ω.
pub fn system(omega_rad_s: f64) -> CoupledSystem {
    let mass = DMatrix::from_row_slice(
        4,
        4,
        &[
            2.0e6, 0.0, 0.0, 0.0, //
            0.0, 2.0e6, 0.0, 0.0, //
            0.0, 0.0, 2.0e8, 0.0, //
            0.0, 0.0, 0.0, 0.0,
        ],
    );
    let added_mass = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0e6, 0.0, 5.0e6, 0.0, //
            0.0, 1.5e6, 0.0, 8.0e5, //
            5.0e6, 0.0, 1.5e8, 0.0, //
            0.0, 8.0e5, 0.0, 1.2e6,
        ],
    );
    let radiation_damping = DMatrix::from_row_slice(
        4,
        4,
        &[
            2.0e5, 0.0, 5.0e5, 0.0, //
            0.0, 3.0e5, 0.0, 1.0e5, //
            5.0e5, 0.0, 3.0e7, 0.0, //
            0.0, 1.0e5, 0.0, 2.5e5,
        ],
    );
    let stiffness = DMatrix::from_diagonal(&DVector::from_vec(vec![5.0e4, 2.0e6, 1.0e9, 1.0e6]));
    let x = excitation_per_amplitude();
    CoupledSystem {
        model: Model::Mdof,
        omega_rad_s,
        mass,
        added_mass,
        radiation_damping,
        additional_damping: DMatrix::zeros(4, 4),
        stiffness,
        excitation: DVector::from_iterator(4, x.iter().copied()),
        pressure_force: DVector::from_vec(vec![0.0, FREE_SURFACE_AREA_M2, 0.0, -FREE_SURFACE_AREA_M2]),
        air_compliance_m3_pa: AIR_VOLUME_M3 / (ADIABATIC_INDEX * ATMOSPHERIC_PRESSURE_PA),
    }
}

/// X on the canonical DOFs, N/m (N·m/m for pitch): the same at every ω.
pub fn excitation_per_amplitude() -> Vector4<Complex64> {
    Vector4::new(
        Complex64::new(0.0, 4.0e5),
        Complex64::new(1.5e6, 2.0e5),
        Complex64::new(0.0, -3.0e6),
        Complex64::new(8.0e5, -1.0e5),
    )
}

/// The physical inputs with a power take-off (wave amplitude unused by irregular runs).
pub fn inputs(power_take_off: PowerTakeOff) -> TimeDomainInputs {
    TimeDomainInputs {
        wave_amplitude_m: 1.0,
        power_take_off,
        air_volume_m3: AIR_VOLUME_M3,
        adiabatic_index: ADIABATIC_INDEX,
        atmospheric_pressure_pa: ATMOSPHERIC_PRESSURE_PA,
        air_density_kg_m3: 1.225,
        water_density_kg_m3: 1025.0,
        gravity_m_s2: 9.81,
        free_surface_area_m2: FREE_SURFACE_AREA_M2,
        hull_drag: [0.0; 3],
    }
}

/// The linear turbine.
pub fn turbine() -> PowerTakeOff {
    PowerTakeOff::LinearTurbine {
        conductance_m3_s_pa: CONDUCTANCE_M3_S_PA,
    }
}

/// An orifice of 2.5 m² (C_d = 0.6).
pub fn orifice() -> PowerTakeOff {
    PowerTakeOff::Orifice {
        discharge_coefficient: 0.6,
        area_m2: 2.5,
    }
}
