//! ANSYS AQWA-LINE's ASCII hydrodynamic database, the `.AH1` file (`OPTIONS AHD1`), read into a
//! [`ModeTable`] over the run's structures (docs/HYDRO_FORMATS.md, "AQWA .AH1 and .LIS"); the listing `.LIS` is
//! read by `aqwa_lis` into the same [`AqwaRun`].
//!
//! Layout (AQWA 2020 R1, file version 5, the version of WEC-Sim's examples): comment lines
//! starting with `*`; per structure k a header `k N_β N_ω β_1 … β_Nβ` (headings in degrees: the
//! direction the waves travel, anticlockwise from +X) followed by its N_ω frequencies (rad/s);
//! then sections, each a line with its name and records of fixed layout:
//!
//! | section | record | unit |
//! |---|---|---|
//! | `GENERAL` | `k h ρ g · ·` (files before AQWA 18.2: `h ρ g`) | m, kg/m³, m/s² |
//! | `COG` | `k x y z`, the centre of gravity in the fixed reference axes | m |
//! | `DRAFT`, `COB`, `DISPLACEMENT` | `k d`, `k x y z`, `k V` | m, m, m³ |
//! | `MASS`, `HYDSTIFFNESS` | `k` and six rows of six, about the COG | kg…; N/m, N, N·m/rad |
//! | `ADDEDMASS`, `DAMPING` | `m k f` and the 6×6 block: rows structure m's forces, columns structure k's motions, at frequency f | kg…, N·s/m… |
//! | `ADDEDMASS_LF`, `DAMPING_LF`, `ADDEDMASS_HF` | `m k` and the block (LHFR option: ω ≈ 0.001 and 100 rad/s) | as above |
//! | `FORCERAO` | `k β f`, the six amplitudes, then the six phases | N/m, N·m/m; degrees |
//!
//! Other sections (`FIDD`, `FARFIELD`, …) are skipped. Structure k's DOFs X, Y, Z, RX, RY, RZ
//! are the modes 6k−5 … 6k (WAMIT's numbering per body), coefficients about the structure's COG.
//!
//! Phase (Ansys Aqwa Reference Manual, "Phase Angle"): a lag after the crest of the incident wave
//! passes the structure's COG, F(t) = |X| cos(ωt − φ) with the crest at the COG at t = 0. owc's
//! incident wave η = a cos(ωt − k (x cos β + y sin β)) has its crest at the COG at
//! t = k (x_g cos β + y_g sin β)/ω, so in owc's e^{+iωt} about owc's origin (the fixed reference
//! axes' origin) X = |X| e^{−i (φ + k (x_g cos β + y_g sin β))}, k from ω² = g k tanh kh with the
//! file's h and g (the conversion WEC-Sim's readAQWA.m makes).

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::modes::{
    check_size, excerpt, line_error, normalized_heading_deg, numbered_lines, parse_fortran_number, sane_coefficient,
    HeadingExcitation, ImportOptions, ModeTable, MAXIMUM_ENTRIES, MAXIMUM_MODES,
};
use super::TableMetadata;
use crate::dof::Dof;
use crate::error::{Error, Number, Result};
use crate::waves::wavenumber;

/// DOFs per structure (X, Y, Z, RX, RY, RZ).
pub const STRUCTURE_DOFS: usize = 6;
/// Most structures a file may declare (six modes each, [`MAXIMUM_MODES`] in all).
pub const MAXIMUM_STRUCTURES: usize = MAXIMUM_MODES / STRUCTURE_DOFS;
/// Most wave headings a file may declare.
pub const MAXIMUM_HEADINGS: usize = 3600;
/// How far a given `reference_point_m` may lie from the COG the file prints to three decimals, m.
pub const COG_TOLERANCE_M: f64 = 1e-3;
/// Largest difference accepted between the two copies of a heading the file gives twice (−180°
/// and 180°), relative to the structure's largest force or moment at the frequency: WEC-Sim's
/// examples differ by up to NN %.
const DUPLICATE_HEADING_TOLERANCE: f64 = 0.05;

/// An AQWA run: the table over its structures' modes and what the file says of each structure.
#[derive(Debug, Clone, PartialEq)]
pub struct AqwaRun {
    /// The coefficients over modes 1 … 6 N_s (SI, e^{+iωt}, excitation about owc's origin).
    pub table: ModeTable,
    /// Each structure's centre of gravity (x, y, z) in the fixed reference axes, m: the point its
    /// coefficients are about.
    pub centres_of_gravity_m: Vec<[f64; 3]>,
}

/// The structure (1-based) and its DOF (1 = X … 6 = RZ) of a mode (1-based).
pub fn structure_dof(mode: usize) -> (usize, usize) {
    let k = mode.saturating_sub(1);
    (k / STRUCTURE_DOFS + 1, k % STRUCTURE_DOFS + 1)
}

/// AQWA's name of a structure's DOF (1 … 6).
fn dof_name(dof: usize) -> &'static str {
    ["X", "Y", "Z", "RX", "RY", "RZ"]
        .get(dof.wrapping_sub(1))
        .copied()
        .unwrap_or("?")
}

/// The `.AH1` database `files` names: the path itself, or for the run's listing (`NAME.LIS`) or
/// its stem (`NAME`, no such file) the `NAME.AH1` beside it (`NAME.ah1` where only that exists):
/// AQWA writes the database with `OPTIONS AHD1`, and the listing holds the same tables to fewer
/// digits.
pub fn database_file(path: &Path) -> std::path::PathBuf {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let stem_only = extension.is_none() && !path.exists();
    if extension.as_deref() == Some("lis") || stem_only {
        let upper = path.with_extension("AH1");
        let lower = path.with_extension("ah1");
        if !upper.exists() && lower.exists() {
            return lower;
        }
        return upper;
    }
    path.to_path_buf()
}

/// Which of a run's two files `format = "aqwa"` reads (`hydrodynamics.aqwa_tables`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AqwaTables {
    /// The database `NAME.AH1` (five significant digits throughout).
    Database,
    /// The listing `NAME.LIS` (read by `aqwa_lis`; forces to three significant digits).
    Listing,
}

impl AqwaTables {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            AqwaTables::Database => "database",
            AqwaTables::Listing => "listing",
        }
    }
}

/// The listing `files` names: the path itself when it is a `.LIS`, else `NAME.LIS` beside it
/// (`NAME.lis` where only that exists).
pub fn listing_file(path: &Path) -> std::path::PathBuf {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if extension.as_deref() == Some("lis") {
        return path.to_path_buf();
    }
    let upper = path.with_extension("LIS");
    let lower = path.with_extension("lis");
    if !upper.exists() && lower.exists() {
        return lower;
    }
    upper
}

/// The file a case reads for `files = path`: with `tables` stated, that file of the run; else
/// the database ([`database_file`]) when it exists, else the listing beside a `.LIS` or a stem
/// when that exists (a named `.AH1` is always the database).
pub fn run_file(path: &Path, tables: Option<AqwaTables>) -> std::path::PathBuf {
    match tables {
        Some(AqwaTables::Database) => database_file(path),
        Some(AqwaTables::Listing) => listing_file(path),
        None => {
            let database = database_file(path);
            let named_database = path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("ah1"));
            let listing = listing_file(path);
            if !named_database && !database.exists() && listing.exists() {
                listing
            } else {
                database
            }
        }
    }
}

/// Whether a file is a listing (`.LIS`, any case).
pub fn is_listing(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("lis"))
}

/// Reads an `.AH1` file (see the module documentation).
pub fn read_aqwa(path: &Path) -> Result<AqwaRun> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    // AQWA writes ASCII; a stray byte in a comment must not stop the reading.
    parse_aqwa(&String::from_utf8_lossy(&bytes), path)
}

/// A 6×6 block of a section (row-major) and the line its record starts on, if the file has it.
pub(super) type Block = Option<(usize, Vec<f64>)>;

/// A token of the file and the line it is on.
type Token<'a> = (usize, &'a str);

/// A section: its name's line and its data lines (number, fields).
struct Section<'a> {
    line: usize,
    rows: Vec<(usize, Vec<&'a str>)>,
}

/// The sections a reading needs (`MASS`, `DISPLACEMENT` and `ADDEDMASS_HF` are used when present).
const REQUIRED_SECTIONS: [&str; 6] = ["GENERAL", "COG", "HYDSTIFFNESS", "ADDEDMASS", "DAMPING", "FORCERAO"];

/// Parses the text of an `.AH1` file; `origin` names it in messages.
pub fn parse_aqwa(text: &str, origin: &Path) -> Result<AqwaRun> {
    let (header, sections) = split(text, origin)?;
    let header = parse_header(&header, origin)?;
    let ns = header.structures;
    let nw = header.omega_rad_s.len();
    let nh = header.headings.headings_deg.len();
    let n = ns * STRUCTURE_DOFS;
    check_size(origin, n, nw)?;
    if n.saturating_mul(nw).saturating_mul(header.headings.heading_index.len()) > MAXIMUM_ENTRIES {
        return Err(Error::invalid(
            origin,
            "FORCERAO",
            format!("{n} modes at {nw} frequencies and {nh} headings would need more than {MAXIMUM_ENTRIES} entries"),
        ));
    }
    let section = |name: &str| -> Result<&Section<'_>> {
        sections
            .iter()
            .find(|(s, _)| s == name)
            .map(|(_, s)| s)
            .ok_or_else(|| Error::Parse {
                file: origin.to_path_buf(),
                message: format!(
                    "no `{name}` section: an AQWA-LINE database (.AH1) has {}",
                    REQUIRED_SECTIONS.join(", ")
                ),
            })
    };
    let optional = |name: &str| sections.iter().find(|(s, _)| s == name).map(|(_, s)| s);
    let reader = Reader {
        origin,
        structures: ns,
        frequencies: nw,
        headings: header.headings.heading_index.len(),
    };

    let general = reader.general(section("GENERAL")?)?;
    let cog = reader.per_structure(section("COG")?, "COG", 3, "x y z of the centre of gravity, m")?;
    let stiffness = reader.structure_matrices(section("HYDSTIFFNESS")?, "HYDSTIFFNESS")?;
    let added_mass = reader.frequency_blocks(section("ADDEDMASS")?, "ADDEDMASS")?;
    let damping = reader.frequency_blocks(section("DAMPING")?, "DAMPING")?;
    let forces = reader.forces(section("FORCERAO")?)?;
    let high_frequency = optional("ADDEDMASS_HF")
        .map(|s| reader.limit_blocks(s, "ADDEDMASS_HF"))
        .transpose()?;
    let mass = optional("MASS")
        .map(|s| reader.structure_matrices(s, "MASS"))
        .transpose()?;
    let displacement = optional("DISPLACEMENT")
        .map(|s| reader.per_structure(s, "DISPLACEMENT", 1, "the displaced volume, m³"))
        .transpose()?;

    let forcerao = section("FORCERAO")?.line;
    let values = forcerao_values(origin, &header, &general, &cog, &forces)?;
    let (excitation, duplicate) = merge_headings(
        origin,
        "FORCERAO",
        &header.headings,
        &header.omega_rad_s,
        forcerao,
        values,
    )?;
    build_run(
        origin,
        RunParts {
            omega_rad_s: header.omega_rad_s,
            general,
            centres: cog.iter().map(|c| [c[0], c[1], c[2]]).collect(),
            stiffness,
            added_mass: (added_mass, "ADDEDMASS"),
            damping: (damping, "DAMPING"),
            infinite: high_frequency.map(|blocks| (blocks, "ADDEDMASS_HF")),
            excitation,
            duplicate: header.headings.duplicate_heading_deg.zip(duplicate),
            mass: mass.map(|m| m.iter().map(|block| block[0]).collect()),
            volume: displacement.map(|v| v.iter().map(|record| record[0]).collect()),
            infinite_note: "ADDEDMASS_HF, AQWA's added mass at ω = 100 rad/s (LHFR option), taken as A∞",
            no_infinite_note: "none: the file has no ADDEDMASS_HF (AQWA writes it with the LHFR option)",
            zero_frequency_note: optional("ADDEDMASS_LF")
                .is_some()
                .then_some("ADDEDMASS_LF and DAMPING_LF (ω ≈ 0.001 rad/s) not kept: owc's table has no A(0)"),
            extra_notes: Vec::new(),
        },
    )
}

/// What a reading of an `.AH1` or a `.LIS` gathered, before the table is assembled.
pub(super) struct RunParts {
    /// The run's frequencies, increasing, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Depth, density and gravity.
    pub general: General,
    /// Each structure's COG in the fixed reference axes, m.
    pub centres: Vec<[f64; 3]>,
    /// Each structure's hydrostatic stiffness about its COG, row-major 6×6, SI.
    pub stiffness: Vec<Vec<f64>>,
    /// Per frequency the (m, k) blocks of A, and the name of the table (for messages).
    pub added_mass: (Vec<Vec<Block>>, &'static str),
    /// Per frequency the (m, k) blocks of B, and the table's name.
    pub damping: (Vec<Vec<Block>>, &'static str),
    /// The (m, k) blocks of A at ω = 100 rad/s, taken as A∞, and the table's name.
    pub infinite: Option<(Vec<Block>, &'static str)>,
    /// The excitation per distinct heading (owc's e^{+iωt} about the origin).
    pub excitation: Vec<HeadingExcitation>,
    /// A heading listed twice (degrees) and how far its two copies differ.
    pub duplicate: Option<(f64, DuplicateDifference)>,
    /// Each structure's mass, kg, where the file gives it.
    pub mass: Option<Vec<f64>>,
    /// Each structure's displaced volume, m³, where the file gives it.
    pub volume: Option<Vec<f64>>,
    /// The `added_mass_infinite_frequency` note with and without A∞.
    pub infinite_note: &'static str,
    pub no_infinite_note: &'static str,
    /// The note on A(0) the file holds and owc does not keep, if it holds one.
    pub zero_frequency_note: Option<&'static str>,
    /// Further notes of the reader (key, text).
    pub extra_notes: Vec<(String, String)>,
}

/// The run's [`ModeTable`] over modes 1 … 6 N_s from the parts a reader gathered, with the
/// notes both readers write; `origin` names the file read.
pub(super) fn build_run(origin: &Path, parts: RunParts) -> Result<AqwaRun> {
    let ns = parts.centres.len();
    let nw = parts.omega_rad_s.len();
    let n = ns * STRUCTURE_DOFS;
    // `+ 0.0` turns AQWA's printed −0.000 into 0.
    let centres: Vec<[f64; 3]> = parts
        .centres
        .iter()
        .map(|c| [c[0] + 0.0, c[1] + 0.0, c[2] + 0.0])
        .collect();
    let (added_mass, uncoupled) = assemble(origin, parts.added_mass.1, &parts.added_mass.0, ns, nw)?;
    let (radiation_damping, _) = assemble(origin, parts.damping.1, &parts.damping.0, ns, nw)?;
    let infinite = parts
        .infinite
        .map(|(blocks, name)| -> Result<DMatrix<Option<f64>>> {
            let mut limit = assemble(origin, name, &[blocks], ns, 1)?.0;
            Ok(limit.remove(0))
        })
        .transpose()?;
    let mut hydrostatic_stiffness = DMatrix::zeros(n, n);
    for (k, c) in parts.stiffness.iter().enumerate() {
        for i in 0..STRUCTURE_DOFS {
            for j in 0..STRUCTURE_DOFS {
                hydrostatic_stiffness[(k * STRUCTURE_DOFS + i, k * STRUCTURE_DOFS + j)] = c[i * STRUCTURE_DOFS + j];
            }
        }
    }
    let general = parts.general;
    let mut notes = vec![
        ("source".to_string(), format!("AQWA {}", origin.display())),
        (
            "aqwa_reference".to_string(),
            "coefficients about each structure's centre of gravity (COG); excitation phases moved from AQWA's lag after the crest at the COG to owc's e^{+iωt} about the origin of AQWA's fixed reference axes".to_string(),
        ),
    ];
    for (k, centre) in centres.iter().enumerate() {
        let mass = parts.mass.as_ref().and_then(|m| m.get(k).copied());
        let volume = parts.volume.as_ref().and_then(|v| v.get(k).copied());
        notes.push(structure_note(k, centre, mass, volume, general.density_kg_m3));
    }
    if !uncoupled.is_empty() {
        notes.push((
            "aqwa_interaction".to_string(),
            format!(
                "the file holds no radiation blocks between structures {}: taken as zero (no hydrodynamic interaction computed)",
                uncoupled
                    .iter()
                    .map(|(m, k)| format!("{m} and {k}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    notes.push((
        "added_mass_infinite_frequency".to_string(),
        if infinite.is_some() {
            parts.infinite_note
        } else {
            parts.no_infinite_note
        }
        .to_string(),
    ));
    if let Some(note) = parts.zero_frequency_note {
        notes.push(("added_mass_zero_frequency".to_string(), note.to_string()));
    }
    if let Some((h, d)) = parts.duplicate {
        notes.push(heading_note(h, d));
    }
    notes.extend(parts.extra_notes);
    Ok(AqwaRun {
        table: ModeTable {
            modes: (1..=n).collect(),
            omega_rad_s: parts.omega_rad_s,
            added_mass,
            radiation_damping,
            excitation: parts.excitation,
            hydrostatic_stiffness: Some(hydrostatic_stiffness),
            added_mass_infinite_frequency: infinite,
            metadata: TableMetadata {
                water_depth_m: Some(general.water_depth_m),
                water_density_kg_m3: Some(general.density_kg_m3),
                gravity_m_s2: Some(general.gravity_m_s2),
                notes,
            },
            absent_off_diagonal_is_zero: false,
            excitation_file: None,
        },
        centres_of_gravity_m: centres,
    })
}

/// The note on structure k (0-based): its modes, COG, and `MASS` (kg) and `DISPLACEMENT` (m³)
/// where the file has them.
fn structure_note(k: usize, c: &[f64; 3], mass: Option<f64>, volume: Option<f64>, density: f64) -> (String, String) {
    let mut text = format!(
        "modes {}–{} (X, Y, Z, RX, RY, RZ), COG ({}, {}, {}) m",
        k * STRUCTURE_DOFS + 1,
        (k + 1) * STRUCTURE_DOFS,
        Number(c[0]),
        Number(c[1]),
        Number(c[2])
    );
    if let Some(m) = mass {
        text.push_str(&format!(", MASS {} kg", Number::significant(m, 5)));
    }
    if let Some(v) = volume {
        text.push_str(&format!(
            ", displacement {} m³ (ρV = {} kg)",
            Number::significant(v, 5),
            Number::significant(density * v, 5)
        ));
    }
    (format!("aqwa_structure_{}", k + 1), text)
}

/// The note on a heading the file gives twice (`heading_deg`, degrees) and how far its copies
/// differ.
fn heading_note(heading_deg: f64, d: DuplicateDifference) -> (String, String) {
    let (k, dof) = structure_dof(d.mode);
    (
        "aqwa_headings".to_string(),
        format!(
            "heading {}° given twice (as −180° and 180°): the first is used; the two differ by at most {}% of the structure's largest force or moment (structure {k} {} at {} rad/s)",
            Number(heading_deg),
            Number::significant(100.0 * d.relative, 2),
            dof_name(dof),
            Number::significant(d.omega_rad_s, 5)
        ),
    )
}

/// The header tokens (before the first section) and the sections by name, in file order.
#[allow(clippy::type_complexity)]
fn split<'a>(text: &'a str, origin: &Path) -> Result<(Vec<Token<'a>>, Vec<(String, Section<'a>)>)> {
    let mut header = Vec::new();
    let mut sections: Vec<(String, Section<'a>)> = Vec::new();
    for (line, content) in numbered_lines(text) {
        let trimmed = content.trim();
        if trimmed.is_empty() || (sections.is_empty() && header.is_empty() && trimmed.starts_with('*')) {
            continue;
        }
        let fields: Vec<&str> = trimmed.split_whitespace().collect();
        if fields[0].starts_with(|c: char| c.is_ascii_alphabetic()) {
            let name = fields[0].to_ascii_uppercase();
            if fields.len() > 1 {
                return Err(line_error(
                    origin,
                    line,
                    format!("a section name stands alone on its line, got `{}`", excerpt(trimmed)),
                ));
            }
            if let Some((_, first)) = sections.iter().find(|(s, _)| *s == name) {
                return Err(line_error(
                    origin,
                    line,
                    format!(
                        "section `{}` appears twice (first on line {})",
                        excerpt(&name),
                        first.line
                    ),
                ));
            }
            sections.push((name, Section { line, rows: Vec::new() }));
        } else if let Some((_, section)) = sections.last_mut() {
            section.rows.push((line, fields));
        } else {
            header.extend(fields.into_iter().map(|f| (line, f)));
        }
    }
    Ok((header, sections))
}

/// The file's header: the structures, headings and frequencies.
struct Header {
    structures: usize,
    headings: HeadingSet,
    omega_rad_s: Vec<f64>,
}

/// A run's headings as the file lists them, and the distinct headings they stand for.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct HeadingSet {
    /// Headings in [0, 360), degrees, without repeats, in file order.
    pub headings_deg: Vec<f64>,
    /// For each of the file's heading indices, the index into `headings_deg` it stands for.
    pub heading_index: Vec<usize>,
    /// A heading the file gives twice (−180° and 180°), once normalized.
    pub duplicate_heading_deg: Option<f64>,
}

impl HeadingSet {
    /// The distinct headings of the headings a file lists (degrees, any range: −180° and 180°
    /// are one heading).
    pub fn new(listed_deg: &[f64]) -> Self {
        let mut headings_deg: Vec<f64> = Vec::new();
        let mut heading_index = Vec::with_capacity(listed_deg.len());
        let mut duplicate_heading_deg = None;
        for &h in listed_deg {
            let normalized = normalized_heading_deg(h);
            match headings_deg.iter().position(|&e| (e - normalized).abs() < 1e-6) {
                Some(i) => {
                    heading_index.push(i);
                    duplicate_heading_deg = Some(normalized);
                }
                None => {
                    heading_index.push(headings_deg.len());
                    headings_deg.push(normalized);
                }
            }
        }
        HeadingSet {
            headings_deg,
            heading_index,
            duplicate_heading_deg,
        }
    }

    /// The distinct heading (degrees) of the file's heading `j` (0-based).
    pub fn heading_deg(&self, j: usize) -> f64 {
        self.headings_deg[self.heading_index[j]]
    }
}

/// A whole number from `low` to `high` in a token, or an error naming the line and what it is.
fn whole(origin: &Path, (line, text): Token<'_>, what: &str, low: usize, high: usize) -> Result<usize> {
    let value = text.parse::<usize>().ok().filter(|v| (low..=high).contains(v));
    value.ok_or_else(|| {
        line_error(
            origin,
            line,
            format!("{what}: `{}` is not a whole number from {low} to {high}", excerpt(text)),
        )
    })
}

/// A finite number in a token.
fn number(origin: &Path, (line, text): Token<'_>, what: &str) -> Result<f64> {
    parse_fortran_number(text).ok_or_else(|| {
        line_error(
            origin,
            line,
            format!("{what}: `{}` is not a finite number", excerpt(text)),
        )
    })
}

fn parse_header<'a>(tokens: &[Token<'a>], origin: &Path) -> Result<Header> {
    let end_line = tokens.last().map_or(1, |t| t.0);
    let mut stream = tokens.iter().copied().peekable();
    let next = |stream: &mut std::iter::Peekable<std::iter::Copied<std::slice::Iter<'_, Token<'a>>>>,
                what: &str|
     -> Result<Token<'a>> {
        stream.next().ok_or_else(|| {
            line_error(
                origin,
                end_line,
                format!("the header ends before {what} (a header is `structure N_headings N_frequencies headings…` then the frequencies, per structure)"),
            )
        })
    };
    if tokens.is_empty() {
        return Err(Error::Parse {
            file: origin.to_path_buf(),
            message: "no header before the first section: an AQWA-LINE .AH1 file starts with `structure N_headings N_frequencies headings…` and the frequencies".into(),
        });
    }
    let mut headings_raw: Vec<f64> = Vec::new();
    let mut omega: Vec<f64> = Vec::new();
    let mut structures = 0;
    while stream.peek().is_some() {
        let first = next(&mut stream, "the structure number")?;
        let k = whole(origin, first, "the structure number", 1, MAXIMUM_STRUCTURES)?;
        if k != structures + 1 {
            return Err(line_error(
                origin,
                first.0,
                format!(
                    "structure {k} where structure {} was due (structures are numbered 1, 2, … in order)",
                    structures + 1
                ),
            ));
        }
        let nh = whole(
            origin,
            next(&mut stream, "the number of headings")?,
            "the number of headings",
            1,
            MAXIMUM_HEADINGS,
        )?;
        let nw = whole(
            origin,
            next(&mut stream, "the number of frequencies")?,
            "the number of frequencies",
            1,
            MAXIMUM_ENTRIES,
        )?;
        let mut headings = Vec::with_capacity(nh);
        for h in 0..nh {
            headings.push(number(
                origin,
                next(&mut stream, "a heading")?,
                &format!("heading {} (degrees)", h + 1),
            )?);
        }
        // Bounded by the tokens there are, not by the count the file claims.
        let mut frequencies = Vec::with_capacity(nw.min(tokens.len()));
        for f in 0..nw {
            let token = next(&mut stream, "a frequency")?;
            let w = number(origin, token, &format!("frequency {} (rad/s)", f + 1))?;
            if w <= 0.0 || frequencies.last().is_some_and(|&last| w <= last) {
                return Err(line_error(
                    origin,
                    token.0,
                    format!(
                        "frequency {} = {} rad/s: the frequencies must be > 0 and increasing",
                        f + 1,
                        Number(w)
                    ),
                ));
            }
            frequencies.push(w);
        }
        if structures == 0 {
            headings_raw = headings;
            omega = frequencies;
        } else if headings != headings_raw || frequencies != omega {
            return Err(line_error(
                origin,
                first.0,
                format!(
                    "structure {k} lists other headings or frequencies than structure 1: one AQWA-LINE run has one set"
                ),
            ));
        }
        structures = k;
    }
    Ok(Header {
        structures,
        headings: HeadingSet::new(&headings_raw),
        omega_rad_s: omega,
    })
}

/// Depth, density and gravity of the run (`GENERAL`).
pub(super) struct General {
    pub water_depth_m: f64,
    pub density_kg_m3: f64,
    pub gravity_m_s2: f64,
}

/// Reads the records of the sections; `origin` names the file.
struct Reader<'a> {
    origin: &'a Path,
    structures: usize,
    frequencies: usize,
    headings: usize,
}

/// One record: its first line and its numbers after the indices.
struct Record {
    line: usize,
    indices: Vec<usize>,
    values: Vec<f64>,
}

impl Reader<'_> {
    /// The records of a section whose first line holds `indices` indices (with their names and
    /// upper bounds) and `first` numbers, followed by `continuation` lines of `width` numbers.
    fn records(
        &self,
        section: &Section<'_>,
        name: &str,
        indices: &[(&str, usize)],
        first: usize,
        continuation: usize,
        width: usize,
    ) -> Result<Vec<Record>> {
        let mut records = Vec::new();
        let mut rows = section.rows.iter();
        let layout = || {
            let index_names: Vec<&str> = indices.iter().map(|i| i.0).collect();
            if continuation == 0 {
                format!("`{}` and {first} numbers on one line", index_names.join(" "))
            } else {
                format!(
                    "`{}` and {first} numbers, then {continuation} lines of {width}",
                    index_names.join(" ")
                )
            }
        };
        while let Some((line, fields)) = rows.next() {
            let line = *line;
            if fields.len() != indices.len() + first {
                return Err(line_error(
                    self.origin,
                    line,
                    format!(
                        "{} fields where a {name} record starts: a record is {}",
                        fields.len(),
                        layout()
                    ),
                ));
            }
            let mut record = Record {
                line,
                indices: Vec::with_capacity(indices.len()),
                values: Vec::with_capacity(first + continuation * width),
            };
            for (column, &(what, high)) in indices.iter().enumerate() {
                record.indices.push(whole(
                    self.origin,
                    (line, fields[column]),
                    &format!("{name}: the {what}"),
                    1,
                    high,
                )?);
            }
            for text in &fields[indices.len()..] {
                record.values.push(number(self.origin, (line, text), name)?);
            }
            for _ in 0..continuation {
                let Some((next_line, next_fields)) = rows.next() else {
                    return Err(line_error(
                        self.origin,
                        line,
                        format!("the {name} record ends with the section: a record is {}", layout()),
                    ));
                };
                if next_fields.len() != width {
                    return Err(line_error(
                        self.origin,
                        *next_line,
                        format!(
                            "{} numbers on a continuation line of the {name} record of line {line}, expected {width}",
                            next_fields.len()
                        ),
                    ));
                }
                for text in next_fields {
                    record.values.push(number(self.origin, (*next_line, text), name)?);
                }
            }
            records.push(record);
        }
        Ok(records)
    }

    /// One record per structure of `count` numbers; each structure exactly once.
    fn per_structure(&self, section: &Section<'_>, name: &str, count: usize, what: &str) -> Result<Vec<Vec<f64>>> {
        let records = self.records(section, name, &[("structure", self.structures)], count, 0, 0)?;
        self.one_each(section, name, records, what)
    }

    /// Orders records indexed by structure alone, refusing a repeat or a gap.
    fn one_each(&self, section: &Section<'_>, name: &str, records: Vec<Record>, what: &str) -> Result<Vec<Vec<f64>>> {
        let mut out: Vec<Option<Vec<f64>>> = vec![None; self.structures];
        for record in records {
            let k = record.indices[0];
            if out[k - 1].is_some() {
                return Err(line_error(
                    self.origin,
                    record.line,
                    format!("{name}: structure {k} appears twice"),
                ));
            }
            out[k - 1] = Some(record.values);
        }
        out.into_iter()
            .enumerate()
            .map(|(k, v)| {
                v.ok_or_else(|| {
                    line_error(
                        self.origin,
                        section.line,
                        format!("{name} has no record for structure {} ({what})", k + 1),
                    )
                })
            })
            .collect()
    }

    /// `MASS` or `HYDSTIFFNESS`: a 6×6 matrix (row-major) per structure, in SI.
    fn structure_matrices(&self, section: &Section<'_>, name: &str) -> Result<Vec<Vec<f64>>> {
        let records = self.records(section, name, &[("structure", self.structures)], 6, 5, 6)?;
        for record in &records {
            self.sane(name, record)?;
        }
        self.one_each(section, name, records, "six rows of six")
    }

    fn sane(&self, name: &str, record: &Record) -> Result<()> {
        for (e, &v) in record.values.iter().enumerate() {
            sane_coefficient(
                self.origin,
                record.line + e / STRUCTURE_DOFS,
                &format!("{name}({}, {})", e / STRUCTURE_DOFS + 1, e % STRUCTURE_DOFS + 1),
                v,
                "",
            )?;
        }
        Ok(())
    }

    /// `ADDEDMASS` or `DAMPING`: per frequency, the (m, k) blocks the file holds.
    fn frequency_blocks(&self, section: &Section<'_>, name: &str) -> Result<Vec<Vec<Block>>> {
        let records = self.records(
            section,
            name,
            &[
                ("structure", self.structures),
                ("structure", self.structures),
                ("frequency number", self.frequencies),
            ],
            6,
            5,
            6,
        )?;
        let ns = self.structures;
        let mut out = vec![vec![None; ns * ns]; self.frequencies];
        for record in records {
            self.sane(name, &record)?;
            let (m, k, f) = (record.indices[0], record.indices[1], record.indices[2]);
            let slot = &mut out[f - 1][(m - 1) * ns + (k - 1)];
            if slot.is_some() {
                return Err(line_error(
                    self.origin,
                    record.line,
                    format!("{name}: the block of structures ({m}, {k}) at frequency {f} appears twice"),
                ));
            }
            *slot = Some((record.line, record.values));
        }
        Ok(out)
    }

    /// `ADDEDMASS_HF`: the (m, k) blocks.
    fn limit_blocks(&self, section: &Section<'_>, name: &str) -> Result<Vec<Block>> {
        let records = self.records(
            section,
            name,
            &[("structure", self.structures), ("structure", self.structures)],
            6,
            5,
            6,
        )?;
        let ns = self.structures;
        let mut out = vec![None; ns * ns];
        for record in records {
            self.sane(name, &record)?;
            let (m, k) = (record.indices[0], record.indices[1]);
            let slot = &mut out[(m - 1) * ns + (k - 1)];
            if slot.is_some() {
                return Err(line_error(
                    self.origin,
                    record.line,
                    format!("{name}: the block of structures ({m}, {k}) appears twice"),
                ));
            }
            *slot = Some((record.line, record.values));
        }
        Ok(out)
    }

    /// `FORCERAO`: per (structure, heading, frequency) the six amplitudes and six phases.
    fn forces(&self, section: &Section<'_>) -> Result<Vec<Record>> {
        let name = "FORCERAO";
        let records = self.records(
            section,
            name,
            &[
                ("structure", self.structures),
                ("heading number", self.headings),
                ("frequency number", self.frequencies),
            ],
            6,
            1,
            6,
        )?;
        for record in &records {
            for (i, &v) in record.values[..STRUCTURE_DOFS].iter().enumerate() {
                if v < 0.0 {
                    return Err(line_error(
                        self.origin,
                        record.line,
                        format!(
                            "FORCERAO: amplitude of {} is {}, an amplitude is ≥ 0",
                            dof_name(i + 1),
                            Number(v)
                        ),
                    ));
                }
                sane_coefficient(
                    self.origin,
                    record.line,
                    &format!("FORCERAO |X| of {}", dof_name(i + 1)),
                    v,
                    "",
                )?;
            }
            for (i, &v) in record.values[STRUCTURE_DOFS..].iter().enumerate() {
                if v.abs() > 720.0 {
                    return Err(line_error(
                        self.origin,
                        record.line + 1,
                        format!(
                            "FORCERAO: phase of {} is {}°, beyond ±720° (AQWA prints degrees in ±180°)",
                            dof_name(i + 1),
                            Number(v)
                        ),
                    ));
                }
            }
        }
        Ok(records)
    }

    /// `GENERAL`: one line per structure `k h ρ g …` (or, in files before AQWA 18.2, one line
    /// `h ρ g`); every structure's must agree.
    fn general(&self, section: &Section<'_>) -> Result<General> {
        let mut found: Option<(usize, General)> = None;
        for (line, fields) in &section.rows {
            let line = *line;
            let indexed = fields.len() >= 4 && fields[0].parse::<usize>().is_ok();
            let values = if indexed {
                &fields[1..4]
            } else {
                &fields[..fields.len().min(3)]
            };
            if values.len() < 3 {
                return Err(line_error(
                    self.origin,
                    line,
                    format!(
                        "GENERAL: {} fields, expected `structure depth density gravity …` (m, kg/m³, m/s²)",
                        fields.len()
                    ),
                ));
            }
            let depth = number(self.origin, (line, values[0]), "GENERAL: the water depth (m)")?;
            let density = number(self.origin, (line, values[1]), "GENERAL: the water density (kg/m³)")?;
            let gravity = number(self.origin, (line, values[2]), "GENERAL: gravity (m/s²)")?;
            if !(depth > 0.0 && depth <= 1e6) {
                return Err(line_error(
                    self.origin,
                    line,
                    format!("GENERAL: the water depth {} m must be > 0 and ≤ 1e6 m", Number(depth)),
                ));
            }
            if !(100.0..=1e4).contains(&density) || !(1.0..=30.0).contains(&gravity) {
                return Err(line_error(
                    self.origin,
                    line,
                    format!(
                        "GENERAL: density {} and gravity {} are not SI (kg/m³ in [100, 1e4], m/s² in [1, 30]): owc reads AQWA runs in m, kg, s",
                        Number(density),
                        Number(gravity)
                    ),
                ));
            }
            let general = General {
                water_depth_m: depth,
                density_kg_m3: density,
                gravity_m_s2: gravity,
            };
            match &found {
                None => found = Some((line, general)),
                Some((first, g))
                    if g.water_depth_m != depth || g.density_kg_m3 != density || g.gravity_m_s2 != gravity =>
                {
                    return Err(line_error(
                        self.origin,
                        line,
                        format!("GENERAL: depth, density or gravity differ from line {first}'s: one run has one environment"),
                    ));
                }
                Some(_) => {}
            }
        }
        found.map(|(_, g)| g).ok_or_else(|| {
            line_error(
                self.origin,
                section.line,
                "GENERAL holds no line (`structure depth density gravity …`)".into(),
            )
        })
    }
}

/// Matrices over all modes per frequency, and the structure pairs the file left uncoupled.
type Assembled = (Vec<DMatrix<Option<f64>>>, Vec<(usize, usize)>);

/// The (m, k) blocks per frequency as matrices over all modes; every diagonal block must be
/// there at every frequency, an off-diagonal pair at every frequency or at none (then zero: AQWA
/// computed no interaction, listed in the returned pairs).
pub(super) fn assemble(origin: &Path, name: &str, blocks: &[Vec<Block>], ns: usize, nw: usize) -> Result<Assembled> {
    let n = ns * STRUCTURE_DOFS;
    let mut out = vec![DMatrix::from_element(n, n, None); nw];
    let mut uncoupled = Vec::new();
    for m in 0..ns {
        for k in 0..ns {
            let present = (0..nw).filter(|&f| blocks[f][m * ns + k].is_some()).count();
            if present == 0 && m != k {
                if m < k {
                    uncoupled.push((m + 1, k + 1));
                }
                for matrix in out.iter_mut() {
                    for i in 0..STRUCTURE_DOFS {
                        for j in 0..STRUCTURE_DOFS {
                            matrix[(m * STRUCTURE_DOFS + i, k * STRUCTURE_DOFS + j)] = Some(0.0);
                        }
                    }
                }
                continue;
            }
            for (f, matrix) in out.iter_mut().enumerate() {
                let Some((_, values)) = &blocks[f][m * ns + k] else {
                    let at = if nw > 1 {
                        format!(" at frequency {}", f + 1)
                    } else {
                        String::new()
                    };
                    return Err(Error::invalid(
                        origin,
                        name,
                        format!(
                            "no block for structures ({}, {}){at}: every structure's own block is needed at every frequency, a pair's at all or none",
                            m + 1,
                            k + 1
                        ),
                    ));
                };
                for i in 0..STRUCTURE_DOFS {
                    for j in 0..STRUCTURE_DOFS {
                        matrix[(m * STRUCTURE_DOFS + i, k * STRUCTURE_DOFS + j)] = Some(values[i * STRUCTURE_DOFS + j]);
                    }
                }
            }
        }
    }
    Ok((out, uncoupled))
}

/// Per heading the file lists, frequency and mode: the excitation in owc's e^{+iωt} about
/// the origin, indexed [heading][frequency][mode], `None` where the file has no value.
pub(super) type ListedExcitation = Vec<Vec<Vec<Option<Complex64>>>>;

/// An AQWA force (amplitude, N/m or N·m/m, and phase lag after the crest at the COG, degrees) in
/// owc's e^{+iωt} about the origin (module docs): |X| e^{−i (φ + k (x_G cos β + y_G sin β))}.
pub(super) fn crest_to_origin(
    amplitude: f64,
    phase_deg: f64,
    wavenumber_rad_m: f64,
    heading_deg: f64,
    cog_m: [f64; 3],
) -> Complex64 {
    let beta = heading_deg.to_radians();
    let shift = wavenumber_rad_m * (cog_m[0] * beta.cos() + cog_m[1] * beta.sin());
    Complex64::from_polar(amplitude, -(phase_deg.to_radians() + shift))
}

/// The `FORCERAO` records as [`ListedExcitation`].
fn forcerao_values(
    origin: &Path,
    header: &Header,
    general: &General,
    centres: &[Vec<f64>],
    forces: &[Record],
) -> Result<ListedExcitation> {
    let (ns, nw) = (header.structures, header.omega_rad_s.len());
    let n = ns * STRUCTURE_DOFS;
    let wavenumbers: Vec<f64> = header
        .omega_rad_s
        .iter()
        .map(|&w| wavenumber(w, general.water_depth_m, general.gravity_m_s2))
        .collect();
    let mut values = vec![vec![vec![None; n]; nw]; header.headings.heading_index.len()];
    for record in forces {
        let (k, j, f) = (record.indices[0], record.indices[1], record.indices[2]);
        let slot = &mut values[j - 1][f - 1][(k - 1) * STRUCTURE_DOFS];
        if slot.is_some() {
            return Err(line_error(
                origin,
                record.line,
                format!("FORCERAO: structure {k}, heading {j}, frequency {f} appears twice"),
            ));
        }
        let c = &centres[k - 1];
        for i in 0..STRUCTURE_DOFS {
            values[j - 1][f - 1][(k - 1) * STRUCTURE_DOFS + i] = Some(crest_to_origin(
                record.values[i],
                record.values[STRUCTURE_DOFS + i],
                wavenumbers[f - 1],
                header.headings.heading_deg(j - 1),
                [c[0], c[1], c[2]],
            ));
        }
    }
    Ok(values)
}

/// The excitation per distinct heading from the values per listed heading: every structure's
/// forces at every listed heading and frequency (else refused, naming the table `name` and the
/// line it starts on), the two copies of a heading listed twice compared and the first kept.
pub(super) fn merge_headings(
    origin: &Path,
    name: &str,
    headings: &HeadingSet,
    omega_rad_s: &[f64],
    section_line: usize,
    values: ListedExcitation,
) -> Result<(Vec<HeadingExcitation>, Option<DuplicateDifference>)> {
    for (j, heading) in values.iter().enumerate() {
        for (f, row) in heading.iter().enumerate() {
            if let Some(k) = (0..row.len() / STRUCTURE_DOFS).find(|&k| row[k * STRUCTURE_DOFS].is_none()) {
                return Err(line_error(
                    origin,
                    section_line,
                    format!(
                        "{name} has no record for structure {}, heading {j1} ({}°), frequency {f1} ({} rad/s)",
                        k + 1,
                        Number(headings.heading_deg(j)),
                        Number(omega_rad_s[f]),
                        j1 = j + 1,
                        f1 = f + 1
                    ),
                ));
            }
        }
    }
    let mut merged: Vec<Option<Vec<Vec<Option<Complex64>>>>> = vec![None; headings.headings_deg.len()];
    let mut difference = None;
    for (j, heading) in values.into_iter().enumerate() {
        let target = headings.heading_index[j];
        match &merged[target] {
            None => merged[target] = Some(heading),
            Some(first) => {
                let d = duplicate_heading_difference(
                    origin,
                    name,
                    (headings.headings_deg[target], omega_rad_s),
                    section_line,
                    first,
                    &heading,
                )?;
                if difference.is_none_or(|e: DuplicateDifference| d.relative > e.relative) {
                    difference = Some(d);
                }
            }
        }
    }
    let excitation = merged
        .into_iter()
        .zip(&headings.headings_deg)
        .map(|(values, &heading_deg)| HeadingExcitation {
            heading_deg,
            values: values.unwrap_or_default(),
        })
        .collect();
    Ok((excitation, difference))
}

/// The largest difference between the two copies of a heading the file gives twice (−180° and
/// 180°), relative to the largest force (X, Y, Z) or moment (RX, RY, RZ) of the structure at that
/// frequency (a DOF that is numerical noise, sway in head seas, is measured at the scale of the
/// forces that are not): AQWA computes the two separately, and real files differ by up to a few
/// tenths of a percent. Refused beyond [`DUPLICATE_HEADING_TOLERANCE`].
fn duplicate_heading_difference(
    origin: &Path,
    name: &str,
    (heading_deg, omega_rad_s): (f64, &[f64]),
    section_line: usize,
    first: &[Vec<Option<Complex64>>],
    second: &[Vec<Option<Complex64>>],
) -> Result<DuplicateDifference> {
    let value = |v: Option<&Option<Complex64>>| v.copied().flatten().unwrap_or_default();
    let mut worst = DuplicateDifference::default();
    for (f, (a, b)) in first.iter().zip(second).enumerate() {
        for mode in 0..a.len().min(b.len()) {
            let group = mode - mode % 3;
            let scale = (group..group + 3)
                .map(|m| value(a.get(m)).norm().max(value(b.get(m)).norm()))
                .fold(0.0, f64::max);
            let (xa, xb) = (value(a.get(mode)), value(b.get(mode)));
            let relative = if scale > 0.0 { (xa - xb).norm() / scale } else { 0.0 };
            if relative > worst.relative {
                worst = DuplicateDifference {
                    relative,
                    mode: mode + 1,
                    omega_rad_s: omega_rad_s[f],
                };
            }
            if relative > DUPLICATE_HEADING_TOLERANCE {
                let (k, dof) = structure_dof(mode + 1);
                let unit = if dof <= 3 { "N/m" } else { "N·m/m" };
                return Err(line_error(
                    origin,
                    section_line,
                    format!(
                        "{name} gives heading {}° twice (as ±180°) with different forces: structure {k} {} at {} rad/s is {} {unit} once and {} {unit} once, {}% of the structure's largest {} there (at most {}% is accepted)",
                        Number(heading_deg),
                        dof_name(dof),
                        Number(omega_rad_s[f]),
                        Number::significant(xa.norm(), 5),
                        Number::significant(xb.norm(), 5),
                        Number::significant(100.0 * relative, 3),
                        if dof <= 3 { "force" } else { "moment" },
                        Number(100.0 * DUPLICATE_HEADING_TOLERANCE)
                    ),
                ));
            }
        }
    }
    Ok(worst)
}

/// Where the two copies of a heading differ most.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct DuplicateDifference {
    relative: f64,
    mode: usize,
    omega_rad_s: f64,
}

impl AqwaRun {
    /// The point the mapped pitch is about, (x, z) in owc's axes, m: the COG of its structure
    /// (x mirrored when the case's heading is 180°), which a given `reference_point_m` must agree
    /// with within [`COG_TOLERANCE_M`]. Without pitch, the options' point.
    pub fn reference_point_m(&self, origin: &Path, options: &ImportOptions, given: bool) -> Result<[f64; 2]> {
        let Some(&(_, mode)) = options.modes.entries.iter().find(|e| e.0 == Dof::Pitch) else {
            return Ok(options.reference_point_m);
        };
        let (k, _) = structure_dof(mode);
        let Some(&[x, _, z]) = self.centres_of_gravity_m.get(k - 1) else {
            // A mode the file lacks is refused by the DOF map, naming the modes it has.
            return Ok(options.reference_point_m);
        };
        let mirrored = (normalized_heading_deg(options.heading_deg) - 180.0).abs() < 1e-6;
        let centre = [if mirrored { -x } else { x }, z];
        let [gx, gz] = options.reference_point_m;
        if given && ((gx - centre[0]).abs() > COG_TOLERANCE_M || (gz - centre[1]).abs() > COG_TOLERANCE_M) {
            return Err(Error::invalid(
                origin,
                "reference_point_m",
                format!(
                    "is [{}, {}] m, but AQWA's coefficients of structure {k} are about its COG, at (x, z) = ({}, {}) m in owc's axes{}; leave the field out to use it",
                    Number(gx),
                    Number(gz),
                    Number(centre[0]),
                    Number(centre[1]),
                    if mirrored { " (x mirrored: heading 180°)" } else { "" }
                ),
            ));
        }
        Ok(centre)
    }

    /// Refuses a DOF map that does not pick one structure's rigid modes (owc's surge, heave and
    /// pitch are one body's X, Z and RY) or a piston that is not another structure's Z (a lid
    /// body's heave, owc's absolute piston): AQWA has no generalized modes.
    pub fn check_modes(&self, origin: &Path, options: &ImportOptions) -> Result<()> {
        let mut hull: Option<(usize, Dof)> = None;
        for &(dof, mode) in &options.modes.entries {
            let (k, d) = structure_dof(mode);
            if k > self.centres_of_gravity_m.len() {
                continue; // refused by the DOF map, naming the modes the file has
            }
            let (wanted, what) = match dof {
                Dof::Surge => (1, "X"),
                Dof::Heave | Dof::Piston => (3, "Z"),
                Dof::Pitch => (5, "RY"),
            };
            if d != wanted {
                return Err(Error::invalid(
                    origin,
                    format!("modes.{dof}"),
                    format!(
                        "mode {mode} is structure {k}'s {}; owc's {dof} is a structure's {what} (mode {} of structure {k})",
                        dof_name(d),
                        (k - 1) * STRUCTURE_DOFS + wanted
                    ),
                ));
            }
            if dof == Dof::Piston {
                continue;
            }
            match hull {
                Some((h, other)) if h != k => {
                    return Err(Error::invalid(
                        origin,
                        format!("modes.{dof}"),
                        format!("mode {mode} belongs to structure {k}, {other} to structure {h}: owc's surge, heave and pitch are one structure's"),
                    ))
                }
                _ => hull = Some((k, dof)),
            }
        }
        if let (Some((h, _)), Some(&(_, piston))) = (hull, options.modes.entries.iter().find(|e| e.0 == Dof::Piston)) {
            let (k, _) = structure_dof(piston);
            if k == h {
                return Err(Error::invalid(
                    origin,
                    "modes.piston",
                    format!(
                        "mode {piston} is the heave of structure {k}, the hull's: the piston is another structure's Z (a lid over the water column)"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The phase of a complex excitation as AQWA prints it (degrees of lag after the crest at the
/// COG at (x_g, y_g)), for writers and tests: the inverse of the reading.
pub fn aqwa_phase_deg(x: Complex64, wavenumber_rad_m: f64, heading_deg: f64, cog_m: [f64; 2]) -> f64 {
    let beta = heading_deg.to_radians();
    let shift = wavenumber_rad_m * (cog_m[0] * beta.cos() + cog_m[1] * beta.sin());
    let lag = -x.arg() - shift;
    (lag + PI).rem_euclid(2.0 * PI).to_degrees() - 180.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One structure, two frequencies, headings 0 and 180°, COG at (1, 0, −0.5) m: every value
    /// recognizable.
    pub(crate) fn small_file() -> String {
        let block = |scale: f64| {
            let mut s = String::new();
            for i in 0..6 {
                let row: Vec<String> = (0..6)
                    .map(|j| {
                        let v = if i == j {
                            scale * (i + 1) as f64
                        } else if i + j == 4 {
                            0.1 * scale
                        } else {
                            0.0
                        };
                        format!("{v:12.4E}")
                    })
                    .collect();
                s.push_str(&row.join(""));
                s.push('\n');
            }
            s
        };
        let indexed = |prefix: &str, b: String| {
            let mut lines = b.lines();
            let mut out = format!("{prefix}{}\n", lines.next().unwrap_or(""));
            for l in lines {
                out.push_str(&format!("{:width$}{l}\n", "", width = prefix.len()));
            }
            out
        };
        let mut text = String::from(
            "* AQWA test file\n* LHFR\n*\n  1  2  2     0.00000   180.00000\n      0.5000000   1.0000000\n",
        );
        text.push_str("GENERAL\n  1              10.000    1025.000       9.807     0     0\n");
        text.push_str("COG\n  1               1.000       0.000      -0.500\n");
        text.push_str("MASS\n");
        text.push_str(&indexed("  1       ", block(100.0)));
        text.push_str("HYDSTIFFNESS\n");
        text.push_str(&indexed("  1       ", block(1000.0)));
        text.push_str("ADDEDMASS\n");
        text.push_str(&indexed("  1  1   1", block(10.0)));
        text.push_str(&indexed("  1  1   2", block(20.0)));
        text.push_str("DAMPING\n");
        text.push_str(&indexed("  1  1   1", block(1.0)));
        text.push_str(&indexed("  1  1   2", block(2.0)));
        text.push_str("ADDEDMASS_HF\n");
        text.push_str(&indexed("  1  1    ", block(5.0)));
        text.push_str("FORCERAO\n");
        for (j, f) in [(1, 1), (1, 2), (2, 1), (2, 2)] {
            text.push_str(&format!(
                "  1  {j}   {f}   1.0000E+02  0.0000E+00  2.0000E+02  0.0000E+00  3.0000E+02  0.0000E+00\n                  90.00        0.00      -45.00        0.00       10.00        0.00\n"
            ));
        }
        text.push_str("FARFIELD\n  1  1   1   3.6611E-03  5.5172E-10\n");
        text
    }

    #[test]
    fn a_small_file_reads_with_the_phase_and_cog_conversion() {
        let run = parse_aqwa(&small_file(), Path::new("t.AH1")).expect("valid");
        let t = &run.table;
        assert_eq!(t.modes, (1..=6).collect::<Vec<_>>());
        assert_eq!(t.omega_rad_s, vec![0.5, 1.0]);
        let a = |f: usize, i: usize, j: usize| t.added_mass[f][(i, j)].expect("entry");
        assert_eq!(a(0, 2, 2), 30.0);
        assert_eq!(a(1, 0, 4), 2.0);
        assert_eq!(t.radiation_damping[1][(4, 4)], Some(10.0));
        let c = t.hydrostatic_stiffness.as_ref().expect("C");
        assert_eq!(c[(2, 2)], 3000.0);
        let inf = t.added_mass_infinite_frequency.as_ref().expect("A∞");
        assert_eq!(inf[(5, 5)], Some(30.0));
        assert_eq!(t.metadata.water_depth_m, Some(10.0));
        // Heading 0, ω = 1: heave |X| = 200 with a 45° lead after AQWA's lag of −45°, then the
        // crest reaches the COG at x = 1 m a phase k·1 later.
        let k = wavenumber(1.0, 10.0, 9.807);
        let x = t.excitation[0].values[1][2].expect("X3");
        let want = Complex64::from_polar(200.0, 45f64.to_radians() - k);
        assert!((x - want).norm() < 1e-12, "{x} vs {want}");
        // Heading 180: the crest travels towards −x, so it reaches x = 1 m earlier.
        let x = t.excitation[1].values[1][2].expect("X3");
        let want = Complex64::from_polar(200.0, 45f64.to_radians() + k);
        assert!((x - want).norm() < 1e-12);
        assert!((aqwa_phase_deg(x, k, 180.0, [1.0, 0.0]) + 45.0).abs() < 1e-9);
        assert_eq!(run.centres_of_gravity_m, vec![[1.0, 0.0, -0.5]]);
    }

    #[test]
    fn bad_records_name_the_line_and_the_rule() {
        let text = small_file();
        let lines: Vec<&str> = text.lines().collect();
        let at = lines.iter().position(|l| l.starts_with("ADDEDMASS")).expect("section") + 2;
        let mut edited: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        edited[at] = format!("{} 1.0", edited[at]);
        let e = parse_aqwa(&edited.join("\n"), Path::new("t.AH1"))
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains(&format!("t.AH1: line {}", at + 1)) && e.contains("expected 6"),
            "{e}"
        );
        let e = parse_aqwa(&text.replace("  1  1   2", "  1  1   3"), Path::new("t.AH1"))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("frequency number") && e.contains("from 1 to 2"), "{e}");
        let e = parse_aqwa(&text.replace("HYDSTIFFNESS", "STIFFNESS"), Path::new("t.AH1"))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("no `HYDSTIFFNESS` section"), "{e}");
    }
}
