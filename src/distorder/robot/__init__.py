"""The robot side of the wall: what a strategy may know and do.

A strategy sees a :class:`Robot` — landmark labels, :class:`Reading` values, the primitives
``TOWARD``/``AWAY`` with their stop conditions, and counts of what it did — and nothing of
the world (:mod:`distorder.world`), which holds every coordinate and the truth.

Examples
--------
>>> from distorder.world import Landmarks, World
>>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot("l1")
>>> robot.sense().order
('l1', 'l3', 'l2')
>>> robot.toward("l2", until=Equidistant("l1", "l2")).equidistant("l1", "l2")
True
"""

from .motion import (
    AWAY,
    TOWARD,
    BudgetError,
    Constant,
    ContradictionError,
    DegenerateError,
    Equidistant,
    EscapeError,
    Joins,
    Motion,
    MotionError,
    Never,
    Policy,
    Primitive,
    Rest,
    Slide,
    Stop,
    StuckError,
    UntrackedError,
    When,
)
from .robot import Body, Counters, Robot
from .sensor import Reading

__all__ = [
    "AWAY",
    "TOWARD",
    "Body",
    "BudgetError",
    "ContradictionError",
    "DegenerateError",
    "Constant",
    "Counters",
    "Equidistant",
    "EscapeError",
    "Joins",
    "Motion",
    "MotionError",
    "Never",
    "Policy",
    "Primitive",
    "Reading",
    "Rest",
    "Robot",
    "Slide",
    "Stop",
    "StuckError",
    "UntrackedError",
    "When",
]
