"""A case on a synthetic 4-DOF table spanning ω = 0.5–20 rad/s, wide enough for laboratory sea
states: the Python twin of `wide_band_case` in tests/common/mod.rs (a random but physical table:
symmetric positive-definite added mass and damping, B ≥ 0, the piston's stiffness ρ g S_w)."""
import copy

import numpy as np

import owc_py

FREE_SURFACE_AREA_M2 = 0.1256637
MATRIX = {"hm0_m": [0.02, 0.04, 0.06], "te_s": [0.9, 1.2, 1.5, 1.8]}
# Synthetic test scatter (fractions summing to 1), four of the twelve bins.
SCATTER = "# synthetic test scatter (fractions)\nhm0_m,te_s,occurrence\n0.02,0.9,0.1\n0.02,1.2,0.25\n0.04,1.2,0.3\n0.06,1.5,0.2\n0.06,1.8,0.15\n"


def _spd(rng, n, scale):
    lower = np.tril(rng.uniform(0.2, 1.0, (n, n)))
    m = lower @ lower.T
    return m * (scale / np.max(np.diag(m)))


def database(seed=5):
    rng = np.random.default_rng(seed)
    omega = 0.5 + 19.5 * np.arange(60) / 59.0
    n = 4
    added_mass = np.stack([_spd(rng, n, 50.0) for _ in omega])
    damping = np.stack([_spd(rng, n, 10.0) for _ in omega])
    excitation = rng.uniform(-200.0, 200.0, (omega.size, n)) + 1j * rng.uniform(-200.0, 200.0, (omega.size, n))
    stiffness = np.diag([0.0, 1000.0, 40.0, 1000.0 * 9.81 * FREE_SURFACE_AREA_M2])
    return owc_py.HydroDatabase.from_arrays(
        ["surge", "heave", "pitch", "piston"],
        omega,
        added_mass,
        damping,
        excitation,
        stiffness,
        water_depth=0.75,
        rho=1000.0,
        g=9.81,
        source="synthetic test fixture",
    )


BASE = {
    "case": {"name": "wide_band"},
    "environment": {"water_depth_m": 0.75},
    "waves": {"height_m": 0.04, "reference_width_m": 0.54, "omega_rad_s": [3.0, 5.0]},
    "hydrodynamics": {},
    "body": {"mass_kg": 31.0, "centre_of_gravity_m": [0.01, -0.2], "pitch_inertia_kg_m2": 1.0},
    "chamber": {"free_surface_area_m2": FREE_SURFACE_AREA_M2, "air_volume_m3": 0.025, "water_depth_m": 0.3},
    "pto": {"type": "orifice", "discharge_coefficient": 0.9, "area_m2": 1.13354e-3},
}


def case_dict(**sections):
    """The base case with sections replaced or added (`sea_state={...}`, `power_matrix={...}`);
    a value None removes the section."""
    data = copy.deepcopy(BASE)
    for name, value in sections.items():
        if value is None:
            data.pop(name, None)
        else:
            data[name] = copy.deepcopy(value)
    return data


def case(directory, db, **sections):
    """A validated case from `case_dict`, relative files (the scatter) in `directory`."""
    return owc_py.Case.from_dict(case_dict(**sections), base_dir=directory, hydrodynamics=db)


def write_scatter(directory, text=SCATTER, name="scatter.csv"):
    path = directory / name
    path.write_text(text)
    return path
