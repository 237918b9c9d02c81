"""Pictures check their content: pixels, frame counts, face counts, embedded data."""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from distorder import learn as distorder_learn
from distorder.cli import main
from distorder.robot.strategies import learn
from distorder.viz import (
    ResultView,
    RunView,
    animate,
    arrangement_face_count,
    figure_acute,
    figure_obtuse,
    frame_indices,
    navigation_ends,
    new_axes,
    plot_preimages,
    plot_result,
    plot_trajectory,
    preimage_faces,
    read_viewer_data,
    save,
    viewer_data,
)
from distorder.viz._figure import figure_of
from distorder.viz.animate import _Renderer
from distorder.viz.labels import CENTRE, Labels, add_labels
from distorder.viz.preimages import drawable, face_colour
from distorder.viz.result import PROTECTED_WORDS, wrong_edges
from distorder.viz.trajectory import (
    EARLIER_WORDS,
    MOTION_COLOURS,
    map_view,
    navigation_at,
    segments,
)
from distorder.world import World
from distorder.world.landmarks import Landmarks, default_landmarks, generate, sample
from distorder.world.verify import true_hull, true_triangles, verify_triangulation

from .conftest import landmark_sets, true_reading


def _pixels(ax):
    fig = ax.figure
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)


def _pixel_at(ax, img, x, y):
    px, py = ax.transData.transform((x, y))
    h = img.shape[0]
    return img[int(round(h - py)), int(round(px))]


@settings(max_examples=15)
@given(landmark_sets(min_n=3, max_n=6))
def test_preimage_faces_are_the_arrangement(L):
    faces = preimage_faces(L)
    assert len(faces) == arrangement_face_count(L)
    # each face carries the exact reading at a point inside it
    for poly, reading in faces[:25]:
        p = poly.representative_point()
        assert reading == true_reading(L, (p.x, p.y))
    # and the faces tile the view box
    from distorder.viz import view_box

    bx = view_box(L)
    area = (bx[2] - bx[0]) * (bx[3] - bx[1])
    assert sum(poly.area for poly, _ in faces) == pytest.approx(area, rel=1e-9)


def test_preimage_plot_draws_landmarks_over_coloured_faces():
    L = generate(4, seed=5)
    ax = new_axes()
    plot_preimages(L, ax)
    img = _pixels(ax)
    for _, x, y in L:
        assert _pixel_at(ax, img, x, y).sum() < 150  # a black dot
    # faces are coloured: hardly any white inside the axes
    bb = ax.get_window_extent()
    h = img.shape[0]
    inner = img[int(h - bb.y1) + 2 : int(h - bb.y0) - 2, int(bb.x0) + 2 : int(bb.x1) - 2]
    assert (inner.reshape(-1, 3).sum(axis=1) > 750).mean() < 0.02


def test_trajectory_colours_follow_the_primitives():
    fig = figure_obtuse()
    ax = fig.axes[0]
    from matplotlib.collections import LineCollection

    lcs = [a for a in ax.collections if isinstance(a, LineCollection) and len(a.get_segments()) > 0]
    colours = {tuple(np.round(c[:3], 3)) for lc in lcs for c in lc.get_colors()}
    from matplotlib.colors import to_rgb

    # Algorithm 4 uses TOWARD, AWAY and a slide (Fig. 5)
    for kind in ("toward", "away", "slide"):
        assert tuple(np.round(to_rgb(MOTION_COLOURS[kind]), 3)) in colours
    assert figure_acute().axes[0].get_title().startswith("Algorithm 3")


def test_trajectory_segments_and_navigation_ends():
    L = default_landmarks()
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    segs, kinds, starts = segments(world, world.record(robot))
    assert len(segs) == len(kinds) == len(starts) > 100
    ends = navigation_ends(world.record(robot))
    assert len(ends) == res.counters["navigations"]
    pts = world.trajectory_points(world.record(robot))
    for e, (name, _, _) in zip(ends, world.record(robot).navigations, strict=True):
        # the end of each navigation is the circumcenter of its triple: the triple is tied there
        assert world.record(robot).trajectory[e].at.equidistant(*name.split(","))
    ax = new_axes()
    plot_trajectory(world, world.record(robot), ax, circle=tuple(res.triangles[0]))
    img = _pixels(ax)
    x, y = pts[ends[0]]
    assert abs(_pixel_at(ax, img, x, y) - np.array([0xC2, 0x18, 0x5B])).sum() < 120  # a star


def _red(img):
    return ((img[..., 0] > 190) & (img[..., 1] < 80) & (img[..., 2] < 80)).sum()


def test_result_plot_marks_errors_in_red():
    L = generate(12, seed=3)
    res = distorder_learn(L, "walk")
    ax = new_axes()
    artists = plot_result(L, res, ax)
    labels = [t.get_text() for t in artists[-1].get_texts()]
    assert not any("missing" in s or "extra" in s or "verified" in s for s in labels)
    assert _red(_pixels(ax)) == 0
    wrong = list(res.triangles[1:])  # drop a triangle: its private edges go missing
    ax = new_axes()
    ver = verify_triangulation(L, wrong, res.hull)
    artists = plot_result(L, None, ax, triangles=wrong, hull=res.hull, verification=ver)
    labels = [t.get_text() for t in artists[-1].get_texts()]
    assert any(s.startswith("missing") for s in labels)
    assert _red(_pixels(ax)) > 30
    # no verification, no judgement: the same wrong triangles drawn without red
    ax = new_axes()
    artists = plot_result(L, None, ax, triangles=wrong, hull=res.hull)
    assert any("not verified" in t.get_text() for t in artists[-1].get_texts())
    assert _red(_pixels(ax)) == 0


@settings(max_examples=10, deadline=None)
@given(landmark_sets(min_n=4, max_n=9), st.data())
def test_wrong_edges_are_the_symmetric_difference_with_the_truth(L, data):
    truth = set(true_triangles(L))
    learned = data.draw(st.sets(st.sampled_from(sorted(truth)))) | data.draw(
        st.sets(st.tuples(*[st.sampled_from(L.labels)] * 3).map(lambda t: tuple(sorted(t))))
    )
    learned = {t for t in learned if len(set(t)) == 3}
    extra, missing = wrong_edges(learned, verify_triangulation(L, learned))

    def edges(ts):
        return {e for a, b, c in ts for e in ((a, b), (a, c), (b, c))}

    assert extra == edges(learned) - edges(truth)
    assert missing == edges(truth) - edges(learned)


@pytest.fixture(scope="module")
def europe():
    L = sample("european-capitals")
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    return world, robot, res


def test_plot_of_the_sample_reads_at_a_glance(europe, tmp_path):
    world, _, res = europe
    L = world.landmarks
    ax = new_axes()
    artists = plot_result(L, distorder_learn(L, "walk"), ax)
    out = save(ax.figure, tmp_path / "eu.png")
    assert max(Image.open(out).size) >= 800  # big enough by default
    assert ax.get_xlabel().startswith("longitude") and ax.get_ylabel().startswith("latitude")
    # a legend for every mark, outside the data
    legend = artists[-1]
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts[0] == "landmark" and any(t.startswith("Delaunay") for t in texts)
    assert any(t.startswith("convex hull") for t in texts)
    ax.figure.canvas.draw()  # the layout on screen (saving shifts the origin)
    r = ax.figure.canvas.get_renderer()
    assert not legend.get_window_extent(r).overlaps(ax.get_window_extent(r))
    # the labels do not pile up: pairwise disjoint, inside the axes, most of them shown
    labels = next(a for a in artists if isinstance(a, Labels))
    boxes = labels.boxes
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]
    bb = ax.bbox
    assert all(bb.x0 <= b[0] and b[2] <= bb.x1 and bb.y0 <= b[1] and b[3] <= bb.y1 for b in boxes)
    assert labels.shown + len(labels.omitted) == len(L) and labels.shown >= 0.8 * len(L)
    # and no label covers a landmark's dot
    pts = ax.transData.transform(L.xy)
    for b in boxes:
        inside = (pts[:, 0] > b[0]) & (pts[:, 0] < b[2]) & (pts[:, 1] > b[1]) & (pts[:, 1] < b[3])
        assert not inside.any()


# --- labels: next to their point, or farther out with a leader, or reported left out ----


def _laid_out(points, size=3.0):
    """Landmark-style labels at ``points`` on a ``size``-inch axes, laid out."""
    ax = new_axes(size, size)
    ax.set_xlim(-1, 11)
    ax.set_ylim(-1, 11)
    xy = np.array(points, dtype=float)
    labels = Labels([f"p{k}" for k in range(len(xy))], xy)
    ax.add_artist(labels)
    ax.figure.canvas.draw()
    px = ax.figure.dpi / 72
    return ax, labels, ax.transData.transform(xy), px


def _box_gap(b, p):
    """Distance from point p to box b = (x0, y0, x1, y1), by hand (0 inside)."""
    dx = max(b[0] - p[0], 0.0, p[0] - b[2])
    dy = max(b[1] - p[1], 0.0, p[1] - b[3])
    return float(np.hypot(dx, dy))


crowds = st.lists(
    st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=2, max_size=30
) | st.lists(  # a tight cluster, as the small capitals of Europe
    st.tuples(st.floats(4, 5.5), st.floats(4, 5.5)), min_size=4, max_size=16
)


@settings(max_examples=30)
@given(crowds)
def test_labels_neither_overlap_nor_lie_about_their_point(points):
    from shapely.geometry import LineString
    from shapely.geometry import box as shapely_box

    from distorder.viz.labels import AROUND, LEADS, NEAR

    ax, labels, pts, px = _laid_out(points)
    placed = labels.placed
    assert labels.shown + len(labels.omitted) == len(points)
    assert sorted(labels.omitted) == sorted(
        labels.texts[k] for k in set(range(len(points))) - {p.i for p in placed}
    )
    boxes = [shapely_box(*p.box) for p in placed]
    r = labels.radius * px
    beside = max(np.hypot(dx, dy) for dx, dy, _, _ in AROUND) * px  # the farthest spot next to
    for k, p in enumerate(placed):
        own = pts[p.i]
        # points that coincide on the page cannot be told apart
        others = [q for q in pts if np.hypot(*(q - own)) > r]
        gap = _box_gap(p.box, own)
        for o, b in enumerate(boxes):  # no two labels overlap
            assert o == k or b.intersection(boxes[k]).area < 1e-9
        if p.leader is None:  # next to its point, and plainly its point's
            assert gap <= beside
            assert all(_box_gap(p.box, q) >= gap + NEAR * px - 1e-9 for q in others)
        else:  # farther out, and the leader joins this label to this point
            # on the first ring at least; the box's side nearest the point is within 30
            # degrees of the ring's direction, and the box has a pixel of margin
            assert gap >= LEADS[0] * px * np.sqrt(3) / 2 - 2 > beside
            start, end = np.array(p.leader[:2]), np.array(p.leader[2:])
            assert np.hypot(*(start - own)) == pytest.approx(r)
            assert _box_gap(p.box, end) == pytest.approx(0, abs=1e-9)  # on the box
            assert np.hypot(*(end - own)) == pytest.approx(gap)  # its nearest point
            line = LineString([start, end])
            assert all(
                line.distance(shapely_box(q[0], q[1], q[0], q[1])) >= r - 1e-6 for q in others
            )
            for o, b in enumerate(boxes):  # it crosses no other label, no other leader
                assert o == k or line.intersection(b).length < 1e-9
                lead = placed[o].leader
                if o != k and lead is not None:
                    assert not line.crosses(LineString([lead[:2], lead[2:]]))


def test_the_small_capitals_of_europe_are_labelled_readably_each_at_its_own_point(europe, tmp_path):
    """The crowd from Andorra to San Marino: labelled at a size one can read (at 6 points
    they were 6 pixels tall), a few left out and counted rather than shrunk, and none next
    to a neighbour's dot (Rome's sat nearer San Marino's)."""
    from distorder.viz.labels import MIN_SIZE

    world, _, res = europe
    L = world.landmarks
    ax = new_axes()
    artists = plot_result(L, res, ax)
    save(ax.figure, tmp_path / "eu.png")
    ax.figure.canvas.draw()
    labels = next(a for a in artists if isinstance(a, Labels))
    assert len(labels.omitted) <= 5 and labels.leaders
    assert (labels.note is not None) == bool(labels.omitted)
    assert min(t.get_fontsize() for t, _ in labels._placed) >= MIN_SIZE
    pts = ax.transData.transform(L.xy)
    r = labels.radius * ax.figure.dpi / 72
    for p in labels.placed:
        if p.leader is None:  # Rome and Vatican City are one dot on the page
            own = _box_gap(p.box, pts[p.i])
            others = [q for q in pts if np.hypot(*(q - pts[p.i])) > r]
            assert all(_box_gap(p.box, q) > own for q in others), L.labels[p.i]


def test_no_label_at_a_point_is_too_small_to_read(tmp_path):
    """At the pictures' 100 dpi a label's capital is at least 9 pixels tall, whatever
    sizes a caller asks for, and an "F" keeps its bars under its halo (drawn as paths,
    snapped to whole pixels, a small one lost them and read as a "⊢"). Labels inside a
    region (a preimage's face) keep the sizes that fit their region."""
    from shapely.geometry import box as shapely_box

    from distorder.viz.labels import MIN_SIZE

    xy = np.array([[5.0, 5.0]])
    assert Labels(["a"], xy, sizes=(8, 7, 6)).sizes == [MIN_SIZE]
    assert Labels(["a"], xy, sizes=(11, 10)).sizes == [11.0, 10.0]
    inside = Labels(["a"], xy, sizes=(6.5, 5.5), within=[shapely_box(0, 0, 10, 10)])
    assert inside.region_sizes == [6.5, 5.5]

    def ink(**kw):  # the dark pixels of an "F" asked for at 6 points, written at 100 dpi
        ax = new_axes(1.5, 1.0)
        ax.set_xlim(0, 10)
        ax.set_ylim(0, 10)
        ax.set_axis_off()
        labels = add_labels(ax, ["F"], xy, sizes=(6,), obstacles=np.empty((0, 2)), **kw)
        ax.figure.savefig(tmp_path / "f.png", dpi=100)
        assert labels.shown == 1
        dark = np.asarray(Image.open(tmp_path / "f.png").convert("L")) < 200
        rows, _ = np.nonzero(dark)
        return dark[rows.min() : rows.max() + 1]

    assert len(ink()) >= 9  # at a point: the capital's height, in pixels
    small = ink(spots=CENTRE, within=[shapely_box(0, 0, 10, 10)])  # in a region, 6 points
    assert small.shape[0] >= 5
    bars = small.sum(axis=1) >= 3  # the rows wider than the stem: the top and middle bars
    assert bars[0] and bars[1:].any(), small.astype(int)
    # the pictures' landmark labels, none smaller, in the demo's picture and a crowd's
    for L in (default_landmarks(), sample("european-capitals")):
        artists = plot_result(L, distorder_learn(L, "walk"))
        figure_of(artists[-1].axes).canvas.draw()
        labels = next(a for a in artists if isinstance(a, Labels))
        assert labels.shown and min(t.get_fontsize() for t, _ in labels._placed) >= MIN_SIZE


def test_leaders_are_drawn_unlike_any_line_of_data(europe):
    """A leader is a fine grey dotted line, not the route's dark dotted straight line (Rome
    and San Marino's leaders read as more straight lines) nor any other line drawn."""
    from matplotlib.colors import to_rgba
    from matplotlib.lines import Line2D

    from distorder.viz.labels import LEADER
    from distorder.viz.tasks import plot_patrol, plot_route

    world, _, res = europe
    L = world.landmarks
    route = ["Paris", "Luxembourg", "Vaduz", "Vienna", "Budapest", "Belgrade", "Athens"]
    edges = set(res.edges) | set(zip(route, route[1:], strict=False))
    W = ["Prague", "Bratislava", "Warsaw"]
    pictures = [
        plot_route(L, edges, route),
        plot_result(L, res),
        plot_patrol(L, res.edges, ["Vienna"], W, W),
    ]
    leader = (to_rgba(LEADER["colors"]), LEADER["linestyles"][1])
    grey = to_rgba(LEADER["colors"])[0]
    assert 0.35 <= grey <= 0.7  # grey, lighter than the map's dark lines
    for artists in pictures:
        ax = artists[-1].axes
        figure_of(ax).canvas.draw()
        labels = next(a for a in ax.artists if isinstance(a, Labels))
        assert labels._lines is not None
        assert to_rgba(labels._lines.get_colors()[0]) == leader[0]
        scale = LEADER["linewidths"]
        assert [d for _, d in labels._lines.get_linestyle()] == [[v * scale for v in leader[1]]]
        for line in ax.lines:  # no line of data is drawn so
            assert isinstance(line, Line2D)
            same = to_rgba(line.get_color()) == leader[0]
            assert not (same and line.get_linestyle() not in ("-", "None", "")), line
        for coll in ax.collections:
            colours = {to_rgba(c) for c in np.atleast_2d(coll.get_edgecolor())}
            dashed = any(d is not None for _, d in coll.get_linestyle())
            assert not (leader[0] in colours and dashed), coll
    straight = next(ln for ln in pictures[0][-1].axes.lines if ln.get_linestyle() == ":")
    assert to_rgba(straight.get_color()) != leader[0]


def test_a_figure_says_how_many_labels_it_left_out(tmp_path):
    grid = [(x, y) for x in np.linspace(0, 10, 9) for y in np.linspace(0, 10, 9)]
    ax, labels, _, _ = _laid_out(grid, size=1.6)
    n = len(labels.omitted)
    assert n > 5 and labels.note is not None
    first = ", ".join(labels.omitted[:3])  # three named, the rest counted
    assert labels.note.get_text() == f"{n} labels not shown (no room): {first} and {n - 3} more"
    # under the axes, and inside the picture written
    r = ax.figure.canvas.get_renderer()
    box = labels.note.get_window_extent(r)
    assert box.y1 <= ax.bbox.y0 and not box.overlaps(ax.xaxis.get_tightbbox(r))
    tight = ax.figure.get_tightbbox(r)  # inches
    dpi = ax.figure.dpi
    assert tight.y0 * dpi <= box.y0 and box.x1 <= tight.x1 * dpi + 1e-6
    # a few are named
    ax, labels, _, _ = _laid_out([(5, 5), (5, 5.08), (5.08, 5), (5.08, 5.08)], size=1.0)
    if labels.omitted:
        assert all(t in labels.note.get_text() for t in labels.omitted)
    # the result's picture says it too, in the file written
    L = generate(150, seed=1)
    ax = new_axes(2.5, 2.5)
    artists = plot_result(L, triangles=[], ax=ax)
    out = save(ax.figure, tmp_path / "crowd.png")
    labels = next(a for a in artists if isinstance(a, Labels))
    assert labels.note is not None and labels.note.get_text().startswith(
        f"{len(labels.omitted)} labels not shown"
    )
    labels.use_note, labels._key = False, None  # the same picture without the note
    bare = save(ax.figure, tmp_path / "bare.png")

    def inches(p):  # the height written (the dpi is chosen for at least 800 px across)
        im = Image.open(p)
        return im.size[1] / im.info["dpi"][1]

    assert inches(out) > inches(bare)  # the note is in the file


def test_the_layout_is_the_same_each_time_and_follows_the_view():
    points = [(x, 0.37 * x % 3 + 4) for x in np.linspace(3, 7, 14)]
    ax, labels, _, _ = _laid_out(points)
    first = (labels.boxes, labels.leaders, labels.omitted)
    labels._key = None  # force a new layout of the same view
    ax.figure.canvas.draw()
    assert (labels.boxes, labels.leaders, labels.omitted) == first
    ax.set_xlim(2, 8)  # zoomed in: laid out again, as a new figure of this view is
    ax.figure.canvas.draw()
    again, fresh, _, _ = _laid_out(points)
    fresh.axes.set_xlim(2, 8)
    again.figure.canvas.draw()
    assert labels.boxes != first[0] and labels.boxes == fresh.boxes


def test_dpi_is_honoured_and_sets_without_units_have_bare_axes(tmp_path):
    L = generate(8, seed=2)
    ax = new_axes()
    plot_result(L, distorder_learn(L, "walk"), ax)
    assert ax.get_xlabel() == "" and ax.get_ylabel() == ""
    small = Image.open(save(ax.figure, tmp_path / "a.png", dpi=50)).size
    big = Image.open(save(ax.figure, tmp_path / "b.png", dpi=200)).size
    assert big[0] == pytest.approx(4 * small[0], rel=0.03)
    ax = new_axes()
    plot_result(L, distorder_learn(L, "walk"), ax, xlabel="east (m)", ylabel="north (m)")
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("east (m)", "north (m)")


def test_frame_budget_keeps_navigation_ends():
    ends = list(range(5, 10_000, 50))
    idx = frame_indices(10_000, ends, 300)
    assert len(idx) == 300 and idx == sorted(set(idx)) and idx[-1] == 9_999
    assert set(ends) <= set(idx)
    idx = frame_indices(10_000, list(range(0, 10_000, 3)), 120)
    assert len(idx) == 120
    assert frame_indices(50, [10], 300) == list(range(50))


@pytest.mark.parametrize("budget", [2, 3, 4, 5])
def test_a_small_frame_budget_with_more_navigations_than_room(budget):
    """``--frames 3`` on a run of 57 navigations divided by zero (budget - 3): the first
    and last vertex and, between them, ends of navigations spread over the run."""
    ends = list(range(10, 1_000, 17))
    idx = frame_indices(1_000, ends, budget)
    assert len(idx) == budget and idx == sorted(set(idx)) and idx[0] == 0 and idx[-1] == 999
    assert set(idx[1:-1]) <= set(ends)
    if budget == 3:  # the one end there is room for is the middle one, not the first
        assert idx[1] == ends[len(ends) // 2]


@pytest.fixture(scope="module")
def walk_run():
    L = default_landmarks()
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    return world, robot, res


@pytest.mark.slow
def test_gif_has_the_budgeted_frames_streamed(walk_run, tmp_path):
    world, robot, _ = walk_run
    out = tmp_path / "run.gif"
    assert animate(world, world.record(robot), out, budget=40) == 40
    im = Image.open(out)
    assert im.n_frames == 40 and max(im.size) >= 800
    im.seek(39)
    last = np.asarray(im.convert("RGB")).astype(int)
    im.seek(0)
    first = np.asarray(im.convert("RGB")).astype(int)
    assert np.abs(last - first).sum() > 0  # the path grows


def test_a_gif_frame_is_the_changed_rectangle_drawn_over_the_last(tmp_path):
    """After the first frame only the rectangle that changed is stored, at its offset: the
    frames a decoder composes are the source frames mapped onto the palette, pixel for
    pixel (unchanged frames and changes at the edges included)."""
    from distorder.viz.animate import GifStream

    rng = np.random.default_rng(1)
    img = rng.integers(0, 255, (60, 80, 3)).astype(np.uint8)
    frames = []
    for k in range(8):
        img = img.copy()
        if k % 3 != 2:  # every third frame unchanged
            y, x = (0, 0) if k == 1 else (int(rng.integers(0, 53)), int(rng.integers(0, 71)))
            img[y : y + 7, x : x + 9] = rng.integers(0, 255, 3)
        frames.append(Image.fromarray(img))
    palette = frames[-1].quantize(colors=64)
    out = tmp_path / "t.gif"
    gif = GifStream(out, palette, fps=5)
    for f in frames:
        gif.add(f)
    gif.close()
    im = Image.open(out)
    assert im.n_frames == len(frames)
    for k, f in enumerate(frames):
        im.seek(k)
        want = f.quantize(palette=palette, dither=Image.Dither.NONE).convert("RGB")
        assert np.array_equal(np.asarray(im.convert("RGB")), np.asarray(want)), k
    one = tmp_path / "one.gif"  # the first frame alone: the others add only their changes
    gif = GifStream(one, palette, fps=5)
    gif.add(frames[0])
    gif.close()
    assert out.stat().st_size < 2 * one.stat().st_size


def test_animation_says_in_words_where_the_run_is(europe):
    world, robot, _ = europe
    rec = world.record(robot)
    n = len(rec.navigations)
    for k, (name, start, end) in enumerate(rec.navigations[::17]):
        k = rec.navigations.index((name, start, end))
        caption = navigation_at(rec, end)
        a, b, c = name.split(",")
        assert caption == f"navigation {k + 1} of {n}: circumcenter of {a}, {b}, {c}"
        assert rec.trajectory[end].at.equidistant(a, b, c)  # the robot is at the circumcenter
    assert navigation_at(rec, 0).startswith("before the first")
    r = _Renderer(world, rec, 6.4, 100)
    r.frame(rec.navigations[3][2])
    assert r.title.get_text() == navigation_at(rec, rec.navigations[3][2])
    texts = [t.get_text() for t in r.fig.legends[0].get_texts()]
    assert "robot" in texts and "circumcenter reached" in texts and "landmark" in texts


def test_a_gif_counts_its_frames_and_steps_as_the_viewer_and_says_whose_reading(
    walk_run, tmp_path, monkeypatch
):
    """Each frame's subtitle gives the reading of the landmarks the robot tracks (named so:
    the viewer lists the nearest of all landmarks apart), and counts as the HTML viewer
    does, from 1 and the last equal to the total: "frame 40 of 40 (step S of S)"."""
    import importlib

    animation = importlib.import_module("distorder.viz.animate")  # the module, not animate()
    world, robot, _ = walk_run
    rec = world.record(robot)
    seen: list[tuple[int, str]] = []
    frame = animation._Renderer.frame

    def spy(self, idx, shown=None):
        img = frame(self, idx, shown)
        seen.append((idx, self.subtitle.get_text()))
        return img

    monkeypatch.setattr(animation._Renderer, "frame", spy)
    assert animate(world, rec, tmp_path / "run.gif", budget=40) == 40
    steps = len(rec.trajectory)
    assert steps == viewer_data(world, rec)["vertices"]  # what the viewer counts to
    written = seen[1:]  # the first renders the last frame, for the palette
    assert len(written) == 40
    for k, (idx, text) in enumerate(written, 1):
        groups = rec.trajectory[idx].at.groups()
        reading = " < ".join(" = ".join(g) for g in groups[:3])
        assert f"reading (tracked): {reading}" in text and "nearest" not in text
        assert text.endswith(f"frame {k} of 40 (step {idx + 1} of {steps})"), text
    assert written[0][1].endswith(f"frame 1 of 40 (step 1 of {steps})")
    assert written[-1][1].endswith(f"frame 40 of 40 (step {steps} of {steps})")
    r = animation._Renderer(world, rec, 6.4, 100)
    frame(r, 0)  # a frame on its own counts the steps only
    assert r.subtitle.get_text().endswith(f"·   step 1 of {steps}")


def test_a_gif_legend_shows_the_faded_paths_in_their_colours(walk_run):
    """The swatch of the faded navigations is drawn as they are: in the colours of their
    primitives, faded (as the viewer's legend), not in one grey."""
    from matplotlib.colors import to_rgba

    from distorder.viz.animate import _legend

    world, robot, _ = walk_run
    r = _Renderer(world, world.record(robot), 6.4, 100)
    r.frame(len(world.record(robot).trajectory) - 1)  # the last frame: every entry
    (legend,) = r.fig.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert "path of the last 3 navigations, faded" in texts
    assert EARLIER_WORDS in texts  # the viewer's words (test_viewer_browser)
    entry = next(h for h in _legend(sorted(MOTION_COLOURS), True, False, 3) if isinstance(h, tuple))
    assert entry[0].get_label() == "path of the last 3 navigations, faded"
    assert [to_rgba(h.get_color(), h.get_alpha()) for h in entry] == [
        to_rgba(c, 0.5) for c in MOTION_COLOURS.values()
    ]
    kinds = ["toward", "slide"]  # only the primitives the run used
    faded = next(h for h in _legend(kinds, True, False, 3) if isinstance(h, tuple))
    assert [h.get_color() for h in faded] == [MOTION_COLOURS[k] for k in kinds]
    assert not any(isinstance(h, tuple) for h in _legend(kinds, True, False, 0))  # none faded
    # the legend draws one swatch per colour, side by side
    drawn = [h for h in legend.legend_handles if h is not None]
    colours = {to_rgba(c) for c in MOTION_COLOURS.values()}
    assert sum(to_rgba(h.get_color()) in colours and h.get_alpha() == 0.5 for h in drawn) >= 1


def test_far_paths_get_an_inset_and_the_map_keeps_the_landmarks(europe, walk_run):
    world, robot, _ = europe
    pts = world.trajectory_points(world.record(robot))
    view, whole = map_view(world, pts)
    assert whole is not None  # this run goes far: an inset shows all of it
    assert whole[0] <= pts[:, 0].min() and pts[:, 0].max() <= whole[2]
    assert whole[1] <= pts[:, 1].min() and pts[:, 1].max() <= whole[3]
    # the map is the landmarks' own frame, so they keep their size
    lo, hi = world.landmarks.xy.min(axis=0), world.landmarks.xy.max(axis=0)
    assert (view[2] - view[0]) < 1.5 * (hi[0] - lo[0])
    r = _Renderer(world, world.record(robot), 6.4, 100)
    far = int(np.argmax(np.abs(pts[:, 1] - pts[:, 1].mean())))
    img = np.asarray(r.frame(far)).astype(int)
    assert r.inset is not None and len(r.beyond.get_xdata()) == 1  # drawn at the edge
    assert (np.abs(img - np.array([0xFF, 0xEB, 0x3B])).sum(axis=2) < 40).sum() > 20  # visible
    w2, rob2, _ = walk_run
    assert map_view(w2, np.array([[50.0, 50.0]]))[1] is None
    # the static picture does the same: the landmarks' frame, the whole run beside it
    ax = new_axes()
    inset = plot_trajectory(world, world.record(robot), ax)[-1]
    assert ax.get_xlim() == pytest.approx(view[0::2]) and ax.get_ylim() == pytest.approx(view[1::2])
    assert inset in ax.child_axes and inset.get_ylim()[0] <= pts[:, 1].min()


# --- a long patrol's animation: old navigations fade, W is drawn once it is known -------


@pytest.fixture(scope="module")
def patrol_run():
    from distorder.robot.strategies import info
    from distorder.viz.animate import Patrol

    L = generate(30, seed=3)
    world = World(L)
    robot = world.robot()
    walk = info("walk")
    own = walk.function(robot)
    centre = L.xy.mean(axis=0)
    inside = [x for x in L.labels if x not in true_hull(L)]
    protect = [min(inside, key=lambda x: np.hypot(*(np.array(L[x]) - centre)))]
    W, cycle = walk.patrol(robot, own, protect)
    return world, robot, Patrol(W, cycle, protect, robot.counters.navigations)


def test_the_protected_landmarks_have_one_name_a_user_knows_in_every_picture():
    """The legend names them in words, as the HTML viewer does: "M" (the paper's letter)
    means nothing to a user, who gave them with --protect."""
    from distorder.viz import html
    from distorder.viz.result import plot_protected

    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    assert plot_protected(L, ["l3"], new_axes())[1].get_label() == PROTECTED_WORDS
    assert "(M)" not in PROTECTED_WORDS and "protected" in PROTECTED_WORDS
    # the viewer is given the words (its legend shows them: test_viewer_browser), and
    # has none of its own
    page = Path(html.__file__).read_text().split("_PAGE = ", 1)[1]
    assert f'"{PROTECTED_WORDS}"' not in page and "(M)" not in page
    assert "data.words.protected" in page
    world = World(L)
    robot = world.robot()
    robot.toward("l3")
    assert viewer_data(world, world.record(robot))["words"]["protected"] == PROTECTED_WORDS


def test_a_patrol_animation_draws_W_once_the_robot_knows_it(patrol_run, tmp_path):
    world, robot, patrol = patrol_run
    rec = world.record(robot)
    r = _Renderer(world, rec, 6.4, 100, patrol=patrol)
    known = rec.navigations[patrol.known - 1][2]
    assert known > 0
    r.frame(max(known - 1, 0))
    assert r.patrol and not any(a.get_visible() for a in r.patrol)  # not yet known
    before = [t.get_text() for t in r.fig.legends[0].get_texts()]  # nor named in the legend
    assert not any(t.startswith("patrol set W") for t in before) and PROTECTED_WORDS in before
    r.frame(known)
    assert all(a.get_visible() for a in r.patrol)
    assert any(t.get_text().startswith("patrol set W") for t in r.fig.legends[0].get_texts())
    last = np.asarray(r.frame(len(rec.trajectory) - 1)).astype(int)
    assert all(a.get_visible() and a in r.ax.patches for a in r.patrol)
    ring = np.array([world.landmarks[x] for x in patrol.cycle])
    assert np.allclose(r.patrol[1].get_xy()[: len(ring)], ring)  # W's own cycle
    legend = r.fig.legends[0]
    texts = [t.get_text() for t in legend.get_texts()]
    assert f"patrol set W: {len(patrol.W)} landmarks" in texts and PROTECTED_WORDS in texts
    # W's outline shows in the last frame's pixels, in its colour
    from matplotlib.colors import to_rgb

    from distorder.viz.tasks import GREEDY

    colour = np.array(to_rgb(GREEDY)) * 255
    assert (np.abs(last - colour).sum(axis=2) < 40).sum() > 50
    # and the CLI passes the patrol on
    L = tmp_path / "l.csv"
    world.landmarks.save(L)
    gif = tmp_path / "p.gif"
    args = ["patrol", str(L), "--protect", patrol.protect[0], "--animate", str(gif), "--quiet"]
    assert main([*args, "--frames", "20"]) == 0
    assert Image.open(gif).n_frames == 20


@pytest.mark.parametrize("recent", [0, 1, 3])
def test_a_long_animation_draws_only_the_last_few_navigations_in_full(patrol_run, recent):
    from bisect import bisect_left

    world, robot, patrol = patrol_run
    rec = world.record(robot)
    assert len(rec.navigations) > 50  # a long run
    r = _Renderer(world, rec, 6.4, 100, patrol=patrol, recent=recent)
    _, _, starts = segments(world, rec)
    ends = [e for _, s, e in rec.navigations if e >= s]
    for idx in np.linspace(0, len(rec.trajectory) - 1, 9).round().astype(int):
        r.frame(int(idx))
        done = [e for e in ends if e <= idx]
        faint, old = len(r.faint.get_segments()), len(r.old.get_segments())
        bold = len(r.lines.get_segments())
        assert faint + old + bold == int(np.searchsorted(starts, idx))  # nothing dropped
        # the faded layer holds at most `recent` navigations, all before the one under way
        navs = {bisect_left(done, int(starts[j])) for j in range(faint, faint + old)}
        assert len(navs) <= recent
        assert all(n < len(done) for n in navs)
        full, small = len(r.stars.get_xdata()), len(r.old_stars.get_xdata())
        assert full == min(recent, len(done)) and full + small == len(done)


@pytest.mark.slow
def test_mp4_when_ffmpeg_is_present(walk_run, tmp_path):
    import imageio_ffmpeg

    world, robot, _ = walk_run
    out = tmp_path / "run.mp4"
    assert animate(world, world.record(robot), out, budget=24) == 24
    frames, _secs = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 24


def test_html_viewer_data_round_trips(walk_run, tmp_path):
    world, robot, res = walk_run
    out = tmp_path / "run.html"
    n = animate(world, world.record(robot), out, result=res)
    data = read_viewer_data(out)
    assert data == viewer_data(world, world.record(robot), res)
    assert len(data["frames"]) == n == len(world.record(robot).trajectory)
    for f in data["frames"][::37]:
        assert f["reading"] == str(world.record(robot).trajectory[f["vertex"]].at)
    assert {tuple(sorted((e["a"], e["b"]))) for e in data["edges"]} == set(res.edges)
    text = out.read_text()
    assert "http" not in text.replace("http-equiv", "")  # no network


def test_html_viewer_embeds_a_patrol_from_the_navigation_that_finds_it(patrol_run, tmp_path):
    import json

    from distorder.viz import write_viewer
    from distorder.viz.animate import RECENT
    from distorder.viz.result import PROTECTED
    from distorder.viz.tasks import GREEDY

    world, robot, patrol = patrol_run
    rec = world.record(robot)
    out = tmp_path / "patrol.html"
    write_viewer(out, world, rec, patrol=patrol)
    data = read_viewer_data(out)
    P = data["patrol"]
    M = list(patrol.protect)
    assert (P["W"], P["cycle"], P["protect"]) == (list(patrol.W), list(patrol.cycle), M)
    assert (P["colour"], P["ring"]) == (GREEDY, PROTECTED)
    found = rec.navigations[patrol.known - 1][2]  # the end of the navigation that finds W
    assert P["vertex"] == found and found in {f["vertex"] for f in data["frames"]}
    assert data["recent"] == RECENT
    # without a patrol there is none; W of unknown date is drawn at the end
    assert viewer_data(world, rec)["patrol"] is None
    last = viewer_data(world, rec, patrol=patrol._replace(known=None))["patrol"]["vertex"]
    assert last == len(rec.trajectory) - 1
    assert viewer_data(world, rec, recent=1)["recent"] == 1
    with pytest.raises(ValueError, match="recent"):
        viewer_data(world, rec, recent=-1)
    # animate(...) to an .html passes the patrol and recent on to the viewer
    from distorder.viz import animate

    animate(world, rec, tmp_path / "a.html", patrol=patrol, recent=2)
    data = read_viewer_data(tmp_path / "a.html")
    assert data["patrol"]["W"] == list(patrol.W) and data["recent"] == 2
    # the command line writes it: the W it reports, drawn from the navigation after
    # learning and the patrol search
    L, page, doc = tmp_path / "l.csv", tmp_path / "cli.html", tmp_path / "p.json"
    world.landmarks.save(L)
    args = ["patrol", str(L), "--protect", M[0], "--laps", "1", "--json", str(doc)]
    assert main([*args, "--animate", str(page), "--quiet"]) == 0
    P, report = read_viewer_data(page)["patrol"], json.loads(doc.read_text())
    assert P["W"] == report["W"] and P["cycle"] == report["cycle"] and P["protect"] == M
    stats = report["stats"]
    navs = read_viewer_data(page)["frames"][-1]["navigations"]
    assert navs == stats["navigations"] + stats["patrol_navigations"] + stats["lap_navigations"]
    known = stats["navigations"] + stats["patrol_navigations"]
    frames = read_viewer_data(page)["frames"]
    first = next(f for f in frames if f["vertex"] >= P["vertex"])
    assert first["navigations"] == known  # W shows once the search for it is done


def test_html_viewer_lists_the_nearest_of_all_landmarks_exactly(walk_run):
    """Every frame's list of all landmarks, nearest first, against the exact rational
    distances at the frame's vertex (a brute force independent of the lazy reading)."""
    from fractions import Fraction

    from distorder.viz.html import NEAREST_SHOWN

    world, robot, res = walk_run
    record = world.record(robot)
    data = viewer_data(world, record, res)
    pts = {
        x: (Fraction(a), Fraction(b))
        for x, (a, b) in zip(world.landmarks.labels, world.landmarks.points(), strict=True)
    }
    for f in data["frames"][::11]:
        x, y = world.vertex_point(record.trajectory[f["vertex"]])
        d = {lab: (px - x) ** 2 + (py - y) ** 2 for lab, (px, py) in pts.items()}
        ranked = sorted(d, key=lambda lab: (d[lab], lab))[:NEAREST_SHOWN]
        groups: list[list[str]] = []
        for lab in ranked:
            if groups and d[groups[-1][0]] == d[lab]:
                groups[-1].append(lab)
            else:
                groups.append([lab])
        assert [sorted(g) for g in f["nearest"]] == groups


def test_jupyter_display(walk_run):
    world, robot, res = walk_run
    for view in (RunView(world, world.record(robot)), ResultView(world.landmarks, res)):
        png = view._repr_png_()
        assert png.startswith(b"\x89PNG")
        assert Image.open(io.BytesIO(png)).size[0] > 200
    assert "Delaunay triangles" in res._repr_html_()


@pytest.mark.slow
def test_cli_pictures(tmp_path, capsys):
    L = generate(6, seed=8)
    p = tmp_path / "l.csv"
    L.save(p)
    png, gif, html = tmp_path / "r.png", tmp_path / "r.gif", tmp_path / "r.html"
    assert (
        main(
            [
                "learn",
                str(p),
                "--strategy",
                "walk",
                "--plot",
                str(png),
                "--animate",
                str(gif),
                "--frames",
                "20",
                "--quiet",
            ]
        )
        == 0
    )
    assert max(Image.open(png).size) >= 800 and Image.open(gif).n_frames == 20
    assert main(["learn", str(p), "--strategy", "paper", "--animate", str(html), "--quiet"]) == 0
    assert read_viewer_data(html)["strategy"] == "paper"
    pre = tmp_path / "pre.png"
    assert main(["preimages", str(p), "--plot", str(pre)]) == 0
    assert f"{arrangement_face_count(L)} preimage faces" in capsys.readouterr().out
    demo = tmp_path / "demo.png"
    assert main(["demo", "--quiet", "--out", str(demo)]) == 0
    assert str(demo) in capsys.readouterr().out and Image.open(demo).size[0] > 200
    assert main(["learn", str(p), "--animate", str(tmp_path / "x.avi")]) == 2
    assert main(["learn", str(p), "--plot", str(tmp_path / "x.txt")]) == 2
    big = tmp_path / "big.csv"
    generate(40, seed=1).save(big)
    assert main(["preimages", str(big), "--plot", str(pre)]) == 2


def test_preimages_have_a_colour_key():
    L = generate(6, seed=4)
    artists = plot_preimages(L, new_axes(), quiet=True)
    legend = artists[-1]
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == ["landmark"] + [f"nearest: {x}" for x in L.labels]
    assert "nearest landmark" in legend.get_title().get_text()
    # each key colour is the hue of the faces nearest to that landmark
    import colorsys

    for x, patch in zip(L.labels, legend.legend_handles[1:], strict=True):
        hues = {
            round(colorsys.rgb_to_hls(*face_colour(r, L.labels))[0], 6)
            for _, r in preimage_faces(L)
            if r.order[0] == x
        }
        assert hues == {round(colorsys.rgb_to_hls(*patch.get_facecolor()[:3])[0], 6)}


def test_landmarks_from_points_plot_small_sets():
    L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.5), (1.0, 3.0)], labels="abc")
    assert len(preimage_faces(L)) == arrangement_face_count(L) == 6


@pytest.mark.parametrize(
    "scale, shift", [(1e-200, 5e-199), (1e250, 0.0), (1.0, 1e12), (1.0, -5e15), (1e-9, 0.0)]
)
def test_a_preimage_map_far_from_unit_coordinates_is_drawn_from_a_similar_copy(scale, shift):
    """The distance ordering is invariant under translation and scaling: the map of a set
    at 1e-200 (where the float geometry breaks down), at 1e250, 1e12 or -5e15 from the
    origin is that of the same set near the origin, and the picture says how it is drawn,
    by the rule of every picture (shift_for): a set 1e-9 across is drawn as it is, as
    ``learn --plot`` draws it."""
    from fractions import Fraction

    from distorder.viz._figure import shift_for

    L = generate(6, seed=3)
    far = Landmarks(L.labels, L.xy * scale + shift)
    copy, note = drawable(far)
    assert len(preimage_faces(copy)) == len(preimage_faces(L))
    assert drawable(L) == (L, None)
    rule = shift_for(far)
    if scale == 1e-9:
        assert rule is None and note is None and copy == far
        return
    # the note names the axes as Shift names them: "x - 1e12", "x + 5e15", "x / 1e-199"
    assert note == f"coordinates drawn as {rule.label('x')}, {rule.label('y')}"
    assert " - -" not in note and "e+" not in note
    m = re.fullmatch(
        r"coordinates drawn as \(?x(?: ([-+]) (\S+?))?\)?(?: / (\S+))?, "
        r"\(?y(?: ([-+]) (\S+?))?\)?(?: / (\S+))?",
        note,
    )
    assert m is not None, note
    sx, ox, kx, sy, oy, ky = m.groups()
    origin = [(-1 if s == "+" else 1) * float(o) if o else 0.0 for s, o in ((sx, ox), (sy, oy))]
    k = [float(v) if v else 1.0 for v in (kx, ky)]
    # each drawn point is the exact (x - ox) / k, rounded: read back from the note
    for (x, y), (u, v) in zip(far.xy, copy.xy, strict=True):
        for c, o, kk, d in ((x, origin[0], k[0], u), (y, origin[1], k[1], v)):
            want = float((Fraction(float(c)) - Fraction(o)) / Fraction(kk))
            assert d == pytest.approx(want, rel=1e-12, abs=1e-12)


def test_the_preimage_map_and_the_result_picture_draw_a_set_alike():
    """One rule: the preimage map names its axes as learn --plot names them."""
    far = Landmarks.from_points([(-5e15, 3.0), (-5e15 + 4, 3.5), (-5e15 + 1, 6.0), (-5e15 + 3, 5)])
    pre = plot_preimages(far, quiet=True)[0].axes
    res = plot_result(far, distorder_learn(far, "walk"))[0].axes
    assert pre.get_xlabel() == res.get_xlabel() == "x + 5e15"
    assert pre.get_ylabel() == res.get_ylabel()


def test_the_scaled_preimage_maps_note_names_its_origin_exactly():
    pts = [(1e15, 1e15), (1e15 + 1, 1e15), (1e15, 1e15 + 3), (1e15 + 5, 1e15 + 7)]
    copy, note = drawable(Landmarks.from_points(pts))
    assert note == "coordinates drawn as x - 1e15, y - 1e15"
    assert copy.xy.tolist() == [[0, 0], [1, 0], [0, 3], [5, 7]]


def test_a_preimage_map_of_distances_spanning_too_much_is_refused(tmp_path, capsys):
    L = Landmarks.from_points([(0, 0), (1e-9, 1e-10), (50, 3), (20, 40)])
    with pytest.raises(ValueError, match="distances span"):
        drawable(L)
    L.save(tmp_path / "l.csv")
    assert main(["preimages", str(tmp_path / "l.csv"), "--plot", str(tmp_path / "p.png")]) == 2
    err = capsys.readouterr().err
    assert "distances span" in err and err.count("\n") == 1
    assert not (tmp_path / "p.png").exists()


@pytest.mark.parametrize("recent", [-1, 2.5, None])
def test_an_animation_refuses_a_count_of_recent_navigations_that_is_not_one(tmp_path, recent):
    world = World(Landmarks.from_points([(0, 0), (6, 1), (2, 5)]))
    robot = world.robot("l3")
    robot.toward("l1")
    with pytest.raises(ValueError, match="recent"):
        animate(world, world.record(robot), tmp_path / "run.gif", recent=recent)
    assert not (tmp_path / "run.gif").exists()  # before any work


def _only(folder, *names):
    """The folder holds these files and nothing else (no temporary file left behind)."""
    return sorted(q.name for q in folder.iterdir()) == sorted(names)


@pytest.mark.parametrize("suffix", [".png", ".svg", ".html", ".gif", ".mp4"])
def test_an_interrupted_write_leaves_the_previous_file_whole_and_nothing_beside_it(
    walk_run, tmp_path, monkeypatch, suffix
):
    import pathlib

    from matplotlib.figure import Figure

    from distorder.viz.animate import GifStream, Mp4Stream

    world, robot, res = walk_run
    out = tmp_path / f"prev{suffix}"
    old = b"the previous file"
    out.write_bytes(old)
    if suffix in (".png", ".svg"):  # Ctrl-C when half the picture is written
        savefig = Figure.savefig

        def half(self, fname, **kw):
            buf = io.BytesIO()
            savefig(self, buf, **kw)
            Path(fname).write_bytes(buf.getvalue()[: len(buf.getvalue()) // 2])
            raise KeyboardInterrupt

        monkeypatch.setattr(Figure, "savefig", half)
        ax = new_axes()
        plot_result(world.landmarks, res, ax)
        with pytest.raises(KeyboardInterrupt):
            save(ax.figure, out)
    elif suffix == ".html":
        write_text = pathlib.Path.write_text

        def half_text(self, text, *a, **kw):
            write_text(self, text[: len(text) // 2], *a, **kw)
            raise KeyboardInterrupt

        monkeypatch.setattr(pathlib.Path, "write_text", half_text)
        with pytest.raises(KeyboardInterrupt):
            animate(world, world.record(robot), out, result=res)
    else:  # Ctrl-C after a few frames
        stream = GifStream if suffix == ".gif" else Mp4Stream
        add = stream.add

        def add_then_stop(self, frame):
            add(self, frame)
            if self.frames == 3:
                raise KeyboardInterrupt

        monkeypatch.setattr(stream, "add", add_then_stop)
        with pytest.raises(KeyboardInterrupt):
            animate(world, world.record(robot), out, budget=10)
    assert out.read_bytes() == old
    assert _only(tmp_path, out.name)


def test_a_picture_written_anew_replaces_the_old_and_keeps_its_mode(walk_run, tmp_path):
    world, robot, res = walk_run
    out = tmp_path / "run.gif"
    out.write_bytes(b"old")
    out.chmod(0o640)
    assert animate(world, world.record(robot), out, budget=4) == 4
    assert Image.open(out).n_frames == 4 and (out.stat().st_mode & 0o777) == 0o640
    fresh = tmp_path / "new.png"
    ax = new_axes()
    plot_result(world.landmarks, res, ax)
    save(ax.figure, fresh)
    bare = save(ax.figure, tmp_path / "bare")  # no suffix: matplotlib's default format
    assert Image.open(fresh).format == Image.open(bare).format == "PNG"
    assert _only(tmp_path, out.name, fresh.name, bare.name)


def test_ctrl_c_that_also_stops_ffmpeg_ends_the_cli_as_interrupted(tmp_path, monkeypatch, capsys):
    """At a terminal, Ctrl-C may reach ffmpeg too: it fails, and that failure must not hide
    the interruption (the CLI's contract: one line, exit 130)."""
    import signal

    from distorder.viz.animate import Mp4Stream

    csv, out = tmp_path / "landmarks.csv", tmp_path / "run.mp4"
    assert main(["random", "10", "--seed", "1", "--out", str(csv)]) == 0
    add = Mp4Stream.add

    def ffmpeg_interrupted_too(self, frame):
        add(self, frame)
        if self.frames == 3:
            self._p.send_signal(signal.SIGINT)  # it exits once its input ends
            raise KeyboardInterrupt

    monkeypatch.setattr(Mp4Stream, "add", ffmpeg_interrupted_too)
    capsys.readouterr()
    assert main(["learn", str(csv), "--animate", str(out), "--quiet"]) == 130
    assert capsys.readouterr().err == "distorder: interrupted\n"
    assert _only(tmp_path, csv.name)


@pytest.mark.parametrize(
    "suffix, sig", [(".mp4", "SIGINT"), (".gif", "SIGINT"), (".gif", "SIGTERM")]
)
def test_a_signal_while_an_animation_is_written_keeps_the_previous_file(tmp_path, suffix, sig):
    """The signal as a terminal (Ctrl-C: to the whole process group) or ``timeout`` sends
    it, once frames are being written: the previous animation is untouched, nothing is
    left beside it, and the process ends as the CLI says (130) or as SIGTERM ends it."""
    import os
    import signal
    import subprocess
    import sys
    import time

    csv, out = tmp_path / "landmarks.csv", tmp_path / f"prev{suffix}"
    assert main(["random", "12", "--seed", "1", "--out", str(csv)]) == 0
    out.write_bytes(b"the previous animation")
    cmd = [sys.executable, "-m", "distorder.cli", "learn", str(csv), "--animate", str(out)]
    proc = subprocess.Popen(
        [*cmd, "--quiet"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        start_new_session=True,
    )
    start = time.monotonic()
    while not any(q.stat().st_size for q in tmp_path.glob(".*.part")):
        assert proc.poll() is None and time.monotonic() - start < 120
        time.sleep(0.05)
    time.sleep(0.3)  # a few frames in
    os.killpg(proc.pid, getattr(signal, sig))
    _, err = proc.communicate(timeout=60)
    if sig == "SIGINT":
        assert (proc.returncode, err) == (130, "distorder: interrupted\n")
    else:
        assert proc.returncode == -signal.SIGTERM
    assert out.read_bytes() == b"the previous animation"
    assert _only(tmp_path, csv.name, out.name)


def test_an_mp4_of_odd_size_is_padded_white(tmp_path):
    import imageio_ffmpeg

    from distorder.viz.animate import Mp4Stream

    out = tmp_path / "odd.mp4"
    mp4 = Mp4Stream(out, (9, 7), fps=5)
    for _ in range(3):
        mp4.add(Image.new("RGB", (9, 7), "white"))
    mp4.close()
    frames = imageio_ffmpeg.read_frames(str(out))
    meta = next(frames)
    first = np.frombuffer(next(frames), dtype=np.uint8).reshape(*meta["size"][::-1], 3)
    assert first.shape == (8, 10, 3)  # even: H.264 needs it
    assert first.min() > 240  # the padded row and column are white, as the frame


def _drawn_edges(world, collection):
    at = {tuple(world.landmarks[x]): x for x in world.landmarks.labels}
    return {tuple(sorted((at[tuple(a)], at[tuple(b)]))) for a, b in collection.get_segments()}


def test_a_gif_draws_each_learned_edge_from_the_frame_the_viewer_draws_it(walk_run):
    """Learned edges appear as in the viewer (from the end of the navigation that finds
    them), wrong ones in red, and in the last frame the Delaunay edges not learned; the
    legend names them in the viewer's words."""
    from types import SimpleNamespace

    from distorder.robot.strategies.result import edges_of
    from distorder.viz.result import EDGE, EDGE_WORDS

    world, robot, res = walk_run
    record = world.record(robot)
    navigated = {tuple(sorted(n.split(","))) for n, _, _ in record.navigations}
    learned = {tuple(sorted(t)) for t in res.triangles}
    # a wrong result: a navigated triangle that is not Delaunay in, a hull triangle out
    hull_edges = {e for e in edges_of(learned) if sum(set(e) <= set(t) for t in learned) == 1}
    out = next(t for t in sorted(learned) if any(set(e) <= set(t) for e in hull_edges))
    wrong_tri = next(t for t in sorted(navigated) if t not in learned)
    tris = sorted(learned - {out}) + [wrong_tri]
    guess = SimpleNamespace(
        triangles=tris, verification=verify_triangulation(world.landmarks, tris)
    )
    for result in (res, guess):
        data = viewer_data(world, record, result)
        r = _Renderer(world, record, 6.4, 100, result=result)
        last = len(record.trajectory) - 1
        r.frame(last)
        legend = [t.get_text() for t in r.fig.legends[0].get_texts()]
        assert EDGE_WORDS["learned"] in legend
        assert (EDGE_WORDS["wrong"] in legend) == (result is guess) == bool(data["missing"])
        for idx in (0, *navigation_ends(record), last):
            img = np.asarray(r.frame(idx)).astype(int)
            shown = {(e["a"], e["b"]) for e in data["edges"] if e["vertex"] <= idx}
            wrong = {(e["a"], e["b"]) for e in data["edges"] if e["vertex"] <= idx and e["wrong"]}
            assert _drawn_edges(world, r.edges) == shown - wrong
            assert _drawn_edges(world, r.wrong) == wrong
            missing = {(e["a"], e["b"]) for e in data["missing"]} if idx == last else set()
            assert _drawn_edges(world, r.missing) == missing
            # the legend names only what this frame draws
            (box,) = r.fig.legends
            words = [t.get_text() for t in box.get_texts()]
            assert (EDGE_WORDS["learned"] in words) == bool(shown - wrong)
            assert (EDGE_WORDS["wrong"] in words) == bool(wrong)
            assert (EDGE_WORDS["missing"] in words) == bool(missing)
            bb, h = r.ax.get_window_extent(), img.shape[0]  # the map, not the legend's swatch
            on_map = img[round(h - bb.y1) : round(h - bb.y0), round(bb.x0) : round(bb.x1)]
            grey = np.abs(on_map - np.array(Image.new("RGB", (1, 1), EDGE).getpixel((0, 0))))
            assert ((grey.sum(2) < 10).sum() > 100) == bool(shown - wrong)  # drawn, not listed
        assert _drawn_edges(world, r.edges) | _drawn_edges(world, r.wrong) == set(
            edges_of({tuple(sorted(t)) for t in result.triangles} & navigated)
        )


def test_a_patrol_set_has_a_colour_that_no_mark_of_the_path_has(patrol_run):
    """W's outline is not read as a motion (TOWARD, AWAY, a slide), a circumcenter, a
    protected ring, an error or a learned edge, in the pictures and the viewer alike."""
    from matplotlib.colors import to_rgb

    from distorder.viz.result import EDGE, ERROR, PROTECTED
    from distorder.viz.tasks import plot_patrol_set
    from distorder.viz.trajectory import NAVIGATION_COLOUR

    world, robot, patrol = patrol_run
    (_, outline), _ = plot_patrol_set(world.landmarks, patrol.W, patrol.cycle, new_axes())
    viewer = viewer_data(world, world.record(robot), patrol=patrol)["patrol"]["colour"]
    assert to_rgb(outline.get_edgecolor()) == to_rgb(viewer)
    w = np.array(to_rgb(viewer)) * 255
    for other in [*MOTION_COLOURS.values(), NAVIGATION_COLOUR, PROTECTED, ERROR, EDGE]:
        assert np.linalg.norm(w - np.array(to_rgb(other)) * 255) > 80, other


FAR = [(1e15, 1e15), (1e15 + 0.125, 1e15), (1e15, 1e15 + 0.375), (1e15 + 0.5, 1e15 + 0.25)]
"""Four landmarks spread over 0.5 near 1e15, where a float step is 0.125."""


def _on_screen(ax, xy):
    ax.figure.canvas.draw()
    return ax.transData.transform(np.asarray(xy, dtype=float))


def test_landmarks_far_from_the_origin_are_drawn_apart_and_the_axes_say_from_where():
    from distorder.viz.tasks import plot_route

    L = Landmarks.from_points(FAR)
    res = distorder_learn(L, "walk")
    for draw in (
        lambda ax: plot_result(L, res, ax),
        lambda ax: plot_route(L, res.edges, ["l1", "l2", "l4"], ax),
    ):
        ax = new_axes()
        artists = draw(ax)
        dots = next(a for a in artists if len(getattr(a, "get_offsets", list)()) == 4)
        px = _on_screen(ax, dots.get_offsets())
        gaps = [np.hypot(*(px[i] - px[j])) for i in range(4) for j in range(i)]
        assert min(gaps) > 40  # pixels: four dots, not one
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("x - 1e15", "y - 1e15")
        # the drawn coordinates are the exact ones less the origin
        assert sorted(map(tuple, dots.get_offsets().tolist())) == sorted(
            (x - 1e15, y - 1e15) for x, y in FAR
        )


def test_the_robot_far_from_the_origin_is_drawn_where_it_is_exactly():
    """On the bisector of l1 and l2 (0.0625 from each, half a float step at 1e15) the robot
    is drawn midway between them, in the GIF and the viewer, not on l1's line."""
    world = World(Landmarks.from_points(FAR))
    robot = world.robot("l1")
    robot.toward("l2")
    record = world.record(robot)
    mid = next(i for i, v in enumerate(record.trajectory) if v.at.equidistant("l1", "l2"))
    r = _Renderer(world, record, 6.4, 100)
    r.frame(mid)
    (x,), (y,) = r.robot.get_data()
    px = _on_screen(r.ax, [[x, y], [0.0, 0.0], [0.125, 0.0]])
    assert abs(px[0, 0] - (px[1, 0] + px[2, 0]) / 2) < 0.5 and px[2, 0] - px[1, 0] > 40
    assert r.ax.get_xlabel() == "x - 1e15"
    data = viewer_data(world, record)
    frame = next(f for f in data["frames"] if f["vertex"] == mid)
    assert (frame["x"], frame["y"]) == (0.0625, 0.0) and data["origin"] == ["x - 1e15", "y - 1e15"]
    assert {(p["x"], p["y"]) for p in data["landmarks"]} == {(x - 1e15, y - 1e15) for x, y in FAR}


@pytest.mark.parametrize("power", [-300, -200, 200, 298])
def test_landmarks_at_extreme_scales_are_drawn_in_units_of_a_power_of_ten(power):
    """A set 1e-300 across was drawn as one dot (matplotlib takes limits below about 1e-287
    for a point): the picture draws it in units of a power of ten at or below its extent,
    the axes say which, and the drawn set is the set (a similar copy, exactly scaled)."""
    from distorder.viz.tasks import plot_route

    unit = Landmarks.from_points([(0, 0), (7, 1), (2, 6), (5, 4.5)])
    k = 10.0**power
    L = Landmarks(unit.labels, unit.xy * k)
    res = distorder_learn(L, "walk")
    for draw in (
        lambda ax: plot_result(L, res, ax),
        lambda ax: plot_route(L, res.edges, ["l1", "l3"], ax),
    ):
        ax = new_axes()
        artists = draw(ax)
        dots = next(a for a in artists if len(getattr(a, "get_offsets", list)()) == 4)
        px = _on_screen(ax, dots.get_offsets())
        assert min(np.hypot(*(px[i] - px[j])) for i in range(4) for j in range(i)) > 40
        assert (ax.get_xlabel(), ax.get_ylabel()) == (f"x / 1e{power}", f"y / 1e{power}")
        assert np.allclose(dots.get_offsets(), unit.xy, rtol=1e-12, atol=0)
    world = World(L)
    robot = world.robot("l1")
    robot.toward("l2")
    data = viewer_data(world, world.record(robot))
    assert data["origin"] == [f"x / 1e{power}", f"y / 1e{power}"]
    drawn = {p["label"]: (p["x"], p["y"]) for p in data["landmarks"]}
    assert np.allclose([drawn[x] for x in unit.labels], unit.xy, rtol=1e-12, atol=0)


@pytest.mark.parametrize(
    "L", [default_landmarks(), sample("european-capitals"), generate(30, seed=1)]
)
def test_landmarks_near_the_origin_are_drawn_in_their_own_coordinates(L):
    world = World(L)
    assert viewer_data(world, world.record(world.robot()))["origin"] is None
    ax = new_axes()
    plot_result(L, None, ax)
    assert "-" not in ax.get_xlabel() + ax.get_ylabel()


def test_one_navigation_is_said_in_the_singular():
    """A run of one navigation (three landmarks) was 'before the first of 1 navigations'."""
    from distorder.viz.trajectory import navigation_at
    from distorder.world.record import RunRecord

    rec = RunRecord(navigations=[("a,b,c", 2, 4)])
    assert navigation_at(rec, 0) == "before the one navigation"
    assert navigation_at(rec, 3) == "navigation 1 of 1: circumcenter of a, b, c"
    assert navigation_at(rec, 9) == "after the one navigation"
