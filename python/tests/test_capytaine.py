"""A small real Capytaine computation imported into owc: conjugation and DOF mapping by hand."""
import importlib.util
import math

import numpy as np
import pytest

import owc_py
from conftest import ROOT

cpt = pytest.importorskip("capytaine")
xr = pytest.importorskip("xarray")


def load_tool():
    spec = importlib.util.spec_from_file_location("capytaine_buoy", ROOT / "tools" / "capytaine_buoy.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def dataset():
    tool = load_tool()
    hull, piston, owc = tool.build_bodies(n_theta=16, n_wall=4, n_bottom=2, n_disc_r=3)
    test_matrix = xr.Dataset(coords={
        "omega": [3.0, 4.5, 6.0],
        "wave_direction": [0.0, math.pi],
        "radiating_dof": list(owc.dofs),
        "water_depth": [0.75],
        "rho": [1000.0],
        "g": [9.81],
    })
    return cpt.BEMSolver(method="direct").fill_dataset(test_matrix, owc, progress_bar=False, hydrostatics=False)


@pytest.mark.slow
def test_capytaine_round_trip(dataset, tmp_path):
    db = owc_py.hydro_from_capytaine(dataset, piston="piston__Heave", symmetry_tolerance=0.2)
    assert db.dofs == ["surge", "heave", "pitch", "piston"]
    names = ["hull__Surge", "hull__Heave", "hull__Pitch", "piston__Heave"]
    for k, w in enumerate(db.omega):
        for i, di in enumerate(names):
            # e^{−iωt} → e^{+iωt}: the excitation is conjugated.
            expected = np.conj(dataset["excitation_force"].sel(omega=w, wave_direction=0.0, influenced_dof=di).values)
            assert db.excitation[k, i] == pytest.approx(expected, rel=1e-12, abs=1e-12)
            expected_neg = np.conj(dataset["excitation_force"].sel(omega=w, wave_direction=math.pi, influenced_dof=di).values)
            assert db.excitation_towards_negative_x[k, i] == pytest.approx(expected_neg, rel=1e-12, abs=1e-12)
            for j, dj in enumerate(names):
                # Row = force (influenced), column = motion (radiating).
                a = dataset["added_mass"].sel(omega=w, radiating_dof=dj, influenced_dof=di).values
                assert db.added_mass[k, i, j] == pytest.approx(float(a), rel=1e-12, abs=1e-12)
    assert db.water_depth == 0.75
    # Phase sanity of the conjugation: the piston's excitation lags like owc's own convention —
    # the heave force on a body at the origin is in phase with the crest at low frequency.
    assert db.excitation[0, 3].real > 0
    # The NetCDF export (complex split along a "complex" dim) gives the same database.
    path = tmp_path / "owc.nc"
    cpt.export_dataset(str(path), dataset, format="netcdf")
    from_file = owc_py.hydro_from_capytaine(path, piston="piston__Heave", symmetry_tolerance=0.2)
    np.testing.assert_allclose(from_file.excitation, db.excitation, rtol=1e-12)
    np.testing.assert_allclose(from_file.radiation_damping, db.radiation_damping, rtol=1e-12)
