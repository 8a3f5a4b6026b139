"""`stallflutter.pitching` / `Case.pitching`: the prescribed-motion driver, as the CLI's
`stallflutter pitching ... --json`."""

from __future__ import annotations

import csv
import math
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from test_cli_parity import assert_identical

import stallflutter as sf

CLI_ARGS = ["--mach", "0.3", "--k", "0.1", "--mean", "10", "--amplitude", "5"]
MOTION = {"mach": 0.3, "k": 0.1, "mean_deg": 10.0, "amplitude_deg": 5.0}


@pytest.fixture(scope="module")
def frames(repo_root: Path) -> Path:
    """The measured frames of NASA TM-84245, vendored in `data/mcalister1982/` of the
    repository (`data/README.md`). A missing file fails the tests that use it."""
    folder = repo_root / "data" / "mcalister1982"
    assert (folder / "frame_10208.csv").is_file(), (
        f"measured frames missing: {folder}/frame_10208.csv (vendored in the repository, "
        "see data/README.md)"
    )
    return folder


@pytest.fixture(scope="module")
def default_run() -> sf.Pitching:
    return sf.pitching(0.3, 0.1, 10.0, 5.0)


# --- equality with the CLI -----------------------------------------------------------------


def test_summary_equals_cli(cli_json, default_run):
    cli = cli_json("pitching", *CLI_ARGS)
    assert_identical(default_run.summary, cli)
    assert default_run.summary == cli
    assert "comparison" not in default_run.summary
    assert default_run.summary["converged"] is True
    assert default_run.summary["aero"] == "bl"


def test_keywords_and_case_method_give_the_same_run(default_run):
    assert_identical(sf.pitching(**MOTION).summary, default_run.summary)
    assert_identical(sf.Case.naca0012_m03().pitching(**MOTION).summary, default_run.summary)
    assert_identical(
        sf.pitching(**MOTION, case=sf.Case.naca0012_m03(), aero=None).summary,
        default_run.summary,
    )


def test_default_case_is_the_cli_default(repo_root: Path):
    path = repo_root / "cases" / "naca0012-m03.toml"
    assert path.read_text() == sf.NACA0012_M03_TOML
    assert sf.Case.from_toml(path) == sf.Case.naca0012_m03()
    assert sf.Case.from_toml_str(sf.NACA0012_M03_TOML) == sf.Case.naca0012_m03()
    assert sf.Case.naca0012_m03().name == "naca0012-m03"


@pytest.mark.parametrize(
    ("args", "kwargs"),
    [
        (
            ["--aero", "wagner", "--axis", "0", "--steps-per-cycle", "2000"],
            {"aero": "wagner", "axis": 0.0, "steps_per_cycle": 2000},
        ),
        (
            ["--aero", "bl-attached", "--axis", "0.5", "--max-cycles", "3"],
            {"aero": "bl-attached", "axis": 0.5, "max_cycles": 3},
        ),
        (["--aero", "quasi-steady"], {"aero": "quasi-steady"}),
        (["--axis", "-0.25"], {"axis": -0.25}),
    ],
)
def test_options_equal_cli(cli_json, args, kwargs):
    cli = cli_json("pitching", *CLI_ARGS, *args)
    assert_identical(sf.pitching(**MOTION, **kwargs).summary, cli)


def test_case_file_and_its_aero_model_equal_cli(cli_json, tmp_path):
    """A case of one's own: `aero=None` is its `[aero] model`, like the CLI without --aero."""
    d = sf.Case.naca0012_m03().to_dict()
    d["structure"]["chord_m"] = 0.5
    d["flow"]["speed_of_sound_m_s"] = 330.0
    d["aero"]["model"] = "wagner"
    case = sf.Case.from_dict(d)
    path = tmp_path / "mine.toml"
    path.write_text(case.to_toml())
    cli = cli_json("pitching", str(path), "--mach", "0.2", "--k", "0.05", "--mean", "2",
                   "--amplitude", "3")
    py = case.pitching(0.2, 0.05, 2.0, 3.0, aero=None)
    assert_identical(py.summary, cli)
    assert py.summary["aero"] == "wagner" and py.summary["chord_m"] == 0.5
    assert_identical(sf.pitching(0.2, 0.05, 2.0, 3.0, aero=None, case=case).summary, cli)


def test_zero_amplitude_damping_is_omitted_like_the_cli(cli_json):
    cli = cli_json("pitching", "--mach", "0.3", "--k", "0.1", "--mean", "5", "--amplitude", "0")
    py = sf.pitching(0.3, 0.1, 5.0, 0.0)
    assert_identical(py.summary, cli)
    # Undefined at zero amplitude: omitted, never NaN or null.
    assert "pitch_damping" not in py.summary["summary"]


def test_compare_equals_cli(cli_json, frames):
    frame = frames / "frame_10208.csv"
    cli = cli_json("pitching", "--compare", str(frame))
    # The motion from the frame's header, as the CLI without flags ...
    py = sf.pitching(compare=frame)
    assert_identical(py.summary, cli)
    assert py.summary == cli
    assert sorted(py.summary["comparison"]) == sorted(cli["comparison"])
    assert py.summary["mach"] == 0.3 and py.summary["amplitude_deg"] == 4.9
    # ... or given explicitly (str path, case method).
    assert_identical(
        sf.Case.naca0012_m03().pitching(0.3, 0.099, 10.0, 4.9, compare=str(frame)).summary, cli
    )


def test_compare_with_explicit_motion_equals_cli(cli_json, frames):
    frame = frames / "frame_10208.csv"
    cli = cli_json("pitching", *CLI_ARGS, "--compare", str(frame))
    assert_identical(sf.pitching(**MOTION, compare=frame).summary, cli)


def test_cycle_equals_cli_csv(cli_bin, tmp_path, default_run):
    """The arrays hold the values the CLI writes to cycle.csv (printed with 11 digits)."""
    out = tmp_path / "run"
    subprocess.run(
        [str(cli_bin), "pitching", *CLI_ARGS, "--out", str(out)],
        check=True,
        capture_output=True,
    )
    with open(out / "cycle.csv", newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == sf.PITCHING_FIELDS
        rows = list(reader)
    assert len(rows) == len(default_run)
    codes = {"attached": 0, "vortex-shedding": 1, "reattachment": 2}
    for name in sf.PITCHING_FIELDS:
        got = getattr(default_run, name)
        if name == "flow_phase":
            expected = np.array([codes[r[name]] for r in rows], dtype=np.uint8)
            np.testing.assert_array_equal(got, expected)
        else:
            expected = np.array([float(r[name]) for r in rows])
            np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-300, err_msg=name)


# --- the result object ----------------------------------------------------------------------


def test_arrays_dtypes_and_shapes(default_run):
    r = default_run
    n = r.summary["steps_per_cycle"] + 1
    assert len(r) == n
    series = r.series()
    assert list(series) == sf.PITCHING_FIELDS
    assert {"phase_deg", "t_s", "alpha_deg", "cn", "cm", "cl", "cd"} <= set(series)
    for name, a in series.items():
        assert isinstance(a, np.ndarray), name
        assert a.ndim == 1 and a.shape == (n,), name
        assert a.dtype == (np.uint8 if name == "flow_phase" else np.float64), name
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[0] = 0
    assert r.phase_deg[0] == -90.0 and r.phase_deg[-1] == 270.0
    assert np.all(np.diff(r.phase_deg) > 0) and np.all(np.diff(r.t_s) > 0)
    assert r.t_s[0] == 0.0
    assert math.isclose(r.t_s[-1], 1.0 / r.summary["frequency_hz"], rel_tol=1e-12)
    # The prescribed motion (pure pitch about the quarter chord: alpha = theta).
    np.testing.assert_allclose(
        r.pitch_deg, 10.0 + 5.0 * np.sin(np.radians(r.phase_deg)), rtol=0, atol=1e-12
    )
    np.testing.assert_array_equal(r.alpha_deg, r.pitch_deg)
    assert set(np.unique(r.flow_phase)) <= {0, 1, 2}
    # The summary's extremes are those of the reported cycle (without its closing sample,
    # which repeats the first one).
    s = r.summary["summary"]
    assert s["cl_max"] == r.cl[:-1].max() and s["cl_min"] == r.cl[:-1].min()
    assert s["cm_min"] == r.cm[:-1].min() and s["cd_max"] == r.cd[:-1].max()
    assert s["cl_max"] == r.summary["cl_max"]
    assert repr(r).startswith(f"Pitching(samples={n}, aero='bl'")


def test_documented():
    assert sf.pitching.__doc__ and "stallflutter pitching" in sf.pitching.__doc__
    assert sf.Pitching.__doc__ and sf.Case.pitching.__doc__
    assert sf.Pitching.__module__ == "stallflutter"
    assert "pitching" in sf.__all__ and "Pitching" in sf.__all__
    for name in ("wagner", "quasi-steady", "theodorsen"):
        assert name in sf.Case.__doc__, name
        assert name in sf.Case.flutter.__doc__, name


@pytest.mark.parametrize("aero", ["bl", "bl-attached", "wagner", "quasi-steady"])
def test_every_time_domain_model_runs(aero):
    r = sf.pitching(0.3, 0.2, 5.0, 2.0, aero=aero, steps_per_cycle=500)
    assert r.summary["aero"] == aero and len(r) == 501
    assert np.all(np.isfinite(r.cl))


# --- errors ----------------------------------------------------------------------------------


@pytest.mark.parametrize("mach", [0.0, -0.1, 0.7, 0.8, math.nan, math.inf])
def test_mach_out_of_range(mach):
    with pytest.raises(sf.ArgumentError, match=r"must be in \(0, 0.7\)") as e:
        sf.pitching(mach, 0.1, 10.0, 5.0)
    assert isinstance(e.value, ValueError)
    assert e.value.field == "mach"


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"k": math.nan}, "motion.reduced_frequency"),
        ({"k": math.inf}, "motion.reduced_frequency"),
        ({"mean_deg": math.nan}, "motion.mean_deg"),
        ({"amplitude_deg": -math.inf}, "motion.amplitude_deg"),
        ({"axis": math.nan}, "motion.axis"),
    ],
)
def test_non_finite_values(kwargs, field):
    with pytest.raises(sf.ArgumentError, match="must be a finite number") as e:
        sf.pitching(**{**MOTION, **kwargs})
    assert e.value.field == field


@pytest.mark.parametrize(
    ("kwargs", "field", "message"),
    [
        ({"k": 0.0}, "motion.reduced_frequency", r"must be in \(0, 2\]"),
        ({"k": 2.5}, "motion.reduced_frequency", r"must be in \(0, 2\]"),
        ({"amplitude_deg": -1.0}, "motion.amplitude_deg", "must be >= 0"),
        ({"mean_deg": 80.0, "amplitude_deg": 15.0}, "motion.amplitude_deg", "below 90 deg"),
        ({"axis": 3.0}, "motion.axis", r"within \[-1, 2\]"),
        ({"steps_per_cycle": 8}, "driver.steps_per_cycle", r"must be in \[16, 1e7\]"),
        ({"steps_per_cycle": -5}, "driver.steps_per_cycle", r"must be in \[16, 1e7\]"),
        ({"max_cycles": 2}, "driver.max_cycles", "min_cycles"),
        ({"max_cycles": -1}, "driver.max_cycles", r"\[3, 10000\]"),
    ],
)
def test_values_out_of_range(kwargs, field, message):
    with pytest.raises(sf.ArgumentError, match=message) as e:
        sf.pitching(**{**MOTION, **kwargs})
    assert e.value.field == field


def test_unknown_aero():
    with pytest.raises(sf.ArgumentError, match="unknown model `xfoil`") as e:
        sf.pitching(**MOTION, aero="xfoil")
    assert e.value.field == "aero.model"
    with pytest.raises(sf.ArgumentError, match="unknown model `xfoil`"):
        sf.Case.naca0012_m03().pitching(**MOTION, aero="xfoil")


def test_theodorsen_is_for_flutter_only():
    with pytest.raises(sf.ArgumentError, match="frequency-domain model") as e:
        sf.pitching(**MOTION, aero="theodorsen")
    assert e.value.field == "aero.model"
    # ... where it is accepted.
    assert sf.Case.default().flutter(aero="theodorsen")["aero"] == "theodorsen"


@pytest.mark.parametrize("missing", ["mach", "k", "mean_deg", "amplitude_deg"])
def test_motion_value_required_without_compare(missing):
    with pytest.raises(sf.ArgumentError, match="a value is required") as e:
        sf.pitching(**{**MOTION, missing: None})
    assert e.value.field == missing


def test_argument_types():
    with pytest.raises(TypeError):
        sf.pitching("fast", 0.1, 10.0, 5.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sf.pitching(**MOTION, case="naca0012-m03.toml")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sf.pitching(**MOTION, steps_per_cycle=1000.5)  # type: ignore[arg-type]


def test_missing_compare_file(tmp_path):
    path = tmp_path / "nope.csv"
    with pytest.raises(FileNotFoundError) as e:
        sf.pitching(**MOTION, compare=path)
    assert not isinstance(e.value, sf.StallflutterError)
    assert e.value.filename == str(path) and e.value.errno == 2
    with pytest.raises(IsADirectoryError):
        sf.pitching(**MOTION, compare=tmp_path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("x,y\n1,2\n", "line 1: expected the header `series,x,y`"),
        ("series,x,y\ncl_vs_alpha_deg,1\n", "line 2: expected `series,x,y`"),
        ("series,x,y\ncl_vs_alpha_deg,1,abc\n", "not a finite number"),
        ("series,x,y\ncl_vs_alpha_deg,1,2\n", "at least 4 points"),
        ("# mach=fast\nseries,x,y\n", "`mach=fast` is not a number"),
        ("", "no header"),
    ],
)
def test_malformed_compare_file(tmp_path, cli_bin, monkeypatch, text, message):
    """The library's message prefixed by the path, as the CLI's (`--compare PATH: ...`)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text(text)
    with pytest.raises(sf.ArgumentError) as e:
        sf.pitching(**MOTION, compare="bad.csv")
    assert isinstance(e.value, ValueError)
    assert e.value.field == "compare"
    assert str(e.value).startswith("bad.csv: invalid `compare`: ")
    assert message in str(e.value)
    out = subprocess.run(
        [str(cli_bin), "pitching", *CLI_ARGS, "--compare", "bad.csv"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stderr.strip() == f"error: --compare {e.value}"


def test_binary_compare_file(tmp_path):
    path = tmp_path / "frame.csv"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(sf.ArgumentError, match="not valid UTF-8") as e:
        sf.pitching(**MOTION, compare=path)
    assert e.value.field == "compare"


# --- the GIL ---------------------------------------------------------------------------------


def test_counter_advances_during_pitching(gil_released):
    # Grow the run (steps per cycle; at least 3 cycles) until it takes at least 0.3 s.
    gil_released(lambda n: sf.pitching(**MOTION, steps_per_cycle=int(n)), 20_000, 10_000_000)


def test_threads_run_pitching_concurrently():
    """Two runs in two threads give the same results as run one after the other."""
    results: dict[float, dict] = {}

    def run(k: float) -> None:
        results[k] = sf.pitching(0.3, k, 10.0, 5.0).summary

    threads = [threading.Thread(target=run, args=(k,)) for k in (0.05, 0.1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in (0.05, 0.1):
        assert results[k] == sf.pitching(0.3, k, 10.0, 5.0).summary
