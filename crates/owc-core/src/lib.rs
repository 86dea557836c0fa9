//! # owc-core — the engine of owc
//!
//! A floating oscillating-water-column wave energy converter: a hull moving in surge, heave and
//! pitch, an internal water column (a massless piston), compressible chamber air and a turbine
//! or orifice. The physics follows `PHYSICS.md` of the project; conventions are SI units,
//! time factor e^{+iωt} and the DOF order surge, heave, pitch, piston ([`dof::Dof`]).
//!
//! ## Data flow
//!
//! ```text
//! case.toml ──► case::file            read and parsed: CaseFile, the TOML as written (serde mirror)
//!          ──► case::checks          every field checked into domain types, full field paths in
//!                 │                  errors: environment and waves, device (body, [[body.catenary]]
//!                 │                  via mooring::linearize, chamber, PTO; its static stability),
//!                 │                  solve and time domain, spectral (sea states), and with the
//!                 │                  coefficients an isentropic chamber's stroke (checks::stroke)
//!          ──► case::source          the coefficient source, CoefficientSource: owc's table
//!                 │                  (hydro::table), WAMIT, Nemoh, Capytaine or BEMIO files
//!                 │                  (source::bem), a database handed in, or a 2D section
//!                 │                  (source::section, not solved yet); read data through
//!                 │                  hydro::hygiene (band, irregular frequencies, repair; a
//!                 │                  HygieneReport) before its checks
//!          ──► case::limits          WorkEstimate: panels, memory, time steps, against Limits
//!          ──► case::CheckedCase     CaseSettings + the source + the estimate      (`owc check`)
//!          ──► CheckedCase::build ──► Case: the same CaseSettings + its HydroDatabase (+ the
//!                 │  radiation models case::radiation builds when `radiation` asks for memory)
//!                 │  CoefficientSource::into_database; a section through source::section::solve:
//!                 │       section::SectionModel ─► per mesh level: bem::Mesh, bem::Influence,
//!                 │       solver::Solver (once), then per ω solver::Solver::body_integrals
//!                 │       (rayon over ω)
//!                 ▼
//! sweep::frequency_domain(case)
//!   for every model (SDOF, MDOF) and wave frequency ω:
//!     HydroDatabase::coefficients_at(ω)          A(ω), B(ω), X(ω), C      (hydro)
//!     assembly::CoupledSystem::assemble          M, C_moor, f_p, C_a      (device, assembly)
//!     frequency::solve                           (ξ̂, p̂), orifice G_eq   (frequency)
//!     results::ResponseRow::new           power, CWR, m*, c*, Z*, P*, bounds::UnitPowerBounds,
//!                                         validity::ValidityLimits (the linear range)
//!   ──► Vec<ResponseRow>, written by the front ends through results::frequency_domain_columns
//!
//! sweep::sea_states(case)                 (sea states, power matrix, scatter; rayon over sea states)
//!   per model and quadrature ω: sea_state::ResponseBasis (one LU of Z for X and f_p)
//!   per sea state: spectrum::Spectrum weights → sea_state::solve_cached (the Gaussian fixed
//!                 point; a turbine on a rotor: pto::spectral_rotor, its SpeedTable per thread)
//!   ──► sea_state::SpectralResults, written through results::sea_state_columns
//!
//! sweep::time_domain(case, options, progress)        (parallel over (model, ω) with rayon)
//!   for every model and ω: the same CoupledSystem, then
//!     time_domain::simulate   excitation (regular wave) → plant (M + A, B, C, f_p, drag, memory hook)
//!                             → step: Newmark-β, effective matrix factored once, the linear
//!                               mechanics eliminated, bracketed Newton on the scalar pressure
//!                             → recorder (samples, harmonics, powers, Newton statistics)
//!     ResponseRow::from_time_domain   first harmonics, mean p Q, energy balance, Newton statistics
//!   ──► TimeDomainResults { rows, series }; sweep::compare pairs them with the frequency domain
//!
//! radiation::RadiationModel::build(database, dofs)     (once per model, for Cummins' equation)
//!   B(ω) extended beyond the band ─► K(t) samples, Ogilvie checks, A∞ (table or least squares)
//!   ─► per-pair vector fits of K̃(iω) ─► one passive MIMO state space; RadiationReport
//!   convolution::ConvolutionMemory: μ by the trapezoidal rule at the run's Δt
//!
//! tuning::Evaluator (the case once: coefficients read once, one model, the periods needed)
//!   per value of the free parameters: the TOML document edited ─► CheckedCase (every rule) ─►
//!   sweep::frequency_domain (or sweep::sea_states) ─► tuning::fit (bounded Levenberg–Marquardt,
//!   statistics) or tuning::optimize (grid, then golden section / Nelder–Mead)
//! ```
//!
//! The command line (`owc-cli`) and the Python module (`owc-py`) are thin layers over this
//! crate; it knows nothing of them.

/// The coupled system of a model at one frequency.
pub mod assembly;
/// Upper bounds on the absorbed power: all modes, and the chamber PTO reactive or passive.
pub mod bounds;
/// Case files, in stages: the file, its checks, the coefficient source, the limits, the `Case`.
pub mod case;
/// Body, chamber and power take-off.
pub mod device;
/// Degrees of freedom and their canonical order.
pub mod dof;
/// Quadratic drag losses: channels, describing function and Gaussian linearization.
pub mod drag;
/// Physical constants and the fluid environment.
pub mod environment;
/// The engine's error type.
pub mod error;
/// Frequency-domain solver (linear turbine, orifice describing function).
pub mod frequency;
/// The vocabulary of Froude scaling: units and what a case key does under scaling (a leaf).
pub mod froude;
/// Hydrodynamic database, its checks and its table format.
pub mod hydro;
/// Irregular seas in the time domain: settings, result rows, `irregular_time_domain.csv`.
pub mod irregular_time_domain;
/// Quasi-static catenary mooring lines, linearized into the body's mooring stiffness.
pub mod mooring;
/// The run plan: the analyses a case asks for and the result tables they make (file names,
/// columns with units, rows), for every front end.
pub mod plan;
/// Power take-off laws (linear turbine, orifice): one file per law, one interface for the time
/// domain, the describing function, the Gaussian linearization and the outputs.
pub mod pto;
/// Radiation memory: A∞, the kernel K(t) and its state-space model (Cummins' equation).
pub mod radiation;
/// A measured record in the time domain: result rows, `record_time_domain.csv`, `record_spectrum.csv`.
pub mod record_time_domain;
/// A record run against measured series: side by side, RMS error, correlation, time lag, bands.
pub mod record_validation;
/// Result rows and the CSV column table.
pub mod results;
/// Froude scaling of a case and its coefficients (laboratory model ↔ prototype).
pub mod scaling;
/// Irregular seas in the frequency domain: spectral response, Gaussian orifice linearization.
pub mod sea_state;
/// Built-in 2D section solver: geometry to hydrodynamic coefficients (boundary elements).
pub mod section;
/// One-sided wave spectra of irregular seas: shapes, moments, periods, power flux.
pub use waves::spectrum;
/// Sweeps over the frequencies and models of a case.
pub mod sweep;
/// Time-domain integration: Newmark-β with the linear mechanics eliminated and Newton on the
/// chamber pressure alone.
pub mod time_domain;
/// Calibration to measured points and optimization of a case's numbers (`owc fit`, `owc optimize`).
pub mod tuning;
/// `turbine_curve.csv`: a turbine's curve as the engine interpolates it, with its rotor.
pub mod turbine_table;
/// Measured points (`[validation]`) to set beside the results.
pub mod validation;
/// The range of a linear answer: amplitude limits (`[validity]`) and the ratios of a response.
pub mod validity;
/// Waves, the layer below the solvers: dispersion, spectra, sea states, their components, regular
/// waves, and [`waves::WaveInput`], one wave input of a run whatever its kind.
pub mod waves;

pub use assembly::{CoupledSystem, LinearResponse, Model};
pub use case::{Case, CaseSettings, CheckedCase};
pub use device::{Body, Chamber, Device, PowerTakeOff};
pub use dof::Dof;
pub use environment::Environment;
pub use error::{Error, Number, Result};
pub use frequency::{FrequencyDomainOptions, FrequencyResponse};
pub use hydro::{HydroCoefficients, HydroDatabase, TableMetadata};
pub use irregular_time_domain::{irregular_time_domain_columns, IrregularRow, IrregularSettings};
pub use results::{
    annual_energy_columns, comparison_columns, frequency_domain_columns, sea_state_columns, time_domain_columns,
    time_series_columns, Cell, Column, ComparisonRow, ResponseRow,
};
pub use time_domain::{ChamberLaw, TimeDomainOptions, TimeStep};
