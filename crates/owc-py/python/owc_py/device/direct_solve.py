"""One frequency's problems in one pass: Capytaine's direct method (PHYSICS.md section 10) with
the right-hand sides of all radiation and diffraction problems multiplied and solved together.

Capytaine's ``BEMSolver.solve_all`` solves the problems of one frequency one by one: each builds
(or reads from the engine's cache) the influence matrices S and D, multiplies S by its boundary
condition and solves with D's LU. With single-precision matrices the multiplication also
converts S to double precision for every problem (the boundary condition is complex128), which
took ≈ 10 % of a 2772-panel solve's CPU and more of its wall clock, since it runs on one thread
while the Green function runs on all (docs/PERFORMANCE.md, "Device build: one pass per
frequency"). :class:`OnePassDirectSolver` does the same algebra once per frequency instead: the
boundary conditions as the columns of one matrix in S's precision, one product S·[v₁ … vₖ], one
LU of D (block-diagonalized where the mesh is reflection-symmetric, as Capytaine does) and one
solve with k right-hand sides, then Capytaine's own pressure integration per problem. Anything
else (the indirect method, forward speed, problems of different frequencies or bodies, nested
or rotational symmetries) goes to Capytaine's loop unchanged.

Used for ``[solver] precision = "float32"`` (owc_py.device.bem): the coefficients agree with
Capytaine's loop to the single precision's rounding (python/tests/test_device_solve.py), and
float64 keeps Capytaine's own loop, so its tables are rebuilt bit for bit.
"""
from __future__ import annotations

import numpy as np

import capytaine as cpt
import scipy.linalg as sl
from capytaine.tools.block_circulant_matrices import BlockCirculantMatrix


def _two_block_parts(matrix):
    """(a, b) of a 2-block circulant matrix [[a, b], [b, a]], or None for any other kind."""
    if isinstance(matrix, BlockCirculantMatrix) and matrix.nb_blocks == 2 and matrix.ndim == 2:
        a, b = matrix.blocks
        return np.asarray(a), np.asarray(b)
    return None


def multiply(matrix, columns: np.ndarray) -> np.ndarray:
    """``matrix`` (a dense array or a 2-block circulant) times ``columns`` (N × k), in the
    matrix's precision."""
    columns = columns.astype(matrix.dtype, copy=False)
    parts = _two_block_parts(matrix)
    if parts is None:
        return np.asarray(matrix) @ columns
    a, b = parts
    half = columns.shape[0] // 2
    top, bottom = columns[:half], columns[half:]
    return np.concatenate([a @ top + b @ bottom, b @ top + a @ bottom], axis=0)


class _Factorized:
    """LU of a dense matrix or of a 2-block circulant's diagonal blocks a + b and a − b."""

    def __init__(self, matrix):
        parts = _two_block_parts(matrix)
        if parts is None:
            self.blocks = None
            self.lu = sl.lu_factor(np.asarray(matrix))
        else:
            a, b = parts
            self.blocks = (sl.lu_factor(a + b), sl.lu_factor(a - b))

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        if self.blocks is None:
            return sl.lu_solve(self.lu, rhs)
        half = rhs.shape[0] // 2
        top, bottom = rhs[:half], rhs[half:]
        plus = sl.lu_solve(self.blocks[0], top + bottom)  # x₁ + x₂
        minus = sl.lu_solve(self.blocks[1], top - bottom)  # x₁ − x₂
        return np.concatenate([0.5 * (plus + minus), 0.5 * (plus - minus)], axis=0)


def _supported(problems) -> bool:
    if not problems:
        return False
    first = problems[0]
    return all(
        p.body is first.body
        and float(p.forward_speed) == 0.0
        and float(p.omega) == float(first.omega)
        and float(p.wavenumber) == float(first.wavenumber)
        and float(p.free_surface) == float(first.free_surface)
        and float(p.water_depth) == float(first.water_depth)
        and float(p.omega) not in (0.0, np.inf)
        for p in problems
    )


class OnePassDirectSolver(cpt.BEMSolver):
    """Capytaine's direct-method solver, one matrix product and one multi-right-hand-side solve
    per frequency (module doc)."""

    def __init__(self, *, green_function=None):
        super().__init__(method="direct", green_function=green_function)

    def solve_all(self, problems, *, method=None, keep_details=True, **kwargs):
        problems = list(problems)
        if (method or self.method) != "direct" or not _supported(problems):
            return super().solve_all(problems, method=method, keep_details=keep_details, **kwargs)
        first = problems[0]
        mesh = first.body.mesh_including_lid
        S, D = self.engine.build_matrices(
            mesh, mesh, free_surface=first.free_surface, water_depth=first.water_depth,
            wavenumber=first.wavenumber, adjoint_double_layer=False, diagonal_term_in_double_layer=True,
        )
        if not all(isinstance(m, np.ndarray) or _two_block_parts(m) is not None for m in (S, D)):
            return super().solve_all(problems, method=method, keep_details=keep_details, **kwargs)
        conditions = np.column_stack([np.asarray(p.boundary_condition) for p in problems])
        potentials = _Factorized(D).solve(multiply(S, conditions))
        results = []
        for k, problem in enumerate(problems):
            potential = potentials[:, k]
            pressure = 1j * problem.omega * problem.rho * potential
            forces = problem.body.integrate_pressure(pressure[problem.body.hull_mask])
            if keep_details:
                results.append(problem.make_results_container(forces, None, potential, pressure))
            else:
                results.append(problem.make_results_container(forces))
        return results
