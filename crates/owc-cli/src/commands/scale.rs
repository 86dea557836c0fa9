use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use owc_core::scaling::{self, AirVolumeRule, ScaledFile};
use owc_core::{CheckedCase, Error, Number};

use crate::files::{names_a_file, refuse_overwriting_inputs};
use crate::CliError;

/// Arguments of `owc scale`.
#[derive(Debug, Args)]
pub struct ScaleArgs {
    /// The case file (TOML) to scale; it must pass `owc check` first.
    pub case: PathBuf,
    /// Froude scale factor λ = prototype length / model length (> 0, finite): λ > 1 makes a
    /// prototype of a laboratory model, λ < 1 a model of a prototype.
    #[arg(long, value_name = "λ", allow_hyphen_values = true, value_parser = parse_factor)]
    pub factor: f64,
    /// The scaled case to write; its table is written beside it as <NEW stem>_hydro.csv (a
    /// scatter or spectrum CSV as <NEW stem>_scatter.csv, <NEW stem>_spectrum.csv); none of them
    /// may be a file the case reads.
    #[arg(short, long, value_name = "NEW")]
    pub output: PathBuf,
    /// How the chamber's mean air volume V0 scales: `square` (λ², compressibility-similar:
    /// every result scales exactly, docs/SCALING.md) or `cube` (λ³, the geometric chamber,
    /// whose air spring is relatively λ times softer at λ > 1).
    #[arg(long, value_enum, default_value_t = AirVolume::Square)]
    pub air_volume: AirVolume,
}

/// `--air-volume`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AirVolume {
    /// V0 by λ³ (geometric).
    Cube,
    /// V0 by λ² (compressibility-similar, Falcão & Henriques 2014).
    Square,
}

impl From<AirVolume> for AirVolumeRule {
    fn from(rule: AirVolume) -> Self {
        match rule {
            AirVolume::Cube => AirVolumeRule::Cube,
            AirVolume::Square => AirVolumeRule::Square,
        }
    }
}

fn parse_factor(text: &str) -> Result<f64, String> {
    let factor: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number"))?;
    scaling::check_factor(factor)
}

/// Writes a Froude-scaled copy of the case (and of its table, scatter and spectrum files).
///
/// The case must pass the checks first. Every file is written into a staging folder beside
/// `--output`, the staged case is checked again as `owc check` would, and only then are the
/// files moved into place (tables first, the case last); on any failure nothing is left behind.
pub fn run(args: &ScaleArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let checked = CheckedCase::from_file(&args.case)?;
    let lambda = args.factor;
    let rule = AirVolumeRule::from(args.air_volume);
    refuse_unusable(&args.output)?;
    let planned = scaling::scale_case_files(&checked, &args.case, &args.output, lambda, rule)?;
    let outputs: Vec<PathBuf> = planned.iter().map(|file| file.path.clone()).collect();
    refuse_overwriting_inputs("--output", &args.output, &outputs, &checked.input_files)?;
    let directory = output_folder(&args.output)?;
    let (written, scaled) = commit(&planned, &directory, &args.output)?;
    for path in &written {
        writeln!(stdout, "{}: wrote {}", checked.name, path.display())?;
    }
    writeln!(
        stdout,
        "  λ = {}: lengths ×{}, times ×{}, masses and forces ×{}, power ×{}; air volume by λ{} ({})",
        Number(lambda),
        Number(lambda),
        Number(lambda.sqrt()),
        Number(lambda.powi(3)),
        Number(lambda.powf(3.5)),
        if rule == AirVolumeRule::Square { "²" } else { "³" },
        rule.name()
    )?;
    for note in scaling::notes(&scaled, rule) {
        writeln!(stdout, "  note: {note}")?;
    }
    Ok(())
}

fn unusable(output: &Path, reason: String) -> CliError {
    CliError::Output {
        option: "--output",
        path: output.to_path_buf(),
        reason,
    }
}

/// `--output` must name a file that is not a folder.
fn refuse_unusable(output: &Path) -> Result<(), CliError> {
    let names_a_file = matches!(output.file_stem(), Some(stem) if !stem.is_empty()) && names_a_file(output);
    if !names_a_file {
        return Err(unusable(output, "it names no file".into()));
    }
    if output.is_dir() {
        return Err(unusable(output, "it is a folder; give the new case's file name".into()));
    }
    Ok(())
}

/// The folder of `--output`, created if needed.
fn output_folder(output: &Path) -> Result<PathBuf, CliError> {
    let directory = match output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&directory).map_err(|e| unusable(output, format!("cannot create its folder: {e}")))?;
    Ok(directory)
}

/// Stages every file, checks the staged case, then moves the files into place (the case last).
fn commit(planned: &[ScaledFile], directory: &Path, output: &Path) -> Result<(Vec<PathBuf>, CheckedCase), CliError> {
    let staging = directory.join(format!(".owc-scale-{}", std::process::id()));
    fs::create_dir_all(&staging).map_err(|e| {
        unusable(
            output,
            format!("cannot create the staging folder {}: {e}", staging.display()),
        )
    })?;
    let outcome = stage_and_move(planned, &staging, output);
    let _ = fs::remove_dir_all(&staging);
    outcome
}

fn stage_and_move(
    planned: &[ScaledFile],
    staging: &Path,
    output: &Path,
) -> Result<(Vec<PathBuf>, CheckedCase), CliError> {
    let mut staged = Vec::with_capacity(planned.len());
    for ScaledFile { path, text } in planned {
        let name = path.file_name().unwrap_or_default();
        let temporary = staging.join(name);
        fs::write(&temporary, text).map_err(|source| CliError::Write {
            path: temporary.clone(),
            source,
        })?;
        staged.push((temporary, path.clone()));
    }
    let staged_case = staging.join(output.file_name().unwrap_or_default());
    let scaled = CheckedCase::from_file(&staged_case).map_err(|error| {
        CliError::Engine(Error::invalid(
            output,
            "--factor",
            format!("the scaled case would be refused by the checks (nothing written): {error}"),
        ))
    })?;
    let mut written = Vec::with_capacity(staged.len());
    for (temporary, path) in staged {
        fs::rename(&temporary, &path).map_err(|source| CliError::Write {
            path: path.clone(),
            source,
        })?;
        written.push(path);
    }
    Ok((written, scaled))
}
