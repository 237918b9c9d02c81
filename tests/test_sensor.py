"""The Reading value type (Section II-B)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from distorder.robot.sensor import Reading


def test_paper_example():
    # h(r, E) = ((l4, l2, l1, l3), {1, 2}): l4, l2, l1 equidistant and closer than l3
    r = Reading(("l4", "l2", "l1", "l3"), {1, 2})
    assert r.first == "l4" and r.last == "l3"
    assert r.equidistant("l4", "l2", "l1") and not r.equidistant("l1", "l3")
    assert r.closer("l1", "l3") and not r.closer("l4", "l1")
    assert [r.rank(x) for x in ("l4", "l2", "l1", "l3")] == [0, 0, 0, 3]
    assert r.groups() == (("l4", "l2", "l1"), ("l3",))
    assert str(r) == "l4 = l2 = l1 < l3"


def test_immutable_and_validated():
    r = Reading(["a", "b"])
    with pytest.raises(AttributeError):
        r.foo = 1  # type: ignore[attr-defined]
    with pytest.raises(ValueError):
        Reading(["a", "a"])
    with pytest.raises(ValueError):
        Reading(["a", "b"], {2})
    assert hash(r) == hash(Reading(("a", "b")))


readings = st.permutations([f"l{i}" for i in range(1, 8)]).flatmap(
    lambda order: st.sets(st.integers(1, len(order) - 1)).map(lambda t: Reading(order, t))
)


@given(readings, st.data())
def test_restriction_is_the_subsequence(r, data):
    """Lemma 5: the reading of a subset is the corresponding subsequence, ties included."""
    sub = data.draw(st.sets(st.sampled_from(r.order), min_size=1))
    s = r.restrict(sub)
    assert s.order == tuple(x for x in r.order if x in sub)
    for a in sub:
        for b in sub:
            assert s.closer(a, b) == r.closer(a, b)
            assert s.equidistant(a, b) == r.equidistant(a, b)


@given(readings)
def test_matrix_encoding_round_trips(r):
    labels = sorted(r.order)
    m = r.as_matrix(labels)
    for i, a in enumerate(labels):
        for j, b in enumerate(labels):
            assert m[i][j] == (1 if not r.closer(b, a) else -1)
            if i != j:
                # antisymmetric except on ties, where both entries are +1
                assert (m[i][j] == m[j][i]) == r.equidistant(a, b)
    back = Reading.from_matrix(m, labels)
    # the matrix says nothing of the order within a tie group: the groups come back as sets
    assert [set(g) for g in back.groups()] == [set(g) for g in r.groups()]
    assert back.as_matrix(labels) == m


@given(readings)
def test_first_last_of_subset(r):
    sub = r.order[1:4]
    assert r.first_of(sub) == sub[0] and r.last_of(sub) == sub[-1]


@given(st.lists(st.integers(0, 4), min_size=1, max_size=12), st.data())
def test_comparisons_follow_the_distances(dist, data):
    # labels at the given distance levels (ties within a level): every comparison, on the
    # few-label path and the indexed one, says what the levels say
    labels = [f"l{i}" for i in range(len(dist))]
    d = dict(zip(labels, dist, strict=True))
    order = sorted(labels, key=lambda lab: d[lab])
    r = Reading(order, {i for i in range(1, len(order)) if d[order[i - 1]] == d[order[i]]})
    a, b = data.draw(st.sampled_from(labels)), data.draw(st.sampled_from(labels))
    assert r.closer(a, b) == (d[a] < d[b])
    assert r.equidistant(a, b) == (d[a] == d[b])
    assert r.position(a) == order.index(a)
    assert r.rank(a) == sum(1 for lab in labels if d[lab] < d[a])
    with pytest.raises(KeyError):
        r.closer(a, "nowhere")
