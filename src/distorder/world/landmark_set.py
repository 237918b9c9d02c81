"""The value type: an immutable set of labelled landmarks, and the one error of bad input.

A :class:`Landmarks` holds labels and float coordinates (every float is an exact rational,
so nothing is lost). It knows its two text forms, CSV and JSON (:meth:`Landmarks.to_csv`,
:meth:`Landmarks.to_json`, :meth:`Landmarks.save`); reading files lives in
:mod:`~distorder.world.landmark_files`, general position in
:mod:`~distorder.world.position`, generators in :mod:`~distorder.world.layouts`.

Examples
--------
>>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
>>> L.labels, L["l2"]
(('l1', 'l2', 'l3'), (4.0, 0.0))
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["FORMATS", "LandmarkError", "Landmarks", "as_landmarks", "default_labels"]

FORMATS = (".csv", ".json")
"""The file types landmarks are written to and read from, by suffix."""


class LandmarkError(ValueError):
    """Invalid landmark input; the message names the culprits in one line.

    Examples
    --------
    >>> str(LandmarkError("landmarks l1, l2, l3 are collinear"))
    'landmarks l1, l2, l3 are collinear'
    """


def default_labels(n: int) -> list[str]:
    """``["l1", ..., "ln"]``, the paper's naming.

    Examples
    --------
    >>> default_labels(3)
    ['l1', 'l2', 'l3']
    """
    return [f"l{i}" for i in range(1, n + 1)]


@dataclass(frozen=True, eq=False)
class Landmarks:
    """An immutable set of labelled points in the plane.

    Attributes
    ----------
    labels
        One label per landmark, in order.
    xy
        The coordinates, an ``(n, 2)`` read-only float array.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)], labels=["a", "b", "c"])
    >>> L.labels, len(L)
    (('a', 'b', 'c'), 3)
    >>> L["b"]
    (4.0, 0.0)
    """

    labels: tuple[str, ...]
    xy: NDArray[np.float64]

    def __post_init__(self) -> None:
        xy = np.array(self.xy, dtype=np.float64, copy=True).reshape(-1, 2)
        xy.setflags(write=False)
        object.__setattr__(self, "xy", xy)
        object.__setattr__(self, "labels", tuple(str(lab) for lab in self.labels))
        if len(self.labels) != len(xy):
            raise LandmarkError(f"{len(self.labels)} labels for {len(xy)} points")
        object.__setattr__(
            self, "_index", {lab: i for i, lab in reversed(list(enumerate(self.labels)))}
        )

    @classmethod
    def from_points(
        cls, points: Iterable[Sequence[float]], labels: Iterable[str] | None = None
    ) -> Landmarks:
        """Landmarks from coordinates, labelled ``l1, l2, ...`` unless ``labels`` are given.

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)], ["a", "b", "c"])["c"]
        (0.0, 1.0)
        """
        pts = [(float(p[0]), float(p[1])) for p in points]
        labs = default_labels(len(pts)) if labels is None else [str(x) for x in labels]
        return cls(tuple(labs), np.array(pts, dtype=np.float64).reshape(-1, 2))

    def __len__(self) -> int:
        return len(self.labels)

    def __iter__(self) -> Iterator[tuple[str, float, float]]:
        for lab, (x, y) in zip(self.labels, self.xy.tolist(), strict=True):
            yield lab, x, y

    def __getitem__(self, label: str) -> tuple[float, float]:
        i = self.index(label)
        return float(self.xy[i, 0]), float(self.xy[i, 1])

    def index(self, label: str) -> int:
        """Position of ``label`` in :attr:`labels`.

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).index("l2")
        1
        """
        try:
            return self._index[label]  # type: ignore[attr-defined, no-any-return]
        except KeyError:
            raise KeyError(f"no landmark labelled {label!r}") from None

    def points(self) -> list[tuple[float, float]]:
        """Coordinates as a list of float pairs, in label order.

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).points()[1]
        (1.0, 0.0)
        """
        return [(float(x), float(y)) for x, y in self.xy.tolist()]

    def subset(self, labels: Iterable[str]) -> Landmarks:
        """The landmarks with the given labels, in the given order.

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).subset(["l3", "l1"]).labels
        ('l3', 'l1')
        """
        labs = list(labels)
        idx = [self.index(lab) for lab in labs]
        return Landmarks(tuple(labs), self.xy[idx])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Landmarks):
            return NotImplemented
        return self.labels == other.labels and np.array_equal(self.xy, other.xy)

    def __hash__(self) -> int:
        return hash((self.labels, self.xy.tobytes()))

    def __repr__(self) -> str:
        more = "..." if len(self) > 6 else ""
        return f"Landmarks(n={len(self)}, labels={list(self.labels[:6])}{more})"

    # -- the two text forms ----------------------------------------------------------------
    def to_records(self) -> list[dict[str, Any]]:
        """``[{"label": ..., "x": ..., "y": ...}, ...]`` (floats round-trip exactly).

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).to_records()[1]
        {'label': 'l2', 'x': 1.0, 'y': 0.0}
        """
        return [{"label": lab, "x": x, "y": y} for lab, x, y in self]

    def to_json(self, generated: dict[str, Any] | None = None) -> str:
        """The JSON document ``{"landmarks": [...]}``, with ``"generated": {...}`` when
        given (how a random set was made: its layout and seed; readers ignore it).

        Examples
        --------
        >>> import json
        >>> json.loads(Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).to_json())["landmarks"][2]
        {'label': 'l3', 'x': 0.0, 'y': 1.0}
        """
        doc: dict[str, Any] = {"landmarks": self.to_records()}
        if generated is not None:
            doc["generated"] = generated
        return json.dumps(doc, indent=1)

    def to_csv(self) -> str:
        """CSV with header ``label,x,y``; coordinates written with ``repr`` so they round-trip.

        Examples
        --------
        >>> print(Landmarks.from_points([(0, 0), (1, 0), (0, 0.1)]).to_csv(), end="")
        label,x,y
        l1,0.0,0.0
        l2,1.0,0.0
        l3,0.0,0.1
        """
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["label", "x", "y"])
        for lab, x, y in self:
            w.writerow([lab, repr(x), repr(y)])
        return buf.getvalue()

    def save(self, path: str | Path, generated: dict[str, Any] | None = None) -> None:
        """Write to ``path``: JSON for a ``.json`` suffix (with ``generated``, how the set
        was made, :meth:`to_json`), CSV for ``.csv``.

        Raises
        ------
        LandmarkError
            For any other suffix (nothing is written), naming the two that are supported.

        Examples
        --------
        >>> Landmarks.from_points([(0, 0), (1, 0), (0, 1)]).save("landmarks.txt")
        Traceback (most recent call last):
        ...
        distorder.world.landmark_set.LandmarkError: landmarks.txt: ... use .csv or .json
        """
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix not in FORMATS:
            kind = f"a {suffix!r} file" if suffix else "a file without a suffix"
            raise LandmarkError(
                f"{p}: cannot write landmarks to {kind}; use {' or '.join(FORMATS)}"
            )
        p.write_text(self.to_json(generated) if suffix == ".json" else self.to_csv())


def as_landmarks(landmarks: Landmarks | Iterable[Sequence[float]]) -> Landmarks:
    """``landmarks``, or the points given, labelled as :meth:`Landmarks.from_points` labels
    them (what :class:`~distorder.world.World` and :func:`~distorder.learn` take); anything
    else a ``TypeError`` saying what is expected (a list of points raised
    ``AttributeError: 'list' object has no attribute 'labels'``).

    Examples
    --------
    >>> as_landmarks([(0, 0), (1, 0), (0, 1)]).labels
    ('l1', 'l2', 'l3')
    >>> as_landmarks([(0, 0), (1, 0, 2), (0, 1)])
    Traceback (most recent call last):
    ...
    TypeError: landmarks[1]: (1, 0, 2) is not an (x, y) point
    >>> as_landmarks(5)
    Traceback (most recent call last):
    ...
    TypeError: landmarks: give a Landmarks or a sequence of (x, y) points, not int
    """
    if isinstance(landmarks, Landmarks):
        return landmarks
    if isinstance(landmarks, str | bytes | dict) or not isinstance(landmarks, Iterable):
        raise TypeError(
            "landmarks: give a Landmarks or a sequence of (x, y) points, not "
            f"{type(landmarks).__name__}"
        )
    points: list[tuple[float, float]] = []
    for k, p in enumerate(landmarks):
        try:
            x, y = p
            points.append((float(x), float(y)))
        except (TypeError, ValueError):
            raise TypeError(f"landmarks[{k}]: {p!r} is not an (x, y) point") from None
    return Landmarks.from_points(points)
