#!/usr/bin/env bash
# The Python front's CI step (.ci/run runs it after the README's test command):
# a fresh virtual environment with maturin, pytest, pandas and mypy from the
# package index (a clean machine has only the Rust toolchain and CPython), the
# package built into it (the dev profile and the workspace's target folder, so
# the test build's dependencies are reused), then pytest, the notebook example
# and mypy --strict on the example, the package and its tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
python=${PYTHON:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv "$work/venv"
venv="$work/venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r python/requirements-ci.txt
echo "-- maturin develop (python/)"
VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" \
    maturin develop --quiet --manifest-path python/Cargo.toml
echo "-- pytest python/tests"
cargo build --quiet -p mpm
MPM_BIN="${CARGO_TARGET_DIR:-$PWD/target}/debug/mpm" "$venv/bin/python" -m pytest -q -p no:cacheprovider --doctest-modules python/mpm python/tests
echo "-- python examples/python/notebook.py"
"$venv/bin/python" examples/python/notebook.py >/dev/null
echo "-- mypy --strict"
"$venv/bin/mypy" --strict --cache-dir "$work/mypy" examples/python/notebook.py python/mpm python/tests
