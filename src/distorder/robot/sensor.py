"""The distance-ordering sensor's output (Katsev & LaValle 2011, Section II-B).

A reading is the paper's ``h: X -> S_n x P_{n-1}``: the landmark labels in ascending distance
from the robot, and the set of positions ``i`` (1-based, as in the paper) such that the
``i``-th and ``(i+1)``-th landmarks are equidistant. For example
``Reading(("l4", "l2", "l1", "l3"), {1, 2})`` says that l4, l2 and l1 are equally far and
closer than l3.

Readings are immutable values. The robot's strategies see nothing of the world but these.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

__all__ = ["Reading"]

_NO_TIES: frozenset[int] = frozenset()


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
    """

    __slots__ = ("_order", "_ties", "_index", "_group")

    _order: tuple[str, ...]
    _ties: frozenset[int]
    _index: dict[str, int] | None
    _group: dict[str, int] | None

    def __init__(self, order: Iterable[str], ties: Iterable[int] = ()) -> None:
        order_t = tuple(order)
        ties_f = frozenset(ties) if ties else _NO_TIES
        if len(set(order_t)) != len(order_t):
            raise ValueError("a reading lists each label once")
        for i in ties_f:
            if not 1 <= i < len(order_t):
                raise ValueError(f"tie position {i} is outside 1..{len(order_t) - 1}")
        object.__setattr__(self, "_order", order_t)
        object.__setattr__(self, "_ties", ties_f)
        object.__setattr__(self, "_index", None)
        object.__setattr__(self, "_group", None)

    @classmethod
    def _trusted(cls, order: tuple[str, ...], ties: frozenset[int]) -> Reading:
        """Build without validation (the engines' fast path: they construct valid readings)."""
        r = object.__new__(cls)
        object.__setattr__(r, "_order", order)
        object.__setattr__(r, "_ties", ties)
        object.__setattr__(r, "_index", None)
        object.__setattr__(r, "_group", None)
        return r

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Reading is immutable")

    # -- the value -------------------------------------------------------------------------
    @property
    def order(self) -> tuple[str, ...]:
        """Labels in ascending distance."""
        return self._order

    @property
    def ties(self) -> frozenset[int]:
        """1-based positions ``i`` where the ``i``-th and ``(i+1)``-th labels are tied."""
        return self._ties

    def __len__(self) -> int:
        return len(self._order)

    def __iter__(self) -> Any:
        return iter(self._order)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Reading):
            return NotImplemented
        return self._order == other._order and self._ties == other._ties

    def __hash__(self) -> int:
        return hash((self._order, self._ties))

    def __repr__(self) -> str:
        if not self._ties:
            return f"Reading({list(self._order)!r})"
        return f"Reading({list(self._order)!r}, ties={sorted(self._ties)!r})"

    def __str__(self) -> str:
        parts = [self._order[0]] if self._order else []
        for i in range(1, len(self._order)):
            parts.append(" = " if i in self._ties else " < ")
            parts.append(self._order[i])
        return "".join(parts)

    # -- queries ---------------------------------------------------------------------------
    @property
    def first(self) -> str:
        """FIRST(r): the closest landmark (the first of a tied group, if several)."""
        return self._order[0]

    @property
    def last(self) -> str:
        """LAST(r): the most distant landmark (the last of a tied group, if several)."""
        return self._order[-1]

    @property
    def is_strict(self) -> bool:
        """True when no two landmarks are equidistant."""
        return not self._ties

    def _groups_index(self) -> dict[str, int]:
        g = self._group
        if g is None:
            g = {}
            k = 0
            for i, lab in enumerate(self._order):
                if i and i not in self._ties:
                    k += 1
                g[lab] = k
            object.__setattr__(self, "_group", g)
        return g

    def position(self, label: str) -> int:
        """0-based index of ``label`` in :attr:`order`."""
        idx = self._index
        if idx is None:
            idx = {lab: i for i, lab in enumerate(self._order)}
            object.__setattr__(self, "_index", idx)
        try:
            return idx[label]
        except KeyError:
            raise KeyError(f"label {label!r} is not in this reading") from None

    def rank(self, label: str) -> int:
        """Number of landmarks strictly closer than ``label`` (tied labels share a rank)."""
        target = self._groups_index()[label]
        return sum(1 for v in self._groups_index().values() if v < target)

    def closer(self, a: str, b: str) -> bool:
        """True when ``a`` is strictly closer than ``b``."""
        g = self._groups_index()
        return g[a] < g[b]

    def equidistant(self, *labels: str) -> bool:
        """True when all ``labels`` are at the same distance from the robot."""
        if not self._ties and len(labels) > 1:
            first = labels[0]
            if any(lab != first for lab in labels):
                return False
        g = self._groups_index()
        return len({g[lab] for lab in labels}) <= 1

    def groups(self) -> tuple[tuple[str, ...], ...]:
        """The labels grouped by equal distance, nearest group first."""
        out: list[list[str]] = []
        for i, lab in enumerate(self._order):
            if i and i in self._ties:
                out[-1].append(lab)
            else:
                out.append([lab])
        return tuple(tuple(g) for g in out)

    def first_of(self, labels: Iterable[str]) -> str:
        """FIRST restricted to ``labels``: the closest of them."""
        return min(labels, key=self.position)

    def last_of(self, labels: Iterable[str]) -> str:
        """LAST restricted to ``labels`` (the paper's LAST_ABC): the most distant of them."""
        return max(labels, key=self.position)

    def restrict(self, labels: Iterable[str]) -> Reading:
        """The reading of the sub-sensor that sees only ``labels``.

        Lemma 5 of the paper: the reading for a subset of landmarks is exactly the
        corresponding subsequence of the full reading, ties included.
        """
        keep = set(labels)
        g = self._groups_index()
        missing = keep.difference(g)
        if missing:
            raise KeyError(f"labels not in this reading: {sorted(missing)}")
        order = tuple(lab for lab in self._order if lab in keep)
        ties = frozenset(i for i in range(1, len(order)) if g[order[i - 1]] == g[order[i]])
        return Reading._trusted(order, ties)

    def as_matrix(self, labels: Sequence[str] | None = None) -> list[list[int]]:
        """The ±1 matrix encoding of Section II-B.

        ``M[i][j] = +1`` when ``labels[i]`` is closer than or equidistant to ``labels[j]``,
        ``-1`` otherwise. ``labels`` defaults to the labels sorted.
        """
        labs = sorted(self._order) if labels is None else list(labels)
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
