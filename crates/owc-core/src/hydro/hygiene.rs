//! Hygiene of coefficients read from files: the one stage every source passes through after it is
//! read and mapped to owc's DOFs and before [`HydroDatabase::check`] (docs/HYDRO_FORMATS.md,
//! "Hygiene"). In order:
//!
//! 1. **Band** (`frequency_range_rad_s = [lo, hi]`): only the frequencies in [lo, hi] are kept.
//! 2. **Irregular frequencies** ([`IrregularFrequencies`]): frequencies where a diagonal damping
//!    entry is negative beyond the noise floor, or where A_ii, B_ii or |X_i| jumps away from its
//!    neighbours (an isolated spike, see [`find_irregular_frequencies`]), are refused, dropped or
//!    interpolated from the nearest sound neighbours.
//! 3. **Repair** ([`Repair`]): `symmetrize` replaces A, B and A∞ by (M + Mᵀ)/2.
//!
//! The noise floor ([`NoiseFloor`]) is also the floor of the symmetry and definiteness checks.
//! Nothing changes without an entry in the [`HygieneReport`], which `owc check` lists, `owc
//! convert` writes into the table's notes and `owc run` prints.

use std::fmt;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Number, Result};

/// The noise floor of a matrix quantity, relative to the band's largest entries of the same
/// units: √(max_ω |M_ii| · max_ω |M_jj|) for the pair (i, j), or the pair's own largest |M_ij| if
/// larger. BEM programs sum panel contributions of the size of the largest entries, and WAMIT
/// prints 7 significant digits (a rounding of 5e-7 of the printed value): below about a millionth
/// of the band's largest value an entry carries no information (the sphere of WEC-Sim has
/// B55 = −5.8e-18 and B11 = 1.3e-11 at 0.05 rad/s, nondimensional, against peaks of order 1).
pub const NOISE_FLOOR_RELATIVE: f64 = 1e-6;

/// An isolated spike: the residual of an entry against the straight line through its two
/// neighbours is more than this many times the mean residual around it …
pub const SPIKE_TO_LOCAL_RATIO: f64 = 30.0;

/// … and more than this share of the band's largest value of the entry (so that smooth data at
/// rounding level is never a spike).
pub const SPIKE_RELATIVE: f64 = 1e-3;

/// Half-width of the window of neighbours whose mean residual is a spike's reference.
pub const SPIKE_WINDOW: usize = 8;

/// Fewest frequencies for spike detection (a window's worth of residuals besides the point).
pub const SPIKE_MINIMUM_FREQUENCIES: usize = 9;

/// Fewest frequencies a band must keep: an interval to interpolate in.
pub const MINIMUM_FREQUENCIES: usize = 2;

/// The per-pair noise floor of a matrix quantity over a band (units of the quantity's entries).
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseFloor {
    floor: DMatrix<f64>,
}

impl NoiseFloor {
    /// The floor of the n×n matrices `matrices` (one per frequency, and A∞ with A).
    pub fn of<'a>(matrices: impl Iterator<Item = &'a DMatrix<f64>>, n: usize) -> NoiseFloor {
        let mut largest = DMatrix::<f64>::zeros(n, n);
        for m in matrices.filter(|m| m.nrows() == n && m.ncols() == n) {
            for (l, v) in largest.iter_mut().zip(m.iter()) {
                if v.is_finite() {
                    *l = l.max(v.abs());
                }
            }
        }
        let floor = DMatrix::from_fn(n, n, |i, j| {
            let own = largest[(i, j)].max(largest[(j, i)]);
            NOISE_FLOOR_RELATIVE * (largest[(i, i)] * largest[(j, j)]).sqrt().max(own)
        });
        NoiseFloor { floor }
    }

    /// The floor of entry (i, j).
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.floor[(i, j)]
    }

    /// The scale the symmetry of the pair (i, j) of `m` is measured against:
    /// max(√|M_ii M_jj|, the floor), never zero.
    pub fn pair_scale(&self, m: &DMatrix<f64>, i: usize, j: usize) -> f64 {
        (m[(i, i)] * m[(j, j)])
            .abs()
            .sqrt()
            .max(self.at(i, j))
            .max(f64::MIN_POSITIVE)
    }
}

/// What to do with irregular frequencies (`hydrodynamics.irregular_frequencies`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum IrregularFrequencies {
    /// Refuse the coefficients, naming the frequencies and the remedy (the default).
    #[default]
    Refuse,
    /// Leave those frequencies out.
    Drop,
    /// Replace A, B and X there by linear interpolation in ω between the nearest sound
    /// frequencies (dropped at the band's edges, where there is nothing to interpolate from).
    Interpolate,
}

impl IrregularFrequencies {
    /// The names in case files.
    pub const NAMES: [&'static str; 3] = ["refuse", "drop", "interpolate"];

    /// Parses a case file's name.
    pub fn from_name(name: &str) -> Option<IrregularFrequencies> {
        match name {
            "refuse" => Some(IrregularFrequencies::Refuse),
            "drop" => Some(IrregularFrequencies::Drop),
            "interpolate" => Some(IrregularFrequencies::Interpolate),
            _ => None,
        }
    }
}

/// Repairs of A and B (`hydrodynamics.repair`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Repair {
    /// None: an asymmetric table is refused by the check (the default).
    #[default]
    None,
    /// A, B and A∞ replaced by (M + Mᵀ)/2, the largest change reported.
    Symmetrize,
}

impl Repair {
    /// The names in case files.
    pub const NAMES: [&'static str; 2] = ["none", "symmetrize"];

    /// Parses a case file's name.
    pub fn from_name(name: &str) -> Option<Repair> {
        match name {
            "none" => Some(Repair::None),
            "symmetrize" => Some(Repair::Symmetrize),
            _ => None,
        }
    }
}

/// The checked hygiene options of a source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HygieneOptions {
    /// The band kept, [lo, hi] in rad/s (`None`: every frequency).
    pub frequency_range_rad_s: Option<[f64; 2]>,
    /// What to do with irregular frequencies.
    pub irregular_frequencies: IrregularFrequencies,
    /// The repair of A and B.
    pub repair: Repair,
    /// How far below zero the smallest eigenvalue of the diagonally scaled B may go before the
    /// frequency counts as irregular: the case's `symmetry_tolerance`, as the check uses it.
    pub definiteness_tolerance: f64,
}

/// Where messages point: the case file whose `hydrodynamics.` fields set the options (or none,
/// for data given without a case) and the file the coefficients came from.
#[derive(Debug, Clone, Copy)]
pub struct HygieneOrigin<'a> {
    /// The case file, if the options come from one.
    pub case: Option<&'a Path>,
    /// The coefficients' file (`<memory>` for a database built in code).
    pub data: &'a Path,
}

impl HygieneOrigin<'_> {
    fn invalid(&self, field: &str, rule: String) -> Error {
        match self.case {
            Some(case) => Error::invalid(
                case,
                format!("hydrodynamics.{field}"),
                format!("{rule} (in {})", self.data.display()),
            ),
            None => Error::invalid(self.data, field, rule),
        }
    }
}

/// One frequency found irregular, with the evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularFrequency {
    /// The frequency, rad/s.
    pub omega_rad_s: f64,
    /// What gave it away, e.g. `B(heave, heave) = -0.0086 N·s/m < 0`.
    pub evidence: String,
}

/// One change the hygiene stage made.
#[derive(Debug, Clone, PartialEq)]
pub enum HygieneAction {
    /// Frequencies outside `frequency_range_rad_s` were left out.
    Band {
        /// The band asked for, rad/s.
        range_rad_s: [f64; 2],
        /// Frequencies kept.
        kept: usize,
        /// Frequencies left out.
        dropped: usize,
        /// The files' band, rad/s.
        table_range_rad_s: (f64, f64),
    },
    /// Irregular frequencies left out.
    Dropped(Vec<IrregularFrequency>),
    /// Irregular frequencies replaced by interpolation.
    Interpolated(Vec<IrregularFrequency>),
    /// A matrix quantity made symmetric.
    Symmetrized {
        /// `added_mass`, `radiation_damping` or `added_mass_infinite_frequency`.
        quantity: &'static str,
        /// The pair of the largest change.
        pair: (Dof, Dof),
        /// Its frequency, rad/s (`None` for A∞).
        omega_rad_s: Option<f64>,
        /// The largest change |M_ij − M_ji| / 2, in the pair's unit.
        largest_change: f64,
        /// The same relative to the pair's scale (see [`NoiseFloor::pair_scale`]).
        relative_change: f64,
    },
}

/// Everything the hygiene stage changed, in order (empty when nothing changed).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HygieneReport {
    /// The changes, in the order they were made.
    pub actions: Vec<HygieneAction>,
}

impl HygieneReport {
    /// True when nothing was changed.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// One line per change.
    pub fn lines(&self) -> Vec<String> {
        self.actions.iter().map(|a| a.to_string()).collect()
    }

    /// The report as a text file: a title line, then one line per change.
    pub fn to_text(&self) -> String {
        let mut text = String::from(
            "# What owc's hygiene stage changed in the coefficients read (docs/HYDRO_FORMATS.md, Hygiene)\n",
        );
        for line in self.lines() {
            text.push_str(&line);
            text.push('\n');
        }
        text
    }

    /// Appends one `hygiene = …` note per change to the table's notes.
    pub fn annotate(&self, metadata: &mut TableMetadata) {
        metadata
            .notes
            .extend(self.lines().into_iter().map(|line| ("hygiene".to_string(), line)));
    }
}

impl fmt::Display for HygieneAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HygieneAction::Band {
                range_rad_s,
                kept,
                dropped,
                table_range_rad_s,
            } => write!(
                f,
                "frequency_range_rad_s = [{}, {}]: kept {kept} frequencies, dropped {dropped} of the files' {}–{} rad/s",
                Number(range_rad_s[0]),
                Number(range_rad_s[1]),
                Number::significant(table_range_rad_s.0, 5),
                Number::significant(table_range_rad_s.1, 5)
            ),
            HygieneAction::Dropped(found) => write!(f, "irregular frequencies dropped: {}", list(found)),
            HygieneAction::Interpolated(found) => write!(
                f,
                "irregular frequencies interpolated (A, B, X linear in ω between the nearest sound frequencies): {}",
                list(found)
            ),
            HygieneAction::Symmetrized {
                quantity,
                pair,
                omega_rad_s,
                largest_change,
                relative_change,
            } => write!(
                f,
                "{quantity} symmetrized ((M + Mᵀ)/2): largest change {} {} in ({}, {}){}, {} of max(√|M_ii·M_jj|, noise floor)",
                Number::significant(*largest_change, 4),
                pair_unit(quantity, pair.0, pair.1),
                pair.0,
                pair.1,
                omega_rad_s
                    .map(|w| format!(" at ω = {} rad/s", Number::significant(w, 5)))
                    .unwrap_or_default(),
                Number::significant(*relative_change, 3)
            ),
        }
    }
}

/// How many frequencies' evidence a message shows (all are listed by ω).
const EVIDENCE_SHOWN: usize = 3;

/// The frequencies (5 significant digits) and the evidence of the first few, as messages and
/// notes list them.
fn list(found: &[IrregularFrequency]) -> String {
    let omega: Vec<String> = found
        .iter()
        .map(|f| Number::significant(f.omega_rad_s, 5).to_string())
        .collect();
    let evidence: Vec<String> = found
        .iter()
        .take(EVIDENCE_SHOWN)
        .map(|f| format!("at {} rad/s {}", Number::significant(f.omega_rad_s, 5), f.evidence))
        .collect();
    let more = if found.len() > EVIDENCE_SHOWN { "; …" } else { "" };
    format!(
        "ω = {} rad/s ({} {}; {}{more})",
        omega.join(", "),
        found.len(),
        if found.len() == 1 { "frequency" } else { "frequencies" },
        evidence.join("; ")
    )
}

/// The unit of an entry (i, j) of A, B or A∞: force (or moment) per acceleration or velocity.
fn pair_unit(quantity: &str, i: Dof, j: Dof) -> &'static str {
    let rotations = usize::from(i.is_rotation()) + usize::from(j.is_rotation());
    match (quantity == "radiation_damping", rotations) {
        (false, 0) => "kg",
        (false, 1) => "kg·m",
        (false, _) => "kg·m²",
        (true, 0) => "N·s/m",
        (true, 1) => "N·s",
        (true, _) => "N·m·s",
    }
}

/// The hygiene stage: band, irregular frequencies, repair, in that order, on a database read and
/// mapped to owc's DOFs (not yet checked). Returns the database to check and what changed.
pub fn apply(
    mut database: HydroDatabase,
    origin: HygieneOrigin<'_>,
    options: &HygieneOptions,
) -> Result<(HydroDatabase, HygieneReport)> {
    let mut report = HygieneReport::default();
    if let Some(range) = options.frequency_range_rad_s {
        report.actions.push(keep_band(&mut database, range, origin)?);
    }
    report.actions.extend(irregular_frequencies(
        &mut database,
        options.irregular_frequencies,
        options.definiteness_tolerance,
        origin,
    )?);
    if options.repair == Repair::Symmetrize {
        report.actions.extend(symmetrize(&mut database));
    }
    report.annotate(&mut database.metadata);
    Ok((database, report))
}

/// Keeps the frequencies in `range` (rad/s); at least [`MINIMUM_FREQUENCIES`] must remain.
fn keep_band(database: &mut HydroDatabase, range: [f64; 2], origin: HygieneOrigin<'_>) -> Result<HygieneAction> {
    let omega = &database.omega_rad_s;
    let table_range_rad_s = match (omega.first(), omega.last()) {
        (Some(&lo), Some(&hi)) => (lo, hi),
        _ => (f64::NAN, f64::NAN),
    };
    let keep: Vec<bool> = omega.iter().map(|&w| w >= range[0] && w <= range[1]).collect();
    let kept = keep.iter().filter(|&&k| k).count();
    if kept < MINIMUM_FREQUENCIES {
        return Err(origin.invalid(
            "frequency_range_rad_s",
            format!(
                "[{}, {}] rad/s keeps {kept} of the files' {} frequencies ({}–{} rad/s); at least {MINIMUM_FREQUENCIES} must remain",
                Number(range[0]),
                Number(range[1]),
                omega.len(),
                Number(table_range_rad_s.0),
                Number(table_range_rad_s.1)
            ),
        ));
    }
    let dropped = omega.len() - kept;
    retain_frequencies(database, &keep);
    Ok(HygieneAction::Band {
        range_rad_s: range,
        kept,
        dropped,
        table_range_rad_s,
    })
}

/// Keeps the frequencies whose `keep` is true, in every per-frequency quantity.
fn retain_frequencies(database: &mut HydroDatabase, keep: &[bool]) {
    fn retain<T>(values: &mut Vec<T>, keep: &[bool]) {
        let mut k = 0;
        values.retain(|_| {
            k += 1;
            keep.get(k - 1).copied().unwrap_or(true)
        });
    }
    retain(&mut database.omega_rad_s, keep);
    retain(&mut database.added_mass, keep);
    retain(&mut database.radiation_damping, keep);
    retain(&mut database.excitation, keep);
    if let Some(x) = database.excitation_towards_negative_x.as_mut() {
        retain(x, keep);
    }
}

/// Finds the irregular frequencies and handles them as `handling` says (interpolation drops
/// those at the band's edges: two actions then).
fn irregular_frequencies(
    database: &mut HydroDatabase,
    handling: IrregularFrequencies,
    definiteness_tolerance: f64,
    origin: HygieneOrigin<'_>,
) -> Result<Vec<HygieneAction>> {
    let found = find_irregular_frequencies(database, definiteness_tolerance);
    if found.is_empty() {
        return Ok(Vec::new());
    }
    match handling {
        IrregularFrequencies::Refuse => Err(origin.invalid(
            "irregular_frequencies",
            format!(
                "the coefficients have irregular frequencies (or defects like them): {}; set `hydrodynamics.irregular_frequencies = \"drop\"` or `\"interpolate\"` (default `\"refuse\"`), leave them out with `hydrodynamics.frequency_range_rad_s = [lo, hi]`, or rerun the BEM program with irregular-frequency removal (a lid: WAMIT IRR ≥ 1, Capytaine `lid_mesh`)",
                list(&found)
            ),
        )),
        IrregularFrequencies::Drop => {
            let keep = keep_mask(database, &found);
            if keep.iter().filter(|&&k| k).count() < MINIMUM_FREQUENCIES {
                return Err(too_few_left(origin, database, &found));
            }
            retain_frequencies(database, &keep);
            Ok(vec![HygieneAction::Dropped(found)])
        }
        IrregularFrequencies::Interpolate => {
            let keep = keep_mask(database, &found);
            if keep.iter().filter(|&&k| k).count() < MINIMUM_FREQUENCIES {
                return Err(too_few_left(origin, database, &found));
            }
            let (interpolated, dropped) = interpolate_frequencies(database, &keep, found);
            let mut actions = Vec::new();
            if !interpolated.is_empty() {
                actions.push(HygieneAction::Interpolated(interpolated));
            }
            if !dropped.is_empty() {
                actions.push(HygieneAction::Dropped(dropped));
            }
            Ok(actions)
        }
    }
}

fn too_few_left(origin: HygieneOrigin<'_>, database: &HydroDatabase, found: &[IrregularFrequency]) -> Error {
    origin.invalid(
        "irregular_frequencies",
        format!(
            "{} of the {} frequencies are irregular ({}): fewer than {MINIMUM_FREQUENCIES} would remain",
            found.len(),
            database.omega_rad_s.len(),
            list(found)
        ),
    )
}

/// True for the frequencies not found irregular.
fn keep_mask(database: &HydroDatabase, found: &[IrregularFrequency]) -> Vec<bool> {
    database
        .omega_rad_s
        .iter()
        .map(|w| !found.iter().any(|f| f.omega_rad_s == *w))
        .collect()
}

/// The irregular frequencies of a database, lowest first, with the first evidence of each:
///
/// - a diagonal damping entry below minus its noise floor ([`NoiseFloor`]), or a diagonally
///   scaled B with an eigenvalue below −`definiteness_tolerance` (the check's test): energy
///   flowing in, which no sound radiation problem allows;
/// - an isolated spike in A_ii, B_ii or |X_i| (either heading): the residual of the value against
///   the straight line in ω through its two neighbours exceeds [`SPIKE_TO_LOCAL_RATIO`] times the
///   mean residual of the [`SPIKE_WINDOW`] neighbours on each side and [`SPIKE_RELATIVE`] of the
///   band's largest |value|, and is the largest of itself and its two neighbours (whose residuals
///   a spike raises by half its own). A spike found is bridged (replaced by the line between its
///   nearest sound neighbours) and the search repeated, so that the shoulders of a wide irregular
///   frequency, which the spike hid, are found too. Needs [`SPIKE_MINIMUM_FREQUENCIES`]; the two
///   end frequencies cannot be tested.
pub fn find_irregular_frequencies(database: &HydroDatabase, definiteness_tolerance: f64) -> Vec<IrregularFrequency> {
    let n = database.dofs.len();
    let omega = &database.omega_rad_s;
    let mut found: Vec<Option<String>> = vec![None; omega.len()];
    let floor = NoiseFloor::of(database.radiation_damping.iter(), n);
    for (k, b) in database.radiation_damping.iter().enumerate() {
        if let Some(i) = (0..n).find(|&i| b[(i, i)] < -floor.at(i, i)) {
            found[k] = Some(format!(
                "B({0}, {0}) = {1} {2} < 0: not positive semi-definite beyond the noise floor {3}",
                database.dofs[i],
                Number::significant(b[(i, i)], 4),
                pair_unit("radiation_damping", database.dofs[i], database.dofs[i]),
                Number::significant(floor.at(i, i), 2)
            ));
        } else {
            let smallest = super::scaled_smallest_eigenvalue(b, &floor);
            if smallest < -definiteness_tolerance {
                found[k] = Some(format!(
                    "B is not positive semi-definite: its diagonally scaled form has eigenvalue {} < −{}",
                    Number::significant(smallest, 3),
                    Number(definiteness_tolerance)
                ));
            }
        }
    }
    if omega.len() >= SPIKE_MINIMUM_FREQUENCIES {
        let defective: Vec<bool> = found.iter().map(Option::is_some).collect();
        for (name, series) in spike_channels(database) {
            for (k, evidence) in spikes(omega, &series, &name, &defective) {
                found[k].get_or_insert(evidence);
            }
        }
    }
    found
        .into_iter()
        .zip(omega)
        .filter_map(|(evidence, &w)| {
            evidence.map(|evidence| IrregularFrequency {
                omega_rad_s: w,
                evidence,
            })
        })
        .collect()
}

/// The series searched for spikes: A_ii, B_ii and |X_i| of each heading, with their names.
fn spike_channels(database: &HydroDatabase) -> Vec<(String, Vec<f64>)> {
    let mut channels = Vec::new();
    for (i, dof) in database.dofs.iter().enumerate() {
        channels.push((
            format!("A({dof}, {dof})"),
            database.added_mass.iter().map(|m| m[(i, i)]).collect(),
        ));
        channels.push((
            format!("B({dof}, {dof})"),
            database.radiation_damping.iter().map(|m| m[(i, i)]).collect(),
        ));
        channels.push((
            format!("|X({dof})|"),
            database.excitation.iter().map(|x| x[i].norm()).collect(),
        ));
        if let Some(x) = &database.excitation_towards_negative_x {
            channels.push((
                format!("|X({dof})| towards −x"),
                x.iter().map(|x| x[i].norm()).collect(),
            ));
        }
    }
    channels
}

/// Indices of the isolated spikes of `series` over `omega` (rad/s) with their evidence. The
/// frequencies already found `defective` are first put on the line through their neighbours;
/// then, pass by pass, the largest residual of each neighbourhood that stands out is a spike, and
/// is put on the line through its neighbours in turn, until none stands out.
fn spikes(omega: &[f64], series: &[f64], name: &str, defective: &[bool]) -> Vec<(usize, String)> {
    let largest = series.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if largest == 0.0 || !largest.is_finite() {
        return Vec::new();
    }
    let mut flagged = defective.to_vec();
    let mut values = series.to_vec();
    for k in (0..values.len()).filter(|&k| flagged[k]) {
        values[k] -= line_residual(omega, &values, k);
    }
    let mut found: Vec<(usize, String)> = Vec::new();
    for _ in 0..omega.len() {
        let residual: Vec<f64> = (0..omega.len()).map(|k| line_residual(omega, &values, k)).collect();
        let stands_out = |k: usize| {
            let r = residual[k].abs();
            r > SPIKE_RELATIVE * largest && r > SPIKE_TO_LOCAL_RATIO * local_scatter(&residual, k)
        };
        // A spike at k raises its neighbours' residuals by half its own: only the peak counts.
        // And it pulls them the other way (v_k + δ puts ≈ −δ/2 on the lines through k ± 1),
        // where a smooth bend puts residuals of one sign on all three: a steep rise at the band's
        // start (A33 of a body in shallow water) is no spike.
        // (A neighbour already flagged was put on its line: its residual says nothing.)
        let opposite =
            |k: usize, j: usize| j == 0 || j + 1 == omega.len() || flagged[j] || residual[j] * residual[k] < 0.0;
        let new: Vec<usize> = (1..omega.len() - 1)
            .filter(|&k| !flagged[k] && stands_out(k))
            .filter(|&k| residual[k].abs() >= residual[k - 1].abs() && residual[k].abs() >= residual[k + 1].abs())
            .filter(|&k| opposite(k, k - 1) && opposite(k, k + 1))
            .collect();
        if new.is_empty() {
            break;
        }
        for &k in &new {
            flagged[k] = true;
            found.push((
                k,
                format!(
                    "{name} = {} is {} off the line through its neighbours, {}× the local scatter",
                    Number::significant(series[k], 4),
                    Number::significant(residual[k], 3),
                    Number::significant(
                        residual[k].abs() / local_scatter(&residual, k).max(f64::MIN_POSITIVE),
                        2
                    )
                ),
            ));
        }
        for &k in &new {
            values[k] -= line_residual(omega, &values, k);
        }
    }
    found.sort_by_key(|f| f.0);
    found
}

/// v_k minus the straight line in ω through its two neighbours (0 at the ends).
fn line_residual(omega: &[f64], values: &[f64], k: usize) -> f64 {
    if k == 0 || k + 1 >= omega.len() {
        return 0.0;
    }
    let t = (omega[k] - omega[k - 1]) / (omega[k + 1] - omega[k - 1]);
    values[k] - (values[k - 1] * (1.0 - t) + values[k + 1] * t)
}

/// The mean |residual| of the [`SPIKE_WINDOW`] points on each side of k, without k and its two
/// neighbours (whose residuals a spike at k raises). The mean, not the median: runs of equal
/// values (a synthetic table's) have a median residual of zero, beside which anything stands out.
fn local_scatter(residual: &[f64], k: usize) -> f64 {
    let lo = k.saturating_sub(SPIKE_WINDOW).max(1);
    let hi = (k + SPIKE_WINDOW).min(residual.len().saturating_sub(2));
    let window: Vec<f64> = (lo..=hi)
        .filter(|&j| j + 1 < k || j > k + 1)
        .map(|j| residual[j].abs())
        .collect();
    if window.is_empty() {
        return f64::INFINITY;
    }
    window.iter().sum::<f64>() / window.len() as f64
}

/// Replaces the frequencies not kept by linear interpolation in ω between the nearest kept ones;
/// those at the band's edges are dropped. Returns (interpolated, dropped).
fn interpolate_frequencies(
    database: &mut HydroDatabase,
    keep: &[bool],
    found: Vec<IrregularFrequency>,
) -> (Vec<IrregularFrequency>, Vec<IrregularFrequency>) {
    let omega = database.omega_rad_s.clone();
    let first = keep.iter().position(|&k| k).unwrap_or(0);
    let last = keep.iter().rposition(|&k| k).unwrap_or(0);
    for k in (first + 1)..last {
        if keep[k] {
            continue;
        }
        let lo = (0..k).rev().find(|&j| keep[j]).unwrap_or(first);
        let hi = ((k + 1)..omega.len()).find(|&j| keep[j]).unwrap_or(last);
        let t = (omega[k] - omega[lo]) / (omega[hi] - omega[lo]);
        let blend = |m: &[DMatrix<f64>]| &m[lo] * (1.0 - t) + &m[hi] * t;
        let blend_x = |x: &[DVector<Complex64>]| x[lo].map(|v| v * (1.0 - t)) + x[hi].map(|v| v * t);
        database.added_mass[k] = blend(&database.added_mass);
        database.radiation_damping[k] = blend(&database.radiation_damping);
        database.excitation[k] = blend_x(&database.excitation);
        if let Some(x) = database.excitation_towards_negative_x.as_mut() {
            x[k] = blend_x(x);
        }
    }
    let at_edge = |w: f64| {
        omega
            .iter()
            .position(|&v| v == w)
            .is_some_and(|k| k < first || k > last)
    };
    let (dropped, interpolated): (Vec<_>, Vec<_>) = found.into_iter().partition(|f| at_edge(f.omega_rad_s));
    let edge_keep: Vec<bool> = (0..omega.len()).map(|k| k >= first && k <= last).collect();
    retain_frequencies(database, &edge_keep);
    (interpolated, dropped)
}

/// (M + Mᵀ)/2 for A(ω), B(ω) and A∞; one report per quantity that changed, with its largest
/// change.
fn symmetrize(database: &mut HydroDatabase) -> Vec<HygieneAction> {
    let n = database.dofs.len();
    let added_mass_floor = NoiseFloor::of(
        database
            .added_mass
            .iter()
            .chain(&database.added_mass_infinite_frequency),
        n,
    );
    let damping_floor = NoiseFloor::of(database.radiation_damping.iter(), n);
    let omega = database.omega_rad_s.clone();
    let dofs = database.dofs.clone();
    let mut actions = Vec::new();
    let mut largest: Option<(f64, f64, usize, usize, Option<f64>)>;
    for (quantity, matrices, floor) in [
        ("added_mass", &mut database.added_mass, &added_mass_floor),
        ("radiation_damping", &mut database.radiation_damping, &damping_floor),
    ] {
        largest = None;
        for (m, &w) in matrices.iter_mut().zip(&omega) {
            symmetrize_one(m, floor, Some(w), &mut largest);
        }
        actions.extend(symmetrized(quantity, largest, &dofs));
    }
    if let Some(a) = database.added_mass_infinite_frequency.as_mut() {
        largest = None;
        symmetrize_one(a, &added_mass_floor, None, &mut largest);
        actions.extend(symmetrized("added_mass_infinite_frequency", largest, &dofs));
    }
    actions
}

/// Symmetrizes one matrix, keeping the largest change seen: (absolute, relative, i, j, ω).
fn symmetrize_one(
    m: &mut DMatrix<f64>,
    floor: &NoiseFloor,
    omega_rad_s: Option<f64>,
    largest: &mut Option<(f64, f64, usize, usize, Option<f64>)>,
) {
    let n = m.nrows();
    for i in 0..n {
        for j in (i + 1)..n {
            let change = 0.5 * (m[(i, j)] - m[(j, i)]).abs();
            let relative = change / floor.pair_scale(m, i, j);
            if change > 0.0 && largest.is_none_or(|l| relative > l.1) {
                *largest = Some((change, relative, i, j, omega_rad_s));
            }
            let mean = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = mean;
            m[(j, i)] = mean;
        }
    }
}

fn symmetrized(
    quantity: &'static str,
    largest: Option<(f64, f64, usize, usize, Option<f64>)>,
    dofs: &[Dof],
) -> Option<HygieneAction> {
    largest.map(|(change, relative, i, j, omega_rad_s)| HygieneAction::Symmetrized {
        quantity,
        pair: (dofs[i], dofs[j]),
        omega_rad_s,
        largest_change: change,
        relative_change: relative,
    })
}
