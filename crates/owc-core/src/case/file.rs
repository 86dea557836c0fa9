//! Stage 1 of a case, the case file as written: read ([`read_case_text`]), parsed
//! ([`parse_case_file`]) into a serde mirror of the TOML (docs/CASE_FORMAT.md), nothing checked
//! beyond the TOML types. Arrays whose length is a rule (a point, a 3×3 matrix) are read as
//! lists and their shape is checked in [`super::checks`], so that a longer list is refused with
//! its field named instead of being cut.

use std::fmt;
use std::path::Path;

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

use crate::error::{Error, Number};
pub use crate::waves::record::{RecordSection, RecordValidationSection};

/// A count written as a TOML integer (≥ 0). Its own visitor keeps the messages short: a float
/// such as 8e201 is named compactly instead of in 202 digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WholeNumber(pub u64);

impl<'de> Deserialize<'de> for WholeNumber {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct WholeNumberVisitor;
        impl Visitor<'_> for WholeNumberVisitor {
            type Value = WholeNumber;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a whole number ≥ 0 (an integer, without a decimal point)")
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<WholeNumber, E> {
                Ok(WholeNumber(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<WholeNumber, E> {
                u64::try_from(v)
                    .map(WholeNumber)
                    .map_err(|_| E::custom(format!("expected a whole number ≥ 0, got {v}")))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<WholeNumber, E> {
                Err(E::custom(format!(
                    "expected a whole number ≥ 0 (an integer, without a decimal point), got the float {}",
                    Number(v)
                )))
            }
        }
        deserializer.deserialize_u64(WholeNumberVisitor)
    }
}

/// Reads a case file as text (a UTF-8 byte-order mark is dropped).
pub fn read_case_text(path: &Path) -> crate::error::Result<String> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// Parses case text into the mirror.
pub fn parse_case_file(text: &str, path: &Path) -> crate::error::Result<CaseFile> {
    toml::from_str(text.strip_prefix('\u{feff}').unwrap_or(text)).map_err(|e| Error::Parse {
        file: path.to_path_buf(),
        message: crate::error::compact_numbers(&e.to_string()),
    })
}

/// The TOML document as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Name and description.
    #[serde(default)]
    pub case: CaseSection,
    /// Water and air.
    pub environment: EnvironmentSection,
    /// Regular waves (not needed to convert or check a hull's coefficients alone).
    #[serde(default)]
    pub waves: Option<WavesSection>,
    /// Where the coefficients come from.
    pub hydrodynamics: HydrodynamicsSection,
    /// The hull (not needed to convert or check a hull's coefficients alone).
    pub body: Option<BodySection>,
    /// The air chamber (required by `owc run`; a plain hull for `owc hydro` may leave it out).
    pub chamber: Option<ChamberSection>,
    /// The turbine or orifice (required by `owc run`).
    pub pto: Option<PtoSection>,
    /// What to solve.
    #[serde(default)]
    pub solve: SolveSection,
    /// Time-domain settings.
    #[serde(default)]
    pub time_domain: TimeDomainSection,
    /// Work and memory limits (raise them on purpose for very large cases).
    #[serde(default)]
    pub limits: LimitsSection,
    /// One irregular sea state (spectral frequency domain).
    pub sea_state: Option<SeaStateSection>,
    /// A power matrix: sea states on a grid of Hm0 and Te.
    pub power_matrix: Option<PowerMatrixSection>,
    /// A scatter diagram for the annual energy (needs `[power_matrix]`).
    pub scatter: Option<ScatterSection>,
    /// Measured capture width ratios to overlay on Figure 13.
    pub validation: Option<ValidationSection>,
    /// The range of a linear answer (amplitude limits; defaults in crate::validity).
    pub validity: Option<ValiditySection>,
    /// A measured incident-wave record to drive the time domain with (docs/RECORDS.md).
    pub record: Option<RecordSection>,
}

/// `[validity]`: the amplitudes beyond which a linear answer is marked (crate::validity).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValiditySection {
    /// Largest pitch amplitude, rad (default 0.25).
    pub maximum_pitch_rad: Option<f64>,
    /// Largest amplitude of the water surface relative to the chamber, m (default: the air
    /// column's height `chamber.air_volume_m3` / `chamber.free_surface_area_m2`).
    pub maximum_relative_stroke_m: Option<f64>,
    /// Largest heave amplitude, m (default: not checked).
    pub maximum_heave_m: Option<f64>,
}

/// `[validation]`: measured points (capture width ratio against period) for `owc plot`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationSection {
    /// CSV `period_s,capture_width_ratio[,source]`, relative to the case file; the ratio is a
    /// fraction (0.5 = 50 %).
    pub file: String,
    /// Where the points come from (paper, figure, table).
    pub source: String,
    /// Legend text (default "measured").
    pub label: Option<String>,
}

/// `[sea_state]`: one irregular sea state.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaStateSection {
    /// `jonswap`, `pierson_moskowitz` or `file`.
    pub spectrum: String,
    /// Significant wave height Hm0 = 4√m0, m (not with `file`).
    pub hm0_m: Option<f64>,
    /// Peak period Tp, s (exclusive with `te_s`; not with `file`).
    pub tp_s: Option<f64>,
    /// Energy period Te = m₋₁/m0, s (exclusive with `tp_s`; not with `file`).
    pub te_s: Option<f64>,
    /// JONSWAP peak enhancement γ in [1, 20] (default: the IEC/DNV rule from Tp/√Hm0).
    pub gamma: Option<f64>,
    /// CSV spectrum (with `spectrum = "file"`), relative to the case file: columns
    /// `frequency_hz,density_m2_hz` or `omega_rad_s,density_m2_s_rad`.
    pub spectrum_file: Option<String>,
}

/// `[power_matrix]`: the sea states of a power matrix (IEC TS 62600-100).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerMatrixSection {
    /// Bin centres of Hm0, m, strictly increasing.
    pub hm0_m: Vec<f64>,
    /// Bin centres of the energy period Te, s, strictly increasing.
    pub te_s: Vec<f64>,
    /// `jonswap` (default) or `pierson_moskowitz`.
    pub spectrum: Option<String>,
    /// JONSWAP γ for every bin (default: the IEC/DNV rule per bin).
    pub gamma: Option<f64>,
}

/// `[scatter]`: occurrence of the power matrix's bins at a site.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterSection {
    /// CSV of `hm0_m,te_s,occurrence` (fractions summing to 1) or `hm0_m,te_s,hours_per_year`,
    /// relative to the case file.
    pub file: String,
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
    /// Direction the regular waves travel, degrees from +x (as the coefficient files' β):
    /// 0 (default, the table's `excitation`) or 180 (its `excitation_towards_negative_x`).
    pub heading_deg: Option<f64>,
}

/// `[hydrodynamics]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrodynamicsSection {
    /// Path of the table file, relative to the case file.
    pub table: Option<String>,
    /// Format of the coefficient files: `owc` (the table, the default with `table`), `wamit`,
    /// `nemoh`, `capytaine`, `bemio` or `aqwa` (with `files`).
    pub format: Option<String>,
    /// BEM output, relative to the case file: a WAMIT stem (`runs/buoy` for `buoy.1`, `.3` or
    /// `.2`, `.hst`, `.out`), a Nemoh run directory, a Capytaine `.nc`, a BEMIO `.h5` or an AQWA
    /// `.AH1` file (or the run's `.LIS` or stem: the `.AH1` beside it is read, else the `.LIS`).
    pub files: Option<String>,
    /// With `format = "aqwa"`: which file of the run is read, `database` (the `.AH1`) or
    /// `listing` (the `.LIS`). Default: the `.AH1` where it exists, else the `.LIS`.
    pub aqwa_tables: Option<String>,
    /// Which mode of the files each owc DOF is: `{ surge = 1, heave = 3, pitch = 5, piston = 7 }`.
    pub modes: Option<std::collections::BTreeMap<String, WholeNumber>>,
    /// The point the files' rotations are about, [x, z] in owc's axes, m (default [0, 0]).
    pub reference_point_m: Option<Vec<f64>>,
    /// The files' heading whose waves travel towards owc's +x: 0 (default) or 180, degrees.
    pub heading_deg: Option<f64>,
    /// WAMIT's ULEN, m (default: the `.out` file's `Length scale`).
    pub length_scale_m: Option<f64>,
    /// WAMIT's IPEROUT: what the first column holds (1 period, default; 2 ω; 3 ω²L/g; 4 kL).
    pub iperout: Option<WholeNumber>,
    /// WAMIT's rotational modes (default [4, 5, 6]; list each body's for several bodies).
    pub rotational_modes: Option<Vec<WholeNumber>>,
    /// Hydrostatic stiffness over the mapped DOFs (owc order, about owc's origin, SI), instead of
    /// the files' `.hst` or `KH.dat`.
    pub hydrostatic_stiffness: Option<Vec<Vec<f64>>>,
    /// What the files' piston mode measures: `absolute` (the free surface's own heave, owc's
    /// piston) or `relative_to_hull` (a WAMIT/Capytaine lid mode: the lid's heave relative to the
    /// hull). Default: detected from the files' hydrostatics (docs/HYDRO_FORMATS.md).
    pub piston_mode: Option<String>,
    /// x of the lid centre in owc's axes, m, for `piston_mode = "relative_to_hull"` with pitch
    /// (default: `chamber.centroid_x_m`).
    pub lid_centre_x_m: Option<f64>,
    /// Tolerance of the A and B symmetry check, relative (default 0.05).
    pub symmetry_tolerance: Option<f64>,
    /// What the coefficients' C(pitch, pitch) holds of the weight, where the files do not say:
    /// `included` (with the two fields below) or `excluded` (buoyancy only: owc adds the case's
    /// −m g z_G). docs/CASE_FORMAT.md, "Weight and buoyancy".
    pub hydrostatics_gravity: Option<String>,
    /// The mass of the weight term the coefficients include, kg.
    pub hydrostatics_mass_kg: Option<f64>,
    /// The centre of gravity z of the weight term the coefficients include, m.
    pub hydrostatics_centre_of_gravity_z_m: Option<f64>,
    /// The displaced volume ∇ at rest the coefficients assume, m³ (for the weight–buoyancy
    /// balance).
    pub displacement_m3: Option<f64>,
    /// The band of the files kept, [lo, hi] in rad/s, 0 ≤ lo < hi (default: every frequency).
    pub frequency_range_rad_s: Option<Vec<f64>>,
    /// What to do with irregular frequencies: `refuse` (default), `drop` or `interpolate`.
    pub irregular_frequencies: Option<String>,
    /// Repair of A and B: `none` (default) or `symmetrize` ((M + Mᵀ)/2, reported).
    pub repair: Option<String>,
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
    pub pieces: Vec<Vec<Vec<f64>>>,
    /// The chamber's free surface [x_start, x_end] at z = 0, m (omit for a plain hull).
    pub chamber_free_surface_m: Option<Vec<f64>>,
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
    pub minimum_panels_per_edge: Option<WholeNumber>,
    /// Distance from the body to each truncation boundary, m (default max(h/2, body length/4)).
    pub truncation_distance_m: Option<f64>,
    /// Richardson extrapolation from this mesh and finer ones (default true).
    pub richardson_extrapolation: Option<bool>,
}

/// `[body]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySection {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity [x, z], m.
    pub centre_of_gravity_m: Vec<f64>,
    /// Pitch moment of inertia about the centre of gravity, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Mooring stiffness 3×3 on (surge, heave, pitch), SI (default zero); the catenary lines'
    /// linearized stiffness is added to it.
    pub mooring_stiffness: Option<Vec<Vec<f64>>>,
    /// Quasi-static catenary mooring lines (`[[body.catenary]]`), linearized about the mean
    /// position.
    pub catenary: Option<Vec<CatenarySection>>,
    /// Accept a mass that does not float at the coefficients' displacement (default false).
    pub allow_unbalanced_mass: Option<bool>,
    /// Additional linear damping 3×3 on (surge, heave, pitch), SI (N·s/m, N·s/rad, N·m·s/m,
    /// N·m·s/rad; default zero): viscous and other losses beyond radiation, in every domain.
    pub additional_damping: Option<Vec<Vec<f64>>>,
    /// Quadratic (Morison) drag coefficient C_D of surge, dimensionless (default 0: off): force
    /// −½ ρ C_D A |ξ̇1| ξ̇1 on the area `surge_drag_area_m2`, in every domain.
    pub surge_drag_coefficient: Option<f64>,
    /// Reference area A of the surge drag (the hull's projected area normal to x), m².
    pub surge_drag_area_m2: Option<f64>,
    /// Quadratic (Morison) drag coefficient C_D of heave, dimensionless (default 0: off): force
    /// −½ ρ C_D A |ξ̇3| ξ̇3 on the area `heave_drag_area_m2`, in every domain.
    pub heave_drag_coefficient: Option<f64>,
    /// Reference area A of the heave drag (the hull's projected area normal to z), m².
    pub heave_drag_area_m2: Option<f64>,
    /// Quadratic pitch drag c_5, N·m·s²/rad² (kg·m²; default 0: off): moment −c_5 |ξ̇5| ξ̇5.
    pub pitch_drag_coefficient_n_m_s2: Option<f64>,
}

/// `[[body.catenary]]`: one quasi-static catenary line in the x–z plane.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatenarySection {
    /// Unstretched line length L, m.
    pub line_length_m: f64,
    /// Submerged weight per metre w (weight in water), N/m.
    pub submerged_weight_n_per_m: f64,
    /// Fairlead [x, z] on the body at rest, body frame (reference point at the still water
    /// level), m.
    pub fairlead_m: Vec<f64>,
    /// Anchor [x, z], m (z ≥ −h; on the seabed z = −h the line may rest on it).
    pub anchor_m: Vec<f64>,
    /// Axial stiffness EA, N (default: inextensible).
    pub axial_stiffness_n: Option<f64>,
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
    pub pressure_force_vector_m2: Option<Vec<f64>>,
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
    /// A Wells turbine of a dimensionless curve (crate::pto::turbine).
    WellsTurbine(TurbineSection),
    /// A biradial turbine of a dimensionless curve (crate::pto::turbine).
    BiradialTurbine(TurbineSection),
}

impl PtoSection {
    /// The curve file a turbine names, as written.
    pub fn curve_file(&self) -> Option<&str> {
        match self {
            PtoSection::WellsTurbine(t) | PtoSection::BiradialTurbine(t) => Some(&t.curve_file),
            _ => None,
        }
    }

    /// The generator's efficiency file a turbine names, as written.
    pub fn generator_efficiency_file(&self) -> Option<&str> {
        match self {
            PtoSection::WellsTurbine(t) | PtoSection::BiradialTurbine(t) => t.generator_efficiency_file.as_deref(),
            _ => None,
        }
    }
}

/// The keys of a `wells_turbine` or `biradial_turbine` `[pto]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineSection {
    /// Rotor diameter D, m.
    pub rotor_diameter_m: f64,
    /// Rotor speed Ω (constant; with `control = "power_law"` the initial speed), rad/s.
    pub rotor_speed_rad_s: f64,
    /// CSV of the curve: `flow_coefficient,pressure_coefficient,efficiency` (or
    /// `…,power_coefficient`), relative to the case file.
    pub curve_file: String,
    /// Opening pressure p_v of a relief valve, Pa (with `relief_valve_conductance_m3_s_pa`).
    pub relief_pressure_pa: Option<f64>,
    /// Conductance G_v of the open relief valve, m³/(s·Pa).
    pub relief_valve_conductance_m3_s_pa: Option<f64>,
    /// Generator efficiency η_gen in (0, 1], dimensionless (default 1).
    pub generator_efficiency: Option<f64>,
    /// CSV of the generator's efficiency over its load, `load_fraction,efficiency`
    /// (x = P_in/P_rated, η_gen), relative to the case file; exclusive with
    /// `generator_efficiency`, needs `rated_power_w`.
    pub generator_efficiency_file: Option<String>,
    /// Rated electrical power of the generator, W (default: no cap).
    pub rated_power_w: Option<f64>,
    /// Speed control: `constant_speed` (default) or `power_law` (T_gen = a Ω^b on a rotor).
    pub control: Option<String>,
    /// Rotor (and generator) inertia I, kg m² (`power_law`).
    pub rotor_inertia_kg_m2: Option<f64>,
    /// a of T_gen = a Ω^b, N m (s/rad)^b (`power_law`).
    pub control_coefficient_n_m_s_b: Option<f64>,
    /// b of T_gen = a Ω^b, dimensionless (`power_law`, default 2).
    pub control_exponent: Option<f64>,
    /// Speed limit Ω_max above which a brake acts, rad/s (`power_law`, default none).
    pub maximum_rotor_speed_rad_s: Option<f64>,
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
    pub maximum_describing_function_iterations: Option<WholeNumber>,
    /// Solve the frequency domain (default true).
    pub frequency_domain: Option<bool>,
    /// Solve the time domain (default false).
    pub time_domain: Option<bool>,
    /// Quadrature frequencies of the spectral solve over the coefficients' band (default 200).
    pub spectral_frequencies: Option<WholeNumber>,
    /// Accept a sea state with more than 1 % of its m0 outside the coefficients' band
    /// (default false: refused).
    pub allow_energy_outside_band: Option<bool>,
}

/// `[time_domain]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainSection {
    /// Time steps per wave period (default 200); exclusive with `time_step_s`.
    pub steps_per_period: Option<WholeNumber>,
    /// Fixed time step, s.
    pub time_step_s: Option<f64>,
    /// Simulated duration in wave periods (default 80).
    pub periods: Option<WholeNumber>,
    /// Excitation ramp length in wave periods (default 5).
    pub ramp_periods: Option<f64>,
    /// Whole periods averaged at the end (default 10).
    pub averaging_periods: Option<WholeNumber>,
    /// `linearized` (default) or `isentropic`.
    pub chamber_law: Option<String>,
    /// Newton tolerance on the scaled corrections (default 1e-6, the seed's).
    pub newton_tolerance: Option<f64>,
    /// Newton iteration cap per step (default 30).
    pub maximum_newton_iterations: Option<WholeNumber>,
    /// Quadratic drag coefficient C_D of the water column relative to the hull on S_w (force
    /// ½ ρ C_D S_w |u| u on the stroke u), dimensionless (default 0: off); in every domain.
    pub water_column_drag_coefficient: Option<f64>,
    /// Periods whose time series are written, s (each one of the case's).
    pub time_series_periods_s: Option<Vec<f64>>,
    /// Frequencies whose time series are written, rad/s (each one of the case's).
    pub time_series_omega_rad_s: Option<Vec<f64>>,
    /// The radiation force: `constant` (default: A and B of the wave frequency), `state_space`
    /// or `convolution` (Cummins' equation with A∞ and the kernel K(t) of the table).
    pub radiation: Option<String>,
    /// Per DOF (`{ heave = 12.0 }`), the highest frequency of the table whose B_ii the radiation
    /// kernel takes as data, rad/s; above it B_ii continues by its fitted power law (default: the
    /// table's top for every DOF).
    pub radiation_damping_top_rad_s: Option<std::collections::BTreeMap<String, f64>>,
    /// Largest share of ∫B_ii dω the continuation above a DOF's data may carry (default 0.05).
    pub radiation_maximum_tail_fraction: Option<f64>,
    /// Irregular runs: the seeds of the random phases, one realization each (not with `seed`).
    pub seeds: Option<Vec<WholeNumber>>,
    /// Irregular runs: the first seed (default 1) of `realizations` consecutive ones.
    pub seed: Option<WholeNumber>,
    /// Irregular runs: realizations from `seed` (default 1).
    pub realizations: Option<WholeNumber>,
    /// Irregular runs: simulated duration from t = 0, s (required for irregular runs).
    pub duration_s: Option<f64>,
    /// Irregular runs: the start discarded before the statistics, s (required).
    pub transient_s: Option<f64>,
    /// Irregular runs: the excitation ramp, s (default half the transient).
    pub ramp_s: Option<f64>,
    /// Irregular runs: Δt = Tp / n (default 100; not with `time_step_s`, which sets Δt of every run).
    pub steps_per_peak_period: Option<WholeNumber>,
    /// Irregular runs: wave components per realization (default: the fewest whose repeat period
    /// holds the duration, at least 200).
    pub component_count: Option<WholeNumber>,
    /// Irregular runs: each component's frequency drawn within its bin (default false).
    pub randomize_frequencies: Option<bool>,
    /// Irregular runs written step by step: indices of the sea states (`[sea_state]` first, then
    /// the `[power_matrix]` bins, Hm0-major), as in irregular_time_domain.csv.
    pub time_series_sea_states: Option<Vec<WholeNumber>>,
}

/// `[limits]`: the work and memory a case may ask for before anything is allocated
/// (docs/RELIABILITY.md). Raise them on purpose for a case known to be large.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Largest estimated peak memory of the run, bytes (default 4e9).
    pub maximum_memory_bytes: Option<f64>,
    /// Most panels on one mesh level of the section solver (default 10 000).
    pub maximum_panels_per_mesh: Option<WholeNumber>,
    /// Most time steps over all time-domain runs of the case (default 1e9).
    pub maximum_time_steps: Option<f64>,
    /// Most sea states: the `[sea_state]` and the `[power_matrix]` bins (default 10 000),
    /// checked before any spectrum is built.
    pub maximum_sea_states: Option<WholeNumber>,
    /// Most spectral points: models × sea states × quadrature nodes (default 1e8).
    pub maximum_spectral_points: Option<f64>,
    /// Largest spectrum or scatter CSV file, bytes (default 1e7), checked before it is read.
    pub maximum_spectral_file_bytes: Option<f64>,
}
