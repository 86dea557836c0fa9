import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "cases").glob("*.toml"))


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: takes over a minute (still run in CI)")


@pytest.fixture(scope="session")
def root():
    return ROOT
