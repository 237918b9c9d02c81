"""The world side of the wall: every coordinate, the engines that move robots, the truth.

Landmarks (:mod:`~distorder.world.landmarks`) go into a :class:`World`, which puts them in
an exact integer frame (:mod:`~distorder.world.frame`), builds robots whose bodies are
its engines (:mod:`~distorder.world.engine`), and keeps each robot's position, trajectory
and path length (:mod:`~distorder.world.record`). The ground truth
(:mod:`~distorder.world.delaunay`) and the checks of what a robot learned
(:mod:`~distorder.world.verify`) live here too. Strategies never import this package.

Examples
--------
>>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
>>> robot = world.robot("l1")
>>> _ = robot.toward("l3")
>>> world.position(robot), world.path_length(robot) == 10 ** 0.5
((Fraction(1, 1), Fraction(3, 1)), True)
"""

from .engine import Budget
from .landmarks import (
    LAYOUTS,
    SAMPLES,
    LandmarkError,
    Landmarks,
    default_landmarks,
    generate,
    load,
    sample,
    validate,
)
from .record import RunRecord, Vertex
from .world import World

__all__ = [
    "LAYOUTS",
    "SAMPLES",
    "Budget",
    "LandmarkError",
    "Landmarks",
    "RunRecord",
    "Vertex",
    "World",
    "default_landmarks",
    "generate",
    "load",
    "sample",
    "validate",
]
