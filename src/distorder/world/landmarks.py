"""Labelled landmarks: load, write, validate exactly, generate.

The paper assumes landmarks in *general position* (Section II-A): no three collinear, no four
cocircular, no landmark equidistant from two others. :func:`validate` decides these exactly
(rational arithmetic behind floating-point filters), in ``O(n^2 log n)`` float work plus exact
checks of the few near-degenerate candidates, so that thousands of landmarks validate in
seconds. Four cocircular points are rejected when their circle is empty (they make the
Delaunay triangulation ambiguous); a non-empty circle through four points is harmless.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .predicates import compare_distance, orient


class LandmarkError(ValueError):
    """Invalid landmark input; the message names the culprits in one line."""


@dataclass(frozen=True, eq=False)
class Landmarks:
    """An immutable set of labelled points in the plane.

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
        """Landmarks from coordinates, labelled ``l1, l2, ...`` unless ``labels`` are given."""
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
        """Position of ``label`` in :attr:`labels`."""
        try:
            return self._index[label]  # type: ignore[attr-defined, no-any-return]
        except KeyError:
            raise KeyError(f"no landmark labelled {label!r}") from None

    def points(self) -> list[tuple[float, float]]:
        """Coordinates as a list of float pairs, in label order."""
        return [(float(x), float(y)) for x, y in self.xy.tolist()]

    def subset(self, labels: Iterable[str]) -> Landmarks:
        """The landmarks with the given labels, in the given order."""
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

    # -- serialisation ---------------------------------------------------------------------
    def to_records(self) -> list[dict[str, Any]]:
        """``[{"label": ..., "x": ..., "y": ...}, ...]`` (floats round-trip exactly)."""
        return [{"label": lab, "x": x, "y": y} for lab, x, y in self]

    def to_json(self) -> str:
        """The JSON document ``{"landmarks": [...]}``."""
        return json.dumps({"landmarks": self.to_records()}, indent=1)

    def to_csv(self) -> str:
        """CSV with header ``label,x,y``; coordinates written with ``repr`` so they round-trip."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["label", "x", "y"])
        for lab, x, y in self:
            w.writerow([lab, repr(x), repr(y)])
        return buf.getvalue()

    def save(self, path: str | Path) -> None:
        """Write to ``path``: JSON when it ends in ``.json``, CSV otherwise."""
        p = Path(path)
        p.write_text(self.to_json() if p.suffix.lower() == ".json" else self.to_csv())


def default_labels(n: int) -> list[str]:
    """``["l1", ..., "ln"]``, the paper's naming."""
    return [f"l{i}" for i in range(1, n + 1)]


# -- loading ----------------------------------------------------------------------------------
def _number(text: Any, where: str) -> float:
    if isinstance(text, bool) or text is None:
        raise LandmarkError(f"{where}: {text!r} is not a number")
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise LandmarkError(f"{where}: {text!r} is not a number") from None
    if not math.isfinite(v):
        raise LandmarkError(f"{where}: coordinate {text!r} is not finite")
    return v


def parse_csv(text: str, source: str = "<csv>") -> Landmarks:
    """Parse CSV with a header naming ``x`` and ``y`` and optionally ``label`` or ``name``."""
    rows = [r for r in csv.reader(io.StringIO(text)) if any(c.strip() for c in r)]
    if not rows:
        raise LandmarkError(f"{source}: empty file")
    header = [h.strip().lower() for h in rows[0]]
    if "x" not in header or "y" not in header:
        raise LandmarkError(f"{source}: header must name columns 'x' and 'y' (got {rows[0]!r})")
    ix, iy = header.index("x"), header.index("y")
    il = (
        header.index("label")
        if "label" in header
        else (header.index("name") if "name" in header else None)
    )
    pts: list[tuple[float, float]] = []
    labs: list[str] = []
    for k, row in enumerate(rows[1:], start=2):
        if len(row) < len(header):
            raise LandmarkError(f"{source}:{k}: expected {len(header)} fields, got {len(row)}")
        pts.append(
            (_number(row[ix].strip(), f"{source}:{k}"), _number(row[iy].strip(), f"{source}:{k}"))
        )
        if il is not None:
            lab = row[il].strip()
            if not lab:
                raise LandmarkError(f"{source}:{k}: empty label")
            labs.append(lab)
    return Landmarks.from_points(pts, labs if il is not None else None)


def parse_json(text: str, source: str = "<json>") -> Landmarks:
    """Parse ``{"landmarks": [{"label": ..., "x": ..., "y": ...}, ...]}`` (label optional)."""
    if not text.strip():
        raise LandmarkError(f"{source}: empty file")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise LandmarkError(f"{source}: malformed JSON ({e.msg} at line {e.lineno})") from None
    items = doc.get("landmarks") if isinstance(doc, dict) else None
    if not isinstance(items, list):
        raise LandmarkError(f"{source}: expected an object with a list 'landmarks'")
    pts: list[tuple[float, float]] = []
    labs: list[str] = []
    for k, item in enumerate(items):
        where = f"{source}: landmarks[{k}]"
        if not isinstance(item, dict) or "x" not in item or "y" not in item:
            raise LandmarkError(f"{where}: expected an object with 'x' and 'y'")
        pts.append((_number(item["x"], where), _number(item["y"], where)))
        lab = item.get("label", item.get("name"))
        labs.append(str(lab) if lab is not None else f"l{k + 1}")
    return Landmarks.from_points(pts, labs)


def load(path: str | Path, *, check: bool = True) -> Landmarks:
    """Load landmarks from a CSV or JSON file and (by default) :func:`validate` them.

    ``sample:NAME`` loads the shipped set :func:`sample` ``(NAME)`` instead.

    Raises
    ------
    LandmarkError
        With a one-line message naming the file and the problem.
    """
    if isinstance(path, str) and path.startswith("sample:") and not Path(path).exists():
        return sample(path.removeprefix("sample:"))
    p = Path(path)
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise LandmarkError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise LandmarkError(f"{p}: cannot read ({e.__class__.__name__})") from None
    stripped = text.lstrip()
    if p.suffix.lower() == ".json" or stripped.startswith("{"):
        L = parse_json(text, str(p))
    else:
        L = parse_csv(text, str(p))
    if check:
        validate(L, source=str(p))
    return L


SAMPLES = {
    "european-capitals": "49 capitals of Europe and its neighbours, from Reykjavik to Baku: "
    "x = longitude, y = latitude in degrees (an equirectangular map), rounded to 0.01 degree",
}
"""The landmark sets shipped with distorder, by name, with what they are."""


def sample(name: str) -> Landmarks:
    """A real-world landmark set shipped with distorder (see :data:`SAMPLES`), validated.

    Examples
    --------
    >>> L = sample("european-capitals")
    >>> len(L), L["Paris"]
    (49, (2.35, 48.86))
    """
    if name not in SAMPLES:
        raise LandmarkError(f"unknown sample {name!r}; choose one of {', '.join(SAMPLES)}")
    text = resources.files("distorder.world").joinpath("data", f"{name}.csv").read_text()
    return validate(parse_csv(text, f"sample:{name}"), source=f"sample:{name}")


# -- validation -------------------------------------------------------------------------------
def _names(L: Landmarks, idx: Iterable[int]) -> str:
    return ", ".join(L.labels[i] for i in idx)


def validate(L: Landmarks, *, source: str = "landmarks") -> Landmarks:
    """Check the input assumptions of the paper exactly; return ``L`` or raise.

    Checks, in order: at least 3 landmarks, unique labels, finite coordinates, distinct
    positions, no three collinear, no landmark equidistant from two others, and no four
    cocircular on an empty circle.

    Raises
    ------
    LandmarkError
        Naming the first violation found and the landmarks involved.
    """
    n = len(L)
    if n < 3:
        raise LandmarkError(f"{source}: need at least 3 landmarks, got {n}")
    seen: dict[str, int] = {}
    for lab in L.labels:
        if not lab:
            raise LandmarkError(f"{source}: empty label")
        if lab in seen:
            raise LandmarkError(f"{source}: duplicate label {lab!r}")
        seen[lab] = 1
    if not np.isfinite(L.xy).all():
        bad = int(np.flatnonzero(~np.isfinite(L.xy).all(axis=1))[0])
        raise LandmarkError(f"{source}: landmark {L.labels[bad]} has a non-finite coordinate")
    pos: dict[tuple[float, float], int] = {}
    for i, (x, y) in enumerate(L.xy.tolist()):
        j = pos.setdefault((x, y), i)
        if j != i:
            raise LandmarkError(
                f"{source}: landmarks {_names(L, (j, i))} share position ({x!r}, {y!r})"
            )
    trio = find_collinear(L)
    if trio is not None:
        raise LandmarkError(
            f"{source}: landmarks {_names(L, trio)} are collinear (general position)"
        )
    trio = find_equidistant(L)
    if trio is not None:
        a, b, c = trio
        raise LandmarkError(
            f"{source}: landmark {L.labels[a]} is equidistant from {_names(L, (b, c))} "
            "(general position)"
        )
    quad = find_empty_cocircular(L)
    if quad is not None:
        raise LandmarkError(
            f"{source}: landmarks {_names(L, quad)} are cocircular on an empty circle "
            "(general position)"
        )
    return L


def _near_runs(values: NDArray[np.float64], tol: NDArray[np.float64]) -> Iterator[tuple[int, int]]:
    """Pairs of positions (in sorted order) whose values differ by at most ``tol``."""
    d = np.diff(values)
    for k in np.flatnonzero(d <= tol[:-1]).tolist():
        # extend to every member of the run of near-equal values
        j = k + 1
        while j < len(values) and values[j] - values[k] <= tol[k]:
            yield k, j
            j += 1


def find_collinear(L: Landmarks) -> tuple[int, int, int] | None:
    """Three collinear landmarks (exactly), or None. ``O(n^2 log n)``.

    For each landmark ``i`` the directions to all others are sorted by angle modulo pi; a
    collinear triple has exactly equal directions, hence float angles within a few ulps (a
    float subtraction is correctly rounded relative to the exact difference). Candidates in
    near-equal runs are decided with the exact :func:`~distorder.world.predicates.orient`.
    """
    xy = L.xy
    pts = L.points()
    n = len(pts)
    for i in range(n):
        d = xy - xy[i]
        ang = np.arctan2(d[:, 1], d[:, 0]) % np.pi
        ang[i] = np.inf
        order = np.argsort(ang)[: n - 1]
        vals = ang[order]
        tol = np.full(len(vals), 1e-12)
        for a, b in _near_runs(vals, tol):
            j, k = int(order[a]), int(order[b])
            if orient(pts[i], pts[j], pts[k]) == 0:
                return tuple(sorted((i, j, k)))  # type: ignore[return-value]
        # the wrap-around at angle 0 == pi
        if len(vals) > 1 and vals[0] + np.pi - vals[-1] <= 1e-12:
            j, k = int(order[0]), int(order[-1])
            if orient(pts[i], pts[j], pts[k]) == 0:
                return tuple(sorted((i, j, k)))  # type: ignore[return-value]
    return None


def find_equidistant(L: Landmarks) -> tuple[int, int, int] | None:
    """``(a, b, c)`` with landmark ``a`` exactly equidistant from ``b`` and ``c``, or None."""
    xy = L.xy
    pts = L.points()
    n = len(pts)
    for a in range(n):
        d = xy - xy[a]
        sq = d[:, 0] ** 2 + d[:, 1] ** 2
        sq[a] = np.inf
        order = np.argsort(sq)[: n - 1]
        vals = sq[order]
        for i, j in _near_runs(vals, vals * 1e-12):
            b, c = int(order[i]), int(order[j])
            if compare_distance(pts[a], pts[b], pts[c]) == 0:
                return a, b, c
    return None


def find_empty_cocircular(L: Landmarks) -> tuple[int, int, int, int] | None:
    """Four landmarks on a common circle with no landmark inside, or None.

    Built on the exact Delaunay triangulation: such a quadruple exists if and only if some
    edge of it has its two opposite vertices exactly cocircular with its endpoints.
    """
    from .delaunay import exact_delaunay

    return exact_delaunay(L.points()).degenerate


# -- generation -------------------------------------------------------------------------------
LAYOUTS = ("uniform", "clustered", "circle")


def generate(
    n: int, *, seed: int | None = None, layout: str = "uniform", size: float = 100.0
) -> Landmarks:
    """Random landmarks in general position (guaranteed by rejection).

    Parameters
    ----------
    n
        Number of landmarks (at least 3).
    seed
        Seed of numpy's default generator; the same seed gives the same set.
    layout
        ``uniform`` in a ``size x size`` square, ``clustered`` around a few Gaussian centres,
        or ``circle``: near a circle of diameter ``size`` (points in convex position when
        the radial jitter is small).

    Examples
    --------
    >>> L = generate(10, seed=1)
    >>> len(L), L.labels[0]
    (10, 'l1')
    """
    if n < 3:
        raise LandmarkError(f"need at least 3 landmarks, got {n}")
    if layout not in LAYOUTS:
        raise LandmarkError(f"unknown layout {layout!r}; choose one of {', '.join(LAYOUTS)}")
    rng = np.random.default_rng(seed)

    def draw(m: int) -> NDArray[np.float64]:
        if layout == "uniform":
            return rng.uniform(0.0, size, size=(m, 2))
        if layout == "clustered":
            k = max(1, round(math.sqrt(n) / 2))
            centres = rng.uniform(0.15 * size, 0.85 * size, size=(k, 2))
            which = rng.integers(0, k, size=m)
            return centres[which] + rng.normal(0.0, 0.06 * size, size=(m, 2))
        # an ellipse close to a circle: strictly convex, so the points are in convex
        # position, yet (unlike a circle) without four cocircular points
        theta = rng.uniform(0.0, 2 * math.pi, size=m)
        r = 0.5 * size
        return np.column_stack(
            [0.5 * size + r * np.cos(theta), 0.5 * size + 0.9 * r * np.sin(theta)]
        )

    pts = draw(n)
    labels = tuple(default_labels(n))
    for _ in range(1000):
        L = Landmarks(labels, pts)
        try:
            validate(L)
            return L
        except LandmarkError:
            pass
        culprit = _first_culprit(L)
        pts = pts.copy()
        pts[culprit] = draw(1)[0]
    raise LandmarkError("could not generate landmarks in general position")  # pragma: no cover


def _first_culprit(L: Landmarks) -> int:
    pos: dict[tuple[float, float], int] = {}
    for i, p in enumerate(L.xy.tolist()):
        if tuple(p) in pos:
            return i
        pos[(p[0], p[1])] = i
    for found in (find_collinear(L), find_equidistant(L), find_empty_cocircular(L)):
        if found is not None:
            return max(found)
    return len(L) - 1  # pragma: no cover


# -- the embedded default set -----------------------------------------------------------------
_DEFAULT = [
    ("A", 12.0, 14.0),
    ("B", 47.0, 6.0),
    ("C", 83.0, 17.0),
    ("D", 29.0, 41.0),
    ("E", 62.0, 33.0),
    ("F", 91.0, 52.0),
    ("G", 8.0, 63.0),
    ("H", 44.0, 71.0),
    ("I", 71.0, 79.0),
    ("J", 23.0, 92.0),
    ("K", 56.0, 53.0),
    ("L", 95.0, 94.0),
]


def default_landmarks() -> Landmarks:
    """The fixed set of twelve landmarks ``A..L`` that ``distorder demo`` uses."""
    return Landmarks(tuple(r[0] for r in _DEFAULT), np.array([r[1:] for r in _DEFAULT]))
