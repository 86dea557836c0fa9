"""Calibration and optimization from Python (docs/TUNING.md).

:func:`owc_py.fit` and :func:`owc_py.optimize` are the engine's own (``owc fit``,
``owc optimize``): free case fields by their dotted paths, the case re-checked at every
evaluation, the coefficients read once.

:func:`optimize_with_dask` is for objectives the engine cannot evaluate by itself — ones that
rebuild the coefficients (a hull built and solved per candidate, e.g. by Capytaine), or combine
several cases: a plain Python function of the parameters, maximized over a box by rounds of
grids that zoom in on the best point, each round's candidates evaluated in parallel on a
``dask.distributed.Client`` (an existing cluster: pass its client), or here, one after the other,
without one. This module needs no Dask of its own: it only calls the client it is given.

    >>> import owc_py.tuning
    >>> def objective(params):                 # any picklable function: dict -> float
    ...     case = build_case(params["draft_m"])   # e.g. new coefficients per candidate
    ...     return float(case.run_frequency_domain()["capture_width_ratio"].max())
    >>> best = owc_py.tuning.optimize_with_dask(objective, {"draft_m": (0.2, 0.4)}, client)
    >>> best["parameters"], best["objective"]
"""
from __future__ import annotations

import itertools
import math
from typing import Any, Callable, Mapping, Optional

__all__ = ["optimize_with_dask"]


def _checked_bounds(bounds: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    if not isinstance(bounds, Mapping) or not bounds:
        raise TypeError("optimize_with_dask: `bounds`: expected a non-empty dict {name: (lower, upper)}")
    checked = {}
    for name, box in bounds.items():
        try:
            lower, upper = (float(x) for x in box)
        except (TypeError, ValueError) as error:
            raise TypeError(f"optimize_with_dask: `bounds[{name!r}]`: expected (lower, upper), got {box!r:.60}") from error
        if not (math.isfinite(lower) and math.isfinite(upper)) or lower >= upper:
            raise ValueError(
                f"optimize_with_dask: `bounds[{name!r}]`: needs finite bounds with lower < upper, got ({lower}, {upper})"
            )
        checked[str(name)] = (lower, upper)
    return checked


def optimize_with_dask(
    objective: Callable[[dict[str, float]], float],
    bounds: Mapping[str, Any],
    client: Optional[Any] = None,
    points_per_dimension: int = 5,
    rounds: int = 6,
    shrink: float = 0.4,
) -> dict[str, Any]:
    """Maximizes ``objective(params)`` (``params`` a dict {name: value}; it returns a float, or
    None / NaN for a candidate it refuses) over the box ``bounds`` {name: (lower, upper)}.

    Round 1 evaluates a grid of ``points_per_dimension`` points per parameter over the whole box;
    each further round a grid of the same size over a box ``shrink`` times as wide, centred on the
    best point so far (held inside ``bounds``). ``client``: a ``dask.distributed.Client``: every
    round's candidates are sent at once (``client.map``) and gathered; None evaluates them here.
    The answer is the same either way (the candidates do not depend on the order of completion).

    Returns {"parameters": best dict, "objective": its value, "evaluations": count,
    "history": [(params, value), …] in evaluation order}.
    """
    box = _checked_bounds(bounds)
    if not callable(objective):
        raise TypeError("optimize_with_dask: `objective`: expected a function of a dict of parameters")
    if client is not None and not (hasattr(client, "map") and hasattr(client, "gather")):
        raise TypeError(
            f"optimize_with_dask: `client`: expected a dask.distributed.Client (or None), got {type(client).__name__}"
        )
    if isinstance(points_per_dimension, bool) or not isinstance(points_per_dimension, int) or points_per_dimension < 2:
        raise ValueError("optimize_with_dask: `points_per_dimension` must be an integer ≥ 2")
    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise ValueError("optimize_with_dask: `rounds` must be an integer ≥ 1")
    if not (0.0 < float(shrink) < 1.0):
        raise ValueError("optimize_with_dask: `shrink` must lie in (0, 1)")
    names = list(box)
    current = dict(box)
    history: list[tuple[dict[str, float], Optional[float]]] = []
    best: Optional[tuple[dict[str, float], float]] = None
    for _ in range(rounds):
        axes = [
            [lo + (hi - lo) * k / (points_per_dimension - 1) for k in range(points_per_dimension)]
            for lo, hi in (current[n] for n in names)
        ]
        candidates = [dict(zip(names, point)) for point in itertools.product(*axes)]
        if client is None:
            values = [objective(c) for c in candidates]
        else:
            values = client.gather(client.map(objective, candidates, pure=False))
        for candidate, value in zip(candidates, values):
            value = None if value is None or not math.isfinite(float(value)) else float(value)
            history.append((candidate, value))
            if value is not None and (best is None or value > best[1]):
                best = (candidate, value)
        if best is None:
            raise ValueError("optimize_with_dask: the objective refused every candidate of the first round")
        for n in names:
            lo, hi = box[n]
            half = 0.5 * shrink * (current[n][1] - current[n][0])
            centre = min(max(best[0][n], lo + half), hi - half)
            current[n] = (centre - half, centre + half)
    return {"parameters": dict(best[0]), "objective": best[1], "evaluations": len(history), "history": history}
