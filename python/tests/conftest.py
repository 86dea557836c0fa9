import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "cases").glob("*.toml"))


def owc_command():
    """The `owc` command line: the binary scripts/test.sh built (OWC_BINARY, the same profile and
    features as the extension module, so nothing is compiled twice), else `cargo run --release`."""
    binary = os.environ.get("OWC_BINARY")
    if binary:
        return [binary]
    return ["cargo", "run", "--quiet", "--release", "-p", "owc-cli", "--"]


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: takes over a minute (still run in CI)")


@pytest.fixture(scope="session")
def root():
    return ROOT
