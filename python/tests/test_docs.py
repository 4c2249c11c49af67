"""docs/python.md runs as written: its `python` blocks are executed in order, in one
namespace, from a scratch directory laid out like the repository."""

import re

import pytest

from conftest import REPO

BLOCK = re.compile(r"^```python\n(.*?)^```", re.DOTALL | re.MULTILINE)


def test_the_walk_through_runs(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    blocks = BLOCK.findall((REPO / "docs" / "python.md").read_text(encoding="utf-8"))
    assert len(blocks) >= 6
    (tmp_path / "problems").symlink_to(REPO / "problems")
    # No `results/` made here: on a fresh clone it does not exist, and the page makes it.
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "walk_through"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/python.md block {i + 1}", "exec"), namespace)
    shown = capsys.readouterr().out
    assert "peak CB force 417.4 N" in shown
    assert "step_budget at" in shown
    assert (tmp_path / "results" / "python-drop.png").stat().st_size > 10_000
    assert namespace["rows"].cases == 18
    assert namespace["table"].shape[0] == 18
    assert set(namespace["best"]["best"]) == {"buffer.stiffness_n_per_m",
                                              "buffer.damping_n_s_per_m"}
