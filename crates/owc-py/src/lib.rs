//! Python module `owc_py`: the owc engine from Python (filled by issue 5; for now the version
//! and a frequency-domain run of a case file, so that the binding path is exercised).

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// Runs the frequency domain of a case file and returns the CSV columns as a dict of lists.
#[pyfunction]
fn run_frequency_domain(path: &str) -> PyResult<std::collections::BTreeMap<String, Vec<String>>> {
    let case = owc_core::Case::from_file(std::path::Path::new(path)).map_err(to_py_error)?;
    let rows = owc_core::sweep::frequency_domain(&case).map_err(to_py_error)?;
    let mut out = std::collections::BTreeMap::new();
    for column in owc_core::frequency_domain_columns() {
        out.insert(
            column.name.to_string(),
            rows.iter().map(|r| (column.value)(r).render()).collect(),
        );
    }
    Ok(out)
}

fn to_py_error(error: owc_core::Error) -> PyErr {
    if error.is_input_error() {
        PyValueError::new_err(error.to_string())
    } else {
        PyRuntimeError::new_err(error.to_string())
    }
}

/// The compiled module.
#[pymodule]
fn owc_py(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_function(wrap_pyfunction!(run_frequency_domain, module)?)?;
    Ok(())
}
