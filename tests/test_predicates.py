"""Exact predicates against brute-force rational arithmetic."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.world.predicates import (
    circumcenter,
    circumcenter_float,
    compare_distance,
    exact,
    incircle,
    incircle_signs,
    orient,
    orient_signs,
)

from .conftest import coord


def sign(v: F) -> int:
    return (v > 0) - (v < 0)


def orient_ref(a, b, c) -> int:
    (ax, ay), (bx, by), (cx, cy) = (exact(p) for p in (a, b, c))
    return sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def incircle_ref(a, b, c, d) -> int:
    rows = []
    for p in (a, b, c):
        x, y = exact(p)
        dx, dy = exact(d)
        rows.append((x - dx, y - dy, (x - dx) ** 2 + (y - dy) ** 2))
    (a1, a2, a3), (b1, b2, b3), (c1, c2, c3) = rows
    det = a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1)
    return sign(det)


# every magnitude: huge (products overflow), tiny and subnormal (products underflow), mixed
wide = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300),
    st.integers(-320, 300).flatmap(
        lambda e: st.floats(-9.0, 9.0, allow_nan=False).map(lambda m: m * 10.0**e)
    ),
)
wpt = st.tuples(wide, wide)
# full-precision moderate floats, and every magnitude
pt = st.one_of(st.tuples(coord, coord), wpt)


@given(pt, pt, pt)
def test_orient_matches_rational(a, b, c):
    assert orient(a, b, c) == orient_ref(a, b, c)


@given(pt, pt, pt, pt)
def test_incircle_matches_rational(a, b, c, d):
    assert incircle(a, b, c, d) == incircle_ref(a, b, c, d)


@given(pt, pt, pt)
def test_compare_distance_matches_rational(p, a, b):
    px, py = exact(p)
    ref = sign(
        (px - exact(a)[0]) ** 2
        + (py - exact(a)[1]) ** 2
        - (px - exact(b)[0]) ** 2
        - (py - exact(b)[1]) ** 2
    )
    assert compare_distance(p, a, b) == ref


def test_near_degenerate_orientation_is_exact():
    # nearly collinear triples along y = x, nudged by a few ulps: float evaluation is
    # unreliable here, the filtered predicate must still agree with rational arithmetic
    a = (0.1, 0.1)
    for k in range(2, 60):
        b = (0.1 * k, 0.1 * k)
        for ulps in range(-3, 4):
            c = (0.3 * k, 0.3 * k + ulps * 2**-52 * 0.3 * k)
            assert orient(a, b, c) == orient_ref(a, b, c)
    assert orient((0.0, 0.0), (1.0, 1.0), (3.0, 3.0)) == 0


def test_cocircular_incircle_is_zero_and_perturbation_is_seen():
    a, b, c, d = (0.0, 0.0), (4.0, 0.0), (0.0, 2.0), (4.0, 2.0)
    assert incircle(a, b, c, d) == 0
    for eps in (1e-12, 1e-14, 2.0**-50):
        assert incircle(a, b, c, (4.0, 2.0 + eps)) == incircle_ref(a, b, c, (4.0, 2.0 + eps)) == -1
        assert incircle(a, b, c, (4.0, 2.0 - eps)) == incircle_ref(a, b, c, (4.0, 2.0 - eps)) == 1


@given(pt, pt, pt)
def test_circumcenter_is_equidistant(a, b, c):
    assume(orient_ref(a, b, c) != 0)
    o = circumcenter(exact(a), exact(b), exact(c))
    d = [(o[0] - p[0]) ** 2 + (o[1] - p[1]) ** 2 for p in (exact(a), exact(b), exact(c))]
    assert d[0] == d[1] == d[2]


def test_filters_do_not_decide_on_underflowed_products():
    # differences near 1e-160 square to about 1e-320 (subnormal): the float determinant's
    # rounding is absolute there, so only the exact evaluation may decide
    for s in (1e-160, 1e-200, 1e-300, 5e-324):
        for k in range(1, 40):
            a, b = (0.0, 0.0), (3.0 * s, 1.0 * s)
            c = (6.0 * s, (2.0 + k * 1e-15) * s)
            assert orient(a, b, c) == orient_ref(a, b, c)
            d = (s * k / 7, s * (1 + k / 11))
            assert incircle(a, b, c, d) == incircle_ref(a, b, c, d)
    big = (3e300, 1e300), (1e300, 3e300)
    assert compare_distance((0.0, 0.0), *big) == 0  # overflow to inf never decides
    assert orient((0.0, 0.0), (3e300, 1e300), (6e300, 2e300)) == 0


@given(st.lists(st.tuples(wpt, wpt, wpt, wpt), min_size=1, max_size=20))
def test_vectorised_signs_match_the_scalar_predicates(quads):
    pts = [p for q in quads for p in q]
    xy = np.array(pts, dtype=np.float64)
    idx = np.arange(len(pts)).reshape(-1, 4)
    a, b, c, d = idx[:, 0], idx[:, 1], idx[:, 2], idx[:, 3]
    assert orient_signs(xy, a, b, c).tolist() == [orient_ref(*q[:3]) for q in quads]
    assert incircle_signs(xy, a, b, c, d).tolist() == [incircle_ref(*q) for q in quads]


@given(wpt, wpt, wpt)
def test_circumcenter_float_is_the_rounded_exact_circumcenter(a, b, c):
    assume(orient_ref(a, b, c) != 0)
    o = circumcenter(exact(a), exact(b), exact(c))
    got = circumcenter_float(a, b, c)
    for exact_coord, rounded in zip(o, got, strict=True):
        try:
            assert float(exact_coord) == rounded
        except OverflowError:
            assert abs(rounded) == float("inf")
