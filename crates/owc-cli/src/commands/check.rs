use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use owc_core::case::CoefficientSource;
use owc_core::radiation::RadiationModel;

use crate::files::{csv_text, OutputFiles};
use crate::CliError;

/// Arguments of `owc check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The case file (TOML) to validate.
    pub case: PathBuf,
    /// Stop after the checks and the work estimate: do not compute a section's coefficients
    /// (by default they are computed and checked, as `owc run` would).
    #[arg(long)]
    pub estimate_only: bool,
    /// Also write the radiation kernel K(t) of each model and its state-space fit to FILE
    /// (`radiation.csv`, docs/CSV_COLUMNS.md); never a file the case reads.
    #[arg(long, value_name = "FILE")]
    pub radiation: Option<PathBuf>,
    /// Check the coefficients alone: the environment and the table, BEM files or section (solved
    /// unless `--estimate-only`), not the device, `[chamber]`, `[pto]` or models (a plain hull
    /// without a piston passes).
    #[arg(long, conflicts_with = "radiation")]
    pub hydrodynamics_only: bool,
}

/// Validates the case and its table and estimates its work; computes and checks a section's
/// coefficients unless `--estimate-only`; solves no motion. Prints a summary when it is sound.
///
/// `--radiation` is checked (never a file the case reads, its folder usable) before any section
/// is solved.
pub fn run(args: &CheckArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    if args.hydrodynamics_only {
        return hydrodynamics_only(args, stdout);
    }
    let case = owc_core::CheckedCase::from_file(&args.case)?;
    let output = args
        .radiation
        .as_ref()
        .map(|path| OutputFiles::prepare("--radiation", path, vec![path.clone()], &case.input_files))
        .transpose()?;
    let models: Vec<&str> = case.models.iter().map(|m| m.name()).collect();
    let source = match &case.source {
        CoefficientSource::Section(model) => {
            format!("section solved at the case frequencies, {} DOFs", model.dofs().len())
        }
        CoefficientSource::Table { database, .. } | CoefficientSource::Database(database) => {
            let (lo, hi) = database.frequency_range();
            format!("table {lo:.4}–{hi:.4} rad/s, {} DOFs", database.dofs.len())
        }
        CoefficientSource::Bem { format, database, .. } => {
            let (lo, hi) = database.frequency_range();
            format!(
                "{} files {lo:.4}–{hi:.4} rad/s, {} DOFs",
                format.name(),
                database.dofs.len()
            )
        }
    };
    writeln!(
        stdout,
        "{}: valid case `{}`: {} wave frequencies from {:.4} to {:.4} rad/s ({source}), H = {} m, models {}",
        args.case.display(),
        case.name,
        case.omega_rad_s.len(),
        case.omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
        case.omega_rad_s.iter().copied().fold(0.0, f64::max),
        owc_core::Number(case.wave_height_m),
        models.join(", ")
    )?;
    writeln!(stdout, "  work: {}", case.work)?;
    for line in case.hygiene.lines() {
        writeln!(stdout, "  hydrodynamics hygiene: {line}")?;
    }
    if let Some(mooring) = &case.catenary {
        catenary(stdout, mooring)?;
    }
    if let Some(validation) = &case.validation {
        writeln!(
            stdout,
            "  validation: {} measured points (`{}`) from {}: {}",
            validation.points.len(),
            validation.label,
            validation.file.display(),
            validation.source
        )?;
    }
    if let Some(database) = case.source.database() {
        conventions(stdout, database)?;
    }
    let mut database = case.source.database().cloned();
    if !args.estimate_only && matches!(case.source, CoefficientSource::Section(_)) {
        let built = case.clone().build()?;
        database = Some(built.hydrodynamics.clone());
        writeln!(
            stdout,
            "  section coefficients computed and checked ({})",
            built
                .hydrodynamics
                .metadata
                .notes
                .iter()
                .find(|(key, _)| key == "source")
                .map(|(_, text)| text.as_str())
                .unwrap_or("built-in solver")
        )?;
    }
    if !args.estimate_only {
        if let Some(database) = &database {
            radiation(args, &case, database, output, stdout)?;
        }
    }
    writeln!(
        stdout,
        "  limits: {} panels per mesh, {} time steps, {} of memory ([limits] raises them)",
        case.limits.maximum_panels_per_mesh,
        owc_core::Number(case.limits.maximum_time_steps),
        owc_core::case::limits::Bytes(case.limits.maximum_memory_bytes)
    )?;
    Ok(())
}

/// `--hydrodynamics-only`: the environment and the coefficients of the case, read (or a section
/// solved, unless `--estimate-only`) and checked; the rest of the case is not looked at.
fn hydrodynamics_only(args: &CheckArgs, stdout: &mut dyn Write) -> Result<(), CliError> {
    let file = owc_core::case::parse_case_file(&owc_core::case::file::read_case_text(&args.case)?, &args.case)?;
    let hydro = &file.hydrodynamics;
    let (name, source, database, hygiene) = if hydro.two_wall.is_some() || hydro.polygons.is_some() {
        let case = owc_core::case::SectionCase::from_file(&args.case)?;
        let database = if args.estimate_only { None } else { Some(case.solve()?) };
        let source = format!(
            "section, {} DOFs, {} frequencies{}",
            case.model.dofs().len(),
            case.omega_rad_s.len(),
            if database.is_some() {
                ", computed and checked"
            } else {
                " (not solved: --estimate-only)"
            }
        );
        (case.name, source, database, Vec::new())
    } else {
        let case = owc_core::case::HydrodynamicsCase::from_file(&args.case, None)?;
        (case.name, case.source, Some(case.database), case.hygiene.lines())
    };
    let summary = match &database {
        Some(database) => {
            let (lo, hi) = database.frequency_range();
            format!(
                ": {} frequencies {lo:.4}–{hi:.4} rad/s, DOFs {}",
                database.omega_rad_s.len(),
                database.dofs.iter().map(|d| d.name()).collect::<Vec<_>>().join(", ")
            )
        }
        None => String::new(),
    };
    writeln!(
        stdout,
        "{}: valid coefficients of `{name}` ({source}){summary}; hydrodynamics only: the device, chamber, PTO and models are not checked",
        args.case.display()
    )?;
    for line in hygiene {
        writeln!(stdout, "  hydrodynamics hygiene: {line}")?;
    }
    if let Some(database) = &database {
        conventions(stdout, database)?;
    }
    Ok(())
}

/// The notes of a database that say how its files were read: the piston convention, and what
/// became of the ω = 0 and ω = ∞ added mass.
fn conventions(stdout: &mut dyn Write, database: &owc_core::HydroDatabase) -> Result<(), CliError> {
    for key in [
        "piston_mode",
        "weight_term",
        "added_mass_infinite_frequency",
        "added_mass_zero_frequency",
    ] {
        for (_, text) in database.metadata.notes.iter().filter(|(k, _)| k == key) {
            writeln!(stdout, "  {key}: {text}")?;
        }
    }
    Ok(())
}

/// The catenary lines at the mean position and their linearized stiffness.
fn catenary(stdout: &mut dyn Write, mooring: &owc_core::mooring::CatenaryMooring) -> Result<(), CliError> {
    let linearization = &mooring.linearization;
    let [_, fz, my] = linearization.mean_force;
    writeln!(
        stdout,
        "  catenary mooring: {} lines, mean surge offset {:.6} m (heave and pitch offsets neglected; the lines' mean pull F_z = {:.5} N, M_y = {:.5} N·m)",
        mooring.lines.len(),
        linearization.mean_surge_offset_m,
        fz,
        my
    )?;
    for (k, state) in linearization.lines.iter().enumerate() {
        writeln!(
            stdout,
            "    line {k}: {}, span {:.5} m, height {:.5} m, horizontal tension {:.6} N, fairlead tension {:.6} N, on the seabed {:.5} m",
            state.regime.name(),
            state.span_m,
            state.height_m,
            state.horizontal_tension_n,
            state.fairlead_tension_n,
            state.touchdown_length_m
        )?;
    }
    writeln!(
        stdout,
        "    linearized stiffness on (surge, heave, pitch) (N/m, N/rad; N·m/m, N·m/rad), added to body.mooring_stiffness:"
    )?;
    let k = &linearization.stiffness;
    for i in 0..3 {
        writeln!(
            stdout,
            "      [{:.6e}, {:.6e}, {:.6e}]",
            k[(i, 0)],
            k[(i, 1)],
            k[(i, 2)]
        )?;
    }
    Ok(())
}

/// Prints the radiation model of every model of the case (Cummins' equation: A∞, kernel,
/// state space); writes `radiation.csv` when asked. A table that cannot support a kernel is
/// reported, not refused (the frequency domain does not need one), unless `--radiation` asked
/// for a file and no model has a kernel.
fn radiation(
    args: &CheckArgs,
    case: &owc_core::CheckedCase,
    database: &owc_core::HydroDatabase,
    output: Option<OutputFiles>,
    stdout: &mut dyn Write,
) -> Result<(), CliError> {
    let origin = match &case.source {
        CoefficientSource::Table { path, .. } | CoefficientSource::Bem { path, .. } => path.clone(),
        _ => args.case.clone(),
    };
    // With radiation memory in the time domain, a table that cannot support the kernel (or a
    // time step too long for its poles) is refused, as `owc run` refuses it.
    let built = case.radiation_models(database)?;
    if !built.is_empty() {
        writeln!(
            stdout,
            "  time domain: radiation `{}` (Cummins' equation), time steps checked against the kernel and the poles",
            match case.radiation {
                owc_core::time_domain::RadiationKind::StateSpace => "state_space",
                owc_core::time_domain::RadiationKind::Convolution => "convolution",
                owc_core::time_domain::RadiationKind::Constant => "constant",
            }
        )?;
    }
    if let (Some(settings), Some(spectral)) = (&case.irregular, &case.spectral) {
        let states = owc_core::irregular_time_domain::sea_states(spectral).len();
        writeln!(
            stdout,
            "  irregular runs: {} models × {states} sea states × {} seeds, {} s each ({} s discarded, ramp {} s), {} components{}",
            case.models.len(),
            settings.seeds.len(),
            owc_core::Number(settings.duration_s),
            owc_core::Number(settings.transient_s),
            owc_core::Number(settings.ramp_s),
            settings.component_count,
            if settings.randomize_frequencies { " (randomized frequencies)" } else { "" }
        )?;
    }
    let settings = &case.radiation_settings;
    let mut rows = Vec::new();
    let mut first_error = None;
    for &model in &case.models {
        match RadiationModel::build(database, &origin, model.dofs(), settings) {
            Ok(mut radiation) => {
                radiation.report.power_error =
                    owc_core::case::radiation_power_error(&case.settings, database, model, &radiation);
                let report = radiation.report.to_string().replace('\n', "\n    ");
                writeln!(stdout, "  radiation memory ({}): {report}", model.name())?;
                rows.extend(radiation.kernel_rows(model));
            }
            Err(error) => {
                writeln!(stdout, "  radiation memory ({}): not available: {error}", model.name())?;
                first_error.get_or_insert(error);
            }
        }
    }
    if let Some(output) = output {
        if rows.is_empty() {
            if let Some(error) = first_error {
                return Err(error.into());
            }
        }
        let path = output.paths()[0].clone();
        let text = csv_text(&owc_core::results::radiation_columns(), &rows).map_err(|source| CliError::Write {
            path: path.clone(),
            source,
        })?;
        output.write(&[text])?;
        writeln!(stdout, "  wrote {} ({} rows)", path.display(), rows.len())?;
    }
    Ok(())
}
