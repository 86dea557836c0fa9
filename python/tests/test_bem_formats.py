"""WAMIT and Nemoh files through owc_py (docs/HYDRO_FORMATS.md): the Rust readers, from Python.

The fixtures of tests/fixtures/bem/ were written by Capytaine 3.0 (tools/bem_format_fixtures.py)
from the dataset stored beside them (dataset.nc); read here by HydroDatabase.read_wamit and
read_nemoh, they must equal hydro_from_capytaine of that dataset to the files' printed digits.
"""
import numpy as np
import pytest

import owc_py
from conftest import ROOT

FIXTURES = ROOT / "tests" / "fixtures" / "bem"
WAMIT_MODES = {"surge": 1, "heave": 3, "pitch": 5, "piston": 7}
NEMOH_MODES = {"surge": 1, "heave": 2, "pitch": 3, "piston": 4}
VARIANTS = [("origin", (0.0, 0.0), 1.0), ("shifted", (0.05, -0.10), 2.0)]
# 7 significant digits printed; the moved pitch terms add lever-arm terms of larger size.
RELATIVE = 2e-5


def reference(variant):
    pytest.importorskip("xarray")
    pytest.importorskip("netCDF4")
    return owc_py.hydro_from_capytaine(
        str(FIXTURES / variant / "dataset.nc"), piston="piston__Heave", symmetry_tolerance=0.2
    )


def close(got, want, scale):
    return np.all(np.abs(got - want) <= RELATIVE * scale)


@pytest.mark.parametrize("variant, point, length", VARIANTS)
def test_read_wamit_matches_hydro_from_capytaine(variant, point, length):
    want = reference(variant)
    got = owc_py.HydroDatabase.read_wamit(
        FIXTURES / variant / "owc", WAMIT_MODES, length_scale=length, reference_point=point,
        rho=1000.0, g=9.81, symmetry_tolerance=0.2,
    )
    assert got.dofs == want.dofs == ["surge", "heave", "pitch", "piston"]
    np.testing.assert_allclose(got.omega, want.omega, rtol=1e-6)
    # Capytaine's WAMIT writer puts the radiating dof in column I: its .1 holds A transposed.
    for name in ("added_mass", "radiation_damping"):
        g, w = np.swapaxes(getattr(got, name), 1, 2), getattr(want, name)
        scale = np.sqrt(np.abs(np.einsum("kii,kjj->kij", w, w))) + np.abs(w)
        assert close(g, w, scale), name
    for name in ("excitation", "excitation_towards_negative_x"):
        g, w = getattr(got, name), getattr(want, name)
        assert close(g, w, np.abs(w).max(axis=1, keepdims=True)), name
    c_got, c_want = got.hydrostatic_stiffness, want.hydrostatic_stiffness
    assert close(c_got, c_want, np.abs(c_want).max())


@pytest.mark.parametrize("variant, point, length", VARIANTS)
def test_read_nemoh_matches_hydro_from_capytaine(variant, point, length):
    want = reference(variant)
    got = owc_py.HydroDatabase.read_nemoh(
        FIXTURES / variant / "nemoh", NEMOH_MODES, reference_point=point, symmetry_tolerance=0.2
    )
    for name in ("added_mass", "radiation_damping"):
        g, w = getattr(got, name), getattr(want, name)
        scale = np.sqrt(np.abs(np.einsum("kii,kjj->kij", w, w))) + np.abs(w)
        assert close(g, w, scale), name
    assert close(got.excitation, want.excitation, np.abs(want.excitation).max(axis=1, keepdims=True))


def test_write_wamit_round_trips(tmp_path):
    table = owc_py.HydroDatabase.read_table(ROOT / "cases" / "lab_buoy_hydro.csv", symmetry_tolerance=0.1)
    table.write_wamit(tmp_path / "buoy")
    assert (tmp_path / "buoy.out").read_text().count("Wave period (sec)") == len(table.omega)
    back = owc_py.HydroDatabase.read_wamit(tmp_path / "buoy", WAMIT_MODES, symmetry_tolerance=0.1)
    np.testing.assert_allclose(back.added_mass, table.added_mass, rtol=1e-13, atol=0)
    np.testing.assert_allclose(back.radiation_damping, table.radiation_damping, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(back.excitation, table.excitation, rtol=1e-13)
    assert back.water_depth == pytest.approx(0.75)


def test_bad_files_raise_value_errors_naming_file_and_line(tmp_path):
    for ext in ("1", "3", "hst"):
        (tmp_path / f"run.{ext}").write_text((FIXTURES / "quirks" / f"run.{ext}").read_text())
    one = tmp_path / "run.1"
    one.write_text(one.read_text().replace("1.500000D+00   2.000000D-01", "1.5x+00   2.000000D-01"))
    with pytest.raises(ValueError, match=r"run\.1: line 13: column 4 \(A\)"):
        owc_py.HydroDatabase.read_wamit(tmp_path / "run", WAMIT_MODES, length_scale=1.0)
    one.write_text((FIXTURES / "quirks" / "run.1").read_text())
    with pytest.raises(ValueError, match="not an owc DOF"):
        owc_py.HydroDatabase.read_wamit(tmp_path / "run", {"yaw": 6}, length_scale=1.0)
    with pytest.raises(ValueError, match=r"`modes\[\"piston\"\]`: the file has no mode 8"):
        owc_py.HydroDatabase.read_wamit(tmp_path / "run", {"piston": 8}, length_scale=1.0)
