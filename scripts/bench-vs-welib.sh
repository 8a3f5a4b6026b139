#!/usr/bin/env bash
# 20 s of prescribed pitching (NACA 0012, k = 0.1, M = 0.3) in stallflutter and in welib;
# prints both net times and their ratio. See scripts/bench-vs-welib.py for the task, how the
# times are taken and how to install welib. Usage: bash scripts/bench-vs-welib.sh [python] [--repeat N]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py="${1:-python3}"
shift || true
cd "$root"
cargo build --release -q -p stallflutter-cli
exec "$py" "$root/scripts/bench-vs-welib.py" "$@"
