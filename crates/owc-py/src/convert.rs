//! Numpy conversions, in one place: result rows to a dict of column arrays, and arrays to and
//! from the engine's matrices.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use owc_core::{Cell, Column};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Columns of rows as a dict {name: array}: numbers as float64 (NaN where the CSV is empty),
/// counts as int64, text as a list of str.
pub fn columns_to_dict<'py, R>(py: Python<'py>, columns: &[Column<R>], rows: &[R]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for column in columns {
        let cells: Vec<Cell> = rows.iter().map(|r| (column.value)(r)).collect();
        match cells.first() {
            Some(Cell::Text(_)) => {
                let texts: Vec<&str> = cells
                    .iter()
                    .map(|c| if let Cell::Text(t) = c { *t } else { "" })
                    .collect();
                dict.set_item(column.name, texts)?;
            }
            Some(Cell::Count(_)) => {
                let counts: Vec<i64> = cells
                    .iter()
                    .map(|c| if let Cell::Count(n) = c { *n as i64 } else { -1 })
                    .collect();
                dict.set_item(column.name, PyArray1::from_vec(py, counts))?;
            }
            _ => {
                let numbers: Vec<f64> = cells
                    .iter()
                    .map(|c| if let Cell::Number(v) = c { *v } else { f64::NAN })
                    .collect();
                dict.set_item(column.name, PyArray1::from_vec(py, numbers))?;
            }
        }
    }
    Ok(dict)
}

/// A stack of n×n matrices (nw, n, n) from numpy.
pub fn matrices(array: PyReadonlyArray3<'_, f64>) -> Vec<DMatrix<f64>> {
    let view = array.as_array();
    let (nw, n, m) = view.dim();
    (0..nw)
        .map(|k| DMatrix::from_fn(n, m, |i, j| view[[k, i, j]]))
        .collect()
}

/// One matrix from numpy.
pub fn matrix(array: PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let view = array.as_array();
    let (n, m) = view.dim();
    DMatrix::from_fn(n, m, |i, j| view[[i, j]])
}

/// A stack of complex vectors (nw, n) from numpy.
pub fn vectors(array: PyReadonlyArray2<'_, Complex64>) -> Vec<DVector<Complex64>> {
    let view = array.as_array();
    let (nw, n) = view.dim();
    (0..nw).map(|k| DVector::from_fn(n, |i, _| view[[k, i]])).collect()
}

/// A float vector from numpy.
pub fn vector(array: PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    array.as_array().to_vec()
}

/// Matrices to a (nw, n, n) array.
pub fn matrices_to_numpy<'py>(py: Python<'py>, list: &[DMatrix<f64>]) -> Bound<'py, PyArray3<f64>> {
    let n = list.first().map(|m| m.nrows()).unwrap_or(0);
    let data: Vec<Vec<Vec<f64>>> = list
        .iter()
        .map(|m| (0..n).map(|i| (0..n).map(|j| m[(i, j)]).collect()).collect())
        .collect();
    PyArray3::from_vec3(py, &data).unwrap_or_else(|_| PyArray3::zeros(py, [0, 0, 0], false))
}

/// Complex vectors to a (nw, n) array.
pub fn vectors_to_numpy<'py>(py: Python<'py>, list: &[DVector<Complex64>]) -> Bound<'py, PyArray2<Complex64>> {
    let data: Vec<Vec<Complex64>> = list.iter().map(|v| v.iter().copied().collect()).collect();
    PyArray2::from_vec2(py, &data).unwrap_or_else(|_| PyArray2::zeros(py, [0, 0], false))
}

/// One matrix to a 2D array.
pub fn matrix_to_numpy<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let data: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect();
    PyArray2::from_vec2(py, &data).unwrap_or_else(|_| PyArray2::zeros(py, [0, 0], false))
}
