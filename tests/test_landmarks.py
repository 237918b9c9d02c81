"""Landmark files, exact validation of general position, generation."""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.world.landmarks import (
    LandmarkError,
    Landmarks,
    Violation,
    default_landmarks,
    find_collinear,
    find_equidistant,
    find_shared_position,
    generate,
    load,
    parse_csv,
    parse_json,
    sample,
    validate,
    violation,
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
    # a spreadsheet's export: empty fields after the last column are no data
    sheet = parse_csv("label,x,y,,\na,0,0,,\nb,1,0,\nc,0,1\n")
    assert sheet.labels == ("a", "b", "c") and sheet["b"] == (1.0, 0.0)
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


# -- general position at every magnitude, against the brute force over Fractions ----------------
def lattice_circle(r: int) -> list[tuple[int, int]]:
    """Every integer point on the circle of radius ``r`` about the origin."""
    return [(x, y) for x in range(-r, r + 1) for y in range(-r, r + 1) if x * x + y * y == r * r]


CIRCLES = {r: lattice_circle(r) for r in (5, 25, 65, 85)}
TINY = [10.0**-k for k in range(9, 16)]  # the moves of 1e-9 .. 1e-15
small_int = st.integers(-6, 6)


@st.composite
def placed(draw, pts: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The points scaled (spreads 1e-9 .. 1e-200, powers of two, up to 1e200) and offset
    (1e9 .. 1e15): float arithmetic, so rounding may make or break a degeneracy."""
    scale = draw(
        st.sampled_from([1.0])
        | st.builds(lambda k: 10.0**-k, st.integers(9, 200))
        | st.builds(lambda k: 2.0**k, st.integers(-600, 600))
        | st.builds(lambda k: 10.0**k, st.integers(1, 200))
    )
    offset = draw(
        st.sampled_from([0.0])
        | st.builds(lambda k, s: s * 10.0**k, st.integers(9, 15), st.sampled_from([-1, 1]))
    )
    return [(x * scale + offset, y * scale + offset * 0.5) for x, y in pts]


@st.composite
def moved(draw, pts: list[tuple[float, float]], size: float) -> list[tuple[float, float]]:
    """One point (maybe) moved by 1e-9 .. 1e-15 of ``size`` in x or y."""
    if not draw(st.booleans()):
        return pts
    k = draw(st.integers(0, len(pts) - 1))
    d = draw(st.sampled_from(TINY)) * size * draw(st.sampled_from([-1, 1]))
    x, y = pts[k]
    out = list(pts)
    out[k] = (x + d, y) if draw(st.booleans()) else (x, y + d)
    return out


@st.composite
def on_circles(draw) -> list[tuple[float, float]]:
    r = draw(st.sampled_from(sorted(CIRCLES)))
    pts = draw(st.lists(st.sampled_from(CIRCLES[r]), min_size=3, max_size=5, unique=True))
    pts += draw(st.lists(st.tuples(small_int, small_int), max_size=2))
    return draw(moved([(float(x), float(y)) for x, y in pts], r))


@st.composite
def near_collinear(draw) -> list[tuple[float, float]]:
    p = draw(st.tuples(small_int, small_int))
    v = draw(st.tuples(st.integers(-3, 3), st.integers(1, 3)))
    ts = draw(st.lists(st.integers(-4, 4), min_size=3, max_size=5, unique=True))
    pts = [(p[0] + t * v[0], p[1] + t * v[1]) for t in ts]
    pts += draw(st.lists(st.tuples(small_int, small_int), max_size=2))
    return draw(moved([(float(x), float(y)) for x, y in pts], 4.0))


@st.composite
def jittered_grid(draw) -> list[tuple[float, float]]:
    cells = draw(
        st.lists(
            st.tuples(st.integers(0, 3), st.integers(0, 3)), min_size=4, max_size=7, unique=True
        )
    )
    jitter = st.sampled_from([0.0, 0.0, *TINY, 2.0**-52, -(2.0**-50)])
    return [(x + draw(jitter), y + draw(jitter)) for x, y in cells]


@st.composite
def near_equidistant(draw) -> list[tuple[float, float]]:
    # a at the origin, b and c on one lattice circle about it: equidistant unless moved
    r = draw(st.sampled_from(sorted(CIRCLES)))
    b, c = draw(st.lists(st.sampled_from(CIRCLES[r]), min_size=2, max_size=2, unique=True))
    pts = [(0, 0), b, c, *draw(st.lists(st.tuples(small_int, small_int), max_size=3))]
    return draw(moved([(float(x), float(y)) for x, y in pts], r))


@st.composite
def mixed_magnitudes(draw) -> list[tuple[float, float]]:
    mag = st.builds(
        lambda m, e: m * 10.0**e,
        st.integers(-9, 9),
        st.sampled_from([-200, -100, -20, 0, 20, 100, 200]),
    )
    return draw(st.lists(st.tuples(mag, mag), min_size=3, max_size=6))


FAMILIES = {
    "points on lattice circles, maybe one moved": on_circles(),
    "near-collinear": near_collinear(),
    "jittered grids": jittered_grid(),
    "near-equidistant triples": near_equidistant(),
    "mixed magnitudes": mixed_magnitudes(),
}


def culprits_are_degenerate(L: Landmarks, kind: str, culprits: tuple[int, ...]) -> bool:
    """The named landmarks really break general position, by Fractions."""
    P = [tuple(map(Fraction, L.points()[i])) for i in culprits]
    if kind == "position":
        return P[0] == P[1]
    if kind == "collinear":
        (ax, ay), (bx, by), (cx, cy) = P
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) == 0
    if kind == "equidistant":
        (ax, ay), (bx, by), (cx, cy) = P
        return (bx - ax) ** 2 + (by - ay) ** 2 == (cx - ax) ** 2 + (cy - ay) ** 2
    if kind == "cocircular":
        ux, uy = _circumcenter(*P[:3])
        r2 = (P[0][0] - ux) ** 2 + (P[0][1] - uy) ** 2
        inside = any((Fraction(x) - ux) ** 2 + (Fraction(y) - uy) ** 2 < r2 for x, y in L.points())
        return (P[3][0] - ux) ** 2 + (P[3][1] - uy) ** 2 == r2 and not inside
    return False


def agrees_with_brute_force(L: Landmarks) -> None:
    found = violation(L)
    assert (found is None) == brute_force_general_position(L), (L.points(), found)
    if found is not None:
        assert culprits_are_degenerate(L, found.kind, found.culprits), (L.points(), found)


@pytest.mark.parametrize("family", sorted(FAMILIES))
@given(data=st.data())
def test_validation_agrees_with_fractions_on_near_degenerate_families(family, data):
    pts = data.draw(FAMILIES[family])
    if family != "mixed magnitudes":
        pts = data.draw(placed(pts))
    agrees_with_brute_force(Landmarks.from_points(pts))


def test_issue_examples():
    # Qhull fails on these valid sets (also after scaling): the exact brute force decides
    for pts in (
        [
            (0.01522859755515655, 1.3230124850480929),
            (0.8101297370066334, 0.2517929729037512),
            (0.5427386856169156, 0.6121327653704103),
            (0.6163644217929027, 0.5129137288470366),
        ],
        [(0.1, 0.2), (0.9, 0.15), (0.5, 0.8), (0.3, 0.55), (0.7, 0.45), (0.2, 0.9), (1e15, 3e14)],
    ):
        L = Landmarks.from_points(pts)
        assert brute_force_general_position(L) and valid(L)
    L = Landmarks.from_points([(0, 0), (3e300, 1e300), (1e300, 3e300), (2.5e300, 2.6e300)])
    with pytest.raises(LandmarkError, match="landmark l1 is equidistant from l2, l3"):
        validate(L)


EXTREME = st.builds(
    lambda m, e: math.ldexp(m, e), st.integers(-(2**52), 2**52), st.integers(-1074, 971)
)


@given(st.lists(st.tuples(EXTREME, EXTREME), min_size=3, max_size=6, unique=True))
def test_finders_exact_over_the_whole_float_range(pts):
    # subnormals to the largest floats in one set: no power of two scales them all exactly,
    # differences overflow and squares underflow, and still every decision is exact
    L = Landmarks.from_points(pts)
    assume(find_shared_position(L) is None)
    P = [tuple(map(Fraction, p)) for p in L.points()]
    n = len(P)
    collinear = any(
        (P[b][0] - P[a][0]) * (P[c][1] - P[a][1]) == (P[b][1] - P[a][1]) * (P[c][0] - P[a][0])
        for a, b, c in itertools.combinations(range(n), 3)
    )
    d2 = [[(p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 for q in P] for p in P]
    equidistant = any(
        d2[a][b] == d2[a][c]
        for a in range(n)
        for b, c in itertools.combinations([i for i in range(n) if i != a], 2)
    )
    assert (find_collinear(L) is not None) == collinear
    assert (find_equidistant(L) is not None) == equidistant


def test_degeneracies_planted_at_the_extremes_are_found():
    big, tiny = 2.0**1020, 2.0**-1070
    assert find_collinear(
        Landmarks.from_points([(-big, -big), (0, 0), (big, big), (tiny, 3 * tiny)])
    ) == (0, 1, 2)
    assert find_collinear(
        Landmarks.from_points([(big, 0), (tiny, tiny), (2 * tiny, 2 * tiny), (3 * tiny, 3 * tiny)])
    )
    assert find_equidistant(
        Landmarks.from_points([(big, big), (0, 0), (3 * tiny, 4 * tiny), (5 * tiny, 0)])
    ) == (1, 2, 3)
    assert find_equidistant(
        Landmarks.from_points([(-big, 0), (0, big), (0, 0), (tiny, 5 * tiny)])
    ) == (2, 0, 1)
    L = Landmarks.from_points([(-big, 0), (0, big), (tiny, 2 * tiny), (big / 2, -big / 3)])
    assert find_collinear(L) is None and find_equidistant(L) is None


def test_supported_range_is_refused_in_one_line():
    L = Landmarks.from_points([(0, 0), (1e308, 1e307), (3e307, 1.1e308), (-1e308, 5e307)])
    with pytest.raises(LandmarkError, match=r"out of range: coordinates up to 1e\+300"):
        validate(L)
    assert valid(Landmarks.from_points([(0, 0), (1e300, 3e299), (2e299, 9e299)]))


def test_the_api_is_importable_from_every_level():
    import distorder.world as world
    import distorder.world.landmarks as facade
    from distorder.world import landmark_files, landmark_set, layouts, position

    for module in (landmark_set, landmark_files, position, layouts):
        for name in module.__all__:
            assert getattr(facade, name) is getattr(module, name)
    for name in world.__all__:
        if hasattr(facade, name):
            assert getattr(world, name) is getattr(facade, name)


@pytest.mark.parametrize("layout", ["uniform", "clustered", "circle"])
def test_generate_draws_exactly_what_numpy_draws(layout):
    # no set here needs a redraw, so generate is the layout's first draw from the seed
    n, seed, size = 200, 1, 100.0
    rng = np.random.default_rng(seed)
    if layout == "uniform":
        expect = rng.uniform(0.0, size, size=(n, 2))
    elif layout == "clustered":
        k = round(math.sqrt(n) / 2)
        centres = rng.uniform(0.15 * size, 0.85 * size, size=(k, 2))
        expect = centres[rng.integers(0, k, size=n)] + rng.normal(0.0, 0.06 * size, size=(n, 2))
    else:
        theta = rng.uniform(0.0, 2 * math.pi, size=n)
        expect = np.column_stack([50 + 50 * np.cos(theta), 50 + 45 * np.sin(theta)])
    assert np.array_equal(generate(n, seed=seed, layout=layout).xy, expect)


def test_generate_redraws_the_culprit_the_validator_names(monkeypatch):
    import distorder.world.layouts as layouts

    real = layouts.violation
    calls: list[Landmarks] = []

    def first_call_collinear(L, quiet=True):
        calls.append(L)
        if len(calls) == 1:
            return Violation("collinear", (0, 3, 5), "planted")
        return real(L, quiet=quiet)

    monkeypatch.setattr(layouts, "violation", first_call_collinear)
    L = generate(8, seed=2)
    first = calls[0].xy
    assert len(calls) == 2
    assert np.array_equal(L.xy[:5], first[:5]) and np.array_equal(L.xy[6:], first[6:])
    assert not np.array_equal(L.xy[5], first[5])


def test_a_failing_triangulation_falls_back_on_the_exact_brute_force(monkeypatch):
    from scipy.spatial import QhullError

    import distorder.world.position as position

    def fails(points):
        raise QhullError("QH6154 Qhull precision error: initial simplex is flat")

    small, big = generate(12, seed=3), generate(position.BRUTE_FORCE_LIMIT + 1, seed=3)
    monkeypatch.setattr(position, "exact_delaunay", fails)
    box = Landmarks.from_points([(0, 0), (4, 0), (0, 2), (4, 2), (1.3, 7.9)])
    assert position.find_empty_cocircular(box) == (0, 1, 2, 3)
    assert position.find_empty_cocircular(small) is None
    with pytest.raises(LandmarkError, match="cannot be ruled out") as e:
        validate(big)
    assert "\n" not in str(e.value)


@pytest.mark.slow
def test_two_thousand_near_degenerate_sets_against_fractions():
    from collections import Counter

    from hypothesis import settings

    counts: Counter[str] = Counter()

    @settings(max_examples=400, deadline=None, database=None)
    @given(data=st.data(), family=st.sampled_from(sorted(FAMILIES)))
    def run(data, family):
        pts = data.draw(FAMILIES[family])
        if family != "mixed magnitudes":
            pts = data.draw(placed(pts))
        L = Landmarks.from_points(pts)
        agrees_with_brute_force(L)  # 0 wrong, and no exception but a LandmarkError
        found = violation(L)
        counts["valid" if found is None else found.kind] += 1

    for _ in range(5):
        run()
    print(f"near-degenerate sets against Fractions, 0 wrong: {dict(counts)}")
    assert counts["valid"] and sum(counts.values()) - counts["valid"]


class _Count:
    """A progress bar that counts what it is told."""

    def __init__(self) -> None:
        self.done = 0
        self.closed = False

    def update(self, n: int = 1) -> None:
        self.done += n

    def close(self) -> None:
        self.closed = True


def test_the_quadratic_checks_report_every_row_to_their_progress_bar():
    from distorder.world import position

    L = generate(700, seed=3)
    bar = _Count()
    assert position.find_collinear(L, bar) is None
    assert bar.done == len(L) - 2
    assert position.find_equidistant(L, bar) is None
    assert bar.done == 2 * len(L) - 2


def test_a_large_check_shows_its_bar_unless_quiet(monkeypatch):
    """validate(quiet=False) opens the bar of 2n - 2 rows and closes it; quiet opens none;
    a violation found in the first check closes it too."""
    from distorder.world import position

    opened: list[tuple[int, _Count]] = []

    def fake(total: int, what: str) -> _Count:
        opened.append((total, _Count()))
        return opened[-1][1]

    monkeypatch.setattr(position, "progress", fake)
    monkeypatch.setattr(position, "_SHOWN", 10)
    L = generate(50, seed=1)
    validate(L)
    assert opened == []
    validate(L, quiet=False)
    ((total, bar),) = opened
    assert total == bar.done == 98 and bar.closed
    bad = Landmarks.from_points([(i, 2 * i + 1) for i in range(12)])
    with pytest.raises(LandmarkError, match="collinear"):
        validate(bad, quiet=False)
    assert opened[-1][1].closed


def test_the_bar_is_drawn_on_a_terminal(monkeypatch):
    import io
    import sys

    from distorder.world import position

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    out = Terminal()
    monkeypatch.setattr(sys, "stderr", out)
    monkeypatch.setattr(position, "_SHOWN", 10)
    real = position.progress
    monkeypatch.setattr(position, "progress", lambda t, w: real(t, w, delay=0))
    validate(generate(60, seed=2), quiet=False)
    assert "checking general position" in out.getvalue()
