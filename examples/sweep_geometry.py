"""Sweep the wall draft of the two-wall OWC section: geometry in, CWR out, no external BEM code.

    .venv/bin/pip install matplotlib
    .venv/bin/python examples/sweep_geometry.py        # writes output/sweep_geometry.png

Every geometry gets its own hydrodynamic database from owc's built-in 2D section solver
(docs/SECTION_SOLVER.md): about 15 ms of per-mesh work plus 2 ms per frequency, so a sweep over
geometry costs about what a sweep over frequency does. The geometries are independent, so they
fan out over threads (owc releases the GIL while it solves).
"""
import concurrent.futures
import pathlib
import time
import tomllib

import numpy as np

import owc_py

ROOT = pathlib.Path(__file__).resolve().parents[1]
RHO_KG_M3 = 1000.0
G_M_S2 = 9.81


def two_wall_case(draft_m, omega_rad_s):
    """The shipped two-wall case with both walls `draft_m` deep, at the frequencies given (rad/s).

    The quantities that follow from the draft follow it: the chamber's water-column length l,
    and the mass (free floating: ρ × displaced area per metre of width)."""
    with open(ROOT / "cases" / "two_wall_owc.toml", "rb") as f:
        data = tomllib.load(f)
    walls = data["hydrodynamics"]["two_wall"]
    walls["front_wall_draft_m"] = draft_m
    walls["rear_wall_draft_m"] = draft_m
    displaced_area_m2 = draft_m * (walls["front_wall_thickness_m"] + walls["rear_wall_thickness_m"])
    data["body"]["mass_kg"] = RHO_KG_M3 * displaced_area_m2 * data["hydrodynamics"]["width_m"]
    data["chamber"]["water_depth_m"] = draft_m
    data["waves"]["omega_rad_s"] = list(omega_rad_s)
    return owc_py.Case.from_dict(data, base_dir=ROOT / "cases")


def piston_natural_frequency(case):
    """ω_n (rad/s) of the fixed-hull water column: the massless piston's ω² A_pp(ω) = C_pp,
    interpolated between the case's frequencies; NaN if it lies outside them."""
    db = case.hydrodynamics
    piston = db.dofs.index("piston")
    omega = np.asarray(db.omega)
    residual = omega**2 * db.added_mass[:, piston, piston] - db.hydrostatic_stiffness[piston, piston]
    crossing = np.nonzero(np.diff(np.sign(residual)))[0]
    if crossing.size == 0:
        return float("nan")
    i = crossing[0]
    return float(omega[i] - residual[i] * (omega[i + 1] - omega[i]) / (residual[i + 1] - residual[i]))


def sweep(drafts_m, omega_rad_s):
    """[(draft m, case, frequency-domain results, ω_n rad/s)] for every draft, in parallel."""

    def one(draft_m):
        case = two_wall_case(draft_m, omega_rad_s)
        return draft_m, case, case.run_frequency_domain(), piston_natural_frequency(case)

    with concurrent.futures.ThreadPoolExecutor() as pool:
        return list(pool.map(one, drafts_m))


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    drafts_m = [0.10, 0.15, 0.20, 0.25, 0.30]
    omega_rad_s = np.linspace(2.5, 8.0, 100)
    start = time.perf_counter()
    results = sweep(drafts_m, omega_rad_s)
    elapsed_s = time.perf_counter() - start
    print(f"{len(drafts_m)} geometries × {omega_rad_s.size} frequencies: {elapsed_s:.2f} s")
    fig, ax = plt.subplots(figsize=(6, 4))
    for draft_m, _, fd, omega_n in results:
        sdof = np.asarray(fd["model"]) == "sdof"
        period_s = np.asarray(fd["period_s"])[sdof]
        ax.plot(period_s, np.asarray(fd["capture_width_ratio"])[sdof], label=f"draft {draft_m} m")
        print(f"draft {draft_m:.2f} m: water-column natural period {2 * np.pi / omega_n:.3f} s")
    ax.set_xlabel("wave period T (s)")
    ax.set_ylabel("capture width ratio (-), fixed hull")
    ax.set_title("Two-wall OWC, linear turbine, built-in section solver")
    ax.legend()
    out = ROOT / "output" / "sweep_geometry.png"
    out.parent.mkdir(exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
