"""A self-contained HTML viewer of a run: one file, no server, no network, data embedded.

Play, pause, step and scrub through the run; the panel shows the current reading as the
sensor's ranked list (ties grouped), the primitive in force, the navigation in words and
the nearest of all landmarks (the world's view: the robot reads only those it tracks);
the canvas shows the landmarks, the path so far coloured by primitive, the robot, the
circumcenters reached and the Delaunay edges as they are found, with a legend beneath. The
view fits the whole path or the landmarks, and a button toggles between them; it starts on
the whole path unless that would shrink the landmarks' box to less than a third of the
canvas. Either way the robot is on the canvas: beyond the landmarks' view it is drawn at
the edge, as a diamond. Landmark labels that have no room are left out.

See :func:`write_viewer` for an example.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from ..world import World
from ..world.record import RunRecord
from ..world.sensors import sensor_words
from .preimages import view_box
from .result import ERROR, wrong_edges
from .trajectory import (
    MOTION_COLOURS,
    NAVIGATION_COLOUR,
    frame_indices,
    motion_kind,
    motion_words,
    navigation_at,
    navigation_ends,
)

__all__ = [
    "MAX_FRAMES",
    "NEAREST_SHOWN",
    "nearest_groups",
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


def viewer_data(
    world: World, record: RunRecord, result: Any = None, budget: int = MAX_FRAMES
) -> dict[str, Any]:
    """The data the viewer embeds: landmarks, frames (position, reading, motion, the
    navigation in words, navigations so far), the circumcenters reached and the Delaunay
    edges with the vertex at which each was found, and two views: the landmarks' box and
    the box of the whole path.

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
    """
    ends = navigation_ends(record)
    idx = frame_indices(len(record.trajectory), ends, budget)
    pts = world.trajectory_points(record)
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
    edges: list[dict[str, Any]] = []
    missing: list[dict[str, str]] = []
    verification = getattr(result, "verification", None)
    extra_edges: set[tuple[str, str]] = set()
    if verification is not None and result is not None:
        extra_edges, lost = wrong_edges(result.triangles, verification)
        missing = [{"a": a, "b": b} for a, b in sorted(lost)]
    if result is not None and getattr(result, "triangles", None):
        tris = {tuple(sorted(t)) for t in result.triangles}
        seen: set[tuple[str, str]] = set()
        for name, _start, end in record.navigations:
            t = tuple(sorted(name.split(",")))
            if t in tris:
                a, b, c = t
                for e in ((a, b), (a, c), (b, c)):
                    if e not in seen:
                        seen.add(e)
                        wrong = e in extra_edges
                        edges.append({"a": e[0], "b": e[1], "vertex": end, "wrong": wrong})
    shown = idx + ends
    xs = pts[shown, 0].tolist() + world.landmarks.xy[:, 0].tolist()
    ys = pts[shown, 1].tolist() + world.landmarks.xy[:, 1].tolist()
    pad = 0.03 * max(max(xs) - min(xs), max(ys) - min(ys))
    whole = [min(xs) - pad, min(ys) - pad, max(xs) + pad, max(ys) + pad]
    box = view_box(world.landmarks, 0.12)
    # how much the whole path would shrink the landmarks: start fitted to the landmarks if
    # the path box is more than three times theirs (the robot then shows at the edge)
    far = max((whole[2] - whole[0]) / (box[2] - box[0]), (whole[3] - whole[1]) / (box[3] - box[1]))
    return {
        "landmarks": world.landmarks.to_records(),
        "bounds": list(box),
        "path_bounds": whole,
        "view": "path" if far <= 3 else "landmarks",
        "centers": [{"x": float(pts[e, 0]), "y": float(pts[e, 1]), "vertex": e} for e in ends],
        "colours": MOTION_COLOURS | {"navigation": NAVIGATION_COLOUR},
        "frames": frames,
        "edges": edges,
        "missing": missing,
        "sensor": world.sensor.params(),
        "sensor_words": sensor_words(world.sensor.params()),
        "vertices": len(record.trajectory),
        "strategy": getattr(result, "strategy", None),
    }


def write_viewer(path: str | Path, world: World, record: RunRecord, result: Any = None) -> int:
    """Write the viewer to ``path``; returns the number of frames embedded.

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
    data = viewer_data(world, record, result)
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    Path(path).write_text(_PAGE.replace("/*ERROR*/", ERROR).replace("/*DATA*/null", payload))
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
 body { font: 14px system-ui, sans-serif; margin: 0; display: flex; flex-wrap: wrap;
        align-items: flex-start; gap: 14px; padding: 12px; }
 #left { flex: none; }
 #stage { border: 1px solid #ccc; background: #fff; display: block; }
 #legend { font-size: 12px; margin-top: 6px; display: flex; flex-wrap: wrap; gap: 4px 14px;
           width: 720px; }
 #legend span { white-space: nowrap; }
 #legend svg { vertical-align: middle; margin-right: 4px; }
 #panel { width: 330px; flex: none; }
 #controls button, #controls select { font-size: 14px; margin-right: 4px; }
 #scrub { width: 100%; }
 #caption { font-weight: 600; }
 #reading { list-style: none; padding-left: 0; max-height: 420px; overflow: auto;
            margin: 0; font-size: 13px; }
 #reading li { display: flex; gap: 0.5em; }
 #reading .rank { flex: none; min-width: 3.2ch; text-align: right; color: #666;
                  font-variant-numeric: tabular-nums; }
 #reading li.tied { color: #b71c1c; }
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
<div id="legend"></div>
</div>
<div id="panel">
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
 <p>the robot moves: <b id="motion"></b></p>
 <p id="sensor-line" class="muted"></p>
 <p>reading: <code id="reading-text"></code></p>
 <p id="true-line">true order: <code id="true-text"></code></p>
 <ol id="reading"></ol>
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
  let view = data.view, x0, y0, s, ox, oy;
  function setView(v) {
    view = v;
    const [a, b, c, d] = v === "path" ? data.path_bounds : data.bounds;
    s = Math.min((canvas.width - 2 * M) / (c - a), (canvas.height - 2 * M) / (d - b));
    x0 = a; y0 = b;
    ox = (canvas.width - 2 * M - (c - a) * s) / 2; oy = (canvas.height - 2 * M - (d - b) * s) / 2;
    fitBtn.textContent = v === "path" ? "view: whole path" : "view: landmarks";
    draw();
  }
  const X = x => M + ox + (x - x0) * s, Y = y => canvas.height - M - oy - (y - y0) * s;
  const pos = {};
  data.landmarks.forEach(l => { pos[l.label] = l; });
  let current = 0, timer = null, robot = [0, 0];

  function star(x, y, r) {
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const a = Math.PI / 2 + k * Math.PI / 5, q = k % 2 ? r * 0.45 : r;
      ctx.lineTo(x + q * Math.cos(a), y - q * Math.sin(a));
    }
    ctx.closePath(); ctx.fill();
  }
  let labelKey = "", labelCache = [];
  function placeLabels() {
    // labels that do not pile up: the first free spot around the dot, smaller if crowded,
    // left out if there is none (crowded dots choose first)
    const key = view + s;
    if (key === labelKey) return labelCache;
    const pts = data.landmarks.map(l => [l.label, X(l.x), Y(l.y)]);
    const crowd = pts.map(p => pts.filter(q => Math.hypot(p[1] - q[1], p[2] - q[2]) < 40).length);
    const order = pts.map((_, i) => i).sort((a, b) => crowd[b] - crowd[a] || a - b);
    const boxes = [], out = [];
    const free = b => b[0] >= 0 && b[1] >= 0 && b[2] <= canvas.width && b[3] <= canvas.height
      && boxes.every(o => b[0] >= o[2] || o[0] >= b[2] || b[1] >= o[3] || o[1] >= b[3])
      && pts.every(p => Math.max(b[0] - p[1], 0, p[1] - b[2]) ** 2
                        + Math.max(b[1] - p[2], 0, p[2] - b[3]) ** 2 >= 16);
    order.forEach(i => {
      const [text, x, y] = pts[i];
      for (const size of [11, 10, 9]) {
        ctx.font = size + "px sans-serif";
        const w = ctx.measureText(text).width, h = size;
        const spots = [[x + 5, y - 4], [x - 5 - w, y - 4], [x + 5, y + 4 + h], [x - 5 - w, y + 4 + h],
                       [x + 7, y + h / 2 - 1], [x - 7 - w, y + h / 2 - 1]];
        const hit = spots.find(([u, v]) => free([u - 1, v - h, u + w + 1, v + 2]));
        if (hit) { boxes.push([hit[0] - 1, hit[1] - h, hit[0] + w + 1, hit[1] + 2]); out.push([text, hit[0], hit[1], size]); return; }
      }
    });
    labelKey = key; labelCache = out;
    return out;
  }
  function draw() {
    if (s === undefined) return;
    const f = frames[current];
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    data.edges.forEach(e => {
      if (e.vertex > f.vertex) return;
      ctx.strokeStyle = e.wrong ? ERROR : "#555"; ctx.lineWidth = e.wrong ? 2 : 1;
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
    // the path since the last circumcenter reached is bold, the earlier path faded
    let last = -1;
    data.centers.forEach(c => { if (c.vertex <= f.vertex) last = Math.max(last, c.vertex); });
    for (let i = 1; i <= current; i++) {
      const p = frames[i - 1], q = frames[i], old = q.vertex <= last;
      ctx.globalAlpha = old ? 0.3 : 1; ctx.lineWidth = old ? 1 : 2;
      ctx.strokeStyle = C[p.kind] || "#999";
      ctx.beginPath(); ctx.moveTo(X(p.x), Y(p.y)); ctx.lineTo(X(q.x), Y(q.y)); ctx.stroke();
    }
    ctx.globalAlpha = 1;
    ctx.fillStyle = C.navigation;
    data.centers.forEach(c => { if (c.vertex <= f.vertex) star(X(c.x), Y(c.y), 6); });
    ctx.fillStyle = "#000";
    data.landmarks.forEach(l => {
      ctx.beginPath(); ctx.arc(X(l.x), Y(l.y), 3.5, 0, 2 * Math.PI); ctx.fill();
    });
    placeLabels().forEach(([text, x, y, size]) => {
      ctx.font = size + "px sans-serif"; ctx.fillText(text, x, y);
    });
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
    document.getElementById("nav-label").textContent = f.navigations + " navigations done";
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
    for (let k = 0; k < rows; k++) {
      const g = f.groups[k] || [], li = document.createElement("li");
      const rank = document.createElement("span"), names = document.createElement("span");
      rank.className = "rank"; rank.textContent = (k + 1) + ".";
      names.className = "names"; names.textContent = g.join(" = ");
      li.appendChild(rank); li.appendChild(names);
      if (g.length > 1) li.classList.add("tied");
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
      [line(C.toward), "path: TOWARD a landmark"],
      [line(C.away), "path: AWAY from a landmark"],
      [line(C.slide), "path: along a bisector (Prop. 1)"],
      [svg('<path d="M11 1 L12.6 5.2 L17 5.2 L13.4 8 L14.8 12.6 L11 9.8 L7.2 12.6 L8.6 8 L5 5.2 L9.4 5.2 Z" fill="' + C.navigation + '"/>'),
       "circumcenter reached"],
    ];
    items.push([svg('<line x1="1" y1="7" x2="21" y2="7" stroke="#888" stroke-opacity="0.4"/>'),
                "path before the last circumcenter"]);
    if (data.edges.length) items.push([line("#555"), "Delaunay edge learned"]);
    if (data.edges.some(e => e.wrong)) items.push([line(ERROR), "learned, not Delaunay"]);
    if (data.missing.length) {
      items.push([svg('<line x1="1" y1="7" x2="21" y2="7" stroke="' + ERROR
        + '" stroke-width="2" stroke-dasharray="6 4"/>'), "Delaunay, not learned (at the end)"]);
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
    toCanvas(x, y) { return [X(x), Y(y)]; },
  };
  legend();
  setView(data.view);
})();
</script>
</body></html>
"""
