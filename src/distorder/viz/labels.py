"""Labels that do not pile up: placed when the figure is drawn, never over one another.

Each label tries a few spots around its point (upper right first), at a few font sizes
(smaller where it is crowded); the first spot inside the axes that overlaps no label placed
before and no point is taken, and a label with no free spot is left out. Crowded points
choose first, so isolated points, which have room anywhere, make way. The layout is redone
whenever the view, the size or the resolution changes.

Examples
--------
>>> import numpy as np
>>> from distorder.viz import new_axes
>>> ax = new_axes(3, 3)
>>> ax.set_xlim(-1, 11); ax.set_ylim(-1, 11)  # doctest: +ELLIPSIS
(...)
>>> xy = np.array([[0.0, 0.0], [10.0, 10.0], [10.0, 9.99], [10.0, 9.98]])
>>> labels = add_labels(ax, ["a", "b", "c", "d"], xy)
>>> ax.figure.canvas.draw()
>>> labels.shown >= 3, labels.shown + len(labels.omitted) == 4
(True, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib import patheffects
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backend_bases import RendererBase
from matplotlib.text import Text
from matplotlib.transforms import Bbox, IdentityTransform
from numpy.typing import NDArray
from shapely.geometry import Polygon, box

__all__ = ["AROUND", "CENTRE", "Labels", "add_labels"]

Spot = tuple[float, float, str, str]  # offset in points, horizontal and vertical alignment
AROUND: tuple[Spot, ...] = (
    (4, 4, "left", "bottom"),
    (-4, 4, "right", "bottom"),
    (4, -4, "left", "top"),
    (-4, -4, "right", "top"),
    (6, 0, "left", "center"),
    (-6, 0, "right", "center"),
    (0, 6, "center", "bottom"),
    (0, -6, "center", "top"),
)
"""Spots around a point, tried in this order."""
CENTRE: tuple[Spot, ...] = ((0, 0, "center", "center"),)
"""A label centred on its anchor (for labels inside regions)."""

Box = tuple[float, float, float, float]


class Labels(Artist):
    """Text labels at data points, laid out at draw time (see the module's docstring).

    Parameters
    ----------
    texts, xy
        The labels and their anchors in data coordinates, ``(n, 2)``.
    sizes
        Font sizes in points, tried largest first.
    spots
        Where a label may sit relative to its anchor (:data:`AROUND` or :data:`CENTRE`).
    obstacles
        Points (data coordinates) no label may cover, each a disc of ``radius`` points;
        by default the anchors themselves.
    within
        For each label, a region (data coordinates) the label must fit inside, or None.
    text
        Further :class:`matplotlib.text.Text` properties (colour, weight, ...).

    Examples
    --------
    >>> import numpy as np
    >>> from distorder.viz import new_axes
    >>> ax = new_axes(2, 2)
    >>> text = "a label far too long to fit in so small a picture, even at six points"
    >>> labels = add_labels(ax, [text], np.array([[0.5, 0.5]]))
    >>> ax.figure.canvas.draw()
    >>> labels.omitted == [text], labels.shown
    (True, 0)
    """

    def __init__(
        self,
        texts: Sequence[str],
        xy: NDArray[np.float64],
        *,
        sizes: Sequence[float] = (8.0, 7.0, 6.0),
        spots: Sequence[Spot] = AROUND,
        obstacles: NDArray[np.float64] | None = None,
        radius: float = 3.0,
        within: Sequence[Polygon | None] | None = None,
        zorder: float = 6,
        **text: Any,
    ) -> None:
        super().__init__()
        self.texts = list(texts)
        self.xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        self.sizes, self.spots = list(sizes), list(spots)
        self.obstacles = self.xy if obstacles is None else np.asarray(obstacles).reshape(-1, 2)
        self.radius = radius
        self.within = list(within) if within is not None else [None] * len(self.texts)
        # a white halo keeps a label readable where it crosses a line
        halo = [patheffects.withStroke(linewidth=2.2, foreground="white")]
        self.text_props = {"color": "black", "path_effects": halo} | text
        self.set_zorder(zorder)
        self._key: tuple[Any, ...] | None = None
        self._placed: list[tuple[Text, Box]] = []
        self._extent: dict[tuple[str, float], tuple[float, float]] = {}
        self.omitted: list[str] = []

    @property
    def shown(self) -> int:
        """How many labels the last layout placed."""
        return len(self._placed)

    @property
    def boxes(self) -> list[Box]:
        """The display-space boxes ``(x0, y0, x1, y1)`` of the labels the last layout placed."""
        return [b for _, b in self._placed]

    def _measure(self, s: str, size: float, renderer: RendererBase) -> tuple[float, float]:
        key = (s, size)
        if key not in self._extent:
            t = Text(0, 0, s, fontsize=size, **self.text_props)
            t.set_figure(self.get_figure(root=True))  # type: ignore[arg-type]
            bb = t.get_window_extent(renderer)
            self._extent[key] = (bb.width, bb.height)
        return self._extent[key]

    def _layout(self, renderer: RendererBase) -> list[tuple[Text, Box]]:
        ax = self.axes
        assert ax is not None
        key = (
            tuple(ax.transData.get_matrix().ravel().tolist()),
            tuple(ax.bbox.bounds),
            _px(renderer),
        )
        if key == self._key:
            return self._placed
        self._key, self._placed, self._extent = key, [], {}
        px = _px(renderer)
        anchors = ax.transData.transform(self.xy) if len(self.xy) else self.xy
        obst = ax.transData.transform(self.obstacles) if len(self.obstacles) else self.obstacles
        r = self.radius * px
        frame = ax.bbox
        to_data = ax.transData.inverted()
        # crowded anchors choose first: count the others within 40 points
        if len(anchors) > 1:
            d = np.hypot(*(anchors[:, None, :] - anchors[None, :, :]).transpose(2, 0, 1))
            crowd = (d < 40 * px).sum(axis=1)
        else:
            crowd = np.zeros(len(anchors), dtype=int)
        order = sorted(range(len(self.texts)), key=lambda i: (-int(crowd[i]), i))
        boxes: list[Box] = []
        self.omitted = []
        for i in order:
            ax_, ay_ = float(anchors[i, 0]), float(anchors[i, 1])
            found = None
            for size in self.sizes:
                w, h = self._measure(self.texts[i], size, renderer)
                for dx, dy, ha, va in self.spots:
                    x = ax_ + dx * px
                    y = ay_ + dy * px
                    x0 = x - {"left": 0.0, "center": w / 2, "right": w}[ha]
                    y0 = y - {"bottom": 0.0, "center": h / 2, "top": h}[va]
                    b = (x0 - 1, y0 - 1, x0 + w + 1, y0 + h + 1)
                    if not _fits(b, frame.bounds, boxes, obst, r):
                        continue
                    region = self.within[i]
                    if region is not None:
                        (u0, v0), (u1, v1) = to_data.transform([(b[0], b[1]), (b[2], b[3])])
                        if not region.contains(box(u0, v0, u1, v1)):
                            continue
                    found = (x, y, ha, va, size, b)
                    break
                if found:
                    break
            if found is None:
                self.omitted.append(self.texts[i])
                continue
            x, y, ha, va, size, b = found
            t = Text(
                x,
                y,
                self.texts[i],
                fontsize=size,
                ha=ha,
                va=va,
                transform=IdentityTransform(),
                **self.text_props,
            )
            t.set_figure(self.get_figure(root=True))  # type: ignore[arg-type]
            boxes.append(b)
            self._placed.append((t, b))
        return self._placed

    def draw(self, renderer: RendererBase) -> None:
        if not self.get_visible():
            return
        for t, _ in self._layout(renderer):
            t.draw(renderer)

    def get_window_extent(self, renderer: RendererBase | None = None) -> Bbox:
        if renderer is None:
            return Bbox.null()
        placed = self._layout(renderer)
        if not placed:
            return Bbox.null()
        bs = np.array([b for _, b in placed])
        return Bbox([[bs[:, 0].min(), bs[:, 1].min()], [bs[:, 2].max(), bs[:, 3].max()]])


def _px(renderer: RendererBase) -> float:
    """Pixels per point."""
    return float(renderer.points_to_pixels(1.0))  # type: ignore[arg-type]


def _fits(
    b: Box,
    frame: tuple[float, float, float, float],
    boxes: list[Box],
    obstacles: NDArray[np.float64],
    r: float,
) -> bool:
    fx, fy, fw, fh = frame
    if b[0] < fx or b[1] < fy or b[2] > fx + fw or b[3] > fy + fh:
        return False
    for o in boxes:
        if b[0] < o[2] and o[0] < b[2] and b[1] < o[3] and o[1] < b[3]:
            return False
    if len(obstacles):
        cx = np.clip(obstacles[:, 0], b[0], b[2])
        cy = np.clip(obstacles[:, 1], b[1], b[3])
        if bool((np.hypot(obstacles[:, 0] - cx, obstacles[:, 1] - cy) < r).any()):
            return False
    return True


def add_labels(ax: Axes, texts: Sequence[str], xy: NDArray[np.float64], **kw: Any) -> Labels:
    """Add a :class:`Labels` artist to ``ax`` and return it (keywords as for ``Labels``;
    see the examples there and in the module)."""
    labels = Labels(texts, xy, **kw)
    ax.add_artist(labels)
    return labels
