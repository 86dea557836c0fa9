//! `Case`: a validated case, from a TOML file or a Python dict with the same fields, and its
//! frequency- and time-domain solves (the GIL is released while they run).

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::hydro::HydroDatabase;
use crate::{convert, dict, errors};

/// A floating-OWC case (docs/CASE_FORMAT.md), validated by the engine.
#[pyclass(name = "Case", module = "owc_py._owc", frozen)]
pub struct Case {
    inner: owc_core::Case,
    /// What rebuilds it: (constructor name, arguments) for pickling.
    origin: Py<PyTuple>,
}

#[pymethods]
impl Case {
    /// Reads and validates a case file; tables are found relative to it.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| owc_core::Case::from_file(&path)).map_err(errors::to_py)?;
        let origin = PyTuple::new(
            py,
            [
                "from_toml".into_pyobject(py)?.into_any(),
                path.into_pyobject(py)?.into_any(),
            ],
        )?;
        Ok(Case {
            inner,
            origin: origin.unbind(),
        })
    }

    /// Validates a dict with the fields of a case file. Relative table paths are resolved
    /// against `base_dir` (default: the working directory). `hydrodynamics` gives the
    /// coefficients as a HydroDatabase instead of a `[hydrodynamics]` source. numpy arrays and
    /// scalars are taken as lists and numbers. A value of the wrong kind (a bool or text where a
    /// number is expected, a float for a count, …) raises TypeError; a wrong value (out of range,
    /// wrong length, unknown or missing field, or an engine rule) ValueError; both name the full
    /// field path, e.g. `body.mass_kg` or `hydrodynamics.polygons.pieces[0][2]`.
    #[staticmethod]
    #[pyo3(signature = (data, base_dir=None, hydrodynamics=None))]
    fn from_dict(
        py: Python<'_>,
        data: &Bound<'_, PyAny>,
        base_dir: Option<PathBuf>,
        hydrodynamics: Option<PyRef<'_, HydroDatabase>>,
    ) -> PyResult<Self> {
        let base = base_dir.clone().unwrap_or_else(|| PathBuf::from("."));
        let path = base.join("<dict>");
        let file = dict::case_file(data).map_err(|fault| fault.into_py(&path.display().to_string()))?;
        let database = hydrodynamics.as_ref().map(|h| h.inner.clone());
        let inner = py
            .detach(|| owc_core::Case::from_case_file_with_database(file, &path, database))
            .map_err(errors::to_py)?;
        let origin = PyTuple::new(
            py,
            [
                "from_dict".into_pyobject(py)?.into_any(),
                data.clone(),
                base_dir.into_pyobject(py)?.into_any(),
                hydrodynamics
                    .map(|h| h.into_pyobject(py))
                    .transpose()?
                    .into_pyobject(py)?
                    .into_any(),
            ],
        )?;
        Ok(Case {
            inner,
            origin: origin.unbind(),
        })
    }

    /// The case name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Wave frequencies ω, rad/s.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_vec(py, self.inner.omega_rad_s.clone())
    }

    /// Models solved, e.g. ["sdof", "mdof"].
    #[getter]
    fn models(&self) -> Vec<&'static str> {
        self.inner.models.iter().map(|m| m.name()).collect()
    }

    /// The hydrodynamic coefficients (read, given or computed by the section solver).
    #[getter]
    fn hydrodynamics(&self) -> HydroDatabase {
        HydroDatabase {
            inner: self.inner.hydrodynamics.clone(),
        }
    }

    /// Frequency domain: {column: array} with the columns of frequency_domain.csv.
    fn run_frequency_domain<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = py
            .detach(|| owc_core::sweep::frequency_domain(&self.inner))
            .map_err(errors::to_py)?;
        convert::columns_to_dict(py, &owc_core::frequency_domain_columns(), &rows)
    }

    /// Time domain (the case's [time_domain] settings, or the defaults): a tuple
    /// ({column: array} like time_domain.csv, [{"model", "omega_rad_s", "series": {column: array}}]).
    fn run_time_domain<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let options = self.inner.time_domain.unwrap_or_default();
        let results = py
            .detach(|| owc_core::sweep::time_domain(&self.inner, &options, &|| {}))
            .map_err(errors::to_py)?;
        let rows = convert::columns_to_dict(py, &owc_core::time_domain_columns(), &results.rows)?;
        let series = PyList::empty(py);
        for s in &results.series {
            let item = PyDict::new(py);
            item.set_item("model", s.model.name())?;
            item.set_item("omega_rad_s", s.omega_rad_s)?;
            item.set_item(
                "series",
                convert::columns_to_dict(py, &owc_core::time_series_columns(), &s.samples)?,
            )?;
            series.append(item)?;
        }
        PyTuple::new(py, [rows.into_any(), series.into_any()])
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let origin = slf.get().origin.bind(py);
        let constructor = py
            .get_type::<Case>()
            .getattr(origin.get_item(0)?.extract::<String>()?.as_str())?;
        let args = origin.get_slice(1, origin.len());
        PyTuple::new(py, [constructor, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Case({:?}, {} frequencies, models {:?})",
            self.inner.name,
            self.inner.omega_rad_s.len(),
            self.models()
        )
    }
}

/// The columns of a result file: [(name, unit, description)] for "frequency_domain",
/// "time_domain", "comparison" or "time_series".
#[pyfunction]
pub fn columns(kind: &str) -> PyResult<Vec<(&'static str, &'static str, &'static str)>> {
    fn list<R>(columns: Vec<owc_core::Column<R>>) -> Vec<(&'static str, &'static str, &'static str)> {
        columns.iter().map(|c| (c.name, c.unit, c.description)).collect()
    }
    match kind {
        "frequency_domain" => Ok(list(owc_core::frequency_domain_columns())),
        "time_domain" => Ok(list(owc_core::time_domain_columns())),
        "comparison" => Ok(list(owc_core::comparison_columns())),
        "time_series" => Ok(list(owc_core::time_series_columns())),
        other => Err(PyValueError::new_err(format!(
            "unknown result kind `{other}`; expected frequency_domain, time_domain, comparison or time_series"
        ))),
    }
}
