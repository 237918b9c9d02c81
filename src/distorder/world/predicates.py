"""Exact geometric predicates on float input.

Every float is a rational number, so every predicate here can be decided exactly. The
functions first evaluate in floating point with a forward error bound (Shewchuk's static
filters) and fall back to exact rational arithmetic only when the float answer could be
wrong. They return the sign of the underlying determinant: ``+1``, ``0`` or ``-1``.

The filters are safe at every magnitude. Overflow makes the float determinant or its bound
``inf`` or ``nan``, and the comparison ``|det| > bound`` is then false. Underflow is the
one case the relative bounds do not cover (a product in the subnormal range has an
absolute, not a relative, error), so a filter trusts its float answer only when every
nonzero coordinate difference is large enough that no product it forms can underflow.
The exact fallback scales the few coordinates involved by one power of two to integers.

These predicates serve the *world* side of the wall (validation, ground truth); the robot
and its strategies never see coordinates.

References
----------
J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
predicates", Discrete & Computational Geometry 18 (1997).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ExactPoint",
    "Point",
    "circumcenter",
    "circumcenter_float",
    "compare_distance",
    "exact",
    "incircle",
    "incircle_exact",
    "incircle_signs",
    "orient",
    "orient_signs",
]

Indices = NDArray[np.intp]
_R = TypeVar("_R", int, Fraction)

Point = tuple[float, float]
ExactPoint = tuple[Fraction, Fraction]

_EPS = 2.0**-53
_ORIENT_BOUND = (3.0 + 16.0 * _EPS) * _EPS
_INCIRCLE_BOUND = (10.0 + 96.0 * _EPS) * _EPS
_DIST_BOUND = (8.0 + 64.0 * _EPS) * _EPS
# the smallest nonzero coordinate difference whose products of degree 2 (orient, distance)
# or degree 4 (incircle) stay at least 2**-960, far from the subnormal range
_SMALL2 = 2.0**-480
_SMALL4 = 2.0**-240


def _integers(*values: float) -> list[int]:
    """The ``values`` times one common positive number, as exact integers (a float is
    ``m * 2**e``: the common denominator is the largest power of two among them)."""
    ratios = [v.as_integer_ratio() for v in values]
    den = math.lcm(*(d for _, d in ratios))
    return [n * (den // d) for n, d in ratios]


def _sign(v: Fraction | int | float) -> int:
    return (v > 0) - (v < 0)


def exact(p: tuple[float, float]) -> ExactPoint:
    """The point ``p`` as a pair of exact rationals (no rounding: a float is a rational)."""
    return Fraction(p[0]), Fraction(p[1])


def orient(a: Point, b: Point, c: Point) -> int:
    """Sign of the signed area of triangle ``abc``: +1 counter-clockwise, 0 collinear, -1 clockwise.

    Examples
    --------
    >>> orient((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    1
    >>> orient((0.0, 0.0), (1.0, 1.0), (3.0, 3.0))
    0
    """
    acx, bcy = a[0] - c[0], b[1] - c[1]
    acy, bcx = a[1] - c[1], b[0] - c[0]
    detl = acx * bcy
    detr = acy * bcx
    det = detl - detr
    if abs(det) > _ORIENT_BOUND * (abs(detl) + abs(detr)) and not (
        0.0 < abs(acx) < _SMALL2
        or 0.0 < abs(bcy) < _SMALL2
        or 0.0 < abs(acy) < _SMALL2
        or 0.0 < abs(bcx) < _SMALL2
    ):
        return 1 if det > 0 else -1
    ax, ay, bx, by, cx, cy = _integers(a[0], a[1], b[0], b[1], c[0], c[1])
    return _sign((ax - cx) * (by - cy) - (ay - cy) * (bx - cx))


def incircle(a: Point, b: Point, c: Point, d: Point) -> int:
    """Sign of the in-circle determinant: for counter-clockwise ``abc``, +1 when ``d`` lies
    strictly inside their circumcircle, 0 on it, -1 outside (signs flip for clockwise ``abc``).

    Examples
    --------
    >>> incircle((0.0, 0.0), (2.0, 0.0), (0.0, 2.0), (1.0, 1.0))
    1
    >>> incircle((0.0, 0.0), (2.0, 0.0), (0.0, 2.0), (2.0, 2.0))
    0
    """
    adx, ady = a[0] - d[0], a[1] - d[1]
    bdx, bdy = b[0] - d[0], b[1] - d[1]
    cdx, cdy = c[0] - d[0], c[1] - d[1]
    alift = adx * adx + ady * ady
    blift = bdx * bdx + bdy * bdy
    clift = cdx * cdx + cdy * cdy
    bc = bdx * cdy - cdx * bdy
    ca = cdx * ady - adx * cdy
    ab = adx * bdy - bdx * ady
    det = alift * bc + blift * ca + clift * ab
    perm = (
        (abs(bdx * cdy) + abs(cdx * bdy)) * alift
        + (abs(cdx * ady) + abs(adx * cdy)) * blift
        + (abs(adx * bdy) + abs(bdx * ady)) * clift
    )
    if abs(det) > _INCIRCLE_BOUND * perm and not (
        0.0 < abs(adx) < _SMALL4
        or 0.0 < abs(ady) < _SMALL4
        or 0.0 < abs(bdx) < _SMALL4
        or 0.0 < abs(bdy) < _SMALL4
        or 0.0 < abs(cdx) < _SMALL4
        or 0.0 < abs(cdy) < _SMALL4
    ):
        return 1 if det > 0 else -1
    ax, ay, bx, by, cx, cy, dx, dy = _integers(a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1])
    return _incircle_sign(ax - dx, ay - dy, bx - dx, by - dy, cx - dx, cy - dy)


def _incircle_sign(
    adx: Fraction | int,
    ady: Fraction | int,
    bdx: Fraction | int,
    bdy: Fraction | int,
    cdx: Fraction | int,
    cdy: Fraction | int,
) -> int:
    return _sign(
        (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
        + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
        + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady)
    )


def incircle_exact(a: ExactPoint, b: ExactPoint, c: ExactPoint, d: ExactPoint) -> int:
    """:func:`incircle` on exact rational points.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> incircle_exact((F(0), F(0)), (F(2), F(0)), (F(0), F(2)), (F(1), F(1, 3)))
    1
    """
    return _incircle_sign(
        a[0] - d[0], a[1] - d[1], b[0] - d[0], b[1] - d[1], c[0] - d[0], c[1] - d[1]
    )


def compare_distance(p: Point, a: Point, b: Point) -> int:
    """Sign of ``|p - a|^2 - |p - b|^2``: -1 when ``a`` is closer to ``p``, 0 when equidistant.

    This is the distance-ordering sensor's comparison of two landmarks.

    Examples
    --------
    >>> compare_distance((0.0, 0.0), (1.0, 0.0), (0.0, 2.0))
    -1
    >>> compare_distance((0.5, 7.0), (0.0, 0.0), (1.0, 0.0))
    0
    """
    ax, ay = p[0] - a[0], p[1] - a[1]
    bx, by = p[0] - b[0], p[1] - b[1]
    da = ax * ax + ay * ay
    db = bx * bx + by * by
    det = da - db
    if abs(det) > _DIST_BOUND * (da + db) and not (
        0.0 < abs(ax) < _SMALL2
        or 0.0 < abs(ay) < _SMALL2
        or 0.0 < abs(bx) < _SMALL2
        or 0.0 < abs(by) < _SMALL2
    ):
        return 1 if det > 0 else -1
    px, py, a0, a1, b0, b1 = _integers(p[0], p[1], a[0], a[1], b[0], b[1])
    return _sign((px - a0) ** 2 + (py - a1) ** 2 - (px - b0) ** 2 - (py - b1) ** 2)


def circumcenter(a: ExactPoint, b: ExactPoint, c: ExactPoint) -> ExactPoint:
    """The exact circumcenter of a non-degenerate triangle with rational vertices.

    Raises
    ------
    ValueError
        If the three points are collinear.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> circumcenter((F(0), F(0)), (F(2), F(0)), (F(0), F(2)))
    (Fraction(1, 1), Fraction(1, 1))
    """
    ox, oy, d = _circumcenter_offset(b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1])
    return a[0] + ox / d, a[1] + oy / d


def _circumcenter_offset(bx: _R, by: _R, cx: _R, cy: _R) -> tuple[_R, _R, _R]:
    """``(X, Y, D)``: the circumcenter of ``0, b, c`` is ``(X / D, Y / D)``."""
    d = 2 * (bx * cy - by * cx)
    if d == 0:
        raise ValueError("circumcenter of collinear points does not exist")
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    return cy * b2 - by * c2, bx * c2 - cx * b2, d


def circumcenter_float(a: Point, b: Point, c: Point) -> Point:
    """The exact circumcenter of a non-degenerate float triangle, correctly rounded to
    floats (the same as ``float`` of :func:`circumcenter`'s coordinates, in integers).

    Raises
    ------
    ValueError
        If the three points are collinear.

    Examples
    --------
    >>> circumcenter_float((0.0, 0.0), (2.0, 0.0), (0.0, 0.2))
    (1.0, 0.1)
    """
    ax, ay, bx, by, cx, cy = _integers(a[0], a[1], b[0], b[1], c[0], c[1])
    den = max(v.as_integer_ratio()[1] for v in (a[0], a[1], b[0], b[1], c[0], c[1]))
    ox, oy, d = _circumcenter_offset(bx - ax, by - ay, cx - ax, cy - ay)
    return _quotient(ax * d + ox, d * den), _quotient(ay * d + oy, d * den)


def _quotient(num: int, den: int) -> float:
    """``num / den`` correctly rounded (Python's int division is), ``inf`` beyond range."""
    try:
        return num / den
    except OverflowError:
        return math.inf if (num > 0) == (den > 0) else -math.inf


def _tiny(*diffs: NDArray[np.float64], small: float) -> NDArray[np.bool_]:
    """Where some coordinate difference is nonzero but small enough for a product to
    underflow (the float filter's bound does not hold there)."""
    out = np.zeros(diffs[0].shape, dtype=bool)
    for d in diffs:
        a = np.abs(d)
        out |= (a > 0.0) & (a < small)
    return out


def _pt(xy: NDArray[np.float64], i: np.intp) -> Point:
    return float(xy[i, 0]), float(xy[i, 1])


def orient_signs(xy: NDArray[np.float64], a: Indices, b: Indices, c: Indices) -> NDArray[np.int8]:
    """:func:`orient` of the points ``xy[a[k]], xy[b[k]], xy[c[k]]`` for every ``k``: the
    same filter in numpy, the uncertain few decided one by one (exactly).

    Examples
    --------
    >>> xy = np.array([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (2.0, 0.0)])
    >>> orient_signs(xy, np.array([0, 0]), np.array([1, 1]), np.array([2, 3])).tolist()
    [1, 0]
    """
    A, B, C = xy[a], xy[b], xy[c]
    with np.errstate(all="ignore"):
        acx, bcy = A[:, 0] - C[:, 0], B[:, 1] - C[:, 1]
        acy, bcx = A[:, 1] - C[:, 1], B[:, 0] - C[:, 0]
        detl, detr = acx * bcy, acy * bcx
        det = detl - detr
        sure = np.abs(det) > _ORIENT_BOUND * (np.abs(detl) + np.abs(detr))
        sure &= ~_tiny(acx, bcy, acy, bcx, small=_SMALL2)
    out = np.where(sure, np.sign(det), 0).astype(np.int8)
    for k in np.flatnonzero(~sure).tolist():
        out[k] = orient(_pt(xy, a[k]), _pt(xy, b[k]), _pt(xy, c[k]))
    return out


def incircle_signs(
    xy: NDArray[np.float64], a: Indices, b: Indices, c: Indices, d: Indices
) -> NDArray[np.int8]:
    """:func:`incircle` of ``xy[a[k]], xy[b[k]], xy[c[k]], xy[d[k]]`` for every ``k``: the
    same filter in numpy, the uncertain few decided one by one (exactly).

    Examples
    --------
    >>> xy = np.array([(0.0, 0.0), (2.0, 0.0), (0.0, 2.0), (1.0, 1.0), (2.0, 2.0)])
    >>> z = np.zeros(2, dtype=np.intp)
    >>> incircle_signs(xy, z, z + 1, z + 2, np.array([3, 4])).tolist()
    [1, 0]
    """
    A, B, C, D = xy[a], xy[b], xy[c], xy[d]
    with np.errstate(all="ignore"):
        adx, ady = A[:, 0] - D[:, 0], A[:, 1] - D[:, 1]
        bdx, bdy = B[:, 0] - D[:, 0], B[:, 1] - D[:, 1]
        cdx, cdy = C[:, 0] - D[:, 0], C[:, 1] - D[:, 1]
        alift = adx * adx + ady * ady
        blift = bdx * bdx + bdy * bdy
        clift = cdx * cdx + cdy * cdy
        det = (
            alift * (bdx * cdy - cdx * bdy)
            + blift * (cdx * ady - adx * cdy)
            + clift * (adx * bdy - bdx * ady)
        )
        perm = (
            (np.abs(bdx * cdy) + np.abs(cdx * bdy)) * alift
            + (np.abs(cdx * ady) + np.abs(adx * cdy)) * blift
            + (np.abs(adx * bdy) + np.abs(bdx * ady)) * clift
        )
        sure = np.abs(det) > _INCIRCLE_BOUND * perm
        sure &= ~_tiny(adx, ady, bdx, bdy, cdx, cdy, small=_SMALL4)
    out = np.where(sure, np.sign(det), 0).astype(np.int8)
    for k in np.flatnonzero(~sure).tolist():
        out[k] = incircle(_pt(xy, a[k]), _pt(xy, b[k]), _pt(xy, c[k]), _pt(xy, d[k]))
    return out
