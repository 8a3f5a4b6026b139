"""Ctrl-C stops long calls within about a second (issue 9): a subprocess runs a long
`simulate`, `sweep`, `reproduce` or `continuation`, is sent SIGINT, and must end with
KeyboardInterrupt soon after."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

CALLS = {
    "simulate": "case.simulate(15.5, duration_s=9500.0)",
    "sweep": "case.sweep([10.0 + 0.05 * i for i in range(200)], duration_s=200.0)",
    "reproduce": "sf.reproduce(duration_s=200.0)",
    "continuation": "case.continuation(speeds=(5.0, 40.0), max_points=400)",
}


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a subprocess")
@pytest.mark.parametrize("name", sorted(CALLS))
def test_ctrl_c_stops_a_long_call(name):
    code = (
        "import sys, stallflutter as sf\n"
        "case = sf.Case.default()\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    {CALLS[name]}\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    sys.exit(7)\n"
        "print('finished', flush=True)\n"
    )
    p = subprocess.Popen(
        [sys.executable, "-c", code],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        pytest.fail(f"{name}: still running 10 s after SIGINT")
    elapsed = time.monotonic() - t0
    assert p.returncode == 7, (out, err)
    assert "interrupted" in out
    assert elapsed < 2.0, f"{name}: {elapsed:.2f} s after SIGINT"
