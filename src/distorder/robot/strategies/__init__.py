"""Motion strategies and their registry.

A strategy is a function ``strategy(robot, **options) -> LearnResult`` that learns the
Delaunay triangulation with the robot's primitives alone. Each registered strategy comes
with a :class:`StrategyInfo` saying what it offers — a one-line description, how many
navigations to expect, whether and how it patrols (Algorithm 9), above what size it is
refused without being forced — so the command line asks the registry instead of naming a
strategy. Register new ones with :func:`register`; ``--strategy`` picks from
:data:`STRATEGIES`, :data:`DEFAULT` when not given.

Examples
--------
>>> sorted(STRATEGIES), DEFAULT
(['paper', 'walk'], 'walk')
>>> info("paper").navigations(10), info("walk").navigations is None
(120, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from .. import Robot
from .paper import (
    angle_type,
    circumcenter,
    convex_hull,
    is_delaunay,
    learn_paper,
)
from .patrol import patrol, patrol_walk
from .result import LearnResult, Memory, timed
from .walk import OBJECTIVES, learn_walk

Strategy = Callable[..., LearnResult]
Patrol = Callable[[Robot, LearnResult, Iterable[str]], tuple[list[str], list[str]]]
"""Algorithm 9 after a strategy: ``(robot, result, protect) -> (W, patrol cycle)``."""


@dataclass(frozen=True)
class StrategyInfo:
    """What a registered strategy offers, for whoever runs it (the command line).

    Attributes
    ----------
    name
        The name ``--strategy`` takes.
    function
        The strategy, timed (its result carries its wall time).
    description
        One line for ``--help``.
    navigations
        ``n -> `` the number of navigations it makes on ``n`` landmarks, when that is known
        before the run (a progress bar's total); ``None`` when it depends on the set.
    cost
        How that number grows, in words, for messages: ``"C({n}, 3)"`` (``{n}``, if there,
        is replaced by the number of landmarks).
    rate
        Roughly how many navigations per second it makes on the exact engine (one core),
        to say how long a long run will take; ``None`` if not measured.
    force_above
        More landmarks than this are refused unless forced (``None``: never refused).
    patrol
        Algorithm 9 from its result and robot, or ``None`` if it cannot patrol.
    objectives
        What its planning can favour when path and navigations conflict (its keyword
        ``objective``; the first is its default); empty if it has no choice.
    """

    name: str
    function: Strategy
    description: str
    navigations: Callable[[int], int] | None = None
    cost: str = ""
    rate: float | None = None
    force_above: int | None = None
    patrol: Patrol | None = None
    objectives: tuple[str, ...] = ()

    def expected_seconds(self, n: int) -> float | None:
        """Roughly how long a run on ``n`` landmarks takes, when both the number of
        navigations and the rate are known.

        Examples
        --------
        >>> round(info("paper").expected_seconds(200) / 60)
        11
        """
        if self.navigations is None or not self.rate:
            return None
        return self.navigations(n) / self.rate


STRATEGIES: dict[str, StrategyInfo] = {}
DEFAULT = "walk"
"""The strategy the command line runs when ``--strategy`` is not given."""


def register(
    name: str,
    description: str = "",
    *,
    navigations: Callable[[int], int] | None = None,
    cost: str = "",
    rate: float | None = None,
    force_above: int | None = None,
    patrol: Patrol | None = None,
    objectives: tuple[str, ...] = (),
) -> Callable[[Strategy], Strategy]:
    """Register ``fn`` as the strategy ``name`` (its result gets its wall time), with what it
    offers (see :class:`StrategyInfo`).

    Examples
    --------
    >>> @register("nothing", "learns nothing")
    ... def nothing(robot, progress=None):
    ...     return learn_walk(robot)
    >>> info("nothing").description, info("nothing").patrol is None
    ('learns nothing', True)
    >>> del STRATEGIES["nothing"]
    """

    def deco(fn: Strategy) -> Strategy:
        STRATEGIES[name] = StrategyInfo(
            name, timed(fn), description, navigations, cost, rate, force_above, patrol, objectives
        )
        return fn

    return deco


class UnknownStrategyError(ValueError, KeyError):
    """No strategy of that name is registered: a bad value (``ValueError``), and a missing
    key of :data:`STRATEGIES` (``KeyError``, as it always was), said in plain words."""

    __str__ = ValueError.__str__  # (a KeyError would show its message in quotes)


def info(name: str) -> StrategyInfo:
    """What the registered strategy ``name`` offers.

    Raises
    ------
    UnknownStrategyError
        If no strategy of that name is registered (the message lists those that are).

    Examples
    --------
    >>> info("walk").name
    'walk'
    >>> info("foo")
    Traceback (most recent call last):
    ...
    distorder.robot.strategies.UnknownStrategyError: unknown strategy 'foo'; choose one of ...
    """
    try:
        return STRATEGIES[name]
    except KeyError:
        raise UnknownStrategyError(
            f"unknown strategy {name!r}; choose one of {', '.join(sorted(STRATEGIES))}"
        ) from None


def get(name: str) -> Strategy:
    """The registered strategy ``name``, timed (see :func:`info` for what it offers)."""
    return info(name).function


def learn(robot: Any, strategy: str = "paper", **options: Any) -> LearnResult:
    """Run the registered ``strategy`` on ``robot``."""
    return get(strategy)(robot, **options)


def patrol_from_memory(
    robot: Robot, result: LearnResult, protect: Iterable[str]
) -> tuple[list[str], list[str]]:
    """Algorithm 9 as the paper does it: every hull read from the complete memory of
    circumcenter readings (Section IV-A), without moving. ``robot`` is not used.

    Raises
    ------
    ValueError
        If the memory is not complete, or ``protect`` is not a valid input to Algorithm 9.
    """
    if result.memory is None or not result.memory.complete:
        raise ValueError(f"strategy {result.strategy!r} kept no complete memory to patrol from")
    W = patrol(result.memory, protect)
    return W, result.memory.hull(W)


register(
    "walk",
    "walk from Delaunay triangle to triangle, about 1.0-1.2 navigations per triangle; "
    "patrols by walking into holes",
    cost="about 1.0-1.2 per Delaunay triangle",
    patrol=patrol_walk,
    objectives=OBJECTIVES,
)(learn_walk)
register(
    "paper",
    "Algorithm 7: test every triple of landmarks, C(n, 3) navigations; "
    "patrols from its complete memory",
    navigations=lambda n: math.comb(n, 3),
    cost="C({n}, 3)",
    rate=2000.0,  # measured: about 2,000-2,600 navigations/s at n = 30 to 200
    force_above=2000,
    patrol=patrol_from_memory,
)(learn_paper)

__all__ = [
    "DEFAULT",
    "STRATEGIES",
    "LearnResult",
    "Memory",
    "Patrol",
    "Strategy",
    "StrategyInfo",
    "UnknownStrategyError",
    "angle_type",
    "circumcenter",
    "convex_hull",
    "get",
    "info",
    "is_delaunay",
    "learn",
    "learn_paper",
    "learn_walk",
    "patrol",
    "patrol_from_memory",
    "patrol_walk",
    "register",
]
