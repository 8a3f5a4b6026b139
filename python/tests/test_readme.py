"""The README's Fig. 8 example runs as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def _fig8_blocks() -> list[str]:
    text = README.read_text()
    section = text.split("## Example: Fig. 8", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 2, "the Fig. 8 example is a computation block and a plot block"
    return blocks


@pytest.fixture(scope="module")
def fig8(tmp_path_factory) -> tuple[dict, str, str]:
    """Run the computation block once; return its namespace, its output and the plot block."""
    import contextlib
    import io

    compute, plot = _fig8_blocks()
    ns: dict = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(compute, "README.md (Fig. 8, computation)", "exec"), ns)
    return ns, out.getvalue(), plot


def test_fig8_computation(fig8):
    ns, out, _ = fig8
    assert "linear flutter speed" in out
    # Below the flutter speed the response decays; well above it the section is in an LCO.
    assert ns["response"][0] == "decaying"
    assert "lco" in ns["response"]
    assert ns["pitch_pp"].max() > 20.0


def test_fig8_plot(fig8, tmp_path, monkeypatch):
    import matplotlib  # installed in the test venv by scripts/test-python.sh

    matplotlib.use("Agg")
    ns, _, plot = fig8
    monkeypatch.chdir(tmp_path)
    exec(compile(plot, "README.md (Fig. 8, plot)", "exec"), dict(ns))
    assert (tmp_path / "fig8.png").stat().st_size > 10_000


def test_pitching_example(monkeypatch):
    repo_root = README.parents[1]
    frame = repo_root / "data" / "mcalister1982" / "frame_10208.csv"
    assert frame.is_file(), f"measured frame {frame} is missing (vendored, see data/README.md)"
    import contextlib
    import io

    section = README.read_text().split("## Example: a dynamic-stall loop", 1)[1]
    section = section.split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(repo_root)
    ns: dict = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md (pitching)", "exec"), ns)
    assert out.getvalue().startswith("True ")
    assert "RMS error Cl" in out.getvalue()
    assert ns["cl"].shape == ns["alpha"].shape and ns["cl"].dtype.name == "float64"
    assert ns["run"].summary["mach"] == 0.3
