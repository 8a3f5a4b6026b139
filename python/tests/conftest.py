"""Shared fixtures: the repository root and the CLI binary the results are compared with."""

from __future__ import annotations

import json
import os
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def cli_bin() -> Path:
    """The `stallflutter` CLI: `$STALLFLUTTER_BIN`, default `target/release/stallflutter`."""
    path = Path(os.environ.get("STALLFLUTTER_BIN", "target/release/stallflutter"))
    if not path.is_absolute():
        path = REPO_ROOT / path
    if not path.is_file():
        pytest.fail(
            f"CLI binary {path} not found: build it with `cargo build --release -p "
            "stallflutter-cli` or set STALLFLUTTER_BIN"
        )
    return path


@pytest.fixture(scope="session")
def cli_json(cli_bin: Path) -> Callable[..., Any]:
    """Run the CLI with `--json` and return the parsed output."""

    def run(*args: str) -> Any:
        out = subprocess.run(
            [str(cli_bin), *args, "--json"],
            check=True,
            capture_output=True,
            text=True,
            timeout=300,
        )
        return json.loads(out.stdout)

    return run
