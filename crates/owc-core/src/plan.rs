//! The run plan: which analyses a case runs, which result tables they make, under which file
//! names, with which columns — one plan for the command line (`owc run` writes the tables and
//! prints their summaries, `owc columns` lists the registry) and the Python module (`run_all`,
//! `run_frequency_domain`, `run_sea_states`, `run_time_domain`, `columns(kind)`), neither of
//! which holds an analysis plan of its own.
//!
//! - [`REGISTRATIONS`]: every kind of result table, registered once — its entry of the
//!   registry, the files of it a checked case writes, and its tables from a run's results;
//! - [`planned_files`]: the files a checked case will write, known before anything runs (the
//!   CLI checks none of them is an input and stages them), read off the registrations;
//! - [`analyses`] and [`run`]: every [`Analysis`] the case asks for, in order, into
//!   [`RunResults`]; [`run_analyses`]: some of them alone (one the case lacks is
//!   [`Error::NotInCase`]);
//! - [`tables`]: the results as [`Table`]s (file name, kind, what it is of, columns with units,
//!   rows of cells, summary lines), in the registry's order, read off the registrations; a
//!   table's file is always one of [`planned_files`]; [`text_files`]: the hygiene report and the
//!   `[validation]` points;
//! - [`registry`]: every kind of table owc writes with its columns and the analysis that makes
//!   it, which `owc columns` prints and [`columns`] / [`kinds_of`] read.
//!
//! **What a new result table touches** (counted on the last one added, `turbine_curve.csv`,
//! issue 22): its own file (its rows and [`Column`]s, `turbine_table.rs`) and two
//! registrations — its `pub mod` line in `lib.rs` and one element of [`REGISTRATIONS`] (its
//! registry entry, its planned files and its tables, side by side, so they cannot disagree): two
//! code files besides its own (three registrations with a new [`Analysis`]: its variant, its arm
//! of [`run_analyses`] and of [`time_domain_run_count`]). The CLI, `owc columns`,
//! `owc_py.columns(kind)` and `Case.run_all()` pick it up unchanged; docs/CSV_COLUMNS.md is
//! regenerated from `owc columns`.
//!
//! **What a new wave input touches** (counted on `[record]`, issue 23; the exercise done for a
//! hypothetical second measured input, `[paddle]`, a wave maker's signal driving its own runs).
//! Its own files, one per layer it reaches: the input in `waves/` (`waves/record.rs`: it
//! implements [`crate::waves::WaveInput`] and holds its section's serde mirror,
//! [`crate::waves::record::RecordSection`]), its case section (`case/checks/record.rs`: one
//! `impl WaveInputSection` with its check, the files it names and its Froude rules), its runs
//! (`sweep/record.rs`) and, since it has results of its own, its rows (`record_time_domain.rs`).
//! Its registrations, three:
//! 1. the case file's field of its section (`case/file.rs`, one line: serde needs the named
//!    field, and `#[serde(flatten)]` would lose the TOML errors' line numbers and field lists);
//! 2. its line in `case/wave_inputs.rs`'s list (`record: Record => RecordSettings`), from which
//!    its settings field (read as `case.record`), its check (after the built-in sections'),
//!    its input files and its sections and scaling rules (`owc scale`) are all read: `checked.rs`,
//!    `settings.rs`, `inputs.rs` and `scaling.rs` name no wave input;
//! 3. here, only when it has an analysis and tables of its own: its [`Analysis`] variant, its
//!    element of `ANALYSES` (whether a case asks for it, its run, its run count), its
//!    [`RunResults`] field and one element of [`REGISTRATIONS`] per table (with its arm of the
//!    time-series element when it writes time series); and its variant in the test's list.
//!
//! Plus a `mod` line per own file (`waves/mod.rs`, `case/checks/mod.rs`, `sweep/mod.rs`,
//! `lib.rs`). Before issue 23's restructuring it was seven shared files (`waves/mod.rs`'s enum
//! variant and two arms; `case/file.rs`; `case/settings.rs`; `case/checked.rs`, call and field;
//! `case/inputs.rs`, three entries; `scaling.rs`, a section, six rules and a `Rule` variant with
//! its arm; and here the variant, three arms, the results field and the tables). A wave input
//! that needs no table of its own (one more kind of η(t) for the existing runs) stops at its
//! files and registrations 1 and 2. The sea states (`[sea_state]`, `[power_matrix]`,
//! `[scatter]`) and the regular waves (`[waves]`) stay built-in sections (see
//! [`crate::case::wave_inputs`] for why).
//! A new heading or height of the regular waves is a field of `waves/regular.rs` and `[waves]`
//! (`waves.heading_deg`: `case/file.rs`, `case/checks/environment.rs`, `case/settings.rs`).

use crate::assembly::Model;
use crate::case::{Case, CaseSettings};
use crate::error::{Error, Result};
use crate::record_time_domain::{
    record_spectrum_columns, record_time_domain_columns, RECORD_SPECTRUM_FILE, RECORD_TIME_DOMAIN_FILE,
};
use crate::record_validation::{
    agreement_columns, side_by_side_columns, RECORD_VALIDATION_FILE, RECORD_VALIDATION_SERIES_FILE,
};
use crate::results::{Cell, Column};
use crate::sea_state::SpectralResults;
use crate::sweep::irregular::IrregularResults;
use crate::sweep::record::RecordResults;
use crate::sweep::TimeDomainResults;
use crate::turbine_table::{turbine_curve_columns, turbine_curve_rows, writes_turbine_curve, TURBINE_CURVE_FILE};
use crate::waves::{record, regular, spectral};
use crate::ResponseRow;

mod summary;

/// File name of the frequency-domain results.
pub const FREQUENCY_DOMAIN_FILE: &str = "frequency_domain.csv";
/// File name of the time-domain summary.
pub const TIME_DOMAIN_FILE: &str = "time_domain.csv";
/// File name of the side-by-side comparison.
pub const COMPARISON_FILE: &str = "comparison.csv";
/// File name of the `[sea_state]` results.
pub const SEA_STATES_FILE: &str = "sea_states.csv";
/// File name of the power matrix.
pub const POWER_MATRIX_FILE: &str = "power_matrix.csv";
/// File name of the annual energy.
pub const ANNUAL_ENERGY_FILE: &str = "annual_energy.csv";
/// File name of what the hygiene stage changed in the coefficients read (written only when it
/// changed something; the text comes from [`crate::hydro::hygiene::HygieneReport::to_text`]).
pub const HYGIENE_FILE: &str = "hydrodynamics_hygiene.txt";
/// File name of the irregular time-domain runs.
pub const IRREGULAR_TIME_DOMAIN_FILE: &str = "irregular_time_domain.csv";

/// Name of the time-series file of one model and frequency (rad/s).
pub fn time_series_file(model: Model, omega_rad_s: f64) -> String {
    format!("time_series_{}_{}.csv", model.name(), regular::label(omega_rad_s))
}

/// Name of the time-series file of one model, sea state (its index in
/// irregular_time_domain.csv) and seed.
pub fn irregular_time_series_file(model: Model, sea_state_index: usize, seed: u64) -> String {
    format!(
        "time_series_{}_{}.csv",
        model.name(),
        spectral::label(sea_state_index, seed)
    )
}

/// Name of the time-series file of one model's run under the case's `[record]`.
pub fn record_time_series_file(model: Model) -> String {
    format!("time_series_{}_{}.csv", model.name(), record::LABEL)
}

/// A column of a result table: its header, unit and meaning.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSpec {
    /// Header text (snake case, unit suffix).
    pub name: &'static str,
    /// SI unit, `-` for dimensionless, `text` for labels.
    pub unit: &'static str,
    /// What the column holds.
    pub description: &'static str,
}

/// A result table: its file name, kind, columns and rows of cells (one per column), what it is
/// of and the lines that sum it up.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// File name in the run folder.
    pub file: String,
    /// Its kind: the registry's name of its columns ([`TableEntry::kinds`]), e.g.
    /// `frequency_domain`, `power_matrix`, `time_series`.
    pub kind: &'static str,
    /// What a table of a kind with many files is of (a time series: its model and wave), as
    /// (name, value): `("model", "sdof"), ("omega_rad_s", 3.1)`; empty for the other tables.
    pub about: Vec<(&'static str, Cell)>,
    /// The columns.
    pub columns: Vec<ColumnSpec>,
    /// The rows, each a cell per column.
    pub rows: Vec<Vec<Cell>>,
    /// Lines that sum the table up for a reader (`owc run` prints them): peaks, powers, errors.
    pub summary: Vec<String>,
}

impl Table {
    /// The table of `rows` under `columns`, named `file`, of `kind`.
    pub fn new<R>(file: impl Into<String>, kind: &'static str, columns: &[Column<R>], rows: &[R]) -> Table {
        Table {
            file: file.into(),
            kind,
            about: Vec::new(),
            columns: specs(columns),
            rows: rows
                .iter()
                .map(|r| columns.iter().map(|c| (c.value)(r)).collect())
                .collect(),
            summary: Vec::new(),
        }
    }

    /// The same table, of `about`.
    fn of(mut self, about: Vec<(&'static str, Cell)>) -> Table {
        self.about = about;
        self
    }

    /// The same table, summed up by `summary`.
    fn summed_up(mut self, summary: Vec<String>) -> Table {
        self.summary = summary;
        self
    }
}

/// A text file of a run (the hygiene report, the `[validation]` points as the case gives them)
/// and the lines that sum it up.
#[derive(Debug, Clone, PartialEq)]
pub struct TextFile {
    /// File name in the run folder.
    pub file: String,
    /// Its text.
    pub text: String,
    /// Lines that sum it up for a reader.
    pub summary: Vec<String>,
}

/// One analysis of a case: what [`run_analyses`] runs and a table of the registry comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// The regular waves in the frequency domain (`frequency_domain.csv`).
    FrequencyDomain,
    /// The sea states, power matrix and annual energy (`[sea_state]`, `[power_matrix]`,
    /// `[scatter]`).
    SeaStates,
    /// The regular waves in the time domain (`time_domain.csv`, `comparison.csv` beside the
    /// frequency domain, the time series).
    RegularTimeDomain,
    /// The sea states in the time domain (`irregular_time_domain.csv`, its time series).
    IrregularTimeDomain,
    /// The `[record]` in the time domain (`record_*.csv`, its time series).
    RecordTimeDomain,
}

/// Everything a run of a case computes; an analysis not run is `None`.
#[derive(Debug, Clone, Default)]
pub struct RunResults {
    /// Frequency-domain rows.
    pub frequency_domain: Option<Vec<ResponseRow>>,
    /// Spectral results (sea states, power matrix, annual energy).
    pub spectral: Option<SpectralResults>,
    /// The regular time domain.
    pub regular_time_domain: Option<TimeDomainResults>,
    /// The irregular runs.
    pub irregular_time_domain: Option<IrregularResults>,
    /// The record runs.
    pub record_time_domain: Option<RecordResults>,
}

/// Whether the case writes `record_validation*.csv`.
fn validates_record(case: &CaseSettings) -> bool {
    case.record.as_ref().is_some_and(|r| !r.validation.is_empty())
}

/// The analyses the case asks for, in the order [`run`] runs them ([`ANALYSES`]' order): the
/// frequency domain, the sea states (with it), then the time domain's regular, irregular and
/// record runs.
pub fn analyses(case: &CaseSettings) -> Vec<Analysis> {
    ANALYSES
        .iter()
        .filter(|r| (r.asked)(case))
        .map(|r| r.analysis)
        .collect()
}

/// One analysis, registered once: whether a case asks for it, how it runs into its part of
/// [`RunResults`], and how many time-domain runs it reports. [`analyses`], [`run_analyses`] and
/// [`time_domain_run_count`] are read off [`ANALYSES`].
struct AnalysisRegistration {
    /// The analysis.
    analysis: Analysis,
    /// Whether [`run`] runs it for the case.
    asked: fn(&CaseSettings) -> bool,
    /// Runs it into its part of the results ([`Error::NotInCase`] when the case lacks what it
    /// needs).
    run: fn(&Case, &mut RunResults, &(dyn Fn() + Sync)) -> Result<()>,
    /// The time-domain runs it reports through `progress`.
    runs: fn(&Case) -> usize,
}

/// Every analysis, in the order [`run`] runs them. A new analysis is its [`Analysis`] variant,
/// its element here and its field of [`RunResults`].
const ANALYSES: &[AnalysisRegistration] = &[
    AnalysisRegistration {
        analysis: Analysis::FrequencyDomain,
        asked: |case| case.solve_frequency_domain,
        run: |case, results, _| {
            results.frequency_domain = Some(crate::sweep::frequency_domain(case)?);
            Ok(())
        },
        runs: |_| 0,
    },
    AnalysisRegistration {
        analysis: Analysis::SeaStates,
        asked: |case| case.solve_frequency_domain && case.spectral.is_some(),
        run: |case, results, _| {
            if case.spectral.is_none() {
                return Err(not_in_case(
                    case,
                    "no sea state to solve: give `[sea_state]` or `[power_matrix]` (docs/SEA_STATES.md)",
                ));
            }
            results.spectral = Some(crate::sweep::sea_states(case)?);
            Ok(())
        },
        runs: |_| 0,
    },
    AnalysisRegistration {
        analysis: Analysis::RegularTimeDomain,
        asked: |case| case.time_domain.is_some(),
        run: |case, results, progress| {
            let options = case.time_domain.unwrap_or_default();
            results.regular_time_domain = Some(crate::sweep::time_domain(case, &options, progress)?);
            Ok(())
        },
        runs: |case| case.models.len() * case.omega_rad_s.len(),
    },
    AnalysisRegistration {
        analysis: Analysis::IrregularTimeDomain,
        asked: |case| case.time_domain.is_some() && case.irregular.is_some(),
        run: |case, results, progress| {
            if case.irregular.is_none() {
                return Err(not_in_case(
                    case,
                    "no irregular runs: they need `solve.time_domain = true` and `[sea_state]` or `[power_matrix]` (docs/TIME_DOMAIN.md)",
                ));
            }
            results.irregular_time_domain = Some(crate::sweep::irregular::irregular(case, progress)?);
            Ok(())
        },
        runs: crate::sweep::irregular::run_count,
    },
    AnalysisRegistration {
        analysis: Analysis::RecordTimeDomain,
        asked: |case| case.time_domain.is_some() && case.record.is_some(),
        run: |case, results, progress| {
            if case.record.is_none() || case.time_domain.is_none() {
                return Err(not_in_case(
                    case,
                    "no record run: it needs `[record]` and `solve.time_domain = true` (docs/RECORDS.md)",
                ));
            }
            let record = crate::sweep::record::record(case)?;
            for _ in &record.rows {
                progress();
            }
            results.record_time_domain = Some(record);
            Ok(())
        },
        runs: |case| case.models.len(),
    },
];

/// The case lacks what an analysis needs: `missing` says what.
fn not_in_case(case: &Case, missing: &'static str) -> Error {
    Error::NotInCase {
        file: case.path.clone(),
        case: case.name.clone(),
        missing,
    }
}

/// The registration of `analysis` (every [`Analysis`] has one: a test checks it).
fn registration(analysis: Analysis) -> Option<&'static AnalysisRegistration> {
    ANALYSES.iter().find(|r| r.analysis == analysis)
}

/// The time-domain analysis of a front end that asks for one (Python's `run_time_domain`):
/// the irregular runs when `irregular` says so, by default when the case has them; else the
/// regular waves.
pub fn time_domain_analysis(case: &CaseSettings, irregular: Option<bool>) -> Analysis {
    if irregular.unwrap_or(case.irregular.is_some()) {
        Analysis::IrregularTimeDomain
    } else {
        Analysis::RegularTimeDomain
    }
}

/// The files a case writes into its run folder, in the order the CLI stages them: each
/// registered table's files ([`REGISTRATIONS`], in the registry's order), then the hygiene report.
pub fn planned_files(case: &CaseSettings) -> Vec<String> {
    let mut names: Vec<String> = REGISTRATIONS.iter().flat_map(|r| (r.files)(case)).collect();
    if !case.hygiene.is_empty() {
        names.push(HYGIENE_FILE.to_string());
    }
    names
}

/// Runs every analysis the case asks for ([`analyses`]); `progress` is called once per finished
/// time-domain run.
pub fn run(case: &Case, progress: &(dyn Fn() + Sync)) -> Result<RunResults> {
    run_analyses(case, &analyses(case), progress)
}

/// Runs `analyses` of the case, in the order given; each fills its part of [`RunResults`]. One
/// the case does not hold is an [`Error::NotInCase`] (sea states without `[sea_state]` or
/// `[power_matrix]`, irregular runs without them or the time domain, a record run without
/// `[record]` and the time domain); the regular time domain runs with the case's
/// `[time_domain]` or its defaults.
pub fn run_analyses(case: &Case, analyses: &[Analysis], progress: &(dyn Fn() + Sync)) -> Result<RunResults> {
    let mut results = RunResults::default();
    for &analysis in analyses {
        let registered = registration(analysis)
            .ok_or_else(|| not_in_case(case, "an analysis owc does not register (a bug: see ANALYSES)"))?;
        (registered.run)(case, &mut results, progress)?;
    }
    Ok(results)
}

/// Time-domain runs [`run`] reports through `progress`.
pub fn time_domain_run_count(case: &Case) -> usize {
    analyses(case)
        .into_iter()
        .filter_map(registration)
        .map(|r| (r.runs)(case))
        .sum()
}

/// The result tables of `results`, in the order they are written: each registered table's
/// ([`REGISTRATIONS`], in the registry's order; CSV tables only, the text files are
/// [`text_files`]). A table's file is one of [`planned_files`] when `results` is a [`run`] of the
/// case; [`run_analyses`] of some analyses gives their tables alone (comparison.csv needs both
/// the frequency domain and the regular time domain).
pub fn tables(case: &Case, results: &RunResults) -> Vec<Table> {
    REGISTRATIONS.iter().flat_map(|r| (r.make)(case, results)).collect()
}

/// The text files of a case's run: the `[validation]` points (validation.csv, as read) and what
/// the hygiene stage changed (when it changed something), in the order they are written.
pub fn text_files(case: &CaseSettings) -> Result<Vec<TextFile>> {
    let mut files = Vec::new();
    if let Some(validation) = &case.validation {
        files.push(TextFile {
            file: crate::validation::VALIDATION_FILE.to_string(),
            text: validation.to_csv()?,
            summary: Vec::new(),
        });
    }
    if !case.hygiene.is_empty() {
        files.push(TextFile {
            file: HYGIENE_FILE.to_string(),
            text: case.hygiene.to_text(),
            summary: case
                .hygiene
                .lines()
                .iter()
                .map(|line| format!("  hydrodynamics hygiene: {line}"))
                .collect(),
        });
    }
    Ok(files)
}

/// One entry of the registry of result tables: how `owc columns` (and docs/CSV_COLUMNS.md) name
/// it, the kinds of table it stands for, the analysis that makes them, a note on its rows, and
/// its columns.
#[derive(Debug, Clone, PartialEq)]
pub struct TableEntry {
    /// The kinds of table with these columns ([`Table::kind`]; Python's `owc_py.columns(kind)`):
    /// `["sea_states", "power_matrix"]`, `["time_series"]`, ….
    pub kinds: Vec<&'static str>,
    /// The file (or file pattern) and, in parentheses, what writes it.
    pub heading: String,
    /// The analysis whose run makes it (`None`: written from the case, or by another command).
    pub analysis: Option<Analysis>,
    /// A sentence on its rows, when the columns alone do not say it.
    pub note: Option<String>,
    /// Every column of its files.
    pub columns: Vec<ColumnSpec>,
    /// The first column `owc columns` lists (time_domain.csv: after frequency_domain.csv's,
    /// which the note names); 0 for the others.
    pub listed_from: usize,
}

impl TableEntry {
    /// The columns `owc columns` lists under the heading.
    pub fn listed_columns(&self) -> &[ColumnSpec] {
        &self.columns[self.listed_from..]
    }
}

fn specs<R>(columns: &[Column<R>]) -> Vec<ColumnSpec> {
    columns
        .iter()
        .map(|c| ColumnSpec {
            name: c.name,
            unit: c.unit,
            description: c.description,
        })
        .collect()
}

fn entry(
    kinds: &[&'static str],
    heading: &str,
    analysis: Option<Analysis>,
    note: Option<String>,
    columns: Vec<ColumnSpec>,
) -> TableEntry {
    TableEntry {
        kinds: kinds.to_vec(),
        heading: heading.to_string(),
        analysis,
        note,
        columns,
        listed_from: 0,
    }
}

/// Every result table owc writes, in the order of docs/CSV_COLUMNS.md: the one registry
/// `owc columns` prints and `owc_py.columns(kind)` reads, one entry per element of
/// [`REGISTRATIONS`].
pub fn registry() -> Vec<TableEntry> {
    REGISTRATIONS.iter().map(|r| (r.entry)()).collect()
}

/// One kind of result table, registered once: its entry of the [`registry`] (what `owc columns`
/// lists), the files of it a checked case will write, and its tables from a run's results.
/// [`registry`], [`planned_files`] and [`tables`] are read off [`REGISTRATIONS`], so that what is
/// listed, what is staged and what is written cannot disagree.
struct Registration {
    /// Its entry of the registry.
    entry: fn() -> TableEntry,
    /// The files of it a checked case writes (none when the case does not make it).
    files: fn(&CaseSettings) -> Vec<String>,
    /// Its tables from a run's results (none when its analysis did not run).
    make: fn(&Case, &RunResults) -> Vec<Table>,
}

/// Files named when `condition` holds.
fn when(condition: bool, names: &[&str]) -> Vec<String> {
    if condition {
        names.iter().map(|n| n.to_string()).collect()
    } else {
        Vec::new()
    }
}

/// Every kind of result table, in the registry's order (docs/CSV_COLUMNS.md). A new table is
/// its own file (its rows and [`Column`]s) and one element here.
const REGISTRATIONS: &[Registration] = &[
    Registration {
        entry: || {
            entry(
                &["frequency_domain"],
                FREQUENCY_DOMAIN_FILE,
                Some(Analysis::FrequencyDomain),
                None,
                specs(&crate::frequency_domain_columns()),
            )
        },
        files: |case| when(case.solve_frequency_domain, &[FREQUENCY_DOMAIN_FILE]),
        make: |case, results| {
            let Some(rows) = &results.frequency_domain else {
                return Vec::new();
            };
            vec![Table::new(
                FREQUENCY_DOMAIN_FILE,
                "frequency_domain",
                &crate::frequency_domain_columns(),
                rows,
            )
            .summed_up(summary::regular_waves(case, "frequency domain", rows))]
        },
    },
    Registration {
        entry: || {
            let shared = crate::frequency_domain_columns().len();
            let mut time_domain = entry(
                &["time_domain"],
                TIME_DOMAIN_FILE,
                Some(Analysis::RegularTimeDomain),
                Some(format!(
                    "The {shared} columns of frequency_domain.csv (first harmonics over the averaging window), then:"
                )),
                specs(&crate::time_domain_columns()),
            );
            time_domain.listed_from = shared;
            time_domain
        },
        files: |case| when(case.time_domain.is_some(), &[TIME_DOMAIN_FILE]),
        make: |case, results| {
            let Some(regular) = &results.regular_time_domain else {
                return Vec::new();
            };
            vec![Table::new(
                TIME_DOMAIN_FILE,
                "time_domain",
                &crate::time_domain_columns(),
                &regular.rows,
            )
            .summed_up(summary::regular_waves(case, "time domain", &regular.rows))]
        },
    },
    Registration {
        entry: || {
            entry(
                &["comparison"],
                COMPARISON_FILE,
                Some(Analysis::RegularTimeDomain),
                None,
                specs(&crate::comparison_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && case.solve_frequency_domain,
                &[COMPARISON_FILE],
            )
        },
        make: |_, results| match (&results.frequency_domain, &results.regular_time_domain) {
            (Some(rows), Some(regular)) => vec![Table::new(
                COMPARISON_FILE,
                "comparison",
                &crate::comparison_columns(),
                &crate::sweep::compare(rows, &regular.rows),
            )],
            _ => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["time_series"],
                "time_series_<model>_omega_<ω>.csv",
                Some(Analysis::RegularTimeDomain),
                None,
                specs(&crate::time_series_columns()),
            )
        },
        files: |case| {
            let mut names = Vec::new();
            if case.time_domain.is_none() {
                return names;
            }
            for model in &case.models {
                for &omega in &case.time_series_omega_rad_s {
                    names.push(time_series_file(*model, omega));
                }
            }
            if let Some(settings) = &case.irregular {
                for model in &case.models {
                    for &k in &settings.time_series_sea_states {
                        for &seed in &settings.seeds {
                            names.push(irregular_time_series_file(*model, k, seed));
                        }
                    }
                }
            }
            if case.record.is_some() {
                names.extend(case.models.iter().map(|model| record_time_series_file(*model)));
            }
            names
        },
        make: |_, results| {
            let series = |file: String, samples: &[crate::time_domain::Sample], about: Vec<(&'static str, Cell)>| {
                Table::new(file, "time_series", &crate::time_series_columns(), samples).of(about)
            };
            let mut tables = Vec::new();
            if let Some(regular) = &results.regular_time_domain {
                tables.extend(regular.series.iter().map(|s| {
                    series(
                        time_series_file(s.model, s.omega_rad_s),
                        &s.samples,
                        vec![
                            ("model", Cell::Text(s.model.name())),
                            ("omega_rad_s", Cell::Number(s.omega_rad_s)),
                        ],
                    )
                }));
            }
            if let Some(irregular) = &results.irregular_time_domain {
                tables.extend(irregular.series.iter().map(|s| {
                    series(
                        irregular_time_series_file(s.model, s.sea_state_index, s.seed),
                        &s.samples,
                        vec![
                            ("model", Cell::Text(s.model.name())),
                            ("sea_state", Cell::Count(s.sea_state_index)),
                            ("seed", Cell::Count(s.seed as usize)),
                        ],
                    )
                }));
            }
            if let Some(record) = &results.record_time_domain {
                tables.extend(record.series.iter().map(|(model, samples)| {
                    series(
                        record_time_series_file(*model),
                        samples,
                        vec![("model", Cell::Text(model.name()))],
                    )
                }));
            }
            tables
        },
    },
    Registration {
        entry: || {
            entry(
                &["sea_states", "power_matrix"],
                "sea_states.csv and power_matrix.csv",
                Some(Analysis::SeaStates),
                None,
                specs(&crate::sea_state_columns()),
            )
        },
        files: |case| match case.spectral.as_ref().filter(|_| case.solve_frequency_domain) {
            Some(settings) => {
                let mut names = when(!settings.sea_states.is_empty(), &[SEA_STATES_FILE]);
                names.extend(when(settings.power_matrix.is_some(), &[POWER_MATRIX_FILE]));
                names
            }
            None => Vec::new(),
        },
        make: |case, results| {
            let Some(spectral) = &results.spectral else {
                return Vec::new();
            };
            let settings = case.spectral.as_ref();
            let mut tables = Vec::new();
            if settings.is_some_and(|s| !s.sea_states.is_empty()) {
                tables.push(
                    Table::new(
                        SEA_STATES_FILE,
                        "sea_states",
                        &crate::sea_state_columns(),
                        &spectral.sea_states,
                    )
                    .summed_up(summary::sea_states(&spectral.sea_states)),
                );
            }
            if settings.is_some_and(|s| s.power_matrix.is_some()) {
                tables.push(Table::new(
                    POWER_MATRIX_FILE,
                    "power_matrix",
                    &crate::sea_state_columns(),
                    &spectral.power_matrix,
                ));
            }
            tables
        },
    },
    Registration {
        entry: || {
            entry(
                &["annual_energy"],
                ANNUAL_ENERGY_FILE,
                Some(Analysis::SeaStates),
                None,
                specs(&crate::annual_energy_columns()),
            )
        },
        files: |case| {
            let scatter = case
                .spectral
                .as_ref()
                .is_some_and(|s| case.solve_frequency_domain && s.scatter.is_some());
            when(scatter, &[ANNUAL_ENERGY_FILE])
        },
        make: |case, results| match &results.spectral {
            Some(spectral) if case.spectral.as_ref().is_some_and(|s| s.scatter.is_some()) => vec![Table::new(
                ANNUAL_ENERGY_FILE,
                "annual_energy",
                &crate::annual_energy_columns(),
                &spectral.annual_energy,
            )
            .summed_up(summary::annual_energy(&spectral.annual_energy))],
            _ => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["turbine_curve"],
                TURBINE_CURVE_FILE,
                Some(Analysis::FrequencyDomain),
                Some("A turbine case's curve as the engine interpolates it (docs/PTO.md), for `owc plot`'s operating points; written with frequency_domain.csv.".into()),
                specs(&turbine_curve_columns()),
            )
        },
        files: |case| {
            when(
                case.solve_frequency_domain && writes_turbine_curve(&case.device.power_take_off),
                &[TURBINE_CURVE_FILE],
            )
        },
        // Written with frequency_domain.csv: the curve the frequency domain interpolated.
        make: |case, results| match &results.frequency_domain {
            Some(_) => turbine_curve_rows(&case.device.power_take_off, case.environment.air_density_kg_m3)
                .map(|rows| Table::new(TURBINE_CURVE_FILE, "turbine_curve", &turbine_curve_columns(), &rows))
                .into_iter()
                .collect(),
            None => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["irregular_time_domain"],
                IRREGULAR_TIME_DOMAIN_FILE,
                Some(Analysis::IrregularTimeDomain),
                Some("One row per model, sea state and seed (then, with two seeds or more, their mean); the time-series files `time_series_<model>_sea_state_<k>_seed_<s>.csv` have the columns of `time_series_<model>_omega_<ω>.csv`.".into()),
                specs(&crate::irregular_time_domain_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && case.irregular.is_some(),
                &[IRREGULAR_TIME_DOMAIN_FILE],
            )
        },
        make: |case, results| {
            let Some(irregular) = &results.irregular_time_domain else {
                return Vec::new();
            };
            let several_seeds = case.irregular.as_ref().is_some_and(|s| s.seeds.len() > 1);
            vec![Table::new(
                IRREGULAR_TIME_DOMAIN_FILE,
                "irregular_time_domain",
                &crate::irregular_time_domain_columns(),
                &irregular.rows,
            )
            .summed_up(summary::irregular_runs(&irregular.rows, several_seeds))]
        },
    },
    Registration {
        entry: || {
            entry(
                &["record_time_domain"],
                RECORD_TIME_DOMAIN_FILE,
                Some(Analysis::RecordTimeDomain),
                Some("One row per model, driven by the case's `[record]` (docs/RECORDS.md); the time-series files `time_series_<model>_record.csv` have the columns of `time_series_<model>_omega_<ω>.csv`.".into()),
                specs(&record_time_domain_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && case.record.is_some(),
                &[RECORD_TIME_DOMAIN_FILE],
            )
        },
        make: |_, results| match &results.record_time_domain {
            Some(record) => vec![Table::new(
                RECORD_TIME_DOMAIN_FILE,
                "record_time_domain",
                &record_time_domain_columns(),
                &record.rows,
            )
            .summed_up(summary::record_runs(&record.rows))],
            None => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["record_spectrum"],
                RECORD_SPECTRUM_FILE,
                Some(Analysis::RecordTimeDomain),
                None,
                specs(&record_spectrum_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && case.record.is_some(),
                &[RECORD_SPECTRUM_FILE],
            )
        },
        make: |_, results| match &results.record_time_domain {
            Some(record) => vec![Table::new(
                RECORD_SPECTRUM_FILE,
                "record_spectrum",
                &record_spectrum_columns(),
                &record.spectrum,
            )],
            None => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["record_validation_series"],
                "record_validation_series.csv (`[record] validation`)",
                Some(Analysis::RecordTimeDomain),
                None,
                specs(&side_by_side_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && validates_record(case),
                &[RECORD_VALIDATION_SERIES_FILE],
            )
        },
        make: |case, results| match &results.record_time_domain {
            Some(record) if validates_record(case) => vec![Table::new(
                RECORD_VALIDATION_SERIES_FILE,
                "record_validation_series",
                &side_by_side_columns(),
                &record.validation_series,
            )],
            _ => Vec::new(),
        },
    },
    Registration {
        entry: || {
            entry(
                &["record_validation"],
                "record_validation.csv (`[record] validation`)",
                Some(Analysis::RecordTimeDomain),
                None,
                specs(&agreement_columns()),
            )
        },
        files: |case| {
            when(
                case.time_domain.is_some() && validates_record(case),
                &[RECORD_VALIDATION_FILE],
            )
        },
        make: |case, results| match &results.record_time_domain {
            Some(record) if validates_record(case) => vec![Table::new(
                RECORD_VALIDATION_FILE,
                "record_validation",
                &agreement_columns(),
                &record.validation,
            )
            .summed_up(summary::record_validation(&record.validation))],
            _ => Vec::new(),
        },
    },
    Registration {
        entry: || {
            let points = crate::validation::VALIDATION_COLUMNS
                .iter()
                .map(|&(name, unit, description)| ColumnSpec {
                    name,
                    unit,
                    description,
                })
                .collect();
            entry(
                &["validation"],
                crate::validation::VALIDATION_FILE,
                None,
                Some("The `[validation]` points of the case (docs/CASE_FORMAT.md), for `owc plot`'s Figure 13.".into()),
                points,
            )
        },
        files: |case| when(case.validation.is_some(), &[crate::validation::VALIDATION_FILE]),
        // A text file, as the case gives it: [`text_files`].
        make: |_, _| Vec::new(),
    },
    Registration {
        entry: || {
            entry(
                &["radiation"],
                "radiation.csv (`owc check CASE --radiation FILE`)",
                None,
                None,
                specs(&crate::results::radiation_columns()),
            )
        },
        // Written by `owc check`, not by a run.
        files: |_| Vec::new(),
        make: |_, _| Vec::new(),
    },
];

/// Every kind of table of the [`registry`], in its order.
pub fn kinds() -> Vec<&'static str> {
    registry().into_iter().flat_map(|e| e.kinds).collect()
}

/// The columns of the tables of `kind` ([`kinds`]); `None` for a kind the registry lacks.
pub fn columns(kind: &str) -> Option<Vec<ColumnSpec>> {
    registry()
        .into_iter()
        .find(|e| e.kinds.contains(&kind))
        .map(|e| e.columns)
}

/// The kinds of table `analysis` can make, in the registry's order (Python's
/// `run_sea_states` returns one entry per kind, `None` for a table the case does not make).
pub fn kinds_of(analysis: Analysis) -> Vec<&'static str> {
    registry()
        .into_iter()
        .filter(|e| e.analysis == Some(analysis))
        .flat_map(|e| e.kinds)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_analysis_is_registered_once() {
        // Every variant, by an exhaustive match: a new one does not compile until it is listed.
        let variants = |analysis: Analysis| match analysis {
            Analysis::FrequencyDomain
            | Analysis::SeaStates
            | Analysis::RegularTimeDomain
            | Analysis::IrregularTimeDomain
            | Analysis::RecordTimeDomain => analysis,
        };
        let all = [
            Analysis::FrequencyDomain,
            Analysis::SeaStates,
            Analysis::RegularTimeDomain,
            Analysis::IrregularTimeDomain,
            Analysis::RecordTimeDomain,
        ]
        .map(variants);
        for analysis in all {
            let registered = ANALYSES.iter().filter(|r| r.analysis == analysis).count();
            assert_eq!(registered, 1, "{analysis:?} is registered {registered} times");
        }
        assert_eq!(ANALYSES.len(), all.len());
    }
}
