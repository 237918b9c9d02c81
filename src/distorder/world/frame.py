"""The exact integer frame of a landmark set: what the engines compute in.

Every float is ``m * 2**e``, so one power of two scales all landmark coordinates to
integers. Points of the plane are homogeneous integer triples ``(X, Y, W)`` standing for
``(X / W, Y / W)`` in the frame. In this frame every sensor reading is decided exactly:
``W^2 |p - l_i|^2 = (X - x_i W)^2 + (Y - y_i W)^2`` is an integer.

Examples
--------
>>> f = Frame(("a", "b", "c"), (0, 8, 2), (0, 0, 6), 2)
>>> f.order_at(2, 1, 1)       # the frame point (2, 1) is the world point (1, 0.5)
([0, 2, 1], set())
>>> f.order_at(4, 0, 1)       # equidistant from a and b: tied at position 1
([0, 1, 2], {1})
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

__all__ = ["Frame", "Homogeneous", "normalise", "rank"]

Homogeneous = tuple[int, int, int]


def normalise(X: int, Y: int, W: int) -> Homogeneous:
    """The homogeneous triple with ``W > 0`` and no common factor."""
    if W < 0:
        X, Y, W = -X, -Y, -W
    g = math.gcd(math.gcd(X, Y), W)
    if g > 1:
        return X // g, Y // g, W // g
    return X, Y, W


def rank(G0: Sequence[int]) -> tuple[list[int], set[int]]:
    """The reading of exact squared distances ``G0``: indices in ascending distance (ties
    in index order) and the 1-based tied positions. The one routine that turns distances
    into a reading, for the world, both engines and the pictures."""
    order = sorted(range(len(G0)), key=G0.__getitem__)  # stable: ties in index order
    ties = {p + 1 for p in range(len(order) - 1) if G0[order[p]] == G0[order[p + 1]]}
    return order, ties


@dataclass(frozen=True)
class Frame:
    """Landmark labels and their integer coordinates ``(ix[i], iy[i])``; the world point
    of frame point ``(x, y)`` is ``(x / scale, y / scale)``."""

    labels: tuple[str, ...]
    ix: tuple[int, ...]
    iy: tuple[int, ...]
    scale: int

    def to_frame(self, x: float | Fraction, y: float | Fraction) -> Homogeneous:
        """World coordinates (floats or rationals) to a homogeneous integer triple."""
        fx, fy = Fraction(x) * self.scale, Fraction(y) * self.scale
        w = fx.denominator * fy.denominator // math.gcd(fx.denominator, fy.denominator)
        return fx.numerator * (w // fx.denominator), fy.numerator * (w // fy.denominator), w

    def from_frame(self, X: int, Y: int, W: int) -> tuple[Fraction, Fraction]:
        """A homogeneous integer triple to exact world coordinates."""
        d = W * self.scale
        return Fraction(X, d), Fraction(Y, d)

    def squared(self, X: int, Y: int, W: int, i: int) -> int:
        """``W^2`` times the squared distance from ``(X, Y, W)`` to landmark ``i``."""
        return (X - self.ix[i] * W) ** 2 + (Y - self.iy[i] * W) ** 2

    def order_at(
        self, X: int, Y: int, W: int, idx: Sequence[int] | None = None
    ) -> tuple[list[int], set[int]]:
        """The exact reading at a point: positions into ``idx`` (default: all landmarks)
        in ascending distance, ties in the order of ``idx``, and the 1-based positions
        ``p`` where the ``p``-th and ``(p+1)``-th are equidistant (the paper's ``P``)."""
        lx = self.ix if idx is None else [self.ix[g] for g in idx]
        ly = self.iy if idx is None else [self.iy[g] for g in idx]
        return rank([(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)])
