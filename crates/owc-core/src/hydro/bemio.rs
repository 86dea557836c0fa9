//! WEC-Sim's BEMIO `.h5` (the file `writeBEMIOH5.m` writes and `readBEMIOH5.m` reads) in and out
//! (docs/HYDRO_FORMATS.md, "BEMIO .h5"), through the pure-Rust HDF5 crate `hdf5-pure`.
//!
//! The layout, as HDF5 (C, row-major) order sees it: `simulation_parameters/{w, T, wave_dir,
//! water_depth, rho, g, scaled}` (ω in rad/s, T in s, headings in degrees, waves towards +x at
//! 0; the depth a number or the text `infinite`); per body `bodyK/properties/{name, dof,
//! dof_start, dof_end, …}` and `bodyK/hydro_coeffs/…` with `added_mass/all` and
//! `radiation_damping/all` of shape (m, M, N_ω) — row i of the body's m DOFs, column j of all M
//! DOFs of the run —, `added_mass/inf_freq` (m, M), `excitation/{re, im}` (m, N_β, N_ω) and
//! `linear_restoring_stiffness` (m, m). Values are normalized as BEMIO normalizes them (WEC-Sim's
//! bodyClass multiplies them back): A/ρ, B/(ρω), X/(ρg), C/(ρg), the ρ and g of the file. BEMIO's
//! time factor is WAMIT's e^{+iωt}, owc's (readCAPYTAINE.m conjugates Capytaine's). The modes
//! are the run's DOFs numbered 1 … M across the bodies (body 1's 1–6 rigid modes, then its
//! generalized modes, then body 2's …).

use std::f64::consts::PI;
use std::path::Path;

use hdf5_pure::{AttrValue, FileBuilder};
use nalgebra::DMatrix;
use num_complex::Complex64;

use super::modes::{check_size, normalized_heading_deg, HeadingExcitation, ModeTable, MAXIMUM_MODES};
use super::netcdf::{parse_error, shown};
use super::{HydroDatabase, TableMetadata};
use crate::dof::Dof;
use crate::error::{Error, Result};

/// A fault in a named dataset of the file.
fn dataset_error(origin: &Path, dataset: &str, message: String) -> Error {
    Error::Parse {
        file: origin.to_path_buf(),
        message: format!("dataset `{dataset}`: {message}"),
    }
}

/// An opened BEMIO file.
struct Bemio<'a> {
    file: hdf5_pure::File,
    origin: &'a Path,
}

impl Bemio<'_> {
    fn has(&self, path: &str) -> bool {
        self.file.dataset(path).is_ok()
    }

    /// The numbers of a dataset and its shape.
    fn numbers(&self, path: &str) -> Result<(Vec<f64>, Vec<usize>)> {
        let dataset = self.file.dataset(path).map_err(|e| {
            dataset_error(
                self.origin,
                path,
                format!("missing or unreadable ({e}); a BEMIO file from writeBEMIOH5 has it"),
            )
        })?;
        let shape = dataset
            .shape()
            .map_err(|e| dataset_error(self.origin, path, e.to_string()))?
            .into_iter()
            .map(|d| usize::try_from(d).unwrap_or(usize::MAX))
            .collect();
        let values = dataset
            .read_f64()
            .map_err(|e| dataset_error(self.origin, path, format!("cannot be read as numbers: {e}")))?;
        Ok((values, shape))
    }

    /// A dataset of exactly `count` numbers (any shape: MATLAB writes vectors as N×1).
    fn vector(&self, path: &str, count: usize, what: &str) -> Result<Vec<f64>> {
        let (values, _) = self.numbers(path)?;
        if values.len() != count {
            return Err(dataset_error(
                self.origin,
                path,
                format!("holds {} values; {what} needs {count}", values.len()),
            ));
        }
        Ok(values)
    }

    /// A dataset holding one number.
    fn scalar(&self, path: &str) -> Result<f64> {
        Ok(self.vector(path, 1, "one number")?[0])
    }

    /// A whole number ≥ 1 and ≤ `MAXIMUM_MODES`.
    fn count(&self, path: &str) -> Result<usize> {
        let v = self.scalar(path)?;
        if v.fract() != 0.0 || !(1.0..=MAXIMUM_MODES as f64).contains(&v) {
            return Err(dataset_error(
                self.origin,
                path,
                format!("is {}, not a whole number from 1 to {MAXIMUM_MODES}", shown(v)),
            ));
        }
        Ok(v as usize)
    }

    /// Text of a string dataset, if it is one.
    fn text(&self, path: &str) -> Option<String> {
        let strings = self.file.dataset(path).ok()?.read_string().ok()?;
        strings.first().map(|s| s.trim_end_matches('\0').trim().to_string())
    }
}

/// One body's place among the run's DOFs.
struct Body {
    group: String,
    name: Option<String>,
    dof: usize,
    dof_start: usize,
}

/// Reads a BEMIO `.h5` file into a table over the run's DOFs (SI, e^{+iωt}); the file's ρ and g
/// undo BEMIO's normalization, `default_density_kg_m3` and `default_gravity_m_s2` where the
/// file states none.
pub fn read_bemio(path: &Path, default_density_kg_m3: f64, default_gravity_m_s2: f64) -> Result<ModeTable> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        file: path.to_path_buf(),
        source,
    })?;
    let file = hdf5_pure::File::from_bytes(bytes)
        .map_err(|e| parse_error(path, 0, format!("cannot be read as HDF5 (a BEMIO .h5 file): {e}")))?;
    let h5 = Bemio { file, origin: path };
    let sp = "simulation_parameters";
    if h5.has(&format!("{sp}/scaled")) {
        let scaled = h5.scalar(&format!("{sp}/scaled"))?;
        if scaled != 0.0 {
            return Err(dataset_error(
                path,
                &format!("{sp}/scaled"),
                format!(
                    "is {}; owc reads BEMIO's normalized coefficients (scaled = 0)",
                    shown(scaled)
                ),
            ));
        }
    }
    let (omega, _) = h5.numbers(&format!("{sp}/w"))?;
    let nw = omega.len();
    if let Some(k) = (0..nw).find(|&k| !(omega[k].is_finite() && omega[k] > 0.0) || (k > 0 && omega[k] <= omega[k - 1]))
    {
        return Err(dataset_error(
            path,
            &format!("{sp}/w"),
            format!(
                "w[{k}] = {} rad/s: the frequencies must be finite, > 0 and increasing",
                shown(omega[k])
            ),
        ));
    }
    let (headings_deg, _) = h5.numbers(&format!("{sp}/wave_dir"))?;
    let rho = if h5.has(&format!("{sp}/rho")) {
        h5.scalar(&format!("{sp}/rho"))?
    } else {
        default_density_kg_m3
    };
    let g = if h5.has(&format!("{sp}/g")) {
        h5.scalar(&format!("{sp}/g"))?
    } else {
        default_gravity_m_s2
    };
    for (name, v) in [("rho", rho), ("g", g)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(dataset_error(
                path,
                &format!("{sp}/{name}"),
                format!("is {}, not > 0", shown(v)),
            ));
        }
    }

    let mut bodies = Vec::new();
    let mut next_start = 1;
    for k in 1.. {
        let group = format!("body{k}");
        if h5.file.group(&group).is_err() {
            break;
        }
        let properties = |name: &str| format!("{group}/properties/{name}");
        let dof = if h5.has(&properties("dof")) {
            h5.count(&properties("dof"))?
        } else {
            6
        };
        let dof_start = if h5.has(&properties("dof_start")) {
            h5.count(&properties("dof_start"))?
        } else {
            next_start
        };
        next_start = dof_start + dof;
        bodies.push(Body {
            name: h5.text(&properties("name")),
            group,
            dof,
            dof_start,
        });
        if bodies.len() > MAXIMUM_MODES {
            break;
        }
    }
    if bodies.is_empty() {
        return Err(dataset_error(path, "body1", "missing: the file holds no body".into()));
    }
    let total = bodies.iter().map(|b| b.dof_start - 1 + b.dof).max().unwrap_or(0);
    check_size(path, total, nw)?;
    let nh = headings_deg.len();

    let mut added_mass = vec![DMatrix::from_element(total, total, None); nw];
    let mut radiation_damping = added_mass.clone();
    let mut infinite = DMatrix::from_element(total, total, None);
    let mut has_infinite = false;
    let mut excitation: Vec<Vec<Vec<Option<Complex64>>>> = vec![vec![vec![None; total]; nw]; nh];
    let mut stiffness = DMatrix::zeros(total, total);
    for body in &bodies {
        let coefficient = |name: &str| format!("{}/hydro_coeffs/{name}", body.group);
        let (m, first) = (body.dof, body.dof_start - 1);
        let a = h5.vector(
            &coefficient("added_mass/all"),
            m * total * nw,
            &format!("({m}, {total}, {nw}) = (body DOFs, run DOFs, frequencies)"),
        )?;
        let b = h5.vector(
            &coefficient("radiation_damping/all"),
            m * total * nw,
            &format!("({m}, {total}, {nw}) = (body DOFs, run DOFs, frequencies)"),
        )?;
        for i in 0..m {
            for j in 0..total {
                for (k, &w) in omega.iter().enumerate() {
                    let at = (i * total + j) * nw + k;
                    added_mass[k][(first + i, j)] = Some(rho * a[at]);
                    radiation_damping[k][(first + i, j)] = Some(rho * w * b[at]);
                }
            }
        }
        let inf_freq = coefficient("added_mass/inf_freq");
        let placeholder = h5
            .file
            .dataset(&inf_freq)
            .ok()
            .and_then(|d| d.attrs().ok())
            .is_some_and(|a| a.contains_key(OWC_PLACEHOLDER));
        if h5.has(&inf_freq) && !placeholder {
            let a = h5.vector(&inf_freq, m * total, &format!("({m}, {total}) = (body DOFs, run DOFs)"))?;
            for i in 0..m {
                for j in 0..total {
                    infinite[(first + i, j)] = Some(rho * a[i * total + j]);
                }
            }
            has_infinite = true;
        }
        let shape = format!("({m}, {nh}, {nw}) = (body DOFs, headings, frequencies)");
        let re = h5.vector(&coefficient("excitation/re"), m * nh * nw, &shape)?;
        let im = h5.vector(&coefficient("excitation/im"), m * nh * nw, &shape)?;
        for i in 0..m {
            for (h, values) in excitation.iter_mut().enumerate() {
                for (k, row) in values.iter_mut().enumerate() {
                    let at = (i * nh + h) * nw + k;
                    row[first + i] = Some(Complex64::new(rho * g * re[at], rho * g * im[at]));
                }
            }
        }
        let c = h5.vector(
            &coefficient("linear_restoring_stiffness"),
            m * m,
            &format!("({m}, {m})"),
        )?;
        for i in 0..m {
            for j in 0..m {
                stiffness[(first + i, first + j)] = rho * g * c[i * m + j];
            }
        }
    }

    let mut metadata = TableMetadata {
        water_density_kg_m3: Some(rho),
        gravity_m_s2: Some(g),
        ..TableMetadata::default()
    };
    let code = h5.text("bem_data/code");
    metadata.notes.push((
        "source".into(),
        format!(
            "BEMIO .h5 {}{}",
            path.display(),
            code.map(|c| format!(" (BEM code {})", super::modes::excerpt(&c)))
                .unwrap_or_default()
        ),
    ));
    metadata.notes.push((
        "modes".into(),
        bodies
            .iter()
            .map(|b| {
                format!(
                    "{}–{} {}",
                    b.dof_start,
                    b.dof_start - 1 + b.dof,
                    b.name
                        .as_deref()
                        .map(super::modes::excerpt)
                        .unwrap_or_else(|| b.group.clone())
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
    ));
    let depth = format!("{sp}/water_depth");
    match h5.text(&depth) {
        Some(t) if t.eq_ignore_ascii_case("infinite") || t.eq_ignore_ascii_case("inf") => {
            metadata.notes.push(("water_depth".into(), "infinite (BEMIO)".into()))
        }
        _ if h5.has(&depth) => {
            let h = h5.scalar(&depth)?;
            if h == f64::INFINITY {
                metadata.notes.push(("water_depth".into(), "infinite (BEMIO)".into()));
            } else {
                metadata.water_depth_m = Some(h);
            }
        }
        _ => {}
    }
    let excitation = headings_deg
        .iter()
        .zip(excitation)
        .map(|(&beta, values)| HeadingExcitation {
            heading_deg: normalized_heading_deg(beta),
            values,
        })
        .collect();
    Ok(ModeTable {
        modes: (1..=total).collect(),
        omega_rad_s: omega,
        added_mass,
        radiation_damping,
        excitation,
        hydrostatic_stiffness: Some(stiffness),
        added_mass_infinite_frequency: has_infinite.then_some(infinite),
        metadata,
        absent_off_diagonal_is_zero: false,
        excitation_file: None,
    })
}

/// The attribute owc puts on an `inf_freq` it had to fill (the database has no A∞): WEC-Sim
/// needs the dataset, owc reads it back as absent.
const OWC_PLACEHOLDER: &str = "owc_placeholder";

/// owc's DOFs as the modes of the BEMIO body: surge 1, heave 3, pitch 5 (rigid-body DOFs) and
/// the piston 7, a generalized mode (as in the WAMIT export).
pub fn bemio_mode(dof: Dof) -> usize {
    super::wamit::wamit_mode(dof)
}

/// owc's database as a BEMIO `.h5`: one body of 7 DOFs (the six rigid-body DOFs, owc's surge,
/// heave and pitch among them, and the piston as generalized mode 7; the others zero), so that
/// WEC-Sim's readBEMIOH5 reads it as a body with one generalized body mode (`properties/mass`,
/// `damping`, `stiffness` zero: the piston is massless and its restoring is in
/// `linear_restoring_stiffness`). Without A∞ the highest frequency's A fills `inf_freq`
/// (WEC-Sim needs it), marked `owc_placeholder`. `water_depth_m` where the database knows none
/// (`None`: infinite). `output` names the file in an error.
pub fn format_bemio(
    database: &HydroDatabase,
    water_density_kg_m3: f64,
    gravity_m_s2: f64,
    water_depth_m: Option<f64>,
    description: &str,
    output: &Path,
) -> Result<Vec<u8>> {
    const M: usize = 7;
    let (rho, g) = (water_density_kg_m3, gravity_m_s2);
    let nw = database.omega_rad_s.len();
    let modes: Vec<usize> = database.dofs.iter().map(|&d| bemio_mode(d) - 1).collect();
    let widen = |a: &DMatrix<f64>, scale: f64| -> DMatrix<f64> {
        let mut out = DMatrix::zeros(M, M);
        for (i, &mi) in modes.iter().enumerate() {
            for (j, &mj) in modes.iter().enumerate() {
                out[(mi, mj)] = a[(i, j)] / scale;
            }
        }
        out
    };
    // (M, M, N_ω): row, column, frequency in C order.
    let over_frequencies = |m: &[DMatrix<f64>], scale: &dyn Fn(usize) -> f64| -> Vec<f64> {
        let wide: Vec<DMatrix<f64>> = m.iter().enumerate().map(|(k, a)| widen(a, scale(k))).collect();
        (0..M)
            .flat_map(|i| (0..M).flat_map(move |j| (0..nw).map(move |k| (i, j, k))))
            .map(|(i, j, k)| wide[k][(i, j)])
            .collect()
    };
    let mut headings = vec![(0.0, &database.excitation)];
    if let Some(x) = &database.excitation_towards_negative_x {
        headings.push((180.0, x));
    }
    let nh = headings.len();
    let excitation = |part: fn(Complex64) -> f64| -> Vec<f64> {
        let mut out = vec![0.0; M * nh * nw];
        for (i, &mi) in modes.iter().enumerate() {
            for (h, (_, x)) in headings.iter().enumerate() {
                for k in 0..nw {
                    out[(mi * nh + h) * nw + k] = part(x[k][i] / (rho * g));
                }
            }
        }
        out
    };
    let (infinite, placeholder) = match &database.added_mass_infinite_frequency {
        Some(a) => (a.clone(), false),
        None => (database.added_mass[nw - 1].clone(), true),
    };

    let mut builder = FileBuilder::new();
    let error = |e: hdf5_pure::Error| Error::Parse {
        file: output.to_path_buf(),
        message: format!("cannot be written as HDF5: {e}"),
    };
    let parameter = |group: &mut hdf5_pure::GroupBuilder,
                     name: &str,
                     values: &[f64],
                     shape: &[u64],
                     description: &str,
                     units: &str| {
        group
            .create_dataset(name)
            .with_f64_data(values)
            .with_shape(shape)
            .set_attr("description", AttrValue::AsciiString(description.into()))
            .set_attr("units", AttrValue::AsciiString(units.into()));
    };
    let text = |group: &mut hdf5_pure::GroupBuilder, name: &str, value: &str| -> Result<()> {
        group
            .create_dataset(name)
            .with_ascii_strings(&[value])
            .map_err(|e| error(e.into()))?
            .with_shape(&[]);
        Ok(())
    };
    let mut bem_data = builder.create_group("bem_data");
    text(&mut bem_data, "code", "owc")?;
    builder.add_group(bem_data.finish());

    let mut sp = builder.create_group("simulation_parameters");
    parameter(&mut sp, "scaled", &[0.0], &[], "", "");
    parameter(&mut sp, "g", &[g], &[], "Gravitational acceleration", "m/s^2");
    parameter(&mut sp, "rho", &[rho], &[], "Water density", "kg/m^3");
    let periods: Vec<f64> = database.omega_rad_s.iter().map(|w| 2.0 * PI / w).collect();
    parameter(&mut sp, "T", &periods, &[nw as u64], "Wave periods", "s");
    parameter(
        &mut sp,
        "w",
        &database.omega_rad_s,
        &[nw as u64],
        "Wave frequencies",
        "rad/s",
    );
    match database.metadata.water_depth_m.or(water_depth_m) {
        Some(h) => parameter(&mut sp, "water_depth", &[h], &[], "Water depth", "m"),
        None => text(&mut sp, "water_depth", "infinite")?,
    }
    let directions: Vec<f64> = headings.iter().map(|h| h.0).collect();
    parameter(&mut sp, "wave_dir", &directions, &[nh as u64], "Wave direction", "deg");
    builder.add_group(sp.finish());

    let mut body = builder.create_group("body1");
    let mut properties = body.create_group("properties");
    text(&mut properties, "name", "owc")?;
    parameter(
        &mut properties,
        "body_number",
        &[1.0],
        &[],
        "Number of rigid body from the BEM simulation",
        "",
    );
    parameter(
        &mut properties,
        "cb",
        &[0.0; 3],
        &[3],
        "Center of buoyancy (not known to owc)",
        "m",
    );
    parameter(
        &mut properties,
        "cg",
        &[0.0; 3],
        &[3],
        "Center of gravity (not known to owc)",
        "m",
    );
    parameter(
        &mut properties,
        "disp_vol",
        &[0.0],
        &[],
        "Displaced volume (not known to owc)",
        "m^3",
    );
    parameter(&mut properties, "dof", &[M as f64], &[], "Degrees of freedom", "");
    parameter(&mut properties, "dof_start", &[1.0], &[], "Degrees of freedom", "");
    parameter(&mut properties, "dof_end", &[M as f64], &[], "Degrees of freedom", "");
    let zeros = vec![0.0; M * M];
    let square = [M as u64, M as u64];
    parameter(
        &mut properties,
        "mass",
        &zeros,
        &square,
        "Generalized body modes mass (owc's piston: massless)",
        "kg",
    );
    parameter(
        &mut properties,
        "damping",
        &zeros,
        &square,
        "Generalized body modes damping",
        "N-s/m",
    );
    parameter(
        &mut properties,
        "stiffness",
        &zeros,
        &square,
        "Generalized body modes stiffness",
        "N/m",
    );
    body.add_group(properties.finish());

    let mut coefficients = body.create_group("hydro_coeffs");
    let flat = |a: &DMatrix<f64>| -> Vec<f64> { (0..M).flat_map(|i| (0..M).map(move |j| a[(i, j)])).collect() };
    parameter(
        &mut coefficients,
        "linear_restoring_stiffness",
        &flat(&widen(&database.hydrostatic_stiffness, rho * g)),
        &square,
        "Hydrostatic stiffness matrix (normalized by rho*g)",
        "N/m",
    );
    let cube = [M as u64, M as u64, nw as u64];
    let mut added = coefficients.create_group("added_mass");
    parameter(
        &mut added,
        "all",
        &over_frequencies(&database.added_mass, &|_| rho),
        &cube,
        "Added mass (normalized by rho)",
        "kg",
    );
    let inf_freq = added.create_dataset("inf_freq");
    inf_freq
        .with_f64_data(&flat(&widen(&infinite, rho)))
        .with_shape(&square)
        .set_attr(
            "description",
            AttrValue::AsciiString(if placeholder {
                format!(
                    "Infinite frequency added mass (normalized by rho): not computed, the added mass at the highest frequency {} rad/s",
                    shown(database.omega_rad_s[nw - 1])
                )
            } else {
                "Infinite frequency added mass (normalized by rho)".into()
            }),
        )
        .set_attr("units", AttrValue::AsciiString("kg".into()));
    if placeholder {
        inf_freq.set_attr(OWC_PLACEHOLDER, AttrValue::I64(1));
    }
    coefficients.add_group(added.finish());
    let mut damping = coefficients.create_group("radiation_damping");
    parameter(
        &mut damping,
        "all",
        &over_frequencies(&database.radiation_damping, &|k| rho * database.omega_rad_s[k]),
        &cube,
        "Radiation damping (normalized by rho*w)",
        "N-s/m",
    );
    coefficients.add_group(damping.finish());
    let mut exciting = coefficients.create_group("excitation");
    let heading_cube = [M as u64, nh as u64, nw as u64];
    parameter(
        &mut exciting,
        "re",
        &excitation(|x| x.re),
        &heading_cube,
        "Real component of excitation force (normalized by rho*g)",
        "N",
    );
    parameter(
        &mut exciting,
        "im",
        &excitation(|x| x.im),
        &heading_cube,
        "Imaginary component of excitation force (normalized by rho*g)",
        "N",
    );
    parameter(
        &mut exciting,
        "mag",
        &excitation(|x| x.norm()),
        &heading_cube,
        "Magnitude of excitation force (normalized by rho*g)",
        "N",
    );
    parameter(
        &mut exciting,
        "phase",
        &excitation(|x| x.arg()),
        &heading_cube,
        "Phase angle of excitation force",
        "rad",
    );
    coefficients.add_group(exciting.finish());
    body.add_group(coefficients.finish());
    builder.add_group(body.finish());
    builder.set_attr("owc_description", AttrValue::AsciiString(description.into()));
    builder.finish().map_err(error)
}
