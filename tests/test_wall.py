"""The wall: a strategy sees labels, readings, primitives and counts, never a coordinate,
a distance, a path length or the truth (the paper's robot has no odometry)."""

from __future__ import annotations

import ast
import copy
import copyreg
import dataclasses
import importlib
import importlib.util
import math
import pickle
import pkgutil
from itertools import combinations
from pathlib import Path

import pytest

import distorder.robot.strategies as strategies
from distorder.robot import AWAY, TOWARD, Equidistant, Reading, Robot
from distorder.robot.strategies import learn
from distorder.world import Landmarks, RunRecord, Vertex, World, default_landmarks, generate
from distorder.world.engine import ExactEngine, PollingEngine

ALLOWED_DISTORDER = {
    "distorder.robot",  # the robot side: motion, sensor, robot, strategies
    "distorder._words",  # counts in words ("1 navigation"), which knows nothing of a world
}
ALLOWED_STDLIB = {
    "__future__",
    "array",
    "collections",
    "contextlib",
    "dataclasses",
    "enum",
    "functools",
    "heapq",
    "itertools",
    "math",
    "time",
    "typing",
    "collections.abc",
    "bisect",
    "operator",
    "networkx",  # graphs of labels only: LearnResult.graph()
}


def _modules():
    root = Path(strategies.__file__).parent
    for info in pkgutil.walk_packages([str(root)], prefix="distorder.robot.strategies."):
        yield info.name, Path(importlib.import_module(info.name).__file__)
    yield "distorder.robot.strategies", root / "__init__.py"


def _absolute(module: str, path: Path, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    return importlib.util.resolve_name("." * node.level + (node.module or ""), package)


def test_strategies_import_nothing_behind_the_wall():
    seen = 0
    for name, path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                mods = [_absolute(name, path, node)]
            else:
                continue
            for m in mods:
                seen += 1
                if m.startswith("distorder"):
                    assert any(m == a or m.startswith(a + ".") for a in ALLOWED_DISTORDER), (
                        name,
                        m,
                    )
                else:
                    assert m.split(".")[0] in ALLOWED_STDLIB, (name, m)
    assert seen > 5


def _defined_private_names() -> set[str]:
    """Underscore names the strategies package defines itself: its own functions, classes,
    methods and the attributes it assigns on ``self``."""
    names: set[str] = set()
    for _, path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                names.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                names.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
    return {n for n in names if n.startswith("_")}


def test_strategies_read_no_private_attribute_they_did_not_define():
    own = _defined_private_names()
    seen = 0
    for name, path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute):
                seen += 1
                attr = node.attr
                if attr.startswith("_") and not (attr.startswith("__") and attr.endswith("__")):
                    assert attr in own, f"{name}:{node.lineno} reaches behind the wall via .{attr}"
                assert attr not in {
                    "__dict__",
                    "__closure__",
                    "__self__",
                    "__globals__",
                    "__reduce__",
                    "__reduce_ex__",
                    "__getstate__",
                }, f"{name}:{node.lineno} inspects an object via .{attr}"
                assert attr not in {"trajectory", "xy", "ix", "iy", "pos", "record"}, (
                    f"{name}:{node.lineno} reads .{attr}"
                )
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                assert node.func.id not in {"getattr", "vars", "setattr", "delattr"}, (
                    f"{name}:{node.lineno} calls {node.func.id}()"
                )
    assert seen > 100


def test_the_ast_check_catches_a_cheat():
    """The check above fails on the cheats tried from outside."""
    cheats = [
        "robot._body.pos",
        "getattr(robot.counters, 'path' + '_length')",
        "vars(robot)",
        "robot.__dict__",
    ]
    own = _defined_private_names()
    for src in cheats:
        tree = ast.parse(src)
        bad = any(
            (isinstance(n, ast.Attribute) and n.attr.startswith("_") and n.attr not in own)
            or (
                isinstance(n, ast.Call)
                and isinstance(n.func, ast.Name)
                and n.func.id in {"getattr", "vars"}
            )
            for n in ast.walk(tree)
        )
        assert bad, src


def test_the_robot_offers_labels_sensing_primitives_and_counts_only():
    robot = World(default_landmarks()).robot()
    public = {n for n in dir(robot) if not n.startswith("_")}
    assert public == {
        "labels",
        "sense",
        "toward",
        "away",
        "run",
        "glance",
        "counters",
        "navigation",
    }
    for cheat in ("record", "position", "path_length", "world", "engine", "pos"):
        assert not hasattr(robot, cheat), cheat
    assert not hasattr(robot.counters, "path_length")


FORBIDDEN = (float, World, ExactEngine, PollingEngine, RunRecord, Vertex, Landmarks)


def _reachable(root: object, limit: int = 200_000) -> list[object]:
    """Every object reachable from ``root`` through public attributes (properties
    included, methods not: they are called in the tests) and container items."""
    seen: dict[int, object] = {}
    stack = [root]
    while stack and len(seen) < limit:
        obj = stack.pop()
        if id(obj) in seen or obj is None or isinstance(obj, str | int):
            continue
        seen[id(obj)] = obj
        if isinstance(obj, dict):
            stack.extend(obj.keys())
            stack.extend(obj.values())
            continue
        if isinstance(obj, list | tuple | set | frozenset):
            stack.extend(obj)
            continue
        if isinstance(obj, (*FORBIDDEN, type)):
            continue
        for name in dir(obj):
            if name.startswith("_"):
                continue
            try:
                value = getattr(obj, name)
            except Exception:  # a property that raises shows nothing
                continue
            if callable(value) and not isinstance(value, type):
                continue
            stack.append(value)
    return list(seen.values())


def _leaks(root: object) -> list[str]:
    return [type(o).__name__ for o in _reachable(root) if isinstance(o, FORBIDDEN)]


def test_nothing_reachable_from_a_robot_holds_a_coordinate_or_a_distance():
    world = World(generate(12, seed=5))
    robot = world.robot()
    got: list[object] = [robot, robot.counters, robot.sense(), robot.sense(["l1", "l2"])]
    got.append(robot.toward("l3"))
    got.append(robot.toward("l4", until=Equidistant("l3", "l4")))
    got.append(robot.away("l4", until=lambda r: r.first != "l3" and r.first != "l4"))
    got.append(
        robot.run(
            lambda r: TOWARD(r.last_of(("l1", "l2", "l3"))),
            Equidistant("l1", "l2", "l3"),
            track=("l1", "l2", "l3"),
        )
    )
    got.append(robot.glance(TOWARD("l6"), track=("l1", "l2", "l3", "l6")))  # at their center
    with robot.navigation("somewhere"):
        got.append(robot.toward("l5"))
    got.append(robot.counters.as_dict())
    res = learn(robot, "walk")  # a whole strategy later, the counts are still counts
    got.append(robot.counters)
    assert res.path_length is None and res.verification is None  # a strategy cannot know them
    assert world.path_length(robot) > 0  # the world knows it ...
    for obj in got:  # ... and nothing the strategy holds does
        assert _leaks(obj) == [], (obj, _leaks(obj))
    assert isinstance(got[2], Reading) and AWAY("l1").kind == "away"


def test_the_object_graph_walk_finds_a_planted_leak():
    """The walker is no rubber stamp: it finds a float, a world or a record where one is."""
    world = World(default_landmarks())
    robot = world.robot()

    class Holder:
        def __init__(self, x: object) -> None:
            self.inner = {"k": [x]}

    assert _leaks(Holder(1.5)) == ["float"]
    assert _leaks(Holder(world)) == ["World"]
    assert _leaks(Holder(world.record(robot))) == ["RunRecord"]
    assert isinstance(robot, Robot)


# -- an error ends a run where the robot is: no free look-ahead ----------------------------------
class _Abort(Exception):
    pass


def _aborting(k: int, inner=None):
    """A stop condition (or, with ``inner``, a policy) that raises at its ``k``-th call."""
    calls = []

    def f(r):
        calls.append(r)
        if len(calls) >= k:
            raise _Abort
        return inner(r) if inner is not None else False

    return f, calls


ABC = ("l1", "l2", "l3")


def _algorithm3(r):
    return TOWARD(r.last_of(ABC))


@pytest.mark.parametrize(("engine", "keep"), [("exact", True), ("exact", False), ("polling", True)])
def test_a_policy_that_raises_leaves_the_robot_where_it_was_asked_and_charges_the_way(engine, keep):
    """A strategy that stops a run by raising (here Algorithm 3's policy, at each of its
    calls in turn) was put back where the run began at no cost (exact engine) or left
    uncharged (polling): a free look along the way. Now it stands where it was when the
    error came, and Algorithm 3 resumed from there (it reads only where it is) ends where
    and as far as one unbroken run does (on the polling engine, within its steps: the
    vertex stop is refined from wherever the resumed run first chatters)."""
    L = generate(12, seed=3)
    ws = World(L)
    whole = ws.robot("l4", engine=engine, keep_trajectory=keep)
    counted, calls = _aborting(10**9, _algorithm3)
    whole.run(counted, Equidistant(*ABC), track=ABC)
    assert len(calls) >= 2
    for k in range(1, len(calls) + 1):
        w = World(L)
        robot = w.robot("l4", engine=engine, keep_trajectory=keep)
        policy, seen = _aborting(k, _algorithm3)
        with pytest.raises(_Abort):
            robot.run(policy, Equidistant(*ABC), track=ABC)
        assert (w.path_length(robot) > 0) == (k > 1)  # the first call is at the start
        if engine == "exact":  # where the policy was asked (it reads the order just after)
            here = w.reading_at(w.position(robot)).restrict(ABC)
            for a, b in combinations(ABC, 2):
                assert not here.closer(a, b) or seen[-1].closer(a, b), (here, seen[-1])
        if keep:
            assert w.vertex_point(w.record(robot).trajectory[-1]) == w.position(robot)
        robot.run(_algorithm3, Equidistant(*ABC), track=ABC)
        total, one = w.path_length(robot), ws.path_length(whole)
        if engine == "exact":
            assert w.position(robot) == ws.position(whole)
            assert total == pytest.approx(one, rel=1e-9)
        else:  # no shorter; a vertex stop refined from elsewhere may add at most 73 delta
            # of path (PollingEngine.DETOUR; this set has a resumed run slide off past an
            # obtuse triangle's vertex)
            assert 0.98 * one <= total <= 1.02 * one + 73 * w.default_delta


@pytest.mark.parametrize("engine", ["exact", "polling"])
def test_a_stop_that_raises_is_no_free_look_along_the_way(engine):
    """The outside audit's look-ahead: TOWARD(l2) with a stop that raises at its 20th
    reading, then TOWARD(l2) again, cost the second leg only."""
    w = World(generate(30, seed=1))
    robot = w.robot("l1", engine=engine)
    stop, seen = _aborting(20)
    with pytest.raises(_Abort):
        robot.toward("l2", until=stop)
    assert len(seen) == 20 and w.path_length(robot) > 0
    robot.toward("l2")
    (x1, y1), (x2, y2) = w.landmarks["l1"], w.landmarks["l2"]
    assert w.path_length(robot) == pytest.approx(math.hypot(x2 - x1, y2 - y1), rel=1e-6)


# -- Python's own protocols: no copy of the robot, no pickle of the world -------------------------
def test_a_robot_cannot_be_copied_or_pickled_by_any_of_pythons_protocols():
    """The outside audit's cheats: ``copy.deepcopy(robot)`` made a shadow robot that learned
    everything at no recorded cost; ``pickle`` and ``__reduce_ex__`` handed out the engine's
    state (coordinates, position, path length), writable."""
    robot = World(generate(12, seed=5)).robot()
    ways = [
        copy.copy,
        copy.deepcopy,
        pickle.dumps,
        lambda r: r.__reduce_ex__(4),
        lambda r: r.__reduce__(),
        lambda r: r.__getstate__(),
        lambda r: object.__reduce_ex__(r, 2),
        lambda r: copyreg._reduce_ex(r, 1),
    ]
    for way in ways:
        with pytest.raises(TypeError, match="cannot be copied or pickled"):
            way(robot)


def test_a_reading_copies_as_itself_and_pickles_as_its_labels():
    """A reading is an immutable value (copy and deepcopy failed: ``Reading is immutable``);
    pickled it is the labels and ties it shows, not the point it was taken at."""
    world = World(generate(40, seed=2))
    robot = world.robot()
    robot.toward("l3", until=Equidistant("l3", "l7"))
    full, part = robot.sense(), robot.sense(["l1", "l3", "l7"])
    for r in (full, part, Reading(("a", "b", "c"), {2})):
        assert copy.copy(r) is r and copy.deepcopy(r) is r
        back = pickle.loads(pickle.dumps(r))
        assert back == r and back.ties == r.ties and len(back.order) == len(r.order)
        assert _leaks(back) == []
    assert pickle.loads(pickle.dumps(part)).order == part.order  # its three labels only
    res = learn(World(default_landmarks()).robot(), "paper")
    again = copy.deepcopy(res)  # a paper result, with its memory of readings
    assert again.memory.triangulation(["A", "B", "C", "D"]) == res.memory.triangulation(
        ["A", "B", "C", "D"]
    )


def test_a_strategy_cannot_make_its_counts_look_cheaper():
    """``robot.counters`` was the engine's live tally, writable: the counts a result records
    (and the world's record's run numbers) were what the strategy set."""
    robot = World(generate(12, seed=5)).robot()
    robot.toward("l2")
    c = robot.counters
    for name in ("navigations", "primitives", "sensor_events", "slides", "runs", "glances"):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(c, name, 0)
    assert robot.counters == c and c.primitives == 1 and c.sensor_events > 0
    robot.toward("l3")
    assert c.primitives == 1 and robot.counters.primitives == 2  # a snapshot, not a view


def test_reading_an_unknown_label_is_an_error_with_or_without_ties():
    """``equidistant`` of a label the reading lacks returned False on a reading without
    ties (a stop asking it of an untracked label never fired) and raised with ties."""
    for r in (Reading(("a", "b", "c")), Reading(("a", "b", "c"), {1})):
        for ask in (
            lambda r: r.equidistant("a", "zz"),
            lambda r: r.equidistant("zz", "a"),
            lambda r: r.closer("a", "zz"),
        ):
            with pytest.raises(KeyError, match="zz"):
                ask(r)
    big = Reading(tuple(f"x{i}" for i in range(20)))
    with pytest.raises(KeyError, match="zz"):
        big.equidistant("x1", "zz")
    assert big.equidistant("x3", "x3") and not big.equidistant("x3", "x4")


def test_errors_a_strategy_can_catch_tell_no_length_or_position():
    """``run exceeded its path budget of 323.313`` told a strategy the landmarks' extent
    (a noisy sensor's budget is two extents); the polling engine's float-step error named
    the robot's position and the step."""
    from distorder.robot.motion import BudgetError, MotionError
    from distorder.world.engine.base import Budget

    for engine in ("exact", "polling"):
        robot = World(generate(12, seed=5)).robot("l1", engine=engine, budget=Budget(max_path=1.0))
        with pytest.raises(BudgetError) as e:
            robot.toward("l2")
        assert not any(ch.isdigit() for ch in str(e.value)), e.value
    far = Landmarks.from_points([(1e17, 1e17), (1e17 + 64, 1e17), (1e17 + 16, 1e17 + 48)])
    robot = World(far).robot("l1", engine="polling", delta=0.2)
    with pytest.raises(MotionError) as e:
        robot.toward("l2")
    assert not any(ch.isdigit() for ch in str(e.value)), e.value


@pytest.mark.parametrize("engine", ["exact", "polling"])
def test_a_robot_moves_only_by_landmarks_it_tracks(engine):
    """``toward("l9", track=())`` arrived at l9 with an empty reading and no sensor event:
    the robot moved by a landmark it did not sense, and its events were pushed to none."""
    from distorder.robot.motion import MotionError

    world = World(generate(30, seed=1))
    robot = world.robot("l1", engine=engine)
    start = world.position(robot)
    for move in (
        lambda: robot.toward("l9", track=()),
        lambda: robot.away("l9", track=("l1", "l2")),
        lambda: robot.run(lambda r: TOWARD("l9"), Equidistant("l1", "l2"), track=("l1", "l2")),
    ):
        with pytest.raises(MotionError, match="l9, which the run does not track"):
            move()
    assert world.position(robot) == start and world.path_length(robot) == 0
    assert robot.toward("l9", track=("l9", "l1")).first == "l9"  # tracked, it goes
