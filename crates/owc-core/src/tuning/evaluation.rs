//! One evaluation of a tuning: the case document with the free parameters set, checked again
//! by every rule of a case and solved in the frequency domain (or its sea states).
//!
//! The document is edited as parsed TOML, so that a value the case refuses (a mass that does not
//! float, an unstable mooring) is refused in a tuning too, naming its field. What a tuning holds
//! fixed is prepared once in [`Evaluator::new`]: the coefficient source is read (table, BEM files,
//! hygiene, checks) once and reused by every evaluation, and so is the `[[body.catenary]]` lines'
//! solution unless the tuning edits them ([`CheckedCase::from_case_file_with_inputs`]; the lines'
//! solve was most of an evaluation's checks), the spectral settings (sea states, the scatter file) are checked once with the case, and the
//! document asks for one model, the frequency domain only and the periods the tuning needs. No
//! file is read per evaluation.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use super::parameters::{FreeParameter, PathStep};
use crate::assembly::Model;
use crate::case::{Case, CaseFile, CheckedCase, ReusableInputs};
use crate::error::{Error, Number, Result};
use crate::results::ResponseRow;
use crate::sea_state::{SpectralResults, SpectralSettings};
use crate::sweep;

/// What one evaluation solves.
#[derive(Debug, Clone, PartialEq)]
pub enum EvaluationKind {
    /// Regular waves of the case's height at these periods (s): the frequency domain.
    Periods(Vec<f64>),
    /// The case's `[power_matrix]` with its `[scatter]`: the spectral frequency domain.
    AnnualEnergy,
}

/// The case prepared for repeated evaluation at values of its free parameters.
#[derive(Debug)]
pub struct Evaluator {
    path: PathBuf,
    text: String,
    document: toml::Table,
    reused: ReusableInputs,
    spectral: Option<SpectralSettings>,
    /// The free parameters, in the order of every value vector.
    pub parameters: Vec<FreeParameter>,
    /// The case's own values of the parameters.
    pub case_values: Vec<f64>,
    /// The model solved.
    pub model: Model,
    /// The periods solved (s), for [`EvaluationKind::Periods`]; empty otherwise.
    pub periods_s: Vec<f64>,
    /// The coefficients' band, rad/s.
    pub band_rad_s: (f64, f64),
    evaluations: AtomicUsize,
}

impl Evaluator {
    /// Prepares the case `text` (from `path`) for evaluations of `model` with `parameters` free.
    ///
    /// The case as written must pass `owc check`; each parameter must be a number of the case;
    /// and the case must be valid at each parameter's bounds (the other parameters at the case's
    /// values, held in their boxes), else the error names the field and the bound.
    pub fn new(
        path: &Path,
        text: &str,
        parameters: Vec<FreeParameter>,
        model: Model,
        kind: EvaluationKind,
    ) -> Result<Evaluator> {
        let evaluator = Evaluator::prepare(path, text, parameters, model, kind)?;
        evaluator.check_bounds()?;
        Ok(evaluator)
    }

    /// [`Evaluator::new`] without the check of the bounds (for callers that check their own
    /// inputs first, then call [`Evaluator::check_bounds`]).
    pub fn prepare(
        path: &Path,
        text: &str,
        parameters: Vec<FreeParameter>,
        model: Model,
        kind: EvaluationKind,
    ) -> Result<Evaluator> {
        if parameters.is_empty() {
            return Err(Error::invalid(
                path,
                "free",
                "no free parameter: give at least one FIELD=LO..HI",
            ));
        }
        for (k, p) in parameters.iter().enumerate() {
            if parameters[..k].iter().any(|q| q.field == p.field) {
                return Err(Error::invalid(path, &p.field, "is freed twice"));
            }
        }
        let base = CheckedCase::from_toml_str(text, path)?;
        let mut document: toml::Table =
            toml::from_str(text.strip_prefix('\u{feff}').unwrap_or(text)).map_err(|e| Error::Parse {
                file: path.to_path_buf(),
                message: crate::error::compact_numbers(&e.to_string()),
            })?;
        let case_values = parameters
            .iter()
            .map(|p| p.value_in(&document, path))
            .collect::<Result<Vec<f64>>>()?;
        let spectral = match &kind {
            EvaluationKind::Periods(_) => None,
            EvaluationKind::AnnualEnergy => Some(annual_energy_settings(path, base.spectral.as_ref())?),
        };
        let periods_s = match &kind {
            EvaluationKind::Periods(periods) => {
                let mut periods = periods.clone();
                periods.sort_by(f64::total_cmp);
                periods.dedup();
                periods
            }
            EvaluationKind::AnnualEnergy => Vec::new(),
        };
        prepare(&mut document, model, &periods_s);
        let file = to_case_file(&document, path)?;
        let mut reused = CheckedCase::reusable_inputs(&file, path)?;
        // Lines edited by the tuning (or their water) are solved again at every evaluation.
        let lines_edited = parameters.iter().any(|p| {
            matches!(p.path.first(), Some(PathStep::Key(s)) if s == "environment")
                || matches!(p.path.get(..2), Some([PathStep::Key(b), PathStep::Key(c)]) if b == "body" && c == "catenary")
        });
        if lines_edited {
            reused.lines = None;
        }
        let Some(database) = reused.source.database() else {
            return Err(Error::invalid(
                path,
                "hydrodynamics",
                "a tuning needs coefficients read from a table or BEM files (a section would be solved at every evaluation): write the section's table with `owc hydro` and name it in `table`",
            ));
        };
        let omega = &database.omega_rad_s;
        let band_rad_s = (omega[0], omega[omega.len() - 1]);
        Ok(Evaluator {
            path: path.to_path_buf(),
            text: text.to_owned(),
            document,
            reused,
            spectral,
            parameters,
            case_values,
            model,
            periods_s,
            band_rad_s,
            evaluations: AtomicUsize::new(0),
        })
    }

    /// The case file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The case's values held in the box: where a tuning starts.
    pub fn start(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(&self.case_values)
            .map(|(p, &x)| x.clamp(p.lower, p.upper))
            .collect()
    }

    /// Evaluations made so far (cases checked and solved, or refused).
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// The case at `values` of the free parameters: checked by every rule and built.
    pub fn case(&self, values: &[f64]) -> Result<Case> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let mut document = self.document.clone();
        for (parameter, &value) in self.parameters.iter().zip(values) {
            parameter.set_in(&mut document, value);
        }
        let file = to_case_file(&document, &self.path)?;
        let mut case = CheckedCase::from_case_file_with_inputs(file, &self.path, &self.reused)?.build()?;
        if self.spectral.is_some() {
            case.settings.spectral = self.spectral.clone();
        }
        Ok(case)
    }

    /// The frequency-domain rows of the model at [`Evaluator::periods_s`], in that order.
    pub fn frequency_domain(&self, values: &[f64]) -> Result<Vec<ResponseRow>> {
        sweep::frequency_domain(&self.case(values)?)
    }

    /// The spectral results of the model (power matrix and annual energy).
    pub fn sea_states(&self, values: &[f64]) -> Result<SpectralResults> {
        sweep::sea_states(&self.case(values)?)
    }

    /// The case text with the parameters set to `values` (only those numbers changed).
    pub fn case_text_with(&self, values: &[f64]) -> Result<String> {
        super::parameters::write_values(&self.text, &self.path, &self.parameters, values)
    }

    /// Each parameter at each of its bounds (the others at [`Evaluator::start`]) must give a
    /// valid case: the box is inside the field's own range.
    pub fn check_bounds(&self) -> Result<()> {
        let start = self.start();
        for (j, parameter) in self.parameters.iter().enumerate() {
            for (bound, which) in [(parameter.lower, "lower"), (parameter.upper, "upper")] {
                let mut values = start.clone();
                values[j] = bound;
                if let Err(error) = self.case(&values) {
                    if !error.is_input_error() {
                        continue; // a solver failure at a bound is the search's business
                    }
                    return Err(Error::invalid(
                        &self.path,
                        &parameter.field,
                        format!(
                            "the {which} bound {} lies outside what the case accepts: {}",
                            Number(bound),
                            error.message_with_causes()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The edits every evaluation shares: one model, the frequency domain only (the time domain and
/// its checks are not a tuning's), the periods asked for, and no `[validation]` or spectral
/// sections (the sea states are checked once, with the case, and handed in).
fn prepare(document: &mut toml::Table, model: Model, periods_s: &[f64]) {
    for section in ["validation", "sea_state", "power_matrix", "scatter"] {
        document.remove(section);
    }
    let solve = document
        .entry("solve")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(solve) = solve {
        solve.insert("models".into(), toml::Value::Array(vec![model.name().into()]));
        solve.insert("frequency_domain".into(), true.into());
        solve.insert("time_domain".into(), false.into());
        solve.remove("spectral_frequencies");
        solve.remove("allow_energy_outside_band");
    }
    if periods_s.is_empty() {
        return;
    }
    if let Some(toml::Value::Table(waves)) = document.get_mut("waves") {
        for key in ["periods_s", "omega_rad_s", "table_frequencies"] {
            waves.remove(key);
        }
        waves.insert(
            "periods_s".into(),
            toml::Value::Array(periods_s.iter().map(|&t| toml::Value::Float(t)).collect()),
        );
    }
}

fn to_case_file(document: &toml::Table, path: &Path) -> Result<CaseFile> {
    toml::Value::Table(document.clone())
        .try_into()
        .map_err(|e: toml::de::Error| Error::Parse {
            file: path.to_path_buf(),
            message: crate::error::compact_numbers(&e.to_string()),
        })
}

/// The case's power matrix and scatter (its `[sea_state]` dropped): what the annual energy needs.
fn annual_energy_settings(path: &Path, spectral: Option<&SpectralSettings>) -> Result<SpectralSettings> {
    match spectral {
        Some(settings) if settings.power_matrix.is_some() && settings.scatter.is_some() => {
            let mut settings = settings.clone();
            settings.sea_states.clear();
            Ok(settings)
        }
        _ => Err(Error::invalid(
            path,
            "scatter",
            "the annual energy needs the case's `[power_matrix]` and `[scatter]`",
        )),
    }
}
