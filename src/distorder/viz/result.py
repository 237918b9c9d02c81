"""What the robot learned: the triangulation, the hull, a patrol set; errors in red (and,
with a noisy sensor, the edges the robot could not settle in amber).

The picture draws a verification, it does not make one: which edges are wrong comes from a
:class:`~distorder.world.verify.Verification` (the one :func:`distorder.learn` attaches to
its result, or one passed in), never from ground truth computed while drawing.

Examples
--------
>>> from distorder import learn, generate
>>> L = generate(10, seed=2)
>>> res = learn(L, "walk")
>>> artists = plot_result(L, res)
>>> [t.get_text() for t in artists[-1].get_texts()][:2]
['landmark', 'Delaunay edges (...)']
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from .._words import many
from ..robot.strategies.result import LearnResult, edge, edges_of, triple
from ..world.landmarks import Landmarks
from ..world.record import RunRecord
from ..world.verify import Verification, true_hull
from ._figure import drawn_landmarks, fit_figure, legend_outside, new_axes
from .labels import SIZES
from .preimages import label_axes, landmark_handle, plot_landmarks

__all__ = [
    "EDGE",
    "EDGE_WORDS",
    "GRAPH_BANDS",
    "ERROR",
    "HULL",
    "HULL_ROOM",
    "PROTECTED",
    "PROTECTED_WORDS",
    "UNSETTLED",
    "Found",
    "edges_found",
    "hull_margins",
    "noisy_words",
    "plot_protected",
    "plot_result",
    "wrong_edges",
]

ERROR = "#d62728"
"""The colour of what the verification found wrong."""
PROTECTED = "#c62828"
"""The rings around the protected landmarks ``M`` of a patrol, in every picture of one."""
PROTECTED_WORDS = "protected landmarks"
"""Their legend entry, in every picture of a patrol and in the HTML viewer (a user knows
them as the landmarks given to ``--protect``, not as the paper's ``M``)."""

HULL_ROOM = 34.0
"""The room (points) a picture with a hull leaves between the data and the frame at
least, for the labels outside the hull (matplotlib's 5% margin left a wide map 10 points
above and below)."""


def hull_margins(landmarks: Landmarks, long_side: float = 8.0) -> tuple[float, float]:
    """The x and y margins (shares of the extent, 5% at least) that leave :data:`HULL_ROOM`
    points around the landmarks on a fitted figure (whose long side is ``long_side``
    inches: :func:`~distorder.viz._figure.fit_figure`).

    Examples
    --------
    >>> wide = Landmarks.from_points([(0, 0), (70, 0), (35, 30)])
    >>> [round(m, 3) for m in hull_margins(wide)]
    [0.059, 0.138]
    """
    w, h = (float(v) or 1.0 for v in np.ptp(landmarks.xy, axis=0))
    per_point = max(w, h) / (72 * long_side)  # data units a point
    return max(0.05, HULL_ROOM * per_point / w), max(0.05, HULL_ROOM * per_point / h)


HULL = "#1565c0"
"""The colour of the hull cycle (in :data:`ERROR` where it differs from the true hull)."""
UNSETTLED = "#ff8f00"
"""The colour of the edges a noisy run could not settle."""
EDGE = "#555555"
"""The colour of a learned edge in an animation (GIF, MP4 and the HTML viewer alike)."""
GRAPH_BANDS = {
    "gabriel": ("Gabriel graph", "#74c476", 8.0),
    "rng": ("relative neighbourhood graph", "#f0e442", 5.0),
    "nn": ("nearest-neighbour graph", "#cc79a7", 2.5),
}
"""The proximity graphs ``learn --graphs`` learns, as bands beneath the Delaunay edges:
name, colour and width, the widest first. Each lies in the next (NN in RNG in Gabriel in
Delaunay), so an edge shows the band of every graph it is in: pink in yellow in green
(Okabe and Ito's yellow and reddish purple, told apart by colour-blind eyes too; the
RNG's light blue was taken for the hull's blue on hull edges)."""
EDGE_WORDS = {
    "learned": "Delaunay edge learned",
    "wrong": "learned, not Delaunay",
    "missing": "Delaunay, not learned (at the end)",
}
"""The legend's words for the edges an animation draws as they are found (GIF, MP4 and
the HTML viewer alike): learned, learned but wrong (in :data:`ERROR`), and, at the end,
those the robot did not learn (dashed, in :data:`ERROR`)."""


def noisy_words(sensor: dict[str, Any]) -> str:
    """A noisy sensor in a few words, for a legend.

    Examples
    --------
    >>> noisy_words({"model": "rssi", "sigma": 4.0, "polls": 9, "seed": 1})
    'rssi sensor, σ 4 dB, 9 polls, seed 1'
    >>> noisy_words({"model": "flip", "p": 0.05, "polls": 1, "seed": 0})
    'flip sensor, p 0.05, 1 poll, seed 0'
    """
    model = sensor.get("model", "exact")
    noise = f"σ {sensor.get('sigma', 0):g} dB" if model == "rssi" else f"p {sensor.get('p', 0):g}"
    k = sensor.get("polls", 1)
    return f"{model} sensor, {noise}, {many(k, 'poll')}, seed {sensor.get('seed', 0)}"


Edge = tuple[str, str]


def _lines(landmarks: Landmarks, edges: Iterable[Edge]) -> list[list[tuple[float, float]]]:
    return [[landmarks[a], landmarks[b]] for a, b in edges]


def wrong_edges(
    triangles: Iterable[Sequence[str]], verification: Verification
) -> tuple[set[Edge], set[Edge]]:
    """The learned edges that the true triangulation lacks (extra) and the true edges that
    the learned triangles lack (missing), from the verification's missing and extra
    triangles: the truth is the learned triangles less the extra, plus the missing.

    Examples
    --------
    >>> from distorder.world.verify import Verification
    >>> v = Verification(False, [["a", "b", "d"]], [["a", "b", "c"]], True, 0, "exact")
    >>> [sorted(e) for e in wrong_edges([("a", "b", "c")], v)]
    [[('a', 'c'), ('b', 'c')], [('a', 'd'), ('b', 'd')]]
    """
    learned = {tuple(sorted(t)) for t in triangles}
    truth = (learned - {tuple(sorted(t)) for t in verification.extra}) | {
        tuple(sorted(t)) for t in verification.missing
    }
    e_learned, e_truth = set(edges_of(learned)), set(edges_of(truth))  # type: ignore[arg-type]
    return e_learned - e_truth, e_truth - e_learned


class Found(NamedTuple):
    """A learned edge, the trajectory vertex at which it is found and whether it is wrong
    (learned, not Delaunay)."""

    a: str
    b: str
    vertex: int
    wrong: bool


def edges_found(record: RunRecord, result: Any) -> tuple[list[Found], list[Edge]]:
    """When an animation draws each learned edge: at the end of the first navigation to
    the circumcenter of a learned triangle that has it; and the Delaunay edges the result
    lacks (from its verification; none without one). An edge of no navigated triangle is
    not drawn.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> rec = RunRecord(navigations=[("c,a,b", 0, 4), ("a,b,d", 5, 9), ("b,c,d", 10, 12)])
    >>> res = SimpleNamespace(triangles=[("a", "b", "c"), ("b", "c", "d")], verification=None)
    >>> found, missing = edges_found(rec, res)
    >>> [(e.a, e.b, e.vertex) for e in found], missing
    ([('a', 'b', 4), ('a', 'c', 4), ('b', 'c', 4), ('b', 'd', 12), ('c', 'd', 12)], [])
    """
    verification = getattr(result, "verification", None)
    extra: set[Edge] = set()
    missing: list[Edge] = []
    if verification is not None and result is not None:
        extra, lost = wrong_edges(result.triangles, verification)
        missing = sorted(lost)
    found: list[Found] = []
    if result is not None and getattr(result, "triangles", None):
        tris = {triple(*t) for t in result.triangles}
        seen: set[Edge] = set()
        for name, _start, end in record.navigations:
            t = tuple(sorted(name.split(",")))
            if t in tris:
                for e in edges_of([t]):
                    if e not in seen:
                        seen.add(e)
                        found.append(Found(e[0], e[1], end, e in extra))
    return found, missing


def plot_protected(
    landmarks: Landmarks, protect: Sequence[str], ax: Axes, colour: str = PROTECTED
) -> tuple[Any, Line2D]:
    """Rings around the protected landmarks ``M`` of a patrol, and their legend entry.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    >>> plot_protected(L, ["l3"], new_axes())[1].get_label()
    'protected landmarks'
    """
    P = landmarks.subset(protect)
    ring = ax.scatter(
        P.xy[:, 0],
        P.xy[:, 1],
        s=150,
        facecolors="none",
        edgecolors=colour,
        linewidths=2,
        zorder=6,
    )
    handle = Line2D([], [], marker="o", mfc="none", mec=colour, ls="", ms=10, label=PROTECTED_WORDS)
    return ring, handle


def plot_result(
    landmarks: Landmarks,
    result: LearnResult | None = None,
    ax: Axes | None = None,
    *,
    triangles: Iterable[Sequence[str]] | None = None,
    hull: Sequence[str] | None = None,
    verification: Verification | None = None,
    patrol: Sequence[str] | None = None,
    protect: Sequence[str] = (),
    graphs: Mapping[str, Iterable[Sequence[str]]] | None = None,
    xlabel: str | None = None,
    ylabel: str | None = None,
) -> list[Any]:
    """Draw learned Delaunay edges, the hull cycle and, if given, a patrol set ``W`` with
    its hull around the protected landmarks ``M`` and learned proximity graphs.

    Parameters
    ----------
    landmarks
        The landmarks.
    result
        A learned result; its triangles, hull and (if attached) verification are drawn.
    ax
        Where to draw; a new figure fitted to the landmarks by default.
    triangles, hull
        Draw these instead of the result's.
    verification
        What is wrong, drawn in red: extra edges solid, missing edges dashed, a hull that
        differs. By default ``result.verification``; with none, nothing is marked wrong
        and the legend says the result is unverified. A noisy run's result also has its
        unsettled edges on an amber band beneath, and its sensor and edge F1 in the legend.
    patrol, protect
        A patrol set ``W`` (its hull filled) and the landmarks it protects.
    graphs
        Proximity graphs by name (``"nn"``, ``"gabriel"``, ``"rng"``: :data:`GRAPH_BANDS`),
        their edges as pairs of labels: each a band beneath the Delaunay edges.
    xlabel, ylabel
        Axis names; by default what a shipped sample's axes measure (longitude, latitude),
        none for sets without units.

    Returns
    -------
    list
        The artists drawn, the legend last. The legend sits outside the data, on the right.

    Examples
    --------
    >>> from distorder.world.verify import verify_triangulation
    >>> from distorder.world.landmarks import generate
    >>> L = generate(8, seed=1)
    >>> wrong = [("l1", "l2", "l3")]
    >>> legend = plot_result(L, triangles=wrong, verification=verify_triangulation(L, wrong))[-1]
    >>> [t.get_text() for t in legend.get_texts() if ":" in t.get_text()]
    ['extra edges: learned, not Delaunay (1)', 'missing edges: Delaunay, not learned (13)']
    """
    ax = ax or new_axes()
    given = landmarks  # drawn as shift_for says: from a point near them, in units that fit
    landmarks, shift = drawn_landmarks(given)
    tris = [
        tuple(sorted(t))
        for t in (triangles if triangles is not None else (result.triangles if result else []))
    ]
    cyc = list(hull if hull is not None else (result.hull if result else []))
    if verification is None and result is not None and triangles is None:
        verification = result.verification
    learned = set(edges_of(tris))  # type: ignore[arg-type]
    extra, missing = wrong_edges(tris, verification) if verification else (set(), set())
    artists: list[Any] = []
    handles: list[Any] = [landmark_handle()]
    good = sorted(learned - extra)
    lc = LineCollection(_lines(landmarks, good), colors="0.25", linewidths=0.9, zorder=2)
    ax.add_collection(lc)
    artists.append(lc)
    name = "learned edges" if extra or missing else "Delaunay edges"  # a wrong guess is no DT
    handles.append(Line2D([], [], color="0.25", lw=1, label=f"{name} ({len(learned)})"))
    for edges, style, text in (
        (extra, "-", f"extra edges: learned, not Delaunay ({len(extra)})"),
        (missing, "--", f"missing edges: Delaunay, not learned ({len(missing)})"),
    ):
        if edges:
            artists.append(
                ax.add_collection(
                    LineCollection(
                        _lines(landmarks, sorted(edges)),
                        colors=ERROR,
                        linewidths=2.0,
                        linestyles=style,
                        zorder=4,
                    )
                )
            )
            handles.append(Line2D([], [], color=ERROR, lw=2, ls=style, label=text))
    for name, (words, colour, width) in GRAPH_BANDS.items():
        if graphs is None or name not in graphs:
            continue
        g = sorted({edge(a, b) for a, b in graphs[name]})
        bands = LineCollection(
            _lines(landmarks, g), colors=colour, linewidths=width, capstyle="round", zorder=1.6
        )
        artists.append(ax.add_collection(bands))
        handles.append(Line2D([], [], color=colour, lw=width, label=f"{words} ({len(g)})"))
    extra_info = result.extra if result is not None and triangles is None else {}
    unsettled = sorted({edge(a, b) for a, b, *_ in extra_info.get("unsettled", [])})
    if unsettled:  # a noisy run's edges that its votes could not settle: a band beneath,
        # so that an unsettled edge that is also extra or missing still shows its red line
        alpha = 0.45
        artists.append(
            ax.add_collection(
                LineCollection(
                    _lines(landmarks, unsettled),
                    colors=UNSETTLED,
                    linewidths=6.0,
                    alpha=alpha,
                    capstyle="round",
                    zorder=1.5,
                )
            )
        )
        handles.append(
            Line2D(
                [],
                [],
                color=UNSETTLED,
                lw=6.0,
                alpha=alpha,
                solid_capstyle="round",
                label=f"unsettled ({len(unsettled)})",
            )
        )
    scores = extra_info.get("scores")
    if scores is not None and extra_info.get("sensor", {}).get("model", "exact") != "exact":
        e = scores["edges"]
        handles.append(
            Line2D(
                [],
                [],
                ls="",
                label=f"{noisy_words(extra_info['sensor'])}\nedge F1 {e['f1']:.3f} "
                f"(precision {e['precision']:.3f}, recall {e['recall']:.3f})",
            )
        )
    if cyc:
        ok = verification is None or verification.hull_matches
        colour = HULL if ok else ERROR
        ring = [landmarks[x] for x in cyc] + [landmarks[cyc[0]]]
        artists.append(
            ax.plot(*zip(*ring, strict=True), color=colour, lw=2.4, zorder=3, alpha=0.8)[0]
        )
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                lw=2.4,
                label="convex hull" + ("" if ok else " (differs from the true hull)"),
            )
        )
    if patrol:  # as the patrol's own pictures draw it (tasks imports this module)
        from .tasks import plot_patrol_set

        drawn, entry = plot_patrol_set(landmarks, patrol, true_hull(given, patrol), ax)
        artists.extend(drawn)
        handles.append(entry)
    artists.extend(plot_landmarks(landmarks, ax, sizes=SIZES, hull=cyc))
    if protect:
        ring, handle = plot_protected(landmarks, protect, ax)
        artists.append(ring)
        handles.append(handle)
    if verification is None:
        handles.append(Line2D([], [], ls="", label="(not verified: no errors marked)"))
    ax.set_aspect("equal")
    if cyc:  # room between the hull and the frame for the labels outside it
        ax.margins(*hull_margins(landmarks))
    ax.autoscale_view()
    label_axes(ax, given, xlabel, ylabel)
    if shift is not None:
        shift.name_axes(ax)
    artists.append(legend_outside(ax, handles))
    fit_figure(ax)
    return artists
