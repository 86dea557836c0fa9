"""Irregular seas from Python: Case.run_sea_states(), the CLI's CSVs bit for bit, the annual
energy, to_dataset(kind="power_matrix"), threads, and bad spectral input."""
import concurrent.futures
import csv
import math
import subprocess

import numpy as np
import pytest

import owc_py
import wide_band
from conftest import ROOT, owc_command
from wide_band import MATRIX


@pytest.fixture(scope="module")
def db():
    return wide_band.database()


@pytest.fixture(scope="module")
def spectral(db, tmp_path_factory):
    """A case with a sea state, a 3 × 4 power matrix and a scatter; its results; its folder."""
    directory = tmp_path_factory.mktemp("spectral")
    wide_band.write_scatter(directory)
    case = wide_band.case(
        directory,
        db,
        sea_state={"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3},
        power_matrix=MATRIX,
        scatter={"file": "scatter.csv"},
    )
    return case, case.run_sea_states(), directory


def test_parts_hold_the_csv_columns(spectral):
    case, result, _ = spectral
    assert set(result) == {"sea_states", "power_matrix", "annual_energy"}
    assert list(result["sea_states"]) == [n for n, _, _ in owc_py.columns("sea_states")]
    assert list(result["power_matrix"]) == [n for n, _, _ in owc_py.columns("power_matrix")]
    assert list(result["annual_energy"]) == [n for n, _, _ in owc_py.columns("annual_energy")]
    models = case.models
    assert result["sea_states"]["model"] == models
    matrix = result["power_matrix"]
    assert len(matrix["model"]) == len(models) * 12
    assert matrix["mean_power_w"].dtype == np.float64
    assert matrix["conductance_iterations"].dtype == np.int64
    assert (matrix["conductance_iterations"] > 0).all()  # the orifice's fixed point iterated
    # Every bin its own sea state: Hm0 and Te on the grid, Hm0-major, per model.
    n = len(MATRIX["te_s"])
    for k, (hm0, te) in enumerate(zip(matrix["hm0_m"][:12], matrix["te_s"][:12])):
        assert (hm0, te) == (MATRIX["hm0_m"][k // n], MATRIX["te_s"][k % n])
    assert np.all(matrix["band_energy_fraction"] > 0.99)
    assert np.all(matrix["mean_power_w"] > 0)


def test_annual_energy_is_the_occurrence_weighted_sum_of_the_matrix(spectral):
    case, result, _ = spectral
    matrix, annual = result["power_matrix"], result["annual_energy"]
    occurrence = {(0.02, 0.9): 0.1, (0.02, 1.2): 0.25, (0.04, 1.2): 0.3, (0.06, 1.5): 0.2, (0.06, 1.8): 0.15}
    for model in case.models:
        power = {
            (h, t): p
            for m, h, t, p in zip(matrix["model"], matrix["hm0_m"], matrix["te_s"], matrix["mean_power_w"])
            if m == model
        }
        expected_kwh = 8766.0 * sum(power[b] * f for b, f in occurrence.items()) / 1000.0
        total = [k for k, (m, r) in enumerate(zip(annual["model"], annual["row"])) if m == model and r == "total"]
        assert len(total) == 1
        aep = annual["energy_kwh_per_year"][total[0]]
        assert math.isclose(aep, expected_kwh, rel_tol=1e-12), (aep, expected_kwh)
        assert math.isclose(annual["mean_power_w"][total[0]], aep * 1000.0 / 8766.0, rel_tol=1e-12)
        assert math.isnan(annual["hm0_m"][total[0]])


def _read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_equals_the_cli_csv_bit_for_bit(spectral, db):
    _, result, directory = spectral
    db.write_table(directory / "wide.csv")
    toml = directory / "case.toml"
    toml.write_text(
        """[case]
name = "wide_band"
[environment]
water_depth_m = 0.75
[waves]
height_m = 0.04
reference_width_m = 0.54
omega_rad_s = [3.0, 5.0]
[hydrodynamics]
table = "wide.csv"
[body]
mass_kg = 31.0
centre_of_gravity_m = [0.01, -0.2]
pitch_inertia_kg_m2 = 1.0
[chamber]
free_surface_area_m2 = 0.1256637
air_volume_m3 = 0.025
water_depth_m = 0.3
[pto]
type = "orifice"
discharge_coefficient = 0.9
area_m2 = 1.13354e-3
[sea_state]
spectrum = "jonswap"
hm0_m = 0.05
te_s = 1.3
[power_matrix]
hm0_m = [0.02, 0.04, 0.06]
te_s = [0.9, 1.2, 1.5, 1.8]
[scatter]
file = "scatter.csv"
"""
    )
    out = directory / "cli"
    subprocess.run(
        [*owc_command(), "run", str(toml), "--output", str(out), "--quiet"],
        check=True,
        cwd=ROOT,
    )
    for part, name in [("sea_states", "sea_states.csv"), ("power_matrix", "power_matrix.csv"), ("annual_energy", "annual_energy.csv")]:
        rows = _read(out / name)
        columns = result[part]
        assert list(rows[0]) == list(columns), part
        assert len(rows) == len(columns["model"]), part
        for column, values in columns.items():
            for row, value in zip(rows, values):
                text = row[column]
                if isinstance(value, str):
                    assert text == value, (part, column)
                elif text == "":
                    assert math.isnan(value), (part, column)
                else:
                    assert float(text) == float(value), (part, column, text, value)


def test_power_matrix_dataset(spectral):
    xr = pytest.importorskip("xarray")
    case, result, _ = spectral
    ds = owc_py.to_dataset(result, kind="power_matrix")
    assert isinstance(ds, xr.Dataset)
    assert dict(ds.sizes) == {"model": 2, "hm0": 3, "te": 4, "dof": 4}
    assert list(ds["model"].values) == case.models
    np.testing.assert_array_equal(ds["hm0"].values, MATRIX["hm0_m"])
    np.testing.assert_array_equal(ds["te"].values, MATRIX["te_s"])
    assert ds["hm0"].attrs["units"] == "m" and ds["te"].attrs["units"] == "s"
    assert ds["mean_power_w"].dims == ("model", "hm0", "te")
    assert ds["displacement_std"].dims == ("model", "hm0", "te", "dof")
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name
    assert ds["mean_power_w"].attrs["units"] == "W" and ds["power_flux_w_m"].attrs["units"] == "W/m"
    assert ds.attrs["spectrum"] == "jonswap"
    matrix = result["power_matrix"]
    for k in range(len(matrix["model"])):
        cell = ds.sel(model=matrix["model"][k], hm0=matrix["hm0_m"][k], te=matrix["te_s"][k])
        assert cell["mean_power_w"].item() == matrix["mean_power_w"][k]
        assert cell["conductance_iterations"].item() == matrix["conductance_iterations"][k]
        heave = cell["displacement_std"].sel(dof="heave").item()
        assert heave == matrix["heave_std_m"][k] or (math.isnan(heave) and math.isnan(matrix["heave_std_m"][k]))
    assert np.isnan(ds["displacement_std"].sel(model="sdof", dof="heave")).all()
    assert np.isfinite(ds["displacement_std"].sel(model="mdof")).all()
    # The scatter on the grid, and the AEP.
    assert math.isclose(float(ds["occurrence"].sum()), 1.0, rel_tol=1e-12)
    assert ds["occurrence"].sel(hm0=0.04, te=1.2).item() == 0.3
    assert ds["occurrence"].sel(hm0=0.04, te=0.9).item() == 0.0
    annual = result["annual_energy"]
    for model in case.models:
        total = [k for k, (m, r) in enumerate(zip(annual["model"], annual["row"])) if m == model and r == "total"][0]
        assert ds["annual_energy_kwh"].sel(model=model).item() == annual["energy_kwh_per_year"][total]
        assert math.isclose(float(ds["energy_kwh_per_year"].sel(model=model).sum()), annual["energy_kwh_per_year"][total], rel_tol=1e-12)
    # The power-matrix part alone gives the same grid, without the scatter.
    alone = owc_py.to_dataset(result["power_matrix"], kind="power_matrix")
    np.testing.assert_array_equal(alone["mean_power_w"].values, ds["mean_power_w"].values)
    assert "annual_energy_kwh" not in alone


def test_power_matrix_dataset_refuses_what_is_not_a_full_matrix(spectral, db, tmp_path):
    pytest.importorskip("xarray")
    _, result, _ = spectral
    only_state = wide_band.case(tmp_path, db, sea_state={"spectrum": "pierson_moskowitz", "hm0_m": 0.04, "tp_s": 1.4}).run_sea_states()
    assert only_state["power_matrix"] is None and only_state["annual_energy"] is None
    with pytest.raises(ValueError, match="holds no power matrix"):
        owc_py.to_dataset(only_state, kind="power_matrix")
    fd = owc_py.Case.from_toml(ROOT / "cases" / "lab_buoy.toml").run_frequency_domain()
    with pytest.raises(ValueError, match="missing"):
        owc_py.to_dataset(fd, kind="power_matrix")
    short = {name: values[:-1] for name, values in result["power_matrix"].items()}
    with pytest.raises(ValueError, match="not one per model and bin"):
        owc_py.to_dataset(short, kind="power_matrix")
    twice = {name: (list(v[:-1]) + [v[0]] if isinstance(v, list) else np.append(v[:-1], v[0])) for name, v in result["power_matrix"].items()}
    with pytest.raises(ValueError, match="appears twice"):
        owc_py.to_dataset(twice, kind="power_matrix")


def test_a_case_without_sea_states_is_refused(db, tmp_path):
    with pytest.raises(ValueError, match=r"no sea state to solve: give `\[sea_state\]` or `\[power_matrix\]`"):
        wide_band.case(tmp_path, db).run_sea_states()


def test_threads_give_the_serial_numbers(db, tmp_path):
    areas_m2 = [3e-4, 1e-3, 3e-3, 1e-2]
    cases = []
    for area in areas_m2:
        data = wide_band.case_dict(power_matrix=MATRIX)
        data["pto"]["area_m2"] = area
        cases.append(owc_py.Case.from_dict(data, hydrodynamics=db))
    serial = [c.run_sea_states()["power_matrix"]["mean_power_w"] for c in cases]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda c: c.run_sea_states()["power_matrix"]["mean_power_w"], cases))
    for a, b in zip(serial, threaded):
        np.testing.assert_array_equal(a, b)
    assert len({s.tobytes() for s in serial}) == len(areas_m2)  # the orifice area matters


SCATTER = {"file": "scatter.csv"}

# (sections, exception, text the message must hold: the full field path)
BAD = [
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": -0.05, "te_s": 1.3}}, ValueError, "field `sea_state.hm0_m`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 0.0}}, ValueError, "field `sea_state.te_s`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3, "gamma": 25.0}}, ValueError, "field `sea_state.gamma`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3, "gamma": 0.5}}, ValueError, "field `sea_state.gamma`"),
    ({"sea_state": {"spectrum": "bretschneider", "hm0_m": 0.05, "te_s": 1.3}}, ValueError, "field `sea_state.spectrum`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3, "period_s": 1.0}}, ValueError, "unknown field `period_s`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3, "tp_s": 1.5}}, ValueError, "field `sea_state`: give `tp_s` or `te_s`, not both"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.05}}, ValueError, "field `sea_state`"),
    ({"sea_state": {"spectrum": "pierson_moskowitz", "hm0_m": 0.05, "te_s": 1.3, "gamma": 3.3}}, ValueError, "field `sea_state.gamma`"),
    ({"sea_state": {"spectrum": "file", "spectrum_file": "nowhere.csv"}}, ValueError, "field `sea_state.spectrum_file`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": 0.70, "te_s": 1.3}}, ValueError, "field `sea_state.hm0_m`"),
    ({"sea_state": {"spectrum": "jonswap", "hm0_m": True, "te_s": 1.3}}, TypeError, "field `sea_state.hm0_m`"),
    ({"power_matrix": {"hm0_m": [0.02, 0.04], "te_s": [1.2, 0.9]}}, ValueError, "field `power_matrix.te_s[1]`: bins must be strictly increasing"),
    ({"power_matrix": {"hm0_m": [0.02, 0.02], "te_s": [0.9, 1.2]}}, ValueError, "field `power_matrix.hm0_m[1]`"),
    ({"power_matrix": {"hm0_m": [0.02, -0.04], "te_s": [0.9]}}, ValueError, "field `power_matrix.hm0_m[1]`"),
    ({"power_matrix": {"hm0_m": [], "te_s": [0.9]}}, ValueError, "field `power_matrix.hm0_m`: the list is empty"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": [0.9], "gamma": 30.0}}, ValueError, "field `power_matrix.gamma`"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": [0.9], "spectrum": "file"}}, ValueError, "field `power_matrix.spectrum`"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": [0.9], "tp_s": [1.0]}}, ValueError, "unknown field `tp_s`"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": [9.0]}}, ValueError, "field `power_matrix`: bin Hm0 = 0.02 m, Te = 9 s"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": ["0.9"]}}, TypeError, "field `power_matrix.te_s[0]`"),
    ({"power_matrix": {"hm0_m": [0.02], "te_s": [0.9]}, "scatter": {"file": "nowhere.csv"}}, ValueError, "field `scatter.file`"),
    ({"scatter": SCATTER}, ValueError, "field `scatter`: a scatter diagram needs a `[power_matrix]`"),
    ({"solve": {"spectral_frequencies": 5}, "power_matrix": MATRIX}, ValueError, "field `solve.spectral_frequencies`"),
    ({"solve": {"allow_energy_outside_band": True}}, ValueError, "field `solve.allow_energy_outside_band`"),
]


@pytest.mark.parametrize("sections, exception, text", BAD, ids=[t for _, _, t in BAD])
def test_bad_spectral_input_names_the_field(sections, exception, text, db, tmp_path):
    wide_band.write_scatter(tmp_path)
    with pytest.raises(exception) as info:
        wide_band.case(tmp_path, db, **sections)
    assert text in str(info.value), str(info.value)
    assert "<dict>" in str(info.value)


def test_a_scatter_bin_outside_the_matrix_names_the_file(db, tmp_path):
    wide_band.write_scatter(tmp_path, "hm0_m,te_s,occurrence\n0.02,0.9,0.5\n0.03,1.2,0.5\n")
    with pytest.raises(ValueError, match=r"scatter\.csv.*is not a bin of the case's `\[power_matrix\]`"):
        wide_band.case(tmp_path, db, power_matrix=MATRIX, scatter=SCATTER)
    wide_band.write_scatter(tmp_path, "hm0_m,te_s,occurrence\n0.02,0.9,0.5\n0.02,1.2,0.4\n")
    with pytest.raises(ValueError, match="not 1"):
        wide_band.case(tmp_path, db, power_matrix=MATRIX, scatter=SCATTER)
