//! The built-in section solver as a coefficient source: `[hydrodynamics.two_wall]` or
//! `[hydrodynamics.polygons]` checked into a [`SectionModel`] with its mesh, and the one place
//! the solver is run ([`solve`]), for a case and for `owc hydro` ([`crate::case::SectionCase`]).

use std::path::Path;

use crate::case::checks::Checker;
use crate::case::file::{BodySection, HydrodynamicsSection, MeshSection, PolygonSection, TwoWallSection};
use crate::environment::Environment;
use crate::error::{Number, Result};
use crate::hydro::HydroDatabase;
use crate::section::{self, geometry::Point, MeshOptions, Section, SectionModel, TwoWall};
use crate::waves;

impl Checker<'_> {
    /// The section of `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]` with its mesh,
    /// for the case's frequencies (rad/s); nothing is meshed or solved here.
    pub(crate) fn section_model(
        &self,
        hydro: &HydrodynamicsSection,
        env: &Environment,
        body: &BodySection,
        omega: &[f64],
    ) -> Result<SectionModel> {
        let depth = env.water_depth_m;
        let section = if let Some(w) = &hydro.two_wall {
            self.two_wall_section(w, depth)?
        } else if let Some(polygons) = &hydro.polygons {
            self.polygon_section(polygons, depth)?
        } else {
            return Err(self.invalid(
                "hydrodynamics",
                "give `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]` for the section solver".into(),
            ));
        };
        let longest_omega = omega.iter().copied().fold(0.0, f64::max);
        let shortest_wavelength =
            2.0 * std::f64::consts::PI / waves::wavenumber(longest_omega, depth, env.gravity_m_s2);
        let mesh = self.mesh_options(hydro.mesh.as_ref(), &section, shortest_wavelength)?;
        Ok(SectionModel {
            section,
            width_m: self.positive("hydrodynamics.width_m", hydro.width_m.unwrap_or(1.0), "m")?,
            mass_kg: self.positive("body.mass_kg", body.mass_kg, "kg")?,
            centre_of_gravity_z_m: self.array::<2>(
                "body.centre_of_gravity_m",
                &body.centre_of_gravity_m,
                "[x_G, z_G] (m)",
            )?[1],
            mesh,
            water_density_kg_m3: env.water_density_kg_m3,
            gravity_m_s2: env.gravity_m_s2,
        })
    }

    /// The hull of `[hydrodynamics.two_wall]` in water `depth` m deep: two walls, the chamber
    /// between them.
    fn two_wall_section(&self, w: &TwoWallSection, depth: f64) -> Result<Section> {
        let field = "hydrodynamics.two_wall";
        let two_wall = TwoWall {
            chamber_width_m: self.positive(&format!("{field}.chamber_width_m"), w.chamber_width_m, "m")?,
            front_draft_m: self.positive(&format!("{field}.front_wall_draft_m"), w.front_wall_draft_m, "m")?,
            front_thickness_m: self.positive(
                &format!("{field}.front_wall_thickness_m"),
                w.front_wall_thickness_m,
                "m (zero thickness cannot be meshed)",
            )?,
            rear_draft_m: self.positive(&format!("{field}.rear_wall_draft_m"), w.rear_wall_draft_m, "m")?,
            rear_thickness_m: self.positive(
                &format!("{field}.rear_wall_thickness_m"),
                w.rear_wall_thickness_m,
                "m (zero thickness cannot be meshed)",
            )?,
            chamber_centre_x_m: self.finite(
                &format!("{field}.chamber_centre_x_m"),
                w.chamber_centre_x_m.unwrap_or(0.0),
                "m",
            )?,
            freeboard_m: 0.1 * depth,
        };
        for (name, draft) in [
            ("front_wall_draft_m", two_wall.front_draft_m),
            ("rear_wall_draft_m", two_wall.rear_draft_m),
        ] {
            if draft >= depth {
                return Err(self.invalid(
                    &format!("{field}.{name}"),
                    format!(
                        "{} m reaches the seabed at {} m: walls deeper than the water",
                        Number(draft),
                        Number(depth)
                    ),
                ));
            }
        }
        let (pieces, chamber) = two_wall.pieces();
        let closed: Vec<Vec<Point>> = pieces
            .into_iter()
            .map(|mut p| {
                p.push(p[0]);
                p
            })
            .collect();
        Section::new(&closed, Some(chamber), depth, self.path, field)
    }

    /// The hull of `[hydrodynamics.polygons]` in water `depth` m deep.
    fn polygon_section(&self, polygons: &PolygonSection, depth: f64) -> Result<Section> {
        let field = "hydrodynamics.polygons";
        let mut pieces = Vec::with_capacity(polygons.pieces.len());
        for (p, piece) in polygons.pieces.iter().enumerate() {
            let mut vertices = Vec::with_capacity(piece.len());
            for (v, vertex) in piece.iter().enumerate() {
                vertices.push(self.array::<2>(&format!("{field}.pieces[{p}][{v}]"), vertex, "[x, z] (m)")?);
            }
            pieces.push(vertices);
        }
        let chamber = match &polygons.chamber_free_surface_m {
            None => None,
            Some(interval) => {
                let [a, b] = self.array::<2>(
                    &format!("{field}.chamber_free_surface_m"),
                    interval,
                    "[x_start, x_end] (m)",
                )?;
                Some((a, b))
            }
        };
        Section::new(&pieces, chamber, depth, self.path, field)
    }

    /// The mesh of `section`: the defaults for the shortest wavelength (m), refined or coarsened
    /// by `[hydrodynamics.mesh]`.
    fn mesh_options(
        &self,
        given: Option<&MeshSection>,
        section: &Section,
        shortest_wavelength: f64,
    ) -> Result<MeshOptions> {
        let mut mesh = section::default_mesh_options(section, shortest_wavelength);
        if let Some(m) = given {
            if let Some(n) = m.panels_per_wavelength {
                if !(n.is_finite() && n >= 10.0) {
                    return Err(self.invalid(
                        "hydrodynamics.mesh.panels_per_wavelength",
                        format!("too few panels: must be finite and ≥ 10, got {}", Number(n)),
                    ));
                }
                mesh.panel_size_m = shortest_wavelength / n;
                mesh.body_panel_size_m = mesh.panel_size_m;
            }
            let per_feature = m.panels_per_feature.unwrap_or(section::DEFAULT_PANELS_PER_FEATURE);
            if !(per_feature.is_finite() && per_feature >= 0.5) {
                return Err(self.invalid(
                    "hydrodynamics.mesh.panels_per_feature",
                    format!("too few panels: must be finite and ≥ 0.5, got {}", Number(per_feature)),
                ));
            }
            // Features are resolved locally by the mesh planner (docs/SECTION_SOLVER.md "Mesh
            // grading"), not by refining the whole body to the smallest one.
            mesh.panels_per_feature = per_feature;
            mesh.body_panel_size_m = mesh.body_panel_size_m.min(mesh.panel_size_m);
            if let Some(n) = m.minimum_panels_per_edge {
                mesh.minimum_panels_per_edge = self.count(
                    "hydrodynamics.mesh.minimum_panels_per_edge",
                    n,
                    2,
                    usize::MAX,
                    "(panels)",
                )?;
            }
            if let Some(d) = m.truncation_distance_m {
                mesh.truncation_distance_m = self.positive("hydrodynamics.mesh.truncation_distance_m", d, "m")?;
            }
            if let Some(r) = m.richardson_extrapolation {
                mesh.richardson_extrapolation = r;
            }
        }
        Ok(mesh)
    }
}

/// Solves the section at ω (rad/s) and checks its coefficients (named after `path`, with the
/// case's symmetry tolerance): the one place a case runs the section solver.
pub fn solve(model: &SectionModel, omega_rad_s: &[f64], path: &Path, symmetry_tolerance: f64) -> Result<HydroDatabase> {
    let (database, _) = model.database_with_error(omega_rad_s)?;
    database.check(path, symmetry_tolerance)?;
    Ok(database)
}
