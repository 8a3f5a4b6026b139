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
        case.simulate(10.0, duration_s=duration_s)
        return before, counter, time.perf_counter() - t0

    counting = threading.Thread(target=count, daemon=True)
    counting.start()
    try:
        time.sleep(0.05)
        # Long enough that a run holding the GIL would block the counter for many switch
        # intervals (5 ms): grow the run until it takes at least 0.3 s.
        duration = 100.0
        while True:
            before, after, elapsed = run(duration)
            if elapsed >= 0.3 or duration >= 1e5:
                break
            duration *= 4
    finally:
        stop.set()
        counting.join()
    # With the GIL held the counter could move only at the call's entry and exit; released, it
    # runs freely for the whole call (millions of increments per second).
    assert elapsed >= 0.3
    assert after - before > 10_000, (after - before, elapsed)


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
