"""Exact predicates against brute-force rational arithmetic."""

from __future__ import annotations

from fractions import Fraction as F

from hypothesis import given
from hypothesis import strategies as st

from distorder.world.predicates import circumcenter, compare_distance, exact, incircle, orient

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


pt = st.tuples(coord, coord)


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
    if orient_ref(a, b, c) == 0:
        return
    o = circumcenter(exact(a), exact(b), exact(c))
    d = [(o[0] - p[0]) ** 2 + (o[1] - p[1]) ** 2 for p in (exact(a), exact(b), exact(c))]
    assert d[0] == d[1] == d[2]
