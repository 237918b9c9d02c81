"""The world's motion engines: they move a robot's body and decide its readings.

:class:`ExactEngine` simulates motion event to event on rationals;
:class:`PollingEngine` refreshes the sensor every ``delta`` of travel (the model that
justifies Proposition 1). Both implement :class:`distorder.robot.Body` on a
:class:`~distorder.world.frame.Frame`.
"""

from .base import Budget
from .exact import ExactEngine
from .polling import PollingEngine

__all__ = ["Budget", "ExactEngine", "PollingEngine"]
