"""Landmark sets to run on: random layouts in general position and the demo's fixed set.

Examples
--------
>>> L = generate(10, seed=1, layout="circle")
>>> len(L), L.labels[-1]
(10, 'l10')
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .landmark_set import LandmarkError, Landmarks, default_labels
from .position import violation

__all__ = ["LAYOUTS", "MAX_GENERATED", "check_count", "default_landmarks", "generate"]

LAYOUTS = ("uniform", "clustered", "circle", "convex")
"""The layouts :func:`generate` draws from."""

MAX_GENERATED = 200_000
"""The most landmarks :func:`generate` draws: the exact check of general position that
every set passes is ``O(n^2 log n)`` (``benchmarks/bench_validation.py``: 146 s of CPU at
100,000, so about 10 minutes at 200,000 and 5 hours at a million, the limit there was)."""

_REDRAW = ("position", "collinear", "equidistant", "cocircular")


def check_count(n: int) -> None:
    """Refuse (:class:`LandmarkError`) a number of landmarks :func:`generate` does not draw.

    Examples
    --------
    >>> check_count(2)
    Traceback (most recent call last):
    ...
    distorder.world.landmark_set.LandmarkError: need at least 3 landmarks, got 2
    """
    if n < 3:
        raise LandmarkError(f"need at least 3 landmarks, got {n}")
    if n > MAX_GENERATED:
        raise LandmarkError(
            f"at most {MAX_GENERATED:,} landmarks are generated, got {n} (general position "
            "is checked exactly, in time growing as n^2 log n: about 10 minutes at 200,000)"
        )


def generate(
    n: int,
    *,
    seed: int | None = None,
    layout: str = "uniform",
    size: float = 100.0,
    quiet: bool = True,
) -> Landmarks:
    """Random landmarks in general position (guaranteed by rejection).

    A set that breaks general position has the highest-numbered landmark of the first
    :func:`~distorder.world.position.violation` drawn again, until none is left.

    Parameters
    ----------
    n
        Number of landmarks (at least 3, at most :data:`MAX_GENERATED`).
    seed
        Seed of numpy's default generator; the same seed gives the same set.
    layout
        ``uniform`` in a ``size x size`` square, ``clustered`` around a few Gaussian centres,
        ``circle``: on an ellipse close to a circle of diameter ``size`` (in convex position,
        nearly cocircular), or ``convex``: on a smooth convex curve far from a circle (an
        ellipse of axes ``size`` and ``0.6 size`` with a convex ripple of three lobes), in
        convex position with circumcenters spread over its inside.
    size
        The side of the square the layout is drawn in.
    quiet
        If false, the first check of general position shows its progress bar on a terminal
        (from 20,000 landmarks on; :func:`~distorder.world.position.violation`).

    Raises
    ------
    LandmarkError
        For fewer than 3 landmarks, more than :data:`MAX_GENERATED`, or an unknown layout.

    Examples
    --------
    >>> L = generate(10, seed=1)
    >>> len(L), L.labels[0]
    (10, 'l1')
    >>> generate(10, seed=1) == L
    True
    """
    check_count(n)
    if layout not in LAYOUTS:
        raise LandmarkError(f"unknown layout {layout!r}; choose one of {', '.join(LAYOUTS)}")
    rng = np.random.default_rng(seed)
    phase = float(rng.uniform(0.0, 2 * math.pi)) if layout == "convex" else 0.0

    def draw(m: int) -> NDArray[np.float64]:
        if layout == "uniform":
            return rng.uniform(0.0, size, size=(m, 2))
        if layout == "clustered":
            k = max(1, round(math.sqrt(n) / 2))
            centres = rng.uniform(0.15 * size, 0.85 * size, size=(k, 2))
            which = rng.integers(0, k, size=m)
            return centres[which] + rng.normal(0.0, 0.06 * size, size=(m, 2))
        # an ellipse close to a circle: strictly convex, so the points are in convex
        # position, yet (unlike a circle) without four cocircular points
        theta = rng.uniform(0.0, 2 * math.pi, size=m)
        r = 0.5 * size
        if layout == "circle":
            return np.column_stack(
                [0.5 * size + r * np.cos(theta), 0.5 * size + 0.9 * r * np.sin(theta)]
            )
        # rho = 1 + e cos(3 theta + phase) is convex for e < 0.1 (rho^2 + 2 rho'^2 - rho rho''
        # >= (1 - e)(1 - 10 e) > 0), and so is its image under the axis scaling
        rho = 1.0 + 0.08 * np.cos(3 * theta + phase)
        return np.column_stack(
            [0.5 * size + r * rho * np.cos(theta), 0.5 * size + 0.6 * r * rho * np.sin(theta)]
        )

    pts = draw(n)
    labels = tuple(default_labels(n))
    for attempt in range(1000):
        L = Landmarks(labels, pts)
        found = violation(L, quiet=quiet or attempt > 0)
        if found is None:
            return L
        if found.kind not in _REDRAW:  # out of range: the size asked for is too large
            raise LandmarkError(found.message)
        pts = pts.copy()
        pts[max(found.culprits)] = draw(1)[0]
    raise LandmarkError("could not generate landmarks in general position")  # pragma: no cover


_DEFAULT = [
    ("A", 12.0, 14.0),
    ("B", 47.0, 6.0),
    ("C", 83.0, 17.0),
    ("D", 29.0, 41.0),
    ("E", 62.0, 33.0),
    ("F", 91.0, 52.0),
    ("G", 8.0, 63.0),
    ("H", 44.0, 71.0),
    ("I", 71.0, 79.0),
    ("J", 23.0, 92.0),
    ("K", 56.0, 53.0),
    ("L", 95.0, 94.0),
]


def default_landmarks() -> Landmarks:
    """The fixed set of twelve landmarks ``A..L`` that ``distorder demo`` uses.

    Examples
    --------
    >>> default_landmarks()["K"]
    (56.0, 53.0)
    """
    return Landmarks(tuple(r[0] for r in _DEFAULT), np.array([r[1:] for r in _DEFAULT]))
