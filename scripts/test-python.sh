#!/usr/bin/env bash
# Build the CLI and the Python package, then run the Python tests against the CLI.
#
# Usable from any directory and on a fresh clone: builds `stallflutter` (release), creates
# or reuses the virtual environment target/pyvenv, installs pytest, numpy, matplotlib and the package
# (`pip install ./python`, which builds the extension with maturin), and runs pytest.
# Exits non-zero if any step or test fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

python="${PYTHON:-python3}"
venv="$root/target/pyvenv"

if [[ "${STALLFLUTTER_CLI_BUILT:-}" == 1 && -x "$root/target/release/stallflutter" ]]; then
    echo "== the CLI was built by cargo test (scripts/test-all.sh): target/release/stallflutter"
else
    echo "== building the CLI (cargo build --release -p stallflutter-cli)"
    cargo build --release -p stallflutter-cli
fi

echo "== virtual environment $venv"
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c 'import sys' 2>/dev/null; then
    rm -rf "$venv"
    mkdir -p "$root/target"
    "$python" -m venv "$venv"
fi
vpy="$venv/bin/python"
export PIP_DISABLE_PIP_VERSION_CHECK=1
"$vpy" -m pip install --quiet pytest numpy matplotlib

echo "== installing the package (pip install ./python)"
"$vpy" -m pip install --quiet --force-reinstall --no-deps ./python

echo "== pytest"
export STALLFLUTTER_BIN="${STALLFLUTTER_BIN:-$root/target/release/stallflutter}"
# Run from the repository root so the tests import the installed package, never the source
# folder python/stallflutter (which has no compiled extension).
# -rs lists the reason of any skip; python/tests/conftest.py turns every skip into a failure.
"$vpy" -m pytest python/tests -q -rs -p no:cacheprovider
