"""Headless figures: matplotlib's Agg canvas, no pyplot state, no display needed.

A figure made by :func:`new_axes` without a size is *fitted*: the plot drawn on it sizes it
to its data (:func:`fit_figure`), so a wide map gets a wide picture, with room on the right
for a legend outside the data. :func:`save` writes at least :data:`MIN_PIXELS` on the long
side unless given a ``dpi``.

Examples
--------
>>> ax = new_axes()
>>> _ = ax.plot([0, 4], [0, 1])
>>> fit_figure(ax, legend=False)
>>> w, h = ax.figure.get_size_inches()
>>> bool(w > 2 * h)
True
"""

from __future__ import annotations

import math
import os
import re
import secrets
import signal
import stat
import warnings
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from decimal import Decimal
from fractions import Fraction
from functools import cache
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from matplotlib import rcParams
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure, FigureBase
from matplotlib.legend import Legend
from matplotlib.text import Text
from numpy.typing import NDArray

from .._signals import sigterm_raises
from ..world.landmarks import Landmarks

__all__ = [
    "FALLBACK_FONTS",
    "MIN_PIXELS",
    "STEPS",
    "MissingGlyphs",
    "Shift",
    "atomic_path",
    "fallback_fonts",
    "figure_of",
    "fit_figure",
    "legend_outside",
    "new_axes",
    "new_figure",
    "drawn_landmarks",
    "glyph_notice",
    "save",
    "shift_for",
    "with_fallbacks",
]

MIN_PIXELS = 800
"""The long side of a saved picture, in pixels, when no ``dpi`` is given."""

_FIT = "distorder:fit"  # the label of a figure that its first plot may size


def new_figure(width: float = 6.4, height: float = 6.0, dpi: int = 100) -> Figure:
    """A figure on an Agg canvas (renders without a display).

    Examples
    --------
    >>> new_figure(4, 3).get_size_inches().tolist()
    [4.0, 3.0]
    """
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def new_axes(width: float | None = None, height: float | None = None, dpi: int = 100) -> Axes:
    """A single equal-aspect axes on a new headless figure.

    Parameters
    ----------
    width, height
        The figure's size in inches. Without them the figure is fitted to the data by the
        first plot drawn on it (see :func:`fit_figure`).
    dpi
        Pixels per inch on screen (see :func:`save` for files).

    Examples
    --------
    >>> new_axes(5, 4).figure.get_size_inches().tolist()
    [5.0, 4.0]
    """
    fig = new_figure(width or 6.4, height or 6.0, dpi)
    if width is None and height is None:
        fig.set_label(_FIT)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    return ax


def figure_of(ax: Axes) -> Figure:
    """The top-level figure that holds ``ax``.

    Examples
    --------
    >>> ax = new_axes()
    >>> figure_of(ax) is ax.figure
    True
    """
    fig = ax.get_figure(root=True)
    assert isinstance(fig, Figure)
    return fig


def fit_figure(ax: Axes, *, long_side: float = 8.0, legend: bool = True) -> None:
    """Size a fitted figure (see :func:`new_axes`) to the data of its only axes.

    The axes box gets the data's aspect with ``long_side`` inches on its long side (at least
    3 inches on the short one); ``legend`` leaves room on the right for a legend outside
    the data. Figures made with an explicit size, or with more than one axes, are left
    alone, and a figure is fitted once.

    Examples
    --------
    >>> ax = new_axes(4, 4)
    >>> fit_figure(ax)
    >>> ax.figure.get_size_inches().tolist()
    [4.0, 4.0]
    """
    fig = figure_of(ax)
    if fig.get_label() != _FIT or len(fig.axes) != 1:
        return
    fig.set_label("")
    ax.autoscale_view()
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    w, h = abs(x1 - x0) or 1.0, abs(y1 - y0) or 1.0
    if w >= h:
        aw, ah = long_side, max(3.0, long_side * h / w)
    else:
        aw, ah = max(3.0, long_side * w / h), long_side
    left, bottom, top = 0.8, 0.6, 0.5
    right = 3.4 if legend else 0.3
    fw, fh = left + aw + right, bottom + ah + top
    fig.set_size_inches(fw, fh)
    ax.set_position((left / fw, bottom / fh, aw / fw, ah / fh))


def legend_outside(ax: Axes, handles: list[Any], **kw: Any) -> Legend:
    """A legend to the right of the axes, outside the data (keywords as ``ax.legend``).

    Examples
    --------
    >>> from matplotlib.lines import Line2D
    >>> ax = new_axes(4, 3)
    >>> legend_outside(ax, [Line2D([], [], label="a line")]).get_texts()[0].get_text()
    'a line'
    """
    style: dict[str, Any] = {
        "loc": "upper left",
        "bbox_to_anchor": (1.02, 1.0),
        "fontsize": 8,
        "frameon": False,
    }
    legend = ax.legend(handles=handles, **(style | kw))
    for t in legend.get_texts():  # entries name landmarks: text as written, no mathtext
        t.set_parse_math(False)
    return legend


FALLBACK_FONTS = (
    "Noto Sans CJK JP",
    "Noto Sans CJK SC",
    "Noto Sans CJK KR",
    "Source Han Sans",
    "WenQuanYi Zen Hei",
    "WenQuanYi Micro Hei",
    "Droid Sans Fallback",
    "Noto Sans",
    "Arial Unicode MS",
    "Microsoft YaHei",
    "Hiragino Sans",
    "Malgun Gothic",
)
"""Fonts a picture falls back to, glyph by glyph, for characters its own font lacks (the
default DejaVu Sans has no Chinese, Japanese or Korean): those installed, in this order."""


@cache
def fallback_fonts() -> tuple[str, ...]:
    """The installed :data:`FALLBACK_FONTS` (each file once), found once per process."""
    from matplotlib import font_manager

    found: list[str] = []
    files: set[str] = set()
    for name in FALLBACK_FONTS:
        try:
            file = font_manager.findfont(name, fallback_to_default=False)
        except ValueError:
            continue
        if file not in files:
            files.add(file)
            found.append(name)
    return tuple(found)


def with_fallbacks(family: str | list[str] | None = None) -> list[str]:
    """A font family list (by default the rcParams') followed by :func:`fallback_fonts`:
    matplotlib draws each glyph in the first font that has it, so characters the first
    font has look as they did.

    Examples
    --------
    >>> with_fallbacks(["serif"])[0]
    'serif'
    """
    family = rcParams["font.family"] if family is None else family
    names = [family] if isinstance(family, str) else list(family)
    return names + [f for f in fallback_fonts() if f not in names]


def _fallbacks_in(fig: FigureBase) -> None:
    """Every text of the figure falls back to :func:`fallback_fonts` (if any)."""
    if not fallback_fonts():
        return
    for t in fig.findobj(Text):
        assert isinstance(t, Text)
        t.set_fontfamily(with_fallbacks(t.get_fontfamily()))


class MissingGlyphs(UserWarning):
    """Some characters of a picture's text are in no installed font (drawn as boxes)."""


_GLYPH = re.compile(r"Glyph (\d+) \(.*\) missing from font")
_REPORTED: set[str] = set()  # the characters a notice has named, in this process


@contextmanager
def glyph_notice(fig: FigureBase | None = None) -> Iterator[None]:
    """Draw inside this block: matplotlib's warning for each glyph no font has (one line
    per character, a flood for a file of Chinese labels) becomes one :class:`MissingGlyphs`
    notice naming the characters, once per process for each; other warnings pass on. With
    ``fig``, its texts first fall back to :func:`fallback_fonts`.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     with glyph_notice():
    ...         for c in "\ue000\ue001\ue000":
    ...             warnings.warn(f"Glyph {ord(c)} (x) missing from font(s) DejaVu Sans.")
    >>> [str(w.message)[:40] for w in seen]
    ['no installed font has these characters: ']
    """
    if fig is not None:
        _fallbacks_in(fig)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield
        finally:
            missing: list[str] = []
            others = []
            for w in caught:
                m = _GLYPH.match(str(w.message))
                if m is None:
                    others.append(w)
                elif chr(int(m.group(1))) not in missing:
                    missing.append(chr(int(m.group(1))))
    for w in others:  # as if not caught (the filters outside apply)
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)
    new = [c for c in missing if c not in _REPORTED]
    if new:
        _REPORTED.update(new)
        shown = " ".join(new[:12]) + (f" and {len(new) - 12} more" if len(new) > 12 else "")
        warnings.warn(
            MissingGlyphs(
                f"no installed font has these characters: {shown}; the pictures draw "
                "them as boxes (a font such as Noto Sans CJK, installed, draws them)"
            ),
            stacklevel=3,
        )


def save(fig: FigureBase, path: str | Path, dpi: float | None = None) -> Path:
    """Write ``fig`` to ``path``, the format following the suffix (PNG, SVG, PDF, JPEG).

    Parameters
    ----------
    fig
        The figure.
    path
        Where to write.
    dpi
        Pixels per inch. By default the figure's own, raised so that the picture (cropped
        to what is drawn) is at least :data:`MIN_PIXELS` on its long side.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from PIL import Image
    >>> ax = new_axes(3, 2)
    >>> _ = ax.plot([0, 3], [0, 2])
    >>> out = save(ax.figure, pathlib.Path(tempfile.mkdtemp()) / "line.png")
    >>> max(Image.open(out).size) >= MIN_PIXELS
    True
    """
    p = Path(path)
    root = fig.figure if isinstance(fig.figure, Figure) else fig
    assert isinstance(root, Figure)
    canvas: Any = root.canvas  # Agg (new_figure)
    with glyph_notice(root):
        canvas.draw()  # lay out (labels are placed at draw time)
        bb = root.get_tightbbox(canvas.get_renderer()).padded(0.1)  # in inches
        if dpi is None:
            dpi = max(float(root.dpi), math.ceil(MIN_PIXELS / max(bb.width, bb.height)))
        # the temporary file's name says nothing of the format: the path's suffix, or the
        # default
        fmt = p.suffix[1:].lower() or rcParams["savefig.format"]
        with atomic_path(p) as tmp:
            root.savefig(tmp, dpi=dpi, bbox_inches=bb, format=fmt)
    return p


class _Terminated(BaseException):
    """SIGTERM while a file is written (:func:`atomic_path`): the write stops as at Ctrl-C."""


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path in the folder of ``path`` to write a picture, an animation or a
    viewer to: when the block ends, the file replaces ``path`` in one step
    (:func:`os.replace`), so ``path`` holds the old file or the whole new one, never a
    part. On any exception (Ctrl-C included) the temporary file is removed and ``path``
    is left as it was. SIGTERM (``kill``, ``timeout``) is an exception while inside if it
    would otherwise end the process at once: the file is removed, then the process ends
    by the same signal, as it would have. A path that is not a regular file (a FIFO,
    ``/dev/null``) is written directly; a symbolic link's target is replaced.

    Examples
    --------
    >>> import tempfile
    >>> out = Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic_path(out) as tmp:
    ...     _ = tmp.write_text("new")
    ...     out.exists()
    False
    >>> out.read_text(), sorted(q.name for q in out.parent.iterdir())
    ('new', ['a.txt'])
    """
    p = Path(os.path.realpath(path))
    if p.exists() and not p.is_file():
        yield p
        return
    tmp = p.with_name(f".{p.name}.{secrets.token_hex(4)}.part")
    # created as open() creates a file (the umask applies); a file replaced keeps its mode
    mode = stat.S_IMODE(p.stat().st_mode) if p.exists() else None
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    with sigterm_raises(_Terminated):
        try:
            yield tmp
            if mode is not None:
                os.chmod(tmp, mode)
            os.replace(tmp, p)
        except BaseException as e:
            tmp.unlink(missing_ok=True)
            if isinstance(e, _Terminated):
                signal.signal(signal.SIGTERM, signal.SIG_DFL)
                signal.raise_signal(signal.SIGTERM)  # ends the process, as SIGTERM would have
            raise


STEPS = 1e9
"""Pictures draw landmarks in their own coordinates while a float at their magnitude takes
at least this many steps to cross their extent; with fewer (a set spread over 0.5 near
1e15 spans 4 steps), they are drawn relative to an origin near them (:class:`Shift`)."""


def _decimal(q: Fraction) -> str:
    """A number with a short exact decimal expansion, in few characters."""
    d = (Decimal(q.numerator) / Decimal(q.denominator)).normalize()
    plain = format(d, "f")
    return plain if len(plain) <= 12 else format(d, "e").replace("e+", "e")


SQUARES = 1e50
"""Pictures draw landmarks whose extent lies outside ``[1 / SQUARES, SQUARES]`` in units of
a power of ten (:class:`Shift`'s ``scale``): a square of a length beyond 1e150 leaves the
float range (a picture's label placement measures distances), matplotlib takes limits
below about 1e-287 for a single point (a set at 1e-300 was drawn as one dot), and the
preimage map's faces (shapely's ``polygonize``) go wrong from an extent of about 1e105 or
1e-105 (a map of 82 faces had 52). The preimage map and every other picture draw by this
one rule (the map used to rescale at an extent of 1e-9 where ``learn --plot`` did not)."""


class Shift(NamedTuple):
    """How a picture draws coordinates: from the origin ``(x, y)`` in units of ``scale``
    (exact), each drawn as the float nearest to its exact difference from the origin over
    the scale, so points closer than a float step of the magnitude stay apart, and
    lengths whose squares leave the float range are drawn in units where they do not. See
    :func:`shift_for`.

    Examples
    --------
    >>> s = Shift(Fraction(10**15), Fraction(0))
    >>> s.points([(Fraction(10**15) + Fraction(1, 16), Fraction(1))]).tolist()
    [[0.0625, 1.0]]
    >>> s.label("x"), s.label("y"), Shift(Fraction(-5, 2), Fraction(0)).label("x", "east")
    ('x - 1e15', 'y', 'east + 2.5')
    >>> tiny = Shift(Fraction(0), Fraction(1, 10**300), Fraction(1, 10**300))
    >>> tiny.label("x"), tiny.label("y"), tiny.points([(Fraction(3, 10**300), 0)]).tolist()
    ('x / 1e-300', '(y - 1e-300) / 1e-300', [[3.0, -1.0]])
    """

    x: Fraction
    y: Fraction
    scale: Fraction = Fraction(1)

    def points(self, exact: Iterable[tuple[Fraction, Fraction]]) -> NDArray[np.float64]:
        """Exact points, as drawn: ``(m, 2)`` floats relative to the origin, in units of
        the scale."""
        k = self.scale
        out = [(float((x - self.x) / k), float((y - self.y) / k)) for x, y in exact]
        return np.asarray(out, dtype=np.float64).reshape(-1, 2)

    def landmarks(self, landmarks: Landmarks) -> Landmarks:
        """The landmarks as drawn (their labels, coordinates relative to the origin)."""
        xy = self.points((Fraction(float(x)), Fraction(float(y))) for x, y in landmarks.xy)
        return Landmarks(landmarks.labels, xy)

    def name_axes(self, ax: Axes) -> None:
        """Say on the axes' labels that they are drawn relative to the origin."""
        ax.set_xlabel(self.label("x", ax.get_xlabel() or None), fontsize=9)
        ax.set_ylabel(self.label("y", ax.get_ylabel() or None), fontsize=9)

    def label(self, axis: str, name: str | None = None) -> str:
        """The name of an axis as drawn: "x - 1e15", "x / 1e-300", "(y - 2) / 1e-300"."""
        o = self.x if axis == "x" else self.y
        name = name or axis
        if o != 0:
            name = f"{name} {'-' if o > 0 else '+'} {_decimal(abs(o))}"
        if self.scale == 1:
            return name
        return f"{name if o == 0 else f'({name})'} / {_decimal(self.scale)}"


def shift_for(landmarks: Landmarks) -> Shift | None:
    """How a picture draws the landmarks where their own coordinates would lose them, else
    None. Where floats would lose their shape (fewer than :data:`STEPS` float steps across
    their extent at their magnitude), from an origin: for each axis the number with the
    fewest significant digits within their extent of the middle of their box, computed
    exactly. Where their extent is beyond :data:`SQUARES` or below its inverse, in units
    of the power of ten at or below it.

    Examples
    --------
    >>> far = Landmarks.from_points([(1e15, 1e15), (1e15 + 0.125, 1e15), (1e15, 1e15 + 0.5)])
    >>> shift = shift_for(far)
    >>> shift.label("x"), shift.landmarks(far).xy.tolist()
    ('x - 1e15', [[0.0, 0.0], [0.125, 0.0], [0.0, 0.5]])
    >>> shift_for(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])) is None
    True
    >>> tiny = shift_for(Landmarks.from_points([(0, 0), (4e-300, 0), (1e-300, 3e-300)]))
    >>> tiny.label("x"), tiny.landmarks(Landmarks.from_points([(4e-300, 3e-300)])).xy.round(9)
    ('x / 1e-300', array([[4., 3.]]))
    """
    xy = landmarks.xy
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    extent = float(max(hi - lo))
    magnitude = float(np.max(np.abs(xy)))
    if not (math.isfinite(extent) and extent > 0):
        return None
    shifted = extent < STEPS * math.ulp(magnitude)
    scaled = not 1 / SQUARES <= extent <= SQUARES
    if not shifted and not scaled:
        return None
    span = Fraction(extent)
    origin = [Fraction(0), Fraction(0)]
    for axis in (0, 1) if shifted else ():
        centre = (Fraction(float(lo[axis])) + Fraction(float(hi[axis]))) / 2
        k = math.floor(math.log10(magnitude)) + 1  # a power of ten above every coordinate
        while True:  # the coarsest multiple of a power of ten within the extent of it
            step = Fraction(10) ** k
            o = round(centre / step) * step
            if abs(o - centre) <= span:
                break
            k -= 1
        origin[axis] = o
    scale = Fraction(1)
    if scaled:  # the power of ten at or below the extent (log10 of a float may round up)
        scale = Fraction(10) ** math.floor(math.log10(extent))
        scale = scale / 10 if scale > span else scale
    return Shift(origin[0], origin[1], scale)


def drawn_landmarks(landmarks: Landmarks) -> tuple[Landmarks, Shift | None]:
    """The landmarks as a picture draws them, and the origin they are drawn from (None: in
    their own coordinates); see :func:`shift_for`.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    >>> drawn_landmarks(L) == (L, None)
    True
    """
    shift = shift_for(landmarks)
    return (landmarks if shift is None else shift.landmarks(landmarks)), shift
