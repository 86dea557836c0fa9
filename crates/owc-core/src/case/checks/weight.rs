//! Weight against the coefficients' hydrostatics (docs/CASE_FORMAT.md, "Weight and buoyancy"):
//! one rule for the weight term of the pitch stiffness and one for the weight–buoyancy balance.
//!
//! - **Weight term.** C(pitch, pitch) = ρ g ∫x² dS + ρ g ∇ z_B − m g z_G. A table that states
//!   `hydrostatics_gravity = excluded` holds the buoyancy's part alone: owc adds the case's
//!   −m g z_G (from `[body]`) and says so. One that states `included` with its m and z_G must
//!   agree with `[body]` on that term (m z_G within [`WEIGHT_TERM_TOLERANCE`]): otherwise it is
//!   refused with both numbers. A table that states nothing is used as given (noted). The case
//!   may state what its files do not, by the same keys in `[hydrodynamics]`; where both state
//!   it, they must agree. A section's stiffness is computed from `[body]`: consistent by
//!   construction.
//! - **Balance.** Where the displaced volume ∇ is known (the table's or the case's
//!   `displacement_m3`; a section's geometry), the mass must float there:
//!   |m − (ρ∇ + F_z/g)| ≤ [`MASS_BALANCE_TOLERANCE`] ρ∇, F_z the catenary lines' mean vertical
//!   force on the hull (negative: they pull it down), unless `body.allow_unbalanced_mass = true`.

use super::Checker;
use crate::case::file::{CaseFile, HydrodynamicsSection};
use crate::case::source::CoefficientSource;
use crate::device::Device;
use crate::dof::Dof;
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::hydro::weight::{
    GravityTerm, HydrostaticsBasis, CENTRE_OF_GRAVITY_Z_KEY, DISPLACEMENT_KEY, GRAVITY_KEY, MASS_KEY,
};
use crate::mooring::CatenaryMooring;

/// Largest difference between a table's weight term −m g z_G and the case's, relative to the
/// larger of |C(pitch, pitch)| and the table's |m g z_G|: a mass or z_G rounded in the case
/// (0.1 % moves the pitch natural frequency by 0.05 %), not a different centre of gravity.
pub const WEIGHT_TERM_TOLERANCE: f64 = 1e-3;
/// Largest difference between the mass and what floats at the stated displacement, relative
/// to ρ∇.
pub const MASS_BALANCE_TOLERANCE: f64 = 0.01;
/// The metadata key of the notes this stage writes (printed by `owc check`).
pub const NOTE_KEY: &str = "weight_term";

impl Checker<'_> {
    /// Applies the weight-term rule to the coefficients of `source` (adding −m g z_G where the
    /// table excludes it; the database's notes then say what it holds) and checks the balance.
    pub(crate) fn weight_and_buoyancy(
        &self,
        source: &mut CoefficientSource,
        file: &CaseFile,
        device: &Device,
        catenary: Option<&CatenaryMooring>,
        environment: &Environment,
    ) -> Result<()> {
        let body = &device.body;
        let [_, z_g] = body.centre_of_gravity_m;
        let allow_unbalanced = file
            .body
            .as_ref()
            .and_then(|b| b.allow_unbalanced_mass)
            .unwrap_or(false);
        let stated = self.stated_basis(&file.hydrodynamics)?;
        let (displacement_m3, displacement_origin) = match source {
            CoefficientSource::Section(model) => {
                if stated != HydrostaticsBasis::UNSTATED {
                    return Err(self.invalid(
                        &format!("hydrodynamics.{GRAVITY_KEY}"),
                        "belongs to coefficients read from files: a section's hydrostatics are computed from [body] and its geometry".into(),
                    ));
                }
                (Some(model.section.displaced_area().0 * model.width_m), None)
            }
            CoefficientSource::Table { path, database } | CoefficientSource::Bem { path, database, .. } => {
                let origin = path.clone();
                let from_file = HydrostaticsBasis::from_notes(&database.metadata.notes, &origin)?;
                let basis = self.merge(&from_file, &stated, &origin)?;
                self.apply_weight_term(database, &basis, body.mass_kg, z_g, environment, Some(&origin))?;
                (basis.displacement_m3, Some(origin))
            }
            CoefficientSource::Database(database) => {
                let from_data = HydrostaticsBasis::from_notes(&database.metadata.notes, self.path)?;
                let basis = self.merge(&from_data, &stated, self.path)?;
                self.apply_weight_term(database, &basis, body.mass_kg, z_g, environment, None)?;
                (basis.displacement_m3, None)
            }
        };
        let Some(volume) = displacement_m3 else {
            return Ok(());
        };
        let buoyant_mass = environment.water_density_kg_m3 * volume;
        let pull_n = catenary.map(|c| c.linearization.mean_force[1]).unwrap_or(0.0);
        let floating = buoyant_mass + pull_n / environment.gravity_m_s2;
        let excess = body.mass_kg - floating;
        if excess.abs() > MASS_BALANCE_TOLERANCE * buoyant_mass && !allow_unbalanced {
            let from = match &displacement_origin {
                Some(origin) => format!("`{DISPLACEMENT_KEY}` of {}", origin.display()),
                None if matches!(source, CoefficientSource::Section(_)) => {
                    "the section's displaced area × width".into()
                }
                None => format!("`hydrodynamics.{DISPLACEMENT_KEY}`"),
            };
            return Err(self.invalid(
                "body.mass_kg",
                format!(
                    "{} kg does not float at the displacement the coefficients assume: ρ∇ = {} kg ({} m³ from {from}){}, so the hull would float at rest with {} kg ({} % of ρ∇ {}, at most {} % allowed): make the mass the displaced one, or set `body.allow_unbalanced_mass = true` if the difference is held on purpose (e.g. by a taut line not modelled)",
                    Number(body.mass_kg),
                    Number::significant(buoyant_mass, 6),
                    Number::significant(volume, 6),
                    if pull_n != 0.0 {
                        format!(", the catenary lines' mean vertical force {} N", Number::significant(pull_n, 4))
                    } else {
                        String::new()
                    },
                    Number::significant(floating, 6),
                    Number::significant(100.0 * excess.abs() / buoyant_mass, 3),
                    if excess > 0.0 { "too heavy" } else { "too light" },
                    Number(100.0 * MASS_BALANCE_TOLERANCE)
                ),
            ));
        }
        Ok(())
    }

    /// The basis `[hydrodynamics]` states (fields named `hydrodynamics.<key>`).
    fn stated_basis(&self, hydro: &HydrodynamicsSection) -> Result<HydrostaticsBasis> {
        let mut notes = Vec::new();
        if let Some(gravity) = &hydro.hydrostatics_gravity {
            notes.push((GRAVITY_KEY.to_string(), gravity.clone()));
        }
        for (key, value) in [
            (MASS_KEY, hydro.hydrostatics_mass_kg),
            (CENTRE_OF_GRAVITY_Z_KEY, hydro.hydrostatics_centre_of_gravity_z_m),
            (DISPLACEMENT_KEY, hydro.displacement_m3),
        ] {
            if let Some(value) = value {
                notes.push((key.to_string(), format!("{value:?}")));
            }
        }
        HydrostaticsBasis::from_notes(&notes, self.path).map_err(|error| match error {
            Error::Invalid { file, field, rule } => Error::Invalid {
                file,
                field: format!("hydrodynamics.{field}"),
                rule,
            },
            other => other,
        })
    }

    /// The files' basis completed by the case's; where both state a part they must agree.
    fn merge(
        &self,
        from_file: &HydrostaticsBasis,
        stated: &HydrostaticsBasis,
        origin: &std::path::Path,
    ) -> Result<HydrostaticsBasis> {
        let gravity = match (from_file.gravity, stated.gravity) {
            (GravityTerm::Unstated, case) => case,
            (files, GravityTerm::Unstated) => files,
            (files, case) if same_gravity(&files, &case) => files,
            _ => {
                return Err(self.invalid(
                    &format!("hydrodynamics.{GRAVITY_KEY}"),
                    format!(
                        "the case states the weight term {}, but {} states {}: give it in one place",
                        stated.describe_gravity(),
                        origin.display(),
                        from_file.describe_gravity()
                    ),
                ))
            }
        };
        let displacement_m3 = match (from_file.displacement_m3, stated.displacement_m3) {
            (Some(a), Some(b)) if (a - b).abs() > 1e-9 * a.abs().max(b.abs()) => {
                return Err(self.invalid(
                    &format!("hydrodynamics.{DISPLACEMENT_KEY}"),
                    format!(
                        "{} m³ differs from the {} m³ that {} states: give it in one place",
                        Number(b),
                        Number(a),
                        origin.display()
                    ),
                ))
            }
            (a, b) => a.or(b),
        };
        Ok(HydrostaticsBasis {
            gravity,
            displacement_m3,
        })
    }

    /// The weight-term rule on one database (`origin`: its file, for messages).
    fn apply_weight_term(
        &self,
        database: &mut crate::hydro::HydroDatabase,
        basis: &HydrostaticsBasis,
        mass_kg: f64,
        z_g: f64,
        environment: &Environment,
        origin: Option<&std::path::Path>,
    ) -> Result<()> {
        let named = origin
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "the coefficients".into());
        let g = environment.gravity_m_s2;
        let case_term = -mass_kg * g * z_g;
        let Some(pitch) = database.dofs.iter().position(|&d| d == Dof::Pitch) else {
            basis.write_into(&mut database.metadata.notes);
            return Ok(());
        };
        let c_pitch = database.hydrostatic_stiffness[(pitch, pitch)];
        let note = match basis.gravity {
            GravityTerm::Unstated => format!(
                "{named} does not state the weight term its C(pitch, pitch) = {} N·m/rad holds (`{GRAVITY_KEY}`): used as given; the case's −m g z_G is {} N·m/rad (docs/CASE_FORMAT.md, \"Weight and buoyancy\")",
                Number::significant(c_pitch, 6),
                Number::significant(case_term, 6)
            ),
            GravityTerm::Excluded => {
                database.hydrostatic_stiffness[(pitch, pitch)] += case_term;
                format!(
                    "{named} holds the buoyancy's C(pitch, pitch) = {} N·m/rad alone (`{GRAVITY_KEY} = excluded`): the weight's −m g z_G = {} N·m/rad added for [body]'s m = {} kg, z_G = {} m, giving {} N·m/rad",
                    Number::significant(c_pitch, 6),
                    Number::significant(case_term, 6),
                    Number(mass_kg),
                    Number(z_g),
                    Number::significant(c_pitch + case_term, 6)
                )
            }
            GravityTerm::Included {
                mass_kg: table_mass,
                centre_of_gravity_z_m: table_z,
            } => {
                let table_term = -table_mass * g * table_z;
                let scale = c_pitch.abs().max(table_term.abs());
                if (case_term - table_term).abs() > WEIGHT_TERM_TOLERANCE * scale {
                    // The field that differs more, relatively.
                    let mass_change = (mass_kg / table_mass - 1.0).abs();
                    let height_change = (z_g - table_z).abs() / table_z.abs().max(z_g.abs()).max(f64::MIN_POSITIVE);
                    let field = if mass_change > height_change {
                        "body.mass_kg"
                    } else {
                        "body.centre_of_gravity_m[1]"
                    };
                    return Err(self.invalid(
                        field,
                        format!(
                            "{named}'s C(pitch, pitch) = {} N·m/rad includes the weight term −m g z_G = {} N·m/rad for m = {} kg, z_G = {} m, but [body] gives m = {} kg, z_G = {} m (−m g z_G = {} N·m/rad): the pitch stiffness would be off by {} N·m/rad ({} % of C(pitch, pitch); at most {} % allowed); make [body]'s mass and centre of gravity the table's, or use coefficients whose C is the buoyancy's alone (`{GRAVITY_KEY} = excluded`), to which owc adds the case's weight term",
                            Number::significant(c_pitch, 6),
                            Number::significant(table_term, 6),
                            Number::significant(table_mass, 6),
                            Number::significant(table_z, 6),
                            Number(mass_kg),
                            Number(z_g),
                            Number::significant(case_term, 6),
                            Number::significant(case_term - table_term, 4),
                            Number::significant(100.0 * (case_term - table_term).abs() / c_pitch.abs().max(f64::MIN_POSITIVE), 3),
                            Number(100.0 * WEIGHT_TERM_TOLERANCE)
                        ),
                    ));
                }
                format!(
                    "{named}'s C(pitch, pitch) includes the weight term −m g z_G = {} N·m/rad for m = {} kg, z_G = {} m, as [body] gives (`{GRAVITY_KEY} = included`)",
                    Number::significant(table_term, 6),
                    Number::significant(table_mass, 6),
                    Number::significant(table_z, 6)
                )
            }
        };
        // What the coefficients hold now: a converted table says so.
        let held = match basis.gravity {
            GravityTerm::Excluded => HydrostaticsBasis {
                gravity: GravityTerm::Included {
                    mass_kg,
                    centre_of_gravity_z_m: z_g,
                },
                ..*basis
            },
            _ => *basis,
        };
        held.write_into(&mut database.metadata.notes);
        database.metadata.notes.push((NOTE_KEY.to_string(), note));
        Ok(())
    }
}

/// The same weight term (or both `excluded`).
fn same_gravity(a: &GravityTerm, b: &GravityTerm) -> bool {
    match (a, b) {
        (GravityTerm::Excluded, GravityTerm::Excluded) => true,
        (
            GravityTerm::Included {
                mass_kg: m1,
                centre_of_gravity_z_m: z1,
            },
            GravityTerm::Included {
                mass_kg: m2,
                centre_of_gravity_z_m: z2,
            },
        ) => {
            (m1 - m2).abs() <= 1e-9 * m1.abs().max(m2.abs())
                && (z1 - z2).abs() <= 1e-9 * z1.abs().max(z2.abs()).max(1.0)
        }
        _ => false,
    }
}
