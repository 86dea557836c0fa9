"""Results as xarray Datasets: dims ``model``, ``omega`` (and ``dof``), units in attributes."""
from __future__ import annotations

import numpy as np

from ._owc import columns as _columns

_DOFS = ("surge", "heave", "pitch", "piston")
_PER_DOF = {
    "amplitude": ("displacement_amplitude", "amplitude |ξ̂| of the DOF (m, or rad for pitch)"),
    "phase_rad": ("displacement_phase", "phase of the DOF against the incident wave at x = 0, rad"),
    "added_mass_coefficient": ("added_mass_coefficient", "seed's m* (pitch scale ρl⁵)"),
    "radiation_damping_coefficient": ("radiation_damping_coefficient", "seed's c* (pitch scale ρl⁵)"),
    "impedance_coefficient": ("impedance_coefficient", "seed's |Z*|"),
}


def to_dataset(result: dict, kind: str = "frequency_domain"):
    """Turns ``Case.run_frequency_domain()`` (or the rows of ``run_time_domain()``, kind
    ``"time_domain"``) into an ``xarray.Dataset`` with dims ``model`` and ``omega`` (rad/s), and
    ``dof`` for the per-DOF quantities; every variable carries ``units`` and ``long_name``."""
    import xarray as xr

    table = {name: (unit, description) for name, unit, description in _columns(kind)}
    models = list(dict.fromkeys(result["model"]))
    omegas = np.unique(result["omega_rad_s"])
    index = {(m, w): i for i, (m, w) in enumerate(zip(result["model"], result["omega_rad_s"]))}

    def grid(values):
        out = np.full((len(models), len(omegas)), np.nan)
        for a, m in enumerate(models):
            for b, w in enumerate(omegas):
                i = index.get((m, w))
                if i is not None:
                    out[a, b] = values[i]
        return out

    data_vars = {}
    per_dof_columns = set()
    for suffix, (var, description) in _PER_DOF.items():
        names = [n for d in _DOFS for n in table if n.startswith(d + "_") and n[len(d) + 1:].startswith(suffix)]
        if len(names) != len(_DOFS):
            continue
        per_dof_columns.update(names)
        stacked = np.stack([grid(np.asarray(result[n], dtype=float)) for n in names], axis=-1)
        units = sorted({table[n][0] for n in names})
        data_vars[var] = (("model", "omega", "dof"), stacked, {"units": "/".join(units), "long_name": description})
    for name, (unit, description) in table.items():
        if name in ("model", "omega_rad_s") or name in per_dof_columns:
            continue
        data_vars[name] = (("model", "omega"), grid(np.asarray(result[name], dtype=float)), {"units": unit, "long_name": description})
    return xr.Dataset(
        data_vars,
        coords={
            "model": models,
            "omega": ("omega", omegas, {"units": "rad/s", "long_name": "wave frequency"}),
            "dof": list(_DOFS),
        },
    )
