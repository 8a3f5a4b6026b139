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


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A skipped test is a failure: every test's data and dependencies are part of the
    repository or of the test environment (`scripts/test-python.sh`), so a skip would hide a
    broken checkout or setup."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail"):
        report.outcome = "failed"
        report.longrepr = f"skipped tests are not allowed (data or dependency missing): {report.longrepr}"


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


def assert_gil_released(call: Callable[[float], object], size: float, limit: float) -> None:
    """Check that `call(size)` releases the GIL: a counting thread keeps running meanwhile.

    `size` (e.g. a simulated duration) is doubled until one call takes at least 0.3 s or
    reaches `limit`. Holding the GIL, the counter could only move during a switch interval or
    two (5 ms each) around the call's entry and exit, ~3 % of the call; released, it runs for
    the whole call, so it must advance by more than a quarter of its free-running rate.
    """
    import threading
    import time

    counter = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal counter
        while not stop.is_set():
            counter += 1

    counting = threading.Thread(target=count, daemon=True)
    counting.start()
    try:
        # The counter's free-running rate, measured while this thread sleeps (GIL released).
        time.sleep(0.05)
        c0, t0 = counter, time.perf_counter()
        time.sleep(0.2)
        rate = (counter - c0) / (time.perf_counter() - t0)
        while True:
            before, t_start = counter, time.perf_counter()
            call(size)
            after, elapsed = counter, time.perf_counter() - t_start
            if elapsed >= 0.3 or size >= limit:
                break
            size *= 2
    finally:
        stop.set()
        counting.join()
    assert elapsed >= 0.3
    assert after - before > 0.25 * rate * elapsed, (after - before, rate, elapsed)


@pytest.fixture(scope="session")
def gil_released() -> Callable[[Callable[[float], object], float, float], None]:
    """`gil_released(call, size, limit)`: see `assert_gil_released`."""
    return assert_gil_released
