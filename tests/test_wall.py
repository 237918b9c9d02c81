"""The wall: strategies see labels, readings and primitives, never coordinates or scipy."""

from __future__ import annotations

import ast
import importlib
import importlib.util
import pkgutil
from pathlib import Path

import distorder.strategies as strategies
from distorder.landmarks import default_landmarks
from distorder.world import World

ALLOWED_DISTORDER = {"distorder.robot", "distorder.sensor", "distorder.strategies"}
ALLOWED_STDLIB = {
    "__future__",
    "array",
    "collections",
    "contextlib",
    "dataclasses",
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
    for info in pkgutil.walk_packages([str(root)], prefix="distorder.strategies."):
        yield info.name, Path(importlib.import_module(info.name).__file__)
    yield "distorder.strategies", root / "__init__.py"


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


def test_strategies_touch_no_private_state_or_trajectory():
    for name, path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute):
                attr = node.attr
                base = node.value.id if isinstance(node.value, ast.Name) else None
                if (
                    attr.startswith("_")
                    and not attr.startswith("__")
                    and base not in ("self", "cls", "Reading")
                ):
                    raise AssertionError(f"{name}: reaches behind the wall via .{attr}")
                assert attr not in {"trajectory", "xy", "ix", "iy", "pos", "landmarks"}, (
                    name,
                    attr,
                )


def test_the_robot_exposes_only_labels_sensing_primitives_and_record():
    robot = World(default_landmarks()).robot()
    public = {n for n in dir(robot) if not n.startswith("_")}
    assert public == {
        "labels",
        "sense",
        "toward",
        "away",
        "run",
        "record",
        "counters",
        "navigation",
    }
