"""The examples in the docstrings run and say what they show."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import distorder

MODULES = sorted(m.name for m in pkgutil.walk_packages(distorder.__path__, prefix="distorder."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_there_are_examples():
    finder = doctest.DocTestFinder()
    total = sum(len(t.examples) for n in MODULES for t in finder.find(importlib.import_module(n)))
    assert total >= 20


ROBOT_SIDE = [n for n in MODULES if n.startswith("distorder.robot")]


@pytest.mark.parametrize("name", ROBOT_SIDE)
def test_robot_side_modules_say_what_they_export(name):
    module = importlib.import_module(name)
    exported = getattr(module, "__all__", None)
    assert exported, f"{name} has no __all__"
    assert len(set(exported)) == len(exported)
    for attr in exported:
        assert hasattr(module, attr), f"{name}.__all__ names {attr!r}, which is not there"


def test_every_algorithm_of_the_paper_has_an_example():
    from distorder.robot.strategies import paper

    finder = doctest.DocTestFinder()
    for name in paper.__all__:
        obj = getattr(paper, name)
        if callable(obj):
            (test,) = finder.find(obj, name, module=paper)
            assert test.examples, name
