use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use owc_core::case::read_case_text;
use owc_core::tuning::optimize::{Outcome, DEFAULT_BAND_POINTS};
use owc_core::tuning::{self, Constraint, FreeParameter, Objective, OptimizeOptions, OptimizeReport};
use owc_core::Number;

use super::fit::{prepare_output, write_case, ModelArg};
use crate::CliError;

/// Arguments of `owc optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// The case file (TOML); it must pass `owc check`.
    pub case: PathBuf,
    /// What to maximize: `cwr@T=1.25` (the capture width ratio at T = 1.25 s in the case's
    /// regular wave), `mean_cwr@1.0..1.5` (its mean over the periods 1.0–1.5 s) or `aep` (the
    /// annual energy over the case's [power_matrix] and [scatter]).
    #[arg(long, value_name = "OBJECTIVE")]
    pub objective: String,
    /// A free parameter, `FIELD=LO..HI` in the field's unit (repeat for more).
    #[arg(
        long = "free",
        value_name = "FIELD=LO..HI",
        required = true,
        allow_hyphen_values = true
    )]
    pub free: Vec<String>,
    /// An amplitude limit: `max_pitch_rad=0.25`, `max_stroke_m=0.1`, `max_pressure_pa=500`
    /// (over the objective's periods; for `aep` the significant amplitude 2σ over the scatter's
    /// sea states). Repeat for more.
    #[arg(long = "constraint", value_name = "NAME=LIMIT")]
    pub constraints: Vec<String>,
    /// The model whose response is optimized.
    #[arg(long, value_enum, default_value_t = ModelArg::Mdof)]
    pub model: ModelArg,
    /// Periods of the trapezoidal rule of `mean_cwr` (equally spaced over the band).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_BAND_POINTS)]
    pub band_points: usize,
    /// Write the optimized case here (only the free numbers changed), beside the case.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Maximizes the objective, prints the optimum and writes the optimized case.
pub fn run(args: &OptimizeArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let text = read_case_text(&args.case)?;
    let objective = Objective::parse(&args.case, &args.objective, args.band_points)?;
    let parameters = args
        .free
        .iter()
        .map(|spec| FreeParameter::parse(&args.case, spec))
        .collect::<Result<Vec<_>, _>>()?;
    let constraints = args
        .constraints
        .iter()
        .map(|c| Constraint::parse(&args.case, c))
        .collect::<Result<Vec<_>, _>>()?;
    let output = prepare_output(&args.case, args.output.as_deref(), &[])?;
    let free = parameters.clone();
    let report = tuning::optimize(
        &args.case,
        &text,
        parameters,
        args.model.into(),
        objective,
        &constraints,
        &OptimizeOptions::default(),
    )?;
    print_report(&report, args, stdout)?;
    if let Some(output) = output {
        let values: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
        let written = tuning::parameters::write_values(&text, &args.case, &free, &values)?;
        write_case(output, &written, stdout)?;
    }
    Ok(())
}

fn outcome_line(outcome: &Outcome) -> String {
    format!(
        "{}; pitch {} rad, stroke {} m, pressure {} Pa",
        Number::significant(outcome.objective, 6),
        Number::significant(outcome.pitch_rad, 4),
        Number::significant(outcome.stroke_m, 4),
        Number::significant(outcome.pressure_pa, 4)
    )
}

fn print_report(report: &OptimizeReport, args: &OptimizeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(
        out,
        "{}: maximum of the {} over the {} model",
        args.case.display(),
        report.objective.describe(),
        report.model.name()
    )?;
    writeln!(
        out,
        "  {} grid points ({} refused or failed), then local refinement; {} case evaluations",
        report.grid_points, report.refused_points, report.evaluations
    )?;
    writeln!(
        out,
        "  {:<36} {:>12} {:>14}  {:<26} bound",
        "field", "case value", "optimum", "box"
    )?;
    for p in &report.parameters {
        writeln!(
            out,
            "  {:<36} {:>12} {:>14}  {:<26} {}",
            p.field,
            Number::significant(p.case_value, 6).to_string(),
            Number::significant(p.value, 8).to_string(),
            format!("[{}, {}]", Number(p.lower), Number(p.upper)),
            p.active_bound.map_or("-".to_string(), |b| format!("active ({b})"))
        )?;
    }
    writeln!(out, "optimum: {}", outcome_line(&report.outcome))?;
    match &report.case_outcome {
        Some(outcome) => writeln!(out, "case:    {}", outcome_line(outcome))?,
        None => writeln!(out, "case:    - (outside the box, refused or failed)")?,
    }
    for c in &report.constraints {
        writeln!(
            out,
            "constraint {} = {}: {} at the optimum, {}",
            c.constraint.kind.name(),
            Number(c.constraint.limit),
            Number::significant(c.value, 5),
            if c.value > c.constraint.limit {
                "VIOLATED"
            } else if c.active {
                "active"
            } else {
                "inactive"
            }
        )?;
    }
    if !report.feasible {
        writeln!(
            out,
            "no point of the box meets every constraint: the optimum is the least violating"
        )?;
    }
    Ok(())
}
