//! Case files (docs/CASE_FORMAT.md): a serde mirror of the TOML, then a validated conversion
//! into domain types. Every error names the file, the field and the rule broken.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector4};
use serde::Deserialize;

use crate::assembly::Model;
use crate::device::{Body, Chamber, Device, PowerTakeOff};
use crate::dof::Dof;
use crate::environment::{self, Environment};
use crate::error::{Error, Result};
use crate::frequency::FrequencyDomainOptions;
use crate::hydro::{table, HydroDatabase, DEFAULT_SYMMETRY_TOLERANCE};
use crate::section::{self, geometry::Point, Section, SectionModel, TwoWall};
use crate::time_domain::{ChamberLaw, TimeDomainOptions, TimeStep};
use crate::waves;

/// Fewest time steps per wave period a case may ask for.
pub const MINIMUM_STEPS_PER_PERIOD: usize = 8;

/// The TOML document as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Name and description.
    #[serde(default)]
    pub case: CaseSection,
    /// Water and air.
    pub environment: EnvironmentSection,
    /// Regular waves.
    pub waves: WavesSection,
    /// Where the coefficients come from.
    pub hydrodynamics: HydrodynamicsSection,
    /// The hull.
    pub body: BodySection,
    /// The air chamber.
    pub chamber: ChamberSection,
    /// The turbine or orifice.
    pub pto: PtoSection,
    /// What to solve.
    #[serde(default)]
    pub solve: SolveSection,
    /// Time-domain settings.
    #[serde(default)]
    pub time_domain: TimeDomainSection,
}

/// `[case]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSection {
    /// Short name of the case.
    pub name: Option<String>,
    /// Where the numbers come from.
    pub description: Option<String>,
}

/// `[environment]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    /// Water depth h, m.
    pub water_depth_m: f64,
    /// Water density ρ, kg/m³ (default 1000).
    pub water_density_kg_m3: Option<f64>,
    /// Gravity g, m/s² (default 9.81).
    pub gravity_m_s2: Option<f64>,
    /// Air density ρ_air, kg/m³ (default 1.225).
    pub air_density_kg_m3: Option<f64>,
    /// Atmospheric pressure p_atm, Pa (default 101325).
    pub atmospheric_pressure_pa: Option<f64>,
}

/// `[waves]`: exactly one of `omega_rad_s`, `periods_s`, `table_frequencies`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavesSection {
    /// Regular wave height H, m.
    pub height_m: f64,
    /// Reference width B of the device for the incident power, m.
    pub reference_width_m: f64,
    /// Wave frequencies ω, rad/s, strictly increasing.
    pub omega_rad_s: Option<Vec<f64>>,
    /// Wave periods T, s, strictly increasing.
    pub periods_s: Option<Vec<f64>>,
    /// Use every frequency of the hydrodynamic table.
    pub table_frequencies: Option<bool>,
}

/// `[hydrodynamics]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrodynamicsSection {
    /// Path of the table file, relative to the case file.
    pub table: Option<String>,
    /// Tolerance of the A and B symmetry check, relative (default 0.05).
    pub symmetry_tolerance: Option<f64>,
    /// Width of a 2D section along the crests, m (default 1: per unit width).
    pub width_m: Option<f64>,
    /// A classic floating two-wall OWC section, solved by the built-in solver.
    pub two_wall: Option<TwoWallSection>,
    /// A general polygonal section, solved by the built-in solver.
    pub polygons: Option<PolygonSection>,
    /// Mesh resolution of the built-in solver.
    pub mesh: Option<MeshSection>,
}

/// `[hydrodynamics.two_wall]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoWallSection {
    /// Chamber width between the inner wall faces, m.
    pub chamber_width_m: f64,
    /// Front (upwave, −x) wall draft, m.
    pub front_wall_draft_m: f64,
    /// Front wall thickness, m.
    pub front_wall_thickness_m: f64,
    /// Rear (+x) wall draft, m.
    pub rear_wall_draft_m: f64,
    /// Rear wall thickness, m.
    pub rear_wall_thickness_m: f64,
    /// x of the chamber centre from the pitch axis, m (default 0).
    pub chamber_centre_x_m: Option<f64>,
}

/// `[hydrodynamics.polygons]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSection {
    /// Solid pieces, each a closed polygon [[x, z], …] (last vertex = first), m.
    pub pieces: Vec<Vec<[f64; 2]>>,
    /// The chamber's free surface [x_start, x_end] at z = 0, m (omit for a plain hull).
    pub chamber_free_surface_m: Option<[f64; 2]>,
}

/// `[hydrodynamics.mesh]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSection {
    /// Panels per shortest wavelength (default 40, at least 10).
    pub panels_per_wavelength: Option<f64>,
    /// Panels across the smallest feature (default 1, at least 0.5).
    pub panels_per_feature: Option<f64>,
    /// Fewest panels on a straight edge (default 4, at least 2).
    pub minimum_panels_per_edge: Option<usize>,
    /// Distance from the body to each truncation boundary, m (default max(h/2, body length/4)).
    pub truncation_distance_m: Option<f64>,
    /// Richardson extrapolation from this mesh and one with halved panels (default true).
    pub richardson_extrapolation: Option<bool>,
}

/// `[body]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySection {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity [x, z], m.
    pub centre_of_gravity_m: [f64; 2],
    /// Pitch moment of inertia about the centre of gravity, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Mooring stiffness 3×3 on (surge, heave, pitch), SI (default zero).
    pub mooring_stiffness: Option<[[f64; 3]; 3]>,
}

/// `[chamber]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChamberSection {
    /// Inner free-surface area S_w, m².
    pub free_surface_area_m2: f64,
    /// x of the free-surface centroid, m (default 0).
    pub centroid_x_m: Option<f64>,
    /// Mean air volume V0, m³.
    pub air_volume_m3: f64,
    /// Chamber water depth l for the seed's coefficients, m.
    pub water_depth_m: f64,
    /// Compressible air (default true).
    pub compressible: Option<bool>,
    /// Ratio of specific heats γ (default 1.4).
    pub adiabatic_index: Option<f64>,
    /// Force per unit pressure f_p on (surge, heave, pitch, piston), m², m², m³, m²
    /// (default S_w (0, 1, −x_c, −1)).
    pub pressure_force_vector_m2: Option<[f64; 4]>,
}

/// `[pto]`.
#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum PtoSection {
    /// Q = G p.
    LinearTurbine {
        /// G, m³/(s·Pa).
        conductance_m3_s_pa: f64,
    },
    /// Q = C_d A_o sign(p) √(2|p|/ρ_air).
    Orifice {
        /// C_d, dimensionless.
        discharge_coefficient: f64,
        /// A_o, m².
        area_m2: f64,
    },
}

/// `[solve]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolveSection {
    /// Models to solve, `sdof` and/or `mdof` (default both).
    pub models: Option<Vec<String>>,
    /// Fixed-point tolerance of the orifice describing function (default 1e-10).
    pub describing_function_tolerance: Option<f64>,
    /// Iteration cap of the describing function (default 200).
    pub maximum_describing_function_iterations: Option<usize>,
    /// Solve the frequency domain (default true).
    pub frequency_domain: Option<bool>,
    /// Solve the time domain (default false).
    pub time_domain: Option<bool>,
}

/// `[time_domain]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainSection {
    /// Time steps per wave period (default 200); exclusive with `time_step_s`.
    pub steps_per_period: Option<usize>,
    /// Fixed time step, s.
    pub time_step_s: Option<f64>,
    /// Simulated duration in wave periods (default 80).
    pub periods: Option<usize>,
    /// Excitation ramp length in wave periods (default 5).
    pub ramp_periods: Option<f64>,
    /// Whole periods averaged at the end (default 10).
    pub averaging_periods: Option<usize>,
    /// `linearized` (default) or `isentropic`.
    pub chamber_law: Option<String>,
    /// Newton tolerance on the scaled corrections (default 1e-6, the seed's).
    pub newton_tolerance: Option<f64>,
    /// Newton iteration cap per step (default 30).
    pub maximum_newton_iterations: Option<usize>,
    /// Quadratic drag coefficient of the water column on S_w (default 0: off).
    pub water_column_drag_coefficient: Option<f64>,
    /// Periods whose time series are written, s (each one of the case's).
    pub time_series_periods_s: Option<Vec<f64>>,
    /// Frequencies whose time series are written, rad/s (each one of the case's).
    pub time_series_omega_rad_s: Option<Vec<f64>>,
}

/// A validated case, ready to solve.
#[derive(Debug, Clone)]
pub struct Case {
    /// File the case came from.
    pub path: PathBuf,
    /// Case name (file stem if not given).
    pub name: String,
    /// Water and air.
    pub environment: Environment,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Reference width B, m.
    pub reference_width_m: f64,
    /// Wave frequencies ω, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Hydrodynamic coefficients.
    pub hydrodynamics: HydroDatabase,
    /// True when the built-in section solver computed them (false: read from a table).
    pub hydrodynamics_computed: bool,
    /// The device.
    pub device: Device,
    /// Models to solve.
    pub models: Vec<Model>,
    /// Frequency-domain solver options.
    pub frequency_domain: FrequencyDomainOptions,
    /// Whether to solve the frequency domain.
    pub solve_frequency_domain: bool,
    /// Time-domain options, when the time domain is asked for.
    pub time_domain: Option<TimeDomainOptions>,
    /// Frequencies (rad/s, among `omega_rad_s`) whose time series are written.
    pub time_series_omega_rad_s: Vec<f64>,
}

impl Case {
    /// Reads, parses and validates a case file (and the table it references).
    pub fn from_file(path: &Path) -> Result<Case> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Case::from_toml_str(&text, path)
    }

    /// Parses and validates case text; `path` names the file and anchors relative table paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Case> {
        let file: CaseFile = toml::from_str(text).map_err(|e| Error::Parse {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Case::from_case_file(file, path)
    }

    /// Validates a parsed document.
    pub fn from_case_file(file: CaseFile, path: &Path) -> Result<Case> {
        Case::from_case_file_with_database(file, path, None)
    }

    /// Validates a parsed document whose coefficients come from `database` (built in memory,
    /// e.g. from arrays or a Capytaine dataset) instead of the `[hydrodynamics]` sources, which
    /// must then be absent. The database is checked like a table file.
    pub fn from_case_file_with_database(file: CaseFile, path: &Path, database: Option<HydroDatabase>) -> Result<Case> {
        let check = Checker { path };
        let env = &file.environment;
        let environment = Environment {
            water_depth_m: check.positive("environment.water_depth_m", env.water_depth_m, "m")?,
            water_density_kg_m3: check.positive(
                "environment.water_density_kg_m3",
                env.water_density_kg_m3.unwrap_or(environment::WATER_DENSITY_KG_M3),
                "kg/m³",
            )?,
            gravity_m_s2: check.positive(
                "environment.gravity_m_s2",
                env.gravity_m_s2.unwrap_or(environment::GRAVITY_M_S2),
                "m/s²",
            )?,
            air_density_kg_m3: check.positive(
                "environment.air_density_kg_m3",
                env.air_density_kg_m3.unwrap_or(environment::AIR_DENSITY_KG_M3),
                "kg/m³",
            )?,
            atmospheric_pressure_pa: check.positive(
                "environment.atmospheric_pressure_pa",
                env.atmospheric_pressure_pa
                    .unwrap_or(environment::ATMOSPHERIC_PRESSURE_PA),
                "Pa",
            )?,
        };

        let hydro = &file.hydrodynamics;
        let symmetry_tolerance = check.positive(
            "hydrodynamics.symmetry_tolerance",
            hydro.symmetry_tolerance.unwrap_or(DEFAULT_SYMMETRY_TOLERANCE),
            "(relative)",
        )?;
        let sources = [
            hydro.table.is_some(),
            hydro.two_wall.is_some(),
            hydro.polygons.is_some(),
        ];
        let given = sources.iter().filter(|&&s| s).count();
        if database.is_some() && given != 0 {
            return Err(check.invalid(
                "hydrodynamics",
                "the coefficients are given as a database: leave out `table`, `two_wall` and `polygons`".into(),
            ));
        }
        if database.is_none() && given != 1 {
            return Err(check.invalid(
                "hydrodynamics",
                "give exactly one of `table`, `[hydrodynamics.two_wall]` or `[hydrodynamics.polygons]`".into(),
            ));
        }
        let injected = database.is_some();
        let (hydrodynamics, table_path) = match (&hydro.table, database) {
            (_, Some(database)) => {
                database.check(path, symmetry_tolerance)?;
                (database, path.to_path_buf())
            }
            (Some(table), None) => {
                if hydro.mesh.is_some() || hydro.width_m.is_some() {
                    return Err(check.invalid(
                        "hydrodynamics",
                        "`mesh` and `width_m` belong to a section (`two_wall` or `polygons`), not to a table".into(),
                    ));
                }
                let table_path = path.parent().unwrap_or(Path::new("")).join(table);
                (table::read_table(&table_path, symmetry_tolerance)?, table_path)
            }
            (None, None) => {
                let omega = check.frequencies(&file.waves, None)?;
                let model = check.section_model(&file, &environment, &omega)?;
                let database = model.database(&omega);
                database.check(path, symmetry_tolerance)?;
                (database, path.to_path_buf())
            }
        };
        for (field, case_value, table_value, unit) in [
            (
                "environment.water_depth_m",
                environment.water_depth_m,
                hydrodynamics.metadata.water_depth_m,
                "m",
            ),
            (
                "environment.water_density_kg_m3",
                environment.water_density_kg_m3,
                hydrodynamics.metadata.water_density_kg_m3,
                "kg/m³",
            ),
            (
                "environment.gravity_m_s2",
                environment.gravity_m_s2,
                hydrodynamics.metadata.gravity_m_s2,
                "m/s²",
            ),
        ] {
            if let Some(t) = table_value {
                if ((case_value - t) / t).abs() > 1e-9 {
                    return Err(check.invalid(
                        field,
                        format!(
                            "{case_value} {unit} differs from the {t} {unit} the table {} was computed for",
                            table_path.display()
                        ),
                    ));
                }
            }
        }

        let waves_section = &file.waves;
        let wave_height_m = check.positive("waves.height_m", waves_section.height_m, "m")?;
        let reference_width_m = check.positive("waves.reference_width_m", waves_section.reference_width_m, "m")?;
        let omega_rad_s = check.frequencies(waves_section, Some(&hydrodynamics))?;

        let models = match &file.solve.models {
            None => Model::ALL.to_vec(),
            Some(names) => {
                if names.is_empty() {
                    return Err(check.invalid("solve.models", "name at least one model (`sdof`, `mdof`)".into()));
                }
                let mut models = Vec::new();
                for name in names {
                    let model = Model::from_name(name).ok_or_else(|| {
                        check.invalid(
                            "solve.models",
                            format!("unknown model `{name}`; expected `sdof` or `mdof`"),
                        )
                    })?;
                    if models.contains(&model) {
                        return Err(check.invalid("solve.models", format!("`{name}` is listed twice")));
                    }
                    models.push(model);
                }
                models
            }
        };
        for model in &models {
            for dof in model.dofs() {
                if hydrodynamics.dof_index(*dof).is_none() {
                    return Err(check.invalid(
                        "solve.models",
                        format!(
                            "model `{}` needs the {dof} DOF, which the table {} does not hold",
                            model.name(),
                            table_path.display()
                        ),
                    ));
                }
            }
        }

        let body_section = &file.body;
        let [x_g, z_g] = body_section.centre_of_gravity_m;
        let body = Body {
            mass_kg: check.positive("body.mass_kg", body_section.mass_kg, "kg")?,
            centre_of_gravity_m: [
                check.finite("body.centre_of_gravity_m", x_g, "m")?,
                check.finite("body.centre_of_gravity_m", z_g, "m")?,
            ],
            pitch_inertia_kg_m2: check.positive(
                "body.pitch_inertia_kg_m2",
                body_section.pitch_inertia_kg_m2,
                "kg·m²",
            )?,
            mooring_stiffness: match body_section.mooring_stiffness {
                None => Matrix3::zeros(),
                Some(rows) => {
                    let m = Matrix3::from_fn(|i, j| rows[i][j]);
                    if m.iter().any(|v| !v.is_finite()) {
                        return Err(check.invalid("body.mooring_stiffness", "entries must be finite".into()));
                    }
                    if (0..3).any(|i| m[(i, i)] < 0.0) {
                        return Err(check.invalid("body.mooring_stiffness", "diagonal entries must be ≥ 0".into()));
                    }
                    m
                }
            },
        };

        let chamber_section = &file.chamber;
        let free_surface_area_m2 = check.positive(
            "chamber.free_surface_area_m2",
            chamber_section.free_surface_area_m2,
            "m²",
        )?;
        let centroid_x_m = check.finite("chamber.centroid_x_m", chamber_section.centroid_x_m.unwrap_or(0.0), "m")?;
        let compressible = chamber_section.compressible.unwrap_or(true);
        let air_volume_m3 = if compressible {
            check.positive("chamber.air_volume_m3", chamber_section.air_volume_m3, "m³")?
        } else {
            check.non_negative("chamber.air_volume_m3", chamber_section.air_volume_m3, "m³")?
        };
        let adiabatic_index = chamber_section.adiabatic_index.unwrap_or(environment::ADIABATIC_INDEX);
        if !(adiabatic_index.is_finite() && adiabatic_index >= 1.0) {
            return Err(check.invalid(
                "chamber.adiabatic_index",
                format!("must be ≥ 1 (1 isothermal, 1.4 isentropic air), got {adiabatic_index}"),
            ));
        }
        let pressure_force_vector_m2 = match chamber_section.pressure_force_vector_m2 {
            None => Chamber::default_pressure_force_vector(free_surface_area_m2, centroid_x_m),
            Some(v) => {
                if v.iter().any(|x| !x.is_finite()) || v[3] >= 0.0 {
                    return Err(check.invalid(
                        "chamber.pressure_force_vector_m2",
                        "entries must be finite and the piston entry < 0 (pressure pushes the water down)".into(),
                    ));
                }
                Vector4::from(v)
            }
        };
        let chamber = Chamber {
            free_surface_area_m2,
            centroid_x_m,
            air_volume_m3,
            water_depth_m: check.positive("chamber.water_depth_m", chamber_section.water_depth_m, "m")?,
            compressible,
            adiabatic_index,
            pressure_force_vector_m2,
        };
        if let Some(k) = hydrodynamics.dof_index(Dof::Piston) {
            let table_stiffness = hydrodynamics.hydrostatic_stiffness[(k, k)];
            let expected = environment.water_density_kg_m3 * environment.gravity_m_s2 * free_surface_area_m2;
            if ((table_stiffness - expected) / expected).abs() > 0.01 {
                return Err(check.invalid(
                    "chamber.free_surface_area_m2",
                    format!(
                        "the piston's hydrostatic stiffness in the table, {table_stiffness:.6} N/m, must equal ρ g S_w = {expected:.6} N/m within 1 %"
                    ),
                ));
            }
        }

        let power_take_off = match file.pto {
            PtoSection::LinearTurbine { conductance_m3_s_pa } => PowerTakeOff::LinearTurbine {
                conductance_m3_s_pa: check.non_negative("pto.conductance_m3_s_pa", conductance_m3_s_pa, "m³/(s·Pa)")?,
            },
            PtoSection::Orifice {
                discharge_coefficient,
                area_m2,
            } => {
                if !(discharge_coefficient > 0.0 && discharge_coefficient <= 1.0) {
                    return Err(check.invalid(
                        "pto.discharge_coefficient",
                        format!("must lie in (0, 1], got {discharge_coefficient}"),
                    ));
                }
                PowerTakeOff::Orifice {
                    discharge_coefficient,
                    area_m2: check.positive("pto.area_m2", area_m2, "m²")?,
                }
            }
        };

        let defaults = FrequencyDomainOptions::default();
        let frequency_domain = FrequencyDomainOptions {
            describing_function_tolerance: check.positive(
                "solve.describing_function_tolerance",
                file.solve
                    .describing_function_tolerance
                    .unwrap_or(defaults.describing_function_tolerance),
                "(relative)",
            )?,
            maximum_describing_function_iterations: match file.solve.maximum_describing_function_iterations {
                Some(0) => {
                    return Err(check.invalid("solve.maximum_describing_function_iterations", "must be ≥ 1".into()))
                }
                Some(n) => n,
                None => defaults.maximum_describing_function_iterations,
            },
        };

        let solve_frequency_domain = file.solve.frequency_domain.unwrap_or(true);
        let solve_time_domain = file.solve.time_domain.unwrap_or(false);
        if !solve_frequency_domain && !solve_time_domain {
            return Err(check.invalid(
                "solve",
                "`frequency_domain` and `time_domain` are both false: nothing to solve".into(),
            ));
        }
        let (time_domain, time_series_omega_rad_s) = if solve_time_domain {
            let (options, series) = check.time_domain(&file.time_domain, &omega_rad_s)?;
            (Some(options), series)
        } else {
            (None, Vec::new())
        };

        let name = file.case.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        Ok(Case {
            path: path.to_path_buf(),
            name,
            environment,
            wave_height_m,
            reference_width_m,
            omega_rad_s,
            hydrodynamics_computed: hydro.table.is_none() && !injected,
            hydrodynamics,
            device: Device {
                body,
                chamber,
                power_take_off,
            },
            models,
            frequency_domain,
            solve_frequency_domain,
            time_domain,
            time_series_omega_rad_s,
        })
    }
}

/// Validation helpers that name the case file.
struct Checker<'a> {
    path: &'a Path,
}

impl Checker<'_> {
    fn invalid(&self, field: &str, rule: String) -> Error {
        Error::invalid(self.path, field, rule)
    }

    fn finite(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be a finite number of {unit}, got {value}")))
        }
    }

    fn positive(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite and > 0 {unit}, got {value}")))
        }
    }

    fn non_negative(&self, field: &str, value: f64, unit: &str) -> Result<f64> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite and ≥ 0 {unit}, got {value}")))
        }
    }

    fn time_domain(&self, section: &TimeDomainSection, omega_rad_s: &[f64]) -> Result<(TimeDomainOptions, Vec<f64>)> {
        let defaults = TimeDomainOptions::default();
        let shortest_period = waves::period_from_omega(omega_rad_s.iter().copied().fold(0.0, f64::max));
        let time_step = match (section.steps_per_period, section.time_step_s) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "time_domain",
                    "give `steps_per_period` or `time_step_s`, not both".into(),
                ))
            }
            (Some(n), None) => {
                if n < MINIMUM_STEPS_PER_PERIOD {
                    return Err(self.invalid(
                        "time_domain.steps_per_period",
                        format!("must be ≥ {MINIMUM_STEPS_PER_PERIOD} to resolve the wave, got {n}"),
                    ));
                }
                TimeStep::StepsPerPeriod(n)
            }
            (None, Some(dt)) => {
                self.positive("time_domain.time_step_s", dt, "s")?;
                if dt > shortest_period / MINIMUM_STEPS_PER_PERIOD as f64 {
                    return Err(self.invalid(
                        "time_domain.time_step_s",
                        format!(
                            "{dt} s leaves fewer than {MINIMUM_STEPS_PER_PERIOD} steps in the shortest period {shortest_period:.4} s"
                        ),
                    ));
                }
                TimeStep::Fixed(dt)
            }
            (None, None) => defaults.time_step,
        };
        let periods = section.periods.unwrap_or(defaults.periods);
        let ramp_periods = self.non_negative(
            "time_domain.ramp_periods",
            section.ramp_periods.unwrap_or(defaults.ramp_periods),
            "periods",
        )?;
        let averaging_periods = section.averaging_periods.unwrap_or(defaults.averaging_periods);
        if averaging_periods == 0 {
            return Err(self.invalid("time_domain.averaging_periods", "must be ≥ 1".into()));
        }
        if (periods as f64) < ramp_periods + 2.0 * averaging_periods as f64 {
            return Err(self.invalid(
                "time_domain.periods",
                format!(
                    "{periods} periods cannot hold the ramp ({ramp_periods}) and two averaging windows (2 × {averaging_periods}) after it"
                ),
            ));
        }
        let chamber_law = match section.chamber_law.as_deref() {
            None | Some("linearized") => ChamberLaw::Linearized,
            Some("isentropic") => ChamberLaw::Isentropic,
            Some(other) => {
                return Err(self.invalid(
                    "time_domain.chamber_law",
                    format!("unknown law `{other}`; expected `linearized` or `isentropic`"),
                ))
            }
        };
        let newton_tolerance = self.positive(
            "time_domain.newton_tolerance",
            section.newton_tolerance.unwrap_or(defaults.newton_tolerance),
            "(relative)",
        )?;
        let maximum_newton_iterations = section
            .maximum_newton_iterations
            .unwrap_or(defaults.maximum_newton_iterations);
        if maximum_newton_iterations == 0 {
            return Err(self.invalid("time_domain.maximum_newton_iterations", "must be ≥ 1".into()));
        }
        let water_column_drag_coefficient = self.non_negative(
            "time_domain.water_column_drag_coefficient",
            section.water_column_drag_coefficient.unwrap_or(0.0),
            "(dimensionless)",
        )?;
        let (field, requested): (&str, Vec<f64>) =
            match (&section.time_series_periods_s, &section.time_series_omega_rad_s) {
                (Some(_), Some(_)) => {
                    return Err(self.invalid(
                        "time_domain",
                        "give `time_series_periods_s` or `time_series_omega_rad_s`, not both".into(),
                    ))
                }
                (Some(t), None) => (
                    "time_domain.time_series_periods_s",
                    t.iter().map(|&t| waves::omega_from_period(t)).collect(),
                ),
                (None, Some(w)) => ("time_domain.time_series_omega_rad_s", w.clone()),
                (None, None) => ("", Vec::new()),
            };
        let mut series = Vec::new();
        for w in requested {
            let matched = omega_rad_s
                .iter()
                .copied()
                .find(|&c| ((c - w) / c).abs() < 1e-9)
                .ok_or_else(|| {
                    self.invalid(
                        field,
                        format!("ω = {w:.6} rad/s is not one of the case's wave frequencies"),
                    )
                })?;
            series.push(matched);
        }
        Ok((
            TimeDomainOptions {
                time_step,
                periods,
                ramp_periods,
                averaging_periods,
                chamber_law,
                newton_tolerance,
                maximum_newton_iterations,
                water_column_drag_coefficient,
            },
            series,
        ))
    }

    fn section_model(&self, file: &CaseFile, environment: &Environment, omega: &[f64]) -> Result<SectionModel> {
        let hydro = &file.hydrodynamics;
        let depth = environment.water_depth_m;
        let section = if let Some(w) = &hydro.two_wall {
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
                        format!("{draft} m reaches the seabed at {depth} m: walls deeper than the water"),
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
            Section::new(&closed, Some(chamber), depth, self.path, field)?
        } else {
            let field = "hydrodynamics.polygons";
            let polygons = hydro.polygons.as_ref().expect("one source is present");
            let chamber = polygons.chamber_free_surface_m.map(|[a, b]| (a, b));
            Section::new(&polygons.pieces, chamber, depth, self.path, field)?
        };
        let longest_omega = omega.iter().copied().fold(0.0, f64::max);
        let shortest_wavelength =
            2.0 * std::f64::consts::PI / waves::wavenumber(longest_omega, depth, environment.gravity_m_s2);
        let mut mesh = section::default_mesh_options(&section, shortest_wavelength);
        if let Some(m) = &hydro.mesh {
            if let Some(n) = m.panels_per_wavelength {
                if !(n.is_finite() && n >= 10.0) {
                    return Err(self.invalid(
                        "hydrodynamics.mesh.panels_per_wavelength",
                        format!("too few panels: must be ≥ 10, got {n}"),
                    ));
                }
                mesh.panel_size_m = shortest_wavelength / n;
                mesh.body_panel_size_m = mesh.panel_size_m;
            }
            let per_feature = m.panels_per_feature.unwrap_or(section::DEFAULT_PANELS_PER_FEATURE);
            if !(per_feature.is_finite() && per_feature >= 0.5) {
                return Err(self.invalid(
                    "hydrodynamics.mesh.panels_per_feature",
                    format!("too few panels: must be ≥ 0.5, got {per_feature}"),
                ));
            }
            mesh.body_panel_size_m = mesh
                .body_panel_size_m
                .min(mesh.panel_size_m)
                .min(section.smallest_feature_m() / per_feature);
            if let Some(n) = m.minimum_panels_per_edge {
                if n < 2 {
                    return Err(self.invalid(
                        "hydrodynamics.mesh.minimum_panels_per_edge",
                        format!("too few panels: must be ≥ 2, got {n}"),
                    ));
                }
                mesh.minimum_panels_per_edge = n;
            }
            if let Some(d) = m.truncation_distance_m {
                mesh.truncation_distance_m = self.positive("hydrodynamics.mesh.truncation_distance_m", d, "m")?;
            }
            if let Some(r) = m.richardson_extrapolation {
                mesh.richardson_extrapolation = r;
            }
        }
        let body = &file.body;
        Ok(SectionModel {
            section,
            width_m: self.positive("hydrodynamics.width_m", hydro.width_m.unwrap_or(1.0), "m")?,
            mass_kg: self.positive("body.mass_kg", body.mass_kg, "kg")?,
            centre_of_gravity_z_m: self.finite("body.centre_of_gravity_m", body.centre_of_gravity_m[1], "m")?,
            mesh,
            water_density_kg_m3: environment.water_density_kg_m3,
            gravity_m_s2: environment.gravity_m_s2,
        })
    }

    fn frequencies(&self, waves_section: &WavesSection, hydro: Option<&HydroDatabase>) -> Result<Vec<f64>> {
        let given = [
            waves_section.omega_rad_s.is_some(),
            waves_section.periods_s.is_some(),
            waves_section.table_frequencies == Some(true),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(self.invalid(
                "waves",
                "give exactly one of `omega_rad_s`, `periods_s` or `table_frequencies = true`".into(),
            ));
        }
        let (field, values, unit): (&str, Vec<f64>, &str) = if let Some(w) = &waves_section.omega_rad_s {
            ("waves.omega_rad_s", w.clone(), "rad/s")
        } else if let Some(t) = &waves_section.periods_s {
            ("waves.periods_s", t.clone(), "s")
        } else {
            return match hydro {
                Some(hydro) => Ok(hydro.omega_rad_s.clone()),
                None => Err(self.invalid(
                    "waves.table_frequencies",
                    "a section has no table: give `omega_rad_s` or `periods_s`".into(),
                )),
            };
        };
        if values.is_empty() {
            return Err(self.invalid(field, "the list is empty".into()));
        }
        for (k, &v) in values.iter().enumerate() {
            self.positive(field, v, unit)?;
            if k > 0 && v <= values[k - 1] {
                return Err(self.invalid(
                    field,
                    format!(
                        "values must be strictly increasing (no duplicates): {v} {unit} follows {} {unit}",
                        values[k - 1]
                    ),
                ));
            }
        }
        let omega: Vec<f64> = if field == "waves.periods_s" {
            values.iter().map(|&t| waves::omega_from_period(t)).collect()
        } else {
            values.clone()
        };
        let Some(hydro) = hydro else { return Ok(omega) };
        let (lo, hi) = hydro.frequency_range();
        // Periods converted to ω may miss a table end by rounding; allow 1e-12 relative.
        let slack = 1e-12;
        for (&w, &v) in omega.iter().zip(&values) {
            if w < lo * (1.0 - slack) || w > hi * (1.0 + slack) {
                return Err(self.invalid(
                    field,
                    format!("{v} {unit} (ω = {w:.6} rad/s) lies outside the hydrodynamic table's [{lo}, {hi}] rad/s; owc does not extrapolate"),
                ));
            }
        }
        Ok(omega.into_iter().map(|w| w.clamp(lo, hi)).collect())
    }
}
