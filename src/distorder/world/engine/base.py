"""What both motion engines share: the budget of a run and the target of a primitive."""

from __future__ import annotations

from dataclasses import dataclass

from ...robot.motion import MotionError, Primitive

__all__ = ["Budget", "target_index"]


@dataclass(frozen=True)
class Budget:
    """Limits on one run: at most ``max_events`` sensor events and ``max_path`` of travel
    in world units (``None``: unlimited; the circumcenter of a nearly collinear triple is
    legitimately far away, and a run that would never end is caught exactly as an
    :class:`~distorder.robot.EscapeError` or by the event budget).

    Examples
    --------
    >>> Budget(max_events=10).max_events
    10
    """

    max_events: int = 1_000_000
    max_path: float | None = None


def target_index(index: dict[str, int], prim: Primitive) -> int:
    """The landmark index a primitive names, or a :class:`MotionError` saying what is wrong.

    Examples
    --------
    >>> from distorder.robot import TOWARD
    >>> target_index({"a": 0, "b": 1}, TOWARD("b"))
    1
    """
    try:
        return index[prim.label]
    except (KeyError, AttributeError, TypeError):
        raise MotionError(
            f"the policy returned {prim!r}, not TOWARD/AWAY of a known label"
        ) from None
