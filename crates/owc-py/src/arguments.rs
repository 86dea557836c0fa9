//! Function arguments to Rust values, in one place: every argument of the module is read here
//! with the rules of the case-dict converter ([`crate::dict`]) — a bool is not a number, a float
//! is not a count, text is not a number, an integer too large for its type is a `ValueError`
//! (never an `OverflowError`); numpy arrays and scalars and `os.PathLike` values are accepted —
//! and every message starts with the function and the argument, e.g.
//! ``HydroDatabase.read_wamit: `modes["piston"]`: wrong type: …``.
//!
//! Wrong kinds of value raise `TypeError`; the right kind with a wrong value `ValueError`.

use std::path::{Path, PathBuf};

use owc_core::Number;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use serde::de::DeserializeOwned;

use crate::dict;

/// Where an argument belongs: the function (as Python spells it) and the argument's name.
#[derive(Clone, Copy, Debug)]
pub struct Argument<'a> {
    /// e.g. `HydroDatabase.read_wamit`.
    pub function: &'a str,
    /// e.g. `modes`.
    pub name: &'a str,
}

impl Argument<'_> {
    /// A `ValueError` naming the argument and the rule it breaks: ``function: `name` rule``
    /// (`rule` reads on from the name: "must be …", "is empty …").
    pub fn rule_broken(&self, rule: impl std::fmt::Display) -> PyErr {
        PyValueError::new_err(format!("{}: `{}` {rule}", self.function, self.name))
    }

    /// A `ValueError` naming the argument: ``function: `name`: what``.
    pub fn invalid(&self, what: impl std::fmt::Display) -> PyErr {
        PyValueError::new_err(format!("{}: `{}`: {what}", self.function, self.name))
    }

    /// A `TypeError` naming the argument: ``function: `name`: what``.
    pub fn wrong_type(&self, what: impl std::fmt::Display) -> PyErr {
        PyTypeError::new_err(format!("{}: `{}`: {what}", self.function, self.name))
    }

    /// The value as `T`, read by the case-dict converter.
    pub fn extract<T: DeserializeOwned>(&self, value: &Bound<'_, PyAny>) -> PyResult<T> {
        dict::Value::new(value)
            .and_then(T::deserialize)
            .map_err(|fault| fault.into_argument_py(self.function, self.name))
    }

    /// An optional argument: `None` (or left out) is `None`.
    pub fn optional<T: DeserializeOwned>(&self, value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<T>> {
        value.filter(|v| !v.is_none()).map(|v| self.extract(v)).transpose()
    }

    /// A number that must be finite and > 0 (or ≥ 0 with `allow_zero`), `unit` for the message.
    pub fn positive(&self, value: f64, unit: &str, allow_zero: bool) -> PyResult<f64> {
        if value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0)) {
            return Ok(value);
        }
        let rule = if allow_zero {
            "finite and ≥ 0"
        } else {
            "finite and > 0"
        };
        Err(self.rule_broken(format!("must be {rule}{}{unit}, got {}", space(unit), Number(value))))
    }

    /// A water depth in m: > 0, `inf` for deep water.
    pub fn depth(&self, value: f64) -> PyResult<f64> {
        if value > 0.0 {
            Ok(value)
        } else {
            Err(self.rule_broken(format!("must be > 0 m (inf: deep water), got {}", Number(value))))
        }
    }

    /// A path of a file or directory to read: str or `os.PathLike`, not empty.
    pub fn path(&self, value: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
        let text: String = self.extract(value)?;
        if text.is_empty() {
            return Err(self.rule_broken("is empty: expected a path"));
        }
        Ok(PathBuf::from(text))
    }

    /// A path to write to: a [`path`](Self::path) whose last part names a file (not `dir/`,
    /// `.` or `..`) and, with `hidden_refused`, does not start with a dot (a stem `""` or
    /// `dir/.` would write the hidden files `.1`, `.3`, … instead of named ones).
    pub fn output_path(&self, value: &Bound<'_, PyAny>, hidden_refused: bool) -> PyResult<PathBuf> {
        let path = self.path(value)?;
        let text = path.to_string_lossy();
        // The last part as written: `Path::file_name` would read `dir/.` as `dir`.
        let name = text.rsplit(['/', std::path::MAIN_SEPARATOR]).next().unwrap_or_default();
        if name.is_empty() || name == "." || name == ".." {
            return Err(self.rule_broken(format!("= {text:?} names a directory, not a file")));
        }
        if hidden_refused && name.starts_with('.') {
            return Err(self.rule_broken(format!(
                "= {text:?} starts its name with a dot: the files written would be hidden (`{name}.1`, …); give a name such as `out/buoy`"
            )));
        }
        Ok(path)
    }

    /// One of `choices`.
    pub fn choice<'c>(&self, value: &Bound<'_, PyAny>, choices: &[&'c str]) -> PyResult<&'c str> {
        let text: String = self.extract(value)?;
        choices.iter().find(|c| **c == text).copied().ok_or_else(|| {
            let expected: Vec<String> = choices.iter().map(|c| format!("{c:?}")).collect();
            self.rule_broken(format!(
                "= {:?} is unknown; expected {}",
                text.chars().take(40).collect::<String>(),
                expected.join(", ")
            ))
        })
    }

    /// The value as the Python class `T` (a `HydroDatabase`, …).
    pub fn instance<'a, 'py, T: pyo3::PyClass>(
        &self,
        value: &'a Bound<'py, PyAny>,
        class: &str,
    ) -> PyResult<&'a Bound<'py, T>> {
        value.cast::<T>().map_err(|_| {
            let type_name = value.get_type().name().map(|n| n.to_string()).unwrap_or_default();
            self.wrong_type(format!("expected a {class}, got {type_name}"))
        })
    }
}

fn space(unit: &str) -> &'static str {
    if unit.is_empty() {
        ""
    } else {
        " "
    }
}

/// Refuses to write `outputs` over one of `inputs` (the files the data was read from): writing
/// them would replace the source with the copy. Compared as canonical paths (symbolic links and
/// `..` resolved); an output that does not exist yet is no input.
pub fn refuse_overwriting_inputs(argument: Argument<'_>, outputs: &[PathBuf], inputs: &[PathBuf]) -> PyResult<()> {
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    let inputs: Vec<PathBuf> = inputs.iter().filter_map(|p| canonical(p)).collect();
    for output in outputs {
        if let Some(resolved) = canonical(output) {
            if inputs.contains(&resolved) {
                return Err(argument.invalid(format!(
                    "would overwrite {}, a file this database was read from; write elsewhere",
                    output.display()
                )));
            }
        }
    }
    Ok(())
}

/// Writes every file or none: each goes to a temporary file beside it, and only when all are
/// written are they moved into place (a failure removes the temporaries and leaves the old files).
pub fn write_all_or_nothing(argument: Argument<'_>, files: &[(PathBuf, &str)]) -> PyResult<()> {
    let temporary = |path: &Path| {
        let mut name = path.as_os_str().to_owned();
        name.push(format!(".owc-tmp-{}", std::process::id()));
        PathBuf::from(name)
    };
    let cleanup = |upto: usize| {
        for (path, _) in &files[..upto] {
            let _ = std::fs::remove_file(temporary(path));
        }
    };
    // A directory in the way would stop the move after the first files are in place.
    if let Some((path, _)) = files.iter().find(|(path, _)| path.is_dir()) {
        return Err(argument.invalid(format!("{}: cannot write: it is a directory", path.display())));
    }
    for (k, (path, text)) in files.iter().enumerate() {
        if let Err(error) = std::fs::write(temporary(path), text) {
            cleanup(k + 1);
            return Err(argument.invalid(format!("{}: cannot write: {error}", path.display())));
        }
    }
    for (k, (path, _)) in files.iter().enumerate() {
        if let Err(error) = std::fs::rename(temporary(path), path) {
            for (later, _) in &files[k..] {
                let _ = std::fs::remove_file(temporary(later));
            }
            return Err(argument.invalid(format!("{}: cannot write: {error}", path.display())));
        }
    }
    Ok(())
}
