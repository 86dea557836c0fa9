#!/usr/bin/env bash
# The whole test suite: formatting, lints, every Rust test, then the Python module built with
# maturin into .venv and its pytest suite. Installs what it needs (Python packages into .venv).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo test"
cargo test --workspace --all-targets

echo "== python: build owc_py into .venv and run pytest"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r python/requirements-test.txt
VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" \
    .venv/bin/maturin develop --quiet --release -m crates/owc-py/Cargo.toml
cd python/tests && ../../.venv/bin/python -m pytest -q .
