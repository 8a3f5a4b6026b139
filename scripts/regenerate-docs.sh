#!/usr/bin/env bash
# Regenerate the tool-made parts of docs/ from the current engine (run after any change to the
# physics or the integrator, then review `git diff docs/`):
#
#   docs/figures/fig*.png, vg_0deg.png        <- stallflutter reproduce (embedded case)
#   docs/validation.md, paper-checks table    <- its checks.md      (between <!-- checks:begin/end -->)
#   docs/validation.md, readings-study table  <- stallflutter reproduce --readings, readings.md
#                                                (between <!-- readings:begin/end -->)
#
# The raw outputs stay in target/regenerate-docs/ (summary.json, report.html, readings.csv, ...).
# Numbers quoted in the prose of README.md, docs/model.md and docs/validation.md come from these
# outputs and from the commands named next to them; check them against the new tables.
# Usage: bash scripts/regenerate-docs.sh [--no-readings]   (the study takes a few minutes)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
readings=1
[[ "${1:-}" == "--no-readings" ]] && readings=0

cargo build --release -p stallflutter-cli
bin="$root/target/release/stallflutter"
out="$root/target/regenerate-docs"
mkdir -p "$out"

# splice FILE MARKER CONTENT: replace the lines between <!-- MARKER:begin --> and
# <!-- MARKER:end --> of FILE by the file CONTENT.
splice() {
    grep -qx "<!-- $2:begin -->" "$1" && grep -qx "<!-- $2:end -->" "$1" \
        || { echo "markers <!-- $2:begin/end --> missing in $1" >&2; exit 1; }
    awk -v m="$2" -v f="$3" '
        $0 == "<!-- " m ":begin -->" { print; while ((getline line < f) > 0) print line; skip = 1; next }
        $0 == "<!-- " m ":end -->" { skip = 0 }
        !skip { print }' "$1" > "$1.tmp"
    mv "$1.tmp" "$1"
}

echo "== stallflutter reproduce"
"$bin" reproduce --out "$out/reproduce"
for f in docs/figures/fig*.png docs/figures/vg_0deg.png; do
    cp "$out/reproduce/$(basename "$f")" "$f"
done
splice docs/validation.md checks "$out/reproduce/checks.md"

if [[ $readings == 1 ]]; then
    echo "== stallflutter reproduce --readings"
    "$bin" reproduce --readings --out "$out/readings"
    splice docs/validation.md readings "$out/readings/readings.md"
fi
echo "done: review git diff docs/"
