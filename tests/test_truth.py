"""The ground truth against an independent one: exact rational brute force.

A triangle of a point set in general position is Delaunay if and only if no other point lies
in its circumcircle (the empty-circle property; Delaunay 1934). Over all triples, with
Python's ``Fraction`` (every float is a rational), that is a truth that shares no code with
:mod:`distorder.world.predicates` or :mod:`distorder.world.delaunay`. General position (no two
points equal, no three collinear, no four cocircular) is decided by the same brute force.
"""

from __future__ import annotations

import functools
import itertools
import math
import random
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from distorder.world.delaunay import _repair, exact_delaunay, exact_hull
from distorder.world.landmarks import Landmarks
from distorder.world.verify import mst_length, path_lower_bound, true_triangles

from .test_predicates import wpt

Q = tuple[Fraction, Fraction]


def rational(points: list[tuple[float, float]]) -> list[Q]:
    return [(Fraction(x), Fraction(y)) for x, y in points]


def area2(a: Q, b: Q, c: Q) -> Fraction:
    """Twice the signed area of ``abc`` (positive: counter-clockwise)."""
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def lifted(a: Q, b: Q, c: Q, d: Q) -> Fraction:
    """The in-circle determinant: positive when ``d`` is inside the circle of ccw ``abc``."""
    m = [(p[0] - d[0], p[1] - d[1], (p[0] - d[0]) ** 2 + (p[1] - d[1]) ** 2) for p in (a, b, c)]
    (a1, a2, a3), (b1, b2, b3), (c1, c2, c3) = m
    return a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1)


def in_general_position(points: list[tuple[float, float]]) -> bool:
    P = rational(points)
    if len(set(P)) < len(P):
        return False
    if any(area2(a, b, c) == 0 for a, b, c in itertools.combinations(P, 3)):
        return False
    return not any(lifted(a, b, c, d) == 0 for a, b, c, d in itertools.combinations(P, 4))


def brute_delaunay(points: list[tuple[float, float]]) -> tuple[tuple[int, int, int], ...]:
    """Every triple whose circumcircle holds no other point strictly inside or on it."""
    P = rational(points)
    out = []
    for i, j, k in itertools.combinations(range(len(P)), 3):
        s = area2(P[i], P[j], P[k])
        if s == 0:
            continue
        if all(s * lifted(P[i], P[j], P[k], P[m]) < 0 for m in range(len(P)) if m not in (i, j, k)):
            out.append((i, j, k))
    return tuple(out)


def brute_hull(points: list[tuple[float, float]]) -> set[int]:
    """The points that are vertices of the convex hull: some line through them has every
    other point strictly on one side (tested over all pairs)."""
    P = rational(points)
    out = set()
    for i, j in itertools.permutations(range(len(P)), 2):
        if all(area2(P[i], P[j], P[k]) > 0 for k in range(len(P)) if k not in (i, j)):
            out.update((i, j))
    return out


def both_routes(points: list[tuple[float, float]]) -> list[tuple[tuple[int, int, int], ...]]:
    return [exact_delaunay(points).triangles, exact_delaunay(points, qhull=False).triangles]


# -- the examples of issue 10 ------------------------------------------------------------------
DROPPED_HULL_TRIANGLE = [
    (0.8005107269995173, 0.8796893900186789),
    (0.8492727222467366, 0.9915715520290967),
    (0.6542247412578597, 0.5440429039874254),
    (0.4802039303008676, 0.3011445000459163),
]
QHULL_ERROR = [
    (0.01522859755515655, 1.3230124850480929),
    (0.8101297370066334, 0.2517929729037512),
    (0.5427386856169156, 0.6121327653704103),
    (0.6163644217929027, 0.5129137288470366),
]
FAR_POINT = [(0.1, 0.2), (0.9, 0.15), (0.55, 0.8), (0.3, 0.6), (0.75, 0.45), (0.2, 0.95)] + [
    (1e15, 3e14)
]
HUGE = [(0.0, 0.0), (3e300, 1e300), (1e300, 3e300), (2.5e300, 2.6e300)]


@pytest.mark.parametrize("points", [DROPPED_HULL_TRIANGLE, QHULL_ERROR, FAR_POINT, HUGE])
def test_issue_examples(points):
    assert in_general_position(points)
    truth = brute_delaunay(points)
    assert both_routes(points) == [truth, truth]


def test_a_hull_triangle_qhull_drops_is_restored():
    dt = exact_delaunay(DROPPED_HULL_TRIANGLE)
    assert (0, 1, 2) in dt.triangles  # l1 l2 l3
    assert dt.truth.startswith("exact (")


def test_a_qhull_error_falls_back_to_the_exact_route():
    dt = exact_delaunay(QHULL_ERROR)
    assert "incremental" in dt.truth
    assert dt.triangles == brute_delaunay(QHULL_ERROR)


# -- larger sets --------------------------------------------------------------------------------
@pytest.mark.slow
@given(st.integers(10, 12), st.integers(0, 2**32 - 1))
def test_exact_delaunay_on_sets_larger_than_nine_points(n, seed):
    rng = random.Random(seed)
    points = [(rng.uniform(-50, 50), rng.uniform(-50, 50)) for _ in range(n)]
    assume(in_general_position(points))
    truth = brute_delaunay(points)
    assert both_routes(points) == [truth, truth]


# -- near-degenerate families ---------------------------------------------------------------
# lattice points on the circle x^2 + y^2 = 25^2 (exactly cocircular)
CIRCLE = sorted(
    {
        (float(sx * x), float(sy * y))
        for a, b in ((0, 25), (7, 24), (15, 20))
        for x, y in ((a, b), (b, a))
        for sx in (1, -1)
        for sy in (1, -1)
    }
)
tiny = st.sampled_from([1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15])
unit = st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False)


@st.composite
def circle_one_moved(draw: st.DrawFn) -> list[tuple[float, float]]:
    pts = draw(st.lists(st.sampled_from(CIRCLE), min_size=4, max_size=7, unique=True))
    k = draw(st.integers(0, len(pts) - 1))
    eps, ux, uy = draw(tiny), draw(unit), draw(unit)
    pts[k] = (pts[k][0] * (1 + eps * ux), pts[k][1] * (1 + eps * uy))
    return pts


@st.composite
def lattice_circles(draw: st.DrawFn) -> list[tuple[float, float]]:
    on = draw(st.lists(st.sampled_from(CIRCLE), min_size=2, max_size=4, unique=True))
    grid = st.tuples(st.integers(-30, 30), st.integers(-30, 30)).map(
        lambda p: (float(p[0]), float(p[1]))
    )
    return on + draw(st.lists(grid, min_size=1, max_size=4))


@st.composite
def near_collinear(draw: st.DrawFn) -> list[tuple[float, float]]:
    slope, icpt = draw(unit), draw(unit)
    xs = draw(st.lists(st.floats(-10, 10, allow_nan=False), min_size=4, max_size=7, unique=True))
    out = []
    for x in xs:
        eps, u = draw(tiny), draw(unit)
        out.append((x, (slope * x + icpt) * (1 + eps * u) + eps * u))
    return out + draw(st.lists(st.tuples(unit, unit), max_size=1))


@st.composite
def jittered_grid(draw: st.DrawFn) -> list[tuple[float, float]]:
    k = draw(st.integers(2, 3))
    eps = draw(tiny)
    cells = [(float(i), float(j)) for i in range(k) for j in range(k)]
    cells = draw(st.lists(st.sampled_from(cells), min_size=4, max_size=8, unique=True))
    return [(x + eps * draw(unit), y + eps * draw(unit)) for x, y in cells]


plain = st.lists(st.tuples(unit, unit), min_size=4, max_size=7, unique=True)


@st.composite
def offset(draw: st.DrawFn) -> list[tuple[float, float]]:
    d = draw(st.sampled_from([1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15]))
    ox, oy = d * draw(unit), d * draw(unit)
    return [(ox + x, oy + y) for x, y in draw(plain)]


@st.composite
def spread(draw: st.DrawFn) -> list[tuple[float, float]]:
    s = 10.0 ** -draw(st.integers(9, 200))
    return [(s * x, s * y) for x, y in draw(plain)]


@st.composite
def mixed_magnitudes(draw: st.DrawFn) -> list[tuple[float, float]]:
    mag = st.integers(-200, 200).map(lambda e: 10.0**e)
    return [
        (draw(unit) * draw(mag), draw(unit) * draw(mag)) for _ in range(draw(st.integers(4, 7)))
    ]


@st.composite
def near_equidistant(draw: st.DrawFn) -> list[tuple[float, float]]:
    a = (draw(unit), draw(unit))
    r, t1, t2, eps = draw(unit) + 2.0, draw(unit) * 3, draw(unit) * 3, draw(tiny)
    b = (a[0] + r * math.cos(t1), a[1] + r * math.sin(t1))
    c = (a[0] + r * (1 + eps) * math.cos(t2), a[1] + r * (1 + eps) * math.sin(t2))
    return [a, b, c] + draw(st.lists(st.tuples(unit, unit), min_size=1, max_size=4))


FAMILIES = {
    "circle, one moved": circle_one_moved(),
    "lattice circles": lattice_circles(),
    "near-collinear": near_collinear(),
    "jittered grid": jittered_grid(),
    "offset": offset(),
    "spread": spread(),
    "mixed magnitudes": mixed_magnitudes(),
    "near-equidistant": near_equidistant(),
}


@pytest.mark.parametrize("family", sorted(FAMILIES))
@settings(
    deadline=None,  # sets on a circle are often degenerate: assume() rightly drops many
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(data=st.data())
def test_near_degenerate_sets_against_the_brute_force(family, data):
    points = data.draw(FAMILIES[family])
    assume(in_general_position(points))
    truth = brute_delaunay(points)
    assert both_routes(points) == [truth, truth]
    assert set(exact_hull(points)) == brute_hull(points)


@given(st.one_of(*FAMILIES.values()))
def test_true_triangles_are_the_brute_force_by_label(points):
    assume(in_general_position(points))
    L = Landmarks.from_points(points)
    by_label = sorted(tuple(sorted(L.labels[i] for i in t)) for t in brute_delaunay(points))
    assert true_triangles(L) == by_label


def test_cocircular_quadruple_is_reported_by_both_routes():
    points = [CIRCLE[0], CIRCLE[3], CIRCLE[6], CIRCLE[9], (40.0, 3.0)]
    for dt in (exact_delaunay(points), exact_delaunay(points, qhull=False)):
        assert dt.degenerate is not None
        assert all(x < 4 for x in dt.degenerate)


def test_collinear_input_is_refused():
    with pytest.raises(ValueError, match="collinear"):
        exact_delaunay([(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)], qhull=False)
    with pytest.raises(ValueError, match="coincide"):
        exact_delaunay([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 0.0)])


@given(st.lists(wpt, min_size=3, max_size=8, unique=True))
def test_exact_hull_at_every_magnitude(points):
    P = rational(points)
    assume(len(set(P)) == len(P))
    assume(all(area2(a, b, c) != 0 for a, b, c in itertools.combinations(P, 3)))
    hull = exact_hull(points)
    assert set(hull) == brute_hull(points)
    assert all(area2(P[hull[k - 2]], P[hull[k - 1]], P[hull[k]]) > 0 for k in range(len(hull)))


# -- the exact repair of a wrong first guess ------------------------------------------------
general_sets = st.lists(st.tuples(unit, unit), min_size=5, max_size=9, unique=True).filter(
    in_general_position
)


def fan(points: list[tuple[float, float]]) -> list[tuple[int, int, int]]:
    """A triangulation that is seldom Delaunay and seldom convex at its boundary: the fan
    from the lowest point over the others in exact angular order (a star polygon)."""
    P = rational(points)
    low = min(range(len(P)), key=lambda i: (P[i][1], P[i][0]))
    rest = [i for i in range(len(P)) if i != low]
    rest.sort(key=functools.cmp_to_key(lambda i, j: -1 if area2(P[low], P[i], P[j]) > 0 else 1))
    return [(low, i, j) for i, j in itertools.pairwise(rest)]


@pytest.mark.slow
@given(general_sets)
def test_a_fan_is_made_convex_and_flipped_to_the_delaunay_triangulation(points):
    mesh = _repair(points, np.array(fan(points)))
    assert not isinstance(mesh, str), mesh
    assert mesh.result("Qhull repaired").triangles == brute_delaunay(points)


@pytest.mark.slow
@given(general_sets, st.integers(3, 8))
def test_points_a_guess_leaves_out_are_inserted(points, m):
    m = min(m, len(points) - 1)
    mesh = _repair(points, np.array(brute_delaunay(points[:m])))
    assert not isinstance(mesh, str), mesh
    dt = mesh.result("Qhull repaired")
    assert dt.triangles == brute_delaunay(points)
    assert dt.inserted == len(points) - m


@pytest.mark.slow
@given(general_sets, st.data())
def test_a_guess_with_a_triangle_missing_is_repaired_or_refused(points, data):
    truth = brute_delaunay(points)
    k = data.draw(st.integers(0, len(truth) - 1))
    got = _repair(points, np.array(truth[:k] + truth[k + 1 :]))
    inner = all(
        any(set(e) <= set(t) for t in truth if t != truth[k])
        for e in itertools.combinations(truth[k], 2)
    )
    if inner:  # a hole: the boundary is two cycles
        assert isinstance(got, str) and "rejected" in got
    elif isinstance(got, str):  # the boundary would pass twice through a hull vertex
        assert "twice" in got
    else:
        assert got.result("Qhull repaired").triangles == truth


# -- the path's lower bound -----------------------------------------------------------------
def prim(xy: np.ndarray) -> float:
    """A minimum spanning tree over all pairs (Prim), the independent yardstick."""
    n = len(xy)
    best = np.full(n, np.inf)
    best[0] = 0.0
    done = np.zeros(n, dtype=bool)
    total = 0.0
    for _ in range(n):
        i = int(np.argmin(np.where(done, np.inf, best)))
        done[i] = True
        total += best[i]
        best = np.minimum(best, np.hypot(*(xy - xy[i]).T))
    return total


@given(st.integers(2, 60), st.integers(0, 2**32 - 1))
def test_mst_over_delaunay_edges_is_the_mst_over_all_pairs(n, seed):
    xy = np.random.default_rng(seed).uniform(0, 100, (n, 2))
    assert mst_length(xy) == pytest.approx(prim(xy), rel=1e-12)


def test_mst_of_collinear_and_coincident_points():
    xy = np.array([(0.0, 0.0), (1.0, 1.0), (3.0, 3.0), (3.0, 3.0), (2.0, 2.0)])
    assert mst_length(xy) == pytest.approx(3 * math.sqrt(2))
    assert mst_length(np.array([(1.0, 2.0), (1.0, 2.0)])) == 0.0


def test_mst_of_many_points_and_one_far_beyond_the_others():
    """Qhull leaves points out of a set spanning 300 orders of magnitude, and the
    near-neighbour graph taken instead reports a neighbour at an infinite float distance
    as the index past the end (it crashed the summary after a whole run once)."""
    xy = np.vstack([np.random.default_rng(1).uniform(0, 100, (2100, 2)), [(1e300, 1e300)]])
    assert mst_length(xy) == pytest.approx(prim(xy), rel=1e-9)


def test_path_lower_bound_is_the_mst_of_the_circumcenters():
    rng = np.random.default_rng(4)
    L = Landmarks.from_points(rng.uniform(0, 100, (40, 2)).tolist())
    tris = true_triangles(L)
    centres = []
    for t in tris:
        (ax, ay), (bx, by), (cx, cy) = (rational([L[x]])[0] for x in t)
        d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
        s = (ax**2 + ay**2, bx**2 + by**2, cx**2 + cy**2)
        ux = (s[0] * (by - cy) + s[1] * (cy - ay) + s[2] * (ay - by)) / d
        uy = (s[0] * (cx - bx) + s[1] * (ax - cx) + s[2] * (bx - ax)) / d
        centres.append((float(ux), float(uy)))
    assert path_lower_bound(L, tris) == pytest.approx(prim(np.array(centres)), rel=1e-12)


# -- many sets: 0 wrong, 0 crashes ------------------------------------------------------------
def random_sets(count: int, seed: int) -> list[list[tuple[float, float]]]:
    """Uniform sets of 4-12 points and, as many, near-degenerate ones (a lattice circle
    with one point moved, a jittered grid, a near-collinear set, each at a random scale
    and offset)."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        n = rng.randint(4, 12)
        out.append([(rng.random(), rng.random()) for _ in range(n)])
        kind, eps = rng.randrange(3), 10.0 ** -rng.randint(9, 15)
        scale = 10.0 ** rng.randint(-200, 15)
        off = scale * 10.0 ** rng.randint(0, 6) * rng.random() * rng.randint(0, 1)
        if kind == 0:
            pts = rng.sample(CIRCLE, rng.randint(4, 8))
            k = rng.randrange(len(pts))
            pts[k] = (pts[k][0] * (1 + eps), pts[k][1] * (1 - eps))
        elif kind == 1:
            pts = [
                (i + eps * rng.random(), j + eps * rng.random()) for i in range(3) for j in range(3)
            ]
        else:
            pts = [(x, 0.5 * x + eps * rng.random()) for x in rng.sample(range(20), 6)]
            pts.append((rng.random(), rng.random()))
        out.append([(off + scale * x, off + scale * y) for x, y in pts])
    return out


def count_wrong(sets: list[list[tuple[float, float]]]) -> dict[str, int]:
    counts = {"sets": 0, "general position": 0, "wrong": 0, "crashes": 0}
    for points in sets:
        counts["sets"] += 1
        if not in_general_position(points):
            continue
        counts["general position"] += 1
        truth = brute_delaunay(points)
        try:
            got = both_routes(points)
        except Exception:  # noqa: BLE001 - counted, then reported by the assertion
            counts["crashes"] += 1
            continue
        counts["wrong"] += got != [truth, truth]
    return counts


@pytest.mark.slow
def test_many_random_and_near_degenerate_sets():
    counts = count_wrong(random_sets(1000, seed=10))
    print(counts)
    assert counts["wrong"] == counts["crashes"] == 0
    assert counts["general position"] > 1000
