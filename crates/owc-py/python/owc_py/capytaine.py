"""Hydrodynamic databases from Capytaine datasets (``solver.fill_dataset`` or its NetCDF export)."""
from __future__ import annotations

import numpy as np

from ._owc import HydroDatabase

_DEFAULT_NAMES = {"surge": "Surge", "heave": "Heave", "pitch": "Pitch"}


def _complex(variable):
    """Complex values of a variable, joining NetCDF's ``complex`` dim ("re", "im") if present."""
    if "complex" in variable.dims:
        return variable.sel(complex="re").values + 1j * variable.sel(complex="im").values
    return np.asarray(variable.values)


def _dof_map(names, piston):
    """owc DOF name → Capytaine dof name: the piston by its exact name, the hull DOFs by the
    Capytaine rigid-body names (``Surge``, ``hull__Surge``…)."""
    mapping = {}
    for owc_name, suffix in _DEFAULT_NAMES.items():
        found = [n for n in names if n == suffix or n.endswith("__" + suffix)]
        found = [n for n in found if n != piston]
        if len(found) > 1:
            raise ValueError(f"capytaine dataset: several dofs match {suffix!r}: {found}; pass dofs=")
        if found:
            mapping[owc_name] = found[0]
    if piston is not None:
        if piston not in names:
            raise ValueError(f"capytaine dataset: no dof named {piston!r} (the piston); dofs are {list(names)}")
        mapping["piston"] = piston
    return mapping


def hydro_from_capytaine(dataset, *, piston=None, dofs=None, hydrostatic_stiffness=None, symmetry_tolerance=0.05):
    """Builds a :class:`HydroDatabase` from a Capytaine dataset (xarray, or a NetCDF path).

    - ``piston``: the Capytaine dof name of the water-column piston (e.g. ``"piston__Heave"``);
    - ``dofs``: an explicit {owc name: Capytaine name} map, instead of the automatic one;
    - ``hydrostatic_stiffness``: an (n, n) array in owc DOF order, SI; default: the dataset's
      ``hydrostatic_stiffness`` if present, else zeros.

    Capytaine's time convention is e^{−iωt}: the excitation is conjugated into owc's e^{+iωt}
    (PHYSICS.md §1, §10). Waves towards +x are ``wave_direction = 0``, towards −x ``π``.
    The result is checked like a table file (symmetry, positive damping, no NaN)."""
    import xarray as xr

    if not isinstance(dataset, xr.Dataset):
        dataset = xr.open_dataset(dataset)
    names = [str(n) for n in dataset["radiating_dof"].values]
    mapping = dict(dofs) if dofs is not None else _dof_map(names, piston)
    order = [d for d in ("surge", "heave", "pitch", "piston") if d in mapping]
    cpt = [mapping[d] for d in order]
    omega = np.asarray(dataset["omega"].values, dtype=float)
    sort = np.argsort(omega)

    def matrix(name):
        v = dataset[name].sel(radiating_dof=cpt, influenced_dof=cpt)
        # Capytaine: [omega, radiating, influenced]; owc: row = force (influenced), column = motion.
        return np.real(v.transpose("omega", "influenced_dof", "radiating_dof").values)[sort]

    def excitation(direction):
        v = dataset["excitation_force"]
        if "wave_direction" in v.dims:
            directions = np.asarray(dataset["wave_direction"].values, dtype=float)
            match = np.isclose(np.mod(directions, 2 * np.pi), direction)
            if not match.any():
                return None
            v = v.isel(wave_direction=int(np.argmax(match)))
        elif direction != 0.0:
            return None
        return np.conj(_complex(v.sel(influenced_dof=cpt).transpose("omega", "influenced_dof", *[d for d in v.dims if d == "complex"])))[sort]

    if hydrostatic_stiffness is None:
        if "hydrostatic_stiffness" in dataset:
            hs = dataset["hydrostatic_stiffness"].sel(radiating_dof=cpt, influenced_dof=cpt)
            hydrostatic_stiffness = np.real(hs.transpose("influenced_dof", "radiating_dof").values)
        else:
            hydrostatic_stiffness = np.zeros((len(cpt), len(cpt)))
    depth = float(np.atleast_1d(dataset["water_depth"].values)[0]) if "water_depth" in dataset.coords or "water_depth" in dataset else None
    rho = float(np.atleast_1d(dataset["rho"].values)[0]) if "rho" in dataset.coords or "rho" in dataset else None
    g = float(np.atleast_1d(dataset["g"].values)[0]) if "g" in dataset.coords or "g" in dataset else None
    negative = excitation(np.pi)
    return HydroDatabase.from_arrays(
        order,
        omega[sort],
        np.ascontiguousarray(matrix("added_mass")),
        np.ascontiguousarray(matrix("radiation_damping")),
        np.ascontiguousarray(excitation(0.0)),
        np.ascontiguousarray(np.asarray(hydrostatic_stiffness, dtype=float)),
        excitation_towards_negative_x=None if negative is None else np.ascontiguousarray(negative),
        water_depth=None if depth is None or not np.isfinite(depth) else depth,
        rho=rho,
        g=g,
        source="Capytaine dataset via owc_py.hydro_from_capytaine",
        symmetry_tolerance=symmetry_tolerance,
    )
