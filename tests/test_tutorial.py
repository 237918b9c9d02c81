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


def test_the_world_takes_points_as_learn_does():
    """``World([(0, 0), (1, 0), (0, 1)])`` raised ``AttributeError: 'list' object has no
    attribute 'xy'`` where ``learn`` took the same list; it takes them as learn does (and
    validates them), or says plainly which entry is no point."""
    import pytest

    from distorder import learn
    from distorder.world import LandmarkError, Landmarks, World

    points = [(0, 0), (10, 1), (3, 9), (6, 5)]
    world = World(points)
    assert world.landmarks == Landmarks.from_points(points)
    assert world.robot("l2").sense().first == "l2"
    assert learn(world, "walk").triangles == learn(points, "walk").triangles
    with pytest.raises(LandmarkError, match="collinear"):
        World([(0, 0), (1, 1), (2, 2)])
    with pytest.raises(TypeError, match=r"^landmarks\[1\]: \(1, 0, 2\) is not an \(x, y\) point$"):
        World([(0, 0), (1, 0, 2), (0, 1)])
    with pytest.raises(TypeError, match="a sequence of \\(x, y\\) points, not str"):
        World("l1,l2,l3")


def test_votes_with_the_ideal_sensor_are_refused_not_ignored():
    """``learn(points, "walk", votes=3)`` with the ideal sensor ignored the votes without a
    word (the command line refuses ``--votes`` there); the default and a noisy sensor's
    votes are taken."""
    import pytest

    from distorder import learn
    from distorder.world.sensors import FlipSensor

    points = [(0, 0), (10, 1), (3, 9), (6, 5)]
    with pytest.raises(ValueError, match="votes=3 is for a noisy sensor"):
        learn(points, "walk", votes=3)
    assert learn(points, "walk").verification.matches_qhull
    res = learn(points, "walk", votes=3, sensor=FlipSensor(0.0, seed=1))
    assert res.extra["votes"] == 3
