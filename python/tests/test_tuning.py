"""owc_py.fit and owc_py.optimize (the engine's tuning, docs/TUNING.md) and
owc_py.tuning.optimize_with_dask: the optimizer finds the best real conductance of a fixed-hull
water column, the passive bound's |Y|; the calibrated case text differs from the case in the
fitted number alone; bad input names the field; the Dask path gives the serial answer."""
import math
import pathlib

import numpy as np
import pytest

import owc_py
import owc_py.tuning

ROOT = pathlib.Path(__file__).resolve().parents[2]
BASIN = ROOT / "cases" / "bbdb_basin.toml"
POINTS = ROOT / "cases" / "bbdb_basin_seed_points.csv"


def linear_turbine_case(tmp_path, conductance=1e-4):
    text = (ROOT / "cases" / "lab_buoy.toml").read_text()
    start, end = text.index("[pto]"), text.index("[solve]")
    text = text[:start] + f'[pto]\ntype = "linear_turbine"\nconductance_m3_s_pa = {conductance}\n\n' + text[end:]
    text = text.replace('table = "lab_buoy_hydro.csv"', f'table = "{ROOT / "cases" / "lab_buoy_hydro.csv"}"')
    path = tmp_path / "turbine.toml"
    path.write_text(text)
    return path


def test_optimize_finds_the_passive_bound_conductance_of_the_sdof_column(tmp_path):
    path = linear_turbine_case(tmp_path)
    fd = owc_py.Case.from_toml(path).run_frequency_domain()
    at = [k for k, (m, t) in enumerate(zip(fd["model"], fd["period_s"])) if m == "sdof" and abs(t - 1.25) < 1e-9]
    assert len(at) == 1
    best_g = fd["bound_passive_pto_conductance_m3_s_pa"][at[0]]
    passive_cwr = fd["bound_passive_pto_capture_width_ratio"][at[0]]
    result = owc_py.optimize(
        path, "cwr@T=1.25", {"pto.conductance_m3_s_pa": (0.0, 40 * best_g)}, model="sdof"
    )
    g = result["parameters"][0]["value"]
    assert g == pytest.approx(best_g, rel=1e-4)
    assert result["objective"] == pytest.approx(passive_cwr, rel=1e-8)
    assert result["feasible"] and result["constraints"] == []
    assert result["parameters"][0]["active_bound"] is None
    # The optimized case text: only the conductance changed.
    before, after = path.read_text().splitlines(), result["case_text"].splitlines()
    changed = [(a, b) for a, b in zip(before, after) if a != b]
    assert len(before) == len(after) and len(changed) == 1 and changed[0][1].startswith("conductance_m3_s_pa = ")


def test_fit_reports_and_names_bad_fields():
    result = owc_py.fit(BASIN, POINTS, {"pto.area_m2": (2e-4, 1e-2)}, leave_one_out=True)
    assert result["model"] == "mdof" and result["value_count"] == 2
    (p,) = result["parameters"]
    assert p["field"] == "pto.area_m2" and 2e-4 <= p["value"] <= 1e-2 and p["case_value"] == 1.59e-3
    assert [r["line"] for r in result["residuals"]] == [2, 3]
    for r in result["residuals"]:
        assert r["residual"] == pytest.approx(r["predicted"] - r["measured"])
        assert r["leave_one_out_predicted"] is not None
    rms = math.sqrt(np.mean([r["weighted_residual"] ** 2 for r in result["residuals"]]))
    assert result["weighted_rms"] == pytest.approx(rms)
    assert f"area_m2 = {p['value']!r}" in result["case_text"]
    with pytest.raises(ValueError, match=r"field `pto\.aera_m2`: is not in the case"):
        owc_py.fit(BASIN, POINTS, {"pto.aera_m2": (1e-3, 2e-3)})
    with pytest.raises(ValueError, match=r"field `pto\.area_m2`: the lower bound .* must be below"):
        owc_py.fit(BASIN, POINTS, {"pto.area_m2": (2e-3, 1e-3)})
    with pytest.raises(ValueError, match=r"3 free parameters but 2 measured values"):
        owc_py.fit(
            BASIN,
            POINTS,
            {"pto.area_m2": (1e-3, 2e-3), "body.pitch_inertia_kg_m2": (0.8, 1.3), "chamber.air_volume_m3": (0.01, 0.02)},
        )
    with pytest.raises(TypeError, match=r"fit: `free`"):
        owc_py.fit(BASIN, POINTS, [("pto.area_m2", 1e-3, 2e-3)])
    with pytest.raises(ValueError, match=r"optimize: `model`"):
        owc_py.optimize(BASIN, "cwr@T=1.25", {"pto.area_m2": (1e-3, 2e-3)}, model="both")
    with pytest.raises(ValueError, match=r"field `constraint`: .*max_roll_rad"):
        owc_py.optimize(BASIN, "cwr@T=1.25", {"pto.area_m2": (1e-3, 2e-3)}, constraints={"max_roll_rad": 0.2})


def peaked(params):
    """A smooth objective with its maximum at x = 0.3, y = -1.2 (module level: picklable)."""
    return -((params["x"] - 0.3) ** 2) - 0.5 * (params["y"] + 1.2) ** 2


def test_optimize_with_dask_finds_a_known_maximum_and_equals_the_serial_answer():
    serial = owc_py.tuning.optimize_with_dask(peaked, {"x": (-1.0, 1.0), "y": (-2.0, 0.0)}, rounds=8)
    assert serial["parameters"]["x"] == pytest.approx(0.3, abs=2e-3)
    assert serial["parameters"]["y"] == pytest.approx(-1.2, abs=2e-3)
    assert serial["evaluations"] == 8 * 25
    with pytest.raises(ValueError, match=r"bounds\['x'\]"):
        owc_py.tuning.optimize_with_dask(peaked, {"x": (1.0, -1.0)})
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        processes=False, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spread = owc_py.tuning.optimize_with_dask(peaked, {"x": (-1.0, 1.0), "y": (-2.0, 0.0)}, client, rounds=8)
    assert spread["parameters"] == serial["parameters"]
    assert spread["objective"] == serial["objective"]
    assert [h[0] for h in spread["history"]] == [h[0] for h in serial["history"]]
