//! Checks of the device: `[body]` (with its `[[body.catenary]]` lines, linearized into the
//! mooring stiffness), `[chamber]` (against the coefficients' piston stiffness) and `[pto]`.

use nalgebra::{Matrix3, Vector4};

use super::Checker;
use crate::case::file::{BodySection, CaseFile, ChamberSection, PtoSection};
use crate::device::{Body, Chamber, Device, PowerTakeOff};
use crate::environment::{self, Environment};
use crate::error::{Number, Result};
use crate::mooring::{self, CatenaryLine, CatenaryMooring, MooringError};
use crate::section::Section;

/// Largest relative asymmetry max |K_ij − K_ji| / max |K| of the catenary stiffness accepted:
/// K is symmetric by construction (mooring module), so anything beyond rounding is a failure.
pub const CATENARY_SYMMETRY_TOLERANCE: f64 = 1e-9;

impl Checker<'_> {
    /// The device of `[body]`, `[chamber]` and `[pto]`, and the `[[body.catenary]]` lines, whose
    /// linearized stiffness is added to the body's mooring stiffness. `section` is the hull's
    /// geometry when the coefficients come from the section solver; `piston_stiffness` the
    /// coefficients' piston hydrostatic stiffness (N/m).
    pub(crate) fn device(
        &self,
        file: &CaseFile,
        env: &Environment,
        section: Option<&Section>,
        piston_stiffness: Option<f64>,
    ) -> Result<(Device, Option<CatenaryMooring>)> {
        let mut body = self.body(&file.body, env, section)?;
        let catenary = self.catenary(&file.body, env)?;
        if let Some(lines) = &catenary {
            body.mooring_stiffness += lines.linearization.stiffness;
        }
        let chamber = self.chamber(file.chamber.as_ref(), env, piston_stiffness)?;
        let power_take_off = self.power_take_off(file.pto.as_ref())?;
        let device = Device {
            body,
            chamber,
            power_take_off,
        };
        Ok((device, catenary))
    }

    /// The hull. Its centre of gravity must lie above the seabed, and inside the section's
    /// bounding box when the geometry is known.
    pub(crate) fn body(&self, body: &BodySection, env: &Environment, section: Option<&Section>) -> Result<Body> {
        let [x_g, z_g] = self.array::<2>("body.centre_of_gravity_m", &body.centre_of_gravity_m, "[x_G, z_G] (m)")?;
        if z_g <= -env.water_depth_m {
            return Err(self.invalid(
                "body.centre_of_gravity_m[1]",
                format!(
                    "z_G = {} m lies at or below the seabed z = −{} m",
                    Number(z_g),
                    Number(env.water_depth_m)
                ),
            ));
        }
        if let Some(section) = section {
            let (x_min, x_max) = section.x_range();
            let zs = section.pieces.iter().flatten().map(|v| v[1]);
            let (z_min, z_max) = (
                zs.clone().fold(f64::INFINITY, f64::min),
                zs.fold(f64::NEG_INFINITY, f64::max),
            );
            if !(x_min..=x_max).contains(&x_g) || !(z_min..=z_max).contains(&z_g) {
                return Err(self.invalid(
                    "body.centre_of_gravity_m",
                    format!(
                        "({}, {}) m lies outside the hull, whose pieces span x ∈ [{}, {}] m, z ∈ [{}, {}] m",
                        Number(x_g),
                        Number(z_g),
                        Number(x_min),
                        Number(x_max),
                        Number(z_min),
                        Number(z_max)
                    ),
                ));
            }
        }
        let mooring_stiffness = match &body.mooring_stiffness {
            None => Matrix3::zeros(),
            Some(rows) => {
                let field = "body.mooring_stiffness";
                if rows.len() != 3 {
                    return Err(self.invalid(
                        field,
                        format!(
                            "must be a 3×3 matrix on (surge, heave, pitch): 3 rows, got {}",
                            rows.len()
                        ),
                    ));
                }
                let mut m = Matrix3::zeros();
                for (i, row) in rows.iter().enumerate() {
                    let row = self.array::<3>(&format!("{field}[{i}]"), row, "(a row of the 3×3 matrix, SI)")?;
                    for (j, v) in row.into_iter().enumerate() {
                        m[(i, j)] = v;
                    }
                }
                if let Some(i) = (0..3).find(|&i| m[(i, i)] < 0.0) {
                    return Err(self.invalid(
                        &format!("{field}[{i}][{i}]"),
                        format!("diagonal entries must be ≥ 0, got {}", Number(m[(i, i)])),
                    ));
                }
                m
            }
        };
        Ok(Body {
            mass_kg: self.positive("body.mass_kg", body.mass_kg, "kg")?,
            centre_of_gravity_m: [x_g, z_g],
            pitch_inertia_kg_m2: self.positive("body.pitch_inertia_kg_m2", body.pitch_inertia_kg_m2, "kg·m²")?,
            mooring_stiffness,
        })
    }

    /// The catenary lines of `[[body.catenary]]`, checked, and their linearization about the
    /// mean position (`None` without lines).
    pub(crate) fn catenary(&self, body: &BodySection, env: &Environment) -> Result<Option<CatenaryMooring>> {
        let Some(sections) = &body.catenary else {
            return Ok(None);
        };
        if sections.is_empty() {
            return Err(self.invalid(
                "body.catenary",
                "the list of lines is empty (leave `[[body.catenary]]` out for no lines)".into(),
            ));
        }
        let depth = env.water_depth_m;
        let mut lines = Vec::with_capacity(sections.len());
        for (k, section) in sections.iter().enumerate() {
            let field = |name: &str| format!("body.catenary[{k}].{name}");
            let line_length_m = self.positive(&field("line_length_m"), section.line_length_m, "m")?;
            let submerged_weight_n_per_m = self.positive(
                &field("submerged_weight_n_per_m"),
                section.submerged_weight_n_per_m,
                "N/m (weight in water; a buoyant line is not a catenary)",
            )?;
            let axial_stiffness_n = section
                .axial_stiffness_n
                .map(|ea| self.positive(&field("axial_stiffness_n"), ea, "N"))
                .transpose()?;
            let fairlead_m = self.array::<2>(&field("fairlead_m"), &section.fairlead_m, "[x, z] (m)")?;
            let anchor_m = self.array::<2>(&field("anchor_m"), &section.anchor_m, "[x, z] (m)")?;
            if fairlead_m[1] > 0.0 || fairlead_m[1] <= -depth {
                return Err(self.invalid(
                    &format!("{}[1]", field("fairlead_m")),
                    format!(
                        "z = {} m must lie in (−h, 0] = (−{}, 0] m: the line's submerged weight holds along its whole length only below the still water level",
                        Number(fairlead_m[1]),
                        Number(depth)
                    ),
                ));
            }
            if anchor_m[1] > 0.0 || anchor_m[1] < -depth {
                return Err(self.invalid(
                    &format!("{}[1]", field("anchor_m")),
                    format!(
                        "z = {} m must lie in [−h, 0] = [−{}, 0] m: on or above the seabed, in the water",
                        Number(anchor_m[1]),
                        Number(depth)
                    ),
                ));
            }
            lines.push(CatenaryLine {
                line_length_m,
                submerged_weight_n_per_m,
                axial_stiffness_n,
                fairlead_m,
                anchor_m,
            });
        }
        let linearization = mooring::linearize(&lines, -depth).map_err(|error| {
            let field = match &error {
                MooringError::Unreachable { line, .. }
                | MooringError::BelowSeabed { line, .. }
                | MooringError::Vertical { line }
                | MooringError::TooShortToBalance { line }
                | MooringError::NotConverged { line, .. } => format!("body.catenary[{line}]"),
                MooringError::OneSided { .. } | MooringError::NoCommonReach => "body.catenary".into(),
            };
            self.invalid(&field, error.to_string())
        })?;
        let stiffness = &linearization.stiffness;
        let asymmetry = (stiffness - stiffness.transpose()).abs().max();
        if asymmetry > CATENARY_SYMMETRY_TOLERANCE * stiffness.abs().max() {
            return Err(self.invalid(
                "body.catenary",
                format!(
                    "the lines' linearized stiffness is not symmetric (max |K_ij − K_ji| = {}, of max |K| = {}): a conservative mooring gives a symmetric K, so the solve has failed",
                    Number::significant(asymmetry, 3),
                    Number::significant(stiffness.abs().max(), 6)
                ),
            ));
        }
        Ok(Some(CatenaryMooring { lines, linearization }))
    }

    /// The chamber; `piston_stiffness` is the coefficient source's piston hydrostatic stiffness
    /// (N/m), which must equal ρ g S_w.
    pub(crate) fn chamber(
        &self,
        chamber: Option<&ChamberSection>,
        env: &Environment,
        piston_stiffness: Option<f64>,
    ) -> Result<Chamber> {
        let Some(chamber) = chamber else {
            return Err(self.invalid(
                "chamber",
                "missing: a run needs the air chamber (`[chamber]`, docs/CASE_FORMAT.md)".into(),
            ));
        };
        let free_surface_area_m2 = self.positive("chamber.free_surface_area_m2", chamber.free_surface_area_m2, "m²")?;
        let centroid_x_m = self.finite("chamber.centroid_x_m", chamber.centroid_x_m.unwrap_or(0.0), "m")?;
        let compressible = chamber.compressible.unwrap_or(true);
        let air_volume_m3 = if compressible {
            self.positive("chamber.air_volume_m3", chamber.air_volume_m3, "m³")?
        } else {
            self.non_negative("chamber.air_volume_m3", chamber.air_volume_m3, "m³")?
        };
        let adiabatic_index = chamber.adiabatic_index.unwrap_or(environment::ADIABATIC_INDEX);
        if !(adiabatic_index.is_finite() && (1.0..=5.0 / 3.0).contains(&adiabatic_index)) {
            return Err(self.invalid(
                "chamber.adiabatic_index",
                format!(
                    "must lie in [1, 5/3] (1 isothermal, 1.4 air, 5/3 monatomic gas), got {}",
                    Number(adiabatic_index)
                ),
            ));
        }
        let pressure_force_vector_m2 = match &chamber.pressure_force_vector_m2 {
            None => Chamber::default_pressure_force_vector(free_surface_area_m2, centroid_x_m),
            Some(v) => {
                let field = "chamber.pressure_force_vector_m2";
                let v = self.array::<4>(field, v, "on (surge, heave, pitch, piston): m², m², m³, m²")?;
                if v[3] >= 0.0 {
                    return Err(self.invalid(
                        &format!("{field}[3]"),
                        format!(
                            "the piston entry must be < 0 (pressure pushes the water down), got {}",
                            Number(v[3])
                        ),
                    ));
                }
                Vector4::from(v)
            }
        };
        if let Some(table_stiffness) = piston_stiffness {
            let expected = env.water_density_kg_m3 * env.gravity_m_s2 * free_surface_area_m2;
            if ((table_stiffness - expected) / expected).abs() > 0.01 {
                return Err(self.invalid(
                    "chamber.free_surface_area_m2",
                    format!(
                        "the piston's hydrostatic stiffness of the coefficients, {} N/m, must equal ρ g S_w = {} N/m within 1 %",
                        Number::significant(table_stiffness, 7),
                        Number::significant(expected, 7)
                    ),
                ));
            }
        }
        Ok(Chamber {
            free_surface_area_m2,
            centroid_x_m,
            air_volume_m3,
            water_depth_m: self.positive("chamber.water_depth_m", chamber.water_depth_m, "m")?,
            compressible,
            adiabatic_index,
            pressure_force_vector_m2,
        })
    }

    pub(crate) fn power_take_off(&self, pto: Option<&PtoSection>) -> Result<PowerTakeOff> {
        match pto {
            None => Err(self.invalid(
                "pto",
                "missing: a run needs the turbine or orifice (`[pto]`, docs/CASE_FORMAT.md)".into(),
            )),
            Some(&PtoSection::LinearTurbine { conductance_m3_s_pa }) => Ok(PowerTakeOff::LinearTurbine {
                conductance_m3_s_pa: self.non_negative("pto.conductance_m3_s_pa", conductance_m3_s_pa, "m³/(s·Pa)")?,
            }),
            Some(&PtoSection::Orifice {
                discharge_coefficient,
                area_m2,
            }) => {
                if !(discharge_coefficient > 0.0 && discharge_coefficient <= 1.0) {
                    return Err(self.invalid(
                        "pto.discharge_coefficient",
                        format!("must lie in (0, 1], got {}", Number(discharge_coefficient)),
                    ));
                }
                Ok(PowerTakeOff::Orifice {
                    discharge_coefficient,
                    area_m2: self.positive("pto.area_m2", area_m2, "m²")?,
                })
            }
        }
    }
}
