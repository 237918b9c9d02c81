"""The ground truth itself: Qhull certified and repaired by exact predicates, or the exact
incremental triangulation, against the rational brute force of :mod:`tests.test_truth`."""

from __future__ import annotations

import math

from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.world.delaunay import exact_delaunay
from distorder.world.landmarks import LandmarkError, Landmarks, validate

from .conftest import coord
from .test_truth import brute_delaunay as brute_force

near = st.tuples(coord, coord).flatmap(
    lambda p: st.sampled_from(
        [
            p,
            (math.nextafter(p[0], math.inf), p[1]),
            (p[0], math.nextafter(p[1], -math.inf)),
            (p[0] + 1e-13, p[1] - 1e-13),
        ]
    )
)


@given(st.lists(st.tuples(coord, coord), min_size=3, max_size=6), st.lists(near, max_size=3))
def test_exact_delaunay_is_the_empty_circle_triangulation(pts, extra):
    points = [(float(x), float(y)) for x, y in pts + extra]
    try:
        validate(Landmarks.from_points(points))
    except LandmarkError:
        assume(False)
    assert exact_delaunay(points).triangles == brute_force(points)
    assert exact_delaunay(points, qhull=False).triangles == brute_force(points)


def test_nearly_coincident_points_are_not_dropped():
    x = math.nextafter(100.0, 200.0)
    points = [(0.0, 0.0), (0.0, 3.0), (100.0, 1.0), (x, 1.0)]
    dt = exact_delaunay(points)
    assert {v for t in dt.triangles for v in t} == {0, 1, 2, 3}
    assert dt.triangles == brute_force(points)
