"""A self-contained HTML viewer of a run: one file, no server, no network, data embedded.

Play, pause, step and scrub through the run; the panel shows the current reading as the
sensor's ranked list (ties grouped), the primitive in force, the navigation in words and
the nearest of all landmarks (the world's view: the robot reads only those it tracks);
the canvas shows the landmarks, the path so far coloured by primitive, the robot, the
circumcenters reached and the Delaunay edges as they are found, with a legend beneath. The
view fits the whole path or the landmarks, and a button toggles between them; it starts on
the whole path unless that would shrink the landmarks' box to less than a third of the
canvas. Either way the robot is on the canvas: beyond the landmarks' view it is drawn at
the edge, as a diamond. The canvas takes the room the window leaves beside the panel; a
window too narrow for both (under about 830 pixels) stacks them: the controls on top (kept
in view while the page scrolls), the canvas under them no taller than the window leaves
room for with its legend, then the rest of the panel.

As in the GIF (:mod:`~distorder.viz.animate`), the path of the navigation under way is
bold, the last few navigations before it (``recent``) faded in their colours, and the
earlier path a thin grey trace with small circumcenters. A patrol's set ``W`` is drawn as
the pictures draw it (:func:`~distorder.viz.tasks.plot_patrol_set`) from the frame that
ends the navigation after which the robot knows it, and its protected landmarks ``M`` are
ringed (:data:`~distorder.viz.result.PROTECTED`) throughout.

Landmark labels follow the rules of the pictures' (:mod:`~distorder.viz.labels`),
re-implemented in the page: a spot next to the dot that reads as its own, else one
farther out with a dotted leader, else left out, and a note under the canvas says how
many and which ("3 labels not shown (no room): a, b, c"; past five, three and how many more) and what shows more. The page exposes what
it drew for tests: ``window.distorderViewer.labels``, ``.path`` and ``.patrol``, and the
note's ``data-placed``, ``data-omitted`` and ``data-leaders``.

See :func:`write_viewer` for an example.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..world import World
from ..world.record import RunRecord
from ..world.sensors import sensor_words
from ._figure import atomic_path, drawn_landmarks
from .labels import LONGEST, NAMED
from .preimages import view_box
from .result import EDGE, EDGE_WORDS, ERROR, PROTECTED, PROTECTED_WORDS, edges_found
from .tasks import GREEDY
from .trajectory import (
    EARLIER_WORDS,
    MOTION_COLOURS,
    MOTION_NAMES,
    NAVIGATION_COLOUR,
    drawn_points,
    frame_indices,
    motion_kind,
    motion_words,
    navigation_at,
    navigation_ends,
)

if TYPE_CHECKING:  # animate imports this module
    from .animate import Patrol

__all__ = [
    "MAX_FRAMES",
    "NEAREST_SHOWN",
    "nearest_groups",
    "patrol_data",
    "read_viewer_data",
    "viewer_data",
    "write_viewer",
]

MAX_FRAMES = 5000
"""The most frames a viewer embeds (long runs are subsampled, see ``frame_indices``)."""

NEAREST_SHOWN = 12
"""How many of all landmarks, nearest first, the panel lists at every frame."""


def nearest_groups(world: World, v: Any, k: int = NEAREST_SHOWN) -> list[list[str]]:
    """The first ``k`` labels of the exact order of *all* landmarks at trajectory vertex
    ``v``, grouped by equal distance (the world's view: the robot read only the landmarks
    it tracked there). A tie with the first label left out is not shown.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (2, 2), (9, 9)]), check=False)
    >>> robot = world.robot("l1")
    >>> _ = robot.toward("l2", track=("l1", "l2"))
    >>> v = world.record(robot).trajectory[1]  # the midpoint of l1 l2, 2 from l3 too
    >>> nearest_groups(world, v), nearest_groups(world, v, 2)
    ([['l1', 'l2', 'l3'], ['l4']], [['l1', 'l2']])
    """
    r = world.reading_at(world.vertex_point(v))
    groups: list[list[str]] = []
    for x in r.head(k):  # ties are the reading's own, read as far as the head goes
        if groups and r.equidistant(groups[-1][-1], x):
            groups[-1].append(x)
        else:
            groups.append([x])
    return groups


def patrol_data(record: RunRecord, patrol: Patrol | None) -> dict[str, Any] | None:
    """What the viewer draws of a patrol (None without one): the set ``W``, its cycle, the
    protected ``M``, their colours, and the trajectory vertex from which ``W`` is drawn:
    the end of the navigation after which the robot knows it (``patrol.known``, the way
    the GIF draws it), or the last vertex when that is not known.

    Examples
    --------
    >>> from distorder.viz.animate import Patrol
    >>> rec = RunRecord(navigations=[("a,b,c", 0, 4), ("a,b,d", 5, 9)], trajectory=[0] * 12)
    >>> patrol_data(rec, Patrol(["a", "b", "c"], ["a", "b", "c"], ["d"], 1))["vertex"]
    4
    >>> patrol_data(rec, Patrol(["a", "b", "c"], ["a", "b", "c"]))["vertex"]
    11
    >>> patrol_data(rec, None) is None
    True
    """
    if patrol is None:
        return None
    navs, known = record.navigations, patrol.known
    vertex = len(record.trajectory) - 1
    if known is not None and 0 <= known <= len(navs):
        vertex = navs[known - 1][2] if known > 0 else 0
    return {
        "W": list(patrol.W),
        "cycle": list(patrol.cycle),
        "protect": list(patrol.protect),
        "vertex": vertex,
        "colour": GREEDY,
        "ring": PROTECTED,
    }


def viewer_data(
    world: World,
    record: RunRecord,
    result: Any = None,
    budget: int = MAX_FRAMES,
    *,
    patrol: Patrol | None = None,
    recent: int | None = None,
) -> dict[str, Any]:
    """The data the viewer embeds: landmarks, frames (position, reading, motion, the
    navigation in words, navigations so far), the circumcenters reached and the Delaunay
    edges with the vertex at which each was found, two views (the landmarks' box and the
    box of the whole path), how many navigations before the one under way keep their
    colours (``recent``, by default :data:`~distorder.viz.animate.RECENT`) and a patrol
    (:func:`patrol_data`; ``"patrol"`` is None without one).

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> robot = world.robot("l1")
    >>> _ = robot.toward("l2")
    >>> data = viewer_data(world, world.record(robot))
    >>> [f["reading"] for f in data["frames"]]
    ['l1 < l3 < l2', 'l1 < l2 = l3', 'l1 = l2 < l3', 'l2 < l1 < l3']
    >>> data["frames"][0]["kind"], data["frames"][1]["caption"]
    ('toward', 'no navigations')
    >>> data["recent"], data["patrol"]
    (3, None)
    """
    if recent is None:
        from .animate import RECENT  # animate imports this module

        recent = RECENT
    if not (isinstance(recent, int) and recent >= 0):
        raise ValueError(f"recent: a count of navigations, 0 or more, not {recent!r}")
    ends = navigation_ends(record)
    idx = frame_indices(len(record.trajectory), ends, budget)
    # far from the origin, every coordinate relative to a point near the landmarks
    # ("origin"), from the exact ones: the robot on a bisector stays on it
    L, shift = drawn_landmarks(world.landmarks)
    pts = drawn_points(world, record, shift)
    noisy = world.sensor.noisy
    frames = []
    for i in idx:
        v = record.trajectory[i]
        extra: dict[str, Any] = {}
        if noisy:  # the true reading of the same landmarks, beside the sensor's
            true = world.reading_at(world.vertex_point(v), v.at.order)
            extra = {"true": str(true), "true_groups": [list(g) for g in true.groups()]}
        frames.append(
            {
                **extra,
                "vertex": i,
                "x": float(pts[i, 0]),
                "y": float(pts[i, 1]),
                "reading": str(v.at),
                "groups": [list(g) for g in v.at.groups()],
                "nearest": nearest_groups(world, v),
                "motion": "" if v.motion is None else str(v.motion),
                "kind": motion_kind(v.motion) or "",
                "doing": motion_words(v.motion),
                "caption": navigation_at(record, i),
                "navigations": sum(1 for e in ends if e <= i),
            }
        )
    found, lost = edges_found(record, result)  # when each appears: as in the GIF
    edges = [e._asdict() for e in found]
    missing = [{"a": a, "b": b} for a, b in lost]
    shown = idx + ends
    xs = pts[shown, 0].tolist() + L.xy[:, 0].tolist()
    ys = pts[shown, 1].tolist() + L.xy[:, 1].tolist()
    pad = 0.03 * max(max(xs) - min(xs), max(ys) - min(ys))
    whole = [min(xs) - pad, min(ys) - pad, max(xs) + pad, max(ys) + pad]
    box = view_box(L, 0.12)
    # how much the whole path would shrink the landmarks: start fitted to the landmarks if
    # the path box is more than three times theirs (the robot then shows at the edge)
    far = max((whole[2] - whole[0]) / (box[2] - box[0]), (whole[3] - whole[1]) / (box[3] - box[1]))
    return {
        "landmarks": L.to_records(),
        "origin": None if shift is None else [shift.label("x"), shift.label("y")],
        "bounds": list(box),
        "path_bounds": whole,
        "view": "path" if far <= 3 else "landmarks",
        "centers": [{"x": float(pts[e, 0]), "y": float(pts[e, 1]), "vertex": e} for e in ends],
        "colours": MOTION_COLOURS | {"navigation": NAVIGATION_COLOUR, "edge": EDGE},
        "named": list(NAMED),
        "longest": LONGEST,
        "words": MOTION_NAMES
        | {"earlier": EARLIER_WORDS, "protected": PROTECTED_WORDS}
        | {f"edge_{k}": w for k, w in EDGE_WORDS.items()},
        "frames": frames,
        "edges": edges,
        "missing": missing,
        "sensor": world.sensor.params(),
        "sensor_words": sensor_words(world.sensor.params()),
        "vertices": len(record.trajectory),
        "strategy": getattr(result, "strategy", None),
        "recent": recent,
        "patrol": patrol_data(record, patrol),
    }


def write_viewer(
    path: str | Path,
    world: World,
    record: RunRecord,
    result: Any = None,
    *,
    patrol: Patrol | None = None,
    recent: int | None = None,
) -> int:
    """Write the viewer to ``path``; returns the number of frames embedded. A ``patrol``
    (:class:`~distorder.viz.animate.Patrol`) is drawn as the GIF draws it: ``W`` from the
    frame at which the robot knows it, ``M`` ringed throughout.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (5, 1), (2, 4)]))
    >>> robot = world.robot((1, 1))
    >>> _ = robot.toward("l3")
    >>> page = pathlib.Path(tempfile.mkdtemp()) / "run.html"
    >>> write_viewer(page, world, world.record(robot)) > 1
    True
    >>> [f["doing"] for f in read_viewer_data(page)["frames"]][-2:]
    ['TOWARD l3', 'stopped']
    """
    data = viewer_data(world, record, result, patrol=patrol, recent=recent)
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    with atomic_path(path) as tmp:  # Ctrl-C or SIGTERM leave an older file as it was
        tmp.write_text(_PAGE.replace("/*ERROR*/", ERROR).replace("/*DATA*/null", payload))
    return len(data["frames"])


def read_viewer_data(path: str | Path) -> dict[str, Any]:
    """The data embedded in a viewer file (the inverse of :func:`write_viewer`, whose
    example reads one back)."""
    text = Path(path).read_text()
    m = re.search(r'<script id="distorder-data" type="application/json">(.*?)</script>', text, re.S)
    if m is None:
        raise ValueError(f"{path}: not a distorder viewer")
    return json.loads(m.group(1).replace("<\\/", "</"))  # type: ignore[no-any-return]


_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>distorder: a robot learning the Delaunay triangulation</title>
<style>
 /* beside: the canvas on the left, the panel (#top, #info) on the right; a window too
    narrow for both (body.narrow, set by fit()) stacks them: the controls on top, kept in
    view while the page scrolls, the canvas under them sized to the window, the legend, then
    the rest of the panel */
 body { font: 14px system-ui, sans-serif; margin: 0; padding: 12px; display: grid;
        grid-template-columns: auto 330px; grid-template-rows: auto 1fr;
        grid-template-areas: "left top" "left info"; justify-content: start;
        align-items: start; gap: 0 14px; }
 #left { grid-area: left; }
 #top { grid-area: top; }
 #info { grid-area: info; }
 #info > p:first-child { margin-top: 0; }
 /* a long label wraps anywhere rather than widen the page (a 300-character one made it
    2829 px wide) */
 #top p, #info p, #reading li > span, #nearest li > span { overflow-wrap: anywhere; min-width: 0; }
 body.narrow { grid-template-columns: minmax(0, 1fr); grid-template-rows: auto;
               grid-template-areas: "top" "left" "info"; }
 body.narrow #top { position: sticky; top: 0; z-index: 1; background: #fff; padding-bottom: 4px; }
 body.narrow #top p { margin: 4px 0; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
 #stage { border: 1px solid #ccc; background: #fff; display: block; }
 #legend { font-size: 12px; margin-top: 6px; display: flex; flex-wrap: wrap; gap: 4px 14px;
           width: 720px; }
 #legend span { white-space: nowrap; }
 #label-note { font-size: 11px; font-style: italic; color: #555; text-align: right; width: 720px;
               min-height: 1.2em; }
 #legend svg { vertical-align: middle; margin-right: 4px; }
 #controls button, #controls select { font-size: 14px; margin-right: 4px; }
 #play { min-width: 4.5em; } /* "play" and "pause" alike: the controls after it stay put */
 #scrub { width: 100%; }
 #caption { font-weight: 600; }
 #reading { list-style: none; padding-left: 0; max-height: 420px; overflow: auto;
            margin: 0; font-size: 13px; }
 #reading li { display: flex; gap: 0.5em; }
 #reading .rank { flex: none; min-width: 3.2ch; text-align: right; color: #666;
                  font-variant-numeric: tabular-nums; }
 #reading li.tied, #reading-key .tied { color: #b71c1c; } /* one colour: the key says it */
 #reading-key { font-size: 12px; margin: 2px 0 0; }
 #reading .true { color: #2e7d32; margin-left: auto; }
 #reading li.differs .names { color: #e65100; font-weight: 600; }
 #reading-text { word-break: break-word; }
 #nearest { list-style: none; padding-left: 0; margin: 0; font-size: 13px; color: #555; }
 #nearest li { display: flex; gap: 0.5em; }
 #nearest .rank { flex: none; min-width: 3.2ch; text-align: right; color: #888;
                  font-variant-numeric: tabular-nums; }
 #nearest b { color: #000; }
 .muted { color: #666; }
</style></head>
<body>
<div id="left">
<canvas id="stage" width="720" height="620"></canvas>
<div id="label-note"></div>
<div id="legend"></div>
</div>
<div id="top">
 <div id="controls">
  <button id="prev" title="step back">&#9664;</button>
  <button id="play">play</button>
  <button id="next" title="step forward">&#9654;</button>
  <select id="speed" title="frames per tick"><option value="1">1x</option>
   <option value="5" selected>5x</option><option value="25">25x</option>
   <option value="100">100x</option></select>
  <button id="fit" title="switch the view between the whole path and the landmarks">view</button>
 </div>
 <input id="scrub" type="range" min="0" value="0">
 <p id="caption"></p>
 <p><span id="frame-label"></span> <span class="muted" id="nav-label"></span></p>
</div>
<div id="info">
 <p>the robot moves: <b id="motion"></b></p>
 <p id="sensor-line" class="muted"></p>
 <p>reading: <code id="reading-text"></code></p>
 <p id="true-line">true order: <code id="true-text"></code></p>
 <ol id="reading"></ol>
 <p id="reading-key" class="muted"><span class="tied">in red</span>: tied, landmarks at equal
  distance from the robot</p>
 <p id="nearest-line" class="muted"></p>
 <ol id="nearest"></ol>
</div>
<script id="distorder-data" type="application/json">/*DATA*/null</script>
<script>
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("distorder-data").textContent);
  const canvas = document.getElementById("stage"), ctx = canvas.getContext("2d");
  const scrub = document.getElementById("scrub"), playBtn = document.getElementById("play");
  const fitBtn = document.getElementById("fit");
  const frames = data.frames, n = frames.length, C = data.colours, ERROR = "/*ERROR*/";
  const noisy = data.sensor.model !== "exact";
  document.getElementById("true-line").style.display = noisy ? "" : "none";
  document.getElementById("sensor-line").textContent = noisy
    ? "noisy sensor (" + data.sensor_words + "): the reading the robot acts on, left, "
      + "and the true order of the same landmarks, right; orange where they differ"
    : "";
  scrub.max = String(n - 1);
  const M = 14;  // margin in canvas pixels
  const MIN_SIZE = [440, 400], MAX_SIZE = [1400, 1000];  // the canvas fits the window
  const NARROW_MIN = [260, 220];  // stacked under the controls in a narrow window
  let view = data.view, x0, y0, s, ox, oy;
  function transform(v) {  // the view's box, fitted to the canvas and centred
    const [a, b, c, d] = v === "path" ? data.path_bounds : data.bounds;
    const s = Math.min((canvas.width - 2 * M) / (c - a), (canvas.height - 2 * M) / (d - b));
    return { s, x0: a, y0: b, ox: (canvas.width - 2 * M - (c - a) * s) / 2,
             oy: (canvas.height - 2 * M - (d - b) * s) / 2 };
  }
  function setView(v) {
    view = v;
    ({ s, x0, y0, ox, oy } = transform(v));
    fitBtn.textContent = v === "path" ? "whole path (show the landmarks)" : "landmarks (show the whole path)";
    draw();
  }
  const X = x => M + ox + (x - x0) * s, Y = y => canvas.height - M - oy - (y - y0) * s;
  const pos = {};
  data.landmarks.forEach(l => { pos[l.label] = l; });
  let current = 0, timer = null, robot = [0, 0], patrolShown = false, pathShown = null;
  const RECENT = data.recent === undefined ? 3 : data.recent, FAINT = "#9e9e9e";
  const ends = data.centers.map(c => c.vertex).sort((a, b) => a - b), centre = {};
  data.centers.forEach(c => { centre[c.vertex] = c; });
  const P = data.patrol || null;  // a patrol: W drawn from P.vertex on, M throughout
  function ring() {
    ctx.beginPath();
    P.cycle.forEach((x, j) => { const q = pos[x]; (j ? ctx.lineTo : ctx.moveTo).call(ctx, X(q.x), Y(q.y)); });
    ctx.closePath();
  }
  function patrolFill() {
    ring(); ctx.fillStyle = P.colour; ctx.globalAlpha = 0.18; ctx.fill(); ctx.globalAlpha = 1;
  }
  function patrolOutline() {
    ring(); ctx.strokeStyle = P.colour; ctx.lineWidth = 2.2; ctx.lineJoin = "round"; ctx.stroke();
  }

  function star(x, y, r) {
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const a = Math.PI / 2 + k * Math.PI / 5, q = k % 2 ? r * 0.45 : r;
      ctx.lineTo(x + q * Math.cos(a), y - q * Math.sin(a));
    }
    ctx.closePath(); ctx.fill();
  }
  // Labels by the rules of the pictures' (distorder.viz.labels): a spot next to the dot,
  // upper right first, at a smaller size if crowded, taken if it is on the canvas, overlaps
  // no label, covers no dot and its own dot is plainly the nearest to it (every other dot
  // NEAR farther); else a spot farther out, in rings from the side away from the
  // neighbours, joined to the dot by a dotted leader that crosses no label or leader and
  // passes by no dot; else the label is left out and counted in the note under the canvas.
  // Crowded dots choose first; while a few are left out, the layout is tried again with
  // them first. One layout per view and scale, cached.
  const DOT = 3.5, R = 4.5, NEAR = 4, REACH = R + NEAR, CROWD = 40, SIZES = [11, 10, 9];
  const AROUND = [  // dx, dy (canvas, y down), share of the width left of the spot, above it
    [5, -5, 0, 1], [-5, -5, 1, 1], [5, 5, 0, 0], [-5, 5, 1, 0],
    [7, 0, 0, 0.5], [-7, 0, 1, 0.5], [0, -7, 0.5, 1], [0, 7, 0.5, 0]];
  const LEADS = [14, 19, 25, 33, 44, 58], DIRECTIONS = 24, ROUNDS = 6, RETRY = 12, FULL = 100;
  const TURNS = [];  // the far spots' directions: angle, cosine, sine, the box's side
  for (let k = 0; k < DIRECTIONS; k++) {
    const a = 2 * Math.PI * k / DIRECTIONS, c = Math.cos(a), s = Math.sin(a);
    TURNS.push([a, c, s, c > 0.5 ? 0 : c < -0.5 ? 1 : 0.5, s > 0.5 ? 0 : s < -0.5 ? 1 : 0.5]);
  }
  const CELL = 16;
  function Grid() { this.cells = new Map(); }
  Grid.prototype.add = function (b, item) {  // b: the item's bounding box
    for (let i = Math.floor(b[0] / CELL); i <= Math.floor(b[2] / CELL); i++)
      for (let j = Math.floor(b[1] / CELL); j <= Math.floor(b[3] / CELL); j++) {
        const k = i * 100003 + j, c = this.cells.get(k);
        if (c) c.push(item); else this.cells.set(k, [item]);
      }
  };
  Grid.prototype.any = function (b, grow, test) {  // whether test holds for an item near b
    for (let i = Math.floor((b[0] - grow) / CELL); i <= Math.floor((b[2] + grow) / CELL); i++)
      for (let j = Math.floor((b[1] - grow) / CELL); j <= Math.floor((b[3] + grow) / CELL); j++) {
        const c = this.cells.get(i * 100003 + j);
        if (c) for (let k = 0; k < c.length; k++) if (test(c[k])) return true;
      }
    return false;
  };
  const hypot = (a, b) => Math.sqrt(a * a + b * b);  // Math.hypot is slow, and called often
  const boxDist = (b, x, y) => {
    const dx = b[0] > x ? b[0] - x : x > b[2] ? x - b[2] : 0, dy = b[1] > y ? b[1] - y : y > b[3] ? y - b[3] : 0;
    return Math.sqrt(dx * dx + dy * dy);
  };
  const overlap = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
  function segDist(s, x, y) {
    const dx = s[2] - s[0], dy = s[3] - s[1], dd = dx * dx + dy * dy;
    const t = dd > 0 ? Math.max(0, Math.min(1, ((x - s[0]) * dx + (y - s[1]) * dy) / dd)) : 0;
    return hypot(x - s[0] - t * dx, y - s[1] - t * dy);
  }
  function hits(s, b) {  // the segment passes through the box's interior (Liang-Barsky)
    let lo = 0, hi = 1;
    const dx = s[2] - s[0], dy = s[3] - s[1];
    for (const [p, q] of [[-dx, s[0] - b[0]], [dx, b[2] - s[0]], [-dy, s[1] - b[1]], [dy, b[3] - s[1]]]) {
      if (p === 0) { if (q <= 0) return false; continue; }
      const t = q / p;
      if (p < 0) lo = Math.max(lo, t); else hi = Math.min(hi, t);
    }
    return lo < hi;
  }
  function cross(s, o) {  // proper crossings
    const side = (ax, ay, bx, by, cx, cy) => (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    return side(s[0], s[1], s[2], s[3], o[0], o[1]) * side(s[0], s[1], s[2], s[3], o[2], o[3]) < 0
      && side(o[0], o[1], o[2], o[3], s[0], s[1]) * side(o[0], o[1], o[2], o[3], s[2], s[3]) < 0;
  }
  const segBox = s => [Math.min(s[0], s[2]), Math.min(s[1], s[3]), Math.max(s[0], s[2]), Math.max(s[1], s[3])];
  const widths = new Map();
  function extent(text, size) {
    const k = size + " " + text;
    if (!widths.has(k)) { ctx.font = size + "px sans-serif"; widths.set(k, ctx.measureText(text).width); }
    return [widths.get(k), size];
  }
  function layout(v) {
    const t = transform(v), W = canvas.width, H = canvas.height;
    const pts = data.landmarks.map(l => [M + t.ox + (l.x - t.x0) * t.s, H - M - t.oy - (l.y - t.y0) * t.s]);
    const grid = new Grid();
    pts.forEach((p, i) => grid.add([p[0], p[1], p[0], p[1]], i));
    const nearby = pts.map(p => {
      const out = [];
      grid.any([p[0], p[1], p[0], p[1]], CROWD, j => {
        if (hypot(pts[j][0] - p[0], pts[j][1] - p[1]) < CROWD) out.push(j);
        return false;
      });
      return out;
    });
    let order = pts.map((_, i) => i).sort((a, b) => nearby[b].length - nearby[a].length || a - b);
    function attempt(order) {
      const boxes = new Grid(), leaders = new Grid(), found = new Map();
      let failed = 0;
      function free(b, i, lead) {  // the cheap tests first
        if (b[0] < 0 || b[1] < 0 || b[2] > W || b[3] > H) return false;
        if (boxes.any(b, 0, o => overlap(b, o))) return false;
        const [ax, ay] = pts[i], own = boxDist(b, ax, ay);
        // no dot under it, and no other dot as near as its own, or nearer (next to it: NEAR
        // farther; far out: NEAR farther or out of reach)
        const plain = lead ? Math.min(own + NEAR, 2 * REACH) : own > 0 ? own + NEAR : R;
        if (grid.any(b, plain, j => {
          const x = pts[j][0], y = pts[j][1];
          if (x < b[0] - plain || x > b[2] + plain || y < b[1] - plain || y > b[3] + plain) return false;
          const d = boxDist(b, x, y);
          if (d < R) return true;  // it covers a dot
          return d < plain && (x - ax) ** 2 + (y - ay) ** 2 > R * R;  // not one with its own
        })) return false;
        if (leaders.any(b, 0, s => hits(s, b))) return false;
        if (lead) {
          const sb = segBox(lead);
          if (boxes.any(sb, 0, o => hits(lead, o))) return false;
          if (grid.any(sb, R, j => {
            const [x, y] = pts[j];
            return hypot(x - ax, y - ay) > R && segDist(lead, x, y) < R;
          })) return false;
          if (leaders.any(sb, 0, s => cross(lead, s))) return false;
        }
        return true;
      }
      function nextTo(i) {
        const [x, y] = pts[i], text = data.landmarks[i].label;
        for (const size of SIZES) {
          const [w, h] = extent(text, size);
          for (const [dx, dy, fx, fy] of AROUND) {
            const x0 = x + dx - fx * w, y0 = y + dy - fy * h, b = [x0 - 1, y0 - 1, x0 + w + 1, y0 + h + 1];
            if (free(b, i, null)) return { i, text, size, box: b, leader: null };
          }
        }
        return null;
      }
      function far(i) {
        const [x, y] = pts[i], text = data.landmarks[i].label;
        if (x < 0 || x > W || y < 0 || y > H) return null;  // no leader into the view
        let mx = 0, my = 0;
        nearby[i].forEach(j => { mx += pts[j][0]; my += pts[j][1]; });
        mx = x - mx / nearby[i].length; my = y - my / nearby[i].length;
        const phi = mx || my ? Math.atan2(my, mx) : -Math.PI / 4;
        const gap = a => Math.abs(((a - phi + Math.PI) % (2 * Math.PI) + 2 * Math.PI) % (2 * Math.PI) - Math.PI);
        const dirs = TURNS.slice().sort((a, b) => gap(a[0]) - gap(b[0]));
        const sizes = SIZES.map(size => extent(text, size));
        for (const dist of LEADS) {
          for (const [w, h] of sizes) {
            for (const [, c, s, fx, fy] of dirs) {
              const x0 = x + dist * c - fx * w, y0 = y + dist * s - fy * h;
              const b = [x0 - 1, y0 - 1, x0 + w + 1, y0 + h + 1];
              if (b[0] < 0 || b[1] < 0 || b[2] > W || b[3] > H) continue;
              const ex = Math.max(b[0], Math.min(b[2], x)), ey = Math.max(b[1], Math.min(b[3], y));
              const n = hypot(ex - x, ey - y) || 1;
              const lead = [x + R * (ex - x) / n, y + R * (ey - y) / n, ex, ey];
              if (free(b, i, lead)) return { i, text, size: h, box: b, leader: lead };
            }
          }
        }
        return null;
      }
      for (const i of order) {
        let spot = nextTo(i);
        if (!spot && failed < FULL) { spot = far(i); failed += spot ? 0 : 1; }
        if (spot) {
          found.set(i, spot); boxes.add(spot.box, spot.box);
          if (spot.leader) leaders.add(segBox(spot.leader), spot.leader);
        }
      }
      return found;
    }
    let found = attempt(order), last = found, first = [];
    for (let r = 1; r < ROUNDS; r++) {
      const missing = order.filter(i => !last.has(i));
      if (!missing.length || missing.length > RETRY) break;
      first = [...new Set(missing.concat(first))];
      order = first.concat(order.filter(i => !first.includes(i)));
      last = attempt(order);
      if (last.size > found.size) found = last;
    }
    const placed = order.filter(i => found.has(i)).map(i => found.get(i));
    const omitted = data.landmarks.filter((_, i) => !found.has(i)).map(l => l.label);
    return { placed, omitted };
  }
  const layouts = new Map();
  function placeLabels(v) {
    v = v || view;
    const key = v + " " + canvas.width + "x" + canvas.height;
    if (!layouts.has(key)) layouts.set(key, layout(v));
    return layouts.get(key);
  }
  function drawLeaders() {  // dotted, on a white halo, not a line of the map; under the dots
    ctx.save();
    ctx.lineCap = "round";
    placeLabels().placed.forEach(p => {
      if (!p.leader) return;
      const [a, b, c, d] = p.leader;
      ctx.setLineDash([]); ctx.strokeStyle = "#fff"; ctx.lineWidth = 2.6;
      ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, d); ctx.stroke();
      // grey round dots, as the pictures' leaders (labels.LEADER): no data line is drawn so
      ctx.setLineDash([0.01, 3]); ctx.strokeStyle = "#737373"; ctx.lineWidth = 1.3;
      ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, d); ctx.stroke();
    });
    ctx.restore();
  }
  function drawLabels() {
    const { placed, omitted } = placeLabels();
    ctx.save();
    ctx.textBaseline = "middle"; ctx.lineJoin = "round";
    placed.forEach(p => {
      ctx.font = p.size + "px sans-serif";
      const x = p.box[0] + 1, y = (p.box[1] + p.box[3]) / 2;
      ctx.strokeStyle = "#fff"; ctx.lineWidth = 3; ctx.strokeText(p.text, x, y);
      ctx.fillStyle = "#000"; ctx.fillText(p.text, x, y);
    });
    ctx.restore();
    // the note: how many are left out, which if few, and whether the other view shows more
    const note = document.getElementById("label-note");
    note.dataset.placed = String(placed.length);
    note.dataset.omitted = String(omitted.length);
    note.dataset.leaders = String(placed.filter(p => p.leader).length);
    let words = "";
    if (omitted.length) {
      const [all, some] = data.named, most = data.longest || 24;  // labels.NAMED, LONGEST
      const cut = t => t.length <= most ? t : t.slice(0, most - 1) + "\u2026";  // labels.short
      const count = k => k.toLocaleString("en-US");  // thousands separators, as _words.many
      words = count(omitted.length) + (omitted.length === 1 ? " label" : " labels") + " not shown (no room): "
        + (omitted.length <= all ? omitted.map(cut).join(", ")
           : omitted.slice(0, some).map(cut).join(", ") + " and " + count(omitted.length - some) + " more");
      if (view === "path" && placeLabels("landmarks").omitted.length < omitted.length)
        words += "; the view of the landmarks shows more";
      else if (canvas.width < MAX_SIZE[0] && canvas.height < MAX_SIZE[1])
        words += "; a larger window (or zooming out) shows more";
    }
    note.textContent = words;
  }
  function draw() {
    if (s === undefined) return;
    const f = frames[current];
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    data.edges.forEach(e => {
      if (e.vertex > f.vertex) return;
      ctx.strokeStyle = e.wrong ? ERROR : C.edge; ctx.lineWidth = e.wrong ? 2 : 1;
      ctx.beginPath(); ctx.moveTo(X(pos[e.a].x), Y(pos[e.a].y));
      ctx.lineTo(X(pos[e.b].x), Y(pos[e.b].y)); ctx.stroke();
    });
    if (current === n - 1) {  // at the end, the Delaunay edges the robot did not learn
      ctx.strokeStyle = ERROR; ctx.lineWidth = 2; ctx.setLineDash([6, 4]);
      data.missing.forEach(e => {
        ctx.beginPath(); ctx.moveTo(X(pos[e.a].x), Y(pos[e.a].y));
        ctx.lineTo(X(pos[e.b].x), Y(pos[e.b].y)); ctx.stroke();
      });
      ctx.setLineDash([]);
    }
    // the path since the last circumcenter reached is bold, the last `recent` navigations
    // before it faded in their colours, the earlier path a thin grey trace (as in the GIF)
    const done = ends.filter(e => e <= f.vertex), k = Math.min(RECENT, done.length);
    const cut = done.length ? done[done.length - 1] : -1, far = done.length > k ? done[done.length - k - 1] : -1;
    const layers = { faint: new Map(), old: new Map(), bold: new Map() };
    pathShown = { faint: 0, old: 0, bold: 0, stars: k, small: done.length - k, far, cut };
    for (let i = 1; i <= current; i++) {
      const p = frames[i - 1], q = frames[i];
      const layer = p.vertex < far ? "faint" : p.vertex < cut ? "old" : "bold";
      pathShown[layer]++;
      const colour = layer === "faint" ? FAINT : C[p.kind] || "#999", m = layers[layer];
      if (!m.has(colour)) m.set(colour, []);
      m.get(colour).push(p.x, p.y, q.x, q.y);
    }
    function stroke(layer, width, alpha) {  // one path a colour: overlaps do not darken
      ctx.globalAlpha = alpha; ctx.lineWidth = width;
      layers[layer].forEach((xy, colour) => {
        ctx.strokeStyle = colour; ctx.beginPath();
        for (let j = 0; j < xy.length; j += 4) {
          ctx.moveTo(X(xy[j]), Y(xy[j + 1])); ctx.lineTo(X(xy[j + 2]), Y(xy[j + 3]));
        }
        ctx.stroke();
      });
      ctx.globalAlpha = 1;
    }
    const known = P !== null && f.vertex >= P.vertex;
    if (known) patrolFill();
    stroke("faint", 0.6, 0.45);
    stroke("old", 1.2, 0.5);
    if (known) patrolOutline();
    stroke("bold", 2, 1);
    ctx.fillStyle = C.navigation;
    ctx.globalAlpha = 0.35;
    done.slice(0, done.length - k).forEach(e => { const c = centre[e]; star(X(c.x), Y(c.y), 3.5); });
    ctx.globalAlpha = 1;
    done.slice(done.length - k).forEach(e => { const c = centre[e]; star(X(c.x), Y(c.y), 6); });
    drawLeaders();
    ctx.fillStyle = "#000";
    data.landmarks.forEach(l => {
      ctx.beginPath(); ctx.arc(X(l.x), Y(l.y), DOT, 0, 2 * Math.PI); ctx.fill();
    });
    if (P !== null) {  // the protected landmarks M, ringed throughout
      ctx.strokeStyle = P.ring; ctx.lineWidth = 2;
      P.protect.forEach(x => {
        ctx.beginPath(); ctx.arc(X(pos[x].x), Y(pos[x].y), 8, 0, 2 * Math.PI); ctx.stroke();
      });
    }
    patrolShown = known;
    drawLabels();
    let rx = X(f.x), ry = Y(f.y);
    const beyond = rx < M || rx > canvas.width - M || ry < M || ry > canvas.height - M;
    rx = Math.max(M, Math.min(canvas.width - M, rx));
    ry = Math.max(M, Math.min(canvas.height - M, ry));
    robot = [rx, ry];
    ctx.fillStyle = "#ffeb3b"; ctx.strokeStyle = "#000"; ctx.lineWidth = 1.5;
    ctx.beginPath();
    if (beyond) {
      ctx.moveTo(rx, ry - 8); ctx.lineTo(rx + 8, ry); ctx.lineTo(rx, ry + 8); ctx.lineTo(rx - 8, ry);
      ctx.closePath();
    } else {
      ctx.arc(rx, ry, 6, 0, 2 * Math.PI);
    }
    ctx.fill(); ctx.stroke();
    document.getElementById("caption").textContent = f.caption;
    document.getElementById("frame-label").textContent =
      "frame " + (current + 1) + " of " + n + " (step " + (f.vertex + 1) + " of " + data.vertices + ")";
    document.getElementById("nav-label").textContent =
      f.navigations + (f.navigations === 1 ? " navigation done" : " navigations done");
    document.getElementById("motion").textContent = f.doing;
    document.getElementById("reading-text").textContent = f.reading;
    document.getElementById("true-text").textContent = noisy ? f.true : "";
    const ol = document.getElementById("reading");
    ol.innerHTML = "";
    const rows = noisy ? Math.max(f.groups.length, f.true_groups.length) : f.groups.length;
    if (noisy) {
      const head = document.createElement("li");
      head.className = "head muted";
      head.innerHTML = '<span class="rank"></span><span>sensor</span><span class="true muted">true</span>';
      ol.appendChild(head);
    }
    // the key to the red rows, shown while there are some
    document.getElementById("reading-key").style.display = f.groups.some(g => g.length > 1) ? "" : "none";
    for (let k = 0; k < rows; k++) {
      const g = f.groups[k] || [], li = document.createElement("li");
      const rank = document.createElement("span"), names = document.createElement("span");
      rank.className = "rank"; rank.textContent = (k + 1) + ".";
      names.className = "names"; names.textContent = g.join(" = ");
      li.appendChild(rank); li.appendChild(names);
      if (g.length > 1) { li.classList.add("tied"); li.title = "tied: at equal distance"; }
      if (noisy) {  // the true group at the same rank, and whether the sensor has it there
        const t = f.true_groups[k] || [], truth = document.createElement("span");
        truth.className = "true"; truth.textContent = t.join(" = ");
        li.appendChild(truth);
        if (g.join() !== t.join()) li.classList.add("differs");
      }
      ol.appendChild(li);
    }
    const near = document.getElementById("nearest"), tracked = new Set(f.groups.flat());
    near.innerHTML = "";
    const listed = f.nearest.reduce((m, g) => m + g.length, 0);
    document.getElementById("nearest-line").textContent = "all landmarks here, nearest first"
      + (listed < data.landmarks.length ? " (the first " + listed + " of " + data.landmarks.length + ")" : "")
      + (noisy ? ", exact" : "") + "; in bold those the robot tracks";
    f.nearest.forEach((g, k) => {
      const li = document.createElement("li"), rank = document.createElement("span");
      rank.className = "rank"; rank.textContent = (k + 1) + ".";
      const names = document.createElement("span");
      g.forEach((x, j) => {
        if (j) names.appendChild(document.createTextNode(" = "));
        const el = document.createElement(tracked.has(x) ? "b" : "span");
        el.textContent = x; names.appendChild(el);
      });
      li.appendChild(rank); li.appendChild(names); near.appendChild(li);
    });
    scrub.value = String(current);
  }
  function legend() {
    const svg = body => '<svg width="22" height="14" viewBox="0 0 22 14">' + body + "</svg>";
    const line = c => svg('<line x1="1" y1="7" x2="21" y2="7" stroke="' + c + '" stroke-width="2"/>');
    const items = [
      [svg('<circle cx="11" cy="7" r="3.5" fill="#000"/>'), "landmark"],
      [svg('<circle cx="11" cy="7" r="6" fill="#ffeb3b" stroke="#000" stroke-width="1.5"/>'), "robot"],
      [svg('<path d="M11 0 L19 7 L11 14 L3 7 Z" fill="#ffeb3b" stroke="#000" stroke-width="1.5"/>'),
       "robot beyond the edge (view: landmarks)"],
      [line(C.toward), data.words.toward],
      [line(C.away), data.words.away],
      [line(C.slide), data.words.slide],
      [svg('<path d="M11 1 L12.6 5.2 L17 5.2 L13.4 8 L14.8 12.6 L11 9.8 L7.2 12.6 L8.6 8 L5 5.2 L9.4 5.2 Z" fill="' + C.navigation + '"/>'),
       "circumcenter reached"],
    ];
    const last = RECENT === 1 ? "the last navigation" : "the last " + RECENT + " navigations";
    if (RECENT > 0) {
      const faded = [C.toward, C.away, C.slide].map((c, j) => '<line x1="' + (1 + 7 * j) + '" y1="7" x2="'
        + (7 + 7 * j) + '" y2="7" stroke="' + c + '" stroke-width="1.2" stroke-opacity="0.5"/>').join("");
      items.push([svg(faded), "path of " + last + " before the one under way, faded"]);
    }
    items.push([svg('<line x1="1" y1="7" x2="21" y2="7" stroke="' + FAINT + '" stroke-width="0.8" stroke-opacity="0.6"/>'),
                data.words.earlier]);
    if (P !== null) {
      const at = frames.findIndex(f => f.vertex >= P.vertex) + 1 || n;
      items.push([svg('<path d="M2 12 L6 2 L18 3 L20 12 Z" fill="' + P.colour + '" fill-opacity="0.25" stroke="'
        + P.colour + '" stroke-width="2"/>'), "patrol set W: " + P.W.length + " landmarks (from frame "
        + at + ", when the robot knows it)"]);
      if (P.protect.length) {
        items.push([svg('<circle cx="11" cy="7" r="5.5" fill="none" stroke="' + P.ring + '" stroke-width="2"/>'),
                    data.words.protected]);
      }
    }
    if (data.edges.length) items.push([line(C.edge), data.words.edge_learned]);
    if (data.edges.some(e => e.wrong)) items.push([line(ERROR), data.words.edge_wrong]);
    if (data.missing.length) {
      items.push([svg('<line x1="1" y1="7" x2="21" y2="7" stroke="' + ERROR
        + '" stroke-width="2" stroke-dasharray="6 4"/>'), data.words.edge_missing]);
    }
    document.getElementById("legend").innerHTML =
      items.map(([icon, text]) => "<span>" + icon + text + "</span>").join("");
  }
  function show(i) { current = Math.max(0, Math.min(n - 1, i)); draw(); }
  function stop() { if (timer) { clearInterval(timer); timer = null; } playBtn.textContent = "play"; }
  function play() {
    if (timer) { stop(); return; }
    if (current >= n - 1) current = 0;
    playBtn.textContent = "pause";
    timer = setInterval(() => {
      const step = Number(document.getElementById("speed").value);
      if (current >= n - 1) { stop(); return; }
      show(current + step);
    }, 40);
  }
  playBtn.addEventListener("click", play);
  fitBtn.addEventListener("click", () => setView(view === "path" ? "landmarks" : "path"));
  document.getElementById("prev").addEventListener("click", () => { stop(); show(current - 1); });
  document.getElementById("next").addEventListener("click", () => { stop(); show(current + 1); });
  scrub.addEventListener("input", () => { stop(); show(Number(scrub.value)); });
  document.addEventListener("keydown", ev => {
    if (ev.key === " ") { ev.preventDefault(); play(); }
    if (ev.key === "ArrowRight") { stop(); show(current + 1); }
    if (ev.key === "ArrowLeft") { stop(); show(current - 1); }
  });
  window.distorderViewer = {
    show, play, stop, setView, frames: n, ready: true,
    get current() { return current; }, get view() { return view; },
    get robot() { return robot.slice(); },
    get labels() {  // the labels of this view: shown (with their boxes), left out, leaders
      const { placed, omitted } = placeLabels();
      return { shown: placed.length, omitted: omitted.slice(), leaders: placed.filter(p => p.leader).length,
               placed: placed.map(p => ({ label: p.text, box: p.box.slice(), leader: p.leader && p.leader.slice() })) };
    },
    get path() {  // this frame's path: segments bold, faded and faint, circumcenters
      return Object.assign({}, pathShown);
    },
    get patrol() {  // what this frame draws of a patrol
      return P === null ? null : { W: patrolShown ? P.cycle.length : 0, M: P.protect.length };
    },
    toCanvas(x, y) { return [X(x), Y(y)]; },
  };
  function fit() {  // the canvas as large as the window leaves room for, the legend in view
    // beside the panel while that leaves the canvas MIN_SIZE[0] wide, else stacked under
    // the controls (the panel's width, the gap, the body's padding and a scroll bar)
    const room = document.documentElement.clientWidth, aside = 330 + 14 + 24 + 2 + 20;
    const narrow = room - aside < MIN_SIZE[0];
    document.body.classList.toggle("narrow", narrow);
    const w = narrow ? room - 24 - 2 : room - aside;
    const width = Math.max(NARROW_MIN[0], Math.min(MAX_SIZE[0], Math.floor(w)));
    ["legend", "label-note"].forEach(id => { document.getElementById(id).style.width = width + "px"; });
    const below = document.getElementById("label-note").offsetHeight
      + document.getElementById("legend").offsetHeight + 16;
    const top = canvas.getBoundingClientRect().top + window.scrollY;
    const h = window.innerHeight - top - below - 2;
    const height = Math.max(narrow ? NARROW_MIN[1] : MIN_SIZE[1], Math.min(MAX_SIZE[1], Math.floor(h)));
    if (width !== canvas.width || height !== canvas.height) { canvas.width = width; canvas.height = height; }
  }
  function refit(v) {  // fitted and drawn; again while the note drawn changes the room left
    fit(); setView(v);
    for (let k = 0; k < 2; k++) {
      const size = canvas.width + "x" + canvas.height;
      fit();
      if (canvas.width + "x" + canvas.height === size) break;
      setView(v);
    }
  }
  let resizing = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizing);
    resizing = setTimeout(() => refit(view), 150);
  });
  legend();
  refit(data.view);
})();
</script>
</body></html>
"""
