"""Motion strategies and their registry.

A strategy is a function ``strategy(robot, **options) -> LearnResult`` that learns the
Delaunay triangulation with the robot's primitives alone. Register new ones with
:func:`register`; the command line's ``--strategy`` picks from :data:`STRATEGIES`.

Examples
--------
>>> sorted(STRATEGIES)[:1]
['paper']
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .paper import (
    angle_type,
    circumcenter,
    convex_hull,
    is_delaunay,
    learn_paper,
)
from .patrol import patrol, patrol_walk
from .result import LearnResult, Memory, timed
from .walk import learn_walk

Strategy = Callable[..., LearnResult]
STRATEGIES: dict[str, Strategy] = {}


def register(name: str) -> Callable[[Strategy], Strategy]:
    """Register ``fn`` as the strategy ``name`` (its result gets its wall time)."""

    def deco(fn: Strategy) -> Strategy:
        STRATEGIES[name] = timed(fn)
        return fn

    return deco


def get(name: str) -> Strategy:
    """The registered strategy ``name``."""
    try:
        return STRATEGIES[name]
    except KeyError:
        raise KeyError(
            f"unknown strategy {name!r}; choose one of {', '.join(sorted(STRATEGIES))}"
        ) from None


def learn(robot: Any, strategy: str = "paper", **options: Any) -> LearnResult:
    """Run the registered ``strategy`` on ``robot``."""
    return get(strategy)(robot, **options)


register("paper")(learn_paper)
register("walk")(learn_walk)

__all__ = [
    "STRATEGIES",
    "LearnResult",
    "Memory",
    "angle_type",
    "circumcenter",
    "convex_hull",
    "get",
    "is_delaunay",
    "learn",
    "learn_paper",
    "learn_walk",
    "patrol",
    "patrol_walk",
    "register",
]
