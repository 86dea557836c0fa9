"""The Python module runs the same engine as the CLI (issue 5 fills the module in)."""
import csv
import pathlib
import subprocess

import pytest

import owc_py

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "lab_buoy.toml"


def test_version():
    assert owc_py.__version__


def test_frequency_domain_equals_the_cli_csv(tmp_path):
    columns = owc_py.run_frequency_domain(str(CASE))
    subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "owc-cli", "--", "run", str(CASE), "--output", str(tmp_path)],
        check=True,
        cwd=ROOT,
    )
    with open(tmp_path / "frequency_domain.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(columns["omega_rad_s"])
    for name, values in columns.items():
        assert [r[name] for r in rows] == values, name


def test_bad_input_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        owc_py.run_frequency_domain(str(tmp_path / "missing.toml"))
