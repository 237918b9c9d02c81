"""Readings on demand (distorder.world.nearest): a reading computed as far as it is read
is the reading computed in full, on random and near-degenerate sets, ties included.

The truth is the exact rational brute force of ``conftest.true_reading``; every query is
asked of a fresh reading, so that it goes through the lazy path (KD-tree filter, exact
certificate) and not through a reading already completed by an earlier query.
"""

from __future__ import annotations

import contextlib
import math
import random
from fractions import Fraction as F

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder.robot.sensor import _FIRST, Reading
from distorder.robot.strategies import learn
from distorder.robot.strategies.navigate import Inside
from distorder.robot.strategies.result import Memory
from distorder.world import World, nearest
from distorder.world.landmarks import Landmarks, generate, validate
from distorder.world.nearest import EPS, PointSource, index_of
from distorder.world.verify import true_triangles

from .conftest import exact_circumcenter, true_reading
from .test_wall import _leaks


def _cloud(rng: random.Random, n: int, kind: str) -> Landmarks:
    """``n`` distinct points: uniform floats, a grid (exact ties everywhere), or a grid
    nudged by about 1e-12 (ties broken far below the float filter's resolution)."""
    if kind == "uniform":
        pts = {(rng.uniform(-50, 50), rng.uniform(-50, 50)) for _ in range(n)}
    else:
        side = math.isqrt(n) + 1
        pts = {(float(i), float(j)) for i in range(side) for j in range(side)}
        if kind == "nudged":
            pts = {(x + rng.uniform(-1e-12, 1e-12), y + rng.uniform(-1e-12, 1e-12)) for x, y in pts}
    return Landmarks.from_points(sorted(pts)[:n])


def _points(rng: random.Random, L: Landmarks) -> list[tuple[F, F]]:
    """Query points: random, at landmarks, midpoints and circumcenters (many ties there)."""
    labs = L.labels
    out = [(F(rng.uniform(-80, 80)), F(rng.uniform(-80, 80))) for _ in range(3)]
    out.append(tuple(map(F, L[rng.choice(labs)])))  # type: ignore[arg-type]
    a, b = rng.sample(labs, 2)
    out.append(((F(L[a][0]) + F(L[b][0])) / 2, (F(L[a][1]) + F(L[b][1])) / 2))
    for _ in range(3):
        a, b, c = rng.sample(labs, 3)
        with contextlib.suppress(ZeroDivisionError):  # collinear on the grid
            out.append(exact_circumcenter(L, a, b, c))
    out.append((F(10) ** 9, F(-(10**9))))  # far away: floats cannot tell them apart
    out.append((F(10) ** 400, F(1, 3)))  # beyond floats: exact throughout
    return out


KINDS = ["uniform", "grid", "nudged"]


@pytest.fixture(autouse=True)
def _queries_even_on_small_sets(monkeypatch):
    """Small sets are sorted in full at once; here they go through the queries too."""
    monkeypatch.setattr(nearest, "_BRUTE", 8)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("n, seed", [(30, 1), (90, 2), (400, 3)])
def test_a_reading_on_demand_is_the_exact_reading(kind, n, seed):
    rng = random.Random(seed)
    L = _cloud(rng, n, kind)
    world = World(L, check=False)  # readings need distinct points only
    labs = list(L.labels)
    for p in _points(rng, L):
        truth = true_reading(L, p)

        def fresh(p: tuple[F, F] = p) -> Reading:  # a new reading on demand per query
            return world.reading_at(p)

        assert fresh() == truth and hash(fresh()) == hash(truth)
        assert fresh().order == truth.order and fresh().ties == truth.ties
        assert fresh().groups() == truth.groups()
        assert (fresh().first, fresh().last) == (truth.first, truth.last)
        for k in (1, 2, 5, 17, n // 2, n):
            assert fresh().head(k) == truth.order[:k]
            assert list(zip(range(k), reversed(fresh()), strict=False)) == list(
                zip(range(k), reversed(truth.order), strict=False)
            )
        assert list(fresh()) == list(truth.order)
        for _ in range(6):
            x, y = rng.sample(labs, 2)
            r = fresh()
            assert r.position(x) == truth.position(x) and fresh().rank(x) == truth.rank(x)
            assert fresh().closer(x, y) == truth.closer(x, y)
            assert fresh().equidistant(x, y) == truth.equidistant(x, y)
            some = rng.sample(labs, rng.randint(1, min(n, 80)))
            assert fresh().in_order(some) == sorted(some, key=truth.position)
            assert fresh().first_of(some) == truth.first_of(some)
            assert fresh().last_of(some) == truth.last_of(some)
            assert fresh().restrict(some) == truth.restrict(some)


@settings(max_examples=30)
@given(st.integers(25, 120), st.integers(0, 2**32), st.sampled_from(KINDS), st.data())
def test_any_mix_of_queries_on_one_reading_agrees(n, seed, kind, data):
    """One reading asked many things in any order: what it caches stays right."""
    rng = random.Random(seed)
    L = _cloud(rng, n, kind)
    world = World(L, check=False)
    p = data.draw(st.sampled_from(_points(rng, L)))
    truth = true_reading(L, p)
    r = world.reading_at(p)
    labs = list(L.labels)
    for _ in range(12):
        q = data.draw(st.sampled_from(["head", "tail", "pos", "cmp", "order", "sub"]))
        x, y = data.draw(st.sampled_from(labs)), data.draw(st.sampled_from(labs))
        k = data.draw(st.integers(0, n))
        if q == "head":
            assert r.head(k) == truth.order[:k]
        elif q == "tail":
            assert [z for _, z in zip(range(k), reversed(r), strict=False)] == list(
                reversed(truth.order)
            )[:k]
        elif q == "pos":
            assert (r.position(x), r.rank(x)) == (truth.position(x), truth.rank(x))
        elif q == "cmp":
            assert (r.closer(x, y), r.equidistant(x, y)) == (
                truth.closer(x, y),
                truth.equidistant(x, y),
            )
        elif q == "order":
            assert (r.order, r.ties) == (truth.order, truth.ties)
        else:
            sub = labs[: k + 1]
            assert r.restrict(sub) == truth.restrict(sub)
    assert r == truth


def test_a_restriction_to_many_labels_is_on_demand_and_exact():
    rng = random.Random(4)
    L = _cloud(rng, 300, "nudged")
    world = World(L, check=False)
    keep = [lab for i, lab in enumerate(L.labels) if i % 3]
    for p in _points(rng, L):
        truth = true_reading(L, p).restrict(keep)
        sub = world.reading_at(p).restrict(keep)
        assert len(sub) == len(keep)
        assert sub.head(7) == truth.order[:7] and sub.last == truth.last
        x, y = keep[5], keep[77]
        assert sub.closer(x, y) == truth.closer(x, y)
        with pytest.raises(KeyError):
            sub.position(L.labels[0])  # restricted away
        assert sub.restrict(keep[:9]) == truth.restrict(keep[:9])
        assert world.reading_at(p).restrict(keep) == truth


def test_unknown_labels_are_key_errors():
    world = World(generate(40, seed=3))
    r = world.reading_at((1.0, 2.0))
    for ask in (
        lambda: r.position("nope"),
        lambda: r.closer("l1", "nope"),
        lambda: r.first_of(["nope"]),
        lambda: r.restrict(["l1", "nope"]),
    ):
        with pytest.raises(KeyError):
            ask()
    assert "l3" in r and "nope" not in r


def test_the_float_filter_never_decides_alone():
    """Two landmarks 1e-12 apart in distance are within the filter's error bound: the
    exact comparison decides, and it is right both ways."""
    base = [(float(i % 7) * 3.1, float(i // 7) * 2.3) for i in range(40)]
    for d in (1e-12, -1e-12):
        pts = base + [(20.0, 20.0), (20.0, -20.0 - d)]  # 20 and 20 + d from (20, 0)
        L = Landmarks.from_points(pts)
        world = World(L, check=False)
        p = (F(20), F(0))
        truth = true_reading(L, p)
        src = PointSource(index_of(world.frame), *world.to_frame(p))
        a, b = L.labels[-2], L.labels[-1]
        assert src.compare(a, b) == (-1 if truth.closer(a, b) else 1)
        assert abs(d) < EPS * 40  # well inside the float filter's uncertainty
        assert world.reading_at(p) == truth


def test_nothing_reachable_from_a_reading_on_demand_is_a_float_or_the_world():
    world = World(generate(60, seed=8))
    r = world.reading_at((3.0, 4.0))
    r.head(5), r.last, r.closer("l1", "l2")
    sub = world.reading_at((3.0, 4.0)).restrict([f"l{i}" for i in range(1, 50)])
    sub.head(3)
    for obj in (r, r.lean(), sub, world.robot().sense()):
        assert _leaks(obj) == []


def test_a_lean_reading_keeps_nothing_but_is_the_same():
    world = World(generate(200, seed=9))
    r = world.reading_at((50.0, 50.0))
    assert len(r.order) == 200  # read in full
    lean = r.lean()
    assert lean.head(3) == r.head(3) and lean == r
    assert len(Reading(("a", "b")).lean()) == 2
    # the float distances a comparison keeps at its point stay with the reading compared
    fresh = world.reading_at((50.0, 50.0))
    kept = fresh.lean()  # what a memory keeps, before the reading is compared
    assert [fresh.closer("l1", x) for x in ("l2", "l3")] == [
        r.closer("l1", x) for x in ("l2", "l3")
    ]
    assert fresh._source._d and not fresh.lean()._source._d  # type: ignore[attr-defined]
    assert not kept._source._d  # type: ignore[attr-defined]  # (it shared the cache)
    assert fresh.lean().closer("l1", "l2") == r.closer("l1", "l2")


def test_inside_tests_membership_without_reading_the_circle():
    L = generate(120, seed=5)
    world = World(L)
    labs = L.labels
    rng = random.Random(5)
    for _ in range(20):
        a, b, c = rng.sample(labs, 3)
        o = exact_circumcenter(L, a, b, c)
        truth = true_reading(L, o)
        first = min(truth.position(x) for x in (a, b, c))
        want = list(truth.order[:first])
        inside = Inside(world.reading_at(o), (a, b, c))
        assert [x for x in labs if x in Inside(world.reading_at(o), (a, b, c))] == sorted(
            want, key=labs.index
        )
        assert bool(inside) == bool(want) and list(inside) == want
        near = true_reading(L, (F(rng.uniform(0, 100)), F(rng.uniform(0, 100))))
        assert inside.nearest(near, 3) == near.in_order(want)[:3]
        assert inside.upto(len(want)) == want


@pytest.mark.parametrize("cap", [Memory.CAP, 2])
def test_memory_reads_a_circle_only_when_asked_and_exactly(monkeypatch, cap):
    """Section IV-A's memory keeps a reading by reading its first tie group only (whether
    the circle is empty); the landmarks inside are read when asked, kept up to CAP and read
    again beyond it, with the exact answers (the truth: squared distances in Fractions)."""
    L = generate(300, seed=6)
    world = World(L)
    rng = random.Random(6)
    triples = [tuple(sorted(rng.sample(L.labels, 3))) for _ in range(40)]
    memory = Memory(L.labels)
    monkeypatch.setattr(memory, "CAP", cap)
    asked: list[int] = []
    prefix = PointSource.prefix
    monkeypatch.setattr(PointSource, "prefix", lambda src, k: asked.append(k) or prefix(src, k))
    inside = {}
    for t in triples:
        o = exact_circumcenter(L, *t)
        memory.remember(t, world.reading_at(o))

        def d2(x: str, o: tuple[F, F] = o) -> F:
            return (F(L[x][0]) - o[0]) ** 2 + (F(L[x][1]) - o[1]) ** 2

        inside[t] = {x for x in L.labels if d2(x) < d2(t[0])}
    assert asked and max(asked) <= _FIRST  # one first chunk of the head: the first group
    assert any(inside.values())  # (random triples: most circles hold landmarks)
    for S in (None, list(L.labels[:150]), rng.sample(L.labels, 40)):
        keep = set(L.labels if S is None else S)
        want = sorted(t for t in triples if set(t) <= keep and not inside[t] & keep)
        assert memory.triangulation(S) == want
    for t in triples:
        assert memory.inside(t) == [x for x in L.labels if x in inside[t]]


def test_walk_on_a_nudged_grid_through_readings_on_demand():
    """A 9 x 9 grid nudged by about 1e-12: every circumcenter the walk reaches has
    neighbours within the float filter's error, which the exact comparison sorts out."""
    rng = random.Random(11)
    pts = [
        (10.0 * i + rng.uniform(-1e-12, 1e-12) * 10, 10.0 * j + rng.uniform(-1e-12, 1e-12) * 10)
        for i in range(9)
        for j in range(9)
    ]
    L = validate(Landmarks.from_points(pts))
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)
