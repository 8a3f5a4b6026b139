#!/usr/bin/env bash
# All tests: the Rust workspace (library, CLI) and the Python bindings.
# Usable from any directory and on a fresh clone; needs cargo and python3 (>= 3.10) with venv.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
echo "== Rust: cargo test --workspace --release"
cargo test --workspace --release
echo "== Python: scripts/test-python.sh"
# `cargo test` has just built target/release/stallflutter (the CLI tests run it); a separate
# `cargo build -p stallflutter-cli` would rebuild the library with another feature set (no
# dev-dependencies), ~3 min on 2 cores, for the same code.
STALLFLUTTER_CLI_BUILT=1 bash "$root/scripts/test-python.sh"
