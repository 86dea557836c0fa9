use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::files::OutputFiles;
use crate::CliError;

/// Arguments of `owc hydro`.
#[derive(Debug, Args)]
pub struct HydroArgs {
    /// The case file (TOML) describing a section (`[hydrodynamics.two_wall]` or `.polygons`);
    /// `[chamber]` and `[pto]` are not needed (a plain hull has no piston).
    pub case: PathBuf,
    /// Where to write the table, never a file the case reads [default: output/<case file
    /// stem>/hydro.csv].
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Computes the section's coefficients at the case frequencies and writes them as a table;
/// `--output` is checked (never a file the case reads, its folder usable) before the solve.
pub fn run(args: &HydroArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let case = owc_core::case::SectionCase::from_file(&args.case)?;
    let path = args
        .output
        .clone()
        .unwrap_or_else(|| crate::default_output_directory(&args.case).join("hydro.csv"));
    let output = OutputFiles::prepare("--output", &path, vec![path.clone()], &case.input_files)?;
    let database = case.solve()?;
    output.write(&[owc_core::hydro::table::format_table(&database)])?;
    writeln!(
        stdout,
        "{}: wrote {} ({} frequencies, DOFs {})",
        case.name,
        path.display(),
        database.omega_rad_s.len(),
        database.dofs.iter().map(|d| d.name()).collect::<Vec<_>>().join(", ")
    )?;
    Ok(())
}
