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


def test_the_api_takes_points_and_says_plainly_what_it_does_not_take():
    """``learn([(0, 0), (10, 1), (3, 9)], "walk")`` raised ``AttributeError: 'list' object
    has no attribute 'labels'``; ``learn(L, "foo")`` a ``KeyError`` with its message in
    quotes."""
    import pytest

    from distorder import learn
    from distorder.robot.strategies import UnknownStrategyError

    res = learn([(0, 0), (10, 1), (3, 9), (6, 5)], "walk")
    assert res.verification.matches_qhull and res.labels == ["l1", "l2", "l3", "l4"]
    with pytest.raises(TypeError, match="a sequence of \\(x, y\\) points, not int"):
        learn(5, "walk")
    with pytest.raises(ValueError, match="^unknown strategy 'foo'; choose one of paper, walk$"):
        learn([(0, 0), (10, 1), (3, 9)], "foo")
    assert issubclass(UnknownStrategyError, KeyError)  # what it raised before
