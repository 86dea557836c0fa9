//! What a table's hydrostatic stiffness assumes about the body's weight, as metadata keys
//! (docs/HYDRO_TABLE.md, "Hydrostatics basis"; the rule that uses them is
//! [`crate::case::checks::weight`]).
//!
//! The pitch stiffness about the origin of a floating body is
//! C(pitch, pitch) = ρ g ∫x² dS + ρ g ∇ z_B − m g z_G: the last term is the weight's, and a table
//! computed for one centre of gravity is wrong for another. A table states which it holds:
//!
//! ```text
//! # hydrostatics_gravity = included        (or: excluded — C is the buoyancy's alone)
//! # hydrostatics_mass_kg = 30.0            (with `included`: the m of −m g z_G)
//! # hydrostatics_centre_of_gravity_z_m = -0.1
//! # displacement_m3 = 0.03                 (∇ at rest, for the weight–buoyancy balance)
//! ```

use std::path::Path;

use crate::error::{Error, Number, Result};

/// Metadata key: `included` or `excluded`.
pub const GRAVITY_KEY: &str = "hydrostatics_gravity";
/// Metadata key: the mass of the weight term, kg.
pub const MASS_KEY: &str = "hydrostatics_mass_kg";
/// Metadata key: the centre of gravity's z of the weight term, m.
pub const CENTRE_OF_GRAVITY_Z_KEY: &str = "hydrostatics_centre_of_gravity_z_m";
/// Metadata key: the displaced volume at rest, m³.
pub const DISPLACEMENT_KEY: &str = "displacement_m3";

/// The weight term of C(pitch, pitch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GravityTerm {
    /// Not stated: C is used as given.
    Unstated,
    /// C holds the buoyancy's stiffness alone; the weight's −m g z_G is the case's to add.
    Excluded,
    /// C holds −m g z_G for this mass (kg) and centre of gravity z (m).
    Included {
        /// m, kg.
        mass_kg: f64,
        /// z_G, m (owc's axes: z up from the still water level).
        centre_of_gravity_z_m: f64,
    },
}

/// What the hydrostatic stiffness was computed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticsBasis {
    /// The weight term.
    pub gravity: GravityTerm,
    /// ∇ at rest, m³ (`None`: not stated).
    pub displacement_m3: Option<f64>,
}

impl HydrostaticsBasis {
    /// Nothing stated.
    pub const UNSTATED: HydrostaticsBasis = HydrostaticsBasis {
        gravity: GravityTerm::Unstated,
        displacement_m3: None,
    };

    /// The basis the metadata `notes` state (`origin` names the table in errors): a key with a
    /// value that is no number (or no `included`/`excluded`), `included` without its mass and
    /// centre of gravity, or those without `included`, are refused.
    pub fn from_notes(notes: &[(String, String)], origin: &Path) -> Result<HydrostaticsBasis> {
        let value = |key: &str| notes.iter().rev().find(|(k, _)| k == key).map(|(_, v)| v.trim());
        let number = |key: &str, positive: bool| -> Result<Option<f64>> {
            value(key)
                .map(|text| {
                    text.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && (!positive || *v > 0.0))
                        .ok_or_else(|| {
                            Error::invalid(
                                origin,
                                key,
                                format!(
                                    "must be a finite number{}, got `{}`",
                                    if positive { " > 0" } else { "" },
                                    text.chars().take(40).collect::<String>()
                                ),
                            )
                        })
                })
                .transpose()
        };
        let mass_kg = number(MASS_KEY, true)?;
        let centre_of_gravity_z_m = number(CENTRE_OF_GRAVITY_Z_KEY, false)?;
        let gravity = match value(GRAVITY_KEY) {
            None | Some("excluded") if mass_kg.is_some() || centre_of_gravity_z_m.is_some() => {
                return Err(Error::invalid(
                    origin,
                    GRAVITY_KEY,
                    format!(
                        "`{MASS_KEY}` and `{CENTRE_OF_GRAVITY_Z_KEY}` state the weight term of an `{GRAVITY_KEY} = included` table; give `included` with both, or neither"
                    ),
                ))
            }
            None => GravityTerm::Unstated,
            Some("excluded") => GravityTerm::Excluded,
            Some("included") => match (mass_kg, centre_of_gravity_z_m) {
                (Some(mass_kg), Some(centre_of_gravity_z_m)) => GravityTerm::Included {
                    mass_kg,
                    centre_of_gravity_z_m,
                },
                _ => {
                    return Err(Error::invalid(
                        origin,
                        GRAVITY_KEY,
                        format!(
                            "`included` needs the weight term it includes: `{MASS_KEY}` (kg) and `{CENTRE_OF_GRAVITY_Z_KEY}` (m)"
                        ),
                    ))
                }
            },
            Some(other) => {
                return Err(Error::invalid(
                    origin,
                    GRAVITY_KEY,
                    format!(
                        "`{}` is not a weight term; expected `included` or `excluded`",
                        other.chars().take(40).collect::<String>()
                    ),
                ))
            }
        };
        Ok(HydrostaticsBasis {
            gravity,
            displacement_m3: number(DISPLACEMENT_KEY, true)?,
        })
    }

    /// The metadata lines of this basis (for a table writer or a reader that knows it).
    pub fn notes(&self) -> Vec<(String, String)> {
        let mut notes = Vec::new();
        match self.gravity {
            GravityTerm::Unstated => {}
            GravityTerm::Excluded => notes.push((GRAVITY_KEY.to_string(), "excluded".to_string())),
            GravityTerm::Included {
                mass_kg,
                centre_of_gravity_z_m,
            } => {
                notes.push((GRAVITY_KEY.to_string(), "included".to_string()));
                notes.push((MASS_KEY.to_string(), format!("{mass_kg:?}")));
                notes.push((
                    CENTRE_OF_GRAVITY_Z_KEY.to_string(),
                    format!("{centre_of_gravity_z_m:?}"),
                ));
            }
        }
        if let Some(volume) = self.displacement_m3 {
            notes.push((DISPLACEMENT_KEY.to_string(), format!("{volume:?}")));
        }
        notes
    }

    /// Replaces the basis keys of `notes` by this basis's.
    pub fn write_into(&self, notes: &mut Vec<(String, String)>) {
        notes
            .retain(|(k, _)| ![GRAVITY_KEY, MASS_KEY, CENTRE_OF_GRAVITY_Z_KEY, DISPLACEMENT_KEY].contains(&k.as_str()));
        notes.extend(self.notes());
    }

    /// A short description for messages.
    pub fn describe_gravity(&self) -> String {
        match self.gravity {
            GravityTerm::Unstated => "unstated".into(),
            GravityTerm::Excluded => "excluded (buoyancy only)".into(),
            GravityTerm::Included {
                mass_kg,
                centre_of_gravity_z_m,
            } => format!(
                "included for m = {} kg, z_G = {} m",
                Number(mass_kg),
                Number(centre_of_gravity_z_m)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn notes(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
    }

    #[test]
    fn the_keys_round_trip_and_bad_values_are_named() {
        let basis = HydrostaticsBasis {
            gravity: GravityTerm::Included {
                mass_kg: 30.0,
                centre_of_gravity_z_m: -0.1,
            },
            displacement_m3: Some(0.03),
        };
        let back = HydrostaticsBasis::from_notes(&basis.notes(), Path::new("t.csv")).expect("its own notes parse");
        assert_eq!(back, basis);
        let unstated =
            HydrostaticsBasis::from_notes(&notes(&[("source", "x")]), Path::new("t.csv")).expect("no basis keys");
        assert_eq!(unstated, HydrostaticsBasis::UNSTATED);
        for (bad, text) in [
            (vec![(GRAVITY_KEY, "maybe")], "expected `included` or `excluded`"),
            (vec![(GRAVITY_KEY, "included")], "needs the weight term"),
            (vec![(MASS_KEY, "30")], "give `included` with both"),
            (vec![(DISPLACEMENT_KEY, "-1")], "finite number > 0"),
        ] {
            let e = HydrostaticsBasis::from_notes(&notes(&bad), Path::new("t.csv"))
                .expect_err("refused")
                .to_string();
            assert!(e.contains("t.csv") && e.contains(text), "{e}");
        }
    }
}
