"""docs/tutorial.md stays true: its Python blocks, run in order as one session in a fresh
folder, succeed (their asserts check each strategy against a brute force) and draw."""

from __future__ import annotations

import re
from pathlib import Path

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"


def test_the_tutorial_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", TUTORIAL.read_text(), re.S)
    assert len(blocks) >= 5
    exec(compile("\n".join(blocks), str(TUTORIAL), "exec"), {"__name__": "tutorial"})
    out = capsys.readouterr().out
    assert "Gabriel edges" in out and "matches_qhull=True" in out
    for picture in ("gabriel.png", "walk.png"):
        assert (tmp_path / picture).stat().st_size > 1000, picture
