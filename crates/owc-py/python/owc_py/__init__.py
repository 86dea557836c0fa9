"""owc_py — the owc engine (floating oscillating-water-column wave energy converters) from Python.

The same engine as the ``owc`` command: SI units everywhere, time factor e^{+iωt}, DOF order
surge, heave, pitch, piston (PHYSICS.md of the project).

    >>> import owc_py
    >>> case = owc_py.Case.from_toml("cases/lab_buoy.toml")
    >>> fd = case.run_frequency_domain()          # {column: numpy array}, columns as in the CSV
    >>> fd["capture_width_ratio"].max()

Results are :class:`Columns` dicts {column: array} that know their result file (``.kind``).
Every argument is checked: a bool is not a number, a float is not a count (TypeError), a value
out of range is a ValueError (never OverflowError), each naming the function and the argument.

Irregular seas: ``case.run_sea_states()`` (sea states, power matrix, annual energy), as a Dataset
``to_dataset(result, kind="power_matrix")``; a sweep of many cases on a Dask cluster:
:func:`owc_py.sweep.power_matrices` (Dask itself is optional). Results as an ``xarray.Dataset``
(when xarray is installed): :func:`to_dataset`. Coefficients from Capytaine:
:func:`hydro_from_capytaine`.

Calibration and optimization of case fields (docs/TUNING.md): :func:`fit` (bounded least squares
to measured points, with residuals, leave-one-out, sensitivities and correlations) and
:func:`optimize` (CWR at a period, mean CWR over a band, or the annual energy, under amplitude
constraints); objectives that rebuild coefficients on a Dask cluster:
:func:`owc_py.tuning.optimize_with_dask`.
"""
from ._owc import Case, Columns, HydroDatabase, NewtonError, SolverError, __version__, columns, fit, optimize
from .capytaine import hydro_from_capytaine
from .datasets import to_dataset
from . import sweep, tuning

__all__ = [
    "Case",
    "Columns",
    "HydroDatabase",
    "NewtonError",
    "SolverError",
    "columns",
    "fit",
    "optimize",
    "hydro_from_capytaine",
    "sweep",
    "to_dataset",
    "tuning",
    "__version__",
]
