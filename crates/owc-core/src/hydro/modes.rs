//! Coefficients as a BEM program writes them: over the file's own numbered modes, at the file's
//! reference point and in the file's axes, but already in SI units and in owc's e^{+iωt}
//! convention. [`ModeTable::to_database`] picks owc's DOFs out of them ([`ModeMap`]), mirrors the
//! axes when the case says the waves come the other way, and moves the pitch reference point to
//! owc's (x, z) = (0, 0) (docs/HYDRO_FORMATS.md).
//!
//! The change of reference point is exact: a pitch θ about the file's point r = (x_r, z_r) moves a
//! point p by θ ŷ × (p − r) = θ (p_z − z_r, −(p_x − x_r)); the same motion written about the origin
//! is surge_r = surge_0 + z_r θ, heave_r = heave_0 − x_r θ, θ_r = θ_0, i.e. ξ_r = P ξ_0 with
//! P[surge, pitch] = z_r, P[heave, pitch] = −x_r. Forces transform by Pᵀ (virtual work), so
//! A_0 = Pᵀ A_r P, B_0 = Pᵀ B_r P, X_0 = Pᵀ X_r and C_0 = Pᵀ C_r P. (Written as T A Tᵀ with
//! T = Pᵀ: T[pitch, surge] = +z_r, T[pitch, heave] = −x_r.) For C the congruence is exact about a
//! floating equilibrium (weight = buoyancy, as owc's linear model assumes): the restoring
//! potential's Hessian at a stationary point transforms by Pᵀ C P even though finite rotations
//! about different points differ at second order, because those second-order terms multiply the
//! net force and moment, which vanish at equilibrium. No further hydrostatic correction remains.

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Number, Result};

/// Excitation for one wave heading (the direction the waves travel, degrees from +x).
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingExcitation {
    /// Heading β, degrees, in [0, 360).
    pub heading_deg: f64,
    /// X per frequency (over the modes of the table), per unit amplitude, e^{+iωt}, SI.
    pub values: Vec<Vec<Option<Complex64>>>,
}

/// Coefficients over a file's modes, in SI units and e^{+iωt}, before any DOF is chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeTable {
    /// Mode numbers of the file (WAMIT's 1–6 rigid-body and ≥ 7 generalized modes; Nemoh's
    /// column order), strictly increasing.
    pub modes: Vec<usize>,
    /// Frequencies ω, rad/s, strictly increasing (finite, > 0).
    pub omega_rad_s: Vec<f64>,
    /// Added mass per frequency, over `modes` (row force, column motion); `None` where the file
    /// has no entry.
    pub added_mass: Vec<DMatrix<Option<f64>>>,
    /// Radiation damping per frequency, like `added_mass`.
    pub radiation_damping: Vec<DMatrix<Option<f64>>>,
    /// Excitation per heading.
    pub excitation: Vec<HeadingExcitation>,
    /// Hydrostatic stiffness over `modes`, if the source has one.
    pub hydrostatic_stiffness: Option<DMatrix<f64>>,
    /// Added mass at ω = ∞ (WAMIT PER = 0), if the file has it.
    pub added_mass_infinite_frequency: Option<DMatrix<Option<f64>>>,
    /// Where the numbers came from (environment they were computed for, notes).
    pub metadata: TableMetadata,
    /// True when an absent off-diagonal entry of A, B means zero (WAMIT leaves out the pairs
    /// that vanish by symmetry); false when every entry must be present.
    pub absent_off_diagonal_is_zero: bool,
    /// The file the excitation was read from, named in messages about it (`None`: the origin
    /// given to [`ModeTable::to_database`]).
    pub excitation_file: Option<PathBuf>,
}

/// Which of a file's modes are owc's DOFs.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ModeMap {
    /// (owc DOF, file mode), any order; each DOF and each mode at most once.
    pub entries: Vec<(Dof, usize)>,
}

/// How a file's modes become owc's DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The DOF map.
    pub modes: ModeMap,
    /// Where the file's rotations are about, (x, z) in owc's axes, m (after any mirroring).
    pub reference_point_m: [f64; 2],
    /// The file's heading (degrees) whose waves travel towards owc's +x: 0 (file and owc axes
    /// agree) or 180 (owc's x is the file's −x: surge and pitch change sign).
    pub heading_deg: f64,
    /// Hydrostatic stiffness over the mapped DOFs (owc order, about owc's origin, SI, owc's
    /// absolute piston), replacing the file's.
    pub hydrostatic_stiffness: Option<DMatrix<f64>>,
    /// What the file's piston mode measures.
    pub piston_mode: PistonMode,
}

/// What a file's piston mode measures (docs/HYDRO_FORMATS.md, "Piston conventions").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PistonMode {
    /// The free surface's own vertical displacement, owc's piston ξw (owc's table and section
    /// solver, Capytaine's separate lid body of PHYSICS.md §10).
    Absolute,
    /// The lid's heave relative to the hull, as a WAMIT generalized mode or a Capytaine lid dof
    /// write it: the rigid modes move hull and lid together and ξ_lid,rel = ξw − (ξ3 − x_c ξ5),
    /// the hull's vertical motion at the lid centre x_c (PHYSICS.md §4's roof motion, §1's
    /// pitch sign) subtracted.
    RelativeToHull {
        /// x_c, the lid centre in owc's axes (after any mirroring), m.
        lid_centre_x_m: f64,
    },
}

impl PistonMode {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            PistonMode::Absolute => "absolute",
            PistonMode::RelativeToHull { .. } => "relative_to_hull",
        }
    }
}

/// What a file's hydrostatics say about its piston mode: with heave mode h and piston mode p,
/// an absolute piston has C_hp = 0, a lid relative to the hull C_hp = C_pp = ρ g S_lid (the rigid
/// heave lifts the lid, whose restoring force is then the lid's own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PistonEvidence {
    /// C_hp = 0 within [`PISTON_EVIDENCE_TOLERANCE`] of C_pp.
    Absolute {
        /// C_hp, N/m.
        heave_piston: f64,
        /// C_pp, N/m.
        piston_piston: f64,
    },
    /// C_hp = C_pp within [`PISTON_EVIDENCE_TOLERANCE`] of C_pp.
    RelativeToHull {
        /// C_hp, N/m.
        heave_piston: f64,
        /// C_pp, N/m.
        piston_piston: f64,
    },
    /// Neither: C_pp ≤ 0 or absent (a `.out` report holds the rigid modes only), no hydrostatics,
    /// or C_hp between the two (values in N/m where the file has them).
    Undetermined {
        /// C_hp and C_pp, N/m, when the file has hydrostatics.
        stiffness: Option<(f64, f64)>,
    },
}

/// Relative tolerance (of C_pp) of [`PistonEvidence`]: the files print C to 5–7 digits, and a
/// mesh's lid area differs from the hull opening's by far less than this.
pub const PISTON_EVIDENCE_TOLERANCE: f64 = 0.01;

/// The change of coordinates q = L ξ from owc's DOFs ξ (`dofs`, owc order, absolute piston) to
/// those of a file whose piston is `mode`: the identity, except for a lid relative to the hull
/// L[piston, heave] = −1 and L[piston, pitch] = +x_c (ξ_lid,rel = ξw − ξ3 + x_c ξ5). A DOF left
/// out of `dofs` is held fixed by the file's model too, so its column is dropped with it.
pub fn piston_coordinates(dofs: &[Dof], mode: PistonMode) -> DMatrix<f64> {
    let n = dofs.len();
    let mut l = DMatrix::identity(n, n);
    if let PistonMode::RelativeToHull { lid_centre_x_m } = mode {
        let position = |d: Dof| dofs.iter().position(|&e| e == d);
        if let Some(piston) = position(Dof::Piston) {
            if let Some(heave) = position(Dof::Heave) {
                l[(piston, heave)] = -1.0;
            }
            if let Some(pitch) = position(Dof::Pitch) {
                l[(piston, pitch)] = lid_centre_x_m;
            }
        }
    }
    l
}

/// The database in coordinates ξ with ξ_database = P ξ: A, B, C and A∞ by the congruence Pᵀ M P,
/// both excitations by Pᵀ X (virtual work: the generalized forces of the new coordinates).
pub fn change_of_coordinates(database: &HydroDatabase, p: &DMatrix<f64>) -> HydroDatabase {
    let congruence = |m: &DMatrix<f64>| p.transpose() * m * p;
    let pt = p.transpose().map(|v| Complex64::new(v, 0.0));
    let forces = |x: &Vec<DVector<Complex64>>| x.iter().map(|v| &pt * v).collect::<Vec<_>>();
    HydroDatabase {
        dofs: database.dofs.clone(),
        omega_rad_s: database.omega_rad_s.clone(),
        added_mass: database.added_mass.iter().map(congruence).collect(),
        radiation_damping: database.radiation_damping.iter().map(congruence).collect(),
        excitation: forces(&database.excitation),
        excitation_towards_negative_x: database.excitation_towards_negative_x.as_ref().map(forces),
        hydrostatic_stiffness: congruence(&database.hydrostatic_stiffness),
        added_mass_infinite_frequency: database.added_mass_infinite_frequency.as_ref().map(congruence),
        metadata: database.metadata.clone(),
    }
}

/// Angles within this many degrees are the same heading.
const HEADING_TOLERANCE_DEG: f64 = 1e-6;

/// A heading in [0, 360), degrees.
pub fn normalized_heading_deg(heading_deg: f64) -> f64 {
    let h = heading_deg.rem_euclid(360.0);
    if (360.0 - h).abs() < HEADING_TOLERANCE_DEG {
        0.0
    } else {
        h
    }
}

impl ModeTable {
    /// Index of a file mode.
    pub fn mode_index(&self, mode: usize) -> Option<usize> {
        self.modes.iter().position(|&m| m == mode)
    }

    /// The excitation of a heading, if the file has it.
    pub fn heading(&self, heading_deg: f64) -> Option<&HeadingExcitation> {
        let wanted = normalized_heading_deg(heading_deg);
        self.excitation.iter().find(|h| {
            let d = (h.heading_deg - wanted).abs();
            d < HEADING_TOLERANCE_DEG || (360.0 - d).abs() < HEADING_TOLERANCE_DEG
        })
    }

    /// What the file's hydrostatics say about its piston `piston_mode` given its heave
    /// `heave_mode` (see [`PistonEvidence`]).
    pub fn piston_evidence(&self, heave_mode: usize, piston_mode: usize) -> PistonEvidence {
        let (Some(c), Some(h), Some(p)) = (
            &self.hydrostatic_stiffness,
            self.mode_index(heave_mode),
            self.mode_index(piston_mode),
        ) else {
            return PistonEvidence::Undetermined { stiffness: None };
        };
        // The mean of C_hp and C_ph: the files may print them to different digits.
        let (heave_piston, piston_piston) = (0.5 * (c[(h, p)] + c[(p, h)]), c[(p, p)]);
        let stiffness = Some((heave_piston, piston_piston));
        if piston_piston.is_nan() || piston_piston <= 0.0 {
            return PistonEvidence::Undetermined { stiffness };
        }
        let tolerance = PISTON_EVIDENCE_TOLERANCE * piston_piston;
        if heave_piston.abs() <= tolerance {
            PistonEvidence::Absolute {
                heave_piston,
                piston_piston,
            }
        } else if (heave_piston - piston_piston).abs() <= tolerance {
            PistonEvidence::RelativeToHull {
                heave_piston,
                piston_piston,
            }
        } else {
            PistonEvidence::Undetermined { stiffness }
        }
    }

    /// owc's database: the mapped modes, mirrored, moved to owc's reference point and, for a lid
    /// relative to the hull, to owc's absolute piston. `origin` names the source in messages;
    /// the result is not yet [`HydroDatabase::check`]ed.
    pub fn to_database(&self, origin: &Path, options: &ImportOptions) -> Result<HydroDatabase> {
        let invalid = |field: &str, rule: String| Error::invalid(origin, field, rule);
        let excitation_origin = self.excitation_file.as_deref().unwrap_or(origin);
        let excitation_invalid = |field: &str, rule: String| Error::invalid(excitation_origin, field, rule);
        let modes_list = || self.modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ");
        let mut map = options.modes.entries.clone();
        map.sort();
        if map.is_empty() {
            return Err(invalid("modes", "the DOF map names no DOF".into()));
        }
        for pair in map.windows(2) {
            if pair[0].0 == pair[1].0 {
                return Err(invalid("modes", format!("{} is mapped twice", pair[0].0)));
            }
        }
        let mut index = Vec::with_capacity(map.len());
        for &(dof, mode) in &map {
            if map.iter().filter(|e| e.1 == mode).count() > 1 {
                return Err(invalid(
                    &format!("modes.{dof}"),
                    format!("mode {mode} is mapped to more than one DOF"),
                ));
            }
            index.push(self.mode_index(mode).ok_or_else(|| {
                invalid(
                    &format!("modes.{dof}"),
                    format!("the file has no mode {mode}; its modes are {}", modes_list()),
                )
            })?);
        }
        let dofs: Vec<Dof> = map.iter().map(|e| e.0).collect();
        let n = dofs.len();
        let position = |d: Dof| dofs.iter().position(|&e| e == d);

        // ξ_file = S ξ_mirrored (S = diag(±1)), ξ_mirrored = T ξ_0: P = S T.
        let heading = normalized_heading_deg(options.heading_deg);
        let mirrored = if heading.abs() < HEADING_TOLERANCE_DEG {
            false
        } else if (heading - 180.0).abs() < HEADING_TOLERANCE_DEG {
            true
        } else {
            return Err(invalid(
                "heading_deg",
                format!(
                    "must be 0 (waves towards the file's +x are owc's) or 180 (towards the file's −x), got {}",
                    Number(options.heading_deg)
                ),
            ));
        };
        let mut p = DMatrix::<f64>::identity(n, n);
        let [x_r, z_r] = options.reference_point_m;
        if !(x_r.is_finite() && z_r.is_finite()) {
            return Err(invalid(
                "reference_point_m",
                "must be two finite numbers [x, z] in m".into(),
            ));
        }
        let moved = x_r != 0.0 || z_r != 0.0;
        if x_r != 0.0 || z_r != 0.0 {
            if let Some(pitch) = position(Dof::Pitch) {
                for (dof, shift, coordinate) in [(Dof::Surge, z_r, "z"), (Dof::Heave, -x_r, "x")] {
                    if shift == 0.0 {
                        continue;
                    }
                    let Some(row) = position(dof) else {
                        return Err(invalid(
                            "reference_point_m",
                            format!(
                                "pitch is about a point with {coordinate} = {} m; moving it to owc's reference point (0, 0) needs {dof}, which the DOF map leaves out",
                                Number(if coordinate == "z" { z_r } else { x_r })
                            ),
                        ));
                    };
                    p[(row, pitch)] = shift;
                }
            }
        }
        if mirrored {
            for d in [Dof::Surge, Dof::Pitch] {
                if let Some(i) = position(d) {
                    p.row_mut(i).neg_mut();
                }
            }
        }
        // The lid's coordinate is relative to the hull's motion at the lid, which the rigid
        // change above leaves as it is: ξ_file = P L ξ_owc (L acts in owc's axes).
        if let PistonMode::RelativeToHull { lid_centre_x_m } = options.piston_mode {
            if !lid_centre_x_m.is_finite() {
                return Err(invalid(
                    "lid_centre_x_m",
                    format!("must be a finite x in m, got {}", Number(lid_centre_x_m)),
                ));
            }
            if let (Some(piston), None) = (position(Dof::Piston), &options.hydrostatic_stiffness) {
                let c = self
                    .hydrostatic_stiffness
                    .as_ref()
                    .map_or(0.0, |c| c[(index[piston], index[piston])]);
                if c.is_nan() || c <= 0.0 {
                    return Err(invalid(
                        "piston_mode",
                        format!(
                            "a lid relative to the hull needs the lid's own hydrostatic stiffness C({m}, {m}) = ρ g S_lid, and the file gives {}: give the run's hydrostatics file or `hydrodynamics.hydrostatic_stiffness` (owc's absolute piston)",
                            Number::significant(c, 4),
                            m = map[piston].1
                        ),
                    ));
                }
            }
            p *= piston_coordinates(&dofs, options.piston_mode);
        }
        let congruence = |m: &DMatrix<f64>| p.transpose() * m * &p;

        let pick = |m: &DMatrix<Option<f64>>, what: &str, omega: Option<f64>| -> Result<DMatrix<f64>> {
            let mut out = DMatrix::zeros(n, n);
            for (a, &ia) in index.iter().enumerate() {
                for (b, &ib) in index.iter().enumerate() {
                    out[(a, b)] = match m[(ia, ib)] {
                        Some(v) => v,
                        None if a != b && self.absent_off_diagonal_is_zero => 0.0,
                        None => {
                            return Err(invalid(
                                what,
                                format!(
                                    "no entry for modes ({}, {}){}",
                                    map[a].1,
                                    map[b].1,
                                    omega
                                        .map(|w| format!(
                                            " at ω = {} rad/s (period {} s)",
                                            Number::significant(w, 6),
                                            Number::significant(2.0 * std::f64::consts::PI / w, 6)
                                        ))
                                        .unwrap_or_default()
                                ),
                            ))
                        }
                    };
                }
            }
            Ok(out)
        };
        let mut added_mass = Vec::with_capacity(self.omega_rad_s.len());
        let mut radiation_damping = Vec::with_capacity(self.omega_rad_s.len());
        for (k, &w) in self.omega_rad_s.iter().enumerate() {
            added_mass.push(congruence(&pick(&self.added_mass[k], "added_mass", Some(w))?));
            radiation_damping.push(congruence(&pick(
                &self.radiation_damping[k],
                "radiation_damping",
                Some(w),
            )?));
        }
        let headings = || {
            self.excitation
                .iter()
                .map(|h| format!("{}°", Number(h.heading_deg)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let vector = |h: &HeadingExcitation| -> Result<Vec<DVector<Complex64>>> {
            let pt = p.transpose().map(|v| Complex64::new(v, 0.0));
            self.omega_rad_s
                .iter()
                .enumerate()
                .map(|(k, &w)| {
                    let mut x = DVector::zeros(n);
                    for (a, &ia) in index.iter().enumerate() {
                        x[a] = h.values[k][ia].ok_or_else(|| {
                            excitation_invalid(
                                "excitation",
                                format!(
                                    "no entry for mode {} at heading {}° and ω = {} rad/s (period {} s)",
                                    map[a].1,
                                    Number(h.heading_deg),
                                    Number::significant(w, 6),
                                    Number::significant(2.0 * std::f64::consts::PI / w, 6)
                                ),
                            )
                        })?;
                    }
                    Ok(&pt * x)
                })
                .collect()
        };
        let towards_positive_x = self.heading(heading).ok_or_else(|| {
            excitation_invalid(
                "heading_deg",
                format!(
                    "the file has no excitation for heading {}°; its headings are {}",
                    Number(heading),
                    if self.excitation.is_empty() {
                        "none".into()
                    } else {
                        headings()
                    }
                ),
            )
        })?;
        let excitation = vector(towards_positive_x)?;
        let excitation_towards_negative_x = self.heading(heading + 180.0).map(vector).transpose()?;
        let hydrostatic_stiffness = match (&options.hydrostatic_stiffness, &self.hydrostatic_stiffness) {
            (Some(c), _) => {
                if c.nrows() != n || c.ncols() != n {
                    return Err(invalid(
                        "hydrostatic_stiffness",
                        format!("must be {n}×{n} over the mapped DOFs, got {}×{}", c.nrows(), c.ncols()),
                    ));
                }
                c.clone()
            }
            (None, Some(c)) => congruence(&DMatrix::from_fn(n, n, |a, b| c[(index[a], index[b])])),
            (None, None) => return Err(invalid(
                "hydrostatic_stiffness",
                "the source holds no hydrostatics: give its hydrostatics file or `hydrodynamics.hydrostatic_stiffness`"
                    .into(),
            )),
        };
        let added_mass_infinite_frequency = self
            .added_mass_infinite_frequency
            .as_ref()
            .map(|a| pick(a, "added_mass_infinite_frequency", None).map(|m| congruence(&m)))
            .transpose()?;
        // Moving the reference point multiplies entries by x_r, z_r and their squares: each
        // result is checked where it is computed, so that a far point is named, not a NaN.
        let sane = |m: &DMatrix<f64>| {
            m.iter()
                .all(|v| v.is_finite() && v.abs() <= MAXIMUM_COEFFICIENT_MAGNITUDE)
        };
        let sane_vector = |x: &DVector<Complex64>| {
            x.iter()
                .all(|v| v.norm().is_finite() && v.norm() <= MAXIMUM_COEFFICIENT_MAGNITUDE)
        };
        let all_sane = added_mass.iter().chain(&radiation_damping).all(sane)
            && sane(&hydrostatic_stiffness)
            && added_mass_infinite_frequency.iter().all(sane)
            && excitation
                .iter()
                .chain(excitation_towards_negative_x.iter().flatten())
                .all(sane_vector);
        if !all_sane {
            let rule = format!(
                "the coefficients moved from the files' reference point ({}, {}) m to owc's (0, 0) exceed {} in magnitude (SI): the point lies too far from the body",
                Number(x_r),
                Number(z_r),
                Number(MAXIMUM_COEFFICIENT_MAGNITUDE)
            );
            return Err(if moved {
                invalid("reference_point_m", rule)
            } else {
                invalid(
                    "coefficients",
                    "exceed the largest magnitude accepted once mirrored".into(),
                )
            });
        }
        Ok(HydroDatabase {
            dofs,
            omega_rad_s: self.omega_rad_s.clone(),
            added_mass,
            radiation_damping,
            excitation,
            excitation_towards_negative_x,
            hydrostatic_stiffness,
            added_mass_infinite_frequency,
            metadata: self.metadata.clone(),
        })
    }
}

/// Parses a number as Fortran writes it: `1.5E+03`, `1.5D+03`, `1.5d3`, and the exponent without
/// its letter that Fortran writes for three-digit exponents (`1.5-100`). Finite values only.
pub fn parse_fortran_number(text: &str) -> Option<f64> {
    let value = match text.parse::<f64>() {
        Ok(v) => v,
        Err(_) => {
            let replaced: String = text
                .chars()
                .map(|c| if c == 'D' || c == 'd' { 'E' } else { c })
                .collect();
            match replaced.parse::<f64>() {
                Ok(v) => v,
                Err(_) => {
                    // 1.234-100: a sign after a digit, no exponent letter.
                    let bytes = replaced.as_bytes();
                    let split = (1..bytes.len())
                        .find(|&i| (bytes[i] == b'-' || bytes[i] == b'+') && bytes[i - 1].is_ascii_digit())?;
                    if replaced.contains(['E', 'e']) {
                        return None;
                    }
                    format!("{}E{}", &replaced[..split], &replaced[split..]).parse().ok()?
                }
            }
        }
    };
    // `inf`, `nan` and overflowing literals are refused like any other non-number.
    value.is_finite().then_some(value)
}

/// The physical lines of a text file: 1-based number and the line without its end (`\n` or
/// `\r\n`); a UTF-8 byte-order mark at the start is dropped.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.split('\n')
        .map(|line| line.strip_suffix('\r').unwrap_or(line))
        .enumerate()
        .map(|(k, line)| (k + 1, line))
}

/// A parse error on a line of a file.
pub(crate) fn line_error(origin: &Path, line: usize, message: String) -> Error {
    Error::Parse {
        file: origin.to_path_buf(),
        message: format!("line {line}: {message}"),
    }
}

/// Text from a file as messages quote it: at most 40 characters.
pub(crate) fn excerpt(text: &str) -> String {
    const LIMIT: usize = 40;
    match text.char_indices().nth(LIMIT) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text.to_string(),
    }
}

/// True when the first whitespace-separated field of a line is a number (a data row).
pub(crate) fn starts_with_number(line: &str) -> bool {
    line.split_whitespace()
        .next()
        .is_some_and(|f| parse_fortran_number(f).is_some())
}

/// A number field of a row, or an error naming the line and the column.
pub(crate) fn number_field(origin: &Path, line: usize, fields: &[&str], column: usize, name: &str) -> Result<f64> {
    let text = fields[column];
    parse_fortran_number(text).ok_or_else(|| {
        line_error(
            origin,
            line,
            format!(
                "column {} ({name}): `{}` is not a finite number",
                column + 1,
                excerpt(text)
            ),
        )
    })
}

/// Largest |value| of a coefficient accepted once in SI units (kg, kg·m², N·s/m, N/m, N, N·m,
/// …): 1e7 times what a floating body 10 km long would give (ρ L⁵ ≈ 1e23 kg·m²). A larger value
/// is a corrupt or misread number, not hydrodynamics, and its squares and products would leave
/// the solvers' arithmetic.
pub const MAXIMUM_COEFFICIENT_MAGNITUDE: f64 = 1e30;

/// A coefficient read on `line` of `origin` (`what` names it: the column and the modes), in SI:
/// refused when not finite or beyond [`MAXIMUM_COEFFICIENT_MAGNITUDE`]; `scaled_by` says what
/// the file's number was multiplied by, if anything.
pub(crate) fn sane_coefficient(origin: &Path, line: usize, what: &str, value: f64, scaled_by: &str) -> Result<f64> {
    if value.is_finite() && value.abs() <= MAXIMUM_COEFFICIENT_MAGNITUDE {
        return Ok(value);
    }
    Err(line_error(
        origin,
        line,
        format!(
            "{what} = {} in SI units{scaled_by} exceeds {} in magnitude: not a coefficient of a floating body (a corrupt or misread value)",
            Number::significant(value, 6),
            Number(MAXIMUM_COEFFICIENT_MAGNITUDE)
        ),
    ))
}

/// Most modes a file may declare (six rigid modes and generalized modes for 100 bodies).
pub const MAXIMUM_MODES: usize = 600;
/// Most matrix entries (modes² × frequencies) a file may ask for before anything is allocated.
pub const MAXIMUM_ENTRIES: usize = 20_000_000;

/// A mode-number field (an integer ≥ 1 and ≤ [`MAXIMUM_MODES`]).
pub(crate) fn mode_field(origin: &Path, line: usize, fields: &[&str], column: usize, name: &str) -> Result<usize> {
    let text = fields[column];
    let mode = text
        .parse::<usize>()
        .ok()
        .or_else(|| {
            parse_fortran_number(text)
                .filter(|v| v.fract() == 0.0 && *v >= 1.0 && *v <= MAXIMUM_MODES as f64)
                .map(|v| v as usize)
        })
        .filter(|&m| (1..=MAXIMUM_MODES).contains(&m));
    mode.ok_or_else(|| {
        line_error(
            origin,
            line,
            format!(
                "column {} ({name}): `{}` is not a mode number (a whole number from 1 to {MAXIMUM_MODES})",
                column + 1,
                excerpt(text)
            ),
        )
    })
}

/// Refuses a table of `modes` modes at `frequencies` frequencies that would need more than
/// [`MAXIMUM_ENTRIES`] matrix entries.
pub(crate) fn check_size(origin: &Path, modes: usize, frequencies: usize) -> Result<()> {
    if modes > MAXIMUM_MODES || modes.saturating_mul(modes).saturating_mul(frequencies.max(1)) > MAXIMUM_ENTRIES {
        return Err(Error::invalid(
            origin,
            "modes",
            format!("{modes} modes at {frequencies} frequencies would need more than {MAXIMUM_ENTRIES} matrix entries"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_numbers() {
        assert_eq!(parse_fortran_number("1.0D+03"), Some(1000.0));
        assert_eq!(parse_fortran_number("-2.5d-1"), Some(-0.25));
        assert_eq!(parse_fortran_number("1.5-100"), Some(1.5e-100));
        assert_eq!(parse_fortran_number("3.0E+00"), Some(3.0));
        assert_eq!(parse_fortran_number("nan"), None);
        assert_eq!(parse_fortran_number("1e999"), None);
        assert_eq!(parse_fortran_number("abc"), None);
        assert_eq!(parse_fortran_number("1-2-3"), None);
    }

    fn table_with_pitch_coupling() -> ModeTable {
        // Three rigid modes (1 surge, 3 heave, 5 pitch) and a piston (7), one frequency.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                10.0, 0.5, 2.0, 0.1, 0.5, 20.0, 1.0, 3.0, 2.0, 1.0, 5.0, 0.2, 0.1, 3.0, 0.2, 8.0,
            ],
        );
        let x = vec![
            Complex64::new(1.0, 0.5),
            Complex64::new(2.0, -0.3),
            Complex64::new(0.7, 0.1),
            Complex64::new(1.5, 0.2),
        ];
        ModeTable {
            modes: vec![1, 3, 5, 7],
            omega_rad_s: vec![2.0],
            added_mass: vec![a.map(Some)],
            radiation_damping: vec![(a.clone() * 0.5).map(Some)],
            excitation: vec![HeadingExcitation {
                heading_deg: 0.0,
                values: vec![x.into_iter().map(Some).collect()],
            }],
            hydrostatic_stiffness: Some(DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, 100.0, 30.0, 50.0]))),
            added_mass_infinite_frequency: None,
            metadata: TableMetadata::default(),
            absent_off_diagonal_is_zero: false,
            excitation_file: None,
        }
    }

    fn options(reference_point_m: [f64; 2], heading_deg: f64) -> ImportOptions {
        ImportOptions {
            modes: ModeMap {
                entries: vec![(Dof::Surge, 1), (Dof::Heave, 3), (Dof::Pitch, 5), (Dof::Piston, 7)],
            },
            reference_point_m,
            heading_deg,
            hydrostatic_stiffness: None,
            piston_mode: PistonMode::Absolute,
        }
    }

    /// A table over modes 1, 3, 5, 7 holding `database` (owc order surge, heave, pitch, piston).
    fn table_of(database: &HydroDatabase) -> ModeTable {
        ModeTable {
            modes: vec![1, 3, 5, 7],
            omega_rad_s: database.omega_rad_s.clone(),
            added_mass: database.added_mass.iter().map(|m| m.map(Some)).collect(),
            radiation_damping: database.radiation_damping.iter().map(|m| m.map(Some)).collect(),
            excitation: vec![HeadingExcitation {
                heading_deg: 0.0,
                values: database
                    .excitation
                    .iter()
                    .map(|x| x.iter().map(|v| Some(*v)).collect())
                    .collect(),
            }],
            hydrostatic_stiffness: Some(database.hydrostatic_stiffness.clone()),
            added_mass_infinite_frequency: database.added_mass_infinite_frequency.as_ref().map(|m| m.map(Some)),
            metadata: TableMetadata::default(),
            absent_off_diagonal_is_zero: false,
            excitation_file: None,
        }
    }

    /// An absolute database: the hull's waterplane k_a, the lid's k_l = ρ g S_lid, coupled A, B.
    fn absolute_database(k_a: f64, k_l: f64) -> HydroDatabase {
        let table = table_with_pitch_coupling();
        let a = table.added_mass[0].map(|v| v.expect("test data"));
        let x = DVector::from_iterator(4, table.excitation[0].values[0].iter().map(|v| v.expect("test data")));
        HydroDatabase {
            dofs: Dof::ALL.to_vec(),
            omega_rad_s: vec![2.0],
            added_mass: vec![a.clone()],
            radiation_damping: vec![&a * 0.5],
            excitation: vec![x],
            excitation_towards_negative_x: None,
            hydrostatic_stiffness: DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, k_a, 30.0, k_l])),
            added_mass_infinite_frequency: Some(&a * 0.8),
            metadata: TableMetadata::default(),
        }
    }

    /// The lid relative to the hull, written from the absolute piston by the inverse change
    /// (ξw = ξ_lid,rel + ξ3 − x_c ξ5), has WAMIT's hydrostatics (C33 the full disc, C37 = C77 =
    /// ρ g S_lid, C57 = −x_c ρ g S_lid) and the hull's own heave force X3 − X7; reading it as
    /// relative gives the absolute database back, A∞ included.
    #[test]
    fn a_lid_relative_to_the_hull_becomes_the_absolute_piston() {
        let (k_a, k_l, x_c) = (100.0, 50.0, 0.3);
        let absolute = absolute_database(k_a, k_l);
        let mode = PistonMode::RelativeToHull { lid_centre_x_m: x_c };
        let l = piston_coordinates(&absolute.dofs, mode);
        let relative = change_of_coordinates(&absolute, &l.clone().try_inverse().expect("invertible"));
        let c = &relative.hydrostatic_stiffness;
        assert!((c[(1, 1)] - (k_a + k_l)).abs() < 1e-12);
        assert!((c[(1, 3)] - k_l).abs() < 1e-12 && (c[(3, 1)] - k_l).abs() < 1e-12);
        assert!((c[(3, 3)] - k_l).abs() < 1e-12);
        assert!((c[(2, 3)] + x_c * k_l).abs() < 1e-12);
        let (xa, xr) = (&absolute.excitation[0], &relative.excitation[0]);
        assert!((xa[1] - (xr[1] - xr[3])).norm() < 1e-12);
        assert!((xa[2] - (xr[2] + x_c * xr[3])).norm() < 1e-12);
        assert!((xa[3] - xr[3]).norm() < 1e-15);

        let table = table_of(&relative);
        assert!(matches!(
            table.piston_evidence(3, 7),
            PistonEvidence::RelativeToHull { .. }
        ));
        assert!(matches!(
            table_of(&absolute).piston_evidence(3, 7),
            PistonEvidence::Absolute { .. }
        ));
        let mut o = options([0.0, 0.0], 0.0);
        o.piston_mode = mode;
        let back = table.to_database(Path::new("t"), &o).expect("test data");
        let close = |a: &DMatrix<f64>, b: &DMatrix<f64>| (a - b).norm() <= 1e-12 * b.norm();
        assert!(close(&back.added_mass[0], &absolute.added_mass[0]));
        assert!(close(&back.radiation_damping[0], &absolute.radiation_damping[0]));
        assert!(close(&back.hydrostatic_stiffness, &absolute.hydrostatic_stiffness));
        assert!(close(
            back.added_mass_infinite_frequency.as_ref().expect("A∞"),
            absolute.added_mass_infinite_frequency.as_ref().expect("A∞")
        ));
        assert!((&back.excitation[0] - &absolute.excitation[0]).norm() < 1e-12);
        // Read as absolute, the hull keeps the lid's waterplane and the piston a coupling.
        let misread = table
            .to_database(Path::new("t"), &options([0.0, 0.0], 0.0))
            .expect("test data");
        assert!((misread.hydrostatic_stiffness[(1, 3)] - k_l).abs() < 1e-12);
    }

    /// The lid change composes with the reference point and the mirroring: a relative file about
    /// (x_r, z_r) with waves from the other side reads back to the absolute database.
    #[test]
    fn the_lid_change_composes_with_the_reference_point_and_the_mirror() {
        let absolute = absolute_database(100.0, 50.0);
        let mode = PistonMode::RelativeToHull { lid_centre_x_m: -0.2 };
        let mut o = options([0.3, -0.1], 180.0);
        o.piston_mode = mode;
        // The file's coordinates: the rigid change P of `to_database` after the lid's L.
        let mut p = DMatrix::<f64>::identity(4, 4);
        p[(0, 2)] = -0.1;
        p[(1, 2)] = -0.3;
        for i in [0, 2] {
            p.row_mut(i).neg_mut();
        }
        let p = p * piston_coordinates(&absolute.dofs, mode);
        let file = change_of_coordinates(&absolute, &p.try_inverse().expect("invertible"));
        let mut table = table_of(&file);
        table.excitation[0].heading_deg = 180.0;
        let back = table.to_database(Path::new("t"), &o).expect("test data");
        assert!((&back.added_mass[0] - &absolute.added_mass[0]).norm() < 1e-12);
        assert!((&back.hydrostatic_stiffness - &absolute.hydrostatic_stiffness).norm() < 1e-10);
        assert!((&back.excitation[0] - &absolute.excitation[0]).norm() < 1e-12);
    }

    /// A relative lid without its own stiffness (a `.out` report's hydrostatics cover the rigid
    /// modes only) is refused rather than given a piston with no restoring force.
    #[test]
    fn a_relative_lid_without_its_stiffness_is_refused() {
        let mut table = table_with_pitch_coupling();
        if let Some(c) = table.hydrostatic_stiffness.as_mut() {
            c[(3, 3)] = 0.0;
        }
        assert!(matches!(
            table.piston_evidence(3, 7),
            PistonEvidence::Undetermined { stiffness: Some(_) }
        ));
        let mut o = options([0.0, 0.0], 0.0);
        o.piston_mode = PistonMode::RelativeToHull { lid_centre_x_m: 0.0 };
        let e = table
            .to_database(Path::new("f.out"), &o)
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains("f.out") && e.contains("piston_mode") && e.contains("C(7, 7)"),
            "{e}"
        );
    }

    /// The pitch-row moment about the origin is the moment about r plus r × F: M_0 = M_r +
    /// z_r F_x − x_r F_z (the y component of r × F with r = (x_r, z_r)).
    #[test]
    fn moving_the_reference_point_adds_the_lever_arm_of_the_force() {
        let table = table_with_pitch_coupling();
        let (x_r, z_r) = (0.3, -0.2);
        let moved = table
            .to_database(Path::new("t"), &options([x_r, z_r], 0.0))
            .expect("test data");
        let x = &table.excitation[0].values[0];
        let (fx, fz, m) = (
            x[0].expect("test data"),
            x[1].expect("test data"),
            x[2].expect("test data"),
        );
        let expected = m + fx * z_r - fz * x_r;
        assert!((moved.excitation[0][2] - expected).norm() < 1e-14);
        // The forces themselves do not change.
        assert!((moved.excitation[0][0] - fx).norm() < 1e-15);
        // A symmetric matrix stays symmetric, and moving back restores it.
        let a = &moved.added_mass[0];
        assert!((a - a.transpose()).norm() < 1e-12);
        let mut back_table = table.clone();
        back_table.added_mass = vec![a.map(Some)];
        back_table.radiation_damping = vec![moved.radiation_damping[0].map(Some)];
        back_table.excitation[0].values = vec![moved.excitation[0].iter().map(|v| Some(*v)).collect()];
        back_table.hydrostatic_stiffness = Some(moved.hydrostatic_stiffness.clone());
        let back = back_table
            .to_database(Path::new("t"), &options([-x_r, -z_r], 0.0))
            .expect("test data");
        let original = table.added_mass[0].map(|v| v.expect("test data"));
        assert!((&back.added_mass[0] - original).norm() < 1e-12);
    }

    /// Mirroring twice is the identity, and heave and piston keep their sign.
    #[test]
    fn heading_180_mirrors_surge_and_pitch() {
        let mut table = table_with_pitch_coupling();
        let x0 = table.excitation[0].values[0].clone();
        table.excitation.push(HeadingExcitation {
            heading_deg: 180.0,
            values: vec![x0.iter().map(|v| v.map(|c| c * 2.0)).collect()],
        });
        let mirrored = table
            .to_database(Path::new("t"), &options([0.0, 0.0], 180.0))
            .expect("test data");
        let x180 = &mirrored.excitation[0];
        assert_eq!(x180[0], -x0[0].expect("test data") * 2.0);
        assert_eq!(x180[1], x0[1].expect("test data") * 2.0);
        assert_eq!(x180[2], -x0[2].expect("test data") * 2.0);
        assert_eq!(x180[3], x0[3].expect("test data") * 2.0);
        let negative = mirrored.excitation_towards_negative_x.expect("test data");
        assert_eq!(negative[0][0], -x0[0].expect("test data"));
        let a = &mirrored.added_mass[0];
        assert_eq!(a[(0, 2)], 2.0); // (−1)(−1)
        assert_eq!(a[(0, 1)], -0.5);
        assert_eq!(a[(2, 3)], -0.2);
    }

    #[test]
    fn a_map_naming_a_missing_mode_is_refused() {
        let table = table_with_pitch_coupling();
        let mut o = options([0.0, 0.0], 0.0);
        o.modes.entries[3] = (Dof::Piston, 9);
        let e = table
            .to_database(Path::new("f.1"), &o)
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains("modes.piston") && e.contains("no mode 9") && e.contains("1, 3, 5, 7"),
            "{e}"
        );
        let mut o = options([0.1, 0.0], 0.0);
        o.modes.entries.retain(|e| e.0 != Dof::Heave);
        let e = table
            .to_database(Path::new("f.1"), &o)
            .expect_err("refused")
            .to_string();
        assert!(e.contains("needs heave"), "{e}");
    }
}
