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
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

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

    #: full readings of more landmarks than this are sorted in floats first
    FILTER_FROM = 48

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
        ``p`` where the ``p``-th and ``(p+1)``-th are equidistant (the paper's ``P``).

        For all of many landmarks, floats sort first and integers decide every near-tie
        (:meth:`_filtered_order`); the result is the same."""
        if idx is None and len(self.ix) > self.FILTER_FROM:
            got = self._filtered_order(X, Y, W)
            if got is not None:
                return got
        lx = self.ix if idx is None else [self.ix[g] for g in idx]
        ly = self.iy if idx is None else [self.iy[g] for g in idx]
        return rank([(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)])

    @cached_property
    def _unit(self) -> tuple[int, NDArray[np.float64], NDArray[np.float64]]:
        """``E`` with every ``|ix|, |iy| <= 2**E``, and the coordinates over ``2**E`` as
        floats (each correctly rounded, or a subnormal or 0.0 for a tiny one: never an
        overflow, at any magnitude)."""
        E = max(max(map(abs, self.ix)), max(map(abs, self.iy)), 1).bit_length()
        d = 1 << E
        fx = np.array([x / d for x in self.ix], dtype=np.float64)
        fy = np.array([y / d for y in self.iy], dtype=np.float64)
        return E, fx, fy

    def _filtered_order(self, X: int, Y: int, W: int) -> tuple[list[int], set[int]] | None:
        """The reading of all landmarks, sorted in floats and repaired exactly (None when
        the point is too far out for floats: the caller sorts exactly).

        In units of ``2**E`` (landmarks within ``[-1, 1]``, the point within ``M >= 1``)
        each coordinate and the point carry a relative error of at most ``u = 2**-53`` and
        a difference of coordinates an absolute error of at most ``4.1 u M``, so a computed
        squared distance is within ``50 u M^2`` of the truth. Two neighbours in the float
        order whose computed distances differ by more than ``1e-13 M^2`` (over 100 times
        that bound) are in the true order; every run of neighbours closer than that is
        sorted again on exact integers, which also finds the ties.

        Examples
        --------
        >>> f = Frame(tuple(f"l{i}" for i in range(60)), tuple(range(60)), (0,) * 60, 1)
        >>> f._filtered_order(17, 0, 2) == f.order_at(17, 0, 2, range(60))
        True
        """
        E, fx, fy = self._unit
        try:
            d = W << E
            px, py = X / d, Y / d
        except OverflowError:
            return None
        M = max(1.0, abs(px), abs(py))
        if M > 1e150:
            return None
        dist = (fx - px) ** 2 + (fy - py) ** 2
        order_a = np.argsort(dist, kind="stable")
        near = np.flatnonzero(np.diff(dist[order_a]) <= 1e-13 * M * M)
        order: list[int] = order_a.tolist()
        if not len(near):
            return order, set()
        ties: set[int] = set()
        ix, iy = self.ix, self.iy
        p_list: list[int] = near.tolist()
        i = 0
        while i < len(p_list):
            lo = p_list[i]
            hi = lo + 1
            while i + 1 < len(p_list) and p_list[i + 1] == hi:
                i += 1
                hi += 1
            i += 1
            block = sorted(order[lo : hi + 1])  # exact ties come out in index order
            G0 = [(X - ix[g] * W) ** 2 + (Y - iy[g] * W) ** 2 for g in block]
            sub, sub_ties = rank(G0)
            order[lo : hi + 1] = [block[j] for j in sub]
            ties.update(lo + t for t in sub_ties)
        return order, ties
