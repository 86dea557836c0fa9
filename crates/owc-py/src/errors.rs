//! The one conversion of engine errors into Python exceptions: bad input → `ValueError` with the
//! message the CLI prints; solver failures → `SolverError` (a `RuntimeError`), Newton failures →
//! `NewtonError` (a `SolverError`) carrying `time_s`, `iterations` and `scaled_correction`.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(owc_py, SolverError, PyRuntimeError, "A solve of the owc engine failed.");
pyo3::create_exception!(
    owc_py,
    NewtonError,
    SolverError,
    "Newton's method did not converge on a time step (attributes time_s, iterations, scaled_correction)."
);

/// Converts an engine error.
pub fn to_py(error: owc_core::Error) -> PyErr {
    // A solver failure in its run's context: the whole chain in the message, the solver's own
    // error for the type.
    let message = error.message_with_causes();
    match error.into_innermost() {
        owc_core::Error::NewtonNotConverged {
            time_s,
            iterations,
            scaled_correction,
        } => Python::attach(|py| {
            let err = NewtonError::new_err(message);
            let value = err.value(py);
            let _ = value.setattr("time_s", time_s);
            let _ = value.setattr("iterations", iterations);
            let _ = value.setattr("scaled_correction", scaled_correction);
            err
        }),
        e if e.is_input_error() => PyValueError::new_err(message),
        _ => SolverError::new_err(message),
    }
}

/// The same error with the pseudo-file `path` (e.g. `base_dir/<dict>`, which the engine needs
/// to resolve relative paths) named `shown` (`<dict>`): no message points at a file that does
/// not exist. Errors about other files keep their paths.
pub fn shown_as(mut error: owc_core::Error, path: &Path, shown: &str) -> owc_core::Error {
    match &mut error {
        owc_core::Error::Read { file, .. }
        | owc_core::Error::Parse { file, .. }
        | owc_core::Error::Invalid { file, .. }
            if file == path =>
        {
            *file = PathBuf::from(shown);
        }
        _ => {}
    }
    error
}
