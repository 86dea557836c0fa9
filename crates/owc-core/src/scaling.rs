//! Froude scaling of a case and its coefficients (PHYSICS.md §11, "Scaling"; docs/SCALING.md):
//! a laboratory model becomes a prototype (λ > 1) or back (λ < 1) at equal ρ and g.
//!
//! Every quantity scales by the exponent its unit gives: a quantity of unit kg^a m^b s^c scales
//! as λ^(3a + b + c/2) ([`Unit::froude_exponent`](crate::scaling::Unit::froude_exponent)), because Froude similarity at equal ρ, g
//! scales lengths by λ, times by √λ and masses by λ³. The per-DOF units of the coefficients
//! follow from each DOF's coordinate (m for surge, heave and the piston, rad for pitch), so the
//! exponents of A, B, C, X and f_p come out of the same rule ([`generalized_force`](crate::scaling::generalized_force)).
//!
//! Atmospheric pressure, ρ, g, ρ_air and γ do not scale. Since p_atm is fixed, the chamber's
//! air compliance C_a = V0/(γ p_atm) scales as V0: Froude similarity needs C_a ∝ (volume
//! flux)/(pressure rate) = λ^2.5 / λ^0.5 = λ², so V0 must scale by λ² (Falcão & Henriques 2014),
//! not by the geometric λ³ ([`AirVolumeRule`](crate::scaling::AirVolumeRule)).
//!
//! The case is scaled as a TOML document: every key the scaler knows has its rule
//! ([`rule_for`](crate::scaling::rule_for)); a key it does not know is refused, so that a field added later is never
//! copied unscaled.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::case::{CheckedCase, CoefficientSource};
use crate::dof::Dof;
use crate::error::{Error, Number, Result};
use crate::hydro::weight::{GravityTerm, HydrostaticsBasis};
use crate::hydro::{table, HydroDatabase};

pub use crate::froude::{FileKind, Rule, Unit, KILOGRAM, METRE, NEWTON, ONE, PASCAL, PER_SECOND, SECOND};

/// The unit of a DOF's coordinate: m for surge, heave and the piston, rad for pitch.
pub fn coordinate(dof: Dof) -> Unit {
    if dof.is_rotation() {
        ONE
    } else {
        METRE
    }
}

/// The unit of the generalized force conjugate to a DOF (work = force × coordinate): N for a
/// translation or the piston, N·m for pitch.
pub fn generalized_force(dof: Dof) -> Unit {
    NEWTON.times(METRE).per(coordinate(dof))
}

/// Unit of A_ij: force_i / acceleration_j (kg, kg·m, kg·m²).
pub fn added_mass_unit(i: Dof, j: Dof) -> Unit {
    generalized_force(i).per(coordinate(j)).times(Unit::new(0.0, 0.0, 2.0))
}

/// Unit of B_ij: force_i / velocity_j (N·s/m, N·s, N·m·s/rad).
pub fn damping_unit(i: Dof, j: Dof) -> Unit {
    generalized_force(i).per(coordinate(j)).times(SECOND)
}

/// Unit of C_ij (hydrostatic or mooring): force_i / coordinate_j (N/m, N/rad, N·m/rad).
pub fn stiffness_unit(i: Dof, j: Dof) -> Unit {
    generalized_force(i).per(coordinate(j))
}

/// Unit of X_i: force_i per metre of wave amplitude (N/m, N·m/m).
pub fn excitation_unit(i: Dof) -> Unit {
    generalized_force(i).per(METRE)
}

/// Unit of f_p,i: force_i per pascal of chamber pressure (m², m³ for pitch).
pub fn pressure_force_unit(i: Dof) -> Unit {
    generalized_force(i).per(PASCAL)
}

/// How the mean air volume V0 scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AirVolumeRule {
    /// V0 by λ³: the geometrically similar chamber. Air compressibility is then relatively λ
    /// times stronger at λ > 1 (p_atm does not scale), so the results are not Froude-similar.
    Cube,
    /// V0 by λ²: the compressibility-similar chamber (Falcão & Henriques 2014). C_a ∝ λ², as
    /// Froude similarity asks, so every result scales exactly by its unit's exponent.
    #[default]
    Square,
}

impl AirVolumeRule {
    /// The exponent of V0.
    pub fn exponent(self) -> f64 {
        match self {
            AirVolumeRule::Cube => 3.0,
            AirVolumeRule::Square => 2.0,
        }
    }

    /// The name used on the command line and in headers.
    pub fn name(self) -> &'static str {
        match self {
            AirVolumeRule::Cube => "cube",
            AirVolumeRule::Square => "square",
        }
    }
}

/// λ must be finite and > 0.
pub fn check_factor(factor: f64) -> std::result::Result<f64, String> {
    if factor.is_finite() && factor > 0.0 {
        Ok(factor)
    } else {
        Err(format!(
            "the scale factor λ must be finite and > 0, got {}",
            Number(factor)
        ))
    }
}

/// λ^e of a unit.
fn factor_of(lambda: f64, unit: Unit) -> f64 {
    lambda.powf(unit.froude_exponent())
}

/// The database of the Froude-scaled device: every coefficient by the exponent of its per-DOF
/// unit, ω by λ^−½, the table's water depth by λ (ρ, g unchanged). Notes are kept as they are.
pub fn scale_database(database: &HydroDatabase, lambda: f64) -> HydroDatabase {
    let dofs = &database.dofs;
    let matrix = |m: &DMatrix<f64>, unit: fn(Dof, Dof) -> Unit| {
        DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
            m[(i, j)] * factor_of(lambda, unit(dofs[i], dofs[j]))
        })
    };
    let vector = |x: &nalgebra::DVector<Complex64>| {
        nalgebra::DVector::from_fn(x.len(), |i, _| x[i] * factor_of(lambda, excitation_unit(dofs[i])))
    };
    let frequency = factor_of(lambda, ONE.per(SECOND));
    let mut metadata = database.metadata.clone();
    metadata.water_depth_m = metadata.water_depth_m.map(|h| h * lambda);
    // The weight term and displacement the hydrostatics assume scale with the device (a basis
    // that does not parse is kept as it is: the case check refuses it by name).
    if let Ok(basis) = HydrostaticsBasis::from_notes(&metadata.notes, Path::new("")) {
        let scaled = HydrostaticsBasis {
            gravity: match basis.gravity {
                GravityTerm::Included {
                    mass_kg,
                    centre_of_gravity_z_m,
                } => GravityTerm::Included {
                    mass_kg: mass_kg * factor_of(lambda, KILOGRAM),
                    centre_of_gravity_z_m: centre_of_gravity_z_m * lambda,
                },
                other => other,
            },
            displacement_m3: basis.displacement_m3.map(|v| v * lambda.powi(3)),
        };
        if scaled != basis {
            scaled.write_into(&mut metadata.notes);
        }
    }
    HydroDatabase {
        dofs: dofs.clone(),
        omega_rad_s: database.omega_rad_s.iter().map(|w| w * frequency).collect(),
        added_mass: database.added_mass.iter().map(|a| matrix(a, added_mass_unit)).collect(),
        radiation_damping: database
            .radiation_damping
            .iter()
            .map(|b| matrix(b, damping_unit))
            .collect(),
        excitation: database.excitation.iter().map(vector).collect(),
        excitation_towards_negative_x: database
            .excitation_towards_negative_x
            .as_ref()
            .map(|x| x.iter().map(vector).collect()),
        hydrostatic_stiffness: matrix(&database.hydrostatic_stiffness, stiffness_unit),
        added_mass_infinite_frequency: database
            .added_mass_infinite_frequency
            .as_ref()
            .map(|a| matrix(a, added_mass_unit)),
        metadata,
    }
}

/// The built-in sections of a case, in the order of docs/CASE_FORMAT.md (the order they are
/// written); [`sections`] adds the registered wave inputs' after them.
pub const SECTIONS: [&str; 18] = [
    "case",
    "environment",
    "waves",
    "hydrodynamics",
    "hydrodynamics.two_wall",
    "hydrodynamics.polygons",
    "hydrodynamics.mesh",
    "body",
    "chamber",
    "pto",
    "solve",
    "time_domain",
    "sea_state",
    "power_matrix",
    "scatter",
    "limits",
    "validation",
    "validity",
];

/// Every section of a case the scaler knows, in the order it writes them: the built-in
/// [`SECTIONS`], then each registered wave input's ([`crate::case::wave_inputs`]).
pub fn sections() -> Vec<&'static str> {
    let mut sections = SECTIONS.to_vec();
    sections.extend(crate::case::wave_inputs::sections());
    sections
}

/// The keys of one `[[body.catenary]]` line and their units.
pub const CATENARY_RULES: &[(&str, Unit)] = &[
    ("line_length_m", METRE),
    // N/m = kg s⁻²: λ²
    ("submerged_weight_n_per_m", Unit::new(1.0, 0.0, -2.0)),
    ("fairlead_m", METRE),
    ("anchor_m", METRE),
    ("axial_stiffness_n", NEWTON),
];

/// Every key of the built-in sections the scaler knows, in the order it writes them, with its
/// rule; [`rules`] adds the registered wave inputs' after them.
pub const RULES: &[(&str, Rule)] = &[
    ("case.name", Rule::Unchanged),
    ("case.description", Rule::Unchanged),
    // ρ, g, ρ_air and p_atm are the same at every scale (Froude similarity at equal ρ, g; air
    // is air): p_atm not scaling is why compressibility does not scale.
    ("environment.water_depth_m", Rule::Scaled(METRE)),
    ("environment.water_density_kg_m3", Rule::Unchanged),
    ("environment.gravity_m_s2", Rule::Unchanged),
    ("environment.air_density_kg_m3", Rule::Unchanged),
    ("environment.atmospheric_pressure_pa", Rule::Unchanged),
    ("waves.height_m", Rule::Scaled(METRE)),
    ("waves.reference_width_m", Rule::Scaled(METRE)),
    ("waves.periods_s", Rule::Scaled(SECOND)),
    ("waves.omega_rad_s", Rule::Scaled(PER_SECOND)),
    ("waves.table_frequencies", Rule::Unchanged),
    // A direction: the same at every scale (Froude similarity keeps angles).
    ("waves.heading_deg", Rule::Unchanged),
    ("hydrodynamics.table", Rule::File(FileKind::HydroTable)),
    ("hydrodynamics.symmetry_tolerance", Rule::Unchanged),
    // The hygiene of the table: its band is a frequency; the handlings are words.
    ("hydrodynamics.frequency_range_rad_s", Rule::Scaled(PER_SECOND)),
    ("hydrodynamics.irregular_frequencies", Rule::Unchanged),
    ("hydrodynamics.repair", Rule::Unchanged),
    // BEM files (`files`) are refused by scale_case_files before any rule applies (convert them
    // to a table first); the rules say what the fields are.
    ("hydrodynamics.format", Rule::Unchanged),
    ("hydrodynamics.files", Rule::Unchanged),
    ("hydrodynamics.modes", Rule::Unchanged),
    ("hydrodynamics.reference_point_m", Rule::Scaled(METRE)),
    ("hydrodynamics.heading_deg", Rule::Unchanged),
    ("hydrodynamics.length_scale_m", Rule::Scaled(METRE)),
    ("hydrodynamics.iperout", Rule::Unchanged),
    ("hydrodynamics.rotational_modes", Rule::Unchanged),
    ("hydrodynamics.hydrostatic_stiffness", Rule::Unchanged),
    ("hydrodynamics.piston_mode", Rule::Unchanged),
    ("hydrodynamics.aqwa_tables", Rule::Unchanged),
    ("hydrodynamics.hydrostatics_gravity", Rule::Unchanged),
    ("hydrodynamics.hydrostatics_mass_kg", Rule::Scaled(KILOGRAM)),
    ("hydrodynamics.hydrostatics_centre_of_gravity_z_m", Rule::Scaled(METRE)),
    ("hydrodynamics.displacement_m3", Rule::Scaled(Unit::new(0.0, 3.0, 0.0))),
    ("hydrodynamics.lid_centre_x_m", Rule::Scaled(METRE)),
    ("hydrodynamics.width_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.chamber_width_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.front_wall_draft_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.front_wall_thickness_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.rear_wall_draft_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.rear_wall_thickness_m", Rule::Scaled(METRE)),
    ("hydrodynamics.two_wall.chamber_centre_x_m", Rule::Scaled(METRE)),
    ("hydrodynamics.polygons.pieces", Rule::Scaled(METRE)),
    ("hydrodynamics.polygons.chamber_free_surface_m", Rule::Scaled(METRE)),
    ("hydrodynamics.mesh.panels_per_wavelength", Rule::Unchanged),
    ("hydrodynamics.mesh.panels_per_feature", Rule::Unchanged),
    ("hydrodynamics.mesh.minimum_panels_per_edge", Rule::Unchanged),
    ("hydrodynamics.mesh.truncation_distance_m", Rule::Scaled(METRE)),
    ("hydrodynamics.mesh.richardson_extrapolation", Rule::Unchanged),
    ("body.mass_kg", Rule::Scaled(KILOGRAM)),
    ("body.centre_of_gravity_m", Rule::Scaled(METRE)),
    // kg·m²
    ("body.pitch_inertia_kg_m2", Rule::Scaled(Unit::new(1.0, 2.0, 0.0))),
    ("body.mooring_stiffness", Rule::MooringStiffness),
    ("body.additional_damping", Rule::BodyDamping),
    ("body.catenary", Rule::CatenaryLines),
    ("body.allow_unbalanced_mass", Rule::Unchanged),
    // Morison C_D is dimensionless (at equal Reynolds-independent C_D, as Froude scaling
    // assumes); its reference area scales by λ²; the pitch coefficient is N·m·s²/rad² = kg·m²:
    // a moment λ⁴ over an angular velocity squared λ^−1, λ⁵.
    ("body.surge_drag_coefficient", Rule::Unchanged),
    ("body.surge_drag_area_m2", Rule::Scaled(Unit::new(0.0, 2.0, 0.0))),
    ("body.heave_drag_coefficient", Rule::Unchanged),
    ("body.heave_drag_area_m2", Rule::Scaled(Unit::new(0.0, 2.0, 0.0))),
    (
        "body.pitch_drag_coefficient_n_m_s2",
        Rule::Scaled(Unit::new(1.0, 2.0, 0.0)),
    ),
    ("validity.maximum_pitch_rad", Rule::Unchanged),
    ("validity.maximum_relative_stroke_m", Rule::Scaled(METRE)),
    ("validity.maximum_heave_m", Rule::Scaled(METRE)),
    // S_w, m²
    ("chamber.free_surface_area_m2", Rule::Scaled(Unit::new(0.0, 2.0, 0.0))),
    ("chamber.centroid_x_m", Rule::Scaled(METRE)),
    ("chamber.air_volume_m3", Rule::AirVolume),
    ("chamber.water_depth_m", Rule::Scaled(METRE)),
    ("chamber.compressible", Rule::Unchanged),
    ("chamber.adiabatic_index", Rule::Unchanged),
    ("chamber.pressure_force_vector_m2", Rule::PressureForceVector),
    ("pto.type", Rule::Unchanged),
    // G = Q/p, m³ s⁻¹ Pa⁻¹ = m⁴ s kg⁻¹: λ^1.5
    ("pto.conductance_m3_s_pa", Rule::Scaled(Unit::new(-1.0, 4.0, 1.0))),
    ("pto.discharge_coefficient", Rule::Unchanged),
    ("pto.area_m2", Rule::Scaled(Unit::new(0.0, 2.0, 0.0))),
    // Turbines: Ψ = Δp/(ρ Ω² D²) and Φ = Q/(Ω D³) are kept with D ∝ λ and Ω ∝ λ^−½ (Froude);
    // the dimensionless curve is the same file.
    ("pto.rotor_diameter_m", Rule::Scaled(METRE)),
    ("pto.rotor_speed_rad_s", Rule::Scaled(PER_SECOND)),
    ("pto.curve_file", Rule::Unchanged),
    ("pto.relief_pressure_pa", Rule::Scaled(PASCAL)),
    (
        "pto.relief_valve_conductance_m3_s_pa",
        Rule::Scaled(Unit::new(-1.0, 4.0, 1.0)),
    ),
    ("pto.generator_efficiency", Rule::Unchanged),
    // η_gen(P_in/P_rated): a dimensionless curve of a load fraction, the same file at every
    // scale (P_rated and P_in both scale by λ^3.5).
    ("pto.generator_efficiency_file", Rule::Unchanged),
    // The rotor: I in kg m² (λ^5), Ω_max like Ω, a of T = a Ω^b by its exponent.
    ("pto.control", Rule::Unchanged),
    ("pto.rotor_inertia_kg_m2", Rule::Scaled(Unit::new(1.0, 2.0, 0.0))),
    ("pto.control_coefficient_n_m_s_b", Rule::ControlCoefficient),
    ("pto.control_exponent", Rule::Unchanged),
    ("pto.maximum_rotor_speed_rad_s", Rule::Scaled(PER_SECOND)),
    // W = kg m² s⁻³: λ^3.5
    ("pto.rated_power_w", Rule::Scaled(Unit::new(1.0, 2.0, -3.0))),
    ("solve.models", Rule::Unchanged),
    ("solve.frequency_domain", Rule::Unchanged),
    ("solve.time_domain", Rule::Unchanged),
    ("solve.describing_function_tolerance", Rule::Unchanged),
    ("solve.maximum_describing_function_iterations", Rule::Unchanged),
    ("solve.spectral_frequencies", Rule::Unchanged),
    ("solve.allow_energy_outside_band", Rule::Unchanged),
    ("time_domain.steps_per_period", Rule::Unchanged),
    ("time_domain.time_step_s", Rule::Scaled(SECOND)),
    ("time_domain.periods", Rule::Unchanged),
    ("time_domain.ramp_periods", Rule::Unchanged),
    ("time_domain.averaging_periods", Rule::Unchanged),
    ("time_domain.chamber_law", Rule::Unchanged),
    ("time_domain.newton_tolerance", Rule::Unchanged),
    ("time_domain.maximum_newton_iterations", Rule::Unchanged),
    ("time_domain.water_column_drag_coefficient", Rule::Unchanged),
    ("time_domain.time_series_periods_s", Rule::Scaled(SECOND)),
    ("time_domain.time_series_omega_rad_s", Rule::Scaled(PER_SECOND)),
    // Radiation memory and irregular runs: times scale by λ^½; the components' count and the
    // steps per peak period do not (the band scales by λ^−½, the repeat period by λ^½).
    ("time_domain.radiation", Rule::Unchanged),
    ("time_domain.radiation_damping_top_rad_s", Rule::Scaled(PER_SECOND)),
    ("time_domain.radiation_maximum_tail_fraction", Rule::Unchanged),
    ("time_domain.seeds", Rule::Unchanged),
    ("time_domain.seed", Rule::Unchanged),
    ("time_domain.realizations", Rule::Unchanged),
    ("time_domain.duration_s", Rule::Scaled(SECOND)),
    ("time_domain.transient_s", Rule::Scaled(SECOND)),
    ("time_domain.ramp_s", Rule::Scaled(SECOND)),
    ("time_domain.steps_per_peak_period", Rule::Unchanged),
    ("time_domain.component_count", Rule::Unchanged),
    ("time_domain.randomize_frequencies", Rule::Unchanged),
    ("time_domain.time_series_sea_states", Rule::Unchanged),
    ("sea_state.spectrum", Rule::Unchanged),
    ("sea_state.hm0_m", Rule::Scaled(METRE)),
    ("sea_state.tp_s", Rule::Scaled(SECOND)),
    ("sea_state.te_s", Rule::Scaled(SECOND)),
    // γ, and its default rule from Tp/√Hm0 (s m^−½, Froude-invariant), do not scale.
    ("sea_state.gamma", Rule::Unchanged),
    ("sea_state.spectrum_file", Rule::File(FileKind::Spectrum)),
    ("power_matrix.hm0_m", Rule::Scaled(METRE)),
    ("power_matrix.te_s", Rule::Scaled(SECOND)),
    ("power_matrix.spectrum", Rule::Unchanged),
    ("power_matrix.gamma", Rule::Unchanged),
    ("scatter.file", Rule::File(FileKind::Scatter)),
    // The scaled mesh has the same panel counts, the work the same steps.
    ("limits.maximum_memory_bytes", Rule::Unchanged),
    ("limits.maximum_panels_per_mesh", Rule::Unchanged),
    ("limits.maximum_time_steps", Rule::Unchanged),
    ("limits.maximum_sea_states", Rule::Unchanged),
    ("limits.maximum_spectral_points", Rule::Unchanged),
    ("limits.maximum_spectral_file_bytes", Rule::Unchanged),
    ("validation.file", Rule::MeasuredPoints),
    ("validation.source", Rule::Unchanged),
    ("validation.label", Rule::Unchanged),
];

/// Every key the scaler knows, in the order it writes them, with its rule: the built-in
/// [`RULES`], then each registered wave input's ([`crate::case::wave_inputs`]; `[record]`'s are
/// in `case/checks/record.rs`).
pub fn rules() -> Vec<(&'static str, Rule)> {
    let mut rules = RULES.to_vec();
    rules.extend(crate::case::wave_inputs::scaling_rules());
    rules
}

/// The rule of a dotted key, or `None` when the scaler does not know it.
pub fn rule_for(key: &str) -> Option<Rule> {
    rules().into_iter().find(|(k, _)| *k == key).map(|(_, rule)| rule)
}

/// How to scale a case document.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleOptions {
    /// λ, the prototype-to-model length ratio (> 0, finite).
    pub factor: f64,
    /// How V0 scales.
    pub air_volume: AirVolumeRule,
    /// The scaled table's path as the new case names it (relative to the new case).
    pub table_file: Option<String>,
    /// The scaled scatter CSV's path as the new case names it.
    pub scatter_file: Option<String>,
    /// The scaled spectrum CSV's path as the new case names it.
    pub spectrum_file: Option<String>,
}

/// The Froude-scaled copy of a case document (`origin` names the file in messages).
///
/// Refused, with the key named: a key or section the scaler does not know, a value of the wrong
/// kind for its rule (text where a number belongs), a file key whose new name is not given.
/// A section (`two_wall` or `polygons`) without `width_m` gets `width_m = λ` (its default 1 m
/// scaled), so that the scaled body's mass still matches its displaced volume.
pub fn scale_case_document(document: &toml::Table, origin: &Path, options: &ScaleOptions) -> Result<toml::Table> {
    check_factor(options.factor).map_err(|rule| Error::invalid(origin, "--factor", rule))?;
    let mut scaled = scale_table(document, "", origin, options)?;
    if let Some(toml::Value::Table(hydro)) = scaled.get_mut("hydrodynamics") {
        let is_section = hydro.contains_key("two_wall") || hydro.contains_key("polygons");
        if is_section && !hydro.contains_key("width_m") {
            hydro.insert("width_m".into(), toml::Value::Float(options.factor));
        }
    }
    Ok(scaled)
}

fn scale_table(table: &toml::Table, prefix: &str, origin: &Path, options: &ScaleOptions) -> Result<toml::Table> {
    let mut out = toml::Table::new();
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        let new = match value {
            toml::Value::Table(inner) if sections().contains(&path.as_str()) => {
                toml::Value::Table(scale_table(inner, &path, origin, options)?)
            }
            _ => {
                let rule = rule_for(&path).ok_or_else(|| {
                    Error::invalid(
                        origin,
                        path.clone(),
                        "`owc scale` does not know how this key scales; it refuses the case rather than copy the value unscaled (docs/SCALING.md)",
                    )
                })?;
                let rule = match rule {
                    Rule::ControlCoefficient => {
                        let exponent = match table.get("control_exponent") {
                            Some(toml::Value::Float(b)) => *b,
                            Some(toml::Value::Integer(b)) => *b as f64,
                            _ => 2.0,
                        };
                        Rule::Scaled(Unit::new(1.0, 2.0, exponent - 2.0))
                    }
                    other => other,
                };
                scale_value(value, rule, &path, origin, options)?
            }
        };
        out.insert(key.clone(), new);
    }
    Ok(out)
}

fn scale_value(
    value: &toml::Value,
    rule: Rule,
    path: &str,
    origin: &Path,
    options: &ScaleOptions,
) -> Result<toml::Value> {
    let lambda = options.factor;
    let by_dof = |unit: &dyn Fn(Dof, Dof) -> Unit, dofs: &[Dof], shape: &str| -> Result<toml::Value> {
        let toml::Value::Array(rows) = value else {
            return Err(wrong_kind(origin, path, shape));
        };
        let matrix = rows.iter().any(|r| r.is_array());
        let mut out = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let di = *dofs.get(i).ok_or_else(|| wrong_kind(origin, path, shape))?;
            if matrix {
                let toml::Value::Array(entries) = row else {
                    return Err(wrong_kind(origin, path, shape));
                };
                let mut new_row = Vec::with_capacity(entries.len());
                for (j, entry) in entries.iter().enumerate() {
                    let dj = *dofs.get(j).ok_or_else(|| wrong_kind(origin, path, shape))?;
                    new_row.push(multiply(entry, factor_of(lambda, unit(di, dj)), path, origin)?);
                }
                out.push(toml::Value::Array(new_row));
            } else {
                out.push(multiply(row, factor_of(lambda, unit(di, di)), path, origin)?);
            }
        }
        Ok(toml::Value::Array(out))
    };
    match rule {
        Rule::Unchanged => Ok(value.clone()),
        Rule::Scaled(unit) => multiply(value, factor_of(lambda, unit), path, origin),
        Rule::AirVolume => multiply(value, lambda.powf(options.air_volume.exponent()), path, origin),
        Rule::MooringStiffness => by_dof(
            &stiffness_unit,
            &[Dof::Surge, Dof::Heave, Dof::Pitch],
            "a 3×3 matrix of numbers",
        ),
        Rule::BodyDamping => by_dof(
            &damping_unit,
            &[Dof::Surge, Dof::Heave, Dof::Pitch],
            "a 3×3 matrix of numbers",
        ),
        Rule::PressureForceVector => by_dof(&|i, _| pressure_force_unit(i), &Dof::ALL, "a list of 4 numbers"),
        Rule::CatenaryLines => scale_catenary(value, path, origin, lambda),
        Rule::MeasuredPoints => Err(Error::invalid(
            origin,
            path,
            "`owc scale` does not rewrite measured points (their periods would scale by λ^½, their capture width ratios not at all): leave `[validation]` out of the case to scale it, and scale the points' periods yourself",
        )),
        Rule::ControlCoefficient => Err(Error::invalid(
            origin,
            path,
            "the control coefficient scales by its section's control_exponent (scale_table resolves it)",
        )),
        Rule::Refused(why) => Err(Error::invalid(origin, path, why)),
        Rule::File(kind) => {
            let given = match kind {
                FileKind::HydroTable => &options.table_file,
                FileKind::Scatter => &options.scatter_file,
                FileKind::Spectrum => &options.spectrum_file,
            };
            given.clone().map(toml::Value::String).ok_or_else(|| {
                Error::invalid(
                    origin,
                    path,
                    "the scaled copy of this file was not made, so the scaled case cannot refer to it",
                )
            })
        }
    }
}

/// `[[body.catenary]]`: every line's keys by [`CATENARY_RULES`]; an unknown key is refused.
fn scale_catenary(value: &toml::Value, path: &str, origin: &Path, lambda: f64) -> Result<toml::Value> {
    let toml::Value::Array(lines) = value else {
        return Err(wrong_kind(origin, path, "a list of `[[body.catenary]]` tables"));
    };
    let mut out = Vec::with_capacity(lines.len());
    for (k, line) in lines.iter().enumerate() {
        let toml::Value::Table(table) = line else {
            return Err(wrong_kind(origin, path, "a list of `[[body.catenary]]` tables"));
        };
        let mut scaled = toml::Table::new();
        for (key, entry) in table {
            let field = format!("{path}[{k}].{key}");
            let unit = CATENARY_RULES
                .iter()
                .find(|(name, _)| name == key)
                .map(|&(_, unit)| unit)
                .ok_or_else(|| {
                    Error::invalid(
                        origin,
                        field.clone(),
                        "`owc scale` does not know how this key scales; it refuses the case rather than copy the value unscaled (docs/SCALING.md)",
                    )
                })?;
            scaled.insert(key.clone(), multiply(entry, factor_of(lambda, unit), &field, origin)?);
        }
        out.push(toml::Value::Table(scaled));
    }
    Ok(toml::Value::Array(out))
}

fn wrong_kind(origin: &Path, path: &str, expected: &str) -> Error {
    Error::invalid(origin, path, format!("`owc scale` expects {expected} here"))
}

/// A number (integer or float) or a nested list of numbers, times `factor`.
fn multiply(value: &toml::Value, factor: f64, path: &str, origin: &Path) -> Result<toml::Value> {
    let scaled = |x: f64| {
        let product = x * factor;
        if product.is_finite() {
            Ok(toml::Value::Float(product))
        } else {
            Err(Error::invalid(
                origin,
                path,
                format!(
                    "{} scaled by λ (a factor {}) is not a finite 64-bit float: choose a smaller `--factor`",
                    Number(x),
                    Number::significant(factor, 4)
                ),
            ))
        }
    };
    match value {
        toml::Value::Float(x) => scaled(*x),
        toml::Value::Integer(n) => scaled(*n as f64),
        toml::Value::Array(items) => items
            .iter()
            .map(|item| multiply(item, factor, path, origin))
            .collect::<Result<Vec<_>>>()
            .map(toml::Value::Array),
        // A table of numbers by name (`{ heave = 12.0 }`): each entry scaled alike.
        toml::Value::Table(entries) => entries
            .iter()
            .map(|(key, item)| Ok((key.clone(), multiply(item, factor, path, origin)?)))
            .collect::<Result<toml::Table>>()
            .map(toml::Value::Table),
        _ => Err(wrong_kind(origin, path, "a number or a list of numbers")),
    }
}

/// The columns of a scatter CSV and their units.
pub const SCATTER_COLUMNS: &[(&str, Unit)] = &[
    ("hm0_m", METRE),
    ("te_s", SECOND),
    ("occurrence", ONE),
    ("hours_per_year", ONE),
];

/// The columns of a spectrum CSV and their units (S(f) in m²/Hz = m² s, S(ω) in m² s/rad).
pub const SPECTRUM_COLUMNS: &[(&str, Unit)] = &[
    ("frequency_hz", PER_SECOND),
    ("density_m2_hz", Unit::new(0.0, 2.0, 1.0)),
    ("omega_rad_s", PER_SECOND),
    ("density_m2_s_rad", Unit::new(0.0, 2.0, 1.0)),
];

/// A Froude-scaled copy of a small CSV file (a scatter diagram, a spectrum): `#` comment and
/// blank lines are kept; the first other line is the header, each of whose columns must be one
/// of `columns` (else refused, naming it); every data value is multiplied by its column's λ^e.
pub fn scale_csv(text: &str, origin: &Path, columns: &[(&str, Unit)], lambda: f64) -> Result<String> {
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    let mut factors: Option<Vec<f64>> = None;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        match &factors {
            None => {
                let mut found = Vec::with_capacity(fields.len());
                for name in &fields {
                    let unit = columns
                        .iter()
                        .find(|(c, _)| c == name)
                        .map(|&(_, unit)| unit)
                        .ok_or_else(|| {
                            Error::invalid(
                                origin,
                                format!("line {number}"),
                                format!(
                                    "`owc scale` does not know how the column `{}` scales (it knows {})",
                                    name.chars().take(40).collect::<String>(),
                                    columns.iter().map(|(c, _)| *c).collect::<Vec<_>>().join(", ")
                                ),
                            )
                        })?;
                    found.push(factor_of(lambda, unit));
                }
                out.push_str(&fields.join(","));
                factors = Some(found);
            }
            Some(factors) => {
                if fields.len() != factors.len() {
                    return Err(Error::invalid(
                        origin,
                        format!("line {number}"),
                        format!("expected {} fields, got {}", factors.len(), fields.len()),
                    ));
                }
                let mut row = Vec::with_capacity(fields.len());
                for (field, factor) in fields.iter().zip(factors) {
                    let x: f64 = field.parse().map_err(|_| {
                        Error::invalid(
                            origin,
                            format!("line {number}"),
                            format!("`{}` is not a number", field.chars().take(40).collect::<String>()),
                        )
                    })?;
                    let scaled = x * factor;
                    if !scaled.is_finite() {
                        return Err(Error::invalid(
                            origin,
                            format!("line {number}"),
                            format!(
                                "{} scaled by λ (a factor {}) is not a finite 64-bit float: choose a smaller `--factor`",
                                Number(x),
                                Number::significant(*factor, 4)
                            ),
                        ));
                    }
                    row.push(format!("{scaled:?}"));
                }
                out.push_str(&row.join(","));
            }
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes a scaled case document as TOML: `header` lines first (each prefixed `# `), then the
/// sections in the order of [`sections`] and their keys in the order of [`rules`].
pub fn format_case_document(document: &toml::Table, header: &[String]) -> String {
    let mut out = String::new();
    for line in header {
        if line.is_empty() {
            out.push_str("#\n");
        } else {
            out.push_str("# ");
            out.push_str(line);
            out.push('\n');
        }
    }
    let rules = rules();
    for section in sections() {
        let Some(table) = section_table(document, section) else {
            continue;
        };
        let leaves: Vec<(&str, &toml::Value)> = rules
            .iter()
            .filter_map(|(key, _)| {
                let (owner, leaf) = key.rsplit_once('.')?;
                (owner == section).then_some(leaf)
            })
            .filter_map(|leaf| table.get(leaf).map(|v| (leaf, v)))
            .filter(|(_, v)| !v.is_table())
            .collect();
        out.push('\n');
        out.push_str(&format!("[{section}]\n"));
        for (leaf, value) in leaves {
            out.push_str(&format!("{leaf} = {value}\n"));
        }
    }
    out
}

fn section_table<'a>(document: &'a toml::Table, section: &str) -> Option<&'a toml::Table> {
    let mut table = document;
    for part in section.split('.') {
        table = table.get(part)?.as_table()?;
    }
    Some(table)
}

/// One file of a scaled copy: where it goes and what it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScaledFile {
    /// Its final path.
    pub path: PathBuf,
    /// Its contents.
    pub text: String,
}

/// `<output stem>_<suffix>.csv` beside `output`: where the scaled table (`hydro`), scatter
/// (`scatter`) or spectrum (`spectrum`) of a scaled case goes.
pub fn sibling(output: &Path, suffix: &str) -> PathBuf {
    let stem = output.file_stem().unwrap_or_default().to_string_lossy();
    output.with_file_name(format!("{stem}_{suffix}.csv"))
}

/// Parses case text into a TOML document (a leading byte-order mark is dropped).
pub fn parse_case_document(text: &str, origin: &Path) -> Result<toml::Table> {
    toml::from_str(text.strip_prefix('\u{feff}').unwrap_or(text)).map_err(|e| Error::Parse {
        file: origin.to_path_buf(),
        message: e.to_string(),
    })
}

/// The files of the Froude-scaled copy of `case` (already checked as `checked`) written as
/// `output`: its table (scaled by [`scale_database`], a `froude_scaling` note added), its
/// scatter and spectrum CSVs (by [`scale_csv`]), each as a [`sibling`] of `output`, then the
/// case itself (by [`scale_case_document`] and [`format_case_document`]) pointing at them.
pub fn scale_case_files(
    checked: &CheckedCase,
    case: &Path,
    output: &Path,
    factor: f64,
    air_volume: AirVolumeRule,
) -> Result<Vec<ScaledFile>> {
    check_factor(factor).map_err(|rule| Error::invalid(case, "--factor", rule))?;
    if let CoefficientSource::Bem { format, path, .. } = &checked.source {
        return Err(Error::invalid(
            case,
            "hydrodynamics.files",
            format!(
                "scaling reads owc tables, not {} files ({}): convert them first (`owc convert {} --to owc --output TABLE.csv`) and name the table in `hydrodynamics.table`",
                format.name(),
                path.display(),
                case.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(case).map_err(|source| Error::Read {
        file: case.to_path_buf(),
        source,
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let document = parse_case_document(text, case)?;
    let mut options = ScaleOptions {
        factor,
        air_volume,
        table_file: None,
        scatter_file: None,
        spectrum_file: None,
    };
    let file_name = |path: &Path| path.file_name().unwrap_or_default().to_string_lossy().into_owned();
    let mut files = Vec::new();
    if let CoefficientSource::Table { path, database } = &checked.source {
        let mut scaled = scale_database(database, factor);
        scaled.metadata.notes.push((
            "froude_scaling".into(),
            format!(
                "owc scale --factor {} of {} (lengths λ, times √λ, masses λ³)",
                Number(factor),
                path.display()
            ),
        ));
        let path = sibling(output, "hydro");
        options.table_file = Some(file_name(&path));
        files.push(ScaledFile {
            path,
            text: table::format_table(&scaled),
        });
    }
    let case_directory = case.parent().unwrap_or(Path::new(""));
    for (section, key, kind) in [
        ("scatter", "file", FileKind::Scatter),
        ("sea_state", "spectrum_file", FileKind::Spectrum),
    ] {
        let Some(name) = document.get(section).and_then(|s| s.get(key)).and_then(|f| f.as_str()) else {
            continue;
        };
        let source = case_directory.join(name);
        let content = std::fs::read_to_string(&source).map_err(|e| {
            Error::invalid(
                case,
                format!("{section}.{key}"),
                format!("cannot read {}: {e}", source.display()),
            )
        })?;
        let (suffix, columns) = match kind {
            FileKind::Scatter => ("scatter", SCATTER_COLUMNS),
            _ => ("spectrum", SPECTRUM_COLUMNS),
        };
        let path = sibling(output, suffix);
        match kind {
            FileKind::Scatter => options.scatter_file = Some(file_name(&path)),
            _ => options.spectrum_file = Some(file_name(&path)),
        }
        files.push(ScaledFile {
            path,
            text: scale_csv(&content, &source, columns, factor)?,
        });
    }
    let scaled = scale_case_document(&document, case, &options)?;
    files.push(ScaledFile {
        path: output.to_path_buf(),
        text: format_case_document(&scaled, &header(case, text, factor, air_volume)),
    });
    Ok(files)
}

/// What a user of a scaled case should know about it (`scaled` is the scaled case, checked): the
/// nonlinear isentropic chamber is not Froude-similar at fixed p_atm, and an air volume below
/// S_w·H (the water column sweeping a wave height) leaves the nonlinear chamber no physical state.
pub fn notes(scaled: &CheckedCase, air_volume: AirVolumeRule) -> Vec<String> {
    let chamber = &scaled.device.chamber;
    let mut notes = Vec::new();
    let isentropic = chamber.compressible
        && scaled
            .time_domain
            .is_some_and(|options| options.chamber_law == crate::time_domain::ChamberLaw::Isentropic);
    if isentropic {
        notes.push(
            "the time domain's isentropic chamber is not Froude-similar (p/p_atm grows like λ): its results will not scale exactly; the linearized law's do (docs/SCALING.md)"
                .into(),
        );
    }
    let swept = chamber.free_surface_area_m2 * scaled.wave_height_m;
    if chamber.compressible && chamber.air_volume_m3 < swept {
        notes.push(format!(
            "the air volume V0 = {} m³ (rule `{}`) is below S_w·H = {} m³: a nonlinear chamber could be filled by the water column{}",
            Number::significant(chamber.air_volume_m3, 6),
            air_volume.name(),
            Number::significant(swept, 6),
            if air_volume == AirVolumeRule::Square {
                "; `--air-volume cube` gives the geometric chamber"
            } else {
                ""
            }
        ));
    }
    notes
}

/// The header of a scaled case: where it came from, then the original's leading comments.
fn header(case: &Path, text: &str, factor: f64, rule: AirVolumeRule) -> Vec<String> {
    let power = if rule == AirVolumeRule::Square { "²" } else { "³" };
    let mut lines = vec![
        format!(
            "Generated by `owc scale` from {} with λ = {} (Froude similarity at equal ρ, g;",
            case.display(),
            Number(factor)
        ),
        format!(
            "PHYSICS §11, docs/SCALING.md): lengths ×λ, times ×√λ, masses ×λ³, power ×λ^3.5; air volume rule `{}` (V0 ×λ{power}).",
            rule.name()
        ),
        match rule {
            AirVolumeRule::Square => {
                "V0 is compressibility-similar, not the geometric chamber volume (that would be ×λ³).".into()
            }
            AirVolumeRule::Cube => {
                "V0 is the geometric chamber volume: the air spring is not Froude-similar (p_atm does not scale).".into()
            }
        },
    ];
    let original: Vec<&str> = text
        .lines()
        .take_while(|l| l.trim_start().starts_with('#') || l.trim().is_empty())
        .filter(|l| l.trim_start().starts_with('#'))
        .collect();
    if !original.is_empty() {
        lines.push(String::new());
        lines.push("The original's header (its numbers are at the original's scale):".into());
        for line in original {
            lines.push(format!("|{}", line.trim_start().trim_start_matches('#')));
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_dof_exponents_follow_the_units() {
        use Dof::*;
        let e = |u: Unit| u.froude_exponent();
        assert_eq!(e(added_mass_unit(Heave, Heave)), 3.0);
        assert_eq!(e(added_mass_unit(Surge, Pitch)), 4.0);
        assert_eq!(e(added_mass_unit(Pitch, Pitch)), 5.0);
        assert_eq!(e(damping_unit(Piston, Heave)), 2.5);
        assert_eq!(e(damping_unit(Pitch, Surge)), 3.5);
        assert_eq!(e(damping_unit(Pitch, Pitch)), 4.5);
        assert_eq!(e(excitation_unit(Piston)), 2.0);
        assert_eq!(e(excitation_unit(Pitch)), 3.0);
        assert_eq!(e(stiffness_unit(Heave, Heave)), 2.0);
        assert_eq!(e(stiffness_unit(Heave, Pitch)), 3.0);
        assert_eq!(e(stiffness_unit(Pitch, Pitch)), 4.0);
        assert_eq!(e(pressure_force_unit(Heave)), 2.0);
        assert_eq!(e(pressure_force_unit(Pitch)), 3.0);
        assert_eq!(e(NEWTON), 3.0);
        assert_eq!(e(PASCAL), 1.0);
        // power W = kg m² s⁻³
        assert_eq!(e(Unit::new(1.0, 2.0, -3.0)), 3.5);
        assert_eq!(e(Unit::new(-1.0, 4.0, 1.0)), 1.5);
    }

    #[test]
    fn every_rule_belongs_to_a_known_section() {
        let sections = sections();
        for (key, _) in rules() {
            let (section, _) = key.rsplit_once('.').expect("dotted");
            assert!(sections.contains(&section), "{key}");
        }
    }

    #[test]
    fn an_unknown_key_is_refused_by_name() {
        let document: toml::Table = toml::from_str("[body]\nmass_kg = 1.0\nspring_n_m = 3.0\n").expect("toml");
        let options = ScaleOptions {
            factor: 2.0,
            air_volume: AirVolumeRule::Square,
            table_file: None,
            scatter_file: None,
            spectrum_file: None,
        };
        let error = scale_case_document(&document, Path::new("c.toml"), &options)
            .expect_err("unknown key")
            .to_string();
        assert!(error.contains("body.spring_n_m"), "{error}");
        let document: toml::Table = toml::from_str("[turbine]\nmass_kg = 1.0\n").expect("toml");
        let error = scale_case_document(&document, Path::new("c.toml"), &options)
            .expect_err("unknown section")
            .to_string();
        assert!(error.contains("`turbine`"), "{error}");
    }
}
