//! Optimization (`owc optimize`): the free parameters that maximize an objective — the capture
//! width ratio at a period, its mean over a band of periods, or the annual energy over the
//! case's scatter — under amplitude constraints on pitch, stroke and chamber pressure
//! (docs/TUNING.md).
//!
//! The search is global, then local: a grid over the box (41 points for one parameter, the
//! finest grid of at most 300 points for more), then from its best few points a golden-section
//! search (one parameter) or a Nelder–Mead simplex held in the box (more). Constraints rank
//! points lexicographically: every feasible point beats every infeasible one, and among the
//! infeasible the smaller total relative violation wins, so a derivative-free search is drawn to
//! the feasible set and stops on the constraint's boundary when it binds.

use std::cmp::Ordering;
use std::path::Path;

use super::evaluation::{EvaluationKind, Evaluator};
use super::parameters::{FreeParameter, TunedParameter};
use crate::assembly::Model;
use crate::dof::Dof;
use crate::error::{Error, Number, Result};
use crate::waves;

/// What to maximize.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// The capture width ratio at one period (s) of the case's regular wave (`cwr@T=1.25`).
    CaptureWidthRatioAt {
        /// The period, s.
        period_s: f64,
    },
    /// The mean capture width ratio over a band of periods (s), by the trapezoidal rule on
    /// `points` equally spaced periods (`mean_cwr@1.0..1.5`).
    MeanCaptureWidthRatio {
        /// The band's shortest period, s.
        lower_s: f64,
        /// The band's longest period, s.
        upper_s: f64,
        /// Periods of the rule (≥ 2).
        points: usize,
    },
    /// The annual energy over the case's `[power_matrix]` and `[scatter]`, kWh per year (`aep`).
    AnnualEnergy,
}

/// Periods of the band's trapezoidal rule by default.
pub const DEFAULT_BAND_POINTS: usize = 21;

impl Objective {
    /// Parses `cwr@T=1.25`, `mean_cwr@1.0..1.5` or `aep` (the `--objective` option); errors
    /// name `objective` of the case file `path`.
    pub fn parse(path: &Path, text: &str, band_points: usize) -> Result<Objective> {
        let invalid = |rule: String| {
            Error::invalid(
                path,
                "objective",
                format!("`{text}`: {rule}; write cwr@T=PERIOD_S, mean_cwr@LO_S..HI_S or aep"),
            )
        };
        let number = |s: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
                _ => Err(invalid(format!(
                    "`{}` is not a period (a finite number of s, > 0)",
                    s.trim()
                ))),
            }
        };
        let text = text.trim();
        if text == "aep" {
            return Ok(Objective::AnnualEnergy);
        }
        if let Some(period) = text.strip_prefix("cwr@T=").or_else(|| text.strip_prefix("cwr@")) {
            return Ok(Objective::CaptureWidthRatioAt {
                period_s: number(period)?,
            });
        }
        if let Some(band) = text
            .strip_prefix("mean_cwr@T=")
            .or_else(|| text.strip_prefix("mean_cwr@"))
        {
            let (lo, hi) = band
                .split_once("..")
                .ok_or_else(|| invalid("no `..` in the band".into()))?;
            let (lower_s, upper_s) = (number(lo)?, number(hi)?);
            if lower_s >= upper_s {
                return Err(invalid(format!(
                    "the band's first period {} s must be below its last {} s",
                    Number(lower_s),
                    Number(upper_s)
                )));
            }
            if band_points < 2 {
                return Err(invalid(format!("the band needs ≥ 2 periods, got {band_points}")));
            }
            return Ok(Objective::MeanCaptureWidthRatio {
                lower_s,
                upper_s,
                points: band_points,
            });
        }
        Err(invalid("unknown objective".into()))
    }

    /// The periods solved (s), or none for the annual energy.
    pub fn periods_s(&self) -> Vec<f64> {
        match *self {
            Objective::CaptureWidthRatioAt { period_s } => vec![period_s],
            Objective::MeanCaptureWidthRatio {
                lower_s,
                upper_s,
                points,
            } => (0..points)
                .map(|k| lower_s + (upper_s - lower_s) * k as f64 / (points - 1) as f64)
                .collect(),
            Objective::AnnualEnergy => Vec::new(),
        }
    }

    /// How reports name it, with its unit.
    pub fn describe(&self) -> String {
        match *self {
            Objective::CaptureWidthRatioAt { period_s } => {
                format!("capture width ratio at T = {} s (-)", Number(period_s))
            }
            Objective::MeanCaptureWidthRatio {
                lower_s,
                upper_s,
                points,
            } => format!(
                "mean capture width ratio over T = {}–{} s ({points} periods, trapezoidal) (-)",
                Number(lower_s),
                Number(upper_s)
            ),
            Objective::AnnualEnergy => "annual energy over the scatter (kWh/year)".into(),
        }
    }

    fn kind(&self) -> EvaluationKind {
        match self {
            Objective::AnnualEnergy => EvaluationKind::AnnualEnergy,
            _ => EvaluationKind::Periods(self.periods_s()),
        }
    }
}

/// The quantity a constraint bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstraintKind {
    /// Pitch amplitude, rad (`max_pitch_rad`).
    Pitch,
    /// Relative stroke amplitude |f_p·ξ̂|/S_w, m (`max_stroke_m`).
    Stroke,
    /// Chamber pressure amplitude |p̂|, Pa (`max_pressure_pa`).
    Pressure,
}

impl ConstraintKind {
    /// The option name.
    pub fn name(self) -> &'static str {
        match self {
            ConstraintKind::Pitch => "max_pitch_rad",
            ConstraintKind::Stroke => "max_stroke_m",
            ConstraintKind::Pressure => "max_pressure_pa",
        }
    }
}

/// An upper limit on an amplitude: over the objective's periods (regular waves), or on the
/// significant amplitude 2σ over the scatter's sea states (annual energy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// The quantity.
    pub kind: ConstraintKind,
    /// The limit, in the quantity's unit (> 0).
    pub limit: f64,
}

impl Constraint {
    /// Parses `max_pitch_rad=0.25` (the `--constraint` option).
    pub fn parse(path: &Path, text: &str) -> Result<Constraint> {
        let (name, value) = text.split_once('=').unwrap_or((text, ""));
        let name = name.trim();
        let kind = [ConstraintKind::Pitch, ConstraintKind::Stroke, ConstraintKind::Pressure]
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                Error::invalid(
                    path,
                    "constraint",
                    format!("`{text}`: unknown constraint `{name}`; the constraints are max_pitch_rad=RAD, max_stroke_m=M and max_pressure_pa=PA"),
                )
            })?;
        match value.trim().parse::<f64>() {
            Ok(limit) if limit.is_finite() && limit > 0.0 => Ok(Constraint { kind, limit }),
            _ => Err(Error::invalid(
                path,
                format!("constraint {name}"),
                format!("`{}` is not a limit (a finite number > 0)", value.trim()),
            )),
        }
    }
}

/// What one evaluation gives: the objective and each constrained amplitude (pitch, stroke,
/// pressure).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The objective's value.
    pub objective: f64,
    /// Largest pitch amplitude, rad (2σ over the sea states for the annual energy).
    pub pitch_rad: f64,
    /// Largest relative stroke amplitude, m.
    pub stroke_m: f64,
    /// Largest chamber pressure amplitude, Pa.
    pub pressure_pa: f64,
}

impl Outcome {
    fn amplitude(&self, kind: ConstraintKind) -> f64 {
        match kind {
            ConstraintKind::Pitch => self.pitch_rad,
            ConstraintKind::Stroke => self.stroke_m,
            ConstraintKind::Pressure => self.pressure_pa,
        }
    }
}

/// A point's rank in the search: feasible first, then by objective; infeasible by violation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Merit {
    feasible: bool,
    /// The objective if feasible, minus the total relative violation otherwise.
    value: f64,
}

impl Merit {
    const REFUSED: Merit = Merit {
        feasible: false,
        value: f64::NEG_INFINITY,
    };

    fn better_than(&self, other: &Merit) -> bool {
        self.cmp(other) == Ordering::Greater
    }

    fn cmp(&self, other: &Merit) -> Ordering {
        self.feasible
            .cmp(&other.feasible)
            .then(self.value.partial_cmp(&other.value).unwrap_or(Ordering::Equal))
    }
}

/// Options of [`optimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizeOptions {
    /// Grid points for one parameter (for more, the finest grid of at most
    /// `grid_budget` points).
    pub grid_points_one_parameter: usize,
    /// Largest grid for two parameters or more.
    pub grid_budget: usize,
    /// Grid points refined locally.
    pub local_starts: usize,
    /// Convergence of the local search, in the unit box.
    pub tolerance: f64,
    /// Evaluations per local search at most.
    pub maximum_local_evaluations: usize,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            grid_points_one_parameter: 41,
            grid_budget: 300,
            local_starts: 3,
            tolerance: 1e-9,
            maximum_local_evaluations: 400,
        }
    }
}

/// A constraint at the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintReport {
    /// The constraint.
    pub constraint: Constraint,
    /// The amplitude at the optimum.
    pub value: f64,
    /// Active: the amplitude within 0.1 % of its limit (or beyond).
    pub active: bool,
}

/// Everything `owc optimize` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeReport {
    /// The model.
    pub model: Model,
    /// The objective.
    pub objective: Objective,
    /// The parameters at the optimum.
    pub parameters: Vec<TunedParameter>,
    /// The outcome at the optimum.
    pub outcome: Outcome,
    /// The outcome at the case's own values (`None` if refused, failed, or outside the box).
    pub case_outcome: Option<Outcome>,
    /// The constraints at the optimum.
    pub constraints: Vec<ConstraintReport>,
    /// Whether the optimum meets every constraint.
    pub feasible: bool,
    /// Grid points evaluated.
    pub grid_points: usize,
    /// Grid points refused or failed (outside what a case accepts).
    pub refused_points: usize,
    /// Case evaluations made in all.
    pub evaluations: usize,
}

/// The problem: the evaluator, the objective and the constraints.
pub struct OptimizeProblem<'a> {
    evaluator: &'a Evaluator,
    objective: Objective,
    constraints: &'a [Constraint],
}

impl OptimizeProblem<'_> {
    /// The outcome at `values` (parameter units).
    pub fn outcome(&self, values: &[f64]) -> Result<Outcome> {
        match self.objective {
            Objective::AnnualEnergy => self.annual_energy(values),
            _ => {
                let rows = self.evaluator.frequency_domain(values)?;
                let cwr: Vec<f64> = rows.iter().map(|r| r.capture_width_ratio()).collect();
                let objective = match cwr.len() {
                    1 => cwr[0],
                    n => {
                        let inner: f64 = cwr[1..n - 1].iter().sum();
                        (0.5 * (cwr[0] + cwr[n - 1]) + inner) / (n - 1) as f64
                    }
                };
                let max = |f: &dyn Fn(&crate::results::ResponseRow) -> f64| rows.iter().map(f).fold(0.0, f64::max);
                Ok(Outcome {
                    objective,
                    pitch_rad: max(&|r| r.displacement[Dof::Pitch.index()].map_or(0.0, |x| x.norm())),
                    stroke_m: max(&|r| r.relative_stroke_m.norm()),
                    pressure_pa: max(&|r| r.pressure_pa.norm()),
                })
            }
        }
    }

    fn annual_energy(&self, values: &[f64]) -> Result<Outcome> {
        let case = self.evaluator.case(values)?;
        let results = crate::sweep::sea_states(&case)?;
        let objective = results
            .annual_energy
            .iter()
            .find(|row| row.row == "total")
            .map_or(0.0, |row| row.energy_kwh_per_year);
        let occurring: Vec<usize> = case
            .spectral
            .as_ref()
            .and_then(|s| s.scatter.as_ref())
            .map(|(_, bins)| {
                bins.iter()
                    .filter(|b| b.hours_per_year > 0.0)
                    .map(|b| b.matrix_bin)
                    .collect()
            })
            .unwrap_or_default();
        let mut outcome = Outcome {
            objective,
            pitch_rad: 0.0,
            stroke_m: 0.0,
            pressure_pa: 0.0,
        };
        for &k in &occurring {
            let Some(row) = results.power_matrix.get(k) else {
                continue;
            };
            outcome.pitch_rad = outcome
                .pitch_rad
                .max(2.0 * row.displacement_std[Dof::Pitch.index()].unwrap_or(0.0));
            outcome.stroke_m = outcome.stroke_m.max(2.0 * row.response.stroke_std_m);
            outcome.pressure_pa = outcome.pressure_pa.max(2.0 * row.response.pressure_std_pa);
        }
        Ok(outcome)
    }

    fn merit(&self, outcome: &Outcome) -> Merit {
        let violation: f64 = self
            .constraints
            .iter()
            .map(|c| (outcome.amplitude(c.kind) / c.limit - 1.0).max(0.0))
            .sum();
        if violation > 0.0 {
            Merit {
                feasible: false,
                value: -violation,
            }
        } else {
            Merit {
                feasible: true,
                value: outcome.objective,
            }
        }
    }

    /// The merit at unit-box `u`: refused or failed points rank last.
    fn merit_at(&self, u: &[f64]) -> Result<(Merit, Option<Outcome>)> {
        match self.outcome(&values_of(self.evaluator, u)) {
            Ok(outcome) => Ok((self.merit(&outcome), Some(outcome))),
            Err(e) if e.is_input_error() || matches!(e, Error::SolveFailed { .. }) => Ok((Merit::REFUSED, None)),
            Err(e) => Err(e),
        }
    }
}

fn values_of(evaluator: &Evaluator, u: &[f64]) -> Vec<f64> {
    evaluator
        .parameters
        .iter()
        .zip(u)
        .map(|(p, &u)| p.from_unit(u))
        .collect()
}

/// The points of a grid of `levels` per dimension over the unit box [0, 1]ᵖ (endpoints
/// included; one level is the box's centre).
pub fn grid(p: usize, levels: usize) -> Vec<Vec<f64>> {
    let level = |k: usize| {
        if levels == 1 {
            0.5
        } else {
            k as f64 / (levels - 1) as f64
        }
    };
    let total = levels.pow(p as u32);
    (0..total)
        .map(|mut index| {
            (0..p)
                .map(|_| {
                    let k = index % levels;
                    index /= levels;
                    level(k)
                })
                .collect()
        })
        .collect()
}

/// Maximizes `objective` over the case `text` (from `path`) with `parameters` free, under
/// `constraints`.
pub fn optimize(
    path: &Path,
    text: &str,
    parameters: Vec<FreeParameter>,
    model: Model,
    objective: Objective,
    constraints: &[Constraint],
    options: &OptimizeOptions,
) -> Result<OptimizeReport> {
    let evaluator = Evaluator::prepare(path, text, parameters, model, objective.kind())?;
    let (lo, hi) = evaluator.band_rad_s;
    for period in objective.periods_s() {
        let omega = waves::omega_from_period(period);
        if omega < lo * (1.0 - 1e-12) || omega > hi * (1.0 + 1e-12) {
            return Err(Error::invalid(
                path,
                "objective",
                format!(
                    "T = {} s (ω = {} rad/s) lies outside the coefficients' band [{}, {}] rad/s; owc does not extrapolate",
                    Number(period),
                    Number::significant(omega, 6),
                    Number::significant(lo, 6),
                    Number::significant(hi, 6)
                ),
            ));
        }
    }
    evaluator.check_bounds()?;
    optimize_with(&evaluator, objective, constraints, options)
}

/// [`optimize`] on a prepared evaluator (made for `objective`'s periods).
pub fn optimize_with(
    evaluator: &Evaluator,
    objective: Objective,
    constraints: &[Constraint],
    options: &OptimizeOptions,
) -> Result<OptimizeReport> {
    let problem = OptimizeProblem {
        evaluator,
        objective,
        constraints,
    };
    let p = evaluator.parameters.len();
    let levels = if p == 1 {
        options.grid_points_one_parameter.max(3)
    } else {
        (3..=options.grid_points_one_parameter.max(3))
            .rev()
            .find(|&m| (m as f64).powi(p as i32) <= options.grid_budget as f64)
            .unwrap_or(3)
    };
    let mut scored = Vec::new();
    let mut refused = 0;
    for u in grid(p, levels) {
        let (merit, _) = problem.merit_at(&u)?;
        if merit == Merit::REFUSED {
            refused += 1;
        }
        scored.push((merit, u));
    }
    let grid_points = scored.len();
    scored.sort_by(|a, b| b.0.cmp(&a.0));
    let spacing = 1.0 / (levels - 1) as f64;
    let mut best: Option<(Merit, Vec<f64>)> = None;
    for (merit, start) in scored.iter().take(options.local_starts.max(1)) {
        if *merit == Merit::REFUSED {
            continue;
        }
        let local = if p == 1 {
            golden_section(&problem, start[0], spacing, *merit, options)?
        } else {
            nelder_mead(&problem, start, spacing, *merit, options)?
        };
        if best.as_ref().is_none_or(|(m, _)| local.0.better_than(m)) {
            best = Some(local);
        }
    }
    let Some((_, u)) = best else {
        return Err(Error::invalid(
            evaluator.path(),
            "free",
            format!("the case is refused or fails at every one of the {grid_points} grid points over the box"),
        ));
    };
    let values = values_of(evaluator, &u);
    let outcome = problem.outcome(&values)?;
    let case_in_box = evaluator
        .case_values
        .iter()
        .zip(&evaluator.parameters)
        .all(|(&x, q)| (q.lower..=q.upper).contains(&x));
    let case_outcome = if case_in_box {
        problem.outcome(&evaluator.case_values).ok()
    } else {
        None
    };
    let constraint_reports: Vec<ConstraintReport> = constraints
        .iter()
        .map(|&c| {
            let value = outcome.amplitude(c.kind);
            ConstraintReport {
                constraint: c,
                value,
                active: value >= c.limit * (1.0 - 1e-3),
            }
        })
        .collect();
    let feasible = constraint_reports.iter().all(|c| c.value <= c.constraint.limit);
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
            active_bound: if u[j] <= 1e-6 {
                Some("lower")
            } else if u[j] >= 1.0 - 1e-6 {
                Some("upper")
            } else {
                None
            },
            standard_error: None,
        })
        .collect();
    Ok(OptimizeReport {
        model: evaluator.model,
        objective,
        parameters,
        outcome,
        case_outcome,
        constraints: constraint_reports,
        feasible,
        grid_points,
        refused_points: refused,
        evaluations: evaluator.evaluations(),
    })
}

/// Golden-section search for the best merit on [u0 − h, u0 + h] ∩ [0, 1] (one parameter).
fn golden_section(
    problem: &OptimizeProblem<'_>,
    u0: f64,
    h: f64,
    merit0: Merit,
    options: &OptimizeOptions,
) -> Result<(Merit, Vec<f64>)> {
    const INVERSE_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = ((u0 - h).max(0.0), (u0 + h).min(1.0));
    let mut best = (merit0, vec![u0]);
    let keep = |m: Merit, u: f64, best: &mut (Merit, Vec<f64>)| {
        if m.better_than(&best.0) {
            *best = (m, vec![u]);
        }
    };
    let mut c = b - INVERSE_PHI * (b - a);
    let mut d = a + INVERSE_PHI * (b - a);
    let (mut fc, _) = problem.merit_at(&[c])?;
    let (mut fd, _) = problem.merit_at(&[d])?;
    keep(fc, c, &mut best);
    keep(fd, d, &mut best);
    let mut evaluations = 2;
    while b - a > options.tolerance && evaluations < options.maximum_local_evaluations {
        if fc.better_than(&fd) || fc == fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INVERSE_PHI * (b - a);
            fc = problem.merit_at(&[c])?.0;
            keep(fc, c, &mut best);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INVERSE_PHI * (b - a);
            fd = problem.merit_at(&[d])?.0;
            keep(fd, d, &mut best);
        }
        evaluations += 1;
    }
    // The ends of the bracket (a bound of the box may be the optimum).
    for end in [a, b] {
        let m = problem.merit_at(&[end])?.0;
        keep(m, end, &mut best);
    }
    Ok(best)
}

/// Nelder–Mead on the merit, every vertex held in the box (projection), from `start` with
/// edges `h`.
fn nelder_mead(
    problem: &OptimizeProblem<'_>,
    start: &[f64],
    h: f64,
    merit0: Merit,
    options: &OptimizeOptions,
) -> Result<(Merit, Vec<f64>)> {
    let p = start.len();
    let clamp = |v: Vec<f64>| -> Vec<f64> { v.into_iter().map(|x| x.clamp(0.0, 1.0)).collect() };
    let mut simplex: Vec<(Merit, Vec<f64>)> = vec![(merit0, start.to_vec())];
    for j in 0..p {
        let mut v = start.to_vec();
        v[j] = if v[j] + h <= 1.0 { v[j] + h } else { v[j] - h };
        let v = clamp(v);
        simplex.push((problem.merit_at(&v)?.0, v));
    }
    let mut evaluations = p;
    while evaluations < options.maximum_local_evaluations {
        simplex.sort_by(|a, b| b.0.cmp(&a.0));
        let size = simplex[1..]
            .iter()
            .flat_map(|(_, v)| v.iter().zip(&simplex[0].1).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        if size < options.tolerance {
            break;
        }
        let centroid: Vec<f64> = (0..p)
            .map(|j| simplex[..p].iter().map(|(_, v)| v[j]).sum::<f64>() / p as f64)
            .collect();
        let worst = simplex[p].clone();
        let along = |t: f64| clamp(centroid.iter().zip(&worst.1).map(|(c, w)| c + t * (c - w)).collect());
        let reflected = along(1.0);
        let (fr, _) = problem.merit_at(&reflected)?;
        evaluations += 1;
        if fr.better_than(&simplex[0].0) {
            let expanded = along(2.0);
            let (fe, _) = problem.merit_at(&expanded)?;
            evaluations += 1;
            simplex[p] = if fe.better_than(&fr) {
                (fe, expanded)
            } else {
                (fr, reflected)
            };
        } else if fr.better_than(&simplex[p - 1].0) {
            simplex[p] = (fr, reflected);
        } else {
            let contracted = along(if fr.better_than(&worst.0) { 0.5 } else { -0.5 });
            let (fk, _) = problem.merit_at(&contracted)?;
            evaluations += 1;
            if fk.better_than(&worst.0) && fk.better_than(&fr.min_of(&worst.0)) {
                simplex[p] = (fk, contracted);
            } else {
                let best = simplex[0].1.clone();
                for vertex in simplex.iter_mut().skip(1) {
                    let v = clamp(best.iter().zip(&vertex.1).map(|(b, x)| b + 0.5 * (x - b)).collect());
                    *vertex = (problem.merit_at(&v)?.0, v);
                    evaluations += 1;
                }
            }
        }
    }
    simplex.sort_by(|a, b| b.0.cmp(&a.0));
    Ok(simplex.swap_remove(0))
}

impl Merit {
    fn min_of(&self, other: &Merit) -> Merit {
        if self.better_than(other) {
            *other
        } else {
            *self
        }
    }
}
