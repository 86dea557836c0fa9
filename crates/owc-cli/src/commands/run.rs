use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use owc_core::{Column, Model, ResponseRow};

use crate::CliError;

/// File name of the frequency-domain results.
pub const FREQUENCY_DOMAIN_FILE: &str = "frequency_domain.csv";
/// File name of the time-domain summary.
pub const TIME_DOMAIN_FILE: &str = "time_domain.csv";
/// File name of the side-by-side comparison.
pub const COMPARISON_FILE: &str = "comparison.csv";

/// Arguments of `owc run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Folder for the results (created if needed) [default: output/<case file stem>].
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// No progress bar on stderr (it shows only on a terminal anyway).
    #[arg(short, long)]
    pub quiet: bool,
}

/// Name of the time-series file of one model and frequency.
pub fn time_series_file(model: Model, omega_rad_s: f64) -> String {
    format!("time_series_{}_omega_{omega_rad_s:.4}.csv", model.name())
}

/// Solves the case, then writes every result file; nothing is written if a solve fails.
pub fn run(args: &RunArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let case = owc_core::Case::from_file(&args.case)?;
    let frequency_rows = if case.solve_frequency_domain {
        Some(owc_core::sweep::frequency_domain(&case)?)
    } else {
        None
    };
    let time_results = match &case.time_domain {
        None => None,
        Some(options) => {
            let tasks = (case.models.len() * case.omega_rad_s.len()) as u64;
            let bar = if !args.quiet && std::io::stderr().is_terminal() {
                let bar = indicatif::ProgressBar::new(tasks);
                if let Ok(style) = indicatif::ProgressStyle::with_template(
                    "time domain {bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left",
                ) {
                    bar.set_style(style);
                }
                bar
            } else {
                indicatif::ProgressBar::hidden()
            };
            let results = owc_core::sweep::time_domain(&case, options, &|| bar.inc(1));
            bar.finish_and_clear();
            Some(results?)
        }
    };

    let directory = args
        .output
        .clone()
        .unwrap_or_else(|| crate::default_output_directory(&args.case));
    let mut written = Vec::new();
    if let Some(rows) = &frequency_rows {
        let path = directory.join(FREQUENCY_DOMAIN_FILE);
        write_csv_atomically(&path, &owc_core::frequency_domain_columns(), rows)?;
        written.push(path);
    }
    if let Some(results) = &time_results {
        let path = directory.join(TIME_DOMAIN_FILE);
        write_csv_atomically(&path, &owc_core::time_domain_columns(), &results.rows)?;
        written.push(path);
        if let Some(rows) = &frequency_rows {
            let path = directory.join(COMPARISON_FILE);
            write_csv_atomically(
                &path,
                &owc_core::comparison_columns(),
                &owc_core::sweep::compare(rows, &results.rows),
            )?;
            written.push(path);
        }
        for series in &results.series {
            let path = directory.join(time_series_file(series.model, series.omega_rad_s));
            write_csv_atomically(&path, &owc_core::time_series_columns(), &series.samples)?;
            written.push(path);
        }
    }
    for path in &written {
        writeln!(stdout, "{}: wrote {}", case.name, path.display())?;
    }
    for (label, rows) in [
        ("frequency domain", frequency_rows.as_ref()),
        ("time domain", time_results.as_ref().map(|r| &r.rows)),
    ] {
        let Some(rows) = rows else { continue };
        for model in &case.models {
            if let Some(best) = rows
                .iter()
                .filter(|r| r.model == *model)
                .max_by(|a, b| a.capture_width_ratio().total_cmp(&b.capture_width_ratio()))
            {
                summary(stdout, label, *model, best)?;
            }
        }
    }
    Ok(())
}

fn summary(stdout: &mut dyn Write, label: &str, model: Model, best: &ResponseRow) -> Result<(), CliError> {
    writeln!(
        stdout,
        "  {label}, {}: peak CWR {:.3} at T = {:.3} s (ω = {:.3} rad/s), P̄ = {:.4} W, |p̂| = {:.1} Pa",
        model.name(),
        best.capture_width_ratio(),
        owc_core::waves::period_from_omega(best.omega_rad_s),
        best.omega_rad_s,
        best.mean_power_w,
        best.pressure_pa.norm()
    )?;
    Ok(())
}

/// Writes a CSV file atomically (see [`write_atomically`]).
pub fn write_csv_atomically<R>(path: &Path, columns: &[Column<R>], rows: &[R]) -> Result<(), CliError> {
    write_atomically(path, |temporary| {
        let mut writer = csv::Writer::from_path(temporary)?;
        writer.write_record(columns.iter().map(|c| c.name))?;
        for row in rows {
            writer.write_record(columns.iter().map(|c| (c.value)(row).render()))?;
        }
        writer.flush()
    })
}

/// Writes a text file atomically (see [`write_atomically`]).
pub fn write_text_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    write_atomically(path, |temporary| fs::write(temporary, text))
}

/// Writes through a temporary sibling and a rename, so that a failure leaves no half-written
/// result behind.
fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> std::io::Result<()>) -> Result<(), CliError> {
    let write_error = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(write_error)?;
    }
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let temporary = path.with_file_name(name);
    match write(&temporary).and_then(|()| fs::rename(&temporary, path)) {
        Ok(()) => Ok(()),
        Err(source) => {
            let _ = fs::remove_file(&temporary);
            Err(write_error(source))
        }
    }
}
