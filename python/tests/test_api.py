"""Shapes, dtypes and the case API."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import stallflutter as sf

FLOAT_SERIES = [f for f in sf.SERIES_FIELDS if f != "phase"]


def test_public_names():
    for name in [
        "Case",
        "Simulation",
        "StallflutterError",
        "CaseError",
        "ArgumentError",
        "NumericalError",
    ]:
        assert name in sf.__all__
        assert getattr(sf, name).__module__ == "stallflutter"
    assert isinstance(sf.__version__, str) and sf.__version__
    assert sf.Case.__doc__ and sf.Case.simulate.__doc__ and sf.Simulation.__doc__


def test_array_dtypes_and_shapes():
    sim = sf.Case.default().simulate(20.0, duration_s=4)
    n = round(4 / 1e-3) + 1
    assert len(sim) == n
    for name in FLOAT_SERIES:
        a = getattr(sim, name)
        assert isinstance(a, np.ndarray), name
        assert a.dtype == np.float64, name
        assert a.ndim == 1 and a.shape == (n,), name
        assert np.all(np.isfinite(a)), name
    assert sim.phase.dtype == np.uint8 and sim.phase.shape == (n,)
    assert set(np.unique(sim.phase)) <= {0, 1, 2}
    assert 1 in sim.phase, "the LCO at 20 m/s sheds vortices"
    assert sim.t[0] == 0.0 and sim.t[-1] == pytest.approx(4.0, abs=1e-12)
    assert np.all(np.diff(sim.t) > 0)


def test_samples_follow_the_sample_interval_not_the_step():
    # The series is sampled from the dense output every simulation.sample_dt_s (1 ms in the
    # paper case), whatever the integration step.
    assert sf.Case.default().to_dict()["simulation"]["sample_dt_s"] == 0.001
    sim = sf.Case.default().simulate(12.0, duration_s=2.0, dt_s=0.002)
    assert sim.t.shape == (2001,)
    assert sim.summary["dt_s"] == 0.002 and sim.summary["duration_s"] == 2.0
    assert sim.t[1] == pytest.approx(0.001, abs=1e-15)


def test_default_duration_is_the_cases():
    sim = sf.Case.default().simulate(10.0)
    assert (
        sim.summary["duration_s"] == sf.Case.default().to_dict()["simulation"]["duration_s"] == 20.0
    )
    assert len(sim) == 20001


def test_arrays_are_read_only_and_series_dict():
    sim = sf.Case.default().simulate(15.5, duration_s=1)
    with pytest.raises(ValueError):
        sim.pitch_deg[0] = 1.0
    s = sim.series()
    assert list(s) == list(sf.SERIES_FIELDS)
    assert s["pitch_deg"] is sim.pitch_deg
    assert "Simulation(samples=1001" in repr(sim)


def test_summary_is_consistent_with_arrays():
    sim = sf.Case.default().simulate(15.5, duration_s=4)
    s = sim.summary
    lo, hi = s["window_s"]
    w = (sim.t >= lo - 1e-12) & (sim.t <= hi + 1e-12)
    assert s["pitch_max_deg"] == pytest.approx(sim.pitch_deg[w].max(), rel=1e-12)
    assert s["pitch_min_deg"] == pytest.approx(sim.pitch_deg[w].min(), rel=1e-12)
    assert s["response"] in {"decaying", "lco", "growing", "diverging", "irregular", "settling", "too-short"}


def test_deterministic():
    a = sf.Case.default().simulate(15.5, duration_s=2)
    b = sf.Case.default().simulate(15.5, duration_s=2)
    assert a.summary == b.summary
    np.testing.assert_array_equal(a.cl, b.cl)


def test_case_round_trips():
    case = sf.Case.default()
    d = case.to_dict()
    assert isinstance(d, dict) and set(d) >= {"structure", "flow", "aero", "simulation", "flutter"}
    assert sf.Case.from_dict(d) == case
    assert sf.Case.from_toml_str(case.to_toml()) == case
    assert sf.Case.dos_santos_2017() == case
    assert pickle.loads(pickle.dumps(case)) == case
    assert copy.deepcopy(case) == case
    assert case.name and isinstance(case.description, str)
    assert repr(case).startswith("Case(")
    # to_dict is a copy
    d["structure"]["chord_m"] = 1.0
    assert case.to_dict()["structure"]["chord_m"] != 1.0


def test_from_dict_accepts_ints_and_edits_apply():
    d = sf.Case.default().to_dict()
    d["flutter"]["speed_max_m_s"] = 40  # an int where the schema has a float
    d["simulation"]["output_every"] = 10
    case = sf.Case.from_dict(d)
    assert case != sf.Case.default()
    assert case.to_dict()["flutter"]["speed_max_m_s"] == 40.0
    sim = case.simulate(12.0, duration_s=1.0)
    assert len(sim) == 101


def test_stability_dict():
    st = sf.Case.default().stability(12.0)
    assert st["speed_m_s"] == 12.0
    assert all(len(e) == 2 for e in st["eigenvalues"])
    assert st["modes"] and {"real", "imag", "frequency_hz", "damping_ratio"} <= set(st["modes"][0])


def test_flutter_keys():
    r = sf.Case.default().flutter()
    assert set(r) == {
        "preset_deg",
        "aero",
        "status",
        "flutter_speed_m_s",
        "reduced_velocity",
        "frequency_hz",
        "note",
        "detail",
    }
    assert 10.0 < r["flutter_speed_m_s"] < 20.0


def test_package_docstring_example():
    import doctest

    failures, tried = doctest.testmod(sf, verbose=False, report=True)
    assert tried >= 5 and failures == 0


# --- sweep ---------------------------------------------------------------------------------

STRING_COLUMNS = {"branch", "response"}


def test_sweep_arrays_dtypes_and_shapes():
    case = sf.Case.default()
    speeds = np.array([12.0, 14.0, 16.0])
    a = case.sweep_arrays(speeds, [0.0, 11.5], duration_s=6.0)
    n = 3 * 2 * 3
    assert isinstance(a, dict) and list(a) == list(sf.SWEEP_FIELDS)
    for name, col in a.items():
        assert isinstance(col, np.ndarray), name
        assert col.ndim == 1 and col.shape == (n,), name
        if name in STRING_COLUMNS:
            assert col.dtype.kind == "U", name
        else:
            assert col.dtype == np.float64, name
    assert set(a["branch"]) == {"up", "down", "fresh"}
    assert set(a["response"]) <= {"decaying", "lco", "growing", "diverging", "irregular", "settling", "too-short"}
    np.testing.assert_array_equal(a["pitch_pp_deg"], a["pitch_max_deg"] - a["pitch_min_deg"])
    np.testing.assert_array_equal(a["plunge_pp_mm"], a["plunge_max_mm"] - a["plunge_min_mm"])
    for name in ("preset_deg", "speed_m_s", "pitch_max_deg", "pitch_min_deg", "incidence_max_deg"):
        assert np.all(np.isfinite(a[name])), name


def test_sweep_arrays_match_the_dict_form():
    case = sf.Case.default()
    d = case.sweep([13.0, 15.0], [0.0], branches=["up", "fresh"], duration_s=5.0)
    a = case.sweep_arrays([13.0, 15.0], [0.0], branches=["up", "fresh"], duration_s=5.0)
    assert len(d["points"]) == len(a["speed_m_s"]) == 4
    for i, p in enumerate(d["points"]):
        for key, value in p.items():
            got = a[key][i].item()
            if value is None:
                assert math.isnan(got), key
            else:
                assert got == value and type(got) is type(value), key


def test_sweep_result_layout_and_order():
    case = sf.Case.default()
    d = case.sweep([15, 12, 13.5, 12], [11.5, 0], duration_s=4)
    assert set(d) == {"aero", "points"} and d["aero"] == "bl"
    # The keys of a point are the columns of the CLI's bifurcation.csv.
    keys = [
        "preset_deg",
        "speed_m_s",
        "branch",
        "pitch_max_deg",
        "pitch_min_deg",
        "plunge_max_mm",
        "plunge_min_mm",
        "frequency_hz",
        "response",
        "pitch_mean_deg",
        "plunge_mean_mm",
        "incidence_max_deg",
        "vortex_incidence_deg",
        "reattachment_incidence_deg",
    ]
    assert keys == sf.SWEEP_FIELDS[:14]
    assert all(sorted(p) == sorted(keys) for p in d["points"])
    # Preset as given, then branch (up, down, fresh), then airspeed ascending, de-duplicated.
    order = [(p["preset_deg"], p["branch"], p["speed_m_s"]) for p in d["points"]]
    expected = [
        (pr, b, u) for pr in (11.5, 0.0) for b in ("up", "down", "fresh") for u in (12, 13.5, 15)
    ]
    assert order == expected


def test_sweep_defaults():
    case = sf.Case.default()
    d = case.sweep([14.0], duration_s=3.0)
    assert [p["branch"] for p in d["points"]] == ["up", "down", "fresh"]
    assert {p["preset_deg"] for p in d["points"]} == {case.to_dict()["structure"]["preset_deg"]}
    assert d["aero"] == case.to_dict()["aero"]["model"]
    # Explicit None is the default, a scalar is one airspeed / preset.
    assert case.sweep([14.0], None, None, None, 3.0) == d
    assert case.sweep(14.0, 0.0, duration_s=3.0) == case.sweep([14.0], [0.0], duration_s=3.0)
    assert case.sweep([14.0], branches="up, fresh", duration_s=3.0) == case.sweep(
        [14.0], branches=("fresh", "up"), duration_s=3.0
    )
    assert case.sweep([14.0], aero="bl-attached", duration_s=3.0)["aero"] == "bl-attached"


def test_sweep_fresh_points_are_simulations_from_rest():
    """A `fresh` point is the settled response of `simulate` at the same airspeed."""
    case = sf.Case.default()
    a = case.sweep_arrays([12.0, 15.5], 0.0, branches="fresh", duration_s=5.0)
    for i, u in enumerate(a["speed_m_s"]):
        s = case.simulate(float(u), preset_deg=0.0, duration_s=5.0).summary
        assert a["response"][i] == s["response"]
        for key in ("pitch_max_deg", "pitch_min_deg", "plunge_max_mm", "plunge_min_mm"):
            assert a[key][i] == s[key], key


def test_sweep_deterministic():
    case = sf.Case.default()
    args = ([12.0, 13.0, 14.0, 15.0], [0.0, 11.5])
    assert case.sweep(*args, duration_s=4.0) == case.sweep(*args, duration_s=4.0)


def test_sweep_docstrings():
    assert "SWEEP_FIELDS" in sf.__all__ and len(sf.SWEEP_FIELDS) == len(set(sf.SWEEP_FIELDS))
    assert sf.Case.sweep.__doc__ and "sweep --json" in sf.Case.sweep.__doc__
    assert sf.Case.sweep_arrays.__doc__ and "SWEEP_FIELDS" in sf.Case.sweep_arrays.__doc__
    assert "branches=('up', 'down', 'fresh')" in sf.Case.sweep.__text_signature__
