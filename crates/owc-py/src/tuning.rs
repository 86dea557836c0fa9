//! `owc_py.fit` and `owc_py.optimize`: the engine's tuning (`owc_core::tuning`, docs/TUNING.md)
//! with its reports as dicts. Thin: the arguments read, the core called, the report converted.

use std::path::{Path, PathBuf};

use owc_core::tuning::{self, Constraint, FitOptions, FreeParameter, Objective, OptimizeOptions, Points};
use owc_core::Model;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arguments::Argument;
use crate::errors;

/// `model`: "sdof" or "mdof" (None: "mdof").
fn model_of(function: &str, model: Option<&Bound<'_, PyAny>>) -> PyResult<Model> {
    let Some(model) = model.filter(|m| !m.is_none()) else {
        return Ok(Model::Mdof);
    };
    let name = Argument {
        function,
        name: "model",
    }
    .choice(model, &["sdof", "mdof"])?;
    Ok(Model::from_name(name).unwrap_or(Model::Mdof))
}

/// `free`: a dict {field path: (lower, upper)}, in its order.
fn free_parameters(function: &str, case: &Path, free: &Bound<'_, PyAny>) -> PyResult<Vec<FreeParameter>> {
    let argument = Argument { function, name: "free" };
    let dict = free
        .cast::<PyDict>()
        .map_err(|_| argument.wrong_type("must be a dict {field path: (lower, upper)}"))?;
    let mut parameters = Vec::with_capacity(dict.len());
    for (key, value) in dict.iter() {
        let field: String = argument.extract(&key)?;
        let (lower, upper): (f64, f64) = Argument {
            function,
            name: &format!("free[{field:?}]"),
        }
        .extract(&value)?;
        parameters.push(FreeParameter::new(case, &field, lower, upper).map_err(errors::to_py)?);
    }
    Ok(parameters)
}

fn read_case(function: &str, case: &Bound<'_, PyAny>) -> PyResult<(PathBuf, String)> {
    let path = Argument { function, name: "case" }.path(case)?;
    let text = owc_core::case::read_case_text(&path).map_err(errors::to_py)?;
    Ok((path, text))
}

/// The parameters of a report as a list of dicts (a fit's with its `standard_error`).
fn parameter_dicts<'py>(
    py: Python<'py>,
    parameters: &[tuning::TunedParameter],
    with_standard_error: bool,
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for p in parameters {
        let d = PyDict::new(py);
        d.set_item("field", &p.field)?;
        d.set_item("case_value", p.case_value)?;
        d.set_item("value", p.value)?;
        d.set_item("lower", p.lower)?;
        d.set_item("upper", p.upper)?;
        d.set_item("active_bound", p.active_bound)?;
        if with_standard_error {
            d.set_item("standard_error", p.standard_error)?;
        }
        list.append(d)?;
    }
    Ok(list)
}

/// Fits the free fields of the case file `case` to the measured points of the CSV `points`
/// (docs/TUNING.md: `period_s` and any of capture_width_ratio, chamber_pressure_amplitude_pa,
/// relative_stroke_amplitude_m, …, optional `<column>_uncertainty`, `weight`, `source`), the
/// `model`'s frequency-domain predictions by bounded least squares. `free` is a dict
/// {field path: (lower, upper)} in the fields' units, e.g. {"pto.area_m2": (1e-3, 3e-3)}.
///
/// Returns a dict: `parameters` (per field: case_value, value, lower, upper, active_bound,
/// standard_error), `residuals` (per measured value: line, period_s, quantity, measured,
/// predicted, residual, scale, weighted_residual, leave_one_out_predicted), `weighted_rms`,
/// `leave_one_out_weighted_rms`, `rms_by_quantity`, `cost`, `case_cost`, `jacobian`,
/// `sensitivities`, `correlation`, `variance_factor`, `termination`, `iterations`, `starts`,
/// `evaluations`, and `case_text`: the calibrated case file (only the fitted numbers changed).
/// Bad input raises ValueError naming the field; more free fields than measured values too.
#[pyfunction]
#[pyo3(signature = (case, points, free, model=None, leave_one_out=true))]
pub fn fit<'py>(
    py: Python<'py>,
    case: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    free: &Bound<'py, PyAny>,
    model: Option<&Bound<'py, PyAny>>,
    leave_one_out: bool,
) -> PyResult<Bound<'py, PyDict>> {
    const FUNCTION: &str = "fit";
    let (path, text) = read_case(FUNCTION, case)?;
    let points_path = Argument {
        function: FUNCTION,
        name: "points",
    }
    .path(points)?;
    let model = model_of(FUNCTION, model)?;
    let parameters = free_parameters(FUNCTION, &path, free)?;
    let options = FitOptions {
        leave_one_out,
        ..FitOptions::default()
    };
    let fitted = parameters.clone();
    let (report, case_text) = py
        .detach(|| {
            let points = Points::read(&points_path)?;
            let report = tuning::fit(&path, &text, &points, parameters, model, &options)?;
            let values: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
            let case_text = tuning::parameters::write_values(&text, &path, &fitted, &values)?;
            Ok((report, case_text))
        })
        .map_err(errors::to_py)?;
    let out = PyDict::new(py);
    out.set_item("model", report.model.name())?;
    out.set_item("parameters", parameter_dicts(py, &report.parameters, true)?)?;
    let residuals = PyList::empty(py);
    for r in &report.residuals {
        let d = PyDict::new(py);
        d.set_item("line", r.measured.line)?;
        d.set_item("period_s", r.measured.period_s)?;
        d.set_item("quantity", r.column)?;
        d.set_item("measured", r.measured.value)?;
        d.set_item("uncertainty", r.measured.uncertainty)?;
        d.set_item("weight", r.measured.weight)?;
        d.set_item("predicted", r.predicted)?;
        d.set_item("residual", r.residual)?;
        d.set_item("scale", r.scale)?;
        d.set_item("weighted_residual", r.weighted_residual)?;
        d.set_item("leave_one_out_predicted", r.leave_one_out_predicted)?;
        residuals.append(d)?;
    }
    out.set_item("residuals", residuals)?;
    out.set_item("value_count", report.value_count)?;
    out.set_item("point_count", report.point_count)?;
    out.set_item("weighted_rms", report.weighted_rms)?;
    out.set_item("leave_one_out_weighted_rms", report.leave_one_out_weighted_rms)?;
    let rms = PyDict::new(py);
    for (column, _, value) in &report.rms_by_quantity {
        rms.set_item(*column, *value)?;
    }
    out.set_item("rms_by_quantity", rms)?;
    out.set_item("cost", report.cost)?;
    out.set_item("case_cost", report.case_cost)?;
    out.set_item("jacobian", report.jacobian.clone())?;
    out.set_item("sensitivities", report.sensitivities.clone())?;
    out.set_item("correlation", report.correlation.clone())?;
    out.set_item("variance_factor", report.variance_factor)?;
    out.set_item("termination", report.termination.describe())?;
    out.set_item("iterations", report.iterations)?;
    out.set_item("starts", report.starts)?;
    out.set_item("evaluations", report.evaluations)?;
    out.set_item("case_text", case_text)?;
    Ok(out)
}

/// Maximizes `objective` — "cwr@T=1.25" (capture width ratio at a period, s), "mean_cwr@1.0..1.5"
/// (its mean over a band of periods, `band_points` equally spaced) or "aep" (annual energy over
/// the case's [power_matrix] and [scatter], kWh/year) — over the free fields of the case file
/// `case` (`free`: {field path: (lower, upper)}), under `constraints` {"max_pitch_rad": 0.25,
/// "max_stroke_m": …, "max_pressure_pa": …} (amplitudes over the objective's periods; 2σ over the
/// scatter's sea states for "aep").
///
/// Returns a dict: `parameters` (per field: case_value, value, lower, upper, active_bound),
/// `objective`, `pitch_rad`, `stroke_m`, `pressure_pa` at the optimum, `case` (the same at the
/// case's values, or None), `constraints` (per constraint: limit, value, active), `feasible`,
/// `grid_points`, `refused_points`, `evaluations`, and `case_text` (the optimized case file).
#[pyfunction]
#[pyo3(signature = (case, objective, free, constraints=None, model=None, band_points=tuning::optimize::DEFAULT_BAND_POINTS))]
pub fn optimize<'py>(
    py: Python<'py>,
    case: &Bound<'py, PyAny>,
    objective: &Bound<'py, PyAny>,
    free: &Bound<'py, PyAny>,
    constraints: Option<&Bound<'py, PyAny>>,
    model: Option<&Bound<'py, PyAny>>,
    band_points: usize,
) -> PyResult<Bound<'py, PyDict>> {
    const FUNCTION: &str = "optimize";
    let (path, text) = read_case(FUNCTION, case)?;
    let objective_text: String = Argument {
        function: FUNCTION,
        name: "objective",
    }
    .extract(objective)?;
    let objective = Objective::parse(&path, &objective_text, band_points).map_err(errors::to_py)?;
    let model = model_of(FUNCTION, model)?;
    let parameters = free_parameters(FUNCTION, &path, free)?;
    let mut limits = Vec::new();
    if let Some(constraints) = constraints.filter(|c| !c.is_none()) {
        let argument = Argument {
            function: FUNCTION,
            name: "constraints",
        };
        let dict = constraints
            .cast::<PyDict>()
            .map_err(|_| argument.wrong_type("must be a dict {name: limit}, e.g. {\"max_pitch_rad\": 0.25}"))?;
        for (key, value) in dict.iter() {
            let name: String = argument.extract(&key)?;
            let limit: f64 = Argument {
                function: FUNCTION,
                name: &format!("constraints[{name:?}]"),
            }
            .extract(&value)?;
            limits.push(Constraint::parse(&path, &format!("{name}={limit:?}")).map_err(errors::to_py)?);
        }
    }
    let free = parameters.clone();
    let (report, case_text) = py
        .detach(|| {
            let report = tuning::optimize(
                &path,
                &text,
                parameters,
                model,
                objective,
                &limits,
                &OptimizeOptions::default(),
            )?;
            let values: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
            let case_text = tuning::parameters::write_values(&text, &path, &free, &values)?;
            Ok((report, case_text))
        })
        .map_err(errors::to_py)?;
    let out = PyDict::new(py);
    out.set_item("model", report.model.name())?;
    out.set_item("objective_name", report.objective.describe())?;
    out.set_item("parameters", parameter_dicts(py, &report.parameters, false)?)?;
    let outcome = |o: &tuning::optimize::Outcome| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("objective", o.objective)?;
        d.set_item("pitch_rad", o.pitch_rad)?;
        d.set_item("stroke_m", o.stroke_m)?;
        d.set_item("pressure_pa", o.pressure_pa)?;
        Ok(d)
    };
    out.set_item("optimum", outcome(&report.outcome)?)?;
    out.set_item("objective", report.outcome.objective)?;
    out.set_item("case", report.case_outcome.as_ref().map(outcome).transpose()?)?;
    let constraints = PyList::empty(py);
    for c in &report.constraints {
        let d = PyDict::new(py);
        d.set_item("name", c.constraint.kind.name())?;
        d.set_item("limit", c.constraint.limit)?;
        d.set_item("value", c.value)?;
        d.set_item("active", c.active)?;
        constraints.append(d)?;
    }
    out.set_item("constraints", constraints)?;
    out.set_item("feasible", report.feasible)?;
    out.set_item("grid_points", report.grid_points)?;
    out.set_item("refused_points", report.refused_points)?;
    out.set_item("evaluations", report.evaluations)?;
    out.set_item("case_text", case_text)?;
    Ok(out)
}
