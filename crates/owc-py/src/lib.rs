//! `owc_py._owc`: the compiled half of the Python package `owc_py` (the pure-Python half lives in
//! `crates/owc-py/python/owc_py`). Thin by design: it converts and delegates to `owc-core`, mirroring
//! its modules — [`case`] (cases and their solves), [`hydro`] (hydrodynamic databases),
//! [`errors`] (the one error conversion), [`convert`] (the one place for numpy conversions),
//! [`dict`] (case dicts to the engine's case-file mirror, with field paths in every error),
//! [`arguments`] (every function argument, read by the rules of [`dict`], named in every error).

use pyo3::prelude::*;

/// Function arguments: the case-dict converter's rules, the function and argument named.
pub mod arguments;
pub mod case;
pub mod convert;
/// Case dicts to the engine's case-file mirror: strict types, numpy accepted, field paths.
pub mod dict;
pub mod errors;
pub mod hydro;
/// `fit` and `optimize`: the engine's tuning, reports as dicts.
pub mod tuning;

/// The compiled module.
#[pymodule]
fn _owc(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_class::<case::Case>()?;
    module.add_class::<hydro::HydroDatabase>()?;
    module.add_class::<convert::Columns>()?;
    module.add_function(wrap_pyfunction!(case::columns, module)?)?;
    module.add_function(wrap_pyfunction!(tuning::fit, module)?)?;
    module.add_function(wrap_pyfunction!(tuning::optimize, module)?)?;
    module.add("SolverError", py.get_type::<errors::SolverError>())?;
    module.add("NewtonError", py.get_type::<errors::NewtonError>())?;
    Ok(())
}
