#!/usr/bin/env bash
# The whole test suite: formatting, lints, every Rust test, 60 s of fuzzing, then the Python module built with
# maturin into .venv and its pytest suite. Installs what it needs (Python packages into .venv).
#
# Everything is built once, in the `ci` profile (Cargo.toml: optimized, with debug assertions and
# overflow checks): the test executables, the `owc` and `owc-fuzz` binaries (with the workspace's
# unified features, so no dependency is compiled twice), the Python extension module and the CLI
# the Python tests call (OWC_BINARY). docs/RELIABILITY.md ("CI time") has the per-stage times.
set -euo pipefail
cd "$(dirname "$0")/.."
PROFILE=ci

# Each stage line gives the wall clock and the CPU time (user, system) that the suite's commands
# have used so far: the second line of bash's `times`, the children's. (`times` runs in this shell,
# redirected to a file: in a pipe or a `$(…)` it would report the subshell's own, empty, times.)
STAGE_TIMES=$(mktemp)
trap 'rm -f "$STAGE_TIMES"' EXIT
stage() {
    times >"$STAGE_TIMES"
    echo "== $1 ($(date -u +%H:%M:%S); CPU so far: $(tail -n 1 "$STAGE_TIMES"))"
}

stage "cargo fmt --check"
cargo fmt --all -- --check
stage "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
# The benchmarks are type-checked by clippy above and run by `cargo bench`.
stage "cargo build: tests and binaries, profile $PROFILE"
# Not the benchmarks' package: criterion would change the features of shared crates (benches/Cargo.toml).
WORKSPACE=(--workspace --exclude owc-benches)
cargo build --profile "$PROFILE" "${WORKSPACE[@]}" --bins --tests
stage "cargo test"
cargo test --profile "$PROFILE" "${WORKSPACE[@]}" --lib --bins --tests

# 60 s of mutation fuzzing in all (docs/FUZZING.md), with the binary built above. A crash is saved
# in fuzz/crashes/ and fails the suite; findings (numbers printed in full, known ones listed in
# docs/FUZZING.md) go to target/ and do not. OWC_FUZZ_SEED picks another sequence of inputs.
stage "fuzz: table, case, BEM, spectrum, scatter and validation files, 10 s each"
for target in table case bem spectrum scatter validation; do
    "target/$PROFILE/owc-fuzz" run "$target" --seconds 10 \
        --seed "${OWC_FUZZ_SEED:-1}" --findings target/fuzz-findings
done

stage "python: build owc_py into .venv and run pytest"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r python/requirements-test.txt
# The `ci` profile, not `test`: cargo's `test` profile makes maturin pick a test executable
# instead of the extension module ("cannot dynamically load position-independent executable").
VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" \
    .venv/bin/maturin develop --quiet --profile "$PROFILE" -m crates/owc-py/Cargo.toml
export OWC_BINARY="$PWD/target/$PROFILE/owc"
# Two pytest processes (pytest-xdist) on the machine's two cores: 94 → 67 s of wall on the idle
# machine (docs/RELIABILITY.md, "CI time"); every test uses its own tmp_path.
cd python/tests && ../../.venv/bin/python -m pytest -q -n 2 --durations=15 .
stage "done"
