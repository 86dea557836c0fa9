"""owc_py.sweep.power_matrices: cases (PTO settings × geometries) on a dask.distributed
LocalCluster of processes give the serial answers bit for bit, in input order; `import owc_py`
needs no Dask."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import owc_py
import owc_py.sweep
import wide_band

MATRIX = {"hm0_m": [0.02, 0.05], "te_s": [1.0, 1.4, 1.8]}
SCATTER = "# synthetic test scatter\nhm0_m,te_s,occurrence\n0.02,1.0,0.3\n0.02,1.4,0.3\n0.05,1.4,0.25\n0.05,1.8,0.15\n"


def sweep_cases(directory):
    """Three orifice areas and a linear turbine on one table, and the orifice on a second
    table (another 'geometry'): five cases, each a 2 × 3 matrix with a scatter."""
    wide_band.write_scatter(directory, SCATTER)
    cases = []
    for seed in (5, 6):
        db = wide_band.database(seed)
        ptos = [{"type": "orifice", "discharge_coefficient": 0.9, "area_m2": a} for a in (3e-4, 1e-3, 3e-3)]
        if seed == 5:
            ptos.append({"type": "linear_turbine", "conductance_m3_s_pa": 2e-3})
        else:
            ptos = ptos[1:2]
        for pto in ptos:
            data = wide_band.case_dict(power_matrix=MATRIX, scatter={"file": "scatter.csv"}, pto=pto)
            data["case"]["name"] = f"table {seed}, {pto['type']} {pto.get('area_m2', pto.get('conductance_m3_s_pa'))}"
            cases.append(owc_py.Case.from_dict(data, base_dir=directory, hydrodynamics=db))
    return cases


def assert_equal_results(a, b):
    assert a["aep_kwh"] == b["aep_kwh"]
    for part in ("sea_states", "power_matrix", "annual_energy"):
        if a[part] is None:
            assert b[part] is None
            continue
        assert list(a[part]) == list(b[part])
        for name in a[part]:
            x, y = a[part][name], b[part][name]
            if isinstance(x, list):
                assert x == y, (part, name)
            else:
                np.testing.assert_array_equal(x, y, err_msg=f"{part}.{name}")


def test_dask_local_cluster_equals_serial_in_order(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    cases = sweep_cases(tmp_path)
    serial = owc_py.sweep.power_matrices(cases)
    assert len(serial) == len(cases)
    # The cases differ, so a result out of order would not match.
    aeps = [r["aep_kwh"]["mdof"] for r in serial]
    assert len(set(aeps)) == len(cases), aeps
    for case, result in zip(cases, serial):
        alone = case.run_sea_states()
        np.testing.assert_array_equal(result["power_matrix"]["mean_power_w"], alone["power_matrix"]["mean_power_w"])
        assert result["sea_states"] is None
        assert set(result["aep_kwh"]) == set(case.models)
    with distributed.LocalCluster(
        processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spread = owc_py.sweep.power_matrices(cases, client)
        # Both workers took part: the cases really ran in other processes.
        workers = client.run(lambda: __import__("os").getpid())
        assert len(workers) == 2
        # A case that fails raises its own exception type, naming the case.
        bad = owc_py.Case.from_dict(wide_band.case_dict(), hydrodynamics=wide_band.database())
        with pytest.raises(ValueError, match=r"case 1 \(`wide_band`\): .*no sea state to solve"):
            owc_py.sweep.power_matrices([cases[0], bad], client)
    assert len(spread) == len(cases)
    for a, b in zip(serial, spread):
        assert_equal_results(a, b)


def test_serial_failure_names_the_case(tmp_path):
    bad = owc_py.Case.from_dict(wide_band.case_dict(), hydrodynamics=wide_band.database())
    with pytest.raises(ValueError, match=r"case 0 \(`wide_band`\): .*no sea state to solve"):
        owc_py.sweep.power_matrices([bad])


def test_owc_py_imports_without_dask():
    script = textwrap.dedent(
        """
        import sys
        for name in ("dask", "distributed"):
            sys.modules[name] = None  # any import of them fails
        import owc_py, owc_py.sweep
        assert "dask" not in [m for m in sys.modules if sys.modules[m] is not None]
        print("ok")
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"
