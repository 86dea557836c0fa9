//! ANSYS AQWA-LINE's listing, the `.LIS` file, read into the same [`AqwaRun`] as the `.AH1`
//! database (docs/HYDRO_FORMATS.md, "AQWA .AH1 and .LIS").
//!
//! The listing is a report in pages (a line holding `1` alone, Fortran's form feed, starts
//! each); owc reads the pages it needs by their titles (letters spaced out in the file: the
//! comparison ignores blanks and `*`), in the layout of AQWA 2020 R1:
//!
//! | page | what owc reads | printed to |
//! |---|---|---|
//! | deck 1/2 echo | `WATER DEPTH . . = h`, `DENSITY OF WATER . . = ρ`, `ACCELERATION DUE TO GRAVITY . . = g` | 4, 3, 3 decimals |
//! | `WAVE FREQUENCIES/PERIODS AND DIRECTIONS` | the frequency table (`structure number ω …`, then `number ω …`) and the directions (`structure β₁ β₂ …`) | ω 5 decimals (rad/s), β 2 (degrees) |
//! | `HYDROSTATIC PROPERTIES IN THE FREE FLOATING POSITION`, `FOR STRUCTURE k` | `STRUCTURE C.O.G. GX= x GY= y GZ= z`; `MESH BASED DISPLACEMENT = V` (a note) | 4 decimals (m) |
//! | `HYDRODYNAMIC PARAMETERS FOR STRUCTURE k` | `STIFFNESS MATRIX`; after `WAVE PERIOD = T WAVE FREQUENCY = ω`: `ADDED  MASS`, `DAMPING` (rows `X`, `Y`, `Z`, `RX`, `RY`, `RZ` of six numbers, about the COG); `FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY` (`T ω β` then the amplitude and phase of X … RZ; β only on a heading's first row) | 5 significant digits; forces 3 significant (or 4 decimals), phases 0.01° |
//! | `HYDRODYNAMIC PARAMETERS AT LOW & HIGH FREQUENCIES`, `FOR STRUCTURE k` | `ADDED MASS` at `WAVE FREQUENCY = 100.0000(RAD/S)` as A∞ (LHFR option) | 5 significant digits |
//!
//! Without the combined force table, the `DIFFRACTION FORCES-…` and `FROUDE KRYLOV FORCES-…`
//! tables of the same page kind are added. Between structures, a block titled `ADDED MASS …` or
//! `DAMPING …` naming structures `STR#m … STR#k` holds structure m's forces due to structure k's
//! motions (one `STR#k` alone: the forces on the page's structure), the layout BEMRosetta's
//! reader expects; owc has no multi-structure listing of a real run to check it against.
//! The conventions are the `.AH1`'s ([`super::aqwa`]): coefficients about each structure's COG,
//! phases a lag after the crest at the COG, converted by the same code.

use std::path::Path;

use super::aqwa::{
    build_run, crest_to_origin, merge_headings, AqwaRun, Block, General, HeadingSet, ListedExcitation, RunParts,
    MAXIMUM_HEADINGS, MAXIMUM_STRUCTURES, STRUCTURE_DOFS,
};
use super::modes::{check_size, excerpt, line_error, numbered_lines, parse_fortran_number, sane_coefficient};
use crate::error::{Error, Number, Result};
use crate::waves::wavenumber;

/// Reads the run from `file` as [`super::aqwa::run_file`] chose it: a `.LIS` with the listing
/// reader, anything else as an `.AH1` ([`super::aqwa::read_aqwa`]).
pub fn read_run(file: &Path) -> Result<AqwaRun> {
    if super::aqwa::is_listing(file) {
        read_aqwa_listing(file)
    } else {
        super::aqwa::read_aqwa(file)
    }
}

/// Reads a `.LIS` file (see the module documentation).
pub fn read_aqwa_listing(path: &Path) -> Result<AqwaRun> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    parse_aqwa_listing(&String::from_utf8_lossy(&bytes), path)
}

/// A line of the file: its number, its text, and the text without blanks and `*` (how titles
/// with spaced-out letters are recognized).
struct Line<'a> {
    number: usize,
    text: &'a str,
    squeezed: String,
}

/// What a page is, from its title.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Waves,
    Hydrostatic(usize),
    Hydrodynamic(usize),
    LowHigh(usize),
    Other,
}

/// The DOF labels of a matrix's rows.
const LABELS: [&str; 6] = ["X", "Y", "Z", "RX", "RY", "RZ"];

/// The force tables a page may hold.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ForceTable {
    Total,
    Diffraction,
    FroudeKrylov,
}

impl ForceTable {
    fn title(self) -> &'static str {
        match self {
            ForceTable::Total => "FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY",
            ForceTable::Diffraction => "DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY",
            ForceTable::FroudeKrylov => "FROUDE KRYLOV FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY",
        }
    }

    fn of(squeezed: &str) -> Option<Self> {
        [ForceTable::Total, ForceTable::Diffraction, ForceTable::FroudeKrylov]
            .into_iter()
            .find(|t| squeezed == squeeze(t.title()))
    }
}

/// `text` without blanks and `*`.
fn squeeze(text: &str) -> String {
    text.chars().filter(|c| !c.is_whitespace() && *c != '*').collect()
}

/// The whole number that `squeezed` holds right after `prefix`, if it does.
fn number_after(squeezed: &str, prefix: &str) -> Option<usize> {
    let rest = squeezed.strip_prefix(prefix)?;
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// The structure a `FOR STRUCTURE k` line names.
fn structure_line(line: &Line<'_>) -> Option<usize> {
    number_after(&line.squeezed, "FORSTRUCTURE")
}

/// A number after the last `=` of a line (up to a `(`: `100.0000(RAD/S)`).
fn value_after_equals(origin: &Path, line: &Line<'_>, what: &str) -> Result<f64> {
    let rest = line.text.rsplit('=').next().unwrap_or("");
    value_token(origin, line.number, rest, what)
}

/// The first number in `text`, which may run on into a `(`.
fn value_token(origin: &Path, line: usize, text: &str, what: &str) -> Result<f64> {
    let token = text.split_whitespace().next().unwrap_or("");
    let token = token.split('(').next().unwrap_or("");
    parse_fortran_number(token).ok_or_else(|| {
        line_error(
            origin,
            line,
            format!("{what}: `{}` is not a finite number", excerpt(token)),
        )
    })
}

/// A token that is a whole number (no decimal point).
fn whole_token(token: &str) -> Option<usize> {
    if token.chars().all(|c| c.is_ascii_digit()) {
        token.parse().ok()
    } else {
        None
    }
}

/// Half a unit in the last decimal a number is printed with (`0.253` → 5e-4).
fn half_unit(token: &str) -> f64 {
    let decimals = token
        .split('.')
        .nth(1)
        .map_or(0, |d| d.chars().take_while(char::is_ascii_digit).count());
    0.5 * 10f64.powi(-(decimals as i32))
}

/// Every number of a line, if all its fields are numbers.
fn numbers(text: &str) -> Option<Vec<(f64, &str)>> {
    text.split_whitespace()
        .map(|t| parse_fortran_number(t).map(|v| (v, t)))
        .collect()
}

/// Parses the text of a `.LIS` file; `origin` names it in messages.
pub fn parse_aqwa_listing(text: &str, origin: &Path) -> Result<AqwaRun> {
    let mut pages: Vec<(Kind, Vec<Line<'_>>)> = vec![(Kind::Other, Vec::new())];
    for (number, content) in numbered_lines(text) {
        if content.trim_end() == "1" {
            pages.push((Kind::Other, Vec::new()));
            continue;
        }
        let line = Line {
            number,
            text: content,
            squeezed: squeeze(content),
        };
        if let Some((kind, lines)) = pages.last_mut() {
            if *kind == Kind::Other && lines.iter().all(|l| l.squeezed.is_empty()) && !line.squeezed.is_empty() {
                *kind = page_kind(&line.squeezed);
            }
            lines.push(line);
        }
    }
    // Pages whose structure is on a later `FOR STRUCTURE k` line.
    for (kind, lines) in &mut pages {
        if let Kind::Hydrostatic(0) | Kind::LowHigh(0) = kind {
            let k = lines.iter().find_map(structure_line).unwrap_or(0);
            *kind = match kind {
                Kind::Hydrostatic(_) => Kind::Hydrostatic(k),
                _ => Kind::LowHigh(k),
            };
        }
    }
    let mut reader = Listing::new(origin);
    for (kind, lines) in &pages {
        reader.environment(lines)?;
        match *kind {
            Kind::Waves => reader.waves(lines)?,
            Kind::Hydrostatic(k) => reader.hydrostatics(k, lines)?,
            _ => {}
        }
    }
    reader.settle()?;
    // The structures are those with hydrodynamic pages.
    for (kind, lines) in &pages {
        if let Kind::Hydrodynamic(k) = *kind {
            let k = reader.structure(lines.first().map_or(1, |l| l.number), k)?;
            reader.grow(k)?;
        }
    }
    for (kind, lines) in &pages {
        match *kind {
            Kind::Hydrodynamic(k) => reader.hydrodynamics(k, lines)?,
            Kind::LowHigh(k) => reader.low_high(k, lines)?,
            _ => {}
        }
    }
    reader.finish()
}

/// The kind of a page from the squeezed first line of its title.
fn page_kind(squeezed: &str) -> Kind {
    if squeezed.starts_with("WAVEFREQUENCIES/PERIODSANDDIRECTIONS") {
        Kind::Waves
    } else if squeezed.starts_with("HYDROSTATICPROPERTIESINTHEFREEFLOATINGPOSITION") {
        Kind::Hydrostatic(0)
    } else if squeezed.starts_with("HYDRODYNAMICPARAMETERSATLOW&HIGHFREQUENCIES") {
        Kind::LowHigh(0)
    } else if let Some(k) = number_after(squeezed, "HYDRODYNAMICPARAMETERSFORSTRUCTURE") {
        Kind::Hydrodynamic(k)
    } else {
        Kind::Other
    }
}

/// One structure's force rows of a table: per (listed heading, frequency) the six amplitudes
/// and six phases (as many as the file holds rows).
type ForceRows = std::collections::HashMap<(usize, usize), [f64; 12]>;

/// Where a force table stands: the heading its rows are of and the next frequency.
#[derive(Clone, Copy)]
struct TableCursor {
    heading: usize,
    frequency: usize,
}

/// What the listing has told so far.
struct Listing<'a> {
    origin: &'a Path,
    depth: Option<(usize, f64)>,
    density: Option<(usize, f64)>,
    gravity: Option<(usize, f64)>,
    /// Per structure (1-based index − 1) its frequencies and the line of the table.
    frequencies: Vec<Vec<f64>>,
    frequency_line: usize,
    /// Per structure its listed directions, degrees.
    directions: Vec<Vec<f64>>,
    direction_line: usize,
    centres: Vec<Option<[f64; 3]>>,
    volumes: Vec<Option<f64>>,
    // Settled by `settle`.
    omega: Vec<f64>,
    headings: Option<HeadingSet>,
    listed_deg: Vec<f64>,
    structures: usize,
    // The tables.
    stiffness: Vec<Option<(usize, Vec<f64>)>>,
    added_mass: Vec<Vec<Block>>,
    damping: Vec<Vec<Block>>,
    infinite: Option<Vec<Block>>,
    low_frequency: bool,
    /// Per table kind and structure the rows read, and the line the first table started on.
    forces: Vec<(ForceTable, usize, ForceRows)>,
    force_line: usize,
    /// Per (table, structure) where its rows stand (a heading may run on to the next page).
    cursors: std::collections::HashMap<(usize, usize), TableCursor>,
}

impl<'a> Listing<'a> {
    fn new(origin: &'a Path) -> Self {
        Listing {
            origin,
            depth: None,
            density: None,
            gravity: None,
            frequencies: Vec::new(),
            frequency_line: 0,
            directions: Vec::new(),
            direction_line: 0,
            centres: Vec::new(),
            volumes: Vec::new(),
            omega: Vec::new(),
            headings: None,
            listed_deg: Vec::new(),
            structures: 0,
            stiffness: Vec::new(),
            added_mass: Vec::new(),
            damping: Vec::new(),
            infinite: None,
            low_frequency: false,
            forces: Vec::new(),
            force_line: 0,
            cursors: std::collections::HashMap::new(),
        }
    }

    fn error(&self, line: usize, message: String) -> Error {
        line_error(self.origin, line, message)
    }

    /// A structure number from a title, within the limits.
    fn structure(&self, line: usize, k: usize) -> Result<usize> {
        if (1..=MAXIMUM_STRUCTURES).contains(&k) {
            Ok(k)
        } else {
            Err(self.error(
                line,
                format!("structure {k}: a listing's structures are numbered 1 to {MAXIMUM_STRUCTURES}"),
            ))
        }
    }

    /// Depth, density and gravity from the echo of the input (first occurrence of each).
    fn environment(&mut self, lines: &[Line<'_>]) -> Result<()> {
        for line in lines {
            let slot = if line.squeezed.starts_with("WATERDEPTH") {
                &mut self.depth
            } else if line.squeezed.starts_with("DENSITYOFWATER") {
                &mut self.density
            } else if line.squeezed.starts_with("ACCELERATIONDUETOGRAVITY") {
                &mut self.gravity
            } else {
                continue;
            };
            if slot.is_none() && line.text.contains('=') {
                let value = value_after_equals(self.origin, line, line.text.split('.').next().unwrap_or("").trim())?;
                *slot = Some((line.number, value));
            }
        }
        Ok(())
    }

    /// The frequency table and the directions.
    fn waves(&mut self, lines: &[Line<'_>]) -> Result<()> {
        let frequency_table = lines
            .iter()
            .any(|l| l.squeezed.starts_with("STRUCTUREFREQUENCYFREQUENCYPERIOD"));
        let direction_table = lines.iter().any(|l| l.squeezed.starts_with("STRUCTUREDIRECTIONS"));
        let mut structure = 0;
        for line in lines {
            let tokens: Vec<&str> = line.text.split_whitespace().collect();
            if tokens.is_empty() || parse_fortran_number(tokens[0]).is_none() {
                continue;
            }
            if frequency_table {
                // `k number ω …` on a structure's first row, `number ω …` after.
                let (number, omega) = match (whole_token(tokens[0]), tokens.get(1).and_then(|t| whole_token(t))) {
                    (Some(k), Some(f)) => {
                        structure = self.structure(line.number, k)?;
                        (f, tokens.get(2))
                    }
                    (Some(f), None) => (f, tokens.get(1)),
                    _ => {
                        return Err(self.error(
                            line.number,
                            format!(
                                "a row of the frequency table starts `structure number ω` or `number ω`, got `{}`",
                                excerpt(line.text.trim())
                            ),
                        ))
                    }
                };
                if structure == 0 {
                    return Err(self.error(
                        line.number,
                        "the frequency table's first row names no structure (`structure number ω …`)".into(),
                    ));
                }
                let omega = value_token(
                    self.origin,
                    line.number,
                    omega.copied().unwrap_or(""),
                    "the frequency (rad/s)",
                )?;
                if self.frequencies.len() < structure {
                    self.frequencies.resize(structure, Vec::new());
                }
                let origin = self.origin;
                let list = &mut self.frequencies[structure - 1];
                if number != list.len() + 1 {
                    return Err(line_error(
                        origin,
                        line.number,
                        format!(
                            "frequency number {number} of structure {structure} where {} was due",
                            list.len() + 1
                        ),
                    ));
                }
                if omega <= 0.0 || list.last().is_some_and(|&last| omega <= last) {
                    return Err(line_error(
                        origin,
                        line.number,
                        format!(
                            "frequency {number} = {} rad/s: the frequencies must be > 0 and increasing",
                            Number(omega)
                        ),
                    ));
                }
                if list.len() >= super::modes::MAXIMUM_ENTRIES {
                    return Err(line_error(origin, line.number, "too many frequencies".into()));
                }
                list.push(omega);
                if self.frequency_line == 0 {
                    self.frequency_line = line.number;
                }
            } else if direction_table {
                let mut values = &tokens[..];
                if let Some(k) = whole_token(tokens[0]) {
                    structure = self.structure(line.number, k)?;
                    values = &tokens[1..];
                }
                if structure == 0 {
                    return Err(self.error(
                        line.number,
                        "the direction table's first row names no structure (`structure β₁ β₂ …`)".into(),
                    ));
                }
                if self.directions.len() < structure {
                    self.directions.resize(structure, Vec::new());
                }
                for token in values {
                    let beta = value_token(self.origin, line.number, token, "a wave direction (degrees)")?;
                    if beta.abs() > 360.0 {
                        return Err(self.error(line.number, format!("wave direction {}°: beyond ±360°", Number(beta))));
                    }
                    if self.directions[structure - 1].len() >= MAXIMUM_HEADINGS {
                        return Err(self.error(line.number, format!("more than {MAXIMUM_HEADINGS} directions")));
                    }
                    self.directions[structure - 1].push(beta);
                }
                if self.direction_line == 0 {
                    self.direction_line = line.number;
                }
            }
        }
        Ok(())
    }

    /// A structure's COG and displacement.
    fn hydrostatics(&mut self, k: usize, lines: &[Line<'_>]) -> Result<()> {
        let at = lines.first().map_or(1, |l| l.number);
        let k = self.structure(at, k)?;
        if self.centres.len() < k {
            self.centres.resize(k, None);
            self.volumes.resize(k, None);
        }
        for line in lines {
            if line.squeezed.starts_with("STRUCTUREC.O.G.") && self.centres[k - 1].is_none() {
                let parts: Vec<&str> = line.text.split('=').skip(1).collect();
                if parts.len() != 3 {
                    return Err(self.error(
                        line.number,
                        format!(
                            "the C.O.G. line of structure {k} holds `GX= x GY= y GZ= z`, got `{}`",
                            excerpt(line.text.trim())
                        ),
                    ));
                }
                let mut c = [0.0; 3];
                for (i, part) in parts.iter().enumerate() {
                    c[i] = value_token(self.origin, line.number, part, &format!("G{} (m)", ["X", "Y", "Z"][i]))?;
                    if c[i].abs() > 1e6 {
                        return Err(self.error(line.number, format!("COG coordinate {} m beyond 1e6 m", Number(c[i]))));
                    }
                }
                self.centres[k - 1] = Some(c);
            } else if line.squeezed.starts_with("MESHBASEDDISPLACEMENT") && self.volumes[k - 1].is_none() {
                self.volumes[k - 1] = Some(value_after_equals(
                    self.origin,
                    line,
                    "the mesh based displacement (m³)",
                )?);
            }
        }
        Ok(())
    }

    /// Checks the environment, frequencies and directions and sizes the tables.
    fn settle(&mut self) -> Result<()> {
        let missing = |what: &str| Error::Parse {
            file: self.origin.to_path_buf(),
            message: format!("no {what}: an AQWA-LINE listing (.LIS) prints it in the echo of its input decks"),
        };
        let (_, depth) = self.depth.ok_or_else(|| missing("`WATER DEPTH . . . = h`"))?;
        let (_, density) = self.density.ok_or_else(|| missing("`DENSITY OF WATER . . . = ρ`"))?;
        let (line, gravity) = self
            .gravity
            .ok_or_else(|| missing("`ACCELERATION DUE TO GRAVITY . . . = g`"))?;
        let sane = depth > 0.0 && depth <= 1e6 && (100.0..=1e4).contains(&density) && (1.0..=30.0).contains(&gravity);
        if !sane {
            return Err(self.error(
                line,
                format!(
                    "depth {} m, density {} and gravity {} are not an SI run (depth in (0, 1e6] m, kg/m³ in [100, 1e4], m/s² in [1, 30]): owc reads AQWA runs in m, kg, s",
                    Number(depth),
                    Number(density),
                    Number(gravity)
                ),
            ));
        }
        let table = |what: &str| {
            Error::Parse {
            file: self.origin.to_path_buf(),
            message: format!(
                "no {what}: an AQWA-LINE listing prints it on its `W A V E   F R E Q U E N C I E S / P E R I O D S   A N D   D I R E C T I O N S` pages"
            ),
        }
        };
        let omega = self
            .frequencies
            .first()
            .cloned()
            .filter(|f| !f.is_empty())
            .ok_or_else(|| table("frequency table"))?;
        let listed = self
            .directions
            .first()
            .cloned()
            .filter(|d| !d.is_empty())
            .ok_or_else(|| table("direction table"))?;
        if self.frequencies.iter().any(|f| !f.is_empty() && *f != omega) {
            return Err(self.error(
                self.frequency_line,
                "the structures list other frequencies than structure 1: one AQWA-LINE run has one set".into(),
            ));
        }
        if self.directions.iter().any(|d| !d.is_empty() && *d != listed) {
            return Err(self.error(
                self.direction_line,
                "the structures list other directions than structure 1: one AQWA-LINE run has one set".into(),
            ));
        }
        self.headings = Some(HeadingSet::new(&listed));
        self.listed_deg = listed;
        self.omega = omega;
        Ok(())
    }

    /// The frequency (index) a `WAVE FREQUENCY = ω` prints, within its printed digits.
    fn frequency_index(&self, line: usize, printed: f64, token: &str) -> Result<usize> {
        // The frequency table prints five decimals: half a unit of each.
        let tolerance = half_unit(token) + 0.5e-5 + 1e-9;
        let (f, distance) =
            self.omega
                .iter()
                .map(|&w| (w - printed).abs())
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |best, (f, d)| if d < best.1 { (f, d) } else { best },
                );
        if distance > tolerance {
            return Err(self.error(
                line,
                format!(
                    "wave frequency {} rad/s is none of the frequency table's ({} to {} rad/s) to the {} rad/s it is printed to",
                    Number(printed),
                    Number(self.omega[0]),
                    Number(self.omega[self.omega.len() - 1]),
                    Number(half_unit(token))
                ),
            ));
        }
        Ok(f)
    }

    /// Grows the per-structure tables to `k` structures.
    fn grow(&mut self, k: usize) -> Result<()> {
        if k > self.structures {
            check_size(self.origin, k * STRUCTURE_DOFS, self.omega.len())?;
            let entries = (k * STRUCTURE_DOFS)
                .saturating_mul(self.omega.len())
                .saturating_mul(self.listed_deg.len());
            if entries > super::modes::MAXIMUM_ENTRIES {
                return Err(Error::invalid(
                    self.origin,
                    "forces",
                    format!(
                        "{} modes at {} frequencies and {} directions would need more than {} entries",
                        k * STRUCTURE_DOFS,
                        self.omega.len(),
                        self.listed_deg.len(),
                        super::modes::MAXIMUM_ENTRIES
                    ),
                ));
            }
            let n = k * k;
            let regrow = |blocks: &mut Vec<Vec<Block>>, old: usize, count: usize| {
                for frequency in blocks.iter_mut() {
                    let mut grown = vec![None; n];
                    for m in 0..old {
                        for j in 0..old {
                            grown[m * k + j] = frequency[m * old + j].take();
                        }
                    }
                    *frequency = grown;
                }
                blocks.resize(count, vec![None; n]);
            };
            let old = self.structures;
            let nw = self.omega.len();
            regrow(&mut self.added_mass, old, nw);
            regrow(&mut self.damping, old, nw);
            if let Some(infinite) = self.infinite.take() {
                let mut one = vec![infinite];
                regrow(&mut one, old, 1);
                self.infinite = one.pop();
            }
            self.stiffness.resize(k, None);
            self.structures = k;
        }
        Ok(())
    }

    /// The six labelled rows of a matrix after line index `start` of a page: its first line
    /// and the 36 numbers (row-major), and the index after it.
    fn matrix(&self, lines: &[Line<'_>], start: usize, what: &str) -> Result<(usize, Vec<f64>, usize)> {
        let mut values = Vec::with_capacity(36);
        let mut first = 0;
        let mut i = start;
        while values.len() < 36 {
            let Some(line) = lines.get(i) else {
                let at = lines.last().map_or(1, |l| l.number);
                return Err(self.error(
                    at,
                    format!(
                        "the {what} matrix ends with the page after {} of its six rows (`X`, `Y`, `Z`, `RX`, `RY`, `RZ`, six numbers each)",
                        values.len() / 6
                    ),
                ));
            };
            i += 1;
            let tokens: Vec<&str> = line.text.split_whitespace().collect();
            let is_header = tokens.iter().all(|t| LABELS.contains(t)) || line.squeezed.chars().all(|c| c == '-');
            if tokens.is_empty() || is_header {
                continue;
            }
            let label = LABELS[values.len() / 6];
            if tokens[0] != label || tokens.len() != 7 {
                return Err(self.error(
                    line.number,
                    format!(
                        "expected the {label} row of the {what} matrix (`{label}` and six numbers), got `{}`",
                        excerpt(line.text.trim())
                    ),
                ));
            }
            if first == 0 {
                first = line.number;
            }
            for (j, token) in tokens[1..].iter().enumerate() {
                let v = value_token(self.origin, line.number, token, what)?;
                sane_coefficient(
                    self.origin,
                    line.number,
                    &format!("{what}({label}, {})", LABELS[j]),
                    v,
                    "",
                )?;
                values.push(v);
            }
        }
        Ok((first, values, i))
    }

    /// The (m, k) structures of a coupling block's title (`… STR#m … STR#k`, or `STR#k` alone
    /// for the forces on the page's structure `page`), else (page, page).
    fn block_structures(&mut self, line: &Line<'_>, page: usize) -> Result<(usize, usize)> {
        let numbers: Vec<usize> = line
            .squeezed
            .split("STR#")
            .skip(1)
            .filter_map(|rest| number_after(rest, ""))
            .collect();
        let (m, k) = match numbers[..] {
            [] => (page, page),
            [k] => (page, k),
            [m, k, ..] => (m, k),
        };
        for s in [m, k] {
            if !(1..=self.structures).contains(&s) {
                return Err(self.error(
                    line.number,
                    format!(
                        "the block names structure {s}: the listing has HYDRODYNAMIC PARAMETERS pages for structures 1 to {}",
                        self.structures
                    ),
                ));
            }
        }
        Ok((m, k))
    }

    /// A `HYDRODYNAMIC PARAMETERS FOR STRUCTURE k` page.
    fn hydrodynamics(&mut self, k: usize, lines: &[Line<'_>]) -> Result<()> {
        let at = lines.first().map_or(1, |l| l.number);
        let k = self.structure(at, k)?;
        self.grow(k)?;
        let mut frequency: Option<usize> = None;
        let mut i = 0;
        while i < lines.len() {
            let line = &lines[i];
            let s = line.squeezed.as_str();
            i += 1;
            if s == "STIFFNESSMATRIX" {
                let (first, values, next) = self.matrix(lines, i, "STIFFNESS")?;
                if self.stiffness[k - 1].is_some() {
                    return Err(self.error(line.number, format!("a second STIFFNESS MATRIX for structure {k}")));
                }
                self.stiffness[k - 1] = Some((first, values));
                i = next;
            } else if s.starts_with("WAVEPERIOD=") && s.contains("WAVEFREQUENCY=") {
                let text = line.text.rsplit('=').next().unwrap_or("");
                let token = text.split_whitespace().next().unwrap_or("");
                let printed = value_token(self.origin, line.number, token, "the wave frequency (rad/s)")?;
                frequency = Some(self.frequency_index(line.number, printed, token)?);
            } else if let Some(name) = radiation_title(s) {
                let Some(f) = frequency else {
                    return Err(self.error(
                        line.number,
                        format!("a {name} matrix before any `WAVE PERIOD = … WAVE FREQUENCY = …` line on the pages of structure {k}"),
                    ));
                };
                let (m, j) = self.block_structures(line, k)?;
                let (first, values, next) = self.matrix(lines, i, name)?;
                let ns = self.structures;
                let table = if name == "ADDED MASS" {
                    &mut self.added_mass
                } else {
                    &mut self.damping
                };
                let slot = &mut table[f][(m - 1) * ns + (j - 1)];
                if slot.is_some() {
                    return Err(self.error(
                        line.number,
                        format!(
                            "the {name} block of structures ({m}, {j}) at frequency {} ({} rad/s) appears twice",
                            f + 1,
                            Number(self.omega[f])
                        ),
                    ));
                }
                *slot = Some((first, values));
                i = next;
            } else if let Some(table) = ForceTable::of(s) {
                i = self.force_rows(k, table, lines, i)?;
            }
        }
        Ok(())
    }

    /// The rows of a force table from line index `start` to the end of the page.
    fn force_rows(&mut self, k: usize, table: ForceTable, lines: &[Line<'_>], start: usize) -> Result<usize> {
        let nw = self.omega.len();
        if self.force_line == 0 {
            self.force_line = lines.get(start.saturating_sub(1)).map_or(1, |l| l.number);
        }
        let position = match self.forces.iter().position(|(t, s, _)| *t == table && *s == k) {
            Some(p) => p,
            None => {
                self.forces.push((table, k, ForceRows::new()));
                self.forces.len() - 1
            }
        };
        // A heading's rows may run on from the previous page: its cursor is kept per table.
        let mut cursor = self.cursors.get(&(table as usize, k)).copied();
        let mut i = start;
        while i < lines.len() {
            let line = &lines[i];
            i += 1;
            let Some(values) = numbers(line.text) else {
                continue;
            };
            if values.is_empty() {
                continue;
            }
            let with_direction = match values.len() {
                15 => true,
                14 => false,
                n => {
                    return Err(self.error(
                        line.number,
                        format!(
                            "{n} numbers on a row of the {} table: a row is `period ω direction` then the amplitude and phase of X, Y, Z, RX, RY, RZ (15 numbers; 14 without the direction, which only a heading's first row prints)",
                            table.title()
                        ),
                    ))
                }
            };
            let (omega, omega_token) = values[1];
            let data = &values[if with_direction { 3 } else { 2 }..];
            let next = if with_direction {
                let beta = values[2].0;
                let heading = self
                    .listed_deg
                    .iter()
                    .position(|&d| (d - beta).abs() <= 0.006)
                    .ok_or_else(|| {
                        self.error(
                            line.number,
                            format!(
                                "direction {}° is not one of the run's ({}°)",
                                Number(beta),
                                self.listed_deg
                                    .iter()
                                    .map(|d| Number(*d).to_string())
                                    .collect::<Vec<_>>()
                                    .join("°, ")
                            ),
                        )
                    })?;
                TableCursor { heading, frequency: 0 }
            } else {
                match cursor {
                    Some(c) => TableCursor {
                        heading: c.heading,
                        frequency: c.frequency + 1,
                    },
                    None => {
                        return Err(self.error(
                            line.number,
                            format!(
                                "a row of the {} table without a direction before any heading's first row",
                                table.title()
                            ),
                        ))
                    }
                }
            };
            if next.frequency >= nw {
                return Err(self.error(
                    line.number,
                    format!(
                        "more rows than the run's {nw} frequencies for direction {}° in the {} table",
                        Number(self.listed_deg[next.heading]),
                        table.title()
                    ),
                ));
            }
            let expected = self.omega[next.frequency];
            if (omega - expected).abs() > half_unit(omega_token) + 0.5e-5 + 1e-9 {
                return Err(self.error(
                    line.number,
                    format!(
                        "row for ω = {} rad/s where frequency {} ({} rad/s) was due: the {} table lists the frequencies in order",
                        Number(omega),
                        next.frequency + 1,
                        Number(expected),
                        table.title()
                    ),
                ));
            }
            let mut record = [0.0; 12];
            for d in 0..STRUCTURE_DOFS {
                let (amplitude, phase) = (data[2 * d].0, data[2 * d + 1].0);
                if amplitude < 0.0 {
                    return Err(self.error(
                        line.number,
                        format!(
                            "amplitude of {} is {}, an amplitude is ≥ 0",
                            LABELS[d],
                            Number(amplitude)
                        ),
                    ));
                }
                sane_coefficient(
                    self.origin,
                    line.number,
                    &format!("|X| of {}", LABELS[d]),
                    amplitude,
                    "",
                )?;
                if phase.abs() > 720.0 {
                    return Err(self.error(
                        line.number,
                        format!(
                            "phase of {} is {}°, beyond ±720° (AQWA prints degrees in ±180°)",
                            LABELS[d],
                            Number(phase)
                        ),
                    ));
                }
                record[2 * d] = amplitude;
                record[2 * d + 1] = phase;
            }
            let rows = &mut self.forces[position].2;
            if rows.contains_key(&(next.heading, next.frequency)) {
                return Err(self.error(
                    line.number,
                    format!(
                        "direction {}°, frequency {} appears twice in the {} table of structure {k}",
                        Number(self.listed_deg[next.heading]),
                        next.frequency + 1,
                        table.title()
                    ),
                ));
            }
            rows.insert((next.heading, next.frequency), record);
            cursor = Some(next);
        }
        if let Some(c) = cursor {
            self.cursors.insert((table as usize, k), c);
        }
        Ok(i)
    }

    /// A `HYDRODYNAMIC PARAMETERS AT LOW & HIGH FREQUENCIES` page: A at ω = 100 rad/s as A∞.
    fn low_high(&mut self, k: usize, lines: &[Line<'_>]) -> Result<()> {
        let at = lines.first().map_or(1, |l| l.number);
        let k = self.structure(at, k)?;
        if k > self.structures {
            return Err(self.error(
                at,
                format!(
                    "low and high frequency parameters of structure {k}, which has no HYDRODYNAMIC PARAMETERS pages"
                ),
            ));
        }
        let mut high: Option<bool> = None;
        let mut i = 0;
        while i < lines.len() {
            let line = &lines[i];
            i += 1;
            let s = line.squeezed.as_str();
            if s.starts_with("WAVEFREQUENCY=") {
                let text = line.text.split('=').nth(1).unwrap_or("");
                let w = value_token(self.origin, line.number, text, "the wave frequency (rad/s)")?;
                high = Some(w > 10.0 * self.omega[self.omega.len() - 1].max(1.0) || w >= 99.0);
            } else if radiation_title(s) == Some("ADDED MASS") {
                let Some(is_high) = high else {
                    return Err(self.error(
                        line.number,
                        "an ADDED MASS matrix before any `WAVE FREQUENCY = …` line".into(),
                    ));
                };
                if !is_high {
                    self.low_frequency = true;
                    continue;
                }
                let (m, j) = self.block_structures(line, k)?;
                let (first, values, next) = self.matrix(lines, i, "ADDED MASS (high frequency)")?;
                let ns = self.structures;
                let blocks = self.infinite.get_or_insert_with(|| vec![None; ns * ns]);
                let slot = &mut blocks[(m - 1) * ns + (j - 1)];
                if slot.is_some() {
                    return Err(self.error(
                        line.number,
                        format!("the high-frequency ADDED MASS block of structures ({m}, {j}) appears twice"),
                    ));
                }
                *slot = Some((first, values));
                i = next;
            }
        }
        Ok(())
    }

    /// The run from what was read.
    fn finish(self) -> Result<AqwaRun> {
        let ns = self.structures;
        if ns == 0 {
            return Err(Error::Parse {
                file: self.origin.to_path_buf(),
                message: "no `H Y D R O D Y N A M I C   P A R A M E T E R S   F O R   S T R U C T U R E` page: not an AQWA-LINE listing of a diffraction run".into(),
            });
        }
        let missing_page = |k: usize, what: &str, page: &str| Error::Parse {
            file: self.origin.to_path_buf(),
            message: format!("no {what} for structure {k}: the listing prints it on its `{page}` pages"),
        };
        let mut centres = Vec::with_capacity(ns);
        let mut stiffness = Vec::with_capacity(ns);
        for k in 1..=ns {
            centres.push(self.centres.get(k - 1).copied().flatten().ok_or_else(|| {
                missing_page(
                    k,
                    "`STRUCTURE C.O.G. GX= … GY= … GZ= …`",
                    "HYDROSTATIC PROPERTIES IN THE FREE FLOATING POSITION",
                )
            })?);
            stiffness.push(
                self.stiffness[k - 1]
                    .clone()
                    .map(|(_, v)| v)
                    .ok_or_else(|| missing_page(k, "STIFFNESS MATRIX", "HYDRODYNAMIC PARAMETERS FOR STRUCTURE"))?,
            );
        }
        let general = General {
            water_depth_m: self.depth.map_or(0.0, |d| d.1),
            density_kg_m3: self.density.map_or(0.0, |d| d.1),
            gravity_m_s2: self.gravity.map_or(0.0, |d| d.1),
        };
        let headings = self
            .headings
            .clone()
            .unwrap_or_else(|| HeadingSet::new(&self.listed_deg));
        let nw = self.omega.len();
        let n = ns * STRUCTURE_DOFS;
        let wavenumbers: Vec<f64> = self
            .omega
            .iter()
            .map(|&w| wavenumber(w, general.water_depth_m, general.gravity_m_s2))
            .collect();
        let mut values: ListedExcitation = vec![vec![vec![None; n]; nw]; self.listed_deg.len()];
        let mut split_used = false;
        for k in 1..=ns {
            let rows = |table: ForceTable| {
                self.forces
                    .iter()
                    .find(|(t, s, _)| *t == table && *s == k)
                    .map(|f| &f.2)
            };
            let tables: Vec<&ForceRows> = match (
                rows(ForceTable::Total),
                rows(ForceTable::Diffraction),
                rows(ForceTable::FroudeKrylov),
            ) {
                (Some(total), _, _) => vec![total],
                (None, Some(d), Some(fk)) => {
                    split_used = true;
                    vec![d, fk]
                }
                _ => {
                    return Err(missing_page(
                        k,
                        "`FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY` table (nor both the DIFFRACTION and the FROUDE KRYLOV ones)",
                        "HYDRODYNAMIC PARAMETERS FOR STRUCTURE",
                    ))
                }
            };
            let c = centres[k - 1];
            for (j, heading) in values.iter_mut().enumerate() {
                for (f, row) in heading.iter_mut().enumerate() {
                    for d in 0..STRUCTURE_DOFS {
                        let mut sum = Some(num_complex::Complex64::new(0.0, 0.0));
                        for table in &tables {
                            sum = match (sum, table.get(&(j, f))) {
                                (Some(s), Some(r)) => Some(
                                    s + crest_to_origin(
                                        r[2 * d],
                                        r[2 * d + 1],
                                        wavenumbers[f],
                                        headings.heading_deg(j),
                                        c,
                                    ),
                                ),
                                _ => None,
                            };
                        }
                        row[(k - 1) * STRUCTURE_DOFS + d] = sum;
                    }
                }
            }
        }
        let (excitation, duplicate) = merge_headings(
            self.origin,
            ForceTable::Total.title(),
            &headings,
            &self.omega,
            self.force_line.max(1),
            values,
        )?;
        let mut extra_notes = vec![(
            "aqwa_listing".to_string(),
            "read from AQWA's listing (.LIS), not its database (.AH1): A, B, C and A∞ as printed (five significant digits, as the .AH1), ω to five decimals, the COG to four decimals (m), the forces to the listing's three significant digits (four decimals where it prints fixed point) and phases to 0.01°".to_string(),
        )];
        if split_used {
            extra_notes.push((
                "aqwa_forces".to_string(),
                "the listing has no FROUDE KRYLOV + DIFFRACTION table: its DIFFRACTION and FROUDE KRYLOV forces are added".to_string(),
            ));
        }
        build_run(
            self.origin,
            RunParts {
                omega_rad_s: self.omega,
                general,
                centres,
                stiffness,
                added_mass: (self.added_mass, "ADDED MASS"),
                damping: (self.damping, "DAMPING"),
                infinite: self.infinite.map(|blocks| (blocks, "ADDED MASS at 100 rad/s")),
                excitation,
                duplicate: headings.duplicate_heading_deg.zip(duplicate),
                mass: None,
                volume: if self.volumes.len() >= ns && self.volumes[..ns].iter().all(Option::is_some) {
                    Some(self.volumes[..ns].iter().map(|v| v.unwrap_or_default()).collect())
                } else {
                    None
                },
                infinite_note: "the listing's ADDED MASS at ω = 100 rad/s (LHFR option), taken as A∞",
                no_infinite_note: "none: the listing has no HYDRODYNAMIC PARAMETERS AT LOW & HIGH FREQUENCIES (AQWA prints them with the LHFR option)",
                zero_frequency_note: self
                    .low_frequency
                    .then_some("the listing's ADDED MASS at ω ≈ 0.002 rad/s not kept: owc's table has no A(0)"),
                extra_notes,
            },
        )
    }
}

/// `ADDED MASS` or `DAMPING` when a squeezed line is the title of a matrix (not of a
/// `…-VARIATION WITH …` summary table).
fn radiation_title(squeezed: &str) -> Option<&'static str> {
    if squeezed.contains("VARIATION") {
        return None;
    }
    let coupling = squeezed.contains("STR#");
    if squeezed == "ADDEDMASS" || (coupling && squeezed.starts_with("ADDEDMASS")) {
        Some("ADDED MASS")
    } else if squeezed == "DAMPING" || (coupling && squeezed.starts_with("DAMPING")) {
        Some("DAMPING")
    } else {
        None
    }
}
