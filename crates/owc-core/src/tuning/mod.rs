//! Calibration and optimization of a case's numbers (docs/TUNING.md): `owc fit` and
//! `owc optimize`, `owc_py.fit` and `owc_py.optimize`.
//!
//! - [`parameters`]: a free parameter — a number of the case file by its dotted field path, with
//!   its box — read and set in the parsed document, and written back into the case text;
//! - [`evaluation`]: the [`Evaluator`], the case prepared once (coefficients read once, one model,
//!   the frequency domain at the periods needed) and evaluated at values of the parameters, each
//!   evaluation checked by every rule of a case;
//! - [`least_squares`]: a bounded (projected) Levenberg–Marquardt method on the unit box;
//! - [`fit`]: measured points, the weighted least squares and its statistics (residuals, leave-one-out,
//!   sensitivities, correlations, active bounds);
//! - [`optimize`]: objectives (CWR at a period, mean CWR over a band, annual energy), amplitude
//!   constraints, a grid then a local search.

pub mod evaluation;
pub mod fit;
pub mod least_squares;
pub mod optimize;
pub mod parameters;

pub use evaluation::{EvaluationKind, Evaluator};
pub use fit::{fit, FitOptions, FitReport, Points};
pub use optimize::{optimize, Constraint, ConstraintKind, Objective, OptimizeOptions, OptimizeReport};
pub use parameters::{FreeParameter, TunedParameter};
