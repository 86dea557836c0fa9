use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use owc_core::{Column, FrequencyDomainRow, Model};

use crate::CliError;

/// File name of the frequency-domain results.
pub const FREQUENCY_DOMAIN_FILE: &str = "frequency_domain.csv";

/// Arguments of `owc run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Folder for the results (created if needed) [default: output/<case file stem>].
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

/// Solves the case, then writes every result file; nothing is written if anything fails.
pub fn run(args: &RunArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let case = owc_core::Case::from_file(&args.case)?;
    let rows = owc_core::sweep::frequency_domain(&case)?;
    let directory = args
        .output
        .clone()
        .unwrap_or_else(|| crate::default_output_directory(&args.case));
    let path = directory.join(FREQUENCY_DOMAIN_FILE);
    write_csv_atomically(&path, &owc_core::frequency_domain_columns(), &rows)?;
    writeln!(
        stdout,
        "{}: wrote {} ({} rows)",
        case.name,
        path.display(),
        rows.len()
    )?;
    for model in &case.models {
        if let Some(best) = rows
            .iter()
            .filter(|r| r.model == *model)
            .max_by(|a, b| a.capture_width_ratio().total_cmp(&b.capture_width_ratio()))
        {
            summary(stdout, *model, best)?;
        }
    }
    Ok(())
}

fn summary(
    stdout: &mut dyn Write,
    model: Model,
    best: &FrequencyDomainRow,
) -> Result<(), CliError> {
    writeln!(
        stdout,
        "  {}: peak CWR {:.3} at T = {:.3} s (ω = {:.3} rad/s), P̄ = {:.4} W, |p̂| = {:.1} Pa",
        model.name(),
        best.capture_width_ratio(),
        owc_core::waves::period_from_omega(best.omega_rad_s),
        best.omega_rad_s,
        best.mean_power_w,
        best.pressure_pa.norm()
    )?;
    Ok(())
}

/// Writes a CSV file through a temporary sibling and a rename, so that a failure leaves no
/// half-written result behind.
pub fn write_csv_atomically<R>(
    path: &Path,
    columns: &[Column<R>],
    rows: &[R],
) -> Result<(), CliError> {
    let write_error = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(write_error)?;
    }
    let temporary = path.with_extension("csv.partial");
    let result = (|| -> std::io::Result<()> {
        let mut writer = csv::Writer::from_path(&temporary)?;
        writer.write_record(columns.iter().map(|c| c.name))?;
        for row in rows {
            writer.write_record(columns.iter().map(|c| (c.value)(row).render()))?;
        }
        writer.flush()?;
        Ok(())
    })();
    match result.and_then(|()| fs::rename(&temporary, path)) {
        Ok(()) => Ok(()),
        Err(source) => {
            let _ = fs::remove_file(&temporary);
            Err(write_error(source))
        }
    }
}
