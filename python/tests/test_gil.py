"""Long runs release the GIL: other Python threads keep running meanwhile."""

from __future__ import annotations

import threading
import time

import stallflutter as sf


def _long_case() -> sf.Case:
    # Store one sample in 1000 so a long run stays small in memory.
    d = sf.Case.default().to_dict()
    d["simulation"]["output_every"] = 1000
    return sf.Case.from_dict(d)


def test_counter_advances_during_simulate():
    case = _long_case()
    counter = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal counter
        while not stop.is_set():
            counter += 1

    def run(duration_s: float) -> tuple[int, int, float]:
        before = counter
        t0 = time.perf_counter()
        # An LCO: bounded, so the run never decays into (slow) subnormal floats.
        case.simulate(15.5, duration_s=duration_s)
        return before, counter, time.perf_counter() - t0

    counting = threading.Thread(target=count, daemon=True)
    counting.start()
    try:
        # The counter's free-running rate, measured while this thread sleeps (GIL released).
        time.sleep(0.05)
        c0, t0 = counter, time.perf_counter()
        time.sleep(0.2)
        rate = (counter - c0) / (time.perf_counter() - t0)
        # Long enough that a run holding the GIL would block the counter for many switch
        # intervals (5 ms each): grow the run until it takes at least 0.3 s.
        duration = 200.0
        while True:
            before, after, elapsed = run(duration)
            if elapsed >= 0.3 or duration >= 1e5:
                break
            duration *= 2
    finally:
        stop.set()
        counting.join()
    assert elapsed >= 0.3
    # Holding the GIL, the counter could only move during a switch interval or two around the
    # call's entry and exit (~0.01 s worth of counting, ~3 % of the call); released, it runs
    # for the whole call.
    assert after - before > 0.25 * rate * elapsed, (after - before, rate, elapsed)


def test_threads_run_simulations_concurrently():
    """Two simulations in two threads give the same results as run one after the other."""
    case = sf.Case.default()
    results: dict[float, dict] = {}

    def run(u: float) -> None:
        results[u] = case.simulate(u, duration_s=5.0).summary

    threads = [threading.Thread(target=run, args=(u,)) for u in (14.0, 16.0)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for u in (14.0, 16.0):
        assert results[u] == case.simulate(u, duration_s=5.0).summary


def test_counter_advances_during_sweep():
    """The sweep (rayon threads inside) runs with the GIL released, too."""
    case = _long_case()
    counter = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal counter
        while not stop.is_set():
            counter += 1

    counting = threading.Thread(target=count, daemon=True)
    counting.start()
    try:
        time.sleep(0.05)
        c0, t0 = counter, time.perf_counter()
        time.sleep(0.2)
        rate = (counter - c0) / (time.perf_counter() - t0)
        # One continued branch at LCO airspeeds: a single engine thread, so the counting
        # thread keeps a core of its own on a two-core machine.
        duration = 50.0
        while True:
            before, t_start = counter, time.perf_counter()
            case.sweep([15.5, 16.0], 0.0, branches="up", duration_s=duration)
            after, elapsed = counter, time.perf_counter() - t_start
            if elapsed >= 0.3 or duration >= 1e5:
                break
            duration *= 2
    finally:
        stop.set()
        counting.join()
    assert elapsed >= 0.3
    assert after - before > 0.25 * rate * elapsed, (after - before, rate, elapsed)
