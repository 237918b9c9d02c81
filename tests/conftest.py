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
