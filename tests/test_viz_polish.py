"""The pictures' polish: notes and legends of bounded size, one notice of missing glyphs,
labels clear of the hull and the circle, colours told apart, sizes that read."""

from __future__ import annotations

import warnings

import numpy as np
from PIL import Image

from distorder import learn
from distorder.viz import _figure, plot_result, save
from distorder.viz._figure import MissingGlyphs
from distorder.world.landmarks import Landmarks, generate


def _relabelled(L: Landmarks, names: dict[int, str]) -> Landmarks:
    labels = [names.get(i, lab) for i, lab in enumerate(L.labels)]
    return Landmarks(labels, L.xy)


def _saved_width(L: Landmarks, tmp_path, name: str) -> tuple[int, str]:
    artists = plot_result(L, learn(L, "walk"))
    fig = artists[0].figure
    out = save(fig, tmp_path / name)
    labels = next(a for a in artists if hasattr(a, "omitted"))
    note = labels.note.get_text() if labels.note is not None else ""
    return Image.open(out).size[0], note


def test_a_long_label_left_out_is_cut_in_the_note_and_the_picture_keeps_its_size(tmp_path):
    L = generate(30, seed=3)
    long = "L" * 300  # no room for it at any spot: left out, and named in the note
    w_long, note = _saved_width(_relabelled(L, {0: long}), tmp_path, "long.png")
    w_short, _ = _saved_width(_relabelled(L, {0: "l1"}), tmp_path, "short.png")
    assert long not in note and "L" * 23 + "…" in note, note
    assert len(note) < 80
    assert w_long <= w_short + 10, (w_long, w_short)  # was 2459 px against about 1000


def test_labels_no_font_has_give_one_notice_not_one_warning_a_glyph(tmp_path, monkeypatch):
    monkeypatch.setattr(_figure, "_REPORTED", set())
    # Hangul and Han characters: DejaVu Sans (matplotlib's default) has none of them
    names = {0: "서울", 1: "東京都", 2: "北京市", 3: "부산", 4: "大阪"}
    L = _relabelled(generate(12, seed=2), names)
    chars = {c for n in names.values() for c in n}
    for k in range(2):  # a second picture with the same characters says nothing more
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            artists = plot_result(L, learn(L, "walk"))
            save(artists[0].figure, tmp_path / f"cjk{k}.png")
        glyphs = [w for w in seen if "missing from font" in str(w.message)]
        assert not glyphs, [str(w.message) for w in glyphs[:3]]
        notices = [w for w in seen if issubclass(w.category, MissingGlyphs)]
        if _figure.fallback_fonts() or k:  # an installed font may have them all
            assert len(notices) <= int(k == 0)
        else:
            (notice,) = notices
            named = set(str(notice.message).split(":")[1].split(";")[0].split())
            assert named == chars


def _label_boxes(artists):
    fig = artists[0].figure
    fig.canvas.draw()
    return next(a for a in artists if hasattr(a, "omitted")), fig.axes[0]


def test_hull_labels_sit_outside_the_hull_and_no_label_crosses_its_line():
    from matplotlib.path import Path as MplPath

    from distorder.viz.labels import _hits

    crossing = outside = on_hull = 0
    for seed in range(1, 5):
        L = generate(30, seed=seed)
        res = learn(L, "walk")
        labels, ax = _label_boxes(plot_result(L, res))
        ring = np.array([L[x] for x in res.hull])
        edges = np.concatenate([ring, np.roll(ring, -1, axis=0)], axis=1).reshape(-1, 2)
        segs = ax.transData.transform(edges).reshape(-1, 4)
        crossing += int(_hits(segs, np.array(labels.boxes)).any(axis=0).sum())
        hull = MplPath(ax.transData.transform(ring))
        for p in labels.placed:
            if labels.texts[p.i] in res.hull:
                on_hull += 1
                outside += not hull.contains_point(
                    ((p.box[0] + p.box[2]) / 2, (p.box[1] + p.box[3]) / 2)
                )
    # before: 15 labels crossed the hull's line in these four pictures, and 11 of the 33
    # hull landmarks' labels sat inside it
    assert crossing == 0
    assert on_hull >= 30 and outside == on_hull


def test_labels_of_a_set_on_a_circle_sit_outside_it():
    """On a circle every landmark is on the hull: each label outside the disk, its leader
    (if any) pointing out of it, none across the hull's line."""
    from matplotlib.path import Path as MplPath

    inside = shown = 0
    for n, seed in ((40, 1), (24, 2)):
        L = generate(n, seed=seed, layout="circle")
        res = learn(L, "walk")
        assert len(res.hull) == n
        labels, ax = _label_boxes(plot_result(L, res))
        ring = ax.transData.transform(np.array([L[x] for x in res.hull]))
        disk = MplPath(ring)
        centre = ring.mean(axis=0)
        for p in labels.placed:
            shown += 1
            box = np.array(p.box).reshape(2, 2)
            inside += disk.contains_point(box.mean(axis=0))
            if p.leader is not None:  # from the dot outward: its end farther from the centre
                a, b = np.array(p.leader).reshape(2, 2)
                assert np.hypot(*(b - centre)) > np.hypot(*(a - centre)), labels.texts[p.i]
        assert not labels.omitted
    # before: 16 of the 40 labels of the first circle sat inside it, 11 of the 24 of the
    # second, and 2 of the first one's 4 leaders pointed inward
    assert shown == 64 and inside == 0


def _lab(colour):
    """CIE L*a*b* (D65) of a colour, from its sRGB (computed here, not by the pictures)."""
    from matplotlib.colors import to_rgb

    rgb = np.array(to_rgb(colour))
    lin = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    m = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
    xyz = m @ lin / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _apart(a, b):
    return float(np.hypot.reduce(_lab(a) - _lab(b)))


def test_colours_drawn_together_are_told_apart():
    from distorder.viz.animate import FRAME
    from distorder.viz.result import GRAPH_BANDS, HULL
    from distorder.viz.trajectory import MOTION_COLOURS

    # the bands of the proximity graphs lie under the hull's line on hull edges, and
    # each under the next; the inset's frame lies among the paths: CIE76 distance 50 or
    # more (the RNG's light blue was 43 from the hull's blue, the frame 5 from TOWARD's)
    bands = [colour for _, colour, _ in GRAPH_BANDS.values()]
    for c in bands:
        assert _apart(c, HULL) >= 50, c
    for a, b in zip(bands, bands[1:], strict=False):
        assert _apart(a, b) >= 50, (a, b)
    for kind, c in MOTION_COLOURS.items():
        assert _apart(FRAME, c) >= 50, kind


def test_the_readings_of_a_small_preimage_map_are_large_and_clear_of_the_landmarks_labels(
    tmp_path,
):
    from distorder.viz import plot_preimages

    L = Landmarks.from_points([(0, 0), (4, 0.5), (1, 3)])
    artists = plot_preimages(L, quiet=True)
    fig = artists[0].figure
    out = save(fig, tmp_path / "pre3.png")  # at the resolution save() picks
    dpi = Image.open(out).size[0] / fig.get_size_inches()[0]
    fig.set_dpi(dpi)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    faces, names = artists[1], artists[3]  # the readings; the landmarks' labels
    assert faces.shown == len(faces.texts) == 6  # every face read
    # as drawn: each reading's text at least 14 pixels tall (at 8.5 points it was 10.4)
    heights = [t.get_window_extent(r).height for t, _ in faces._placed]
    assert min(heights) >= 14, heights
    # no reading covers a landmark's label
    from distorder.viz.labels import _overlap

    assert not _overlap(np.array(faces.boxes), np.array(names.boxes)).any()


def test_a_gif_legend_names_a_mark_from_the_first_frame_that_draws_it():
    from distorder.robot.strategies import learn as robot_learn
    from distorder.viz.animate import BEYOND, _Renderer
    from distorder.viz.result import EDGE_WORDS
    from distorder.viz.trajectory import EARLIER_WORDS
    from distorder.world import World

    L = generate(12, seed=5)
    world = World(L)
    robot = world.robot((-400.0, -400.0))  # far below the map: drawn at its edge at first
    res = robot_learn(robot, "walk")
    rec = world.record(robot)
    r = _Renderer(world, rec, 6.4, 100, result=res)
    first = rec.navigations[0][2]

    def words(idx):
        r.frame(idx)
        (legend,) = r.fig.legends
        return [t.get_text() for t in legend.get_texts()]

    start = words(0)
    assert BEYOND in start and "robot" not in start and "landmark" in start
    for later in ("circumcenter reached", EDGE_WORDS["learned"], EARLIER_WORDS):
        assert later not in start
    assert "circumcenter reached" in words(first)
    end = words(len(rec.trajectory) - 1)
    assert "robot" in end and EDGE_WORDS["learned"] in end and EARLIER_WORDS in end
    assert words(0) == start  # drawn again from the start, as animate() does


def test_a_gif_subtitle_cuts_a_long_label_in_its_reading():
    from distorder.viz.animate import _Renderer
    from distorder.world import World

    L = generate(8, seed=1)
    long = "L" * 300
    L = Landmarks([long, *L.labels[1:]], L.xy)
    world = World(L)
    robot = world.robot()
    robot.toward(long, track=(long, L.labels[1]))
    r = _Renderer(world, world.record(robot), 6.4, 100)
    r.frame(0)
    text = r.subtitle.get_text()
    assert long not in text and "L" * 23 + "…" in text and len(text) < 160, text
    # a navigation's words cut it too, where a picture asks
    from distorder.viz.labels import short
    from distorder.viz.trajectory import navigation_at
    from distorder.world.record import RunRecord

    rec = RunRecord(navigations=[(f"{long},b,c", 0, 4)])
    assert navigation_at(rec, 2) == f"navigation 1 of 1: circumcenter of {long}, b, c"
    assert navigation_at(rec, 2, short) == f"navigation 1 of 1: circumcenter of {short(long)}, b, c"


def test_a_label_drawn_by_a_fallback_font_needs_no_notice(tmp_path, monkeypatch):
    """Characters the default font lacks are drawn by an installed fallback font: here
    STIXGeneral (shipped with matplotlib) stands in for a CJK font, for letters DejaVu Sans
    has not (U+1D81, U+1D84)."""
    from matplotlib import font_manager
    from matplotlib.ft2font import FT2Font

    letters = "\u1d81\u1d84"
    dejavu = FT2Font(font_manager.findfont("DejaVu Sans", fallback_to_default=False))
    assert not set(map(ord, letters)) & set(dejavu.get_charmap())  # DejaVu Sans lacks them
    monkeypatch.setattr(_figure, "_REPORTED", set())
    L = _relabelled(generate(6, seed=1), {0: letters})
    try:
        for fonts, notices in (((), 1), (("STIXGeneral",), 0)):
            monkeypatch.setattr(_figure, "FALLBACK_FONTS", fonts)
            _figure.fallback_fonts.cache_clear()
            _figure._REPORTED.clear()
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always")
                artists = plot_result(L, learn(L, "walk"))
                save(artists[0].figure, tmp_path / f"f{len(fonts)}.png")
            got = [w for w in seen if issubclass(w.category, MissingGlyphs)]
            assert len(got) == notices, [str(w.message) for w in got]
            assert not [w for w in seen if "missing from font" in str(w.message)]
    finally:
        monkeypatch.undo()
        _figure.fallback_fonts.cache_clear()  # found again from the real list


# labels are text as written: matplotlib reads a text with two dollar signs as mathtext
DOLLARS = ["$5", "US$", r"\alpha", "a$b$c", "50%"]
DOLLAR_SET = Landmarks(DOLLARS, np.array([[0, 0], [4, 0.5], [1, 3], [3, 4], [2, 1.2]]))


def test_a_label_with_dollar_signs_is_drawn_as_written(tmp_path):
    """'a$b$c' was drawn as 'abc' with an italic b (mathtext): as wide as '50%', where its
    five characters as written are wider by about half again."""
    artists = plot_result(DOLLAR_SET, learn(DOLLAR_SET, "walk"))
    save(artists[0].figure, tmp_path / "d.png")
    labels = next(a for a in artists if hasattr(a, "omitted"))
    assert labels.shown == len(DOLLARS)
    width = {DOLLARS[p.i]: p.box[2] - p.box[0] for p in labels.placed}
    assert width["a$b$c"] > 1.3 * width["50%"], width
    assert width["a$b$c"] > width["US$"] > width["$5"], width


def test_preimages_route_patrol_and_gif_of_dollar_labels(tmp_path, capsys):
    """preimages raised matplotlib's ParseException (a face's reading joined 'US$ $5 a$b$c');
    the route's and the patrol's titles and legends and the GIF's title read labels too."""
    from matplotlib.text import Text

    from distorder.cli import main
    from distorder.viz.tasks import plot_patrol, plot_route

    p = tmp_path / "d.csv"
    DOLLAR_SET.save(p)
    assert main(["preimages", str(p), "--plot", str(tmp_path / "pre.png")]) == 0
    from distorder.viz import new_axes

    res = learn(DOLLAR_SET, "walk")
    inner = _relabelled(DOLLAR_SET, {4: "m$id$"})  # 50%, the one landmark inside the hull
    edges = [tuple("m$id$" if x == "50%" else x for x in e) for e in res.edges]
    for draw in (
        lambda ax: plot_route(DOLLAR_SET, res.edges, ["$5", "50%", "a$b$c"], ax),
        lambda ax: plot_patrol(
            inner, edges, ["m$id$"], ["$5", "US$", "a$b$c", "m$id$"], ["$5", "US$", "a$b$c"], ax
        ),
    ):
        ax = new_axes()
        draw(ax)
        save(ax.figure, tmp_path / "t.png")
        texts = [t for t in ax.figure.findobj(Text) if "$" in t.get_text()]
        assert texts and not any(t.get_parse_math() for t in texts), [
            (t.get_text(), t.get_parse_math()) for t in texts
        ]
    gif = tmp_path / "d.gif"
    assert main(["learn", str(p), "--animate", str(gif), "--frames", "4", "--quiet"]) == 0


def _beside(artists, names):
    """Of ``names``: those shown, and those beside their dots (no leader)."""
    labels = next(a for a in artists if hasattr(a, "omitted"))
    placed = {labels.texts[p.i]: p for p in labels.placed}
    shown = [n for n in names if n in placed]
    return shown, [n for n in shown if placed[n].leader is None]


def test_a_patrols_and_a_routes_own_landmarks_are_labelled_first(tmp_path):
    """Patrolling Vienna and Prague among Europe's capitals put both on dotted leaders far
    out, and W's Vaduz too (2 of W's 5 beside their dots; crowded labels chose first). The
    landmarks the picture is about choose first now: all of W shown, 3 beside, Prague
    among them; all six stops of a route beside theirs."""
    from distorder.viz.tasks import plot_patrol, plot_route
    from distorder.world.landmarks import sample

    L = sample("european-capitals")
    res = learn(L, "walk")
    W = ["Bratislava", "Prague", "Riga", "Vaduz", "Vienna"]
    artists = plot_patrol(L, res.edges, ["Vienna", "Prague"], W, ["Bratislava", "Riga", "Vaduz"])
    save(artists[0].figure, tmp_path / "p.png")
    shown, beside = _beside(artists, W)
    assert shown == W and len(beside) >= 3 and "Prague" in beside, beside
    stops = ["Lisbon", "Valletta", "Nicosia", "Ankara", "Kyiv", "Moscow"]
    artists = plot_route(L, res.edges, stops)
    save(artists[0].figure, tmp_path / "r.png")
    assert _beside(artists, stops) == (stops, stops)
