//! The error type of `owc-core`: every failure of loading, validating or solving a case.

use std::path::PathBuf;

/// Everything that can go wrong in the engine.
///
/// Input errors ([`Error::Read`], [`Error::Parse`], [`Error::Invalid`]) name the file, the field
/// and the rule broken; solver errors carry the numbers that describe the failure.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file that could not be read.
        file: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// A file is not well-formed (TOML or CSV syntax, unknown or missing fields).
    #[error("{}: {message}", file.display())]
    Parse {
        /// The malformed file.
        file: PathBuf,
        /// What the parser said, with line and column where known.
        message: String,
    },
    /// A value breaks a physical or structural rule.
    #[error("{}: field `{field}`: {rule}", file.display())]
    Invalid {
        /// The file holding the value (`<memory>` for data built in code).
        file: PathBuf,
        /// The field, table entry or line at fault.
        field: String,
        /// The rule broken, with the offending value and its unit.
        rule: String,
    },
    /// A frequency outside the hydrodynamic table was requested (no extrapolation).
    #[error("ω = {} rad/s lies outside the hydrodynamic table [{}, {}] rad/s", Number(*omega_rad_s), Number(*minimum_rad_s), Number(*maximum_rad_s))]
    OutsideTable {
        /// The requested frequency, rad/s.
        omega_rad_s: f64,
        /// The lowest table frequency, rad/s.
        minimum_rad_s: f64,
        /// The highest table frequency, rad/s.
        maximum_rad_s: f64,
    },
    /// The orifice describing-function iteration did not reach its fixed point.
    #[error("orifice describing function did not converge at ω = {} rad/s after {iterations} iterations (relative residual {relative_residual:e})", Number(*omega_rad_s))]
    DescribingFunctionNotConverged {
        /// Wave frequency, rad/s.
        omega_rad_s: f64,
        /// Iterations made.
        iterations: usize,
        /// |G − G_eq| / G at the last iterate.
        relative_residual: f64,
    },
    /// Newton's method did not converge on a time step.
    #[error("Newton did not converge at t = {} s after {iterations} iterations (scaled correction {scaled_correction:e})", Number(*time_s))]
    NewtonNotConverged {
        /// Time of the step, s.
        time_s: f64,
        /// Iterations made.
        iterations: usize,
        /// Largest scaled correction of the last iteration, dimensionless.
        scaled_correction: f64,
    },
    /// Memory for a buffer whose size comes from the input could not be had.
    #[error("cannot allocate {} of memory for the {what}", crate::case::limits::Bytes(*bytes))]
    Allocation {
        /// What the memory was for.
        what: String,
        /// How much was asked for, bytes.
        bytes: f64,
    },
    /// The coupled (n+1)×(n+1) frequency-domain system could not be solved.
    #[error("the coupled frequency-domain system is singular at ω = {} rad/s", Number(*omega_rad_s))]
    SingularSystem {
        /// Wave frequency, rad/s.
        omega_rad_s: f64,
    },
}

impl Error {
    /// True for errors caused by the input (files, fields, values), false for solver failures.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            Error::Read { .. } | Error::Parse { .. } | Error::Invalid { .. } | Error::OutsideTable { .. }
        )
    }

    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(file: impl Into<PathBuf>, field: impl Into<String>, rule: impl Into<String>) -> Self {
        Error::Invalid {
            file: file.into(),
            field: field.into(),
            rule: rule.into(),
        }
    }
}

/// Result with the engine's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A number as messages print it: Rust's shortest round-trip form, in scientific notation
/// outside 1e-4 ≤ |x| < 1e6, so that 1e300 reads `1e300`, not a 301-digit integer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&magnitude) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Number;

    #[test]
    fn numbers_print_compactly() {
        assert_eq!(Number(1e300).to_string(), "1e300");
        assert_eq!(Number(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(Number(0.75).to_string(), "0.75");
        assert_eq!(Number(123456.5).to_string(), "123456.5");
        assert_eq!(Number(1e6).to_string(), "1e6");
        assert_eq!(Number(f64::NAN).to_string(), "NaN");
        assert_eq!(Number(0.0).to_string(), "0");
    }
}
