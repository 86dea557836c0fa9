//! `HydroDatabase`: hydrodynamic coefficients from arrays or table files, checked by the engine.

use std::path::{Path, PathBuf};

use num_complex::Complex64;
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use owc_core::case::file::{HydrodynamicsSection, WholeNumber};
use owc_core::{Dof, TableMetadata};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

use crate::arguments::{self, Argument};
use crate::{convert, errors};

/// Frequency-dependent added mass, radiation damping and excitation of a set of DOFs
/// (PHYSICS.md §3), SI units, time factor e^{+iωt}, DOF order surge, heave, pitch, piston.
#[pyclass(name = "HydroDatabase", module = "owc_py._owc", frozen)]
#[derive(Clone)]
pub struct HydroDatabase {
    /// The engine's database.
    pub inner: owc_core::HydroDatabase,
    /// The files it was read from (none when built from arrays, a case or a string): the
    /// writers refuse to overwrite them.
    pub sources: Vec<PathBuf>,
}

impl HydroDatabase {
    /// A database with no source files.
    pub fn new(inner: owc_core::HydroDatabase) -> HydroDatabase {
        HydroDatabase {
            inner,
            sources: Vec::new(),
        }
    }
}

/// The arguments the BEM readers share with a case file's `[hydrodynamics]` (the DOF map, the
/// reference point, the heading, a replacing stiffness, the hygiene and piston options), read
/// into its mirror so that the engine checks them by the case file's rules.
#[allow(clippy::too_many_arguments)]
fn bem_section(
    function: &str,
    format: &str,
    files: &Path,
    modes: &Bound<'_, PyAny>,
    reference_point: Option<&Bound<'_, PyAny>>,
    heading: Option<&Bound<'_, PyAny>>,
    hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
    cleaning: &Cleaning<'_, '_>,
) -> PyResult<HydrodynamicsSection> {
    let argument = |name| Argument { function, name };
    Ok(HydrodynamicsSection {
        table: None,
        format: Some(format.to_string()),
        files: Some(files.to_string_lossy().into_owned()),
        aqwa_tables: None,
        modes: Some(argument("modes").extract(modes)?),
        reference_point_m: argument("reference_point").optional(reference_point)?,
        heading_deg: argument("heading").optional(heading)?,
        length_scale_m: None,
        iperout: None,
        rotational_modes: None,
        hydrostatic_stiffness: argument("hydrostatic_stiffness").optional(hydrostatic_stiffness)?,
        piston_mode: argument("piston_mode").optional(cleaning.piston_mode)?,
        lid_centre_x_m: argument("lid_centre_x").optional(cleaning.lid_centre_x)?,
        symmetry_tolerance: None,
        hydrostatics_gravity: None,
        hydrostatics_mass_kg: None,
        hydrostatics_centre_of_gravity_z_m: None,
        displacement_m3: None,
        frequency_range_rad_s: argument("frequency_range").optional(cleaning.frequency_range)?,
        irregular_frequencies: argument("irregular_frequencies").optional(cleaning.irregular_frequencies)?,
        repair: argument("repair").optional(cleaning.repair)?,
        width_m: None,
        two_wall: None,
        polygons: None,
        mesh: None,
    })
}

/// The keyword arguments every BEM reader shares with `[hydrodynamics]`'s hygiene and piston
/// fields (docs/HYDRO_FORMATS.md): `piston_mode` ("absolute" | "relative_to_hull"),
/// `lid_centre_x` (m), `frequency_range` ([lo, hi] rad/s), `irregular_frequencies`
/// ("refuse" | "drop" | "interpolate") and `repair` ("none" | "symmetrize").
struct Cleaning<'a, 'py> {
    piston_mode: Option<&'a Bound<'py, PyAny>>,
    lid_centre_x: Option<&'a Bound<'py, PyAny>>,
    frequency_range: Option<&'a Bound<'py, PyAny>>,
    irregular_frequencies: Option<&'a Bound<'py, PyAny>>,
    repair: Option<&'a Bound<'py, PyAny>>,
}

/// The section of a reader of dimensional files (Nemoh, Capytaine, BEMIO): the path argument
/// `path_name`, the DOF map and the shared arguments; the environment is not used to read them
/// (deep water, for the reference point's range); the symmetry tolerance (default 0.05).
#[allow(clippy::type_complexity)]
fn file_section(
    function: &str,
    format: &str,
    path_name: &'static str,
    (path, modes): (&Bound<'_, PyAny>, &Bound<'_, PyAny>),
    (reference_point, heading, hydrostatic_stiffness, symmetry_tolerance): (
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
    ),
    cleaning: &Cleaning<'_, '_>,
) -> PyResult<(HydrodynamicsSection, owc_core::Environment, f64)> {
    let path = Argument {
        function,
        name: path_name,
    }
    .path(path)?;
    let section = bem_section(
        function,
        format,
        &path,
        modes,
        reference_point,
        heading,
        hydrostatic_stiffness,
        cleaning,
    )?;
    let symmetry_tolerance = symmetry_tolerance_argument(function, symmetry_tolerance)?;
    Ok((
        section,
        owc_core::Environment::with_depth(f64::INFINITY),
        symmetry_tolerance,
    ))
}

/// A reader of one file (Capytaine, BEMIO, AQWA): the section of the arguments, checked, read
/// through the hygiene stage; the database remembers the file.
#[allow(clippy::type_complexity)]
fn single_file(
    function: &str,
    format: &str,
    path_and_modes: (&Bound<'_, PyAny>, &Bound<'_, PyAny>),
    options: (
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
        Option<&Bound<'_, PyAny>>,
    ),
    cleaning: Cleaning<'_, '_>,
) -> PyResult<HydroDatabase> {
    let (section, environment, symmetry_tolerance) =
        file_section(function, format, "path", path_and_modes, options, &cleaning)?;
    let source = check_bem_section(function, &section, &environment)?;
    let files = vec![source.path.clone()];
    read_bem_source(function, &section, &environment, files, symmetry_tolerance)
}

/// The engine's check of a BEM section given as arguments: its faults name the
/// `hydrodynamics.` field, here the argument it came from.
fn check_bem_section(
    function: &str,
    section: &HydrodynamicsSection,
    environment: &owc_core::Environment,
) -> PyResult<owc_core::case::source::bem::BemSource> {
    owc_core::case::source::bem::check_bem_source(Path::new(function), section, environment)
        .map_err(|error| argument_error(function, error))
}

/// An engine error about a `hydrodynamics.` field of the arguments' mirror as a `ValueError`
/// naming the argument; any other error as [`errors::to_py`] maps it.
fn argument_error(function: &str, error: owc_core::Error) -> PyErr {
    match error {
        owc_core::Error::Invalid { file, field, rule } if file == Path::new(function) => {
            let field = field.strip_prefix("hydrodynamics.").unwrap_or(&field);
            PyValueError::new_err(format!(
                "{function}: `{}`: {}",
                argument_of_field(field),
                arguments_in(&rule)
            ))
        }
        other => errors::to_py(other),
    }
}

/// A rule's text with the case fields it names (`` `hydrodynamics.lid_centre_x_m` ``) as the
/// reader's arguments (`` `lid_centre_x` ``).
fn arguments_in(rule: &str) -> String {
    let mut text = String::with_capacity(rule.len());
    let mut rest = rule;
    while let Some(start) = rest.find("`hydrodynamics.") {
        text.push_str(&rest[..start]);
        let after = &rest[start + "`hydrodynamics.".len()..];
        let Some(end) = after.find('`') else {
            rest = &rest[start..];
            break;
        };
        text.push('`');
        text.push_str(&argument_of_field(&after[..end]));
        text.push('`');
        rest = &after[end + 1..];
    }
    text.push_str(rest);
    text
}

/// The argument a `[hydrodynamics]` field stands for: `reference_point_m[1]` →
/// `reference_point[1]`, `modes.piston` → `modes["piston"]`.
fn argument_of_field(field: &str) -> String {
    for (mirror, argument) in [
        ("reference_point_m", "reference_point"),
        ("heading_deg", "heading"),
        ("length_scale_m", "length_scale"),
        ("frequency_range_rad_s", "frequency_range"),
        ("lid_centre_x_m", "lid_centre_x"),
    ] {
        if let Some(rest) = field.strip_prefix(mirror) {
            return format!("{argument}{rest}");
        }
    }
    match field.strip_prefix("modes.") {
        Some(dof) => format!("modes[{dof:?}]"),
        None => field.to_string(),
    }
}

/// Reads the files of a BEM source, passes them through the hygiene stage and checks them, as a
/// case with these fields would (`section`, `environment`: already checked by
/// [`check_bem_section`]); what the hygiene changed becomes `hygiene` notes. The database
/// remembers the files.
fn read_bem_source(
    function: &str,
    section: &HydrodynamicsSection,
    environment: &owc_core::Environment,
    files: Vec<PathBuf>,
    symmetry_tolerance: f64,
) -> PyResult<HydroDatabase> {
    let (_, mut inner, report) = owc_core::case::source::bem::read_checked_bem_source(
        Path::new(function),
        section,
        environment,
        symmetry_tolerance,
    )
    .map_err(|error| argument_error(function, error))?;
    report.annotate(&mut inner.metadata);
    Ok(HydroDatabase { inner, sources: files })
}

fn memory() -> PathBuf {
    PathBuf::from("<arrays>")
}

/// The DOF names of `from_arrays`: a sequence of distinct known names.
fn dof_names(dofs: &Bound<'_, PyAny>) -> PyResult<Vec<Dof>> {
    let names: Vec<String> = if dofs.is_instance_of::<PyString>() {
        Err(PyTypeError::new_err(format!(
            "<arrays>: `dofs`: expected a list of DOF names, got the str {}",
            dofs.repr()?
        )))
    } else {
        dofs.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "<arrays>: `dofs`: expected a list of DOF names (str), got {}",
                dofs.repr().map(|r| r.to_string()).unwrap_or_default()
            ))
        })
    }?;
    let mut parsed = Vec::with_capacity(names.len());
    for name in &names {
        let dof = Dof::from_name(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "<arrays>: `dofs`: unknown DOF `{name}`; expected surge, heave, pitch or piston"
            ))
        })?;
        if parsed.contains(&dof) {
            return Err(PyValueError::new_err(format!(
                "<arrays>: `dofs`: `{name}` appears twice"
            )));
        }
        parsed.push(dof);
    }
    if parsed.is_empty() {
        return Err(PyValueError::new_err("<arrays>: `dofs`: no DOF given"));
    }
    Ok(parsed)
}

/// The number of frequencies: the length of the one-dimensional `omega`.
fn omega_length(omega: &Bound<'_, PyAny>) -> PyResult<usize> {
    let array = omega.py().import("numpy")?.call_method1("asarray", (omega,))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    match shape.as_slice() {
        [0] => Err(PyValueError::new_err("<arrays>: `omega`: no frequency given")),
        [nw] => Ok(*nw),
        _ => Err(PyValueError::new_err(format!(
            "<arrays>: `omega`: expected shape (nw,), got {shape:?}"
        ))),
    }
}

/// Frequencies > 0 and strictly increasing, naming the first that is not.
fn check_frequencies(omega: &[f64]) -> PyResult<()> {
    for (k, &w) in omega.iter().enumerate() {
        if w <= 0.0 {
            return Err(PyValueError::new_err(format!(
                "<arrays>: `omega`[{k}] = {} rad/s: frequencies must be > 0",
                owc_core::Number(w)
            )));
        }
        if k > 0 && w <= omega[k - 1] {
            return Err(PyValueError::new_err(format!(
                "<arrays>: `omega`[{k}] = {} rad/s after {} rad/s: frequencies must be strictly increasing",
                owc_core::Number(w),
                owc_core::Number(omega[k - 1])
            )));
        }
    }
    Ok(())
}

/// The relative symmetry tolerance of `function`: a finite number ≥ 0 (the default when None).
fn symmetry_tolerance_argument(function: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
    let argument = Argument {
        function,
        name: "symmetry_tolerance",
    };
    let value = argument
        .optional(value)?
        .unwrap_or(owc_core::hydro::DEFAULT_SYMMETRY_TOLERANCE);
    argument.positive(value, "", true)
}

#[pymethods]
impl HydroDatabase {
    /// Builds and checks a database from arrays (numpy arrays or nested lists).
    ///
    /// dofs: names among "surge", "heave", "pitch", "piston" (any order; stored canonically);
    /// omega: (nw,) rad/s, > 0, strictly increasing; added_mass, radiation_damping: (nw, n, n)
    /// SI (row = force DOF); excitation: (nw, n) complex per unit wave amplitude, waves towards
    /// +x, e^{+iωt}; hydrostatic_stiffness: (n, n); water_depth (m), rho (kg/m³), g (m/s²):
    /// finite and > 0, or None. Raises TypeError for the wrong kind of value (a bool, text,
    /// complex where real is expected) and ValueError for a wrong shape (expected and got),
    /// a non-finite value (its index) or a rule of the table checks, each naming the argument.
    #[staticmethod]
    #[pyo3(signature = (dofs, omega, added_mass, radiation_damping, excitation, hydrostatic_stiffness, *,
        excitation_towards_negative_x=None, water_depth=None, rho=None, g=None, source=None, symmetry_tolerance=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays(
        dofs: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        added_mass: &Bound<'_, PyAny>,
        radiation_damping: &Bound<'_, PyAny>,
        excitation: &Bound<'_, PyAny>,
        hydrostatic_stiffness: &Bound<'_, PyAny>,
        excitation_towards_negative_x: Option<&Bound<'_, PyAny>>,
        water_depth: Option<&Bound<'_, PyAny>>,
        rho: Option<&Bound<'_, PyAny>>,
        g: Option<&Bound<'_, PyAny>>,
        source: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let origin = "<arrays>";
        let parsed = dof_names(dofs)?;
        let (n, nw) = (parsed.len(), omega_length(omega)?);
        let real = convert::Element::Real;
        let complex = convert::Element::Complex;
        let stack = [("nw", nw), ("n", n), ("n", n)];
        let omega = convert::checked_array(omega, origin, "omega", real, &[("nw", nw)])?;
        let omega: Vec<f64> = omega.extract::<PyReadonlyArray1<'_, f64>>()?.as_array().to_vec();
        check_frequencies(&omega)?;
        let added_mass = convert::checked_array(added_mass, origin, "added_mass", real, &stack)?;
        let radiation_damping = convert::checked_array(radiation_damping, origin, "radiation_damping", real, &stack)?;
        let excitation = convert::checked_array(excitation, origin, "excitation", complex, &[("nw", nw), ("n", n)])?;
        let stiffness = convert::checked_array(
            hydrostatic_stiffness,
            origin,
            "hydrostatic_stiffness",
            real,
            &[("n", n), ("n", n)],
        )?;
        let negative = excitation_towards_negative_x
            .filter(|x| !x.is_none())
            .map(|x| {
                convert::checked_array(
                    x,
                    origin,
                    "excitation_towards_negative_x",
                    complex,
                    &[("nw", nw), ("n", n)],
                )
            })
            .transpose()?;
        let metadata = |value, name, unit| -> PyResult<Option<f64>> {
            let argument = Argument { function: origin, name };
            argument
                .optional(value)?
                .map(|v| argument.positive(v, unit, false))
                .transpose()
        };
        let water_depth = metadata(water_depth, "water_depth", "m")?;
        let rho = metadata(rho, "rho", "kg/m³")?;
        let g = metadata(g, "g", "m/s²")?;
        let symmetry_tolerance = symmetry_tolerance_argument(origin, symmetry_tolerance)?;
        let source: Option<String> = Argument {
            function: origin,
            name: "source",
        }
        .optional(source)?;
        // Canonical order: permute every array.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| parsed[i]);
        let permute_matrix = |m: &nalgebra::DMatrix<f64>| {
            nalgebra::DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(order[i], order[j])])
        };
        let permute_vector = |v: &nalgebra::DVector<Complex64>| nalgebra::DVector::from_fn(v.len(), |i, _| v[order[i]]);
        let added_mass = convert::matrices(added_mass.extract::<PyReadonlyArray3<'_, f64>>()?);
        let radiation_damping = convert::matrices(radiation_damping.extract::<PyReadonlyArray3<'_, f64>>()?);
        let excitation = convert::vectors(excitation.extract::<PyReadonlyArray2<'_, Complex64>>()?);
        let stiffness = convert::matrix(stiffness.extract::<PyReadonlyArray2<'_, f64>>()?);
        let negative = negative
            .map(|x| x.extract::<PyReadonlyArray2<'_, Complex64>>().map(convert::vectors))
            .transpose()?;
        let inner = owc_core::HydroDatabase {
            dofs: order.iter().map(|&i| parsed[i]).collect(),
            omega_rad_s: omega,
            added_mass: added_mass.iter().map(permute_matrix).collect(),
            radiation_damping: radiation_damping.iter().map(permute_matrix).collect(),
            excitation: excitation.iter().map(permute_vector).collect(),
            excitation_towards_negative_x: negative.map(|list| list.iter().map(permute_vector).collect()),
            hydrostatic_stiffness: permute_matrix(&stiffness),
            added_mass_infinite_frequency: None,
            metadata: TableMetadata {
                water_depth_m: water_depth,
                water_density_kg_m3: rho,
                gravity_m_s2: g,
                notes: source.map(|s| vec![("source".to_string(), s)]).unwrap_or_default(),
            },
        };
        inner.check(&memory(), symmetry_tolerance).map_err(errors::to_py)?;
        Ok(HydroDatabase::new(inner))
    }

    /// Reads and checks an owc table file (docs/HYDRO_TABLE.md).
    #[staticmethod]
    #[pyo3(signature = (path, symmetry_tolerance=None))]
    fn read_table(path: &Bound<'_, PyAny>, symmetry_tolerance: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        const FUNCTION: &str = "HydroDatabase.read_table";
        let path = Argument {
            function: FUNCTION,
            name: "path",
        }
        .path(path)?;
        let symmetry_tolerance = symmetry_tolerance_argument(FUNCTION, symmetry_tolerance)?;
        let inner = owc_core::hydro::table::read_table(&path, symmetry_tolerance).map_err(errors::to_py)?;
        Ok(HydroDatabase {
            inner,
            sources: vec![path],
        })
    }

    /// Reads WAMIT output (`STEM.1`, `STEM.3` or `.2`, `STEM.hst`, `STEM.out` if present) with the
    /// same reader, hygiene stage and checks as case files (docs/HYDRO_FORMATS.md). `modes` maps
    /// owc DOF names to the files' mode numbers, e.g. ``{"surge": 1, "heave": 3, "pitch": 5,
    /// "piston": 7}``; ``length_scale`` is ULEN in m (default: the `.out`'s);
    /// ``reference_point`` the (x, z) in m the files' rotations are about (default (0, 0));
    /// ``heading`` 0 (default) or 180 degrees; ``iperout`` 1 (default) to 4;
    /// ``rotational_modes`` default [4, 5, 6]; ``rho`` (default 1000 kg/m³), ``g`` (default
    /// 9.81 m/s²) the values to re-dimensionalize with; ``water_depth`` m (for IPEROUT 4;
    /// default inf, deep water); ``hydrostatic_stiffness`` an (n, n) array over the mapped DOFs
    /// replacing the `.hst`. The hygiene and convention arguments are the case's fields of the
    /// same names: ``piston_mode`` "absolute" or "relative_to_hull" (default: detected from the
    /// hydrostatics), ``lid_centre_x`` m (the lid centre, for a relative piston with pitch),
    /// ``frequency_range`` [lo, hi] rad/s, ``irregular_frequencies`` "refuse" (default), "drop"
    /// or "interpolate", ``repair`` "none" (default) or "symmetrize"; what they changed is in
    /// :attr:`hygiene`. Every argument is read strictly (a bool is not a number, a float not a
    /// mode number: TypeError; a value out of range: ValueError, naming the argument).
    #[staticmethod]
    #[pyo3(signature = (stem, modes, *, length_scale=None, reference_point=None, heading=None, iperout=None,
        rotational_modes=None, rho=None, g=None, water_depth=None, hydrostatic_stiffness=None,
        symmetry_tolerance=None, piston_mode=None, lid_centre_x=None, frequency_range=None,
        irregular_frequencies=None, repair=None))]
    #[allow(clippy::too_many_arguments)]
    fn read_wamit(
        stem: &Bound<'_, PyAny>,
        modes: &Bound<'_, PyAny>,
        length_scale: Option<&Bound<'_, PyAny>>,
        reference_point: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        iperout: Option<&Bound<'_, PyAny>>,
        rotational_modes: Option<&Bound<'_, PyAny>>,
        rho: Option<&Bound<'_, PyAny>>,
        g: Option<&Bound<'_, PyAny>>,
        water_depth: Option<&Bound<'_, PyAny>>,
        hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
        piston_mode: Option<&Bound<'_, PyAny>>,
        lid_centre_x: Option<&Bound<'_, PyAny>>,
        frequency_range: Option<&Bound<'_, PyAny>>,
        irregular_frequencies: Option<&Bound<'_, PyAny>>,
        repair: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const FUNCTION: &str = "HydroDatabase.read_wamit";
        let argument = |name| Argument {
            function: FUNCTION,
            name,
        };
        let stem = argument("stem").path(stem)?;
        let cleaning = Cleaning {
            piston_mode,
            lid_centre_x,
            frequency_range,
            irregular_frequencies,
            repair,
        };
        let mut section = bem_section(
            FUNCTION,
            "wamit",
            &stem,
            modes,
            reference_point,
            heading,
            hydrostatic_stiffness,
            &cleaning,
        )?;
        section.length_scale_m = argument("length_scale").optional(length_scale)?;
        section.iperout = argument("iperout").optional::<WholeNumber>(iperout)?;
        section.rotational_modes = argument("rotational_modes").optional(rotational_modes)?;
        let number = |name, value, default| -> PyResult<f64> { Ok(argument(name).optional(value)?.unwrap_or(default)) };
        let mut environment = owc_core::Environment::with_depth(argument("water_depth").depth(number(
            "water_depth",
            water_depth,
            f64::INFINITY,
        )?)?);
        environment.water_density_kg_m3 = argument("rho").positive(
            number("rho", rho, owc_core::environment::WATER_DENSITY_KG_M3)?,
            "kg/m³",
            false,
        )?;
        environment.gravity_m_s2 =
            argument("g").positive(number("g", g, owc_core::environment::GRAVITY_M_S2)?, "m/s²", false)?;
        let symmetry_tolerance = symmetry_tolerance_argument(FUNCTION, symmetry_tolerance)?;
        let source = check_bem_section(FUNCTION, &section, &environment)?;
        let files = owc_core::hydro::wamit::WamitFiles::from_stem(&source.path);
        let inputs = [
            Some(files.radiation),
            Some(files.excitation),
            files.hydrostatics,
            files.report,
        ];
        read_bem_source(
            FUNCTION,
            &section,
            &environment,
            inputs.into_iter().flatten().collect(),
            symmetry_tolerance,
        )
    }

    /// Reads Nemoh output (`RadiationCoefficients.tec`, `ExcitationForce.tec`, `KH.dat` in the
    /// directory or its `results/` and `mesh/`), Nemoh's e^{−iωt} phases conjugated. `modes` maps
    /// owc DOF names to the files' mode numbers (zone order, 1-based); the other arguments as
    /// for `read_wamit`.
    #[staticmethod]
    #[pyo3(signature = (directory, modes, *, reference_point=None, heading=None, hydrostatic_stiffness=None,
        symmetry_tolerance=None, piston_mode=None, lid_centre_x=None, frequency_range=None,
        irregular_frequencies=None, repair=None))]
    #[allow(clippy::too_many_arguments)]
    fn read_nemoh(
        directory: &Bound<'_, PyAny>,
        modes: &Bound<'_, PyAny>,
        reference_point: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
        piston_mode: Option<&Bound<'_, PyAny>>,
        lid_centre_x: Option<&Bound<'_, PyAny>>,
        frequency_range: Option<&Bound<'_, PyAny>>,
        irregular_frequencies: Option<&Bound<'_, PyAny>>,
        repair: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const FUNCTION: &str = "HydroDatabase.read_nemoh";
        let cleaning = Cleaning {
            piston_mode,
            lid_centre_x,
            frequency_range,
            irregular_frequencies,
            repair,
        };
        // Nemoh's files are dimensional: the environment is not used to read them.
        let (section, environment, symmetry_tolerance) = file_section(
            FUNCTION,
            "nemoh",
            "directory",
            (directory, modes),
            (reference_point, heading, hydrostatic_stiffness, symmetry_tolerance),
            &cleaning,
        )?;
        let source = check_bem_section(FUNCTION, &section, &environment)?;
        let files = owc_core::hydro::nemoh::NemohFiles::from_directory(&source.path);
        let inputs = [Some(files.radiation), Some(files.excitation), files.hydrostatics];
        read_bem_source(
            FUNCTION,
            &section,
            &environment,
            inputs.into_iter().flatten().collect(),
            symmetry_tolerance,
        )
    }

    /// Reads a Capytaine dataset exported as NetCDF (`capytaine.export_dataset`, NetCDF4, or
    /// `separate_complex_values(ds).to_netcdf`, NetCDF3) with the engine's reader, hygiene stage
    /// and checks, as `format = "capytaine"` in a case (docs/HYDRO_FORMATS.md): `modes` maps owc
    /// DOF names to the dataset's `radiating_dof` numbers (1-based, in its order), e.g.
    /// ``{"surge": 1, "heave": 2, "pitch": 3, "piston": 4}``; the pitch is moved from the file's
    /// `rotation_center` to owc's origin (``reference_point``, if given, must agree); Capytaine's
    /// e^{−iωt} excitation is conjugated. ρ, g and depth are the file's (notes). The other
    /// arguments as for `read_wamit`. :func:`owc_py.hydro_from_capytaine` reads a dataset in
    /// memory (xarray) by the same conventions.
    #[staticmethod]
    #[pyo3(signature = (path, modes, *, reference_point=None, heading=None, hydrostatic_stiffness=None,
        symmetry_tolerance=None, piston_mode=None, lid_centre_x=None, frequency_range=None,
        irregular_frequencies=None, repair=None))]
    #[allow(clippy::too_many_arguments)]
    fn read_capytaine(
        path: &Bound<'_, PyAny>,
        modes: &Bound<'_, PyAny>,
        reference_point: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
        piston_mode: Option<&Bound<'_, PyAny>>,
        lid_centre_x: Option<&Bound<'_, PyAny>>,
        frequency_range: Option<&Bound<'_, PyAny>>,
        irregular_frequencies: Option<&Bound<'_, PyAny>>,
        repair: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        single_file(
            "HydroDatabase.read_capytaine",
            "capytaine",
            (path, modes),
            (reference_point, heading, hydrostatic_stiffness, symmetry_tolerance),
            Cleaning {
                piston_mode,
                lid_centre_x,
                frequency_range,
                irregular_frequencies,
                repair,
            },
        )
    }

    /// Reads a BEMIO `.h5` file (WEC-Sim's `writeBEMIOH5.m` layout) with the engine's reader,
    /// hygiene stage and checks, as `format = "bemio"` in a case (docs/HYDRO_FORMATS.md):
    /// `modes` maps owc DOF names to the run's DOF numbers (body 1's rigid modes 1–6, then its
    /// generalized modes: a WAMIT-made file keeps WAMIT's numbers, piston 7); ``reference_point``
    /// is the point the file's rotations are about (BEMIO records none; default (0, 0)). The
    /// other arguments as for `read_wamit`.
    #[staticmethod]
    #[pyo3(signature = (path, modes, *, reference_point=None, heading=None, hydrostatic_stiffness=None,
        symmetry_tolerance=None, piston_mode=None, lid_centre_x=None, frequency_range=None,
        irregular_frequencies=None, repair=None))]
    #[allow(clippy::too_many_arguments)]
    fn read_bemio(
        path: &Bound<'_, PyAny>,
        modes: &Bound<'_, PyAny>,
        reference_point: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
        piston_mode: Option<&Bound<'_, PyAny>>,
        lid_centre_x: Option<&Bound<'_, PyAny>>,
        frequency_range: Option<&Bound<'_, PyAny>>,
        irregular_frequencies: Option<&Bound<'_, PyAny>>,
        repair: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        single_file(
            "HydroDatabase.read_bemio",
            "bemio",
            (path, modes),
            (reference_point, heading, hydrostatic_stiffness, symmetry_tolerance),
            Cleaning {
                piston_mode,
                lid_centre_x,
                frequency_range,
                irregular_frequencies,
                repair,
            },
        )
    }

    /// Reads an ANSYS AQWA `.AH1` hydrodynamic database (or the run's `.LIS` or stem: the `.AH1`
    /// beside it, else the listing `.LIS` itself, to its printed digits) with the engine's reader, hygiene stage and checks, as `format = "aqwa"` in a
    /// case (docs/HYDRO_FORMATS.md): `modes` numbers structure k's six DOFs 6k−5 … 6k (owc's
    /// surge, heave, pitch one structure's X, Z, RY; a piston another structure's Z); AQWA's
    /// phase lag after the crest at the COG and its coefficients about the COG are moved to
    /// owc's e^{+iωt} about the origin. The other arguments as for `read_wamit`.
    #[staticmethod]
    #[pyo3(signature = (path, modes, *, reference_point=None, heading=None, hydrostatic_stiffness=None,
        symmetry_tolerance=None, piston_mode=None, lid_centre_x=None, frequency_range=None,
        irregular_frequencies=None, repair=None))]
    #[allow(clippy::too_many_arguments)]
    fn read_aqwa(
        path: &Bound<'_, PyAny>,
        modes: &Bound<'_, PyAny>,
        reference_point: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        hydrostatic_stiffness: Option<&Bound<'_, PyAny>>,
        symmetry_tolerance: Option<&Bound<'_, PyAny>>,
        piston_mode: Option<&Bound<'_, PyAny>>,
        lid_centre_x: Option<&Bound<'_, PyAny>>,
        frequency_range: Option<&Bound<'_, PyAny>>,
        irregular_frequencies: Option<&Bound<'_, PyAny>>,
        repair: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        single_file(
            "HydroDatabase.read_aqwa",
            "aqwa",
            (path, modes),
            (reference_point, heading, hydrostatic_stiffness, symmetry_tolerance),
            Cleaning {
                piston_mode,
                lid_centre_x,
                frequency_range,
                irregular_frequencies,
                repair,
            },
        )
    }

    /// What the hygiene stage changed when the database was read (docs/HYDRO_FORMATS.md,
    /// "Hygiene"): one line per frequency dropped or interpolated and per repair, in order; empty
    /// when nothing was changed (and for tables, arrays and cases, whose reports are elsewhere).
    #[getter]
    fn hygiene(&self) -> Vec<String> {
        self.inner
            .metadata
            .notes
            .iter()
            .filter(|(key, _)| key == "hygiene")
            .map(|(_, line)| line.clone())
            .collect()
    }

    /// The irregular frequencies (or defects like them) owc's reader finds in the database, lowest
    /// first, as (ω rad/s, evidence) pairs: what a case's `hydrodynamics.irregular_frequencies`
    /// refuses by default (docs/HYDRO_FORMATS.md, "Hygiene"). ``definiteness_tolerance`` is the
    /// case's symmetry tolerance (the largest negative eigenvalue of the scaled B accepted).
    #[pyo3(signature = (definiteness_tolerance))]
    fn irregular_frequencies(&self, definiteness_tolerance: &Bound<'_, PyAny>) -> PyResult<Vec<(f64, String)>> {
        let argument = Argument {
            function: "HydroDatabase.irregular_frequencies",
            name: "definiteness_tolerance",
        };
        let tolerance = argument.positive(argument.extract::<f64>(definiteness_tolerance)?, "", true)?;
        Ok(
            owc_core::hydro::hygiene::find_irregular_frequencies(&self.inner, tolerance)
                .into_iter()
                .map(|found| (found.omega_rad_s, found.evidence))
                .collect(),
        )
    }

    /// Writes the database as WAMIT files `STEM.1`, `STEM.3`, `STEM.hst` and `STEM.out` (ULEN =
    /// 1 m; owc's surge, heave, pitch, piston as WAMIT modes 1, 3, 5, 7), normalized with ``rho``
    /// (kg/m³) and ``g`` (m/s²) (default: the table's metadata); ``water_depth`` in m (> 0, inf:
    /// deep water; default: the table's). ``description`` goes into the `.out` header. All four
    /// files or none are written; a stem that is empty, a directory or starts with a dot (hidden
    /// files), or files the database was read from, are refused (ValueError).
    #[pyo3(signature = (stem, *, rho=None, g=None, water_depth=None, description=None))]
    fn write_wamit(
        &self,
        stem: &Bound<'_, PyAny>,
        rho: Option<&Bound<'_, PyAny>>,
        g: Option<&Bound<'_, PyAny>>,
        water_depth: Option<&Bound<'_, PyAny>>,
        description: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        const FUNCTION: &str = "HydroDatabase.write_wamit";
        let argument = |name| Argument {
            function: FUNCTION,
            name,
        };
        let stem_argument = argument("stem");
        let stem = stem_argument.output_path(stem, true)?;
        let with_extension = |ext: &str| {
            let mut path = stem.clone().into_os_string();
            path.push(".");
            path.push(ext);
            PathBuf::from(path)
        };
        let paths = ["1", "3", "hst", "out"].map(with_extension);
        arguments::refuse_overwriting_inputs(stem_argument, &paths, &self.sources)?;
        let meta = &self.inner.metadata;
        let rho = argument("rho")
            .optional(rho)?
            .or(meta.water_density_kg_m3)
            .ok_or_else(|| argument("rho").invalid("the database states no water density: pass rho= in kg/m³"))?;
        let rho = argument("rho").positive(rho, "kg/m³", false)?;
        let g = argument("g")
            .optional(g)?
            .or(meta.gravity_m_s2)
            .ok_or_else(|| argument("g").invalid("the database states no gravity: pass g= in m/s²"))?;
        let g = argument("g").positive(g, "m/s²", false)?;
        let water_depth = match argument("water_depth").optional(water_depth)? {
            Some(h) => Some(argument("water_depth").depth(h)?).filter(|h: &f64| h.is_finite()),
            None => meta.water_depth_m,
        };
        let description: Option<String> = argument("description").optional(description)?;
        let description = description.as_deref().unwrap_or("written by owc_py");
        let output = owc_core::hydro::wamit::format_wamit(&self.inner, rho, g, water_depth, description);
        let [radiation, excitation, hydrostatics, report] = paths;
        let files = [
            (radiation, output.radiation.as_str()),
            (excitation, output.excitation.as_str()),
            (hydrostatics, output.hydrostatics.as_str()),
            (report, output.report.as_str()),
        ];
        arguments::write_all_or_nothing(stem_argument, &files)
    }

    /// Writes the database as an owc table file (not over the file it was read from).
    fn write_table(&self, path: &Bound<'_, PyAny>) -> PyResult<()> {
        let argument = Argument {
            function: "HydroDatabase.write_table",
            name: "path",
        };
        let path = argument.output_path(path, false)?;
        arguments::refuse_overwriting_inputs(argument, std::slice::from_ref(&path), &self.sources)?;
        let text = owc_core::hydro::table::format_table(&self.inner);
        arguments::write_all_or_nothing(argument, &[(path, text.as_str())])
    }

    /// DOF names, canonical order.
    #[getter]
    fn dofs(&self) -> Vec<&'static str> {
        self.inner.dofs.iter().map(|d| d.name()).collect()
    }

    /// Frequencies ω, rad/s.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_vec(py, self.inner.omega_rad_s.clone())
    }

    /// Added mass (nw, n, n), kg, kg·m, kg·m².
    #[getter]
    fn added_mass<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        convert::matrices_to_numpy(py, &self.inner.added_mass)
    }

    /// Radiation damping (nw, n, n), N·s/m, N·s, N·m·s/rad.
    #[getter]
    fn radiation_damping<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        convert::matrices_to_numpy(py, &self.inner.radiation_damping)
    }

    /// Excitation per unit amplitude, waves towards +x (nw, n), complex, N/m or N·m/m, e^{+iωt}.
    #[getter]
    fn excitation<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<Complex64>> {
        convert::vectors_to_numpy(py, &self.inner.excitation)
    }

    /// Excitation for waves towards −x, if known.
    #[getter]
    fn excitation_towards_negative_x<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<Complex64>>> {
        self.inner
            .excitation_towards_negative_x
            .as_ref()
            .map(|x| convert::vectors_to_numpy(py, x))
    }

    /// Hydrostatic stiffness (n, n), SI.
    #[getter]
    fn hydrostatic_stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::matrix_to_numpy(py, &self.inner.hydrostatic_stiffness)
    }

    /// Water depth the coefficients belong to, m (None if unknown).
    #[getter]
    fn water_depth(&self) -> Option<f64> {
        self.inner.metadata.water_depth_m
    }

    /// The table text (what `write_table` writes).
    fn to_table_string(&self) -> String {
        owc_core::hydro::table::format_table(&self.inner)
    }

    /// Rebuilds a database from `to_table_string()` (exact: numbers round-trip).
    #[staticmethod]
    #[pyo3(signature = (text, symmetry_tolerance=None))]
    fn from_table_string(text: &Bound<'_, PyAny>, symmetry_tolerance: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        const FUNCTION: &str = "HydroDatabase.from_table_string";
        let text: String = Argument {
            function: FUNCTION,
            name: "text",
        }
        .extract(text)?;
        let symmetry_tolerance = symmetry_tolerance_argument(FUNCTION, symmetry_tolerance)?;
        let origin = PathBuf::from("<table string>");
        let inner = owc_core::hydro::table::parse_table(&text, &origin).map_err(errors::to_py)?;
        inner.check(&origin, symmetry_tolerance).map_err(errors::to_py)?;
        Ok(HydroDatabase::new(inner))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let constructor = py.get_type::<HydroDatabase>().getattr("from_table_string")?;
        let args = PyTuple::new(
            py,
            [
                slf.get().to_table_string().into_pyobject(py)?.into_any(),
                1.0f64.into_pyobject(py)?.into_any(),
            ],
        )?;
        PyTuple::new(py, [constructor, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let (lo, hi) = self.inner.frequency_range();
        format!(
            "HydroDatabase(dofs={:?}, {} frequencies from {lo} to {hi} rad/s)",
            self.dofs(),
            self.inner.omega_rad_s.len()
        )
    }

    /// Metadata notes as a dict.
    #[getter]
    fn notes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (k, v) in &self.inner.metadata.notes {
            dict.set_item(k, v)?;
        }
        Ok(dict)
    }
}
