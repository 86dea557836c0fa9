//! The owc hydrodynamic table format (docs/HYDRO_TABLE.md): one CSV file, long layout.
//!
//! ```text
//! # owc hydrodynamic table, format 1
//! # water_depth_m = 0.75
//! # source = …
//! quantity,omega_rad_s,dof_i,dof_j,real,imag
//! added_mass,3.0,surge,surge,87.6,0
//! excitation,3.0,heave,,120.4,-3.1
//! hydrostatic_stiffness,,heave,heave,1037.3,0
//! ```
//! Quantities: `added_mass`, `radiation_damping` (real), `excitation`,
//! `excitation_towards_negative_x` (complex), per frequency; `hydrostatic_stiffness`,
//! `added_mass_infinite_frequency` (real) without a frequency. Units: SI, per the DOFs.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::modes::MAXIMUM_COEFFICIENT_MAGNITUDE;
use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Number, Result};

/// First line of every table file.
pub const MAGIC_LINE: &str = "# owc hydrodynamic table, format 1";
/// The CSV header row.
pub const HEADER: [&str; 6] = ["quantity", "omega_rad_s", "dof_i", "dof_j", "real", "imag"];

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Quantity {
    AddedMass,
    RadiationDamping,
    Excitation,
    ExcitationTowardsNegativeX,
    HydrostaticStiffness,
    AddedMassInfiniteFrequency,
}

impl Quantity {
    const ALL: [Quantity; 6] = [
        Quantity::AddedMass,
        Quantity::RadiationDamping,
        Quantity::Excitation,
        Quantity::ExcitationTowardsNegativeX,
        Quantity::HydrostaticStiffness,
        Quantity::AddedMassInfiniteFrequency,
    ];
    fn name(self) -> &'static str {
        match self {
            Quantity::AddedMass => "added_mass",
            Quantity::RadiationDamping => "radiation_damping",
            Quantity::Excitation => "excitation",
            Quantity::ExcitationTowardsNegativeX => "excitation_towards_negative_x",
            Quantity::HydrostaticStiffness => "hydrostatic_stiffness",
            Quantity::AddedMassInfiniteFrequency => "added_mass_infinite_frequency",
        }
    }
    fn per_frequency(self) -> bool {
        !matches!(
            self,
            Quantity::HydrostaticStiffness | Quantity::AddedMassInfiniteFrequency
        )
    }
    fn is_vector(self) -> bool {
        matches!(self, Quantity::Excitation | Quantity::ExcitationTowardsNegativeX)
    }
}

/// Key of one entry: quantity, frequency index, row DOF, column DOF (vectors: row only).
type EntryKey = (Quantity, usize, Dof, Option<Dof>);

/// Reads and checks a table file.
pub fn read_table(path: &Path, symmetry_tolerance: f64) -> Result<HydroDatabase> {
    let database = read_table_unchecked(path)?;
    database.check(path, symmetry_tolerance)?;
    Ok(database)
}

/// Reads a table file without [`HydroDatabase::check`] (a case passes it through the hygiene
/// stage first, `hydro::hygiene`).
pub fn read_table_unchecked(path: &Path) -> Result<HydroDatabase> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    parse_table(&text, path)
}

/// A UTF-8 byte-order mark, as some spreadsheet programs write at the start of a file.
const BYTE_ORDER_MARK: char = '\u{feff}';

/// The physical lines of a table: 1-based number and text without the line end (`\n` or `\r\n`);
/// a byte-order mark at the start of the file is dropped.
fn physical_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let text = text.strip_prefix(BYTE_ORDER_MARK).unwrap_or(text);
    text.split('\n')
        .map(|line| line.strip_suffix('\r').unwrap_or(line))
        .enumerate()
        .map(|(k, line)| (k + 1, line))
}

/// True for lines that carry no data: blank (whitespace only) or a `#` comment.
fn is_blank_or_comment(line: &str) -> bool {
    let trimmed = line.trim();
    trimmed.is_empty() || trimmed.starts_with('#')
}

/// Text from the file as messages quote it: at most 40 characters, so that a pasted blob does not
/// flood the terminal.
fn excerpt(text: &str) -> String {
    const LIMIT: usize = 40;
    match text.char_indices().nth(LIMIT) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text.to_string(),
    }
}

fn parse_error(origin: &Path, line: usize, message: String) -> Error {
    Error::Parse {
        file: origin.to_path_buf(),
        message: format!("line {line}: {message}"),
    }
}

fn invalid(origin: &Path, line: usize, field: &str, rule: String) -> Error {
    Error::invalid(origin, format!("line {line}: {field}"), rule)
}

/// Reads the `# key = value` lines before the header row; returns the metadata and the header's
/// line number.
fn parse_preamble<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    origin: &Path,
) -> Result<(TableMetadata, usize, &'a str)> {
    match lines.next() {
        Some((_, first)) if first.trim_end() == MAGIC_LINE => {}
        Some((_, first)) if first.contains(BYTE_ORDER_MARK) => {
            return Err(parse_error(
                origin,
                1,
                format!("a byte-order mark is allowed only at the very start of the file; the first line must be `{MAGIC_LINE}`"),
            ))
        }
        _ => {
            return Err(parse_error(
                origin,
                1,
                format!("a hydrodynamic table starts with `{MAGIC_LINE}`"),
            ))
        }
    }
    let mut metadata = TableMetadata::default();
    for (line, text) in lines.by_ref() {
        if text.trim().is_empty() {
            continue;
        }
        let Some(comment) = text.trim_start().strip_prefix('#') else {
            return Ok((metadata, line, text));
        };
        let Some((key, value)) = comment.split_once('=') else {
            continue;
        };
        let (key, value) = (key.trim(), value.trim());
        let number = || -> Result<f64> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    invalid(
                        origin,
                        line,
                        key,
                        format!("must be a finite number > 0, got `{}`", excerpt(value)),
                    )
                })
        };
        match key {
            "water_depth_m" => metadata.water_depth_m = Some(number()?),
            "water_density_kg_m3" => metadata.water_density_kg_m3 = Some(number()?),
            "gravity_m_s2" => metadata.gravity_m_s2 = Some(number()?),
            _ => metadata.notes.push((key.to_string(), value.to_string())),
        }
    }
    Err(Error::Parse {
        file: origin.to_path_buf(),
        message: format!("no CSV header row `{}` after the comments", HEADER.join(",")),
    })
}

/// The fields of one data row, trimmed; exactly as many as [`HEADER`] has columns.
fn split_row<'a>(origin: &Path, line: usize, text: &'a str) -> Result<[&'a str; 6]> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    <[&str; 6]>::try_from(fields.as_slice()).map_err(|_| {
        parse_error(
            origin,
            line,
            format!(
                "{} fields, expected {} (`{}`){}",
                fields.len(),
                HEADER.len(),
                HEADER.join(","),
                if fields.len() > HEADER.len() {
                    format!("; the first extra field is `{}`", excerpt(fields[HEADER.len()]))
                } else {
                    String::new()
                }
            ),
        )
    })
}

/// Parses table text; `origin` names the file in messages. Does not run [`HydroDatabase::check`].
///
/// Blank lines and `#` comment lines may appear anywhere; line numbers in messages are physical
/// lines of the file (1-based), and a byte-order mark at the start is ignored.
pub fn parse_table(text: &str, origin: &Path) -> Result<HydroDatabase> {
    let mut lines = physical_lines(text);
    let (metadata, header_line, header_text) = parse_preamble(&mut lines, origin)?;
    if header_text.split(',').map(str::trim).ne(HEADER) {
        return Err(parse_error(
            origin,
            header_line,
            format!("header must be `{}`", HEADER.join(",")),
        ));
    }

    let mut frequencies: Vec<f64> = Vec::new();
    let mut entries: BTreeMap<EntryKey, Complex64> = BTreeMap::new();
    let mut dofs_seen: BTreeSet<Dof> = BTreeSet::new();
    for (line, text) in lines {
        if is_blank_or_comment(text) {
            continue;
        }
        let fields = split_row(origin, line, text)?;
        let invalid = |field: &str, rule: String| invalid(origin, line, field, rule);
        let quantity = Quantity::ALL
            .into_iter()
            .find(|q| q.name() == fields[0])
            .ok_or_else(|| {
                invalid(
                    "quantity",
                    format!(
                        "unknown quantity `{}`; expected one of {}",
                        excerpt(fields[0]),
                        Quantity::ALL.map(Quantity::name).join(", ")
                    ),
                )
            })?;
        let number = |i: usize| -> Result<f64> {
            let text = fields[i];
            if text.is_empty() && i == 5 {
                return Ok(0.0);
            }
            text.parse::<f64>()
                .map_err(|_| invalid(HEADER[i], format!("`{}` is not a number", excerpt(text))))
        };
        let frequency_index = if quantity.per_frequency() {
            let omega = number(1)?;
            if !(omega.is_finite() && omega > 0.0) {
                return Err(invalid(
                    "omega_rad_s",
                    format!("frequencies must be finite and > 0 rad/s, got {}", Number(omega)),
                ));
            }
            match frequencies.iter().position(|&w| w == omega) {
                Some(index) => index,
                None => {
                    if let Some(&last) = frequencies.last() {
                        if omega <= last {
                            return Err(invalid(
                                "omega_rad_s",
                                format!(
                                    "frequencies must appear in strictly increasing order: {} rad/s after {} rad/s",
                                    Number(omega),
                                    Number(last)
                                ),
                            ));
                        }
                    }
                    frequencies.push(omega);
                    frequencies.len() - 1
                }
            }
        } else {
            if !fields[1].is_empty() {
                return Err(invalid(
                    "omega_rad_s",
                    format!("{} takes no frequency", quantity.name()),
                ));
            }
            0
        };
        let dof = |i: usize| -> Result<Dof> {
            Dof::from_name(fields[i]).ok_or_else(|| {
                invalid(
                    HEADER[i],
                    format!(
                        "unknown DOF `{}`; expected surge, heave, pitch or piston",
                        excerpt(fields[i])
                    ),
                )
            })
        };
        let dof_i = dof(2)?;
        let dof_j = if quantity.is_vector() {
            if !fields[3].is_empty() {
                return Err(invalid(
                    "dof_j",
                    format!("{} is a vector: leave dof_j empty", quantity.name()),
                ));
            }
            None
        } else {
            Some(dof(3)?)
        };
        let entry = || {
            format!(
                "{}({dof_i}{}){}",
                quantity.name(),
                dof_j.map(|d| format!(", {d}")).unwrap_or_default(),
                if quantity.per_frequency() {
                    format!(" at ω = {} rad/s", Number(frequencies[frequency_index]))
                } else {
                    String::new()
                }
            )
        };
        let finite = |i: usize| -> Result<f64> {
            let value = number(i)?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(invalid(
                    HEADER[i],
                    format!("{} must be finite, got {}", entry(), Number(value)),
                ))
            }
        };
        let real = finite(4)?;
        let imag = finite(5)?;
        if !quantity.is_vector() && imag != 0.0 {
            return Err(invalid(
                "imag",
                format!("{} is real: imag must be 0 or empty, got {}", entry(), Number(imag)),
            ));
        }
        for (i, value) in [(4, real), (5, imag)] {
            if value.abs() > MAXIMUM_COEFFICIENT_MAGNITUDE {
                return Err(invalid(
                    HEADER[i],
                    format!(
                        "{} = {} exceeds {} in magnitude (SI): not a coefficient of a floating body (a corrupt or misread value)",
                        entry(),
                        Number(value),
                        Number(MAXIMUM_COEFFICIENT_MAGNITUDE)
                    ),
                ));
            }
        }
        dofs_seen.insert(dof_i);
        dofs_seen.extend(dof_j);
        if entries
            .insert((quantity, frequency_index, dof_i, dof_j), Complex64::new(real, imag))
            .is_some()
        {
            return Err(invalid("quantity", format!("duplicate entry for {}", entry())));
        }
    }

    let dofs: Vec<Dof> = dofs_seen.into_iter().collect();
    let n = dofs.len();
    let missing = |quantity: Quantity, w: Option<f64>, i: Dof, j: Option<Dof>| {
        Error::invalid(
            origin,
            format!(
                "{}({i}{}){}",
                quantity.name(),
                j.map(|d| format!(", {d}")).unwrap_or_default(),
                w.map(|w| format!(" at ω = {} rad/s", Number(w))).unwrap_or_default()
            ),
            "missing entry: every DOF pair needs a value at every frequency".to_string(),
        )
    };
    let matrix = |quantity: Quantity, k: usize, required: bool| -> Result<Option<DMatrix<f64>>> {
        let any = entries.keys().any(|key| key.0 == quantity && key.1 == k);
        if !any && !required {
            return Ok(None);
        }
        let mut m = DMatrix::zeros(n, n);
        for (i, &di) in dofs.iter().enumerate() {
            for (j, &dj) in dofs.iter().enumerate() {
                match entries.get(&(quantity, k, di, Some(dj))) {
                    Some(v) => m[(i, j)] = v.re,
                    // The hydrostatic matrix is sparse by nature: absent entries are zero.
                    None if quantity == Quantity::HydrostaticStiffness => {}
                    None => {
                        return Err(missing(
                            quantity,
                            quantity.per_frequency().then(|| frequencies[k]),
                            di,
                            Some(dj),
                        ))
                    }
                }
            }
        }
        Ok(Some(m))
    };
    let vector = |quantity: Quantity, k: usize| -> Result<Option<DVector<Complex64>>> {
        if !entries.keys().any(|key| key.0 == quantity) {
            return Ok(None);
        }
        let mut v = DVector::zeros(n);
        for (i, &di) in dofs.iter().enumerate() {
            v[i] = *entries
                .get(&(quantity, k, di, None))
                .ok_or_else(|| missing(quantity, Some(frequencies[k]), di, None))?;
        }
        Ok(Some(v))
    };
    let mut added_mass = Vec::new();
    let mut radiation_damping = Vec::new();
    let mut excitation = Vec::new();
    let mut excitation_towards_negative_x = Vec::new();
    for (k, &omega) in frequencies.iter().enumerate() {
        added_mass.extend(matrix(Quantity::AddedMass, k, true)?);
        radiation_damping.extend(matrix(Quantity::RadiationDamping, k, true)?);
        excitation.push(
            vector(Quantity::Excitation, k)?
                .ok_or_else(|| missing(Quantity::Excitation, Some(omega), dofs[0], None))?,
        );
        excitation_towards_negative_x.extend(vector(Quantity::ExcitationTowardsNegativeX, k)?);
    }
    let excitation_towards_negative_x =
        (!excitation_towards_negative_x.is_empty()).then_some(excitation_towards_negative_x);
    let hydrostatic_stiffness =
        matrix(Quantity::HydrostaticStiffness, 0, false)?.unwrap_or_else(|| DMatrix::zeros(n, n));
    let added_mass_infinite_frequency = matrix(Quantity::AddedMassInfiniteFrequency, 0, false)?;
    Ok(HydroDatabase {
        dofs,
        omega_rad_s: frequencies,
        added_mass,
        radiation_damping,
        excitation,
        excitation_towards_negative_x,
        hydrostatic_stiffness,
        added_mass_infinite_frequency,
        metadata,
    })
}

/// Writes a database in the table format (numbers in shortest round-trip form).
pub fn format_table(database: &HydroDatabase) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{MAGIC_LINE}");
    let meta = &database.metadata;
    for (key, value) in &meta.notes {
        let _ = writeln!(out, "# {key} = {value}");
    }
    for (key, value) in [
        ("water_depth_m", meta.water_depth_m),
        ("water_density_kg_m3", meta.water_density_kg_m3),
        ("gravity_m_s2", meta.gravity_m_s2),
    ] {
        if let Some(v) = value {
            let _ = writeln!(out, "# {key} = {v:?}");
        }
    }
    let _ = writeln!(out, "{}", HEADER.join(","));
    let dofs = &database.dofs;
    let write_matrix = |out: &mut String, name: &str, omega: Option<f64>, m: &DMatrix<f64>| {
        let w = omega.map(|w| format!("{w:?}")).unwrap_or_default();
        for (i, di) in dofs.iter().enumerate() {
            for (j, dj) in dofs.iter().enumerate() {
                let _ = writeln!(out, "{name},{w},{di},{dj},{:?},0", m[(i, j)]);
            }
        }
    };
    let write_vector = |out: &mut String, name: &str, omega: f64, v: &DVector<Complex64>| {
        for (i, di) in dofs.iter().enumerate() {
            let _ = writeln!(out, "{name},{omega:?},{di},,{:?},{:?}", v[i].re, v[i].im);
        }
    };
    for (k, &w) in database.omega_rad_s.iter().enumerate() {
        write_matrix(&mut out, "added_mass", Some(w), &database.added_mass[k]);
        write_matrix(&mut out, "radiation_damping", Some(w), &database.radiation_damping[k]);
        write_vector(&mut out, "excitation", w, &database.excitation[k]);
        if let Some(x) = &database.excitation_towards_negative_x {
            write_vector(&mut out, "excitation_towards_negative_x", w, &x[k]);
        }
    }
    write_matrix(&mut out, "hydrostatic_stiffness", None, &database.hydrostatic_stiffness);
    if let Some(a) = &database.added_mass_infinite_frequency {
        write_matrix(&mut out, "added_mass_infinite_frequency", None, a);
    }
    out
}
