"""Learning runs end to end: build the world and its robot, run a strategy, and attach on
the world side what the robot could not know.

Data flows one way: landmarks -> :class:`~distorder.world.World` -> its engine -> the
:class:`~distorder.robot.Robot` -> the strategy -> a
:class:`~distorder.robot.strategies.LearnResult`. Only after the strategy has returned does
:func:`attach` add the robot's path length (the paper's robot has no odometry) and the
verification against the exact ground truth, so a wrong result is marked in the result
itself.

Examples
--------
>>> from distorder import generate
>>> res = learn(generate(12, seed=3), "walk")
>>> res.verification.matches_qhull, res.path_length > 0
(True, True)
>>> sorted(res.to_dict()["stats"])
['glances', 'navigations', 'path_length', 'primitives', 'runs', 'sensor_events', 'slides']
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from .robot import Robot
from .robot.strategies import DEFAULT, LearnResult, get
from .robot.strategies.noisy import VOTES, learn_noisy
from .world import Budget, Landmarks, World
from .world.scores import score_learned
from .world.sensors import Sensor
from .world.verify import verify_triangulation

__all__ = ["attach", "learn"]


def attach(world: World, robot: Robot, result: LearnResult, *, verify: bool = True) -> LearnResult:
    """``result`` with the world-side facts of the run that made it: the landmarks, the
    robot's path length and (if ``verify``) the exact verification. A copy: the strategy's
    own result is left as it returned it."""
    verification = (
        verify_triangulation(world.landmarks, result.triangles, result.hull) if verify else None
    )
    extra = dict(result.extra)
    if verify:  # precision, recall and F1 (all exactly 1 when the triangulation is exact)
        extra["scores"] = {
            k: s.as_dict() for k, s in score_learned(world.landmarks, result.triangles).items()
        }
    extra["sensor"] = world.sensor.params()
    return dataclasses.replace(
        result,
        path_length=world.path_length(robot),
        verification=verification,
        landmarks=world.landmarks.to_records(),
        extra=extra,
    )


def learn(
    landmarks: Landmarks | World | Sequence[Sequence[float]],
    strategy: str = DEFAULT,
    *,
    start: Sequence[float | Fraction] | str | None = None,
    engine: str | None = None,
    delta: float | None = None,
    budget: Budget | None = None,
    verify: bool = True,
    sensor: Sensor | None = None,
    votes: int = VOTES,
    **options: Any,
) -> LearnResult:
    """Learn the Delaunay triangulation of ``landmarks`` with the registered ``strategy``.

    Parameters
    ----------
    landmarks
        The landmarks (validated), a :class:`~distorder.world.World` holding them, or their
        points as ``(x, y)`` pairs (labelled ``l1``, ``l2``, ...).
    strategy
        A name from :data:`distorder.robot.strategies.STRATEGIES` (``"walk"``, ``"paper"``);
        by default :data:`~distorder.robot.strategies.DEFAULT`, as on the command line.
    start, engine, delta, budget
        Where the robot starts and how it moves (see :meth:`~distorder.world.World.robot`).
    sensor
        The robot's sensor (:mod:`distorder.world.sensors`; default the world's, ideal for
        a set of landmarks). A noisy one runs the strategy behind
        :func:`~distorder.robot.strategies.noisy.learn_noisy`, with ``votes`` readings per
        circumcenter (another number than the default with the ideal sensor is a
        ValueError: it reads exactly once).
    verify
        Compare the result with the exact ground truth (``result.verification``).
    options
        Passed to the strategy (for example ``progress``).

    Returns
    -------
    LearnResult
        What the strategy learned, with ``path_length``, ``verification`` and ``landmarks``
        attached from the world side.

    Examples
    --------
    >>> from distorder import default_landmarks
    >>> res = learn(default_landmarks(), "paper")
    >>> len(res.triangles), res.verification.matches_qhull
    (15, True)
    """
    if isinstance(landmarks, World):
        world = landmarks
        if sensor is not None and sensor != world.sensor:
            raise ValueError("give the sensor to the World, or landmarks with the sensor")
    else:
        world = World(landmarks, sensor=sensor)  # (points: as_landmarks)
    if not world.sensor.noisy and votes != VOTES:  # (as the command line refuses --votes)
        raise ValueError(
            f"votes={votes!r} is for a noisy sensor, whose readings are voted on at each "
            "point; the ideal sensor reads exactly once"
        )
    robot = world.robot(start, engine=engine, delta=delta, budget=budget, keep_trajectory=False)
    if world.sensor.noisy:
        result = learn_noisy(robot, get(strategy), strategy, votes=votes, **options)
    else:
        result = get(strategy)(robot, **options)
    return attach(world, robot, result, verify=verify)
