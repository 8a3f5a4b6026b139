"""`Case.stability_sweep`: the V-g / V-f diagram equals `stallflutter stability --speeds --json`."""

from __future__ import annotations

import numpy as np
import pytest

import stallflutter as sf
from test_cli_parity import assert_identical

ARRAYS = ("speed_m_s", "frequency_hz", "damping_ratio", "real_per_s", "mac_previous")


def test_stability_sweep_equals_cli(cli_json):
    cli = cli_json("stability", "--speeds", "1:20:0.5")
    py = sf.Case.default().stability_sweep(np.arange(1.0, 20.0 + 1e-9, 0.5))
    for mode in py["modes"]:
        for k in ARRAYS:
            assert isinstance(mode[k], np.ndarray) and mode[k].dtype == np.float64
            mode[k] = mode[k].tolist()
    assert_identical(py, cli)
    # The crossing is the flutter search's, and a tracked mode's damping changes sign there.
    assert py["flutter"] == sf.Case.default().flutter()
    m = py["modes"][py["flutter_mode"]]
    uf = py["flutter"]["flutter_speed_m_s"]
    z = np.interp(uf, m["speed_m_s"], m["damping_ratio"])
    assert abs(z) < 2e-3


def test_stability_sweep_rejects_bad_speeds():
    case = sf.Case.default()
    for speeds in ([5.0], [2.0, 1.0], [1.0, float("nan")], np.linspace(1, 20, 10_001)):
        with pytest.raises(sf.ArgumentError, match="speeds"):
            case.stability_sweep(speeds)
