"""The patrol drive (Section IV-B): the robot circles the boundary of ``hull(W)``.

Having found a patrol set ``W`` and its hull cycle (:mod:`~distorder.robot.strategies.patrol`
or :mod:`~distorder.robot.strategies.smallest`), the robot patrols ``M`` "by navigating the
convex hull boundary of W": ``TOWARD`` each vertex of the cycle in turn, lap after lap. A
``TOWARD`` from one landmark to another is a straight segment (Section II-A), so each lap
drives exactly the hull polygon; the world checks that every protected landmark stays
strictly inside the loop it drove (:func:`distorder.world.drive.check_laps`).

Examples
--------
>>> from distorder.world import World, default_landmarks
>>> world = World(default_landmarks())
>>> robot = world.robot()
>>> drive_patrol(robot, ["E", "H", "I"], laps=2)
7
"""

from __future__ import annotations

from collections.abc import Sequence

from .. import Robot

__all__ = ["drive_patrol"]


def drive_patrol(robot: Robot, cycle: Sequence[str], laps: int = 1) -> int:
    """Drive ``laps`` laps of ``cycle`` with ``TOWARD`` alone: first to ``cycle[0]``, then
    to each next vertex, closing every lap at ``cycle[0]``. Each leg is one navigation
    (named ``"lap k: u,v"``). Returns the number of legs driven.

    Raises
    ------
    ValueError
        If the cycle has fewer than three landmarks or ``laps < 1``.
    """
    if len(cycle) < 3 or len(set(cycle)) != len(cycle):
        raise ValueError("a patrol cycle needs three or more distinct landmarks")
    if laps < 1:
        raise ValueError(f"laps must be at least 1, got {laps}")
    with robot.navigation(f"to {cycle[0]}"):
        robot.toward(cycle[0], track=(cycle[0],))
    legs = 1
    for k in range(1, laps + 1):
        for u, v in zip(cycle, [*cycle[1:], cycle[0]], strict=True):
            with robot.navigation(f"lap {k}: {u},{v}"):
                robot.toward(v, track=(v,))
            legs += 1
    return legs
