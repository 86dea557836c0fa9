//! Calibration (`owc fit`): bounded nonlinear least squares of the model's frequency-domain
//! predictions to measured points, with the statistics that say what the fit is worth
//! (docs/TUNING.md).
//!
//! Residual of measured value k (quantity q at period T): r_k = √w_k (y_q(T; x) − y_k) / σ_k,
//! σ_k the point's uncertainty where the file gives one, else the root mean square of the
//! measured values of q (so quantities of different units mix as relative errors). The fit
//! minimizes ½ Σ r_k² over the box ([`super::least_squares`]) from the case's values and from
//! the best points of a coarse grid over the box.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use super::evaluation::{EvaluationKind, Evaluator};
use super::least_squares::{self, LeastSquaresOptions, LeastSquaresSolution, Termination};
use super::parameters::{FreeParameter, TunedParameter};
use crate::assembly::Model;
use crate::dof::Dof;
use crate::error::{Error, Number, Result};
use crate::results::ResponseRow;
use crate::waves;

/// A quantity a point may measure: its column (owc's own name and unit, docs/CSV_COLUMNS.md),
/// its unit and how a frequency-domain row gives it.
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    /// The column name (as in frequency_domain.csv).
    pub column: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// The row's value.
    pub of_row: fn(&ResponseRow) -> f64,
}

/// The quantities a points file may hold, in column order.
pub const QUANTITIES: [Quantity; 7] = [
    Quantity {
        column: "capture_width_ratio",
        unit: "-",
        of_row: |row| row.capture_width_ratio(),
    },
    Quantity {
        column: "chamber_pressure_amplitude_pa",
        unit: "Pa",
        of_row: |row| row.pressure_pa.norm(),
    },
    Quantity {
        column: "relative_stroke_amplitude_m",
        unit: "m",
        of_row: |row| row.relative_stroke_m.norm(),
    },
    Quantity {
        column: "mean_pneumatic_power_w",
        unit: "W",
        of_row: |row| row.mean_power_w,
    },
    Quantity {
        column: "heave_amplitude_m",
        unit: "m",
        of_row: |row| row.displacement[Dof::Heave.index()].map_or(0.0, |x| x.norm()),
    },
    Quantity {
        column: "pitch_amplitude_rad",
        unit: "rad",
        of_row: |row| row.displacement[Dof::Pitch.index()].map_or(0.0, |x| x.norm()),
    },
    Quantity {
        column: "surge_amplitude_m",
        unit: "m",
        of_row: |row| row.displacement[Dof::Surge.index()].map_or(0.0, |x| x.norm()),
    },
];

/// One measured value of a points file.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredValue {
    /// 1-based line of the points file.
    pub line: usize,
    /// Wave period T, s.
    pub period_s: f64,
    /// Index into [`QUANTITIES`].
    pub quantity: usize,
    /// The measured value, in the quantity's unit.
    pub value: f64,
    /// Its standard uncertainty σ (same unit), when the file gives one.
    pub uncertainty: Option<f64>,
    /// Its weight w (default 1).
    pub weight: f64,
}

/// The measured points of a fit (`--points`).
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    /// The file.
    pub file: PathBuf,
    /// The values, in file order (per line, in [`QUANTITIES`] order).
    pub values: Vec<MeasuredValue>,
    /// How many data lines (points) the file holds.
    pub point_count: usize,
}

impl Points {
    /// Reads a points CSV: `period_s`, then any of the [`QUANTITIES`] columns, each optionally
    /// with `<column>_uncertainty` (σ, same unit, > 0); optional `weight` (> 0) and `source`
    /// (text). Empty cells are values not measured; `#` lines and blank lines are skipped.
    pub fn read(file: &Path) -> Result<Points> {
        let text = std::fs::read_to_string(file).map_err(|source| Error::Read {
            file: file.to_path_buf(),
            source,
        })?;
        Points::parse(&text, file)
    }

    /// [`Points::read`] of text (`file` names it in errors).
    pub fn parse(text: &str, file: &Path) -> Result<Points> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut records = reader
            .records()
            .filter(|r| !matches!(r, Ok(rec) if rec.iter().all(str::is_empty)));
        let line_of = |r: &csv::StringRecord| r.position().map_or(0, |p| p.line() as usize);
        let header = match records.next() {
            None => return Err(Error::invalid(file, "header", "the file holds no header and no data")),
            Some(r) => r.map_err(|e| Error::invalid(file, "header", format!("cannot read: {e}")))?,
        };
        let columns = Columns::of_header(&header, file, line_of(&header))?;
        let mut values = Vec::new();
        let mut point_count = 0;
        for record in records {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                Error::invalid(file, format!("line {line}"), format!("cannot read: {e}"))
            })?;
            let line = line_of(&record);
            if record.len() != header.len() {
                return Err(Error::invalid(
                    file,
                    format!("line {line}"),
                    format!("needs {} fields (as the header), got {}", header.len(), record.len()),
                ));
            }
            let before = values.len();
            columns.read_line(&record, line, file, &mut values)?;
            if values.len() == before {
                return Err(Error::invalid(
                    file,
                    format!("line {line}"),
                    "measures nothing: give at least one value",
                ));
            }
            point_count += 1;
        }
        if values.is_empty() {
            return Err(Error::invalid(file, "rows", "the file holds no point"));
        }
        Ok(Points {
            file: file.to_path_buf(),
            values,
            point_count,
        })
    }

    /// The distinct periods (s), increasing.
    pub fn periods_s(&self) -> Vec<f64> {
        let mut periods: Vec<f64> = self.values.iter().map(|v| v.period_s).collect();
        periods.sort_by(f64::total_cmp);
        periods.dedup();
        periods
    }
}

/// Where the columns of a points file are.
struct Columns {
    period: usize,
    /// Per quantity: (value column, uncertainty column).
    quantities: Vec<(usize, Option<usize>, Option<usize>)>,
    weight: Option<usize>,
}

impl Columns {
    fn of_header(header: &csv::StringRecord, file: &Path, line: usize) -> Result<Columns> {
        let names: Vec<&str> = header.iter().collect();
        let at_line = format!("line {line}");
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) {
                return Err(Error::invalid(
                    file,
                    &at_line,
                    format!("the column `{name}` is given twice"),
                ));
            }
            let known = *name == "period_s"
                || *name == "weight"
                || *name == "source"
                || QUANTITIES
                    .iter()
                    .any(|q| *name == q.column || name.strip_suffix("_uncertainty") == Some(q.column));
            if !known {
                let columns: Vec<&str> = QUANTITIES.iter().map(|q| q.column).collect();
                return Err(Error::invalid(
                    file,
                    &at_line,
                    format!(
                        "unknown column `{name}`: the columns are period_s, any of {} (each optionally with <column>_uncertainty, its standard uncertainty in the same unit), weight and source",
                        columns.join(", ")
                    ),
                ));
            }
        }
        let find = |name: &str| names.iter().position(|n| *n == name);
        let period =
            find("period_s").ok_or_else(|| Error::invalid(file, &at_line, "the header needs a `period_s` column"))?;
        let mut quantities = Vec::new();
        for (q, quantity) in QUANTITIES.iter().enumerate() {
            let uncertainty = find(&format!("{}_uncertainty", quantity.column));
            match find(quantity.column) {
                Some(column) => quantities.push((q, Some(column), uncertainty)),
                None if uncertainty.is_some() => {
                    return Err(Error::invalid(
                        file,
                        &at_line,
                        format!(
                            "`{}_uncertainty` without a `{}` column",
                            quantity.column, quantity.column
                        ),
                    ))
                }
                None => {}
            }
        }
        if quantities.is_empty() {
            return Err(Error::invalid(
                file,
                &at_line,
                "the header names no measured quantity (capture_width_ratio, chamber_pressure_amplitude_pa, relative_stroke_amplitude_m, …)",
            ));
        }
        Ok(Columns {
            period,
            quantities,
            weight: find("weight"),
        })
    }

    fn read_line(
        &self,
        record: &csv::StringRecord,
        line: usize,
        file: &Path,
        values: &mut Vec<MeasuredValue>,
    ) -> Result<()> {
        let cell = |k: usize, column: &str, rule: fn(f64) -> bool, what: &str| -> Result<Option<f64>> {
            let text = &record[k];
            if text.is_empty() {
                return Ok(None);
            }
            let at = format!("line {line}, column `{column}`");
            let value: f64 = text
                .parse()
                .map_err(|_| Error::invalid(file, &at, format!("`{text}` is not a number")))?;
            if value.is_finite() && rule(value) {
                Ok(Some(value))
            } else {
                Err(Error::invalid(
                    file,
                    &at,
                    format!("must be finite and {what}, got {}", Number(value)),
                ))
            }
        };
        let period_s = cell(self.period, "period_s", |t| t > 0.0, "> 0 s")?.ok_or_else(|| {
            Error::invalid(
                file,
                format!("line {line}, column `period_s`"),
                "is empty: every point needs its period",
            )
        })?;
        let weight = match self.weight {
            Some(k) => cell(k, "weight", |w| w > 0.0, "> 0")?.unwrap_or(1.0),
            None => 1.0,
        };
        for &(q, column, uncertainty) in &self.quantities {
            let name = QUANTITIES[q].column;
            let Some(value) = column
                .map(|k| cell(k, name, |y| y >= 0.0, "≥ 0 (an amplitude or ratio)"))
                .transpose()?
                .flatten()
            else {
                continue;
            };
            let uncertainty = match uncertainty {
                Some(k) => cell(k, &format!("{name}_uncertainty"), |s| s > 0.0, "> 0")?,
                None => None,
            };
            values.push(MeasuredValue {
                line,
                period_s,
                quantity: q,
                value,
                uncertainty,
                weight,
            });
        }
        Ok(())
    }
}

/// Options of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Grid points per parameter of the coarse search for starts (the best few are refined
    /// beside the case's own values); 0 starts from the case's values only.
    pub grid_points_per_parameter: usize,
    /// Starts refined from the grid, besides the case's values.
    pub grid_starts: usize,
    /// Whether to compute the leave-one-out predictions (one refit per point).
    pub leave_one_out: bool,
    /// The least-squares options.
    pub least_squares: LeastSquaresOptions,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            grid_points_per_parameter: 5,
            grid_starts: 2,
            leave_one_out: true,
            least_squares: LeastSquaresOptions::default(),
        }
    }
}

/// The outcome of one measured value.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResidual {
    /// The measured value.
    pub measured: MeasuredValue,
    /// The quantity's column.
    pub column: &'static str,
    /// The model's prediction at the fitted values, in the quantity's unit.
    pub predicted: f64,
    /// predicted − measured, in the quantity's unit.
    pub residual: f64,
    /// The scale σ_k the residual is divided by (the uncertainty, or the quantity's RMS).
    pub scale: f64,
    /// The weighted, scaled residual √w (predicted − measured)/σ.
    pub weighted_residual: f64,
    /// The leave-one-out prediction: the fit without this point's line, predicting it (`None`
    /// without leave-one-out, or when the line held every remaining degree of freedom).
    pub leave_one_out_predicted: Option<f64>,
}

/// Everything `owc fit` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The model fitted.
    pub model: Model,
    /// The parameters.
    pub parameters: Vec<TunedParameter>,
    /// One per measured value, in file order.
    pub residuals: Vec<PointResidual>,
    /// Measured values and data lines.
    pub value_count: usize,
    /// Data lines (points) of the file.
    pub point_count: usize,
    /// Root mean square of the weighted residuals, √(Σ r²/m).
    pub weighted_rms: f64,
    /// The cost ½ Σ r² at the fit, and at the case's own values.
    pub cost: f64,
    /// The cost at the case's own values (`None` if the case fails there).
    pub case_cost: Option<f64>,
    /// Per quantity measured: (column, unit, RMS of predicted − measured in that unit).
    pub rms_by_quantity: Vec<(&'static str, &'static str, f64)>,
    /// Root mean square of the weighted leave-one-out errors (`None` without them).
    pub leave_one_out_weighted_rms: Option<f64>,
    /// Scaled sensitivities (∂y_k/∂x_j)·x_j/y_k, per measured value k and parameter j: the
    /// relative change of a prediction per relative change of a parameter (`None` where y or x
    /// is 0).
    pub sensitivities: Vec<Vec<Option<f64>>>,
    /// The Jacobian ∂y_k/∂x_j (prediction units per parameter unit).
    pub jacobian: Vec<Vec<f64>>,
    /// Correlation matrix of the parameters not at a bound, from s² (JᵀJ)⁻¹ of the weighted
    /// residuals (`None` where JᵀJ is singular); rows in parameter order, `None` for those at
    /// a bound.
    pub correlation: Option<Vec<Vec<Option<f64>>>>,
    /// The residual variance factor s² used: 1 when every value has its uncertainty (absolute
    /// σ), else Σ r²/(m − p_free) (`None` when m ≤ p_free).
    pub variance_factor: Option<f64>,
    /// Why the least squares stopped.
    pub termination: Termination,
    /// Iterations of the winning start.
    pub iterations: usize,
    /// Starts tried (the case's values and grid points).
    pub starts: usize,
    /// Case evaluations made (each a check and a frequency-domain solve of the points' periods).
    pub evaluations: usize,
}

/// A fit problem: the evaluator and the points.
pub struct FitProblem<'a> {
    evaluator: &'a Evaluator,
    points: &'a Points,
    /// The scale σ_k of each value.
    scales: Vec<f64>,
    /// The row index of each value among the evaluator's periods.
    rows: Vec<usize>,
}

impl<'a> FitProblem<'a> {
    /// The problem of `points` on `evaluator` (its periods must be the points').
    pub fn new(evaluator: &'a Evaluator, points: &'a Points) -> FitProblem<'a> {
        let rms_of = |q: usize| {
            let measured: Vec<f64> = points
                .values
                .iter()
                .filter(|v| v.quantity == q)
                .map(|v| v.value)
                .collect();
            let rms = (measured.iter().map(|y| y * y).sum::<f64>() / measured.len().max(1) as f64).sqrt();
            if rms > 0.0 {
                rms
            } else {
                1.0
            }
        };
        let scales = points
            .values
            .iter()
            .map(|v| v.uncertainty.unwrap_or_else(|| rms_of(v.quantity)))
            .collect();
        let rows = points
            .values
            .iter()
            .map(|v| {
                evaluator
                    .periods_s
                    .iter()
                    .position(|&t| t == v.period_s)
                    .unwrap_or_default()
            })
            .collect();
        FitProblem {
            evaluator,
            points,
            scales,
            rows,
        }
    }

    /// The predictions at `values` (parameter units), one per measured value.
    pub fn predictions(&self, values: &[f64]) -> Result<Vec<f64>> {
        let rows = self.evaluator.frequency_domain(values)?;
        Ok(self
            .points
            .values
            .iter()
            .zip(&self.rows)
            .map(|(v, &k)| (QUANTITIES[v.quantity].of_row)(&rows[k]))
            .collect())
    }

    /// The weighted residuals at unit-box `u` over the values `keep` says; `None` where the
    /// case is refused or fails to solve.
    fn residuals(&self, u: &[f64], keep: &dyn Fn(usize) -> bool) -> Result<Option<Vec<f64>>> {
        let values = self.values_of(u);
        match self.predictions(&values) {
            Ok(predicted) => Ok(Some(
                self.points
                    .values
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| keep(*k))
                    .map(|(k, v)| v.weight.sqrt() * (predicted[k] - v.value) / self.scales[k])
                    .collect(),
            )),
            Err(error) if error.is_input_error() || matches!(error, Error::SolveFailed { .. }) => Ok(None),
            Err(error) => Err(error),
        }
    }

    fn values_of(&self, u: &[f64]) -> Vec<f64> {
        self.evaluator
            .parameters
            .iter()
            .zip(u)
            .map(|(p, &u)| p.from_unit(u))
            .collect()
    }
}

/// Reads nothing: fits `points` with `parameters` free on the case `text` (from `path`).
pub fn fit(
    path: &Path,
    text: &str,
    points: &Points,
    parameters: Vec<FreeParameter>,
    model: Model,
    options: &FitOptions,
) -> Result<FitReport> {
    if parameters.len() > points.values.len() {
        return Err(Error::invalid(
            &points.file,
            "rows",
            format!(
                "{} free parameters but {} measured values (in {} points): a fit needs at least as many measured values as free parameters",
                parameters.len(),
                points.values.len(),
                points.point_count
            ),
        ));
    }
    let evaluator = Evaluator::prepare(
        path,
        text,
        parameters,
        model,
        EvaluationKind::Periods(points.periods_s()),
    )?;
    check_periods_in_band(&evaluator, points)?;
    evaluator.check_bounds()?;
    fit_with(&evaluator, points, options)
}

/// Each point's period inside the coefficients' band, named by its line.
fn check_periods_in_band(evaluator: &Evaluator, points: &Points) -> Result<()> {
    let (lo, hi) = evaluator.band_rad_s;
    for v in &points.values {
        let omega = waves::omega_from_period(v.period_s);
        if omega < lo * (1.0 - 1e-12) || omega > hi * (1.0 + 1e-12) {
            return Err(Error::invalid(
                &points.file,
                format!("line {}, column `period_s`", v.line),
                format!(
                    "T = {} s (ω = {} rad/s) lies outside the coefficients' band [{}, {}] rad/s; owc does not extrapolate",
                    Number(v.period_s),
                    Number::significant(omega, 6),
                    Number::significant(lo, 6),
                    Number::significant(hi, 6)
                ),
            ));
        }
    }
    Ok(())
}

/// [`fit`] on a prepared evaluator (its periods the points').
pub fn fit_with(evaluator: &Evaluator, points: &Points, options: &FitOptions) -> Result<FitReport> {
    let problem = FitProblem::new(evaluator, points);
    let p = evaluator.parameters.len();
    let start_u: Vec<f64> = evaluator
        .parameters
        .iter()
        .zip(evaluator.start())
        .map(|(q, x)| q.to_unit(x))
        .collect();
    let all = |_: usize| true;
    let mut starts = vec![start_u.clone()];
    starts.extend(grid_starts(&problem, p, options)?);
    let mut best: Option<LeastSquaresSolution> = None;
    for start in &starts {
        let mut residuals = |u: &[f64]| problem.residuals(u, &all);
        if let Some(solution) = least_squares::minimize(&mut residuals, start, &options.least_squares)? {
            if best.as_ref().is_none_or(|b| solution.cost < b.cost) {
                best = Some(solution);
            }
        }
    }
    let Some(best) = best else {
        return Err(Error::invalid(
            evaluator.path(),
            "free",
            "the case fails at every start of the fit (its values and the grid over the box)",
        ));
    };
    let case_u = start_u;
    let case_cost = {
        let case_in_box = evaluator
            .case_values
            .iter()
            .zip(&evaluator.parameters)
            .all(|(&x, q)| (q.lower..=q.upper).contains(&x));
        if case_in_box {
            problem.residuals(&case_u, &all)?.map(|r| least_squares::cost(&r))
        } else {
            None
        }
    };
    report(&problem, &best, case_cost, starts.len(), options)
}

/// The best `grid_starts` points of a grid over the box, by cost.
fn grid_starts(problem: &FitProblem<'_>, p: usize, options: &FitOptions) -> Result<Vec<Vec<f64>>> {
    let n = options.grid_points_per_parameter;
    if n == 0 || options.grid_starts == 0 {
        return Ok(Vec::new());
    }
    // At most ~250 grid evaluations: fewer levels per parameter as p grows.
    let levels = (1..=n).rev().find(|&m| (m as f64).powi(p as i32) <= 250.0).unwrap_or(1);
    let mut scored = Vec::new();
    let all = |_: usize| true;
    for point in super::optimize::grid(p, levels) {
        if let Some(r) = problem.residuals(&point, &all)? {
            scored.push((least_squares::cost(&r), point));
        }
    }
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(scored.into_iter().take(options.grid_starts).map(|(_, u)| u).collect())
}

fn report(
    problem: &FitProblem<'_>,
    best: &LeastSquaresSolution,
    case_cost: Option<f64>,
    starts: usize,
    options: &FitOptions,
) -> Result<FitReport> {
    let evaluator = problem.evaluator;
    let points = problem.points;
    let values = problem.values_of(&best.u);
    let predicted = problem.predictions(&values)?;
    let m = points.values.len();
    let p = values.len();
    // The Jacobian of the predictions in parameter units, by central differences.
    let mut prediction_of = |u: &[f64]| -> Result<Option<Vec<f64>>> {
        match problem.predictions(&problem.values_of(u)) {
            Ok(y) => Ok(Some(y)),
            Err(e) if e.is_input_error() || matches!(e, Error::SolveFailed { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    };
    let jac_u = least_squares::central_jacobian(&mut prediction_of, &best.u, &predicted, 1e-5)?
        .unwrap_or_else(|| DMatrix::zeros(m, p));
    let widths: Vec<f64> = evaluator.parameters.iter().map(|q| q.upper - q.lower).collect();
    let jacobian: Vec<Vec<f64>> = (0..m)
        .map(|k| (0..p).map(|j| jac_u[(k, j)] / widths[j]).collect())
        .collect();
    let sensitivities = (0..m)
        .map(|k| {
            (0..p)
                .map(|j| (predicted[k] != 0.0 && values[j] != 0.0).then(|| jacobian[k][j] * values[j] / predicted[k]))
                .collect()
        })
        .collect();
    let active: Vec<Option<&'static str>> = best
        .u
        .iter()
        .map(|&u| {
            if u <= 0.0 {
                Some("lower")
            } else if u >= 1.0 {
                Some("upper")
            } else {
                None
            }
        })
        .collect();
    let free: Vec<usize> = (0..p).filter(|&j| active[j].is_none()).collect();
    let absolute = points.values.iter().all(|v| v.uncertainty.is_some());
    let ssr: f64 = best.residuals.iter().map(|r| r * r).sum();
    let variance_factor = if absolute {
        Some(1.0)
    } else if m > free.len() {
        Some(ssr / (m - free.len()) as f64)
    } else {
        None
    };
    // Weighted Jacobian in parameter units: ∂r_k/∂x_j = √w_k/σ_k ∂y_k/∂x_j.
    let weighted = DMatrix::from_fn(m, free.len(), |k, c| {
        let v = &points.values[k];
        v.weight.sqrt() / problem.scales[k] * jacobian[k][free[c]]
    });
    let covariance = (weighted.transpose() * &weighted)
        .try_inverse()
        .filter(|c| c.iter().all(|x| x.is_finite()));
    let mut standard_errors = vec![None; p];
    let correlation = covariance.as_ref().map(|c| {
        let s2 = variance_factor.unwrap_or(f64::NAN);
        for (a, &j) in free.iter().enumerate() {
            let variance = s2 * c[(a, a)];
            standard_errors[j] = (variance.is_finite() && variance >= 0.0).then(|| variance.sqrt());
        }
        (0..p)
            .map(|i| {
                (0..p)
                    .map(|j| {
                        let (a, b) = (free.iter().position(|&f| f == i)?, free.iter().position(|&f| f == j)?);
                        Some(c[(a, b)] / (c[(a, a)] * c[(b, b)]).sqrt())
                    })
                    .collect()
            })
            .collect()
    });
    let loo = if options.leave_one_out {
        leave_one_out(problem, best, options)?
    } else {
        vec![None; m]
    };
    let residuals: Vec<PointResidual> = points
        .values
        .iter()
        .enumerate()
        .map(|(k, v)| PointResidual {
            measured: v.clone(),
            column: QUANTITIES[v.quantity].column,
            predicted: predicted[k],
            residual: predicted[k] - v.value,
            scale: problem.scales[k],
            weighted_residual: best.residuals[k],
            leave_one_out_predicted: loo[k],
        })
        .collect();
    let loo_weighted: Vec<f64> = residuals
        .iter()
        .filter_map(|r| {
            r.leave_one_out_predicted
                .map(|y| r.measured.weight.sqrt() * (y - r.measured.value) / r.scale)
        })
        .collect();
    let leave_one_out_weighted_rms = (options.leave_one_out && loo_weighted.len() == m)
        .then(|| (loo_weighted.iter().map(|r| r * r).sum::<f64>() / m as f64).sqrt());
    let rms_by_quantity = QUANTITIES
        .iter()
        .enumerate()
        .filter_map(|(q, quantity)| {
            let errors: Vec<f64> = residuals
                .iter()
                .filter(|r| r.measured.quantity == q)
                .map(|r| r.residual)
                .collect();
            (!errors.is_empty()).then(|| {
                (
                    quantity.column,
                    quantity.unit,
                    (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt(),
                )
            })
        })
        .collect();
    let parameters = evaluator
        .parameters
        .iter()
        .enumerate()
        .map(|(j, q)| TunedParameter {
            field: q.field.clone(),
            case_value: evaluator.case_values[j],
            value: values[j],
            lower: q.lower,
            upper: q.upper,
            active_bound: active[j],
            standard_error: standard_errors[j],
        })
        .collect();
    Ok(FitReport {
        model: evaluator.model,
        parameters,
        residuals,
        value_count: m,
        point_count: points.point_count,
        weighted_rms: (ssr / m as f64).sqrt(),
        cost: best.cost,
        case_cost,
        rms_by_quantity,
        leave_one_out_weighted_rms,
        sensitivities,
        jacobian,
        correlation,
        variance_factor,
        termination: best.termination,
        iterations: best.iterations,
        starts,
        evaluations: evaluator.evaluations(),
    })
}

/// Per measured value: the fit without its line (from the fit's optimum), predicting it. A line
/// whose removal leaves fewer values than parameters gives `None`.
fn leave_one_out(
    problem: &FitProblem<'_>,
    best: &LeastSquaresSolution,
    options: &FitOptions,
) -> Result<Vec<Option<f64>>> {
    let values = &problem.points.values;
    let p = best.u.len();
    let mut out = vec![None; values.len()];
    let mut lines: Vec<usize> = values.iter().map(|v| v.line).collect();
    lines.dedup();
    for line in lines {
        let keep = |k: usize| values[k].line != line;
        let kept = (0..values.len()).filter(|&k| keep(k)).count();
        if kept < p {
            continue;
        }
        let mut residuals = |u: &[f64]| problem.residuals(u, &keep);
        let Some(solution) = least_squares::minimize(&mut residuals, &best.u, &options.least_squares)? else {
            continue;
        };
        let Ok(predicted) = problem.predictions(&problem.values_of(&solution.u)) else {
            continue;
        };
        for (k, v) in values.iter().enumerate() {
            if v.line == line {
                out[k] = Some(predicted[k]);
            }
        }
    }
    Ok(out)
}
