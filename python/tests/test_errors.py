"""Bad input raises ValueError subclasses with the library's messages."""

from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest

import stallflutter as sf


@pytest.fixture(scope="module")
def case() -> sf.Case:
    return sf.Case.default()


def test_hierarchy():
    assert issubclass(sf.StallflutterError, ValueError)
    for cls in (sf.CaseError, sf.ArgumentError, sf.NumericalError):
        assert issubclass(cls, sf.StallflutterError)
        assert cls.__doc__


def test_negative_speed(case):
    with pytest.raises(sf.ArgumentError) as e:
        case.simulate(-1.0)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == "invalid `speed`: airspeed must be > 0 m/s, got -1"
    assert e.value.field == "speed"
    with pytest.raises(sf.ArgumentError, match="airspeed must be > 0"):
        case.stability(-1.0)
    with pytest.raises(sf.ArgumentError, match="airspeed must be > 0"):
        case.stability(0.0)


@pytest.mark.parametrize("speed", [math.nan, math.inf, 0.0])
def test_non_finite_or_zero_speed(case, speed):
    with pytest.raises(sf.ArgumentError, match="airspeed must be > 0"):
        case.simulate(speed, duration_s=1)


def test_speed_above_mach_limit(case):
    with pytest.raises(sf.ArgumentError, match="Mach 0.7"):
        case.simulate(300.0, duration_s=1)


def test_speed_arguments(case):
    with pytest.raises(sf.ArgumentError, match="not both"):
        case.simulate(15.0, reduced_velocity=4.0)
    with pytest.raises(sf.ArgumentError, match="give speed_m_s or reduced_velocity"):
        case.simulate()
    with pytest.raises(sf.ArgumentError, match="give speed_m_s or reduced_velocity"):
        case.stability()
    with pytest.raises(sf.ArgumentError) as e:
        case.simulate(reduced_velocity=-2.0)
    assert e.value.field == "reduced_velocity"
    with pytest.raises(TypeError):
        case.simulate("fast")  # type: ignore[arg-type]


def test_unknown_aero(case):
    for call in (
        lambda: case.flutter(aero="xfoil"),
        lambda: case.simulate(15.0, aero="xfoil"),
        lambda: case.stability(15.0, aero="xfoil"),
    ):
        with pytest.raises(sf.ArgumentError, match="unknown model `xfoil`") as e:
            call()
        assert isinstance(e.value, ValueError)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"dt_s": 0.0}, "dt"),
        ({"dt_s": -1e-3}, "dt"),
        ({"dt_s": math.nan}, "dt"),
        ({"duration_s": -1.0}, "duration"),
        ({"duration_s": math.nan}, "duration"),
        ({"duration_s": 0.0001}, "duration"),
        ({"duration_s": 1e6}, "duration"),
        ({"duration_s": 0.001, "dt_s": 0.01}, "dt"),
    ],
)
def test_bad_time_step_or_duration(case, kwargs, field):
    # The library's one check of a run's duration and step (also the CLI's).
    with pytest.raises(sf.ArgumentError, match=f"`{field}`") as e:
        case.simulate(15.0, **kwargs)
    assert e.value.field == field


@pytest.mark.parametrize("preset", [95.0, -90.0, math.nan])
def test_bad_preset(case, preset):
    with pytest.raises(sf.ArgumentError, match="preset must be within"):
        case.simulate(15.0, preset_deg=preset, duration_s=1)
    with pytest.raises(sf.ArgumentError, match="preset must be within"):
        case.stability(15.0, preset_deg=preset)
    with pytest.raises(sf.ArgumentError, match="preset must be within"):
        case.flutter(preset_deg=preset)


def test_bad_toml_syntax():
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_toml_str("this is = = not toml")
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith("case file: ")


def test_bad_toml_value():
    text = sf.DOS_SANTOS_2017_TOML.replace("airfoil_mass_kg = 1.5", "airfoil_mass_kg = -1.5")
    assert text != sf.DOS_SANTOS_2017_TOML
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_toml_str(text)
    assert str(e.value) == "invalid `structure.airfoil_mass_kg`: must be > 0, got -1.5"
    assert e.value.field == "structure.airfoil_mass_kg"


def test_unknown_toml_key():
    text = sf.DOS_SANTOS_2017_TOML.replace("chord_m = 0.25", "chord_m = 0.25\nchrod = 1")
    with pytest.raises(sf.CaseError, match="chrod") as e:
        sf.Case.from_toml_str(text)
    assert e.value.field == "structure.chrod"


def test_unknown_toml_key_in_a_file_and_a_nested_table(tmp_path):
    text = sf.DOS_SANTOS_2017_TOML.replace("pitch_deg = 1.0", "pitch_deg = 1.0\npich_mm = 2")
    assert text != sf.DOS_SANTOS_2017_TOML
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(sf.CaseError, match="pich_mm") as e:
        sf.Case.from_toml(str(path))
    assert e.value.field == "simulation.initial.pich_mm"
    assert str(e.value).startswith(f"{path}: case file: ")


def test_toml_syntax_error_has_no_field():
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_toml_str("this is = = not toml")
    assert e.value.field is None


def test_missing_file(tmp_path):
    path = tmp_path / "nope.toml"
    with pytest.raises(FileNotFoundError) as e:
        sf.Case.from_toml(path)
    assert not isinstance(e.value, sf.StallflutterError)
    assert e.value.filename == str(path)
    assert e.value.errno == 2
    assert str(e.value) == f"[Errno 2] No such file or directory: {str(path)!r}"
    with pytest.raises(IsADirectoryError):
        sf.Case.from_toml(tmp_path)


def test_binary_file(tmp_path):
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(sf.CaseError, match="not valid UTF-8"):
        sf.Case.from_toml(path)


def test_bad_file_message_equals_cli(tmp_path, cli_bin, monkeypatch):
    """A bad case file gives the CLI's message (which is the library's, prefixed by the path)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.toml").write_text(
        sf.DOS_SANTOS_2017_TOML.replace("density_kg_m3 = 1.079", "density_kg_m3 = -1.0")
    )
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_toml("bad.toml")
    out = subprocess.run(
        [str(cli_bin), "case", "check", "bad.toml"], capture_output=True, text=True
    )
    assert out.returncode == 2
    assert out.stderr.strip() == f"error: {e.value}"
    assert str(e.value) == "bad.toml: invalid `flow.density_kg_m3`: must be > 0, got -1"


def test_unknown_key_in_dict():
    d = sf.Case.default().to_dict()
    d["structure"]["chrod"] = 1.0
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_dict(d)
    assert isinstance(e.value, ValueError)
    assert "chrod" in str(e.value) and "structure" in str(e.value)
    assert str(e.value).startswith("case dict at `structure.chrod`: unknown field `chrod`")
    assert e.value.field == "structure.chrod"


def test_unknown_top_level_key_in_dict():
    d = sf.Case.default().to_dict()
    d["structur"] = {}
    with pytest.raises(sf.CaseError, match="structur"):
        sf.Case.from_dict(d)


def test_missing_key_in_dict():
    d = sf.Case.default().to_dict()
    del d["structure"]["chord_m"]
    with pytest.raises(sf.CaseError, match="chord_m"):
        sf.Case.from_dict(d)


def test_wrong_type_in_dict():
    d = sf.Case.default().to_dict()
    d["flow"]["density_kg_m3"] = "dense"
    with pytest.raises(sf.CaseError, match="flow.density_kg_m3"):
        sf.Case.from_dict(d)


def test_nan_in_dict_names_the_field():
    d = sf.Case.default().to_dict()
    d["flow"]["density_kg_m3"] = math.nan
    with pytest.raises(sf.CaseError) as e:
        sf.Case.from_dict(d)
    assert str(e.value) == "invalid `flow.density_kg_m3`: must be a finite number, got NaN"
    assert e.value.field == "flow.density_kg_m3"


def test_inconsistent_case_in_dict():
    d = sf.Case.default().to_dict()
    d["structure"]["cg_offset"] = 1.3
    with pytest.raises(sf.CaseError, match="positive definite"):
        sf.Case.from_dict(d)


def test_from_dict_needs_a_mapping():
    with pytest.raises(TypeError):
        sf.Case.from_dict([1, 2, 3])  # type: ignore[arg-type]


# --- sweep ---------------------------------------------------------------------------------


@pytest.mark.parametrize("speeds", [[], (), np.array([]), range(0)])
def test_sweep_needs_airspeeds(case, speeds):
    with pytest.raises(sf.ArgumentError) as e:
        case.sweep(speeds)
    assert str(e.value) == "invalid `speeds`: give at least one airspeed"
    assert e.value.field == "speeds"
    with pytest.raises(sf.ArgumentError, match="at least one airspeed"):
        case.sweep_arrays(speeds)


@pytest.mark.parametrize(
    ("speeds", "shown"),
    [
        ([12.0, math.nan], "speeds[1] = NaN"),
        ([math.inf], "speeds[0] = inf"),
        ([12.0, 13.0, 0.0], "speeds[2] = 0"),
        (np.array([-1.0, 12.0]), "speeds[0] = -1"),
    ],
)
def test_sweep_bad_airspeed(case, speeds, shown):
    with pytest.raises(sf.ArgumentError) as e:
        case.sweep(speeds, duration_s=1.0)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == f"invalid `speeds`: airspeeds must be finite and > 0 m/s, got {shown}"
    assert e.value.field == "speeds"


def test_sweep_speed_above_mach_limit(case):
    with pytest.raises(sf.ArgumentError, match="Mach 0.7") as e:
        case.sweep([15.0, 300.0], duration_s=1.0)
    assert e.value.field == "speed"


@pytest.mark.parametrize(
    ("branches", "message"),
    [
        (["up", "sideways"], "unknown branch `sideways` (expected up, down or fresh)"),
        ("up,Down", "unknown branch `Down` (expected up, down or fresh)"),
        ("", "unknown branch `` (expected up, down or fresh)"),
        ([], "give at least one branch (up, down or fresh)"),
    ],
)
def test_sweep_bad_branch(case, branches, message):
    with pytest.raises(sf.ArgumentError) as e:
        case.sweep([14.0], branches=branches, duration_s=1.0)
    assert str(e.value) == f"invalid `branches`: {message}"
    assert e.value.field == "branches"


def test_sweep_unknown_aero(case):
    for call in (case.sweep, case.sweep_arrays):
        with pytest.raises(sf.ArgumentError, match="unknown model `xfoil`"):
            call([14.0], aero="xfoil")


@pytest.mark.parametrize("preset", [95.0, -90.0, math.nan])
def test_sweep_bad_preset(case, preset):
    with pytest.raises(sf.ArgumentError, match="preset must be within") as e:
        case.sweep([14.0], [0.0, preset], duration_s=1.0)
    assert e.value.field == "preset"


def test_sweep_needs_presets(case):
    with pytest.raises(sf.ArgumentError, match="at least one preset") as e:
        case.sweep([14.0], [], duration_s=1.0)
    assert e.value.field == "presets"


@pytest.mark.parametrize("duration", [0.0, -1.0, math.nan, math.inf, 0.0005, 1e6])
def test_sweep_bad_duration(case, duration):
    # The case's dt_s is 1 ms: a point spans at least one step and at most 1e8.
    with pytest.raises(sf.ArgumentError, match="`duration`") as e:
        case.sweep([14.0], duration_s=duration)
    assert e.value.field == "duration"


def test_sweep_work_budget(case):
    with pytest.raises(sf.ArgumentError, match="budget") as e:
        case.sweep(list(range(1, 200)), presets=list(range(60)), duration_s=10000.0)
    assert e.value.field == "duration"


@pytest.mark.parametrize(
    "kwargs",
    [
        {"speeds": "12,13"},
        {"speeds": b"12"},
        {"speeds": None},
        {"speeds": [12.0, "13"]},
        {"speeds": [[12.0, 13.0]]},
        {"speeds": object()},
        {"speeds": [14.0], "presets": "0"},
        {"speeds": [14.0], "branches": ["up", 1]},
        {"speeds": [14.0], "branches": 3},
    ],
)
def test_sweep_argument_types(case, kwargs):
    with pytest.raises(TypeError):
        case.sweep(**kwargs)
