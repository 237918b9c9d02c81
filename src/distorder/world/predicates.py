"""Exact geometric predicates on float input.

Every float is a rational number, so every predicate here can be decided exactly. The
functions first evaluate in floating point with a forward error bound (Shewchuk's static
filters) and fall back to exact rational arithmetic only when the float answer could be
wrong. They return the sign of the underlying determinant: ``+1``, ``0`` or ``-1``.

These predicates serve the *world* side of the wall (validation, ground truth); the robot
and its strategies never see coordinates.

References
----------
J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
predicates", Discrete & Computational Geometry 18 (1997).
"""

from __future__ import annotations

from fractions import Fraction

Point = tuple[float, float]
ExactPoint = tuple[Fraction, Fraction]

_EPS = 2.0**-53
_ORIENT_BOUND = (3.0 + 16.0 * _EPS) * _EPS
_INCIRCLE_BOUND = (10.0 + 96.0 * _EPS) * _EPS
_DIST_BOUND = (8.0 + 64.0 * _EPS) * _EPS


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
    detl = (a[0] - c[0]) * (b[1] - c[1])
    detr = (a[1] - c[1]) * (b[0] - c[0])
    det = detl - detr
    if abs(det) > _ORIENT_BOUND * (abs(detl) + abs(detr)):
        return 1 if det > 0 else -1
    ax, ay = exact(a)
    bx, by = exact(b)
    cx, cy = exact(c)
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
    if abs(det) > _INCIRCLE_BOUND * perm:
        return 1 if det > 0 else -1
    return incircle_exact(exact(a), exact(b), exact(c), exact(d))


def incircle_exact(a: ExactPoint, b: ExactPoint, c: ExactPoint, d: ExactPoint) -> int:
    """:func:`incircle` on exact rational points."""
    adx, ady = a[0] - d[0], a[1] - d[1]
    bdx, bdy = b[0] - d[0], b[1] - d[1]
    cdx, cdy = c[0] - d[0], c[1] - d[1]
    det = (
        (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
        + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
        + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady)
    )
    return _sign(det)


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
    if abs(det) > _DIST_BOUND * (da + db):
        return 1 if det > 0 else -1
    px, py = exact(p)
    a0, a1 = exact(a)
    b0, b1 = exact(b)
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
    bx, by = b[0] - a[0], b[1] - a[1]
    cx, cy = c[0] - a[0], c[1] - a[1]
    d = 2 * (bx * cy - by * cx)
    if d == 0:
        raise ValueError("circumcenter of collinear points does not exist")
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    return a[0] + (cy * b2 - by * c2) / d, a[1] + (bx * c2 - cx * b2) / d
