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
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    ns, _, plot = fig8
    monkeypatch.chdir(tmp_path)
    exec(compile(plot, "README.md (Fig. 8, plot)", "exec"), dict(ns))
    assert (tmp_path / "fig8.png").stat().st_size > 10_000
