//! # owc-cli — the `owc` command
//!
//! A thin front end over `owc-core`: it parses arguments, calls the engine and writes CSV.
//! `owc run` solves a case and writes results, `owc check` validates a case without solving,
//! `owc hydro` writes the coefficients the built-in section solver computes, `owc scale` writes a
//! Froude-scaled copy of a case and its table, `owc columns` prints the table of CSV columns
//! (name, unit, meaning).
//!
//! Exit codes: 0 success; 2 bad input (file, field, rule named), including an output path that
//! cannot be used or that is one of the command's inputs (found before any work, the option —
//! `--output`, `--radiation` — and the path named; see [`files::OutputFiles`]); 1 a solver
//! failure or a failure to write the results (the output folder is then left as it was, see
//! [`commands::run::Staging`]).
//!
//! `owc fit` and `owc optimize` calibrate and optimize case fields (docs/TUNING.md): bad free
//! parameters, points, objectives or constraints are exit 2 naming the field.
//!
//! `owc plot RUN_DIR` draws the figures of a run folder as SVG (docs/PLOTS.md); a bad run folder
//! is exit 2 with the file, line and column named, and nothing is written.

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// One subcommand per module.
pub mod commands;
mod error;
/// Result file names, output paths checked before any work, and atomic writes.
pub mod files;

pub use error::CliError;

/// Simulator of floating oscillating-water-column wave energy converters.
///
/// Every quantity is in SI units; see docs/CASE_FORMAT.md for the case file and
/// docs/CSV_COLUMNS.md for the results.
#[derive(Debug, Parser)]
#[command(name = "owc", version, about, long_about)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands of `owc`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a case: SDOF and MDOF response at every wave frequency, written as CSV.
    Run(commands::run::RunArgs),
    /// Validate a case and its hydrodynamic table without solving; say what is wrong.
    Check(commands::check::CheckArgs),
    /// Compute a section's hydrodynamic coefficients with the built-in solver and write the table.
    Hydro(commands::hydro::HydroArgs),
    /// Write a case's coefficients (table, WAMIT, Nemoh or a solved section) as an owc table or
    /// as WAMIT files (.1, .3, .hst, .out).
    Convert(commands::convert::ConvertArgs),
    /// Write a Froude-scaled copy of a case and its table (laboratory model ↔ prototype).
    Scale(commands::scale::ScaleArgs),
    /// Calibrate case fields to measured points (bounded least squares) and write the calibrated case.
    Fit(commands::fit::FitArgs),
    /// Maximize CWR at a period, mean CWR over a band or the annual energy over free case fields,
    /// under amplitude constraints.
    Optimize(commands::optimize::OptimizeArgs),
    /// Draw the figures of a run folder (the seed's Figures 3–13, RAOs, time series) as SVG.
    Plot(commands::plot::PlotArgs),
    /// Print the CSV columns with their units and meaning (Markdown table).
    Columns,
}

/// Runs `owc` with the given arguments, writing to `stdout`/`stderr`; returns the exit code.
pub fn main_with_args<I, T>(args: I, stdout: &mut dyn Write, stderr: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().ansi().to_string();
            let target: &mut dyn Write = if e.use_stderr() { stderr } else { stdout };
            let _ = write!(target, "{text}");
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match run(cli, stdout) {
        Ok(()) => 0,
        Err(error) => {
            let _ = writeln!(stderr, "error: {error}");
            let mut source = std::error::Error::source(&error);
            while let Some(cause) = source {
                let _ = writeln!(stderr, "  caused by: {cause}");
                source = cause.source();
            }
            error.exit_code()
        }
    }
}

/// Dispatches a parsed command line.
pub fn run(cli: Cli, stdout: &mut dyn Write) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => commands::run::run(&args, stdout),
        Command::Check(args) => commands::check::run(&args, stdout),
        Command::Hydro(args) => commands::hydro::run(&args, stdout),
        Command::Convert(args) => commands::convert::run(&args, stdout),
        Command::Scale(args) => commands::scale::run(&args, stdout),
        Command::Plot(args) => commands::plot::run(&args, stdout),
        Command::Fit(args) => commands::fit::run(&args, stdout),
        Command::Optimize(args) => commands::optimize::run(&args, stdout),
        Command::Columns => commands::columns::run(stdout),
    }
}

/// Default output folder for a case file: `output/<case file stem>` under the working directory.
pub fn default_output_directory(case: &std::path::Path) -> PathBuf {
    PathBuf::from("output").join(case.file_stem().unwrap_or_default())
}
