"""Long runs release the GIL: other Python threads keep running meanwhile."""

from __future__ import annotations

import threading

import stallflutter as sf


def _long_case() -> sf.Case:
    # Store one sample in 1000 so a long run stays small in memory.
    d = sf.Case.default().to_dict()
    d["simulation"]["output_every"] = 1000
    return sf.Case.from_dict(d)


def test_counter_advances_during_simulate(gil_released):
    case = _long_case()
    # An LCO: bounded, so the run never decays into (slow) subnormal floats.
    gil_released(lambda d: case.simulate(15.5, duration_s=d), 200.0, 1e5)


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


def test_counter_advances_during_sweep(gil_released):
    """The sweep (rayon threads inside) runs with the GIL released, too."""
    case = _long_case()
    # One continued branch at LCO airspeeds: a single engine thread, so the counting thread
    # keeps a core of its own on a two-core machine.
    gil_released(
        lambda d: case.sweep([15.5, 16.0], 0.0, branches="up", duration_s=d), 50.0, 1e5
    )
