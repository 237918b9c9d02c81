"""What both motion engines share: stop conditions, budgets, errors, the engine protocol."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple, Protocol

from ..sensor import Reading
from .record import Primitive, RunRecord

Policy = Callable[[Reading], Primitive]
"""A strategy's feedback law: the primitive to execute, given the (strict) reading.

The robot changes behaviour only when its reading changes (Section II-B), so a policy is a
function of the reading alone. Engines call it on strict readings only: on a bisector they
evaluate it on the readings of the adjacent preimages (Proposition 1)."""


class MotionError(RuntimeError):
    """A run cannot go on; the message says why."""


class StuckError(MotionError):
    """The direction field is undefined or contradictory where the robot is (Proposition 1)."""


class EscapeError(MotionError):
    """The robot would move forever without its reading changing (AWAY into empty space)."""


class BudgetError(MotionError):
    """A run exceeded its budget of sensor events or path length."""


@dataclass(frozen=True)
class Budget:
    """Limits on one run: at most ``max_events`` sensor events and ``max_path`` of travel
    in world units (``None``: unlimited; the circumcenter of a nearly collinear triple is
    legitimately far away, and a run that would never end is caught exactly as an
    :class:`EscapeError` or by the event budget)."""

    max_events: int = 1_000_000
    max_path: float | None = None


def target_index(index: dict[str, int], prim: Primitive) -> int:
    """The landmark index a primitive names, or a :class:`MotionError` saying what is wrong."""
    try:
        return index[prim.label]
    except (KeyError, AttributeError, TypeError):
        raise MotionError(
            f"the policy returned {prim!r}, not TOWARD/AWAY of a known label"
        ) from None


class Stop:
    """A stop condition, checked at every change of reading.

    Called with the reading (restricted to the tracked labels) at every event point and on
    every segment. Subclasses tell the polling engine how to decide them from samples.
    """

    def __call__(self, reading: Reading) -> bool:
        raise NotImplementedError

    def __and__(self, other: Stop) -> Stop:
        return _Both(self, other)


class Equidistant(Stop):
    """Stop when all ``labels`` are equidistant: a midpoint for two labels, a circumcenter
    for three. Exact engine: the robot stops exactly there. Polling engine, which never
    samples the point itself: for two labels, when their order has switched since the run
    began; for three, when the orders of the three seen within the last few polls could
    only be seen together near their circumcenter (the robot cycles or chatters around it,
    within O(δ))."""

    def __init__(self, *labels: str) -> None:
        if len(labels) < 2:
            raise ValueError("Equidistant needs at least two labels")
        self.labels: tuple[str, ...] = tuple(labels)

    def __call__(self, reading: Reading) -> bool:
        return reading.equidistant(*self.labels)

    def __repr__(self) -> str:
        return f"Equidistant({', '.join(self.labels)})"


class When(Stop):
    """Stop when ``predicate(reading)`` is true."""

    def __init__(self, predicate: Callable[[Reading], bool], name: str = "") -> None:
        self.predicate = predicate
        self.name = name or getattr(predicate, "__name__", "predicate")

    def __call__(self, reading: Reading) -> bool:
        return bool(self.predicate(reading))

    def __repr__(self) -> str:
        return f"When({self.name})"


class _Both(Stop):
    def __init__(self, a: Stop, b: Stop) -> None:
        self.a, self.b = a, b

    def __call__(self, reading: Reading) -> bool:
        return self.a(reading) and self.b(reading)


class Never(Stop):
    """Never stop (the run ends when its primitive terminates)."""

    def __call__(self, reading: Reading) -> bool:
        return False


class RunResult(NamedTuple):
    """How a run ended: ``"stopped"`` (stop condition) or ``"arrived"`` (TOWARD terminated)."""

    outcome: str
    reading: Reading
    events: int


class Engine(Protocol):
    """The motion engine behind a :class:`~distorder.robot.Robot`."""

    record: RunRecord
    labels: tuple[str, ...]
    pos: tuple[int, int, int]  # homogeneous integer position; only the world reads it

    def sense(self, track: Sequence[int] | None = None) -> Reading: ...

    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> RunResult: ...
