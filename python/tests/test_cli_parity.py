"""Python results equal the CLI's CSV for every shipped case, to the last printed digit."""
import csv
import math
import subprocess

import numpy as np
import pytest

import owc_py
from conftest import CASES, ROOT


@pytest.fixture(scope="module")
def cli_outputs(tmp_path_factory):
    outputs = {}
    for case in CASES:
        out = tmp_path_factory.mktemp(case.stem)
        subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "owc-cli", "--", "run", str(case), "--output", str(out), "--quiet"],
            check=True,
            cwd=ROOT,
        )
        outputs[case] = out
    return outputs


def assert_same(columns, csv_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(columns["omega_rad_s"])
    for name, values in columns.items():
        for row, value in zip(rows, values):
            text = row[name]
            if isinstance(value, str):
                assert text == value, name
            elif text == "":
                assert math.isnan(value), name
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
    rows, series = owc_py.Case.from_toml(case).run_time_domain()
    assert_same(rows, path)
    for item in series:
        name = f"time_series_{item['model']}_omega_{item['omega_rad_s']:.4f}.csv"
        with open(cli_outputs[case] / name, newline="") as f:
            rows_csv = list(csv.DictReader(f))
        assert len(rows_csv) == len(item["series"]["time_s"])
        assert np.array_equal(np.array([float(r["chamber_pressure_pa"]) for r in rows_csv]), item["series"]["chamber_pressure_pa"])
