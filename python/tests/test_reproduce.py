"""`stallflutter.reproduce` / `Case.reproduce` equal the CLI's `reproduce` (`summary.json`),
and `stallflutter.readings` equals `reproduce --readings --json`.

Reduced settings keep the runs short (1 m/s airspeed steps, 6 s runs; for the readings study
4 m/s steps and 2 s runs): the equality of the records does not depend on the resolution.
"""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import stallflutter as sf
from test_cli_parity import assert_identical

FAST = {"speed_step_m_s": 1.0, "duration_s": 6.0}


def cli_reproduce(cli_bin: Path, out: Path, *extra: str) -> dict:
    subprocess.run(
        [str(cli_bin), "reproduce", *extra, "--out", str(out), "--speed-step", "1", "--duration", "6"],
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def default_run() -> sf.Reproduction:
    return sf.reproduce(**FAST)


def test_reproduce_equals_summary_json(default_run, cli_bin, tmp_path):
    cli = cli_reproduce(cli_bin, tmp_path / "out")
    assert_identical(default_run.summary, cli)
    s = default_run.summary
    assert s["case"]["name"] == "dos-santos-2017"
    assert s["total"] == len(sf.PAPER_CHECK_IDS) == 14
    assert [c["id"] for c in s["paper_checks"]] == sf.PAPER_CHECK_IDS
    assert s["agreeing"] == sum(c["agrees"] for c in s["paper_checks"])
    assert s["settings"]["speed_step_m_s"] == 1.0 and s["settings"]["duration_s"] == 6.0
    # Continuation of every preset: one onset sentence each, the branches in `continuation`.
    presets = [0.0, 11.5, 12.5, 17.5, 19.5]
    assert [o["preset_deg"] for o in s["continuation_onsets"]] == presets
    assert all(o["sentence"] and o["kind"] != "failed" for o in s["continuation_onsets"])
    assert [c["preset_deg"] for c in default_run.continuation] == presets
    zero = default_run.continuation[0]["record"]
    first = s["continuation_onsets"][0]
    assert (zero["onset"]["kind"], zero["onset"]["sentence"]) == (first["kind"], first["sentence"])
    assert first["kind"] == "supercritical-hopf"
    assert zero["hopf"][0]["speed_m_s"] == pytest.approx(s["linear_flutter_speed_m_s"], rel=5e-3)


def test_case_reproduce_with_another_reading_equals_the_cli_on_its_file(cli_bin, tmp_path):
    d = sf.Case.default().to_dict()
    d["conventions"]["pitch_spring_reference"] = "structural"
    d["name"] = "structural-spring"
    case = sf.Case.from_dict(d)
    path = tmp_path / "case.toml"
    path.write_text(case.to_toml())
    cli = cli_reproduce(cli_bin, tmp_path / "out", str(path))
    py = case.reproduce(**FAST)
    assert_identical(py.summary, cli)
    assert py.summary["case"]["conventions"]["pitch_spring_reference"] == "structural"
    report = (tmp_path / "out" / "report.html").read_text()
    assert str(path) in report and "structural-spring" in report


def test_reproduction_arrays_equal_the_cli_csv_files(default_run, cli_bin, tmp_path):
    out = tmp_path / "out"
    cli_reproduce(cli_bin, out)
    with open(out / "bifurcation.csv") as f:
        rows = list(csv.DictReader(f))
    b = default_run.bifurcation
    assert list(b) == sf.SWEEP_FIELDS
    assert len(rows) == len(b["speed_m_s"])
    # The CSV holds 9 significant digits.
    got = np.array([float(r["pitch_max_deg"]) for r in rows])
    np.testing.assert_allclose(got, b["pitch_max_deg"], rtol=1e-8, atol=1e-12)
    assert [r["branch"] for r in rows] == list(b["branch"])
    ev = default_run.stall_events
    assert set(ev) == {
        "preset_deg",
        "speed_m_s",
        "vortex_incidence_deg",
        "reattachment_incidence_deg",
        "incidence_max_deg",
    }
    assert ev["speed_m_s"].dtype == np.float64
    spec = default_run.spectra
    assert spec is not None and len(spec) == 17
    assert spec[0]["frequency_hz"].shape == spec[0]["psd_pitch_deg2_per_hz"].shape
    assert [lp["figure"] for lp in default_run.loops] == ["fig13"] * 2 + ["fig14"] * 3
    assert [h["label"] for h in default_run.histories] == ["wind-off", "14.2 m/s"]


def test_figure_data_and_continuation_can_be_left_out():
    r = sf.reproduce(figure_data=False, continuation=False, **FAST)
    assert r.spectra is None and r.loops is None and r.histories is None
    assert r.summary["settings"]["figure_data"] is False
    assert r.continuation == [] and r.summary["continuation_onsets"] == []


@pytest.mark.parametrize(
    ("settings", "field"),
    [
        ({"speed_step": 1.0}, "settings.speed_step"),
        ({"speed_step_m_s": 0.0}, "settings.speed_step_m_s"),
        ({"duration_s": 1.0}, "settings.duration_s"),
        ({"duration_s": "long"}, "settings.duration_s"),
    ],
)
def test_bad_settings_raise_argument_error(settings, field):
    with pytest.raises(sf.ArgumentError) as e:
        sf.reproduce(**settings)
    assert e.value.field == field, str(e.value)


def test_readings_equal_the_cli(cli_bin, tmp_path):
    out = subprocess.run(
        [
            str(cli_bin),
            "reproduce",
            "--readings",
            "--speed-step",
            "4",
            "--duration",
            "2",
            "--json",
            "--out",
            str(tmp_path),
        ],
        check=True,
        capture_output=True,
        text=True,
        timeout=900,
    )
    cli = json.loads(out.stdout)
    py = sf.readings(speed_step_m_s=4.0, duration_s=2.0)
    assert_identical(py, cli)
    assert_identical(py, json.loads((tmp_path / "readings.json").read_text()))
    assert len(py["rows"]) == 32
    assert py["check_ids"] == sf.PAPER_CHECK_IDS
    readings = {
        (r["plunge_length"], r["plunge_stiffness"], r["damping"], r["pitch_spring_reference"])
        for r in py["rows"]
    }
    assert len(readings) == 32
    with open(tmp_path / "readings.csv") as f:
        header = next(csv.reader(f))
    assert header[:10] == [
        "plunge_length",
        "plunge_stiffness",
        "damping",
        "pitch_spring_reference",
        "linear_flutter_speed_m_s",
        "linear_flutter_frequency_hz",
        "fig16_max_ratio",
        "largest_pitch_pp_preset_deg",
        "agreeing",
        "total",
    ]
    assert header[10:] == sf.PAPER_CHECK_IDS
