"""Design sweeps of power matrices and annual energies over many cases, on a Dask cluster.

    >>> from dask.distributed import Client
    >>> import owc_py.sweep
    >>> client = Client("tcp://scheduler:8786")          # or Client(LocalCluster(...))
    >>> results = owc_py.sweep.power_matrices(cases, client)
    >>> [r["aep_kwh"]["mdof"] for r in results]

Each case is solved whole on one worker (``Case.run_sea_states()``; the engine parallelizes the
bins of a matrix inside it over the worker's cores), so a sweep over geometries × PTO settings
spreads over machines by case. This module needs no Dask of its own: it only calls the
``client`` it is given (``client.map``, ``client.gather``), so ``import owc_py`` works without
Dask installed; ``client=None`` runs the same cases serially in this process.

Cases travel to the workers by pickle, i.e. by their constructor arguments (a TOML path, or the
dict, ``base_dir`` and the exact ``HydroDatabase``): a worker re-reads and re-validates the case,
so files a case names (``hydrodynamics.table``, ``scatter.file``, ``sea_state.spectrum_file``)
must be readable at the same path on every worker (a shared file system), and a section case
(``two_wall``/``polygons``) is re-solved by the section solver on its worker — pass
``hydrodynamics=case.hydrodynamics`` to ``Case.from_dict`` to ship the coefficients instead.
"""
from __future__ import annotations

from collections.abc import Iterable
from typing import Any, Optional, Sequence

__all__ = ["power_matrices", "solve_case"]


def solve_case(case) -> dict[str, Any]:
    """``case.run_sea_states()`` plus ``"aep_kwh"``: {model: annual energy production, kWh per
    year} from the ``[scatter]`` (None when the case has no scatter). What each worker runs."""
    from ._owc import Case

    if not isinstance(case, Case):
        raise TypeError(f"solve_case: `case`: expected an owc_py.Case, got {type(case).__name__} {case!r:.60}")
    result = case.run_sea_states()
    annual = result["annual_energy"]
    if annual is None:
        result["aep_kwh"] = None
    else:
        result["aep_kwh"] = {
            model: float(energy)
            for model, row, energy in zip(annual["model"], annual["row"], annual["energy_kwh_per_year"])
            if row == "total"
        }
    return result


def power_matrices(cases: Sequence, client: Optional[Any] = None) -> list[dict[str, Any]]:
    """Solves the sea states of every case and returns, in the order of ``cases``, one dict per
    case: ``{"sea_states", "power_matrix", "annual_energy"}`` as ``Case.run_sea_states()`` gives
    them (columns of sea_states.csv, power_matrix.csv, annual_energy.csv, SI units; a part is
    None where the case lacks it) and ``"aep_kwh"``: {model: AEP in kWh per year} or None
    without a ``[scatter]``.

    ``client``: a ``dask.distributed.Client`` (one task per case, scheduled anywhere on its
    cluster); None solves them one after the other here. The numbers are the same either way,
    bit for bit (the engine is deterministic; tested on a ``LocalCluster`` of processes). A case
    that fails raises its own exception type (``ValueError``, ``owc_py.SolverError``) with its
    attributes, its message prefixed with the case's position and name, chained to the original
    (``__cause__``), after the other tasks are cancelled. ``cases`` other than a sequence of
    ``owc_py.Case``, or a ``client`` without ``map`` and ``cancel``, are a TypeError naming the
    argument, before any task is sent.
    """
    cases = _checked_cases(cases)
    _check_client(client)
    if client is None:
        outcomes = []
        for index, case in enumerate(cases):
            try:
                outcomes.append(solve_case(case))
            except Exception as error:  # re-raised with the case named
                raise _named(error, index, case) from error
        return outcomes
    futures = client.map(solve_case, cases, pure=False)
    try:
        outcomes = []
        for index, (case, future) in enumerate(zip(cases, futures)):
            try:
                outcomes.append(future.result())
            except Exception as error:  # re-raised with the case named
                raise _named(error, index, case) from error
        return outcomes
    finally:
        client.cancel(futures)


def _checked_cases(cases) -> list:
    """``cases`` as a list of owc_py.Case (TypeError naming the first that is not)."""
    from ._owc import Case

    if isinstance(cases, (str, bytes)) or not isinstance(cases, Iterable):
        raise TypeError(f"power_matrices: `cases`: expected a sequence of owc_py.Case, got {type(cases).__name__}")
    cases = list(cases)
    for index, case in enumerate(cases):
        if not isinstance(case, Case):
            raise TypeError(
                f"power_matrices: `cases[{index}]`: expected an owc_py.Case, got {type(case).__name__} {case!r:.60}"
            )
    return cases


def _check_client(client) -> None:
    """None, or an object with the two methods used of a ``dask.distributed.Client``."""
    if client is not None and not all(callable(getattr(client, name, None)) for name in ("map", "cancel")):
        raise TypeError(
            "power_matrices: `client`: expected a dask.distributed.Client (with map and cancel) or None, "
            f"got {type(client).__name__}"
        )


def _named(error: Exception, index: int, case) -> Exception:
    """The same kind of exception with the same attributes (a NewtonError's ``time_s``, …), its
    message saying which case failed; a RuntimeError naming the original type when that type
    cannot be built from one message. The caller chains it to ``error`` (``raise … from``)."""
    prefix = f"case {index} (`{case.name}`)"
    try:
        named = type(error)(f"{prefix}: {error}")
    except Exception:  # an exception type that does not take one message
        return RuntimeError(f"{prefix}: {type(error).__name__}: {error}")
    try:
        named.__dict__.update(vars(error))
    except (AttributeError, TypeError):  # no __dict__: no attributes to keep
        pass
    return named
