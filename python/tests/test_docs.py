"""docs/python.md runs as written: its `python` blocks are executed in order, in one
namespace, from a scratch directory laid out like a fresh clone (the figures it writes go to
the scratch `docs/images/`)."""

import re

import pytest

from conftest import REPO

BLOCK = re.compile(r"^```python\n(.*?)^```", re.DOTALL | re.MULTILINE)
IMAGE = re.compile(r"!\[[^\]]*\]\((images/[^)]+\.png)\)")


def test_the_walk_through_runs(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    page = (REPO / "docs" / "python.md").read_text(encoding="utf-8")
    blocks = BLOCK.findall(page)
    assert len(blocks) >= 6
    (tmp_path / "docs" / "images").mkdir(parents=True)
    # No `results/` made here: on a fresh clone it does not exist.
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "walk_through"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/python.md block {i + 1}", "exec"), namespace)
    shown = capsys.readouterr().out
    assert "refused:" in shown and "buffer.stiffness_n_per_m" in shown
    assert namespace["rows"].cases == 18
    assert namespace["table"].shape[0] == 18
    assert set(namespace["best"]["best"]) == {"buffer.stiffness_n_per_m",
                                              "buffer.damping_n_s_per_m"}
    # Every figure the page shows is one it drew, and is in the repository.
    images = IMAGE.findall(page)
    assert len(images) == 5
    for image in images:
        assert (tmp_path / "docs" / image).stat().st_size > 10_000, image
        assert (REPO / "docs" / image).is_file(), image
