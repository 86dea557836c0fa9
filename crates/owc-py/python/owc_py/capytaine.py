"""Hydrodynamic databases from Capytaine datasets (``solver.fill_dataset`` or its NetCDF export).

Every failure is a ``TypeError`` (the wrong kind of object) or a ``ValueError`` (the right kind,
the wrong content: a missing variable or DOF, an impossible value) whose message says what was
expected and what the dataset holds.
"""
from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from ._owc import HydroDatabase

_DEFAULT_NAMES = {"surge": "Surge", "heave": "Heave", "pitch": "Pitch"}
_OWC_DOFS = ("surge", "heave", "pitch", "piston")
_REQUIRED_VARIABLES = ("added_mass", "radiation_damping", "excitation_force")
_PREFIX = "capytaine dataset"


def _open(dataset):
    """The dataset itself, or the one in a NetCDF file (NetCDF3, or NetCDF4 through netCDF4)."""
    import xarray as xr

    if isinstance(dataset, xr.Dataset):
        return dataset, _PREFIX
    if not isinstance(dataset, (str, os.PathLike)):
        raise TypeError(
            f"{_PREFIX}: expected an xarray.Dataset (from capytaine's fill_dataset) or the path of its "
            f"NetCDF export, got {type(dataset).__name__}"
        )
    path = os.fspath(dataset)
    label = f"{_PREFIX} {path}"
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{label}: no such file")
    try:
        # Read it whole and close the file (no handle left open behind the database).
        with xr.open_dataset(path) as opened:
            return opened.load(), label
    except Exception as error:  # xarray raises ValueError, OSError or backend-specific errors
        raise ValueError(
            f"{label}: cannot be read as NetCDF (NetCDF3, or NetCDF4 with the netCDF4 package installed): {error}"
        ) from error


def _complex(variable):
    """Complex values of a variable, joining NetCDF's ``complex`` dim ("re", "im") if present."""
    if "complex" in variable.dims:
        return variable.sel(complex="re").values + 1j * variable.sel(complex="im").values
    return np.asarray(variable.values)


def _dof_map(names, piston, label):
    """owc DOF name → Capytaine dof name: the piston by its exact name, the hull DOFs by the
    Capytaine rigid-body names (``Surge``, ``hull__Surge``…)."""
    if piston is not None:
        if not isinstance(piston, str):
            raise TypeError(f"{label}: `piston` must be a dof name (str), got {type(piston).__name__}")
        if piston not in names:
            raise ValueError(f"{label}: no dof named {piston!r} (the piston); the dataset's dofs are {names}")
    mapping = {}
    for owc_name, suffix in _DEFAULT_NAMES.items():
        found = [n for n in names if n == suffix or n.endswith("__" + suffix)]
        found = [n for n in found if n != piston]
        if len(found) > 1:
            raise ValueError(f"{label}: several dofs match {suffix!r}: {found}; pass dofs={{'{owc_name}': ...}}")
        if found:
            mapping[owc_name] = found[0]
    if piston is not None:
        mapping["piston"] = piston
    if not mapping:
        raise ValueError(
            f"{label}: no dof named Surge, Heave or Pitch (or <body>__Surge, …) and no piston given; "
            f"the dataset's dofs are {names}; pass piston= or dofs="
        )
    return mapping


def _explicit_map(dofs, names, label):
    """The user's {owc name: Capytaine name} map, checked."""
    if not isinstance(dofs, Mapping):
        raise TypeError(f"{label}: `dofs` must be a dict {{owc DOF: capytaine dof}}, got {type(dofs).__name__}")
    mapping = {}
    for owc_name, cpt_name in dofs.items():
        if owc_name not in _OWC_DOFS:
            raise ValueError(f"{label}: `dofs` key {owc_name!r} is not an owc DOF; expected one of {list(_OWC_DOFS)}")
        if not isinstance(cpt_name, str):
            raise TypeError(f"{label}: `dofs[{owc_name!r}]` must be a dof name (str), got {type(cpt_name).__name__}")
        if cpt_name not in names:
            raise ValueError(f"{label}: `dofs[{owc_name!r}]`: no dof named {cpt_name!r}; the dataset's dofs are {names}")
        mapping[owc_name] = cpt_name
    if len(set(mapping.values())) != len(mapping):
        raise ValueError(f"{label}: `dofs` maps two owc DOFs to the same capytaine dof: {mapping}")
    if not mapping:
        raise ValueError(f"{label}: `dofs` is empty")
    return mapping


def _check_structure(ds, label):
    """The variables and coordinates the import reads; their dims."""
    missing = [v for v in _REQUIRED_VARIABLES if v not in ds.variables]
    missing += [c for c in ("omega", "radiating_dof", "influenced_dof") if c not in ds.variables]
    if missing:
        raise ValueError(
            f"{label}: missing variable(s) {missing}; a capytaine dataset from fill_dataset has "
            f"{list(_REQUIRED_VARIABLES)} over omega, influenced_dof, radiating_dof; this one has "
            f"{sorted(str(v) for v in ds.variables)}"
        )
    if ds["omega"].ndim != 1:
        raise ValueError(f"{label}: `omega` must be one-dimensional, got dims {ds['omega'].dims}")
    frequency_dim = ds["omega"].dims[0]
    expected = {
        "added_mass": {frequency_dim, "influenced_dof", "radiating_dof"},
        "radiation_damping": {frequency_dim, "influenced_dof", "radiating_dof"},
        "excitation_force": {frequency_dim, "influenced_dof"},
    }
    for name, dims in expected.items():
        have = set(ds[name].dims) - {"complex"}
        if not dims <= have:
            raise ValueError(f"{label}: `{name}` must have dims {sorted(dims)}, got {list(ds[name].dims)}")
        extra = [d for d in have - dims - {"wave_direction"} if ds.sizes[d] > 1]
        if extra:
            raise ValueError(
                f"{label}: `{name}` varies along {extra} too; select one value first (dataset.sel(...))"
            )
    omega = np.asarray(ds["omega"].values, dtype=float)
    if omega.size == 0:
        raise ValueError(f"{label}: `omega` holds no frequency")
    bad = np.flatnonzero(~(np.isfinite(omega) & (omega > 0)))
    if bad.size:
        raise ValueError(f"{label}: `omega`[{bad[0]}] = {omega[bad[0]]} rad/s: frequencies must be finite and > 0")
    if np.unique(omega).size != omega.size:
        raise ValueError(f"{label}: `omega` repeats a frequency: {sorted(omega)} rad/s")
    return frequency_dim, omega


def _squeeze(variable, keep):
    """Drops length-1 dims other than `keep` (e.g. a one-value water_depth dim)."""
    extra = [d for d in variable.dims if d not in keep and variable.sizes[d] == 1]
    return variable.isel({d: 0 for d in extra}) if extra else variable


def _scalar(ds, name, label):
    """A scalar coordinate or variable (water_depth, rho, g), or None if absent."""
    if name not in ds.variables:
        return None
    values = np.atleast_1d(np.asarray(ds[name].values, dtype=float)).ravel()
    if values.size != 1:
        raise ValueError(f"{label}: `{name}` holds {values.size} values {values}; select one first (dataset.sel(...))")
    return float(values[0])


def _rotation_center(ds, pitch_dof, given, label):
    """(x, y, z) of the point the dataset's pitch is about, m (PHYSICS.md §10).

    Capytaine stores it as `rotation_center` over `space_coordinate`, per `body` for a Multibody
    (the pitch dof ``hull__Pitch`` belongs to body ``hull``)."""
    if given is not None:
        given = _numbers(given, "rotation_center", label)
        if given.shape != (3,) or not np.all(np.isfinite(given)):
            raise ValueError(f"{label}: `rotation_center` must be three finite numbers (x, y, z) in m, got {given}")
    if "rotation_center" not in ds.variables:
        if given is None:
            raise ValueError(
                f"{label}: no `rotation_center` in the dataset, so the point its pitch is about is unknown; "
                "pass rotation_center=(x, y, z) in m"
            )
        return given
    rc = ds["rotation_center"]
    if "body" in rc.dims:
        bodies = [str(b) for b in rc["body"].values]
        body = pitch_dof.split("__")[0] if "__" in pitch_dof else None
        if body not in bodies:
            raise ValueError(
                f"{label}: the pitch dof {pitch_dof!r} names no body of `rotation_center` (bodies {bodies}); "
                "pass rotation_center=(x, y, z) in m"
            )
        rc = rc.isel(body=bodies.index(body))
    if "space_coordinate" in rc.coords:
        rc = rc.sel(space_coordinate=["x", "y", "z"])
    centre = np.asarray(rc.values, dtype=float).ravel()
    if centre.shape != (3,) or not np.all(np.isfinite(centre)):
        raise ValueError(f"{label}: `rotation_center` of the pitch dof {pitch_dof!r} is {centre}, not three finite numbers")
    if given is not None and not np.allclose(given, centre, rtol=0.0, atol=1e-12):
        raise ValueError(f"{label}: rotation_center={tuple(given.tolist())} m given, but the dataset says {tuple(centre.tolist())} m")
    return centre


def _numbers(value, name, label):
    """An array-like of numbers as float64: a bool (which numpy would read as 0 or 1, also inside a
    list of floats), text or another object is a TypeError naming the argument."""
    objects = np.asarray(value, dtype=object)
    for index, item in np.ndenumerate(objects):
        if isinstance(item, (bool, np.bool_)) or not isinstance(item, (int, float, np.integer, np.floating)):
            where = f"[{', '.join(map(str, index))}]" if objects.ndim else ""
            raise TypeError(f"{label}: `{name}`{where}: expected a number, got {type(item).__name__} {item!r:.40}")
    return np.asarray(value, dtype=float)


def _reference_transform(order, centre, label):
    """T with ξ_c = T ξ_0: owc's coordinates (pitch about (x, z) = (0, 0)) to the dataset's (pitch
    about the rotation centre c), or None when c is already the reference point.

    A pitch θ about c moves a point p by θ ŷ × (p − c) = θ (p_z − c_z, 0, −(p_x − c_x)) (positive
    pitch moves +x points down in both owc and Capytaine). The same motion about the origin is
    θ ŷ × p plus a translation: surge_c = surge_0 + c_z θ, heave_c = heave_0 − c_x θ, θ_c = θ_0.
    Forces transform by Tᵀ (virtual work), so A_0 = Tᵀ A_c T, B_0 = Tᵀ B_c T, X_0 = Tᵀ X_c; the
    piston is a generalized mode, untouched, but its couplings with pitch change through T."""
    cx, cz = float(centre[0]), float(centre[2])
    if cx == 0.0 and cz == 0.0:
        return None
    if "pitch" not in order:
        return None
    n = len(order)
    t = np.eye(n)
    p = order.index("pitch")
    for dof, shift in (("surge", cz), ("heave", -cx)):
        if shift == 0.0:
            continue
        if dof not in order:
            raise ValueError(
                f"{label}: pitch is about rotation_center (x, z) = ({cx}, {cz}) m; moving it to owc's "
                f"reference point (0, 0) needs {dof}, which the import leaves out; include it (dofs=)"
            )
        t[order.index(dof), p] = shift
    return t


def hydro_from_capytaine(
    dataset,
    *,
    piston=None,
    dofs=None,
    hydrostatic_stiffness=None,
    rotation_center=None,
    symmetry_tolerance=0.05,
):
    """Builds a :class:`HydroDatabase` from a Capytaine dataset (xarray, or a NetCDF path).

    - ``dataset``: ``solver.fill_dataset(...)`` or the path of its export
      (``capytaine.export_dataset(path, ds)``; NetCDF3, or NetCDF4 read through the netCDF4 package);
    - ``piston``: the Capytaine dof name of the water-column piston (e.g. ``"piston__Heave"``);
    - ``dofs``: an explicit {owc name: Capytaine name} map, instead of the automatic one;
    - ``hydrostatic_stiffness``: an (n, n) array in owc DOF order, SI (N/m, N, N·m/rad), about
      owc's reference point (x, z) = (0, 0); default: the dataset's ``hydrostatic_stiffness`` if
      present (moved to the reference point like A), else zeros;
    - ``rotation_center``: (x, y, z) in m, the point the dataset's pitch is about, needed only when
      the dataset does not record it (Capytaine ≥ 2 does: coordinate ``rotation_center``).

    The pitch of the dataset is about its ``rotation_center``; owc's pitch is about (x, z) = (0, 0)
    (PHYSICS.md §1, §10). The coefficients are moved there exactly: A_0 = Tᵀ A_c T, B_0 = Tᵀ B_c T,
    X_0 = Tᵀ X_c (and C_0 = Tᵀ C_c T for the dataset's stiffness, exact about a floating
    equilibrium), with T[surge, pitch] = c_z, T[heave, pitch] = −c_x. A dataset about the origin
    is imported unchanged.

    Capytaine's time convention is e^{−iωt}: the excitation is conjugated into owc's e^{+iωt}
    (PHYSICS.md §1, §10). Waves towards +x are ``wave_direction = 0``, towards −x ``π``.
    The result is checked like a table file (symmetry, positive damping, no NaN).

    Raises ``TypeError`` for the wrong kind of object, ``ValueError`` for a missing variable or
    dof (the message lists what the dataset has) or a value the table checks refuse,
    ``FileNotFoundError`` for a path that does not exist."""
    ds, label = _open(dataset)
    frequency_dim, omega = _check_structure(ds, label)
    names = [str(n) for n in ds["radiating_dof"].values]
    influenced = [str(n) for n in ds["influenced_dof"].values]
    mapping = _explicit_map(dofs, names, label) if dofs is not None else _dof_map(names, piston, label)
    for owc_name, cpt_name in mapping.items():
        if cpt_name not in influenced:
            raise ValueError(f"{label}: dof {cpt_name!r} ({owc_name}) is not an influenced_dof; those are {influenced}")
    order = [d for d in _OWC_DOFS if d in mapping]
    cpt = [mapping[d] for d in order]
    sort = np.argsort(omega)

    def matrix(name):
        v = _squeeze(ds[name], (frequency_dim, "influenced_dof", "radiating_dof"))
        v = v.sel(radiating_dof=cpt, influenced_dof=cpt)
        # Capytaine: [omega, radiating, influenced]; owc: row = force (influenced), column = motion.
        return np.real(v.transpose(frequency_dim, "influenced_dof", "radiating_dof").values)[sort]

    def excitation(direction):
        v = _squeeze(ds["excitation_force"], (frequency_dim, "influenced_dof", "wave_direction", "complex"))
        # A wave_direction dim, or one direction left as a scalar coordinate by .sel(); none: 0.
        directions = np.atleast_1d(np.asarray(ds["wave_direction"].values, dtype=float)) if "wave_direction" in ds.variables else np.zeros(1)
        match = np.isclose(np.mod(directions + 1e-9, 2 * np.pi) - 1e-9, direction, rtol=0.0, atol=1e-9)
        if not match.any():
            return None
        if "wave_direction" in v.dims:
            v = v.isel(wave_direction=int(np.argmax(match)))
        v = v.sel(influenced_dof=cpt).transpose(frequency_dim, "influenced_dof", *[d for d in v.dims if d == "complex"])
        return np.conj(_complex(v))[sort]

    added_mass = matrix("added_mass")
    radiation_damping = matrix("radiation_damping")
    towards_positive_x = excitation(0.0)
    if towards_positive_x is None:
        directions = np.atleast_1d(np.asarray(ds["wave_direction"].values, dtype=float)).tolist() if "wave_direction" in ds.variables else []
        raise ValueError(f"{label}: no wave_direction 0 (waves towards +x); the dataset's directions are {directions} rad")
    towards_negative_x = excitation(np.pi)

    stiffness_from_dataset = hydrostatic_stiffness is None and "hydrostatic_stiffness" in ds.variables
    if hydrostatic_stiffness is None:
        if stiffness_from_dataset:
            hs = _squeeze(ds["hydrostatic_stiffness"], ("influenced_dof", "radiating_dof"))
            hs = hs.sel(radiating_dof=cpt, influenced_dof=cpt)
            hydrostatic_stiffness = np.real(hs.transpose("influenced_dof", "radiating_dof").values)
        else:
            hydrostatic_stiffness = np.zeros((len(cpt), len(cpt)))

    if "pitch" in mapping:
        t = _reference_transform(order, _rotation_center(ds, mapping["pitch"], rotation_center, label), label)
        if t is not None:
            added_mass = t.T @ added_mass @ t
            radiation_damping = t.T @ radiation_damping @ t
            towards_positive_x = towards_positive_x @ t
            if towards_negative_x is not None:
                towards_negative_x = towards_negative_x @ t
            if stiffness_from_dataset:
                hydrostatic_stiffness = t.T @ hydrostatic_stiffness @ t

    depth = _scalar(ds, "water_depth", label)
    return HydroDatabase.from_arrays(
        order,
        omega[sort],
        np.ascontiguousarray(added_mass),
        np.ascontiguousarray(radiation_damping),
        np.ascontiguousarray(towards_positive_x),
        hydrostatic_stiffness,  # as given: from_arrays reads it strictly
        excitation_towards_negative_x=None if towards_negative_x is None else np.ascontiguousarray(towards_negative_x),
        # Capytaine writes deep water as water_depth = inf: owc's "unknown / not a finite depth".
        water_depth=None if depth is None or np.isposinf(depth) else depth,
        rho=_scalar(ds, "rho", label),
        g=_scalar(ds, "g", label),
        source="Capytaine dataset via owc_py.hydro_from_capytaine",
        symmetry_tolerance=symmetry_tolerance,
    )
