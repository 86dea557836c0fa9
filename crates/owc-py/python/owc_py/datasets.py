"""Results as xarray Datasets: dims ``model``, ``omega`` (and ``dof``) for regular waves, ``model``,
``hm0``, ``te`` (and ``dof``) for a power matrix; units and long names in attributes."""
from __future__ import annotations

from collections.abc import Mapping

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
    ``dof`` for the per-DOF quantities; every variable carries ``units`` and ``long_name``.

    ``kind="power_matrix"``: ``result`` is ``Case.run_sea_states()`` (or its ``"power_matrix"``
    part); the Dataset has dims ``model``, ``hm0`` (bin centres, m), ``te`` (bin centres, s) and
    ``dof`` (``displacement_std``, ``displacement_significant``), every other column of
    power_matrix.csv a ``(model, hm0, te)`` variable. Given the whole result of a case with a
    ``[scatter]``, it also holds ``occurrence`` and ``hours_per_year`` per bin (0 where the
    scatter names no bin), ``energy_kwh_per_year`` per model and bin, and the totals
    ``annual_energy_kwh`` (the AEP) and ``annual_mean_power_w`` per model. ValueError when the
    result holds no power matrix, or its rows are not one per model and bin.

    The rows must be of ``kind`` (one of the three above, else ValueError): a :class:`Columns`
    of another kind is refused by name (sea-state rows have the power matrix's columns), a plain
    dict must hold the kind's columns, and every column must be as long as ``model``; ValueError
    naming the column otherwise, TypeError for a ``result`` that is not a dict."""
    _check_kind(kind)
    if not isinstance(result, Mapping):
        raise TypeError(
            "to_dataset: `result`: expected a dict of result columns (Case.run_frequency_domain(), …), "
            f"got {type(result).__name__}"
        )
    if kind == "power_matrix":
        return _power_matrix_dataset(result)
    import xarray as xr

    _check_rows(result, kind)
    table = {name: (unit, description) for name, unit, description in _columns(kind)}
    models = list(dict.fromkeys(result["model"]))
    omegas = np.unique(result["omega_rad_s"])
    index = {(m, w): i for i, (m, w) in enumerate(zip(result["model"], result["omega_rad_s"]))}

    def grid(values, fill=np.nan):
        out = np.full((len(models), len(omegas)), fill, dtype=values.dtype)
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
        if unit == "text":  # e.g. beyond_linear_range: strings, "" where there is no row
            values = grid(np.asarray(result[name], dtype=object), fill="")
        else:
            values = grid(np.asarray(result[name], dtype=float))
        data_vars[name] = (("model", "omega"), values, {"units": unit, "long_name": description})
    return xr.Dataset(
        data_vars,
        coords={
            "model": models,
            "omega": ("omega", omegas, {"units": "rad/s", "long_name": "wave frequency"}),
            "dof": list(_DOFS),
        },
    )


_SPREAD = ("std", "significant")
_KINDS = ("frequency_domain", "time_domain", "power_matrix")
# Where rows of each kind come from, for messages.
_ORIGINS = {
    "frequency_domain": "Case.run_frequency_domain()",
    "time_domain": "Case.run_time_domain('regular')[0]",
    "irregular_time_domain": "Case.run_time_domain('irregular')[0]",
    "time_series": "a 'series' of Case.run_time_domain()",
    "sea_states": "Case.run_sea_states()['sea_states']",
    "power_matrix": "Case.run_sea_states()['power_matrix']",
    "annual_energy": "Case.run_sea_states()['annual_energy']",
}


def _check_kind(kind) -> None:
    if not isinstance(kind, str):
        raise TypeError(f"to_dataset: `kind`: expected a str, got {type(kind).__name__}")
    if kind not in _KINDS:
        raise ValueError(f"to_dataset: `kind` = {kind!r} is not one of {', '.join(repr(k) for k in _KINDS)}")


def _check_rows(rows, kind: str) -> None:
    """The rows are of `kind`: the kind they say they are (the ``kind`` of the column dicts the
    engine returns; sea-state and power-matrix rows have the same columns), every column of the
    kind present, and every column as long as ``model``."""
    names = [name for name, _, _ in _columns(kind)]
    missing = [name for name in names if name not in rows]
    listed = f"missing {', '.join(missing[:5])}{' …' if len(missing) > 5 else ''}"
    held = getattr(rows, "kind", None)
    if isinstance(held, str) and held != kind:
        hint = f"; pass kind={held!r}" if held in _KINDS else ""
        raise ValueError(
            f"to_dataset: `result` holds {held} rows ({_ORIGINS.get(held, held)}), not {kind} rows"
            f"{': ' + listed if missing else ''}{hint}"
        )
    if missing:
        raise ValueError(f"to_dataset: `result`: not {kind} columns ({_ORIGINS[kind]}): {listed}")
    lengths = {}
    for name in names:
        try:
            lengths[name] = len(rows[name])
        except TypeError:
            raise TypeError(
                f"to_dataset: `result`: column `{name}` is a {type(rows[name]).__name__}, not a list or array of values"
            ) from None
    for name, length in lengths.items():
        if length != lengths["model"]:
            raise ValueError(f"to_dataset: `result`: column `{name}` holds {length} values, column `model` {lengths['model']}")


def _power_matrix_dataset(result: dict):
    import xarray as xr

    annual = None
    if "power_matrix" in result and "model" not in result:  # the whole run_sea_states() result
        matrix = result["power_matrix"]
        annual = result.get("annual_energy")
        if matrix is None:
            raise ValueError(
                "to_dataset(kind='power_matrix'): the result holds no power matrix (its case has no `[power_matrix]`)"
            )
    else:
        matrix = result
    if not isinstance(matrix, Mapping):
        raise TypeError(f"to_dataset: `result['power_matrix']`: expected a dict of result columns, got {type(matrix).__name__}")
    _check_rows(matrix, "power_matrix")
    table = {name: (unit, description) for name, unit, description in _columns("power_matrix")}
    model_column = list(matrix["model"])
    hm0_column = np.asarray(matrix["hm0_m"], dtype=float)
    te_column = np.asarray(matrix["te_s"], dtype=float)
    models = list(dict.fromkeys(model_column))
    hm0 = np.unique(hm0_column)
    te = np.unique(te_column)
    shape = (len(models), hm0.size, te.size)
    rows = len(model_column)
    if rows != shape[0] * shape[1] * shape[2] or not np.all(np.isfinite(te)):
        raise ValueError(
            f"to_dataset(kind='power_matrix'): {rows} rows are not one per model and bin: "
            f"{shape[0]} models × {hm0.size} Hm0 × {te.size} Te = {shape[0] * shape[1] * shape[2]}"
        )
    # Where each row goes; every cell of the grid exactly once (the engine's matrix is full).
    a = np.array([models.index(m) for m in model_column])
    b = np.searchsorted(hm0, hm0_column)
    c = np.searchsorted(te, te_column)
    flat = np.ravel_multi_index((a, b, c), shape)
    if np.unique(flat).size != rows:
        raise ValueError("to_dataset(kind='power_matrix'): a (model, Hm0, Te) bin appears twice")

    def grid(values, dtype=float):
        out = np.empty(rows, dtype=dtype)
        out[flat] = np.asarray(values, dtype=dtype)
        return out.reshape(shape)

    dims = ("model", "hm0", "te")
    data_vars = {}
    per_dof = set()
    for spread in _SPREAD:
        names = [f"{d}_{spread}_{'rad' if d == 'pitch' else 'm'}" for d in _DOFS]
        if all(n in table for n in names):
            per_dof.update(names)
            stacked = np.stack([grid(matrix[n]) for n in names], axis=-1)
            description = table[names[0]][1].replace("surge", "each DOF").replace("(empty where", "(NaN where")
            data_vars[f"displacement_{spread}"] = (dims + ("dof",), stacked, {"units": "m/rad", "long_name": description})
    attrs = {}
    for name, (unit, description) in table.items():
        if name in ("model", "hm0_m", "te_s") or name in per_dof:
            continue
        if unit == "text":
            values = sorted(set(matrix[name]))
            if len(values) == 1:
                attrs[name] = values[0]
                continue
            data_vars[name] = (dims, grid(list(matrix[name]), dtype=object), {"long_name": description})
            continue
        values = np.asarray(matrix[name])
        dtype = np.int64 if values.dtype.kind in "iu" else float
        data_vars[name] = (dims, grid(values, dtype), {"units": unit, "long_name": description})
    if annual is not None:
        data_vars.update(_annual_energy_variables(annual, models, hm0, te))
    return xr.Dataset(
        data_vars,
        coords={
            "model": models,
            "hm0": ("hm0", hm0, {"units": "m", "long_name": "significant wave height Hm0, bin centre"}),
            "te": ("te", te, {"units": "s", "long_name": "energy period Te, bin centre"}),
            "dof": list(_DOFS),
        },
        attrs=attrs,
    )


def _annual_energy_variables(annual: dict, models: list, hm0, te) -> dict:
    """The scatter's bins on the (hm0, te) grid, their energy per model, and the totals."""
    table = {name: (unit, description) for name, unit, description in _columns("annual_energy")}
    occurrence = np.zeros((hm0.size, te.size))
    hours = np.zeros((hm0.size, te.size))
    energy = np.zeros((len(models), hm0.size, te.size))
    aep = np.full(len(models), np.nan)
    mean_power = np.full(len(models), np.nan)
    for k, (model, row) in enumerate(zip(annual["model"], annual["row"])):
        m = models.index(model)
        if row == "total":
            aep[m] = annual["energy_kwh_per_year"][k]
            mean_power[m] = annual["mean_power_w"][k]
            continue
        i = int(np.searchsorted(hm0, annual["hm0_m"][k]))
        j = int(np.searchsorted(te, annual["te_s"][k]))
        if i >= hm0.size or j >= te.size or hm0[i] != annual["hm0_m"][k] or te[j] != annual["te_s"][k]:
            raise ValueError(
                f"to_dataset(kind='power_matrix'): the scatter bin Hm0 = {annual['hm0_m'][k]} m, "
                f"Te = {annual['te_s'][k]} s is not a bin of the power matrix"
            )
        occurrence[i, j] = annual["occurrence"][k]
        hours[i, j] = annual["hours_per_year"][k]
        energy[m, i, j] = annual["energy_kwh_per_year"][k]
    return {
        "occurrence": (("hm0", "te"), occurrence, {"units": table["occurrence"][0], "long_name": table["occurrence"][1] + " (0: not in the scatter)"}),
        "hours_per_year": (("hm0", "te"), hours, {"units": table["hours_per_year"][0], "long_name": table["hours_per_year"][1] + " (0: not in the scatter)"}),
        "energy_kwh_per_year": (("model", "hm0", "te"), energy, {"units": table["energy_kwh_per_year"][0], "long_name": "energy per year in the bin: P̄ × hours"}),
        "annual_energy_kwh": (("model",), aep, {"units": "kWh", "long_name": "annual energy production (AEP): Σ P̄ × hours over the scatter"}),
        "annual_mean_power_w": (("model",), mean_power, {"units": "W", "long_name": "mean power over the year, AEP / 8766 h"}),
    }
