use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::CliError;

/// Arguments of `owc check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The case file (TOML) to validate.
    pub case: PathBuf,
}

/// Validates the case and its table; prints a one-paragraph summary when it is sound.
pub fn run(args: &CheckArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let case = owc_core::Case::from_file(&args.case)?;
    let (lo, hi) = case.hydrodynamics.frequency_range();
    let models: Vec<&str> = case.models.iter().map(|m| m.name()).collect();
    writeln!(
        stdout,
        "{}: valid case `{}`: {} wave frequencies from {:.4} to {:.4} rad/s (table {:.4}–{:.4} rad/s, {} DOFs), H = {} m, models {}",
        args.case.display(),
        case.name,
        case.omega_rad_s.len(),
        case.omega_rad_s[0],
        case.omega_rad_s[case.omega_rad_s.len() - 1],
        lo,
        hi,
        case.hydrodynamics.dofs.len(),
        case.wave_height_m,
        models.join(", ")
    )?;
    Ok(())
}
