//! `HydroDatabase`: hydrodynamic coefficients from arrays or table files, checked by the engine.

use std::path::PathBuf;

use num_complex::Complex64;
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use owc_core::{Dof, TableMetadata};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::{convert, errors};

/// Frequency-dependent added mass, radiation damping and excitation of a set of DOFs
/// (PHYSICS.md §3), SI units, time factor e^{+iωt}, DOF order surge, heave, pitch, piston.
#[pyclass(name = "HydroDatabase", module = "owc_py._owc", frozen)]
#[derive(Clone)]
pub struct HydroDatabase {
    /// The engine's database.
    pub inner: owc_core::HydroDatabase,
}

fn memory() -> PathBuf {
    PathBuf::from("<arrays>")
}

#[pymethods]
impl HydroDatabase {
    /// Builds and checks a database from arrays.
    ///
    /// dofs: names among "surge", "heave", "pitch", "piston" (any order; stored canonically);
    /// omega: (nw,) rad/s increasing; added_mass, radiation_damping: (nw, n, n) SI (row = force
    /// DOF); excitation: (nw, n) complex per unit wave amplitude, waves towards +x, e^{+iωt};
    /// hydrostatic_stiffness: (n, n). Raises ValueError with the rule broken.
    #[staticmethod]
    #[pyo3(signature = (dofs, omega, added_mass, radiation_damping, excitation, hydrostatic_stiffness, *,
        excitation_towards_negative_x=None, water_depth=None, rho=None, g=None, source=None, symmetry_tolerance=0.05))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays(
        dofs: Vec<String>,
        omega: PyReadonlyArray1<'_, f64>,
        added_mass: PyReadonlyArray3<'_, f64>,
        radiation_damping: PyReadonlyArray3<'_, f64>,
        excitation: PyReadonlyArray2<'_, Complex64>,
        hydrostatic_stiffness: PyReadonlyArray2<'_, f64>,
        excitation_towards_negative_x: Option<PyReadonlyArray2<'_, Complex64>>,
        water_depth: Option<f64>,
        rho: Option<f64>,
        g: Option<f64>,
        source: Option<String>,
        symmetry_tolerance: f64,
    ) -> PyResult<Self> {
        let parsed: Vec<Dof> = dofs
            .iter()
            .map(|name| {
                Dof::from_name(name).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "<arrays>: field `dofs`: unknown DOF `{name}`; expected surge, heave, pitch or piston"
                    ))
                })
            })
            .collect::<PyResult<_>>()?;
        // Canonical order: permute every array.
        let mut order: Vec<usize> = (0..parsed.len()).collect();
        order.sort_by_key(|&i| parsed[i]);
        let permute_matrix = |m: &nalgebra::DMatrix<f64>| {
            nalgebra::DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(order[i], order[j])])
        };
        let permute_vector = |v: &nalgebra::DVector<Complex64>| nalgebra::DVector::from_fn(v.len(), |i, _| v[order[i]]);
        let n = parsed.len();
        let shape_error = || PyValueError::new_err(format!("<arrays>: every array must match {n} DOFs"));
        let added_mass = convert::matrices(added_mass);
        let radiation_damping = convert::matrices(radiation_damping);
        let excitation = convert::vectors(excitation);
        let stiffness = convert::matrix(hydrostatic_stiffness);
        let negative = excitation_towards_negative_x.map(convert::vectors);
        let square = |m: &nalgebra::DMatrix<f64>| m.nrows() == n && m.ncols() == n;
        if !added_mass.iter().chain(&radiation_damping).all(square)
            || !square(&stiffness)
            || excitation.iter().chain(negative.iter().flatten()).any(|v| v.len() != n)
        {
            return Err(shape_error());
        }
        let inner = owc_core::HydroDatabase {
            dofs: order.iter().map(|&i| parsed[i]).collect(),
            omega_rad_s: convert::vector(omega),
            added_mass: added_mass.iter().map(permute_matrix).collect(),
            radiation_damping: radiation_damping.iter().map(permute_matrix).collect(),
            excitation: excitation.iter().map(permute_vector).collect(),
            excitation_towards_negative_x: negative.map(|list| list.iter().map(permute_vector).collect()),
            hydrostatic_stiffness: permute_matrix(&stiffness),
            added_mass_infinite_frequency: None,
            metadata: TableMetadata {
                water_depth_m: water_depth,
                water_density_kg_m3: rho,
                gravity_m_s2: g,
                notes: source.map(|s| vec![("source".to_string(), s)]).unwrap_or_default(),
            },
        };
        inner.check(&memory(), symmetry_tolerance).map_err(errors::to_py)?;
        Ok(HydroDatabase { inner })
    }

    /// Reads and checks an owc table file (docs/HYDRO_TABLE.md).
    #[staticmethod]
    #[pyo3(signature = (path, symmetry_tolerance=0.05))]
    fn read_table(path: PathBuf, symmetry_tolerance: f64) -> PyResult<Self> {
        owc_core::hydro::table::read_table(&path, symmetry_tolerance)
            .map(|inner| HydroDatabase { inner })
            .map_err(errors::to_py)
    }

    /// Writes the database as an owc table file.
    fn write_table(&self, path: PathBuf) -> PyResult<()> {
        std::fs::write(&path, owc_core::hydro::table::format_table(&self.inner))
            .map_err(|e| PyValueError::new_err(format!("{}: cannot write: {e}", path.display())))
    }

    /// DOF names, canonical order.
    #[getter]
    fn dofs(&self) -> Vec<&'static str> {
        self.inner.dofs.iter().map(|d| d.name()).collect()
    }

    /// Frequencies ω, rad/s.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_vec(py, self.inner.omega_rad_s.clone())
    }

    /// Added mass (nw, n, n), kg, kg·m, kg·m².
    #[getter]
    fn added_mass<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        convert::matrices_to_numpy(py, &self.inner.added_mass)
    }

    /// Radiation damping (nw, n, n), N·s/m, N·s, N·m·s/rad.
    #[getter]
    fn radiation_damping<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        convert::matrices_to_numpy(py, &self.inner.radiation_damping)
    }

    /// Excitation per unit amplitude, waves towards +x (nw, n), complex, N/m or N·m/m, e^{+iωt}.
    #[getter]
    fn excitation<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<Complex64>> {
        convert::vectors_to_numpy(py, &self.inner.excitation)
    }

    /// Excitation for waves towards −x, if known.
    #[getter]
    fn excitation_towards_negative_x<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<Complex64>>> {
        self.inner
            .excitation_towards_negative_x
            .as_ref()
            .map(|x| convert::vectors_to_numpy(py, x))
    }

    /// Hydrostatic stiffness (n, n), SI.
    #[getter]
    fn hydrostatic_stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::matrix_to_numpy(py, &self.inner.hydrostatic_stiffness)
    }

    /// Water depth the coefficients belong to, m (None if unknown).
    #[getter]
    fn water_depth(&self) -> Option<f64> {
        self.inner.metadata.water_depth_m
    }

    /// The table text (what `write_table` writes).
    fn to_table_string(&self) -> String {
        owc_core::hydro::table::format_table(&self.inner)
    }

    /// Rebuilds a database from `to_table_string()` (exact: numbers round-trip).
    #[staticmethod]
    #[pyo3(signature = (text, symmetry_tolerance=0.05))]
    fn from_table_string(text: &str, symmetry_tolerance: f64) -> PyResult<Self> {
        let origin = PathBuf::from("<table string>");
        let inner = owc_core::hydro::table::parse_table(text, &origin).map_err(errors::to_py)?;
        inner.check(&origin, symmetry_tolerance).map_err(errors::to_py)?;
        Ok(HydroDatabase { inner })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let constructor = py.get_type::<HydroDatabase>().getattr("from_table_string")?;
        let args = PyTuple::new(
            py,
            [
                slf.get().to_table_string().into_pyobject(py)?.into_any(),
                1.0f64.into_pyobject(py)?.into_any(),
            ],
        )?;
        PyTuple::new(py, [constructor, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let (lo, hi) = self.inner.frequency_range();
        format!(
            "HydroDatabase(dofs={:?}, {} frequencies from {lo} to {hi} rad/s)",
            self.dofs(),
            self.inner.omega_rad_s.len()
        )
    }

    /// Metadata notes as a dict.
    #[getter]
    fn notes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (k, v) in &self.inner.metadata.notes {
            dict.set_item(k, v)?;
        }
        Ok(dict)
    }
}
