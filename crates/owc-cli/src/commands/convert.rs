use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use owc_core::case::source::SYMMETRY_TOLERANCE_RANGE;
use owc_core::case::{parse_case_file, HydrodynamicsCase, SectionCase};
use owc_core::hydro::bemio::format_bemio;
use owc_core::hydro::capytaine::capytaine_dataset;
use owc_core::hydro::netcdf::format_netcdf3;
use owc_core::hydro::table::{format_table, read_table};
use owc_core::hydro::wamit::format_wamit;
use owc_core::hydro::{HydroDatabase, DEFAULT_SYMMETRY_TOLERANCE};
use owc_core::{Environment, Error, Number};

use crate::files::OutputFiles;
use crate::CliError;

/// Formats `owc convert` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Target {
    /// owc's hydrodynamic table (docs/HYDRO_TABLE.md): one CSV file.
    Owc,
    /// WAMIT `.1`, `.3`, `.hst`, a `.out` report, `.cfg` and `.mmx` (ULEN = 1 m; the output path is
    /// the stem; the piston is generalized mode 7, NEWMDS = 1).
    Wamit,
    /// Capytaine's NetCDF dataset (NetCDF3, 64-bit offset): one `.nc` file.
    Capytaine,
    /// WEC-Sim's BEMIO `.h5`: one body, the piston as generalized mode 7.
    Bemio,
}

/// Arguments of `owc convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// A case file (TOML: its coefficients, whatever their source; a section is solved) or an
    /// owc table (CSV).
    pub source: PathBuf,
    /// The format to write.
    #[arg(long, value_enum)]
    pub to: Target,
    /// The table file (`--to owc`), the WAMIT stem (`--to wamit`: STEM.1, .3, .hst, .out, .cfg, .mmx) or
    /// the NetCDF file (`--to capytaine`) or the `.h5` file (`--to bemio`); never a file the
    /// source reads.
    #[arg(short, long, value_name = "PATH")]
    pub output: PathBuf,
    /// Relative tolerance of the symmetry check of A and B, in [1e-12, 1], as the case field
    /// `hydrodynamics.symmetry_tolerance` [default: for a table 0.05; for a case its own field,
    /// which this option replaces].
    #[arg(long, value_name = "TOLERANCE", value_parser = parse_symmetry_tolerance)]
    pub symmetry_tolerance: Option<f64>,
}

/// ρ (kg/m³), g (m/s²) and the water depth (m) of the coefficients.
#[derive(Debug, Clone, Copy)]
struct Water {
    density_kg_m3: f64,
    gravity_m_s2: f64,
    depth_m: f64,
}

impl From<&Environment> for Water {
    fn from(e: &Environment) -> Water {
        Water {
            density_kg_m3: e.water_density_kg_m3,
            gravity_m_s2: e.gravity_m_s2,
            depth_m: e.water_depth_m,
        }
    }
}

fn parse_symmetry_tolerance(text: &str) -> Result<f64, String> {
    let (low, high) = SYMMETRY_TOLERANCE_RANGE;
    match text.trim().parse::<f64>() {
        Ok(tolerance) if (low..=high).contains(&tolerance) => Ok(tolerance),
        Ok(_) => Err(format!(
            "must be in [{}, {}] (relative asymmetry of A and B, as `hydrodynamics.symmetry_tolerance`)",
            Number(low),
            Number(high)
        )),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// A source, read and checked, not yet solved.
enum Source {
    /// An owc table, read.
    Table(HydroDatabase),
    /// A case's 2D section (the chamber and PTO are not needed to compute its coefficients).
    Section {
        /// The section, checked.
        case: SectionCase,
        /// The case's water depth h, m.
        water_depth_m: f64,
    },
    /// A case reading a table or BEM files (the device, `[chamber]`, `[pto]` and models are not
    /// needed: a plain hull converts).
    Case(Box<HydrodynamicsCase>),
}

/// Reads and checks the source (a section is not solved yet) and lists the files it reads.
fn read_source(source: &Path, symmetry_tolerance: Option<f64>) -> Result<(Source, Vec<PathBuf>), CliError> {
    if source.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) {
        let tolerance = symmetry_tolerance.unwrap_or(DEFAULT_SYMMETRY_TOLERANCE);
        let database = read_table(source, tolerance).map_err(|error| symmetry_hint(error, symmetry_tolerance))?;
        return Ok((Source::Table(database), vec![source.to_path_buf()]));
    }
    let text = std::fs::read_to_string(source).map_err(|e| {
        CliError::from(Error::Read {
            file: source.to_path_buf(),
            source: e,
        })
    })?;
    let file = parse_case_file(&text, source)?;
    let hydro = &file.hydrodynamics;
    if hydro.two_wall.is_some() || hydro.polygons.is_some() {
        let mut case = SectionCase::from_file(source)?;
        if let Some(tolerance) = symmetry_tolerance {
            case.symmetry_tolerance = tolerance;
        }
        let water_depth_m = file.environment.water_depth_m;
        let inputs = case.input_files.clone();
        return Ok((Source::Section { case, water_depth_m }, inputs));
    }
    let case = HydrodynamicsCase::from_file(source, symmetry_tolerance)?;
    let inputs = case.input_files.clone();
    Ok((Source::Case(Box::new(case)), inputs))
}

/// A table refused for its symmetry says how to relax the check from the command line.
fn symmetry_hint(error: Error, given: Option<f64>) -> CliError {
    match error {
        Error::Invalid { file, field, rule } if given.is_none() && rule.contains("symmetric within") => Error::Invalid {
            file,
            field,
            rule: format!(
                "{rule} (the default tolerance {} of `owc convert`; --symmetry-tolerance sets another, as a case's `hydrodynamics.symmetry_tolerance` does)",
                Number(DEFAULT_SYMMETRY_TOLERANCE)
            ),
        }
        .into(),
        other => other.into(),
    }
}

/// The coefficients of a source, the water they belong to and a line describing them.
fn coefficients(path: &Path, source: Source) -> Result<(HydroDatabase, Option<Water>, String), CliError> {
    match source {
        Source::Table(database) => Ok((database, None, format!("owc table {}", path.display()))),
        Source::Section { case, water_depth_m } => {
            let database = case.solve()?;
            let description = format!(
                "2D section of {} computed by owc's section solver: coefficients per {} m of width along the crests{}",
                path.display(),
                Number(case.model.width_m),
                if case.model.width_m == 1.0 {
                    " (per metre of width)"
                } else {
                    ""
                }
            );
            let water = Water {
                density_kg_m3: case.model.water_density_kg_m3,
                gravity_m_s2: case.model.gravity_m_s2,
                depth_m: water_depth_m,
            };
            Ok((database, Some(water), description))
        }
        Source::Case(case) => {
            let description = format!("coefficients of {} ({})", path.display(), case.source);
            let water = Water::from(&case.environment);
            Ok((case.database, Some(water), description))
        }
    }
}

/// The files `--output` names: the table, or the WAMIT files of the stem.
fn output_paths(args: &ConvertArgs) -> Result<Vec<PathBuf>, CliError> {
    if !crate::files::names_a_file(&args.output) {
        return Err(CliError::Output {
            option: "--output",
            path: args.output.clone(),
            reason: "it names no file (give the table's file name, or the WAMIT stem)".into(),
        });
    }
    Ok(match args.to {
        Target::Owc | Target::Capytaine | Target::Bemio => vec![args.output.clone()],
        Target::Wamit => WAMIT_EXTENSIONS
            .iter()
            .map(|ext| {
                let mut path = args.output.clone().into_os_string();
                path.push(".");
                path.push(ext);
                PathBuf::from(path)
            })
            .collect(),
    })
}

/// The WAMIT files written, in the order of [`format_wamit`]'s output.
const WAMIT_EXTENSIONS: [&str; 6] = ["1", "3", "hst", "out", "cfg", "mmx"];

/// Writes a case's or a table's coefficients as an owc table or as WAMIT files.
///
/// The source is read and checked and `--output` checked (never a file the source reads, its
/// folder usable) before any section is solved; the files are written together at the end.
pub fn run(args: &ConvertArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let (source, inputs) = read_source(&args.source, args.symmetry_tolerance)?;
    let outputs = OutputFiles::prepare("--output", &args.output, output_paths(args)?, &inputs)?;
    let (mut database, environment, description) = coefficients(&args.source, source)?;
    let dofs = database.dofs.iter().map(|d| d.name()).collect::<Vec<_>>().join(", ");
    if let Some(water) = environment {
        let meta = &mut database.metadata;
        meta.water_density_kg_m3.get_or_insert(water.density_kg_m3);
        meta.gravity_m_s2.get_or_insert(water.gravity_m_s2);
    }
    match args.to {
        Target::Owc => {
            database.metadata.notes.push(("converted_from".into(), description));
            if let Some(water) = environment {
                database.metadata.water_depth_m.get_or_insert(water.depth_m);
            }
            outputs.write(&[format_table(&database)])?;
            writeln!(
                stdout,
                "wrote {} ({} frequencies, DOFs {dofs})",
                args.output.display(),
                database.omega_rad_s.len()
            )?;
        }
        Target::Capytaine => {
            let depth = environment.map(|w| w.depth_m);
            let dataset = capytaine_dataset(&database, depth, &description);
            outputs.write(&[format_netcdf3(&dataset)])?;
            writeln!(
                stdout,
                "wrote {} (Capytaine NetCDF3, {} frequencies; radiating_dof {}: modes {} when read back)",
                args.output.display(),
                database.omega_rad_s.len(),
                database
                    .dofs
                    .iter()
                    .map(|&d| owc_core::hydro::capytaine::capytaine_dof_name(d))
                    .collect::<Vec<_>>()
                    .join(", "),
                (1..=database.dofs.len())
                    .map(|k| k.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            )?;
        }
        Target::Bemio => {
            let (rho, g, depth) = water_of(&args.source, &database, environment, "BEMIO .h5 files")?;
            let bytes = format_bemio(&database, rho, g, depth, &description, &args.output)?;
            outputs.write(&[bytes])?;
            writeln!(
                stdout,
                "wrote {} (BEMIO .h5, {} frequencies, DOFs {dofs} as modes {} of body1; ρ = {} kg/m³, g = {} m/s²)",
                args.output.display(),
                database.omega_rad_s.len(),
                database
                    .dofs
                    .iter()
                    .map(|&d| owc_core::hydro::bemio::bemio_mode(d).to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                Number(rho),
                Number(g)
            )?;
        }
        Target::Wamit => {
            let (rho, g, depth) = water_of(&args.source, &database, environment, "WAMIT files")?;
            let output = format_wamit(&database, rho, g, depth, &description);
            let written = outputs.write(&[
                output.radiation,
                output.excitation,
                output.hydrostatics,
                output.report,
                output.configuration,
                output.mass_matrices,
            ])?;
            let written: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
            writeln!(
                stdout,
                "wrote {} ({} frequencies, DOFs {dofs} as WAMIT modes {}; ULEN = 1 m, ρ = {} kg/m³, g = {} m/s²)",
                written.join(", "),
                database.omega_rad_s.len(),
                database
                    .dofs
                    .iter()
                    .map(|&d| owc_core::hydro::wamit::wamit_mode(d).to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                Number(rho),
                Number(g)
            )?;
        }
    }
    Ok(())
}

/// ρ (kg/m³), g (m/s²) and the depth (m, `None`: unknown or infinite) a normalized format is
/// written with: the case's, or the table's notes.
fn water_of(
    source: &Path,
    database: &HydroDatabase,
    environment: Option<Water>,
    format: &str,
) -> Result<(f64, f64, Option<f64>), CliError> {
    let meta = &database.metadata;
    match environment {
        Some(w) => Ok((w.density_kg_m3, w.gravity_m_s2, Some(w.depth_m))),
        None => match (meta.water_density_kg_m3, meta.gravity_m_s2) {
            (Some(rho), Some(g)) => Ok((rho, g, meta.water_depth_m)),
            _ => Err(Error::invalid(
                source,
                "water_density_kg_m3",
                format!("{format} are normalized by ρ and g: the table must state `# water_density_kg_m3` and `# gravity_m_s2` (or convert the case that uses it)"),
            )
            .into()),
        },
    }
}
