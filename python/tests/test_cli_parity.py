"""Python results equal the CLI's CSV for every shipped case, to the last printed digit."""
import csv
import math
import subprocess

import numpy as np
import pytest

import owc_py
from conftest import CASES, ROOT, owc_command


@pytest.fixture(scope="module")
def cli_outputs(tmp_path_factory):
    outputs = {}
    for case in CASES:
        out = tmp_path_factory.mktemp(case.stem)
        subprocess.run(
            [*owc_command(), "run", str(case), "--output", str(out), "--quiet"],
            check=True,
            cwd=ROOT,
        )
        outputs[case] = out
    return outputs


def assert_same(columns, csv_path, key="omega_rad_s"):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(columns[key])
    for name, values in columns.items():
        for row, value in zip(rows, values):
            text = row[name]
            if isinstance(value, str):
                assert text == value, name
            elif text == "":
                # An empty cell: NaN for a number, -1 for a count (the seed of a mean row).
                assert math.isnan(value) or value == -1, name
            else:
                # The CSV holds the shortest round-trip form: parsing it gives the same f64.
                assert float(text) == float(value), (name, text, value)


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_frequency_domain_equals_cli(case, cli_outputs):
    columns = owc_py.Case.from_toml(case).run_frequency_domain()
    assert set(columns) == {name for name, _, _ in owc_py.columns("frequency_domain")}
    assert_same(columns, cli_outputs[case] / "frequency_domain.csv")


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_time_domain_equals_cli(case, cli_outputs):
    path = cli_outputs[case] / "time_domain.csv"
    if not path.exists():
        pytest.skip("the case asks for no time domain")
    rows, series = owc_py.Case.from_toml(case).run_time_domain(seas="regular")
    assert_same(rows, path)
    for item in series:
        name = f"time_series_{item['model']}_omega_{item['omega_rad_s']:.4f}.csv"
        with open(cli_outputs[case] / name, newline="") as f:
            rows_csv = list(csv.DictReader(f))
        assert len(rows_csv) == len(item["series"]["time_s"])
        assert np.array_equal(np.array([float(r["chamber_pressure_pa"]) for r in rows_csv]), item["series"]["chamber_pressure_pa"])


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_irregular_time_domain_equals_cli(case, cli_outputs):
    path = cli_outputs[case] / "irregular_time_domain.csv"
    loaded = owc_py.Case.from_toml(case)
    if not path.exists():
        with pytest.raises(ValueError, match="no irregular runs"):
            loaded.run_time_domain(seas="irregular")
        return
    # The default for a case with irregular runs.
    rows, series = loaded.run_time_domain()
    assert list(rows) == [name for name, _, _ in owc_py.columns("irregular_time_domain")]
    assert_same(rows, path, key="model")
    assert series, "the case names sea states to record"
    for item in series:
        name = f"time_series_{item['model']}_sea_state_{item['sea_state']}_seed_{item['seed']}.csv"
        with open(cli_outputs[case] / name, newline="") as f:
            rows_csv = list(csv.DictReader(f))
        assert len(rows_csv) == len(item["series"]["time_s"])
        for column in ("wave_elevation_m", "chamber_pressure_pa"):
            assert np.array_equal(np.array([float(r[column]) for r in rows_csv]), item["series"][column]), column
