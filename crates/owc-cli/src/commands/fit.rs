use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use owc_core::case::read_case_text;
use owc_core::tuning::{self, FitOptions, FitReport, FreeParameter, Points};
use owc_core::{CheckedCase, Model, Number};

use crate::files::OutputFiles;
use crate::CliError;

/// Arguments of `owc fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// The case file (TOML); it must pass `owc check`.
    pub case: PathBuf,
    /// The measured points: a CSV with `period_s` and any of capture_width_ratio,
    /// chamber_pressure_amplitude_pa, relative_stroke_amplitude_m, mean_pneumatic_power_w,
    /// heave_amplitude_m, pitch_amplitude_rad, surge_amplitude_m (each optionally with
    /// `<column>_uncertainty`), `weight` and `source` (docs/TUNING.md).
    #[arg(long, value_name = "FILE")]
    pub points: PathBuf,
    /// A free parameter: a number of the case by its field path with its bounds, in the field's
    /// unit, e.g. `pto.area_m2=1e-3..3e-3` or `body.centre_of_gravity_m[1]=-0.2..-0.05`
    /// (repeat for more).
    #[arg(
        long = "free",
        value_name = "FIELD=LO..HI",
        required = true,
        allow_hyphen_values = true
    )]
    pub free: Vec<String>,
    /// The model whose predictions are fitted.
    #[arg(long, value_enum, default_value_t = ModelArg::Mdof)]
    pub model: ModelArg,
    /// Write the calibrated case here (only the fitted numbers changed); beside the case, so
    /// that its relative file names still hold.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Skip the leave-one-out refits (one per point).
    #[arg(long)]
    pub no_leave_one_out: bool,
}

/// `--model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The water column, the hull held fixed.
    Sdof,
    /// Surge, heave, pitch and the water column.
    Mdof,
}

impl From<ModelArg> for Model {
    fn from(model: ModelArg) -> Self {
        match model {
            ModelArg::Sdof => Model::Sdof,
            ModelArg::Mdof => Model::Mdof,
        }
    }
}

/// Fits the free parameters to the points, prints the report and writes the calibrated case.
pub fn run(args: &FitArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let text = read_case_text(&args.case)?;
    let parameters = args
        .free
        .iter()
        .map(|spec| FreeParameter::parse(&args.case, spec))
        .collect::<Result<Vec<_>, _>>()?;
    let points = Points::read(&args.points)?;
    let output = prepare_output(&args.case, args.output.as_deref(), std::slice::from_ref(&args.points))?;
    let options = FitOptions {
        leave_one_out: !args.no_leave_one_out,
        ..FitOptions::default()
    };
    let fitted_parameters = parameters.clone();
    let report = tuning::fit(&args.case, &text, &points, parameters, args.model.into(), &options)?;
    print_report(&report, &args.case, &points, stdout)?;
    if let Some(output) = output {
        let values: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
        let written = tuning::parameters::write_values(&text, &args.case, &fitted_parameters, &values)?;
        write_case(output, &written, stdout)?;
    }
    Ok(())
}

/// `--output` checked before any work: a usable file that is none of the inputs.
pub(crate) fn prepare_output(
    case: &Path,
    output: Option<&Path>,
    other_inputs: &[PathBuf],
) -> Result<Option<(OutputFiles, PathBuf)>, CliError> {
    let Some(output) = output else {
        return Ok(None);
    };
    let checked = CheckedCase::from_file(case)?;
    let mut inputs = checked.input_files.clone();
    inputs.extend(other_inputs.iter().cloned());
    let files = OutputFiles::prepare("--output", output, vec![output.to_path_buf()], &inputs)?;
    Ok(Some((files, output.to_path_buf())))
}

/// Checks the new case text where it will live (its relative file names must still hold), then
/// writes it through a `.partial` file renamed into place.
pub(crate) fn write_case(
    (files, path): (OutputFiles, PathBuf),
    text: &str,
    stdout: &mut dyn Write,
) -> Result<(), CliError> {
    if let Err(error) = CheckedCase::from_toml_str(text, &path) {
        return Err(CliError::Output {
            option: "--output",
            path,
            reason: format!(
                "the new case would not pass `owc check` there (write it beside the case, whose file names are relative to it; nothing written): {}",
                error.message_with_causes()
            ),
        });
    }
    for written in files.write(&[text])? {
        writeln!(stdout, "wrote {}", written.display())?;
    }
    Ok(())
}

fn optional(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |x| Number::significant(x, 4).to_string())
}

fn print_report(report: &FitReport, case: &Path, points: &Points, out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(
        out,
        "{}: fit of the {} model to {} measured values ({} points) of {}",
        case.display(),
        report.model.name(),
        report.value_count,
        report.point_count,
        points.file.display()
    )?;
    writeln!(
        out,
        "  {} after {} iterations; {} starts, {} case evaluations (with the statistics and leave-one-out)",
        report.termination.describe(),
        report.iterations,
        report.starts,
        report.evaluations
    )?;
    writeln!(out, "parameters:")?;
    writeln!(
        out,
        "  {:<36} {:>12} {:>12} {:>11}  {:<26} bound",
        "field", "case value", "fitted", "std. error", "box"
    )?;
    for p in &report.parameters {
        writeln!(
            out,
            "  {:<36} {:>12} {:>12} {:>11}  {:<26} {}",
            p.field,
            Number::significant(p.case_value, 6).to_string(),
            Number::significant(p.value, 6).to_string(),
            optional(p.standard_error),
            format!("[{}, {}]", Number(p.lower), Number(p.upper)),
            p.active_bound.map_or("-".to_string(), |b| format!("active ({b})"))
        )?;
    }
    writeln!(
        out,
        "cost ½Σr² = {} (case: {}); weighted RMS {}; leave-one-out weighted RMS {}; s² = {}",
        Number::significant(report.cost, 5),
        optional(report.case_cost),
        Number::significant(report.weighted_rms, 5),
        optional(report.leave_one_out_weighted_rms),
        report
            .variance_factor
            .map_or("undefined (as many values as free parameters)".to_string(), |s| {
                Number::significant(s, 4).to_string()
            })
    )?;
    for (column, unit, rms) in &report.rms_by_quantity {
        writeln!(
            out,
            "  RMS of predicted − measured {column}: {} {unit}",
            Number::significant(*rms, 4)
        )?;
    }
    writeln!(out, "residuals (r = √w (predicted − measured)/σ):")?;
    writeln!(
        out,
        "  {:>5} {:>9} {:<30} {:>11} {:>11} {:>11} {:>9} {:>11}",
        "line", "period_s", "quantity", "measured", "predicted", "residual", "r", "loo pred."
    )?;
    for r in &report.residuals {
        writeln!(
            out,
            "  {:>5} {:>9} {:<30} {:>11} {:>11} {:>11} {:>9} {:>11}",
            r.measured.line,
            Number(r.measured.period_s).to_string(),
            r.column,
            Number::significant(r.measured.value, 5).to_string(),
            Number::significant(r.predicted, 5).to_string(),
            Number::significant(r.residual, 4).to_string(),
            Number::significant(r.weighted_residual, 3).to_string(),
            optional(r.leave_one_out_predicted)
        )?;
    }
    writeln!(out, "sensitivities (∂y/∂x)·x/y at the fit, per value and parameter:")?;
    for (r, row) in report.residuals.iter().zip(&report.sensitivities) {
        let cells: Vec<String> = row.iter().map(|s| optional(*s)).collect();
        writeln!(
            out,
            "  line {:>4} {:<30} {}",
            r.measured.line,
            r.column,
            cells.join("  ")
        )?;
    }
    match &report.correlation {
        Some(matrix) => {
            writeln!(out, "correlation of the parameters (from (JᵀJ)⁻¹; - at a bound):")?;
            for (p, row) in report.parameters.iter().zip(matrix) {
                let cells: Vec<String> = row
                    .iter()
                    .map(|c| c.map_or("-".into(), |c| format!("{c:+.3}")))
                    .collect();
                writeln!(out, "  {:<36} {}", p.field, cells.join("  "))?;
            }
        }
        None => writeln!(
            out,
            "correlation: JᵀJ is singular (a parameter the points do not determine)"
        )?,
    }
    Ok(())
}
