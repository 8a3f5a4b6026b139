"""`Case.continuation` returns exactly what `stallflutter continue --json` prints."""

from __future__ import annotations

from pathlib import Path

import pytest

import stallflutter as sf
from test_cli_parity import assert_identical

REPO_ROOT = Path(__file__).resolve().parents[2]
SUBCRITICAL = REPO_ROOT / "cases" / "lee-subcritical.toml"


def test_continuation_equals_cli(cli_json):
    cli = cli_json("continue", str(SUBCRITICAL), "--reduced-velocities", "5.9:6.5", "--at", "6.3")
    py = sf.Case.from_toml(SUBCRITICAL).continuation(reduced_velocities=(5.9, 6.5), at=[6.3])
    assert_identical(py, cli)
    assert sorted(py) == ["branch", "folds", "hopf", "onset", "other_bifurcations"]
    assert [h["kind"] for h in py["hopf"]] == ["subcritical"]
    assert py["onset"]["kind"] == "subcritical-hopf"
    assert py["onset"]["hopf_speed_m_s"] == py["hopf"][0]["speed_m_s"]
    assert len(py["folds"]) == 1 and 6.10 < py["folds"][0]["reduced_velocity"] < 6.15
    keys = {
        "speed_m_s",
        "reduced_velocity",
        "period_s",
        "pitch_amplitude_deg",
        "plunge_amplitude_mm",
        "pitch_centre_deg",
        "plunge_centre_mm",
        "max_floquet_modulus",
        "stable",
        "segment",
    }
    assert all(set(p) == keys for p in py["branch"])
    # The unstable branch from the Hopf point, the stable one after the fold.
    assert not py["branch"][0]["stable"] and py["branch"][-1]["stable"]


def test_full_result_holds_multipliers_and_the_equilibrium():
    full = sf.Case.from_toml(SUBCRITICAL).continuation(
        reduced_velocities=(6.0, 6.4), max_points=12, full=True
    )
    assert full["aero"] == "wagner"
    assert len(full["equilibrium"]) >= 2
    p = full["segments"][0]["points"][0]
    assert len(p["multipliers"]) == 6
    assert p["trivial_multiplier_error"] < 1e-6
    assert full["segments"][0]["stop"] == "work-limit"


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"speeds": (12.0, 14.0), "reduced_velocities": (4.0, 5.0)},
        {"speeds": (14.0, 12.0)},
        {"speeds": (12.0, 14.0), "aero": "theodorsen"},
        {"speeds": (12.0, 14.0), "from_simulation": 30.0},
        {"speeds": (12.0, 14.0), "max_points": 0},
        {"speeds": (12.0, 14.0), "preset_deg": 120.0},
    ],
)
def test_bad_arguments_raise_argument_error(kwargs):
    with pytest.raises(sf.ArgumentError):
        sf.Case.default().continuation(**kwargs)
