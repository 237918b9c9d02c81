"""The distance-ordering sensor's output (Katsev & LaValle 2011, Section II-B).

A reading is the paper's ``h: X -> S_n x P_{n-1}``: the landmark labels in ascending distance
from the robot, and the set of positions ``i`` (1-based, as in the paper) such that the
``i``-th and ``(i+1)``-th landmarks are equidistant. For example
``Reading(("l4", "l2", "l1", "l3"), {1, 2})`` says that l4, l2 and l1 are equally far and
closer than l3.

Readings are immutable values. The robot's strategies see nothing of the world but these.

A reading costs what is read. The engine hands out a reading *on demand*: a :class:`Source`
on the world side answers for the point where it was taken, and the reading asks it only
for what a strategy reads: its first ``k`` labels (:meth:`Reading.head`, iteration,
:meth:`Reading.position`), its last ones (:attr:`Reading.last`, ``reversed``), the
comparison of two labels (:meth:`Reading.closer`, :meth:`Reading.equidistant`,
:meth:`Reading.first_of`), and the whole order only if someone asks (:attr:`Reading.order`,
equality, hashing, :meth:`Reading.groups`). What it was told is cached. The value is the
same either way: a reading on demand equals the one computed in full.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any, Protocol

__all__ = ["Reading", "Source"]

_NO_TIES: frozenset[int] = frozenset()
_SMALL = 64  # a restriction to at most this many labels is computed at once
_FIRST = 8  # the first request for a head asks for at least this many labels
_FEW = 8  # a known reading of at most this many labels is searched, not indexed


class Source(Protocol):
    """What computes a reading on demand: the world side's exact queries at one point
    (:mod:`distorder.world.nearest`). It answers in labels and signs only.

    ``prefix(k)`` returns the first labels of the reading, at least ``min(k, len)`` of them
    and whole groups of equidistant labels (the next label, if any, is strictly farther),
    with the 1-based tied positions among them; ``suffix(k)`` the same for the last labels
    (positions within the returned labels); ``compare(a, b)`` is -1, 0 or 1 as ``a`` is
    closer than, as far as, or farther than ``b``; ``sort(labels)`` puts labels in reading
    order; ``lean()`` is the same source without what it cached (what a memory of many
    readings keeps). Unknown labels raise :class:`KeyError`.
    """

    def __len__(self) -> int: ...

    def __contains__(self, label: object) -> bool: ...

    def prefix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]: ...

    def suffix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]: ...

    def compare(self, a: str, b: str) -> int: ...

    def sort(self, labels: Iterable[str]) -> list[str]: ...

    def lean(self) -> Source: ...


def _unknown(label: str) -> KeyError:
    return KeyError(f"label {label!r} is not in this reading")


class Reading:
    """An immutable distance ordering with ties.

    Parameters
    ----------
    order
        Labels in ascending distance from the robot; each label appears once.
    ties
        1-based positions ``i`` such that ``order[i-1]`` and ``order[i]`` are equidistant.

    Examples
    --------
    >>> r = Reading(("l4", "l2", "l1", "l3"), {1, 2})
    >>> r.first, r.last
    ('l4', 'l3')
    >>> r.equidistant("l1", "l2", "l4"), r.closer("l1", "l3")
    (True, True)
    >>> r.groups()
    (('l4', 'l2', 'l1'), ('l3',))
    >>> r.head(2), list(reversed(r))[:2]
    (('l4', 'l2'), ['l3', 'l1'])
    """

    __slots__ = (
        "_order",
        "_ties",
        "_index",
        "_group",
        "_n",
        "_source",
        "_head",
        "_hties",
        "_tail",
        "_tties",
    )

    _order: tuple[str, ...] | None  # the whole order, once known
    _ties: frozenset[int]  # its tied positions (valid once _order is known)
    _index: dict[str, int] | None  # label -> position, for the labels of _head
    _group: dict[str, int] | None  # label -> rank, once _order is known
    _n: int
    _source: Source | None  # what computes the reading on demand (None: given in full)
    _head: tuple[str, ...]  # the first labels known: whole groups
    _hties: frozenset[int]
    _tail: tuple[str, ...]  # the last labels known: whole groups
    _tties: frozenset[int]  # tied positions within _tail

    def __init__(self, order: Iterable[str], ties: Iterable[int] = ()) -> None:
        order_t = tuple(order)
        ties_f = frozenset(ties) if ties else _NO_TIES
        if len(set(order_t)) != len(order_t):
            raise ValueError("a reading lists each label once")
        for i in ties_f:
            if not 1 <= i < len(order_t):
                raise ValueError(f"tie position {i} is outside 1..{len(order_t) - 1}")
        self._fill(order_t, ties_f, None)

    def _fill(self, order: tuple[str, ...], ties: frozenset[int], source: Source | None) -> None:
        _set_order(self, order)
        _set_ties(self, ties)
        _set_index(self, None)
        _set_group(self, None)
        _set_n(self, len(order))
        _set_source(self, source)
        _set_head(self, order)
        _set_hties(self, ties)
        _set_tail(self, order)
        _set_tties(self, ties)

    @classmethod
    def _trusted(cls, order: tuple[str, ...], ties: frozenset[int]) -> Reading:
        """Build without validation (the engines' fast path: they construct valid readings)."""
        r = object.__new__(cls)
        r._fill(order, ties, None)
        return r

    @classmethod
    def _lazy(cls, source: Source) -> Reading:
        """The reading that ``source`` computes on demand (the engines' path for full
        readings: see the module docstring)."""
        r = object.__new__(cls)
        r._fill((), _NO_TIES, source)
        s = object.__setattr__
        s(r, "_order", None)
        s(r, "_n", len(source))
        return r

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Reading is immutable")

    # an immutable value: a copy is the reading itself; pickled, it is its labels and ties
    # (what it shows), never the point it was taken at
    def __copy__(self) -> Reading:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Reading:
        return self

    def __reduce__(self) -> tuple[type[Reading], tuple[tuple[str, ...], tuple[int, ...]]]:
        return (Reading, (self.order, tuple(sorted(self.ties))))

    # -- what is known, and asking for more ------------------------------------------------
    def _complete(self, order: tuple[str, ...], ties: frozenset[int]) -> tuple[str, ...]:
        s = object.__setattr__
        s(self, "_order", order)
        s(self, "_ties", ties)
        s(self, "_head", order)
        s(self, "_hties", ties)
        s(self, "_tail", order)
        s(self, "_tties", ties)
        s(self, "_index", None)
        return order

    def _full(self) -> tuple[str, ...]:
        """The whole order (computed now if it was not known)."""
        order = self._order
        if order is None:
            assert self._source is not None
            order = self._complete(*self._source.prefix(self._n))
        return order

    def _extend(self, k: int) -> tuple[str, ...]:
        """The known head, extended to at least ``min(k, len(self))`` labels."""
        h = self._head
        if len(h) >= k or self._order is not None:
            return h
        assert self._source is not None
        self._learn(self._source.prefix(max(k, 2 * len(h), _FIRST)), "_head", "_hties")
        return self._head

    def _extend_tail(self, k: int) -> tuple[str, ...]:
        """The known tail, extended to at least ``min(k, len(self))`` labels."""
        t = self._tail
        if len(t) >= k or self._order is not None:
            return t
        assert self._source is not None
        self._learn(self._source.suffix(max(k, 2 * len(t), _FIRST)), "_tail", "_tties")
        return self._tail

    def _learn(self, told: tuple[tuple[str, ...], frozenset[int]], at: str, ties: str) -> None:
        """Keep what the source told: all of the reading, or more of its head or tail."""
        labels = told[0]
        if len(labels) >= self._n:
            self._complete(*told)
        elif len(labels) > len(getattr(self, at)):
            object.__setattr__(self, at, labels)
            object.__setattr__(self, ties, told[1])

    def _known(self, label: str) -> None:
        """Raise :class:`KeyError` unless ``label`` is in this reading."""
        src = self._source
        if src is not None:
            if label not in src:
                raise _unknown(label)
        elif label not in self._groups_index():
            raise _unknown(label)

    def _compare(self, a: str, b: str) -> int:
        """-1, 0 or 1 as ``a`` is closer than, as far as, or farther than ``b``."""
        src = self._source
        if src is not None:
            return src.compare(a, b)
        if self._n <= _FEW:  # a few labels: positions, moved back to their group's first
            order, ties = self._order, self._ties  # known: there is no source
            assert order is not None
            try:
                pa, pb = order.index(a), order.index(b)
            except ValueError:
                raise _unknown(b if a in order else a) from None
            while pa in ties:
                pa -= 1
            while pb in ties:
                pb -= 1
            return (pa > pb) - (pa < pb)
        g = self._groups_index()
        try:
            ga, gb = g[a], g[b]
        except KeyError as e:
            raise _unknown(e.args[0]) from None
        return (ga > gb) - (ga < gb)

    # -- the value -------------------------------------------------------------------------
    @property
    def order(self) -> tuple[str, ...]:
        """Labels in ascending distance (all of them: see :meth:`head` for the first few)."""
        return self._full()

    @property
    def ties(self) -> frozenset[int]:
        """1-based positions ``i`` where the ``i``-th and ``(i+1)``-th labels are tied."""
        self._full()
        return self._ties

    def __len__(self) -> int:
        return self._n

    def __contains__(self, label: object) -> bool:
        src = self._source
        if src is not None:
            return label in src
        return label in self._groups_index()

    def __iter__(self) -> Iterator[str]:
        """The labels nearest first, computed as far as the iteration goes (the first
        ones when it starts: a source may answer with all of them)."""
        if self._order is None and not self._head:
            self._extend(1)
        if self._order is not None:
            return iter(self._order)
        return self._iter_on_demand()

    def _iter_on_demand(self) -> Iterator[str]:
        i = 0
        while True:
            h = self._head
            if i < len(h):
                yield from h[i:]
                i = len(h)
            if i >= self._n:
                return
            self._extend(i + 1)

    def __reversed__(self) -> Iterator[str]:
        """The labels farthest first, computed as far as the iteration goes."""
        i = 0
        while True:
            t = self._tail
            while i < len(t):
                yield t[len(t) - 1 - i]
                i += 1
            if i >= self._n:
                return
            self._extend_tail(i + 1)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Reading):
            return NotImplemented
        if self is other:
            return True
        if self._n != other._n:
            return False
        if self._source is not None and self._source == other._source:
            return True  # the same point of the same world
        h1, h2 = self._head, other._head
        m = min(len(h1), len(h2))
        if h1[:m] != h2[:m]:
            return False
        return self._full() == other._full() and self._ties == other._ties

    def __hash__(self) -> int:
        return hash((self._full(), self._ties))

    def __repr__(self) -> str:
        order = self._full()
        if not self._ties:
            return f"Reading({list(order)!r})"
        return f"Reading({list(order)!r}, ties={sorted(self._ties)!r})"

    def __str__(self) -> str:
        order = self._full()
        parts = [order[0]] if order else []
        for i in range(1, len(order)):
            parts.append(" = " if i in self._ties else " < ")
            parts.append(order[i])
        return "".join(parts)

    def lean(self) -> Reading:
        """The same reading without what was cached: what a memory of many readings keeps
        (a reading on demand keeps only the point it was taken at, on the world side).

        Examples
        --------
        >>> r = Reading(("b", "a", "c"), {1})
        >>> r.lean() == r
        True
        """
        if self._source is not None:
            return Reading._lazy(self._source.lean())
        return Reading._trusted(self._full(), self._ties)

    # -- queries ---------------------------------------------------------------------------
    @property
    def first(self) -> str:
        """FIRST(r): the closest landmark (the first of a tied group, if several)."""
        return self._extend(1)[0]

    @property
    def last(self) -> str:
        """LAST(r): the most distant landmark (the last of a tied group, if several)."""
        return self._extend_tail(1)[-1]

    def head(self, k: int) -> tuple[str, ...]:
        """The first ``k`` labels of :attr:`order` (all of them if ``k`` is larger).

        Examples
        --------
        >>> Reading(("c", "a", "b")).head(2)
        ('c', 'a')
        """
        return self._extend(k)[: max(k, 0)]

    @property
    def is_strict(self) -> bool:
        """True when no two landmarks are equidistant."""
        return not self.ties

    def _groups_index(self) -> dict[str, int]:
        """Label -> rank (the position of its group's first label), of the whole order."""
        g = self._group
        if g is None:
            order, ties = self._full(), self._ties
            g = {}
            k = 0
            for i, lab in enumerate(order):
                if i not in ties:
                    k = i
                g[lab] = k
            object.__setattr__(self, "_group", g)
        return g

    def position(self, label: str) -> int:
        """0-based index of ``label`` in :attr:`order` (computed as far as it lies)."""
        order = self._order
        if order is not None and self._n <= _FEW:
            try:
                return order.index(label)
            except ValueError:
                raise _unknown(label) from None
        while True:
            h = self._head
            idx = self._index
            if idx is None:
                idx = {}
                object.__setattr__(self, "_index", idx)
            if len(idx) != len(h):  # the head grew: index what is new (a cache of this one)
                idx.update(zip(h[len(idx) :], range(len(idx), len(h)), strict=True))
            p = idx.get(label)
            if p is not None:
                return p
            if self._order is not None:
                raise _unknown(label)
            self._known(label)
            self._extend(len(h) + 1)

    def rank(self, label: str) -> int:
        """Number of landmarks strictly closer than ``label`` (tied labels share a rank)."""
        p = self.position(label)
        ties = self._hties
        while p in ties:
            p -= 1
        return p

    def closer(self, a: str, b: str) -> bool:
        """True when ``a`` is strictly closer than ``b``."""
        return self._compare(a, b) < 0

    def equidistant(self, *labels: str) -> bool:
        """True when all ``labels`` are at the same distance from the robot."""
        if not labels:
            return True
        first = labels[0]
        if len(labels) == 1:
            self._known(first)
            return True
        if self._source is None and not self._ties:  # strict: only a label is tied with itself
            order = self._order
            assert order is not None
            for lab in labels:  # a label the reading lacks is a KeyError, as with ties
                if not (self._n <= _FEW and lab in order):
                    self._known(lab)
            return all(lab == first for lab in labels)
        return all(self._compare(first, lab) == 0 for lab in labels[1:])

    def groups(self) -> tuple[tuple[str, ...], ...]:
        """The labels grouped by equal distance, nearest group first."""
        order, ties = self._full(), self._ties
        out: list[list[str]] = []
        for i, lab in enumerate(order):
            if i and i in ties:
                out[-1].append(lab)
            else:
                out.append([lab])
        return tuple(tuple(g) for g in out)

    def in_order(self, labels: Iterable[str]) -> list[str]:
        """``labels`` in reading order (what ``sorted(labels, key=self.position)`` gives,
        without reading the labels in between).

        Examples
        --------
        >>> Reading(("c", "a", "b")).in_order(["b", "c"])
        ['c', 'b']
        """
        src = self._source
        if src is not None:
            return src.sort(labels)
        return sorted(labels, key=self.position)

    def first_of(self, labels: Iterable[str]) -> str:
        """FIRST restricted to ``labels``: the closest of them (in reading order)."""
        if self._source is None:
            return min(labels, key=self.position)
        labs = list(labels)
        if not labs:
            raise ValueError("first_of() of no labels")
        return self.in_order(labs)[0]

    def last_of(self, labels: Iterable[str]) -> str:
        """LAST restricted to ``labels`` (the paper's LAST_ABC): the most distant of them."""
        if self._source is None:
            return max(labels, key=self.position)
        labs = list(labels)
        if not labs:
            raise ValueError("last_of() of no labels")
        return self.in_order(labs)[-1]

    def restrict(self, labels: Iterable[str]) -> Reading:
        """The reading of the sub-sensor that sees only ``labels``.

        Lemma 5 of the paper: the reading for a subset of landmarks is exactly the
        corresponding subsequence of the full reading, ties included. (Of a reading on
        demand, a restriction to many labels is on demand too.)
        """
        keep = labels if isinstance(labels, frozenset) else frozenset(labels)
        if self._order is None and not keep.issubset(self._head):
            assert self._source is not None
            for lab in keep:
                self._known(lab)
            if len(keep) > _SMALL:
                return Reading._lazy(_Subsequence(self, keep))
            order_l = self.in_order(keep)
            tied = frozenset(
                i for i in range(1, len(order_l)) if self._compare(order_l[i - 1], order_l[i]) == 0
            )
            return Reading._trusted(tuple(order_l), tied)
        if self._order is not None:
            missing = keep.difference(self._order)
            if missing:
                raise KeyError(f"labels not in this reading: {sorted(missing)}")
        order, ties = _subsequence(self._head, self._hties, keep)
        return Reading._trusted(order, ties)

    def as_matrix(self, labels: Sequence[str] | None = None) -> list[list[int]]:
        """The ±1 matrix encoding of Section II-B.

        ``M[i][j] = +1`` when ``labels[i]`` is closer than or equidistant to ``labels[j]``,
        ``-1`` otherwise. ``labels`` defaults to the labels sorted.
        """
        labs = sorted(self._full()) if labels is None else list(labels)
        g = self._groups_index()
        ranks = [g[lab] for lab in labs]
        return [[1 if ri <= rj else -1 for rj in ranks] for ri in ranks]

    @classmethod
    def from_matrix(cls, matrix: Sequence[Sequence[int]], labels: Sequence[str]) -> Reading:
        """Inverse of :meth:`as_matrix`."""
        n = len(labels)
        if len(matrix) != n or any(len(row) != n for row in matrix):
            raise ValueError("matrix must be n x n for n labels")
        score = {labels[i]: sum(1 for j in range(n) if matrix[i][j] < 0) for i in range(n)}
        order = tuple(sorted(labels, key=lambda lab: score[lab]))
        ties = frozenset(i for i in range(1, n) if score[order[i - 1]] == score[order[i]])
        r = cls(order, ties)
        if r.as_matrix(labels) != [list(row) for row in matrix]:
            raise ValueError("matrix is not a total preorder")
        return r


# the slots' own setters: what ``object.__setattr__`` calls, without its lookup (a reading
# is immutable to everyone else; the engines build many)
_set_order, _set_ties, _set_index, _set_group, _set_n = (
    Reading.__dict__[name].__set__ for name in ("_order", "_ties", "_index", "_group", "_n")
)
_set_source, _set_head, _set_hties, _set_tail, _set_tties = (
    Reading.__dict__[name].__set__ for name in ("_source", "_head", "_hties", "_tail", "_tties")
)


def _subsequence(
    labels: tuple[str, ...], ties: frozenset[int], keep: frozenset[str]
) -> tuple[tuple[str, ...], frozenset[int]]:
    """Lemma 5 on whole groups: the labels of ``keep`` in order, and their tied positions
    (two kept labels are tied iff every position between them is a tie)."""
    order: list[str] = []
    tied: set[int] = set()
    run = False  # every position since the last kept label is a tie
    for i, lab in enumerate(labels):
        run = run and i in ties
        if lab in keep:
            if order and run:
                tied.add(len(order))
            order.append(lab)
            run = True
    return tuple(order), frozenset(tied) if tied else _NO_TIES


class _Subsequence:
    """The :class:`Source` of a reading restricted to many labels (Lemma 5): it reads the
    full reading as far as needed and keeps the labels of ``keep``."""

    __slots__ = ("_of", "_keep")

    def __init__(self, of: Reading, keep: frozenset[str]) -> None:
        self._of = of.lean()
        self._keep = keep

    def lean(self) -> _Subsequence:
        return _Subsequence(self._of, self._keep)

    def __len__(self) -> int:
        return len(self._keep)

    def __contains__(self, label: object) -> bool:
        return label in self._keep

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, _Subsequence)
            and self._of._source == other._of._source
            and self._keep == other._keep
        )

    __hash__ = None  # type: ignore[assignment]

    def prefix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]:
        of, m = self._of, max(2 * k, _FIRST)
        while True:
            h = of._extend(m)
            order, ties = _subsequence(h, of._hties, self._keep)
            if len(order) >= k or len(h) >= len(of):
                return order, ties
            m = 2 * len(h)

    def suffix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]:
        of, m = self._of, max(2 * k, _FIRST)
        while True:
            t = of._extend_tail(m)
            order, ties = _subsequence(t, of._tties, self._keep)
            if len(order) >= k or len(t) >= len(of):
                return order, ties
            m = 2 * len(t)

    def _check(self, labels: Iterable[str]) -> None:
        for lab in labels:
            if lab not in self._keep:
                raise _unknown(lab)

    def compare(self, a: str, b: str) -> int:
        self._check((a, b))
        return self._of._compare(a, b)

    def sort(self, labels: Iterable[str]) -> list[str]:
        labs = list(labels)
        self._check(labs)
        return self._of.in_order(labs)
