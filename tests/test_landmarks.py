"""Landmark files, exact validation of general position, generation."""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from distorder.world.landmarks import (
    LandmarkError,
    Landmarks,
    default_landmarks,
    generate,
    load,
    parse_csv,
    parse_json,
    sample,
    validate,
)

from .conftest import grid


def brute_force_general_position(L: Landmarks) -> bool:
    """All triples and quadruples in exact rationals: the definition itself."""
    P = [tuple(map(Fraction, p)) for p in L.points()]
    n = len(P)
    if len(set(P)) < n:
        return False

    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    def d2(a, b):
        return (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2

    for a, b, c in itertools.combinations(range(n), 3):
        if orient(P[a], P[b], P[c]) == 0:
            return False
    for a in range(n):
        for b, c in itertools.combinations([i for i in range(n) if i != a], 2):
            if d2(P[a], P[b]) == d2(P[a], P[c]):
                return False
    for quad in itertools.combinations(range(n), 4):
        for a, b, c in itertools.combinations(quad, 3):
            (d,) = set(quad) - {a, b, c}
            ccw = orient(P[a], P[b], P[c])
            # cocircular: the 4th on circle(abc); empty: no other point strictly inside
            ux, uy = _circumcenter(P[a], P[b], P[c])
            r2 = d2((ux, uy), P[a])
            if (
                d2((ux, uy), P[d]) == r2
                and ccw != 0
                and all(d2((ux, uy), P[i]) >= r2 for i in range(n))
            ):
                return False
    return True


def _circumcenter(a, b, c):
    d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    ux = (
        (a[0] ** 2 + a[1] ** 2) * (b[1] - c[1])
        + (b[0] ** 2 + b[1] ** 2) * (c[1] - a[1])
        + (c[0] ** 2 + c[1] ** 2) * (a[1] - b[1])
    ) / d
    uy = (
        (a[0] ** 2 + a[1] ** 2) * (c[0] - b[0])
        + (b[0] ** 2 + b[1] ** 2) * (a[0] - c[0])
        + (c[0] ** 2 + c[1] ** 2) * (b[0] - a[0])
    ) / d
    return ux, uy


def valid(L: Landmarks) -> bool:
    try:
        validate(L)
        return True
    except LandmarkError:
        return False


@given(
    st.lists(
        st.tuples(grid.map(lambda v: v / 8), grid.map(lambda v: v / 8)), min_size=3, max_size=7
    )
)
def test_validator_agrees_with_brute_force_on_grids(pts):
    # small integer grids are full of collinear, cocircular and equidistant configurations
    L = Landmarks.from_points(pts)
    assert valid(L) == brute_force_general_position(L)


def test_constructed_degenerate_sets():
    cases = {
        "collinear": [(0, 0), (1, 1), (2, 2), (5, 0)],
        "cocircular on an empty circle": [(0, 0), (4, 0), (0, 2), (4, 2)],
        "equidistant": [(0, 0), (3, 4), (5, 0), (9, 7)],
        "share position": [(0, 0), (1, 0), (0, 0), (3, 3)],
    }
    for what, pts in cases.items():
        with pytest.raises(LandmarkError, match=what.split()[0]):
            validate(Landmarks.from_points(pts))


def test_cocircular_with_a_point_inside_is_fine():
    # four points on a circle with a fifth inside: the circle is not empty, no ambiguity
    pts = [(0.0, 0.0), (4.0, 0.0), (0.0, 2.0), (4.0, 2.0), (2.1, 1.03)]
    L = Landmarks.from_points(pts)
    assert valid(L) == brute_force_general_position(L)


def test_perturbed_degeneracies_are_exact():
    # 1e-12 away from degenerate: a tolerance would reject these, exact arithmetic does not
    ok = [(0.0, 0.0), (4.0, 0.0), (0.0, 2.0), (4.0, 2.0 + 1e-12), (1.3, 7.9)]
    assert valid(Landmarks.from_points(ok)) == brute_force_general_position(
        Landmarks.from_points(ok)
    )
    col = [(0.0, 0.0), (1.0, 1.0), (2.0, 2.0 + 1e-12), (5.0, 0.3)]
    assert valid(Landmarks.from_points(col))
    col_exact = [(0.1, 0.1), (0.2, 0.2), (0.30000000000000004, 0.30000000000000004), (5.0, 0.3)]
    assert not valid(Landmarks.from_points(col_exact))


def test_errors_name_the_culprits(tmp_path):
    bad = {
        "empty.csv": ("", "empty file"),
        "nohdr.csv": ("1,2\n3,4\n", "header"),
        "text.csv": ("x,y\n1,2\nfoo,3\n4,5\n", "'foo' is not a number"),
        "inf.csv": ("x,y\n1,2\ninf,3\n4,5\n", "not finite"),
        "nan.json": (
            '{"landmarks": [{"x": 1, "y": 2}, {"x": NaN, "y": 0}, {"x": 3, "y": 1}]}',
            "not finite",
        ),
        "dup.csv": ("label,x,y\na,0,0\nb,1,0\na,0,1\n", "duplicate label 'a'"),
        "two.csv": ("x,y\n0,0\n1,0\n", "at least 3"),
        "short.csv": ("x,y\n0,0\n1\n", "expected 2 fields"),
        "bad.json": ("{not json", "malformed JSON"),
        "shape.json": ('{"points": []}', "'landmarks'"),
    }
    for name, (text, msg) in bad.items():
        p = tmp_path / name
        p.write_text(text)
        with pytest.raises(LandmarkError) as e:
            load(p)
        assert msg in str(e.value), (name, str(e.value))
        assert "\n" not in str(e.value)
        assert name in str(e.value)


def test_round_trip_csv_and_json(tmp_path):
    L = generate(30, seed=5)
    for suffix in (".csv", ".json"):
        p = tmp_path / f"l{suffix}"
        L.save(p)
        assert load(p) == L
    assert parse_csv("name,y,x\np,1,2\nq,3,1\nr,0,0\n").labels == ("p", "q", "r")
    assert parse_csv("y,x\n1,2\n3,1\n0,0\n")["l1"] == (2.0, 1.0)
    doc = json.loads(L.to_json())
    assert parse_json(json.dumps(doc)) == L


@pytest.mark.parametrize("layout", ["uniform", "clustered", "circle"])
def test_generator_layouts(layout):
    a = generate(60, seed=11, layout=layout)
    b = generate(60, seed=11, layout=layout)
    assert a == b and len(a) == 60 and valid(a)
    if layout == "circle":
        from scipy.spatial import ConvexHull

        assert len(ConvexHull(a.xy).vertices) == 60  # convex position


def test_validation_scales_to_thousands():
    # quadratic float work with exact checks of near-degenerate candidates only
    L = generate(2000, seed=1)
    assert valid(L)
    for planted, what in (
        ([(10.0, 10.0), (20.0, 20.0), (40.0, 40.0)], "collinear"),
        ([(50.0, 50.0), (53.0, 54.0), (55.0, 50.0)], "equidistant"),
        # a tiny rectangle: its circle is empty of the other landmarks
        ([(10.0, 10.0), (10.25, 10.0), (10.0, 10.125), (10.25, 10.125)], "cocircular"),
    ):
        pts = L.xy.copy()
        pts[-len(planted) :] = planted
        with pytest.raises(LandmarkError, match=what):
            validate(Landmarks(L.labels, pts))


def test_default_landmarks_are_valid():
    L = default_landmarks()
    assert len(L) == 12 and valid(L) and brute_force_general_position(L)
    assert isinstance(L.xy, np.ndarray) and not L.xy.flags.writeable


def test_shipped_sample_is_a_real_world_set_in_general_position():
    L = sample("european-capitals")
    assert len(L) == 49 and L["Reykjavik"] == (-21.94, 64.15)
    assert load("sample:european-capitals") == L
    with pytest.raises(LandmarkError, match="unknown sample 'atlantis'"):
        sample("atlantis")
