//! Capytaine's NetCDF export (`capytaine.export_dataset(path, dataset)`, or
//! `separate_complex_values(dataset).to_netcdf(path)`; Capytaine 2.x and 3.x; NetCDF3 or
//! NetCDF4) read into a [`ModeTable`], and owc's database written as such a dataset
//! (docs/HYDRO_FORMATS.md).
//!
//! The conventions are those of `owc_py.hydro_from_capytaine`: the modes are the
//! `radiating_dof` entries, numbered 1, 2, … in their order; a matrix's row is the influenced
//! DOF, its column the radiating one (whatever order the file's dimensions are in: Capytaine 2
//! writes `(omega, radiating_dof, influenced_dof)`, Capytaine 3 `(omega, influenced_dof,
//! radiating_dof)`); complex values are split over a `complex` dimension (`re`, `im`);
//! Capytaine's time factor is e^{−iωt}, so the excitation is conjugated into owc's e^{+iωt}
//! (PHYSICS.md §1, §10); `wave_direction` is in radians (0: waves towards +x). The excitation is
//! `excitation_force`, or `diffraction_force + Froude_Krylov_force` where only those are
//! written. Every value is dimensional SI, so ρ and g serve only as the run's metadata.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::modes::{check_size, normalized_heading_deg, HeadingExcitation, ImportOptions, ModeTable};
use super::netcdf::{
    netcdf_kind, parse_error, parse_netcdf3, scalar, shown, variable_error, Attribute, Dataset, NetcdfKind, Values,
    Variable,
};
use super::netcdf4::parse_netcdf4;
use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Result};

/// A Capytaine run over its DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct CapytaineRun {
    /// The coefficients over the modes 1, 2, … (the `radiating_dof` order).
    pub table: ModeTable,
    /// The DOF name of each mode (`Heave`, `hull__Pitch`, …).
    pub dof_names: Vec<String>,
    /// The point each mode's rotation is about, (x, z) in m, where the file records it
    /// (`rotation_center`, Capytaine ≥ 3).
    pub rotation_centres_m: Vec<Option<[f64; 2]>>,
}

/// Reads a NetCDF3 or NetCDF4 file.
fn read_netcdf(path: &Path) -> Result<Dataset> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    match netcdf_kind(&bytes) {
        Some(NetcdfKind::Netcdf3) => parse_netcdf3(&bytes, path),
        Some(NetcdfKind::Netcdf4) => parse_netcdf4(bytes, path),
        None => Err(parse_error(
            path,
            0,
            format!(
                "not a NetCDF file: it starts with {:?}, not `CDF\\x01`, `CDF\\x02` (NetCDF3) or the HDF5 signature (NetCDF4)",
                String::from_utf8_lossy(&bytes[..bytes.len().min(4)])
            ),
        )),
    }
}

/// Reads a Capytaine NetCDF file (NetCDF3 or NetCDF4).
pub fn read_capytaine(path: &Path) -> Result<CapytaineRun> {
    let dataset = read_netcdf(path)?;
    capytaine_run(&dataset, path)
}

/// A numeric variable seen over some of its dimensions; the others must have length 1.
struct View<'a> {
    values: &'a [f64],
    /// (dimension, stride) of the dimensions kept.
    strides: Vec<(&'a str, usize)>,
}

impl View<'_> {
    /// The value at the given indices (a dimension not given, or not kept, is at 0).
    fn at(&self, index: &[(&str, usize)]) -> f64 {
        let offset: usize = self
            .strides
            .iter()
            .map(|(d, stride)| index.iter().find(|(n, _)| n == d).map_or(0, |(_, i)| i * stride))
            .sum();
        self.values[offset]
    }

    fn has(&self, dimension: &str) -> bool {
        self.strides.iter().any(|(d, _)| *d == dimension)
    }
}

/// Views `variable` over `required` (all present) and `optional` dimensions.
fn view<'a>(variable: &'a Variable, required: &[&str], optional: &[&str], origin: &Path) -> Result<View<'a>> {
    let Values::Numbers(values) = &variable.values else {
        return Err(variable_error(
            origin,
            &variable.name,
            "is text; numbers expected".into(),
        ));
    };
    let missing: Vec<&str> = required
        .iter()
        .copied()
        .filter(|d| variable.dimension_index(d).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(variable_error(
            origin,
            &variable.name,
            format!(
                "must have the dimensions {required:?}; it has {:?} (missing {missing:?})",
                variable.dimension_names()
            ),
        ));
    }
    let mut strides = Vec::new();
    let mut stride = 1usize;
    for (name, length) in variable.dimensions.iter().rev() {
        if required.contains(&name.as_str()) || optional.contains(&name.as_str()) {
            strides.push((name.as_str(), stride));
        } else if *length != 1 {
            return Err(variable_error(
                origin,
                &variable.name,
                format!(
                    "varies along `{}` ({length} values); owc reads one: select it before the export (dataset.sel({}=…))",
                    super::modes::excerpt(name),
                    super::modes::excerpt(name)
                ),
            ));
        }
        stride = stride.saturating_mul(*length);
    }
    if values.len() != stride {
        return Err(variable_error(
            origin,
            &variable.name,
            format!("holds {} values for dimensions of {stride}", values.len()),
        ));
    }
    Ok(View { values, strides })
}

/// A required variable, or an error listing what the file has.
fn required<'a>(dataset: &'a Dataset, name: &str, origin: &Path) -> Result<&'a Variable> {
    dataset.variable(name).ok_or_else(|| {
        variable_error(
            origin,
            name,
            format!(
                "missing; a Capytaine export has added_mass, radiation_damping, excitation_force (or diffraction_force and Froude_Krylov_force) over omega, influenced_dof, radiating_dof; this file has {}",
                super::modes::excerpt(&dataset.variable_names())
            ),
        )
    })
}

/// The strings of a text coordinate.
fn text<'a>(dataset: &'a Dataset, name: &str, origin: &Path) -> Result<&'a [String]> {
    match &required(dataset, name, origin)?.values {
        Values::Text(t) => Ok(t),
        Values::Numbers(_) => Err(variable_error(origin, name, "holds numbers; DOF names expected".into())),
    }
}

/// The numbers of a coordinate, as many as its dimension's length.
fn numbers<'a>(dataset: &'a Dataset, name: &str, origin: &Path) -> Result<&'a [f64]> {
    match &required(dataset, name, origin)?.values {
        Values::Numbers(v) => Ok(v),
        Values::Text(_) => Err(variable_error(origin, name, "is text; numbers expected".into())),
    }
}

/// How the file's frequencies are used: the finite ones in increasing order (their positions in
/// the file), the position of ω = ∞ (Capytaine's A∞), and whether ω = 0 was left out.
struct Frequencies {
    dimension: String,
    omega_rad_s: Vec<f64>,
    positions: Vec<usize>,
    infinite: Option<usize>,
    zero_dropped: bool,
}

fn frequencies(dataset: &Dataset, origin: &Path) -> Result<Frequencies> {
    let omega = required(dataset, "omega", origin)?;
    if omega.dimensions.len() != 1 {
        return Err(variable_error(
            origin,
            "omega",
            format!("must be one-dimensional, got dimensions {:?}", omega.dimension_names()),
        ));
    }
    let values = numbers(dataset, "omega", origin)?;
    let mut finite: Vec<(f64, usize)> = Vec::new();
    let (mut infinite, mut zero_dropped) = (None, false);
    for (k, &w) in values.iter().enumerate() {
        if w == f64::INFINITY {
            infinite = Some(k);
        } else if w == 0.0 {
            zero_dropped = true;
        } else if w.is_finite() && w > 0.0 {
            finite.push((w, k));
        } else {
            return Err(variable_error(
                origin,
                "omega",
                format!(
                    "omega[{k}] = {} rad/s: frequencies must be > 0 (or 0 and ∞, Capytaine's limits)",
                    shown(w)
                ),
            ));
        }
    }
    finite.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(pair) = finite.windows(2).find(|p| p[0].0 == p[1].0) {
        return Err(variable_error(
            origin,
            "omega",
            format!("repeats the frequency {} rad/s", shown(pair[0].0)),
        ));
    }
    if finite.is_empty() {
        return Err(variable_error(origin, "omega", "holds no finite frequency > 0".into()));
    }
    Ok(Frequencies {
        dimension: omega.dimensions[0].0.clone(),
        omega_rad_s: finite.iter().map(|f| f.0).collect(),
        positions: finite.iter().map(|f| f.1).collect(),
        infinite,
        zero_dropped,
    })
}

/// A matrix over the modes, each entry present or not (as [`ModeTable`] holds them).
type Matrix = DMatrix<Option<f64>>;

/// Reads a Capytaine dataset into a table over its modes (SI, e^{+iωt}); `origin` names the file.
pub fn capytaine_run(dataset: &Dataset, origin: &Path) -> Result<CapytaineRun> {
    let names = text(dataset, "radiating_dof", origin)?.to_vec();
    let influenced = text(dataset, "influenced_dof", origin)?;
    let n = names.len();
    if n == 0 {
        return Err(variable_error(origin, "radiating_dof", "names no DOF".into()));
    }
    let row_of: Vec<usize> = names
        .iter()
        .map(|name| {
            influenced.iter().position(|i| i == name).ok_or_else(|| {
                variable_error(
                    origin,
                    "influenced_dof",
                    format!(
                        "has no entry for the radiating DOF `{}`; its entries are {influenced:?}",
                        super::modes::excerpt(name)
                    ),
                )
            })
        })
        .collect::<Result<_>>()?;
    let f = frequencies(dataset, origin)?;
    check_size(origin, n, f.omega_rad_s.len())?;
    let fd = f.dimension.as_str();
    if let Some(speed) = scalar(dataset, "forward_speed", origin)? {
        if speed != 0.0 {
            return Err(variable_error(
                origin,
                "forward_speed",
                format!("is {} m/s; owc's coefficients are for a body at rest (0)", shown(speed)),
            ));
        }
    }

    let matrices = |name: &str| -> Result<(Vec<Matrix>, Option<Matrix>)> {
        let v = view(
            required(dataset, name, origin)?,
            &[fd, "influenced_dof", "radiating_dof"],
            &["complex"],
            origin,
        )?;
        let re = complex_parts(dataset, origin)?.0;
        let at = |k: usize| {
            DMatrix::from_fn(n, n, |i, j| {
                Some(v.at(&[
                    (fd, k),
                    ("influenced_dof", row_of[i]),
                    ("radiating_dof", j),
                    ("complex", re),
                ]))
            })
        };
        Ok((f.positions.iter().map(|&k| at(k)).collect(), f.infinite.map(at)))
    };
    let (added_mass, mut added_mass_infinite_frequency) = matrices("added_mass")?;
    let (radiation_damping, _) = matrices("radiation_damping")?;
    if let Some(variable) = dataset.variable(OWC_INFINITE_FREQUENCY_ADDED_MASS) {
        let v = view(variable, &["influenced_dof", "radiating_dof"], &[], origin)?;
        added_mass_infinite_frequency = Some(DMatrix::from_fn(n, n, |i, j| {
            Some(v.at(&[("influenced_dof", row_of[i]), ("radiating_dof", j)]))
        }));
    }
    let excitation = excitation(dataset, origin, &f, &row_of)?;
    let hydrostatic_stiffness = match dataset.variable("hydrostatic_stiffness") {
        Some(variable) => {
            let v = view(variable, &["influenced_dof", "radiating_dof"], &[], origin)?;
            Some(DMatrix::from_fn(n, n, |i, j| {
                v.at(&[("influenced_dof", row_of[i]), ("radiating_dof", j)])
            }))
        }
        None => None,
    };
    let rotation_centres_m = rotation_centres(dataset, origin, &names)?;

    let mut metadata = TableMetadata {
        water_density_kg_m3: scalar(dataset, "rho", origin)?,
        gravity_m_s2: scalar(dataset, "g", origin)?,
        ..TableMetadata::default()
    };
    let version = dataset.attributes.iter().find_map(|(k, v)| match v {
        Attribute::Text(t) if k == "capytaine_version" => Some(t.clone()),
        _ => None,
    });
    metadata.notes.push((
        "source".into(),
        format!(
            "Capytaine{} NetCDF {}",
            version.map(|v| format!(" {v}")).unwrap_or_default(),
            origin.display()
        ),
    ));
    metadata.notes.push((
        "modes".into(),
        names
            .iter()
            .enumerate()
            .map(|(k, name)| format!("{} {name}", k + 1))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    match scalar(dataset, "water_depth", origin)? {
        // Capytaine writes deep water as inf: owc's "not a finite depth".
        Some(h) if h == f64::INFINITY => metadata
            .notes
            .push(("water_depth".into(), "infinite (Capytaine)".into())),
        Some(h) => metadata.water_depth_m = Some(h),
        None => {}
    }
    if f.zero_dropped {
        metadata.notes.push((
            "omega_zero".into(),
            "the file's ω = 0 entries are not used (owc's table starts above 0)".into(),
        ));
    }
    Ok(CapytaineRun {
        table: ModeTable {
            modes: (1..=n).collect(),
            omega_rad_s: f.omega_rad_s.clone(),
            added_mass,
            radiation_damping,
            excitation,
            hydrostatic_stiffness,
            added_mass_infinite_frequency,
            metadata,
            absent_off_diagonal_is_zero: false,
            excitation_file: None,
        },
        dof_names: names,
        rotation_centres_m,
    })
}

/// The positions of `re` and `im` along the `complex` dimension (its coordinate, else 0 and 1).
fn complex_parts(dataset: &Dataset, origin: &Path) -> Result<(usize, usize)> {
    let Some(Values::Text(parts)) = dataset.variable("complex").map(|v| &v.values) else {
        return Ok((0, 1));
    };
    let find = |p: &str| {
        parts.iter().position(|q| q == p).ok_or_else(|| {
            variable_error(
                origin,
                "complex",
                format!("must hold `re` and `im`; it holds {parts:?}"),
            )
        })
    };
    Ok((find("re")?, find("im")?))
}

/// Excitation per heading: `excitation_force`, or diffraction plus Froude–Krylov, conjugated.
fn excitation(dataset: &Dataset, origin: &Path, f: &Frequencies, row_of: &[usize]) -> Result<Vec<HeadingExcitation>> {
    let fd = f.dimension.as_str();
    let parts: Vec<&Variable> = match dataset.variable("excitation_force") {
        Some(v) => vec![v],
        None => vec![
            required(dataset, "diffraction_force", origin)?,
            required(dataset, "Froude_Krylov_force", origin)?,
        ],
    };
    let views = parts
        .iter()
        .map(|v| view(v, &[fd, "influenced_dof"], &["wave_direction", "complex"], origin))
        .collect::<Result<Vec<_>>>()?;
    let (re, im) = complex_parts(dataset, origin)?;
    let directions_rad: Vec<f64> = match dataset.variable("wave_direction") {
        Some(v) if views[0].has("wave_direction") => {
            let directions = numbers(dataset, "wave_direction", origin)?.to_vec();
            let length = parts[0]
                .dimension_index("wave_direction")
                .map_or(1, |k| parts[0].dimensions[k].1);
            if directions.len() != length {
                return Err(variable_error(
                    origin,
                    &v.name,
                    format!("holds {} directions for a dimension of {length}", directions.len()),
                ));
            }
            directions
        }
        Some(_) => vec![scalar(dataset, "wave_direction", origin)?.unwrap_or(0.0)],
        None => vec![0.0],
    };
    let mut headings: Vec<HeadingExcitation> = Vec::new();
    for (d, &beta) in directions_rad.iter().enumerate() {
        if !beta.is_finite() {
            return Err(variable_error(
                origin,
                "wave_direction",
                format!("direction {d} is not finite"),
            ));
        }
        let heading_deg = normalized_heading_deg(beta.to_degrees());
        // A direction written twice (0 and 2π) is read once.
        if headings.iter().any(|h| (h.heading_deg - heading_deg).abs() < 1e-9) {
            continue;
        }
        let values = f
            .positions
            .iter()
            .map(|&k| {
                row_of
                    .iter()
                    .map(|&i| {
                        let index = [(fd, k), ("influenced_dof", i), ("wave_direction", d)];
                        let x: Complex64 = views
                            .iter()
                            .map(|v| {
                                let part = |c: usize| {
                                    let mut at = index.to_vec();
                                    at.push(("complex", c));
                                    v.at(&at)
                                };
                                Complex64::new(part(re), if v.has("complex") { part(im) } else { 0.0 })
                            })
                            .sum();
                        // e^{−iωt} (Capytaine) → e^{+iωt} (owc).
                        Some(x.conj())
                    })
                    .collect()
            })
            .collect();
        headings.push(HeadingExcitation { heading_deg, values });
    }
    Ok(headings)
}

/// (x, z) of the point each mode rotates about: `rotation_center` over `space_coordinate`, per
/// `body` for several bodies (the body of `hull__Pitch` is `hull`).
fn rotation_centres(dataset: &Dataset, origin: &Path, names: &[String]) -> Result<Vec<Option<[f64; 2]>>> {
    let Some(variable) = dataset.variable("rotation_center") else {
        return Ok(vec![None; names.len()]);
    };
    let v = view(variable, &["space_coordinate"], &["body"], origin)?;
    let axis = |name: &str, default: usize| -> usize {
        match dataset.variable("space_coordinate").map(|c| &c.values) {
            Some(Values::Text(axes)) => axes.iter().position(|a| a == name).unwrap_or(default),
            _ => default,
        }
    };
    let (x, z) = (axis("x", 0), axis("z", 2));
    // A body without rotational DOFs (the piston's) has no centre: NaN, as none recorded.
    let centre = |body: usize| -> Option<[f64; 2]> {
        let c = [
            v.at(&[("space_coordinate", x), ("body", body)]),
            v.at(&[("space_coordinate", z), ("body", body)]),
        ];
        c.iter().all(|v| v.is_finite()).then_some(c)
    };
    if !v.has("body") {
        return Ok(vec![centre(0); names.len()]);
    }
    let bodies: Vec<String> = match dataset.variable("body").map(|b| &b.values) {
        Some(Values::Text(b)) => b.clone(),
        _ => Vec::new(),
    };
    let centres = names
        .iter()
        .map(|name| {
            let body = name.split_once("__").map(|(b, _)| b);
            body.and_then(|b| bodies.iter().position(|e| e == b)).and_then(centre)
        })
        .collect::<Vec<_>>();
    Ok(centres)
}

impl CapytaineRun {
    /// The point the mode `mode` (1-based) rotates about, (x, z) in m, if the file records it.
    pub fn rotation_centre_m(&self, mode: usize) -> Option<[f64; 2]> {
        mode.checked_sub(1)
            .and_then(|k| self.rotation_centres_m.get(k).copied().flatten())
    }

    /// The point the mapped pitch is about, (x, z) in m: the file's `rotation_center` of that
    /// mode, which a given `reference_point_m` must agree with (within 1e-9 m); the given point
    /// where the file records none (Capytaine 2 exports none). Without pitch, or without
    /// either, as `owc_py.hydro_from_capytaine` does: refused when pitch needs it.
    pub fn reference_point_m(&self, origin: &Path, options: &ImportOptions, given: bool) -> Result<[f64; 2]> {
        let Some(&(_, mode)) = options.modes.entries.iter().find(|e| e.0 == Dof::Pitch) else {
            return Ok(options.reference_point_m);
        };
        let name = self
            .dof_names
            .get(mode.wrapping_sub(1))
            .map(String::as_str)
            .unwrap_or("?");
        let [x, z] = options.reference_point_m;
        // The file's rotation_center is in its own axes; owc's x is the file's −x when its waves
        // towards −x are owc's (heading 180°), as `reference_point_m` is given.
        let mirrored = (super::modes::normalized_heading_deg(options.heading_deg) - 180.0).abs() < 1e-6;
        let centre = self
            .rotation_centre_m(mode)
            .map(|[cx, cz]| if mirrored { [-cx, cz] } else { [cx, cz] });
        match (centre, given) {
            (Some(c), true) if (c[0] - x).abs() > 1e-9 || (c[1] - z).abs() > 1e-9 => Err(Error::invalid(
                origin,
                "reference_point_m",
                format!(
                    "is [{}, {}] m, but the file's rotation_center of `{}` (mode {mode}) is at (x, z) = ({}, {}) m; leave the field out to use the file's",
                    shown(x),
                    shown(z),
                    super::modes::excerpt(name),
                    shown(c[0]),
                    shown(c[1])
                ),
            )),
            (Some(c), _) => Ok(c),
            (None, true) => Ok(options.reference_point_m),
            (None, false) => Err(Error::invalid(
                origin,
                "reference_point_m",
                format!(
                    "the file does not record the point its pitch `{}` (mode {mode}) is about (no `rotation_center`: Capytaine 2 exports none); give it as `hydrodynamics.reference_point_m = [x, z]` in m",
                    super::modes::excerpt(name)
                ),
            )),
        }
    }
}

/// The variable owc writes A∞ into (Capytaine itself writes A∞ as the entries at ω = ∞, which
/// owc reads too; a separate variable keeps `omega` finite for readers that refuse ∞).
pub const OWC_INFINITE_FREQUENCY_ADDED_MASS: &str = "added_mass_infinite_frequency";

/// The DOF names owc writes: `Surge`, `Heave`, `Pitch` (Capytaine's rigid-body names) and
/// `Piston`.
pub fn capytaine_dof_name(dof: Dof) -> &'static str {
    match dof {
        Dof::Surge => "Surge",
        Dof::Heave => "Heave",
        Dof::Pitch => "Pitch",
        Dof::Piston => "Piston",
    }
}

/// owc's database as a Capytaine dataset: `omega` (rad/s) and `period` (s); `radiating_dof` =
/// `influenced_dof` = owc's DOFs in owc's order (modes 1, 2, … when read back);
/// `added_mass`, `radiation_damping` over (omega, influenced_dof, radiating_dof);
/// `excitation_force` over (complex, omega, wave_direction, influenced_dof) in Capytaine's
/// e^{−iωt}, wave_direction 0 (and π where the database has waves towards −x);
/// `hydrostatic_stiffness`; `rotation_center` (0, 0, 0), owc's pitch axis; ρ, g and the depth
/// where known (infinite depth as inf, as Capytaine writes it); A∞ in
/// [`OWC_INFINITE_FREQUENCY_ADDED_MASS`]; the notes as global attributes `owc_<key>`.
pub fn capytaine_dataset(database: &HydroDatabase, water_depth_m: Option<f64>, description: &str) -> Dataset {
    let n = database.dofs.len();
    let nw = database.omega_rad_s.len();
    let names: Vec<String> = database
        .dofs
        .iter()
        .map(|&d| capytaine_dof_name(d).to_string())
        .collect();
    let mut headings = vec![(0.0, &database.excitation)];
    if let Some(x) = &database.excitation_towards_negative_x {
        headings.push((PI, x));
    }
    let nh = headings.len();
    let matrices = |m: &[DMatrix<f64>]| -> Vec<f64> {
        m.iter()
            .flat_map(|a| (0..n).flat_map(move |i| (0..n).map(move |j| a[(i, j)])))
            .collect()
    };
    let mut excitation = Vec::with_capacity(2 * nw * nh * n);
    for part in 0..2 {
        for k in 0..nw {
            for (_, x) in &headings {
                for i in 0..n {
                    // e^{+iωt} (owc) → e^{−iωt} (Capytaine).
                    let v = x[k][i].conj();
                    excitation.push(if part == 0 { v.re } else { v.im });
                }
            }
        }
    }
    let frequency_dims = [("omega", nw), ("influenced_dof", n), ("radiating_dof", n)];
    let pair = [("influenced_dof", n), ("radiating_dof", n)];
    let mut variables = vec![
        Variable::numbers("omega", &[("omega", nw)], database.omega_rad_s.clone())
            .with_text_attribute("long_name", "Angular frequency")
            .with_text_attribute("units", "rad/s"),
        Variable::numbers(
            "period",
            &[("omega", nw)],
            database.omega_rad_s.iter().map(|w| 2.0 * PI / w).collect(),
        )
        .with_text_attribute("long_name", "Period")
        .with_text_attribute("units", "s"),
        Variable::text_coordinate("radiating_dof", names.clone()).with_text_attribute("long_name", "Radiating DOF"),
        Variable::text_coordinate("influenced_dof", names).with_text_attribute("long_name", "Influenced DOF"),
        Variable::numbers(
            "wave_direction",
            &[("wave_direction", nh)],
            headings.iter().map(|h| h.0).collect(),
        )
        .with_text_attribute("long_name", "Wave direction")
        .with_text_attribute("units", "rad"),
        Variable::text_coordinate("complex", vec!["re".into(), "im".into()]),
        Variable::numbers("added_mass", &frequency_dims, matrices(&database.added_mass))
            .with_text_attribute("long_name", "Added mass"),
        Variable::numbers(
            "radiation_damping",
            &frequency_dims,
            matrices(&database.radiation_damping),
        )
        .with_text_attribute("long_name", "Radiation damping"),
        Variable::numbers(
            "excitation_force",
            &[
                ("complex", 2),
                ("omega", nw),
                ("wave_direction", nh),
                ("influenced_dof", n),
            ],
            excitation,
        )
        .with_text_attribute("long_name", "Excitation force"),
        Variable::numbers(
            "hydrostatic_stiffness",
            &pair,
            matrices(std::slice::from_ref(&database.hydrostatic_stiffness)),
        )
        .with_text_attribute("long_name", "Hydrostatic stiffness"),
        Variable::text_coordinate("space_coordinate", vec!["x".into(), "y".into(), "z".into()]),
        Variable::numbers("rotation_center", &[("space_coordinate", 3)], vec![0.0; 3])
            .with_text_attribute("units", "m"),
        Variable::numbers("forward_speed", &[], vec![0.0]),
    ];
    if let Some(a) = &database.added_mass_infinite_frequency {
        variables.push(
            Variable::numbers(
                OWC_INFINITE_FREQUENCY_ADDED_MASS,
                &pair,
                matrices(std::slice::from_ref(a)),
            )
            .with_text_attribute("long_name", "Added mass at infinite frequency (owc)"),
        );
    }
    let meta = &database.metadata;
    for (name, value) in [
        ("rho", meta.water_density_kg_m3),
        ("g", meta.gravity_m_s2),
        ("water_depth", meta.water_depth_m.or(water_depth_m)),
    ] {
        if let Some(v) = value {
            variables.push(Variable::numbers(name, &[], vec![v]));
        }
    }
    let mut attributes = vec![("owc_description".to_string(), Attribute::Text(description.into()))];
    for (key, value) in &meta.notes {
        attributes.push((format!("owc_{key}"), Attribute::Text(value.clone())));
    }
    Dataset { variables, attributes }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::netcdf::{format_netcdf3, parse_netcdf3};
    use nalgebra::DVector;

    pub(crate) fn database() -> HydroDatabase {
        let a = |s: f64| {
            DMatrix::from_fn(3, 3, |i, j| {
                s * (1.0 + i as f64 + j as f64) + if i == j { 10.0 } else { 0.0 }
            })
        };
        HydroDatabase {
            dofs: vec![Dof::Heave, Dof::Pitch, Dof::Piston],
            omega_rad_s: vec![0.5, 1.25, 2.0],
            added_mass: vec![a(1.0), a(1.5), a(0.7)],
            radiation_damping: vec![a(0.1), a(0.3), a(0.2)],
            excitation: (0..3)
                .map(|k| DVector::from_fn(3, |i, _| Complex64::new(1.0 + i as f64, -0.3 * k as f64 + 0.1)))
                .collect(),
            excitation_towards_negative_x: Some(
                (0..3)
                    .map(|k| DVector::from_fn(3, |i, _| Complex64::new(-1.0 - i as f64, 0.2 * k as f64)))
                    .collect(),
            ),
            hydrostatic_stiffness: DMatrix::from_diagonal(&DVector::from_vec(vec![3.0e4, 1.0e3, 2.0e4])),
            added_mass_infinite_frequency: Some(a(0.25)),
            metadata: TableMetadata {
                water_depth_m: Some(20.0),
                water_density_kg_m3: Some(1025.0),
                gravity_m_s2: Some(9.81),
                notes: vec![("source".into(), "test".into())],
            },
        }
    }

    /// owc → NetCDF3 → owc is exact: every coefficient bit for bit, the conjugation undone.
    #[test]
    fn round_trip_is_exact() {
        let original = database();
        let bytes = format_netcdf3(&capytaine_dataset(&original, None, "test"));
        let run = capytaine_run(
            &parse_netcdf3(&bytes, Path::new("t.nc")).expect("own file"),
            Path::new("t.nc"),
        )
        .expect("own dataset");
        assert_eq!(run.dof_names, vec!["Heave", "Pitch", "Piston"]);
        assert_eq!(run.rotation_centre_m(2), Some([0.0, 0.0]));
        let options = crate::hydro::modes::ImportOptions {
            modes: crate::hydro::modes::ModeMap {
                entries: vec![(Dof::Heave, 1), (Dof::Pitch, 2), (Dof::Piston, 3)],
            },
            reference_point_m: [0.0, 0.0],
            heading_deg: 0.0,
            hydrostatic_stiffness: None,
            piston_mode: crate::hydro::modes::PistonMode::Absolute,
        };
        let back = run.table.to_database(Path::new("t.nc"), &options).expect("maps");
        assert_eq!(back.omega_rad_s, original.omega_rad_s);
        assert_eq!(back.added_mass, original.added_mass);
        assert_eq!(back.radiation_damping, original.radiation_damping);
        assert_eq!(back.excitation, original.excitation);
        assert_eq!(
            back.excitation_towards_negative_x,
            original.excitation_towards_negative_x
        );
        assert_eq!(back.hydrostatic_stiffness, original.hydrostatic_stiffness);
        assert_eq!(
            back.added_mass_infinite_frequency,
            original.added_mass_infinite_frequency
        );
        assert_eq!(back.metadata.water_depth_m, Some(20.0));
        assert_eq!(back.metadata.water_density_kg_m3, Some(1025.0));
    }

    /// Capytaine 2's dimension order (omega, radiating_dof, influenced_dof) reads as the same
    /// matrices: the row is always the influenced DOF.
    #[test]
    fn dimension_order_does_not_matter() {
        let original = database();
        let mut dataset = capytaine_dataset(&original, None, "test");
        for name in ["added_mass", "radiation_damping"] {
            let v = dataset.variables.iter_mut().find(|v| v.name == name).expect("written");
            let Values::Numbers(values) = &v.values else {
                panic!("numbers")
            };
            let n = 3;
            let transposed: Vec<f64> = (0..values.len())
                .map(|k| {
                    let (f, r) = (k / (n * n), k % (n * n));
                    let (radiating, influenced) = (r / n, r % n);
                    values[f * n * n + influenced * n + radiating]
                })
                .collect();
            v.values = Values::Numbers(transposed);
            v.dimensions.swap(1, 2);
        }
        let run = capytaine_run(&dataset, Path::new("t.nc")).expect("valid");
        let a = &run.table.added_mass[1];
        assert_eq!(a[(0, 1)], Some(original.added_mass[1][(0, 1)]));
        assert_eq!(a[(2, 0)], Some(original.added_mass[1][(2, 0)]));
    }

    /// The diffraction and Froude–Krylov parts sum to the excitation; a missing variable names
    /// what the file has.
    #[test]
    fn excitation_from_its_parts_and_missing_variables() {
        let original = database();
        let mut dataset = capytaine_dataset(&original, None, "test");
        let k = dataset
            .variables
            .iter()
            .position(|v| v.name == "excitation_force")
            .expect("written");
        let mut diffraction = dataset.variables.remove(k);
        let mut froude_krylov = diffraction.clone();
        let Values::Numbers(x) = &diffraction.values else {
            panic!("numbers")
        };
        let (d, fk): (Vec<f64>, Vec<f64>) = x.iter().map(|v| (0.25 * v, 0.75 * v)).unzip();
        diffraction.name = "diffraction_force".into();
        diffraction.values = Values::Numbers(d);
        froude_krylov.name = "Froude_Krylov_force".into();
        froude_krylov.values = Values::Numbers(fk);
        dataset.variables.push(diffraction);
        dataset.variables.push(froude_krylov);
        let run = capytaine_run(&dataset, Path::new("t.nc")).expect("valid");
        let x = run.table.excitation[0].values[2][1].expect("present");
        assert!((x - original.excitation[2][1]).norm() < 1e-15);
        dataset.variables.retain(|v| v.name != "Froude_Krylov_force");
        let e = capytaine_run(&dataset, Path::new("t.nc"))
            .expect_err("missing")
            .to_string();
        assert!(
            e.contains("t.nc") && e.contains("Froude_Krylov_force") && e.contains("diffraction_force"),
            "{e}"
        );
    }

    /// A dimension owc cannot choose along, and a moving body, are refused by name.
    #[test]
    fn extra_dimensions_and_forward_speed_are_refused() {
        let mut dataset = capytaine_dataset(&database(), None, "test");
        let v = dataset
            .variables
            .iter_mut()
            .find(|v| v.name == "added_mass")
            .expect("written");
        v.dimensions.insert(0, ("water_depth".into(), 2));
        let Values::Numbers(values) = &mut v.values else {
            panic!("numbers")
        };
        let copy = values.clone();
        values.extend(copy);
        let e = capytaine_run(&dataset, Path::new("t.nc"))
            .expect_err("two depths")
            .to_string();
        assert!(
            e.contains("added_mass") && e.contains("water_depth") && e.contains("2 values"),
            "{e}"
        );
        let mut dataset = capytaine_dataset(&database(), None, "test");
        let v = dataset
            .variables
            .iter_mut()
            .find(|v| v.name == "forward_speed")
            .expect("written");
        v.values = Values::Numbers(vec![1.5]);
        let e = capytaine_run(&dataset, Path::new("t.nc"))
            .expect_err("speed")
            .to_string();
        assert!(e.contains("forward_speed") && e.contains("1.5"), "{e}");
    }
}
