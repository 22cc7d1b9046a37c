#!/usr/bin/env bash
# Times the tools users would pick instead of mpm, on the same data and QP:
# statsmodels' grangercausalitytests(maxlag=20) on the four Wood-Berry pairs, and
# Clarabel's and OSQP's Python interfaces on the wood-berry-constrained QP family.
# Optional and not part of CI: it creates its own virtual environment from the
# package index under target/peers/venv. Usage (from the workspace root):
#   bash benches/peers/run.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="$root/target/peers"
venv="$out/venv"
mkdir -p "$out"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --upgrade pip
    "$venv/bin/pip" install --quiet numpy scipy statsmodels clarabel osqp
fi
cargo run --quiet --release -p benches --bin export-peers -- "$out/inputs.json"
"$venv/bin/python" "$root/benches/peers/run.py" "$out/inputs.json"
