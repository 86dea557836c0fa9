//! The BEM coefficient sources of `[hydrodynamics]`: `format = "wamit"`, `"nemoh"`,
//! `"capytaine"`, `"bemio"` or `"aqwa"` with
//! `files`, the DOF map `modes` and the options of docs/HYDRO_FORMATS.md, checked and read into a
//! [`HydroDatabase`].

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use crate::case::checks::Checker;
use crate::case::file::{ChamberSection, HydrodynamicsSection};
use crate::dof::Dof;
use crate::environment::Environment;
use crate::error::{Error, Number, Result};
use crate::hydro::aqwa::{run_file, AqwaTables};
use crate::hydro::aqwa_lis::read_run;
use crate::hydro::bemio::read_bemio;
use crate::hydro::capytaine::read_capytaine;
use crate::hydro::hygiene::{HygieneOptions, HygieneReport};
use crate::hydro::modes::{ImportOptions, ModeMap, ModeTable, PistonEvidence, PistonMode, MAXIMUM_MODES};
use crate::hydro::nemoh::{read_nemoh, NemohFiles};
use crate::hydro::wamit::{read_wamit, FirstColumn, WamitFiles, WamitOptions, LENGTH_SCALE_RANGE_M};
use crate::hydro::HydroDatabase;

/// A BEM program's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BemFormat {
    /// WAMIT `.1`, `.3`/`.2`, `.hst`, `.out`.
    Wamit,
    /// Nemoh `RadiationCoefficients.tec`, `ExcitationForce.tec`, `KH.dat`.
    Nemoh,
    /// Capytaine's NetCDF export (`.nc`, NetCDF3 or NetCDF4).
    Capytaine,
    /// WEC-Sim's BEMIO `.h5`.
    Bemio,
    /// ANSYS AQWA-LINE's ASCII database `.AH1`.
    Aqwa,
}

impl BemFormat {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            BemFormat::Wamit => "wamit",
            BemFormat::Nemoh => "nemoh",
            BemFormat::Capytaine => "capytaine",
            BemFormat::Bemio => "bemio",
            BemFormat::Aqwa => "aqwa",
        }
    }
}

/// The `[hydrodynamics]` fields that belong to BEM files only, as given.
pub(crate) fn bem_fields_given(hydro: &HydrodynamicsSection) -> Vec<&'static str> {
    [
        ("modes", hydro.modes.is_some()),
        ("reference_point_m", hydro.reference_point_m.is_some()),
        ("heading_deg", hydro.heading_deg.is_some()),
        ("length_scale_m", hydro.length_scale_m.is_some()),
        ("iperout", hydro.iperout.is_some()),
        ("rotational_modes", hydro.rotational_modes.is_some()),
        ("hydrostatic_stiffness", hydro.hydrostatic_stiffness.is_some()),
        ("piston_mode", hydro.piston_mode.is_some()),
        ("lid_centre_x_m", hydro.lid_centre_x_m.is_some()),
        ("aqwa_tables", hydro.aqwa_tables.is_some()),
    ]
    .into_iter()
    .filter_map(|(name, given)| given.then_some(name))
    .collect()
}

/// How far from owc's origin the files' reference point may lie, in water depths: farther, it
/// is not the reference of a body floating at the origin, and moving the coefficients to the
/// origin (entries times x_r, z_r and their squares) would lose their meaning.
pub const MAXIMUM_REFERENCE_DISTANCE_DEPTHS: f64 = 1e3;

/// The checked options of a BEM source.
#[derive(Debug, Clone, PartialEq)]
pub struct BemSource {
    /// The format.
    pub format: BemFormat,
    /// The WAMIT stem or Nemoh directory, resolved against the case file.
    pub path: PathBuf,
    /// How the files' modes become owc's DOFs.
    pub import: ImportOptions,
    /// WAMIT's reading options (ρ, g, depth, ULEN, IPEROUT, rotational modes).
    pub wamit: WamitOptions,
    /// `hydrodynamics.piston_mode` as the case states it (`None`: detected from the files).
    pub piston_mode: Option<StatedPistonMode>,
    /// The lid centre for a piston relative to the hull, if the case gives one.
    pub lid_centre: Option<LidCentre>,
    /// Whether the case gave `reference_point_m` (a file that records its rotation centre is
    /// checked against it, else supplies it).
    pub reference_point_given: bool,
    /// `hydrodynamics.aqwa_tables` as stated (`None`: the `.AH1` where it exists, else the `.LIS`).
    pub aqwa_tables: Option<AqwaTables>,
}

/// `hydrodynamics.piston_mode` as stated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatedPistonMode {
    /// `absolute`: the free surface's own heave.
    Absolute,
    /// `relative_to_hull`: a lid's heave relative to the hull.
    RelativeToHull,
}

impl StatedPistonMode {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            StatedPistonMode::Absolute => "absolute",
            StatedPistonMode::RelativeToHull => "relative_to_hull",
        }
    }
}

/// The lid centre x_c of a piston relative to the hull, and the case field it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LidCentre {
    /// x_c in owc's axes, m.
    pub x_m: f64,
    /// `hydrodynamics.lid_centre_x_m` or `chamber.centroid_x_m`.
    pub field: &'static str,
}

impl BemSource {
    /// Reads the files into a table over their modes; the path is the main file read (the `.1`,
    /// or the `.out` when only the report was kept).
    pub fn read_modes(&self) -> Result<(PathBuf, ModeTable)> {
        match self.format {
            BemFormat::Wamit => {
                let files = WamitFiles::from_stem(&self.path);
                let origin = match &files.report {
                    Some(report) if !files.radiation.exists() => report.clone(),
                    _ => files.radiation.clone(),
                };
                Ok((origin, read_wamit(&files, &self.wamit)?))
            }
            BemFormat::Nemoh => {
                let files = NemohFiles::from_directory(&self.path);
                Ok((files.radiation.clone(), read_nemoh(&files)?))
            }
            BemFormat::Capytaine => Ok((self.path.clone(), read_capytaine(&self.path)?.table)),
            BemFormat::Bemio => Ok((
                self.path.clone(),
                read_bemio(&self.path, self.wamit.water_density_kg_m3, self.wamit.gravity_m_s2)?,
            )),
            BemFormat::Aqwa => {
                let path = run_file(&self.path, self.aqwa_tables);
                Ok((path.clone(), read_run(&path)?.table))
            }
        }
    }

    /// The file the coefficients' water depth and gravity come from: WAMIT's `.out` report,
    /// when there is one (`None` otherwise: the main file).
    pub fn metadata_file(&self) -> Option<PathBuf> {
        match self.format {
            BemFormat::Wamit => WamitFiles::from_stem(&self.path).report,
            BemFormat::Nemoh | BemFormat::Capytaine | BemFormat::Bemio | BemFormat::Aqwa => None,
        }
    }

    /// The file the hydrostatics came from (the `.hst`, `KH.dat` or `.out`), for messages.
    fn hydrostatics_file(&self, origin: &Path) -> PathBuf {
        let hydrostatics = match self.format {
            BemFormat::Wamit => WamitFiles::from_stem(&self.path).hydrostatics,
            BemFormat::Nemoh => NemohFiles::from_directory(&self.path).hydrostatics,
            BemFormat::Capytaine | BemFormat::Bemio | BemFormat::Aqwa => None,
        };
        hydrostatics.unwrap_or_else(|| origin.to_path_buf())
    }

    /// Reads the files and picks owc's DOFs, the piston in owc's absolute convention (not yet
    /// [`HydroDatabase::check`]ed); the convention used and why is a `piston_mode` note.
    pub fn read(&self) -> Result<(PathBuf, HydroDatabase)> {
        if self.format == BemFormat::Capytaine {
            let run = read_capytaine(&self.path)?;
            // A Capytaine lid dof is a generalized mode too: the same convention rules.
            let (piston_mode, note) = self.piston_mode(&self.path, &run.table)?;
            let import = ImportOptions {
                reference_point_m: run.reference_point_m(&self.path, &self.import, self.reference_point_given)?,
                piston_mode,
                ..self.import.clone()
            };
            let mut database = run.table.to_database(&self.path, &import)?;
            if let Some(note) = note {
                database.metadata.notes.push(("piston_mode".into(), note));
            }
            return Ok((self.path.clone(), database));
        }
        if self.format == BemFormat::Aqwa {
            let path = run_file(&self.path, self.aqwa_tables);
            let run = read_run(&path)?;
            run.check_modes(&path, &self.import)?;
            let (piston_mode, note) = self.piston_mode(&path, &run.table)?;
            // AQWA's coefficients are about each structure's COG: the mapped pitch's is the
            // reference point.
            let import = ImportOptions {
                reference_point_m: run.reference_point_m(&path, &self.import, self.reference_point_given)?,
                piston_mode,
                ..self.import.clone()
            };
            let mut database = run.table.to_database(&path, &import)?;
            if let Some(note) = note {
                database.metadata.notes.push(("piston_mode".into(), note));
            }
            return Ok((path, database));
        }
        let (origin, table) = self.read_modes()?;
        let (piston_mode, note) = self.piston_mode(&origin, &table)?;
        let import = ImportOptions {
            piston_mode,
            ..self.import.clone()
        };
        let mut database = table.to_database(&origin, &import)?;
        if let Some(note) = note {
            database.metadata.notes.push(("piston_mode".into(), note));
        }
        Ok((origin, database))
    }

    /// The files' piston convention: the stated one checked against the hydrostatics, or the one
    /// they show; a note saying which and why. Only a piston mapped with heave or pitch has a
    /// convention to choose (with the hull held fixed both read the same).
    fn piston_mode(&self, origin: &Path, table: &ModeTable) -> Result<(PistonMode, Option<String>)> {
        let mode_of = |dof: Dof| self.import.modes.entries.iter().find(|e| e.0 == dof).map(|e| e.1);
        let (Some(piston), heave, pitch) = (mode_of(Dof::Piston), mode_of(Dof::Heave), mode_of(Dof::Pitch)) else {
            return Ok((PistonMode::Absolute, None));
        };
        // A mode the files lack is refused by the DOF map, naming the modes they have.
        if (heave.is_none() && pitch.is_none()) || table.mode_index(piston).is_none() {
            return Ok((PistonMode::Absolute, None));
        }
        let hydrostatics = self.hydrostatics_file(origin);
        let evidence = heave.map_or(PistonEvidence::Undetermined { stiffness: None }, |h| {
            table.piston_evidence(h, piston)
        });
        let h = heave.unwrap_or(3);
        let values = |c_hp: f64, c_pp: f64| {
            format!(
                "C({h}, {piston}) = {} N/m, C({piston}, {piston}) = {} N/m",
                Number::significant(c_hp, 5),
                Number::significant(c_pp, 5)
            )
        };
        let invalid = |rule: String| Error::invalid(&hydrostatics, "piston_mode", rule);
        let (detected, shown) = match evidence {
            PistonEvidence::Absolute {
                heave_piston,
                piston_piston,
            } => (Some(StatedPistonMode::Absolute), values(heave_piston, piston_piston)),
            PistonEvidence::RelativeToHull {
                heave_piston,
                piston_piston,
            } => (
                Some(StatedPistonMode::RelativeToHull),
                values(heave_piston, piston_piston),
            ),
            PistonEvidence::Undetermined { stiffness } => (
                None,
                stiffness.map_or_else(|| "no hydrostatics for these modes".to_string(), |(a, b)| values(a, b)),
            ),
        };
        let mark = |mode: StatedPistonMode| match mode {
            StatedPistonMode::Absolute => "an absolute piston has C(heave, piston) = 0",
            StatedPistonMode::RelativeToHull => {
                "a lid relative to the hull has C(heave, lid) = C(lid, lid) = ρ g S_lid"
            }
        };
        let (mode, how) = match (self.piston_mode, detected) {
            (Some(stated), Some(detected)) if stated != detected => {
                return Err(invalid(format!(
                    "`{}` contradicts the files' hydrostatics ({shown}): {}, so mode {piston} is `{}`; state that, or correct the files",
                    stated.name(),
                    mark(detected),
                    detected.name()
                )))
            }
            (Some(stated), Some(_)) => (stated, format!("stated; the hydrostatics agree: {shown}")),
            (Some(stated), None) => (stated, format!("stated; the hydrostatics cannot tell ({shown})")),
            (None, Some(detected)) => (
                detected,
                format!("detected from the hydrostatics: {shown}, {}", mark(detected)),
            ),
            (None, None) => {
                return Err(invalid(format!(
                    "the files' hydrostatics cannot tell whether mode {piston} is the free surface's own heave or a lid's heave relative to the hull ({shown}; {}, {}): state `hydrodynamics.piston_mode = \"absolute\"` or `\"relative_to_hull\"` (WAMIT generalized lid modes and Capytaine lid dofs are relative to the hull)",
                    mark(StatedPistonMode::Absolute),
                    mark(StatedPistonMode::RelativeToHull)
                )))
            }
        };
        match mode {
            StatedPistonMode::Absolute => Ok((PistonMode::Absolute, Some(format!("absolute ({how})")))),
            StatedPistonMode::RelativeToHull => {
                let (x_c, field) = match (self.lid_centre, pitch) {
                    (Some(centre), _) => (centre.x_m, centre.field),
                    (None, None) => (0.0, "not needed without pitch"),
                    (None, Some(_)) => {
                        return Err(invalid(
                            "a lid relative to the hull with pitch needs the lid centre: give `hydrodynamics.lid_centre_x_m` or `[chamber]` with `centroid_x_m`".into(),
                        ))
                    }
                };
                Ok((
                    PistonMode::RelativeToHull { lid_centre_x_m: x_c },
                    Some(format!(
                        "relative_to_hull ({how}); moved to owc's absolute piston ξw = ξ_lid,rel + ξ3 − x_c ξ5 with x_c = {} m ({field})",
                        Number::significant(x_c, 6)
                    )),
                ))
            }
        }
    }
}

/// Checks the BEM fields of `[hydrodynamics]` (`files` is given).
pub(crate) fn bem_source(
    check: &Checker<'_>,
    hydro: &HydrodynamicsSection,
    environment: &Environment,
    chamber: Option<&ChamberSection>,
) -> Result<BemSource> {
    let format = bem_format(check, hydro)?;
    let files = hydro.files.as_deref().unwrap_or_default();
    let path = check.path.parent().unwrap_or(Path::new("")).join(files);
    let entries = dof_map(check, hydro, format)?;
    let reference_point_m = match &hydro.reference_point_m {
        Some(point) => reference_point(check, point, environment.water_depth_m)?,
        None => [0.0, 0.0],
    };
    let heading_deg = heading_deg(check, hydro)?;
    let hydrostatic_stiffness = hydrostatic_stiffness(check, hydro, &entries)?;
    let wamit = wamit_options(check, hydro, environment)?;
    let piston_mode = stated_piston_mode(check, hydro, &entries)?;
    let lid_centre = lid_centre(check, hydro, chamber)?;
    Ok(BemSource {
        format,
        path,
        import: ImportOptions {
            modes: ModeMap { entries },
            reference_point_m,
            heading_deg,
            hydrostatic_stiffness,
            piston_mode: PistonMode::Absolute,
        },
        wamit,
        piston_mode,
        lid_centre,
        reference_point_given: hydro.reference_point_m.is_some(),
        aqwa_tables: aqwa_tables(check, hydro, format)?,
    })
}

/// `hydrodynamics.aqwa_tables`, which belongs to `format = "aqwa"`.
fn aqwa_tables(check: &Checker<'_>, hydro: &HydrodynamicsSection, format: BemFormat) -> Result<Option<AqwaTables>> {
    let Some(name) = hydro.aqwa_tables.as_deref() else {
        return Ok(None);
    };
    let field = "hydrodynamics.aqwa_tables";
    if format != BemFormat::Aqwa {
        return Err(check.invalid(
            field,
            format!(
                "belongs to AQWA runs (`format = \"aqwa\"`), not to {} files",
                format.name()
            ),
        ));
    }
    match name {
        "database" => Ok(Some(AqwaTables::Database)),
        "listing" => Ok(Some(AqwaTables::Listing)),
        other => Err(check.invalid(
            field,
            format!(
                "`{}` is not an AQWA file; expected `database` (the .AH1) or `listing` (the .LIS)",
                crate::error::compact_numbers(&other.chars().take(40).collect::<String>())
            ),
        )),
    }
}

/// `hydrodynamics.piston_mode`, which needs the piston in the DOF map.
fn stated_piston_mode(
    check: &Checker<'_>,
    hydro: &HydrodynamicsSection,
    entries: &[(Dof, usize)],
) -> Result<Option<StatedPistonMode>> {
    let Some(name) = hydro.piston_mode.as_deref() else {
        return Ok(None);
    };
    let field = "hydrodynamics.piston_mode";
    let mode = match name {
        "absolute" => StatedPistonMode::Absolute,
        "relative_to_hull" => StatedPistonMode::RelativeToHull,
        other => {
            return Err(check.invalid(
                field,
                format!(
                    "`{}` is not a piston convention; expected `absolute` (the free surface's own heave) or `relative_to_hull` (a lid's heave relative to the hull)",
                    crate::error::compact_numbers(&other.chars().take(40).collect::<String>())
                ),
            ))
        }
    };
    if !entries.iter().any(|e| e.0 == Dof::Piston) {
        return Err(check.invalid(field, "the DOF map `modes` names no piston".into()));
    }
    Ok(Some(mode))
}

/// The lid centre: `hydrodynamics.lid_centre_x_m`, else the chamber's `centroid_x_m` (0 when the
/// chamber leaves it out); both given must agree (the lid is the chamber's free surface).
fn lid_centre(
    check: &Checker<'_>,
    hydro: &HydrodynamicsSection,
    chamber: Option<&ChamberSection>,
) -> Result<Option<LidCentre>> {
    let chamber_x = chamber.map(|c| c.centroid_x_m.unwrap_or(0.0));
    match hydro.lid_centre_x_m {
        Some(x) => {
            let x = check.finite("hydrodynamics.lid_centre_x_m", x, "m")?;
            if let Some(c) = chamber_x.filter(|c| (c - x).abs() > 1e-9 * (1.0 + x.abs())) {
                return Err(check.invalid(
                    "hydrodynamics.lid_centre_x_m",
                    format!(
                        "{} m differs from `chamber.centroid_x_m` = {} m: the lid is the chamber's free surface",
                        Number(x),
                        Number(c)
                    ),
                ));
            }
            Ok(Some(LidCentre {
                x_m: x,
                field: "hydrodynamics.lid_centre_x_m",
            }))
        }
        None => Ok(chamber_x.map(|x| LidCentre {
            x_m: x,
            field: "chamber.centroid_x_m",
        })),
    }
}

/// The same checks as [`bem_source`] for options given outside a case file (the Python
/// module's `read_wamit` and `read_nemoh`): `origin` stands for the file in messages and `files`
/// is taken as given; faults name the `hydrodynamics.` field of the option.
pub fn check_bem_source(origin: &Path, hydro: &HydrodynamicsSection, environment: &Environment) -> Result<BemSource> {
    let mut source = bem_source(&Checker { path: origin }, hydro, environment, None)?;
    source.path = PathBuf::from(hydro.files.as_deref().unwrap_or_default());
    Ok(source)
}

/// The BEM source of `hydro` given outside a case file (as [`check_bem_source`]: `origin` stands
/// for the file in messages), read, through the hygiene stage and checked: what a case with these
/// `[hydrodynamics]` fields would hold, and the report of what the hygiene changed.
pub fn read_checked_bem_source(
    origin: &Path,
    hydro: &HydrodynamicsSection,
    environment: &Environment,
    symmetry_tolerance: f64,
) -> Result<(PathBuf, HydroDatabase, HygieneReport)> {
    let check = Checker { path: origin };
    let source = check_bem_source(origin, hydro, environment)?;
    let hygiene = check.hygiene_options(hydro, symmetry_tolerance)?;
    read_bem_source(&check, &source, &hygiene, symmetry_tolerance)
}

/// `hydrodynamics.format` of `files`, and no WAMIT-only field with Nemoh files.
fn bem_format(check: &Checker<'_>, hydro: &HydrodynamicsSection) -> Result<BemFormat> {
    let format = match hydro.format.as_deref() {
        Some("wamit") => BemFormat::Wamit,
        Some("nemoh") => BemFormat::Nemoh,
        Some("capytaine") => BemFormat::Capytaine,
        Some("bemio") => BemFormat::Bemio,
        Some("aqwa") => BemFormat::Aqwa,
        Some(other) => {
            return Err(check.invalid(
                "hydrodynamics.format",
                format!(
                    "`{}` is not a format of `files`; expected `wamit`, `nemoh`, `capytaine`, `bemio` or `aqwa` (`owc` tables go in `table`)",
                    crate::error::compact_numbers(&other.chars().take(40).collect::<String>())
                ),
            ))
        }
        None => {
            return Err(check.invalid(
                "hydrodynamics.format",
                "`files` needs `format = \"wamit\"`, `\"nemoh\"`, `\"capytaine\"`, `\"bemio\"` or `\"aqwa\"`".into(),
            ))
        }
    };
    if format != BemFormat::Wamit {
        for (name, given) in [
            ("length_scale_m", hydro.length_scale_m.is_some()),
            ("iperout", hydro.iperout.is_some()),
            ("rotational_modes", hydro.rotational_modes.is_some()),
        ] {
            if given {
                return Err(check.invalid(
                    &format!("hydrodynamics.{name}"),
                    format!(
                        "belongs to WAMIT files; {} files hold dimensional values over ω",
                        format.name()
                    ),
                ));
            }
        }
    }
    Ok(format)
}

/// The DOF map `hydrodynamics.modes`: (owc DOF, mode of the files), in owc's DOF order, each
/// mode used once.
fn dof_map(check: &Checker<'_>, hydro: &HydrodynamicsSection, format: BemFormat) -> Result<Vec<(Dof, usize)>> {
    let Some(modes) = &hydro.modes else {
        return Err(check.invalid(
            "hydrodynamics.modes",
            format!(
                "BEM files need a DOF map: which mode of the files each owc DOF is, e.g. {}",
                match format {
                    BemFormat::Wamit => "`modes = { surge = 1, heave = 3, pitch = 5, piston = 7 }`",
                    BemFormat::Nemoh => "`modes = { surge = 1, heave = 2, pitch = 3, piston = 4 }` (zone order)",
                    BemFormat::Capytaine => "`modes = { surge = 1, heave = 3, pitch = 5, piston = 7 }` (the order of `radiating_dof`, from 1)",
                    BemFormat::Bemio => "`modes = { surge = 1, heave = 3, pitch = 5, piston = 7 }` (the run's DOFs, body 1 first)",
                    BemFormat::Aqwa => "`modes = { surge = 1, heave = 3, pitch = 5, piston = 9 }` (structure k's X, Z, RY are modes 6k−5, 6k−3, 6k−1; the piston a lid structure's Z)",
                }
            ),
        ));
    };
    let mut entries = Vec::new();
    for (name, &mode) in modes {
        let field = format!("hydrodynamics.modes.{name}");
        let dof = Dof::from_name(name).ok_or_else(|| {
            check.invalid(
                &field,
                format!(
                    "`{}` is not an owc DOF; expected surge, heave, pitch or piston",
                    name.chars().take(40).collect::<String>()
                ),
            )
        })?;
        let mode = check.count(&field, mode, 1, MAXIMUM_MODES, "(a mode number of the files)")?;
        if let Some((other, _)) = entries.iter().find(|(_, m)| *m == mode) {
            return Err(check.invalid(&field, format!("mode {mode} is already {other}")));
        }
        entries.push((dof, mode));
    }
    if entries.is_empty() {
        return Err(check.invalid("hydrodynamics.modes", "the DOF map names no DOF".into()));
    }
    entries.sort();
    Ok(entries)
}

/// `hydrodynamics.reference_point_m`: [x, z] (m), above the seabed and within
/// [`MAXIMUM_REFERENCE_DISTANCE_DEPTHS`] water depths of owc's origin.
fn reference_point(check: &Checker<'_>, point: &[f64], depth_m: f64) -> Result<[f64; 2]> {
    let field = "hydrodynamics.reference_point_m";
    let [x, z] = check.array::<2>(field, point, "[x, z] in m")?;
    let limit = MAXIMUM_REFERENCE_DISTANCE_DEPTHS * depth_m;
    for (k, value) in [x, z].into_iter().enumerate() {
        if value.abs() > limit {
            return Err(check.invalid(
                &format!("{field}[{k}]"),
                format!(
                    "{} m lies more than {} water depths ({} m) from owc's reference point (0, 0): not the reference of a body floating there",
                    Number(value),
                    Number(MAXIMUM_REFERENCE_DISTANCE_DEPTHS),
                    Number::significant(limit, 6)
                ),
            ));
        }
    }
    if z < -depth_m {
        return Err(check.invalid(
            &format!("{field}[1]"),
            format!("z = {} m lies below the seabed z = −{} m", Number(z), Number(depth_m)),
        ));
    }
    Ok([x, z])
}

/// `hydrodynamics.heading_deg`: 0 or 180°.
fn heading_deg(check: &Checker<'_>, hydro: &HydrodynamicsSection) -> Result<f64> {
    let heading_deg = match hydro.heading_deg {
        None => 0.0,
        Some(h) if h == 0.0 || h == 180.0 => h,
        Some(h) => {
            return Err(check.invalid(
                "hydrodynamics.heading_deg",
                format!(
                    "must be 0 (the files' waves towards +x are owc's) or 180 (towards the files' −x: owc mirrors x), got {}",
                    Number(h)
                ),
            ))
        }
    };
    Ok(heading_deg)
}

/// `hydrodynamics.hydrostatic_stiffness`, SI, over the mapped DOFs `entries` (`None` when the
/// files' own is used).
fn hydrostatic_stiffness(
    check: &Checker<'_>,
    hydro: &HydrodynamicsSection,
    entries: &[(Dof, usize)],
) -> Result<Option<DMatrix<f64>>> {
    let n = entries.len();
    let hydrostatic_stiffness = match &hydro.hydrostatic_stiffness {
        None => None,
        Some(rows) => {
            let field = "hydrodynamics.hydrostatic_stiffness";
            let names: Vec<&str> = entries.iter().map(|e| e.0.name()).collect();
            if rows.len() != n {
                return Err(check.invalid(
                    field,
                    format!(
                        "must be {n}×{n} over the mapped DOFs ({}), got {} rows",
                        names.join(", "),
                        rows.len()
                    ),
                ));
            }
            let mut c = DMatrix::zeros(n, n);
            for (i, row) in rows.iter().enumerate() {
                if row.len() != n {
                    return Err(check.invalid(
                        &format!("{field}[{i}]"),
                        format!(
                            "must hold {n} numbers (one per mapped DOF: {}), got {}",
                            names.join(", "),
                            row.len()
                        ),
                    ));
                }
                for (j, &v) in row.iter().enumerate() {
                    c[(i, j)] = check.finite(&format!("{field}[{i}][{j}]"), v, "SI (N/m, N, N·m/rad)")?;
                }
            }
            Some(c)
        }
    };
    Ok(hydrostatic_stiffness)
}

/// WAMIT's reading options: ρ, g and depth of the case, and `length_scale_m`, `iperout`,
/// `rotational_modes` when given.
fn wamit_options(check: &Checker<'_>, hydro: &HydrodynamicsSection, environment: &Environment) -> Result<WamitOptions> {
    let mut wamit = WamitOptions::new(
        environment.water_density_kg_m3,
        environment.gravity_m_s2,
        environment.water_depth_m,
    );
    if let Some(l) = hydro.length_scale_m {
        let field = "hydrodynamics.length_scale_m";
        check.positive(field, l, "m")?;
        wamit.length_scale_m = Some(check.within(
            field,
            l,
            LENGTH_SCALE_RANGE_M,
            "m (WAMIT's ULEN: a millimetre model to a 10 km structure)",
        )?);
    }
    if let Some(code) = hydro.iperout {
        wamit.first_column = FirstColumn::from_iperout(code.0).ok_or_else(|| {
            check.invalid(
                "hydrodynamics.iperout",
                format!(
                    "must be 1 (period, s), 2 (ω, rad/s), 3 (ω²L/g) or 4 (kL), got {}",
                    code.0
                ),
            )
        })?;
    }
    if let Some(list) = &hydro.rotational_modes {
        wamit.rotational_modes = list
            .iter()
            .enumerate()
            .map(|(k, &m)| {
                check.count(
                    &format!("hydrodynamics.rotational_modes[{k}]"),
                    m,
                    1,
                    MAXIMUM_MODES,
                    "(a mode number)",
                )
            })
            .collect::<Result<_>>()?;
    }
    Ok(wamit)
}

/// Reads a BEM source, passes it through the hygiene stage and checks it; a file that cannot be
/// read, or a DOF map the files do not fit, is named with its case field.
pub(crate) fn read_bem_source(
    check: &Checker<'_>,
    source: &BemSource,
    hygiene: &HygieneOptions,
    symmetry_tolerance: f64,
) -> Result<(PathBuf, HydroDatabase, HygieneReport)> {
    let (origin, database) = source.read().map_err(|error| match error {
        Error::Read { file, source: io } => check.invalid(
            "hydrodynamics.files",
            format!("cannot read the {} file {}: {io}", source.format.name(), file.display()),
        ),
        Error::Invalid { file, field, rule }
            if [
                "modes",
                "reference_point_m",
                "heading_deg",
                "hydrostatic_stiffness",
                "piston_mode",
                "lid_centre_x_m",
            ]
            .iter()
            .any(|f| field.starts_with(f)) =>
        {
            check.invalid(
                &format!("hydrodynamics.{field}"),
                format!("{rule} (in {})", file.display()),
            )
        }
        other => other,
    })?;
    let (database, report) = super::clean_and_check(check, &origin, database, hygiene, symmetry_tolerance)?;
    Ok((origin, database, report))
}
