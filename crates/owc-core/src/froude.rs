//! The vocabulary of Froude scaling (PHYSICS.md §11, docs/SCALING.md): units kg^a m^b s^c
//! ([`Unit`]) and what a case key does under scaling ([`Rule`]). A leaf: [`crate::scaling`]
//! applies the rules, and a wave input registered as a case section of its own
//! ([`crate::case::wave_inputs`]) declares its keys' rules beside its check, in these words.

/// A physical unit kg^a m^b s^c (radians are dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Exponent of the kilogram.
    pub kg: f64,
    /// Exponent of the metre.
    pub m: f64,
    /// Exponent of the second.
    pub s: f64,
}

impl Unit {
    /// kg^a m^b s^c.
    pub const fn new(kg: f64, m: f64, s: f64) -> Unit {
        Unit { kg, m, s }
    }

    /// The Froude exponent e of the unit: the quantity scales by λ^e, e = 3a + b + c/2.
    pub fn froude_exponent(self) -> f64 {
        3.0 * self.kg + self.m + 0.5 * self.s
    }

    /// The product of two units.
    pub fn times(self, other: Unit) -> Unit {
        Unit::new(self.kg + other.kg, self.m + other.m, self.s + other.s)
    }

    /// The quotient of two units.
    pub fn per(self, other: Unit) -> Unit {
        Unit::new(self.kg - other.kg, self.m - other.m, self.s - other.s)
    }
}

/// Dimensionless (also rad).
pub const ONE: Unit = Unit::new(0.0, 0.0, 0.0);
/// m.
pub const METRE: Unit = Unit::new(0.0, 1.0, 0.0);
/// s.
pub const SECOND: Unit = Unit::new(0.0, 0.0, 1.0);
/// kg.
pub const KILOGRAM: Unit = Unit::new(1.0, 0.0, 0.0);
/// N = kg m s⁻².
pub const NEWTON: Unit = Unit::new(1.0, 1.0, -2.0);
/// Pa = N/m².
pub const PASCAL: Unit = Unit::new(1.0, -1.0, -2.0);
/// s⁻¹ (rad/s).
pub const PER_SECOND: Unit = Unit::new(0.0, 0.0, -1.0);

/// What a case key does under scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// A number, or a (nested) list of numbers, of this unit.
    Scaled(Unit),
    /// Unchanged: text, flags, counts, dimensionless numbers and the unscaled constants.
    Unchanged,
    /// The mean air volume V0, by the [`AirVolumeRule`](crate::scaling::AirVolumeRule).
    AirVolume,
    /// The 3×3 mooring stiffness on (surge, heave, pitch), by [`stiffness_unit`](crate::scaling::stiffness_unit) per entry.
    MooringStiffness,
    /// `body.additional_damping`: a 3×3 damping on (surge, heave, pitch), by entry.
    BodyDamping,
    /// f_p on (surge, heave, pitch, piston), by [`pressure_force_unit`](crate::scaling::pressure_force_unit) per entry.
    PressureForceVector,
    /// A file the scaler rewrites beside the new case.
    File(FileKind),
    /// `[[body.catenary]]`: a list of lines, each key by [`CATENARY_RULES`](crate::scaling::CATENARY_RULES).
    CatenaryLines,
    /// `validation.file`: measured points, which the scaler does not rewrite (refused).
    MeasuredPoints,
    /// A key the scaler refuses to rewrite, with the reason it gives (a wave input's measured
    /// series: `record.file`, whose times would scale by λ^½ and elevations by λ).
    Refused(&'static str),
    /// `pto.control_coefficient_n_m_s_b`: a of T = a Ω^b, N m (s/rad)^b = kg m² s^(b−2), by
    /// the section's `control_exponent` b (default 2): λ^(5 + (b−2)/2) under Froude.
    ControlCoefficient,
}

/// The files a case refers to that `owc scale` rewrites.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// `hydrodynamics.table`: the coefficient table.
    HydroTable,
    /// `scatter.file`: a CSV of `hm0_m, te_s, occurrence|hours_per_year`.
    Scatter,
    /// `sea_state.spectrum_file`: a CSV spectrum.
    Spectrum,
}
