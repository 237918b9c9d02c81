"""General position (the paper's Section II-A), decided exactly at every magnitude.

The paper assumes no three landmarks collinear, no four cocircular and no landmark
equidistant from two others. Every float is ``m * 2**e``, so one power of two turns all
coordinates into integers (:func:`integer_frame`); every decision here is an integer
identity in that frame. Floats only *filter*: for each landmark the directions (for
collinearity) and the squared distances (for equidistance) to the others are computed in
numpy, sorted, and only runs of values equal up to a proven rounding bound are examined,
exactly, by grouping their integer keys. A float that overflows or underflows never
decides: the rows where it could happen are decided in integers throughout. The work is
``O(n^2 log n)`` in numpy plus exact work on the few candidates.

Four cocircular points are refused when their circle is empty (they make the Delaunay
triangulation ambiguous); a circle through four points with a landmark inside is harmless.
That check reads the exact Delaunay triangulation
(:func:`~distorder.world.delaunay.exact_delaunay`), given the points scaled by a power of
two (which changes no predicate); should its floating-point first guess fail, an exact
brute force over all triples decides small sets.

Examples
--------
>>> from distorder.world.landmark_set import Landmarks
>>> violation(Landmarks.from_points([(0, 0), (1, 1), (2, 2), (5, 0)])).culprits
(0, 1, 2)
>>> violation(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])) is None
True
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Iterator
from typing import NamedTuple, cast

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import QhullError

from ..progress import Bar, progress
from .delaunay import exact_delaunay
from .landmark_set import LandmarkError, Landmarks
from .predicates import ExactPoint, incircle_exact

__all__ = [
    "BRUTE_FORCE_LIMIT",
    "MAX_COORDINATE",
    "Violation",
    "find_collinear",
    "find_empty_cocircular",
    "find_equidistant",
    "find_shared_position",
    "integer_frame",
    "validate",
    "violation",
]

MAX_COORDINATE = 1e300
"""The largest coordinate magnitude accepted: general position is decided exactly for
every finite float, but the world computes extents, start points and pictures in floats,
which need headroom below the largest float (about 1.8e308)."""

BRUTE_FORCE_LIMIT = 40
"""Up to this many landmarks the empty-circle check can fall back on exact brute force."""

# Two exactly equal keys differ after rounding by a few units in the last place (about
# 1e-15, see the filters below); a hundred times that still keeps random sets free of
# candidates.
_TOL = 1e-13
_TINY = 2.0**-960  # below this a float square has lost relative precision to underflow
_BLOCK = 2**16  # numpy elements per block of rows
_SHOWN = 20_000  # from this many landmarks on, the check can show a progress bar


class Violation(NamedTuple):
    """The first violation of the input assumptions found by :func:`violation`.

    Attributes
    ----------
    kind
        ``count``, ``label``, ``finite``, ``position``, ``collinear``, ``equidistant``,
        ``cocircular`` or ``range``.
    culprits
        Indices of the landmarks involved (for ``equidistant``: the apex first).
    message
        One line naming them.
    """

    kind: str
    culprits: tuple[int, ...]
    message: str


def integer_frame(xy: NDArray[np.float64]) -> tuple[list[int], list[int]]:
    """The coordinates times the one power of two that makes them all integers.

    Examples
    --------
    >>> integer_frame(np.array([[0.5, 3.0], [0.25, -1.0]]))
    ([2, 1], [12, -4])
    """
    ratios = [v.as_integer_ratio() for v in xy.ravel().tolist()]
    shift = max((d.bit_length() - 1 for _, d in ratios), default=0)
    ints = [num << (shift - d.bit_length() + 1) for num, d in ratios]
    return ints[0::2], ints[1::2]


def _working(xy: NDArray[np.float64]) -> tuple[NDArray[np.float64], bool]:
    """``xy`` scaled by a power of two to a largest magnitude in [1/4, 1/2) and True, when
    that is exact (it is unless some coordinate would become subnormal); else ``xy`` and
    False. Scaled, no difference or square of differences can overflow."""
    top = float(np.abs(xy).max()) if xy.size else 0.0
    if top == 0.0:
        return xy, True
    e = math.frexp(top)[1] + 1
    scaled = np.ldexp(xy, -e)
    if np.array_equal(np.ldexp(scaled, e), xy):
        return scaled, True
    return xy, False


def _blocks(first: int, stop: int, width: int) -> Iterator[tuple[int, int]]:
    step = max(1, _BLOCK // max(width, 1))
    for lo in range(first, stop, step):
        yield lo, min(stop, lo + step)


def _runs(near: NDArray[np.bool_]) -> list[list[int]]:
    """Maximal runs of sorted positions ``p, p+1, ...`` joined by ``near[p]``."""
    out: list[list[int]] = []
    for p in np.flatnonzero(near).tolist():
        if out and out[-1][-1] == p:
            out[-1].append(p + 1)
        else:
            out.append([p, p + 1])
    return out


def _first_tie(keys: Iterable[tuple[int, object]]) -> tuple[int, int] | None:
    """The first two indices with equal exact keys, in the order given, or None."""
    seen: dict[object, int] = {}
    for j, key in keys:
        if key in seen:
            return seen[key], j
        seen[key] = j
    return None


def find_shared_position(L: Landmarks) -> tuple[int, int] | None:
    """Two landmarks at the same position (float equality is exact), or None.

    Examples
    --------
    >>> find_shared_position(Landmarks.from_points([(0, 0), (1, 0), (0, 0)]))
    (0, 2)
    """
    return _first_tie(enumerate(map(tuple, L.xy.tolist())))


def _direction(dx: int, dy: int) -> tuple[int, int]:
    """The exact direction of ``(dx, dy)`` modulo pi: a primitive vector, upper half-plane."""
    if dy < 0 or (dy == 0 and dx < 0):
        dx, dy = -dx, -dy
    g = math.gcd(dx, dy)
    return dx // g, dy // g


def _three_equal(values: NDArray[np.float64]) -> tuple[int, int, int] | None:
    """Three indices with exactly equal values (floats compare exactly), or None."""
    _, inverse, counts = np.unique(values, return_inverse=True, return_counts=True)
    full = np.flatnonzero(counts >= 3)
    if not len(full):
        return None
    first = min(np.flatnonzero(inverse == v)[:3].tolist() for v in full.tolist())
    return first[0], first[1], first[2]


def _row_candidates(
    keys: NDArray[np.float64], near: Callable[[NDArray[np.float64]], NDArray[np.bool_]]
) -> list[int]:
    """Positions into ``keys`` of every value in a run of sorted values joined by ``near``."""
    order = np.argsort(keys, kind="stable")
    srt = keys[order]
    with np.errstate(invalid="ignore"):
        joined = near(srt)
    return sorted(int(order[p]) for run in _runs(joined) for p in run)


def _pseudo_angle(dx: NDArray[np.float64], dy: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sign(dy) dx / (|dx| + |dy|)`` in place of ``dx``: monotone in the direction
    modulo pi off the horizontal, within ``3 * 2**-53`` of its exact value."""
    den = np.abs(dx)
    den += np.abs(dy)
    dx *= np.sign(dy)
    dx /= den
    return dx


def _near_angles(srt: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Neighbours in sorted pseudo-angles within the absolute bound."""
    return srt[..., 1:] <= srt[..., :-1] + _TOL


def _near_squares(srt: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Neighbours in sorted squared distances within the relative bound."""
    return srt[..., 1:] <= srt[..., :-1] * (1.0 + _TOL)


def find_collinear(L: Landmarks, tick: Bar | None = None) -> tuple[int, int, int] | None:
    """Three collinear landmarks (exactly), sorted, or None. ``O(n^2 log n)``.

    Three landmarks on a horizontal or vertical line have exactly equal coordinates.
    Otherwise, for each landmark ``i``, the directions to the landmarks ``j > i`` are
    keyed by the pseudo-angle ``sign(dy) dx / (|dx| + |dy|)``, monotone in the direction
    modulo pi. A float difference carries a relative error of at most ``2**-53`` (none
    when it is subnormal), so a key is within a few ulps of its exact value and two
    equal directions lie in one run of near-equal sorted keys. Runs are decided by
    grouping the exact primitive integer directions; a row whose differences overflowed
    (coordinates near the largest float) is decided in integers alone. ``tick`` (a
    progress bar) is told of every ``n - 2`` rows as they are done.

    Examples
    --------
    >>> find_collinear(Landmarks.from_points([(0, 0), (3, 1), (1e300, 2e300), (2e300, 4e300)]))
    (0, 2, 3)
    >>> find_collinear(Landmarks.from_points([(0, 0), (1, 1), (2, 2 + 1e-15), (5, 0)])) is None
    True
    """
    n = len(L)
    if n < 3:
        return None
    for axis in (0, 1):
        trio = _three_equal(L.xy[:, axis])
        if trio is not None:
            return trio
    xy, scaled = _working(L.xy)
    x, y = xy[:, 0], xy[:, 1]
    exact: tuple[list[int], list[int]] | None = None
    for lo, hi in _blocks(0, n - 2, n - 1):
        with np.errstate(all="ignore"):
            dx = x[None, lo + 1 :] - x[lo:hi, None]
            dy = y[None, lo + 1 :] - y[lo:hi, None]
            bad: NDArray[np.bool_] = np.zeros(hi - lo, dtype=bool)
            if not scaled:
                bad = np.asarray(~(np.isfinite(dx) & np.isfinite(dy)).all(axis=1))
            key = _pseudo_angle(dx, dy)  # j <= i in the block: redundant, or nan for j = i
        for row in key:
            row.sort()
        with np.errstate(invalid="ignore"):
            flagged = _near_angles(key).any(axis=1) | bad
        for r in np.flatnonzero(flagged).tolist():
            i = lo + r
            if bad[r]:
                cand = list(range(i + 1, n))
            else:
                with np.errstate(all="ignore"):
                    k = _pseudo_angle(x[i + 1 :] - x[i], y[i + 1 :] - y[i])
                cand = [i + 1 + j for j in _row_candidates(k, _near_angles)]
            exact = exact or integer_frame(L.xy)
            X, Y = exact
            tie = _first_tie((j, _direction(X[j] - X[i], Y[j] - Y[i])) for j in cand)
            if tie is not None:
                return i, tie[0], tie[1]
        if tick is not None:
            tick.update(hi - lo)
    return None


def find_equidistant(L: Landmarks, tick: Bar | None = None) -> tuple[int, int, int] | None:
    """``(a, b, c)`` with landmark ``a`` exactly equidistant from ``b < c``, or None.

    For each landmark ``a`` the squared distances to all others are computed in floats
    (from coordinates scaled by a power of two, so nothing overflows) with a relative
    error of a few ulps, sorted, and runs of values equal up to that bound are decided
    by grouping the exact integer squared distances. A row where a square could have
    underflowed or overflowed is decided in integers alone. ``tick`` (a progress bar) is
    told of every ``n`` rows as they are done.

    Examples
    --------
    >>> find_equidistant(Landmarks.from_points([(0, 0), (3e300, 1e300), (1e300, 3e300)]))
    (0, 1, 2)
    >>> find_equidistant(Landmarks.from_points([(0, 0), (3, 4), (4, 3 + 1e-15)])) is None
    True
    """
    n = len(L)
    if n < 3:
        return None
    xy, _ = _working(L.xy)
    x, y = xy[:, 0], xy[:, 1]
    exact: tuple[list[int], list[int]] | None = None
    for lo, hi in _blocks(0, n, n):
        diagonal = (np.arange(hi - lo), np.arange(lo, hi))
        with np.errstate(all="ignore"):
            key = x[None, :] - x[lo:hi, None]
            key *= key
            dy = y[None, :] - y[lo:hi, None]
            dy *= dy
            key += dy
        key[diagonal] = np.inf
        for row in key:
            row.sort()
        # the diagonal's inf is last: another inf is an overflow, a tiny first an underflow
        bad: NDArray[np.bool_] = ~(key[:, 0] >= _TINY) | (key[:, -2] == np.inf)
        with np.errstate(invalid="ignore"):
            flagged = _near_squares(key).any(axis=1) | bad
        for r in np.flatnonzero(flagged).tolist():
            a = lo + r
            if bad[r]:
                cand = [j for j in range(n) if j != a]
            else:
                with np.errstate(all="ignore"):
                    k = (x - x[a]) ** 2 + (y - y[a]) ** 2
                k[a] = np.inf
                cand = _row_candidates(k, _near_squares)
            exact = exact or integer_frame(L.xy)
            X, Y = exact
            tie = _first_tie((j, (X[j] - X[a]) ** 2 + (Y[j] - Y[a]) ** 2) for j in cand)
            if tie is not None:
                return a, tie[0], tie[1]
        if tick is not None:
            tick.update(hi - lo)
    return None


def _brute_force_empty_cocircular(L: Landmarks) -> tuple[int, int, int, int] | None:
    """Every triple's circle tested against every landmark, in integers: ``O(n^4)``."""
    X, Y = integer_frame(L.xy)
    # integers are rationals: the exact in-circle test takes them as they are
    P = [cast(ExactPoint, p) for p in zip(X, Y, strict=True)]
    n = len(P)
    for a, b, c in itertools.combinations(range(n), 3):
        o = (P[b][0] - P[a][0]) * (P[c][1] - P[a][1]) - (P[b][1] - P[a][1]) * (P[c][0] - P[a][0])
        sign = (o > 0) - (o < 0)
        on: list[int] = []  # cocircular with a, b, c
        for d in range(n):
            if d in (a, b, c):
                continue
            s = sign * incircle_exact(P[a], P[b], P[c], P[d])
            if s > 0:
                break
            if s == 0:
                on.append(d)
        else:
            if on:
                return tuple(sorted((a, b, c, on[0])))  # type: ignore[return-value]
    return None


def find_empty_cocircular(L: Landmarks) -> tuple[int, int, int, int] | None:
    """Four landmarks on a common circle with no landmark inside, sorted, or None.

    Such a quadruple exists if and only if some edge of the exact Delaunay triangulation
    has its two opposite vertices cocircular with its endpoints. The triangulation is
    computed on the points scaled by a power of two (exact, and in-circle signs do not
    change), so that Qhull's first guess sees unit magnitudes. Requires no three
    collinear (check :func:`find_collinear` first).

    Raises
    ------
    LandmarkError
        When the triangulation's floating-point first guess fails on more than
        :data:`BRUTE_FORCE_LIMIT` landmarks: the check cannot be decided.

    Examples
    --------
    >>> find_empty_cocircular(Landmarks.from_points([(0, 0), (4, 0), (0, 2), (4, 2)]))
    (0, 1, 2, 3)
    >>> find_empty_cocircular(Landmarks.from_points([(0, 0), (4, 0), (0, 2), (4, 2), (2, 1.1)]))
    """
    xy, _ = _working(L.xy)
    try:
        return exact_delaunay([(float(p), float(q)) for p, q in xy.tolist()]).degenerate
    except (QhullError, ValueError):
        # Qhull failed, or its output misled the repair (which then reports collinear
        # points, ruled out before this check): an exact method decides instead
        if len(L) > BRUTE_FORCE_LIMIT:
            raise LandmarkError(
                f"the floating-point Delaunay triangulation of these {len(L)} landmarks "
                "failed, so four cocircular landmarks cannot be ruled out"
            ) from None
        return _brute_force_empty_cocircular(L)


def _names(L: Landmarks, idx: Iterable[int]) -> str:
    return ", ".join(L.labels[i] for i in idx)


def violation(L: Landmarks, *, quiet: bool = True) -> Violation | None:
    """The first violation of the paper's input assumptions, or None.

    Checks, in order: at least 3 landmarks, labels non-empty and unique, finite
    coordinates, distinct positions, no three collinear, no landmark equidistant from two
    others, no four cocircular on an empty circle (all exact), and last coordinates within
    :data:`MAX_COORDINATE` in magnitude. The two ``O(n^2 log n)`` checks take about two
    minutes of CPU at ``n = 100,000``; unless ``quiet``, from 20,000 landmarks on they show
    a progress bar on a terminal (:func:`distorder.progress.progress`).

    Examples
    --------
    >>> found = violation(Landmarks.from_points([(0, 0), (3, 4), (5, 0), (9, 7)]))
    >>> found.kind, found.culprits
    ('equidistant', (0, 1, 2))
    >>> found.message
    'landmark l1 is equidistant from l2, l3 (general position)'
    """
    n = len(L)
    if n < 3:
        return Violation("count", (), f"need at least 3 landmarks, got {n}")
    seen: dict[str, int] = {}
    for i, lab in enumerate(L.labels):
        if not lab:
            return Violation("label", (i,), f"landmark {i + 1} has an empty label")
        if lab in seen:
            return Violation("label", (seen[lab], i), f"duplicate label {lab!r}")
        seen[lab] = i
    finite = np.isfinite(L.xy).all(axis=1)
    if not finite.all():
        bad = int(np.flatnonzero(~finite)[0])
        return Violation("finite", (bad,), f"landmark {L.labels[bad]} has a non-finite coordinate")
    pair = find_shared_position(L)
    if pair is not None:
        x, y = L.xy[pair[1]].tolist()
        return Violation(
            "position", pair, f"landmarks {_names(L, pair)} share position ({x!r}, {y!r})"
        )
    bar = None if quiet or n < _SHOWN else progress(2 * n - 2, "checking general position")
    try:
        trio = find_collinear(L, bar)
        if trio is not None:
            return Violation(
                "collinear", trio, f"landmarks {_names(L, trio)} are collinear (general position)"
            )
        trio = find_equidistant(L, bar)
    finally:
        if bar is not None:
            bar.close()
    if trio is not None:
        a, b, c = trio
        return Violation(
            "equidistant",
            trio,
            f"landmark {L.labels[a]} is equidistant from {_names(L, (b, c))} (general position)",
        )
    quad = find_empty_cocircular(L)
    if quad is not None:
        return Violation(
            "cocircular",
            quad,
            f"landmarks {_names(L, quad)} are cocircular on an empty circle (general position)",
        )
    big = np.abs(L.xy).max(axis=1) > MAX_COORDINATE
    if big.any():
        i = int(np.flatnonzero(big)[0])
        x, y = L.xy[i].tolist()
        return Violation(
            "range",
            (i,),
            f"landmark {L.labels[i]} at ({x!r}, {y!r}) is out of range: coordinates up to "
            f"{MAX_COORDINATE:g} in magnitude are supported",
        )
    return None


def validate(L: Landmarks, *, source: str = "landmarks", quiet: bool = True) -> Landmarks:
    """Check the input assumptions of the paper exactly (:func:`violation`, with its
    progress bar unless ``quiet``); return ``L`` or raise.

    Raises
    ------
    LandmarkError
        ``"<source>: <message>"`` for the first :func:`violation` found.

    Examples
    --------
    >>> validate(Landmarks.from_points([(0, 0), (4, 0), (0, 2), (4, 2)]), source="box")
    Traceback (most recent call last):
    ...
    distorder.world.landmark_set.LandmarkError: box: landmarks l1, l2, l3, l4 are cocircular ...
    """
    found = violation(L, quiet=quiet)
    if found is not None:
        raise LandmarkError(f"{source}: {found.message}")
    return L
