"""Test helpers: hypothesis profiles, landmark-set strategies, an independent exact sensor."""

from __future__ import annotations

import os
from fractions import Fraction

from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st

from distorder.robot.sensor import Reading
from distorder.world.landmarks import LandmarkError, Landmarks, validate

settings.register_profile(
    "default",
    deadline=None,
    max_examples=40,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=bool(os.environ.get("CI")),  # CI draws the same examples every run
)
settings.register_profile(
    "thorough", deadline=None, max_examples=400, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("DISTORDER_HYPOTHESIS", "default"))

# full-precision floats; magnitudes below 1e-6 (other than 0) would only make the exact
# integer frame huge (they are covered by dedicated tests)
coord = st.floats(
    min_value=-100.0, max_value=100.0, allow_nan=False, allow_infinity=False, allow_subnormal=False
).filter(lambda v: v == 0.0 or abs(v) >= 1e-6)
grid = st.integers(min_value=-40, max_value=40).map(float)


def general_position(points: list[tuple[float, float]]) -> Landmarks | None:
    L = Landmarks.from_points(points)
    try:
        validate(L)
    except LandmarkError:
        return None
    return L


@st.composite
def landmark_sets(
    draw: st.DrawFn, min_n: int = 3, max_n: int = 8, values: st.SearchStrategy[float] = coord
) -> Landmarks:
    pts = draw(st.lists(st.tuples(values, values), min_size=min_n, max_size=max_n, unique=True))
    L = general_position(pts)
    assume(L is not None)
    assert L is not None
    return L


_small = st.integers(min_value=-30, max_value=30)
_MIRRORS = (
    lambda p: (-p[0], p[1]),  # across x = 0
    lambda p: (p[0], -p[1]),  # across y = 0
    lambda p: (p[1], p[0]),  # across y = x
)


@st.composite
def mirrored_sets(draw: st.DrawFn, max_pairs: int = 5, max_right: int = 2) -> Landmarks:
    """Small-integer sets in general position (exact validation) with the ties that random
    sets almost never have: pairs of landmarks mirrored across one line (with any two such
    pairs ``A, B, x, y`` an isosceles trapezoid, cocircular, allowed when the circle holds a
    landmark: the bisectors of ``AB`` and ``xy`` coincide, so ``x`` and ``y`` are tied all
    along that of ``AB``), and right angles (``D``, ``D + (p, q)``, ``D + k(-q, p)``: the
    center of their circle is a midpoint), beside a few landmarks anywhere."""
    mirror = draw(st.sampled_from(_MIRRORS))
    half = draw(st.lists(st.tuples(_small, _small), min_size=1, max_size=max_pairs))
    pts = [q for p in half for q in (p, mirror(p))]
    for _ in range(draw(st.integers(0, max_right))):
        (dx, dy), (p, q) = draw(st.tuples(_small, _small)), draw(st.tuples(_small, _small))
        k = draw(st.sampled_from((1, 2, -1, -2)))
        pts += [(dx, dy), (dx + p, dy + q), (dx - k * q, dy + k * p)]
    pts += draw(st.lists(st.tuples(_small, _small), max_size=3))
    pts = list(dict.fromkeys(pts))
    assume(len(pts) >= 3)
    L = general_position([(float(x), float(y)) for x, y in pts])
    assume(L is not None)
    assert L is not None
    return L


_start = st.floats(-150, 150, allow_nan=False, allow_subnormal=False).filter(
    lambda v: v == 0.0 or abs(v) >= 1e-6
)
points = st.tuples(_start, _start)


def true_reading(
    landmarks: Landmarks, p: tuple[Fraction, Fraction], labels: list[str] | None = None
) -> Reading:
    """The reading at ``p`` by brute force over exact rationals, independent of the engines."""
    labs = list(landmarks.labels if labels is None else labels)
    px, py = Fraction(p[0]), Fraction(p[1])
    d = {}
    for lab in labs:
        x, y = landmarks[lab]
        d[lab] = (px - Fraction(x)) ** 2 + (py - Fraction(y)) ** 2
    order = sorted(labs, key=lambda lab: (d[lab], landmarks.index(lab)))
    ties = {i for i in range(1, len(order)) if d[order[i - 1]] == d[order[i]]}
    return Reading(order, ties)


def exact_circumcenter(landmarks: Landmarks, a: str, b: str, c: str) -> tuple[Fraction, Fraction]:
    (ax, ay), (bx, by), (cx, cy) = (tuple(map(Fraction, landmarks[x])) for x in (a, b, c))
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    ux = (
        (ax**2 + ay**2) * (by - cy) + (bx**2 + by**2) * (cy - ay) + (cx**2 + cy**2) * (ay - by)
    ) / d
    uy = (
        (ax**2 + ay**2) * (cx - bx) + (bx**2 + by**2) * (ax - cx) + (cx**2 + cy**2) * (bx - ax)
    ) / d
    return ux, uy
