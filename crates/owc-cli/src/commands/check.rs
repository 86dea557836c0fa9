use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use owc_core::case::CoefficientSource;

use crate::CliError;

/// Arguments of `owc check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The case file (TOML) to validate.
    pub case: PathBuf,
}

/// Validates the case and its table and estimates its work, solving nothing; prints a summary
/// when it is sound.
pub fn run(args: &CheckArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let case = owc_core::CheckedCase::from_file(&args.case)?;
    let models: Vec<&str> = case.models.iter().map(|m| m.name()).collect();
    let source = match &case.source {
        CoefficientSource::Section(model) => {
            format!("section solved at the case frequencies, {} DOFs", model.dofs().len())
        }
        CoefficientSource::Table { database, .. } | CoefficientSource::Database(database) => {
            let (lo, hi) = database.frequency_range();
            format!("table {lo:.4}–{hi:.4} rad/s, {} DOFs", database.dofs.len())
        }
    };
    writeln!(
        stdout,
        "{}: valid case `{}`: {} wave frequencies from {:.4} to {:.4} rad/s ({source}), H = {} m, models {}",
        args.case.display(),
        case.name,
        case.omega_rad_s.len(),
        case.omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
        case.omega_rad_s.iter().copied().fold(0.0, f64::max),
        owc_core::Number(case.wave_height_m),
        models.join(", ")
    )?;
    writeln!(stdout, "  work: {}", case.work)?;
    writeln!(
        stdout,
        "  limits: {} panels per mesh, {} time steps, {} of memory ([limits] raises them)",
        case.limits.maximum_panels_per_mesh,
        owc_core::Number(case.limits.maximum_time_steps),
        owc_core::case::limits::Bytes(case.limits.maximum_memory_bytes)
    )?;
    Ok(())
}
