"""Pick the orifice area with the largest annual energy (AEP) for the two-wall OWC section.

    .venv/bin/python examples/orifice_aep_sweep.py               # serial, a few seconds
    .venv/bin/python examples/orifice_aep_sweep.py --workers 2   # on a Dask LocalCluster
    .venv/bin/python examples/orifice_aep_sweep.py --scheduler tcp://host:8786   # on a cluster

The geometry is the shipped `cases/two_wall_owc.toml` (h = 0.75 m, per metre of width); its
coefficients come from owc's built-in section solver, once, at 45 frequencies over 1–12 rad/s, a
band wide enough to hold every bin of the power matrix within 1 % of its m0 (the f⁻⁵ tail needs
the band to reach about 3.3 ω_p). The mesh is sized for 20 panels per shortest wavelength
instead of the default 40: that costs about 1 s instead of 8 s, and the bin powers agree with the
default mesh's to 4 significant digits (measured). The PTO is then an orifice (C_d 0.6, a sharp-
edged plate; only C_d A enters the law) of each area in turn, and each case a power matrix
(Hm0 0.02–0.08 m × Te 1.6–2.8 s, JONSWAP with the IEC γ) with the synthetic scatter diagram
`examples/orifice_aep_scatter.csv`. The cases share the one database, shipped to the workers
with them.

Too small an orifice is nearly a closed chamber (the air spring stops the column, little flows),
too large one nearly open (the air leaves without a pressure): both give little power, so the
AEP has a maximum in between, and the best area is that of the largest AEP in the list.
"""
import argparse
import pathlib
import time
import tomllib

import numpy as np

import owc_py
import owc_py.sweep

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCATTER = pathlib.Path(__file__).resolve().parent / "orifice_aep_scatter.csv"
SECTION_OMEGA_RAD_S = np.linspace(1.0, 12.0, 45)
HM0_M = [0.02, 0.04, 0.06, 0.08]
TE_S = [1.6, 1.9, 2.2, 2.5, 2.8]
DISCHARGE_COEFFICIENT = 0.6
AREAS_M2 = [float(a) for a in np.geomspace(3e-4, 1e-1, 11)]


def base_dict():
    """The shipped two-wall case at the section frequencies. The regular wave height is lowered
    to 0.02 m so that no wave of the case breaks at 12 rad/s (only the sea states are used)."""
    with open(ROOT / "cases" / "two_wall_owc.toml", "rb") as f:
        data = tomllib.load(f)
    data["waves"]["height_m"] = 0.02
    data["waves"]["omega_rad_s"] = [float(w) for w in SECTION_OMEGA_RAD_S]
    return data


def section_database():
    """The two-wall section's coefficients from the built-in solver, 1–12 rad/s."""
    data = base_dict()
    data["hydrodynamics"]["mesh"] = {"panels_per_wavelength": 20}
    return owc_py.Case.from_dict(data, base_dir=ROOT / "cases").hydrodynamics


def orifice_case(database, area_m2):
    """The section with an orifice of `area_m2` (m², per metre of width), a power matrix and the
    scatter, on the given database."""
    data = base_dict()
    data["case"]["name"] = f"two_wall_orifice_{area_m2:.3e}_m2"
    data["hydrodynamics"] = {"width_m": data["hydrodynamics"]["width_m"]}
    data["pto"] = {"type": "orifice", "discharge_coefficient": DISCHARGE_COEFFICIENT, "area_m2": area_m2}
    data["power_matrix"] = {"hm0_m": HM0_M, "te_s": TE_S}
    data["scatter"] = {"file": str(SCATTER)}
    return owc_py.Case.from_dict(data, hydrodynamics=database)


def sweep(areas_m2=AREAS_M2, client=None, database=None):
    """[(area m², result)] for every area, in order; a result is what
    owc_py.sweep.power_matrices gives (power matrix, annual energy, "aep_kwh" per model)."""
    database = section_database() if database is None else database
    cases = [orifice_case(database, a) for a in areas_m2]
    return list(zip(areas_m2, owc_py.sweep.power_matrices(cases, client)))


def best_area(results, model):
    """(area m², AEP kWh/year) of the largest AEP of `model`."""
    area, result = max(results, key=lambda item: item[1]["aep_kwh"][model])
    return area, result["aep_kwh"][model]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--workers", type=int, default=0, help="run on a Dask LocalCluster of this many processes")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    args = parser.parse_args()
    client = cluster = None
    if args.scheduler or args.workers:
        from dask.distributed import Client, LocalCluster

        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(processes=True, n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
            client = Client(cluster)
    try:
        start = time.perf_counter()
        database = section_database()
        section_s = time.perf_counter() - start
        results = sweep(AREAS_M2, client, database)
        total_s = time.perf_counter() - start
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    models = list(results[0][1]["aep_kwh"])
    print(f"section solver: {section_s:.2f} s; {len(results)} cases × {len(HM0_M)}×{len(TE_S)} bins: {total_s - section_s:.2f} s")
    print("orifice area (m²)  " + "  ".join(f"AEP {m} (kWh/year)" for m in models))
    for area, result in results:
        print(f"{area:17.4e}  " + "  ".join(f"{result['aep_kwh'][m]:18.5f}" for m in models))
    for model in models:
        area, aep = best_area(results, model)
        hull = "fixed hull" if model == "sdof" else "floating hull"
        print(f"best orifice, {model} ({hull}): {area:.4e} m² per metre of width, AEP {aep:.5f} kWh/year")


if __name__ == "__main__":
    main()
