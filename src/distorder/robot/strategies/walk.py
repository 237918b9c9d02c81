"""The ``walk`` strategy: the Delaunay triangulation with a linear number of navigations.

The paper's Algorithm 7 tests all C(n, 3) triples; its conclusion asks for an algorithm that
uses all landmarks at once. The walk reads the *full* reading at every circumcenter it
reaches and walks from Delaunay triangle to Delaunay triangle across their edges, with the
same robot, the same primitives and the same exact result. The facts it stands on:

Fact 1 (nearest neighbour). At a landmark ``A`` the second label of the reading is its
nearest neighbour ``B``, and ``AB`` is a Delaunay edge. *Proof:* a point ``W`` strictly
inside the circle on diameter ``AB`` has ``|WA|^2 + |WB|^2 < |AB|^2``, so ``|WA| < |AB|``:
a landmark there would be nearer to ``A`` than ``B`` is. The circle is empty.

Fact 2 (inside test). At the circumcenter ``O`` of ``XYZ`` the reading lists every other
landmark ``W`` before ``X, Y, Z`` iff ``|OW|`` is less than the radius: iff ``W`` is inside
circle(XYZ).

Fact 3 (side test). Let ``ABC`` be a Delaunay triangle and ``D`` another landmark (outside
circle(ABC)). ``D`` is on ``C``'s side of line ``AB`` iff ``C`` is inside circle(ABD).
*Proof:* the circles through ``A`` and ``B`` form a pencil; on each side of ``AB`` their
arcs are nested, the order on one side reversed on the other. If ``D`` is on ``C``'s side
and outside circle(ABC), the arc of circle(ABD) on that side passes beyond ``C``, so ``C``
is inside; if ``D`` is on the far side, circle(ABD)'s arc on ``C``'s side lies inside
circle(ABC)'s, which passes through ``C``: ``C`` is outside. One navigation decides it.

Fact 4 (elimination). If ``D`` is on ``C``'s side, every landmark inside circle(ABD) is on
``C``'s side too. *Proof:* by the nesting, circle(ABD)'s cap on the far side lies inside
circle(ABC)'s, which is empty. Nothing inside circle(ABD) needs trying for edge ``AB``;
this costs nothing, it is read at the navigation already made.

Fact 5 (descent). If ``D`` is on the far side, every landmark inside circle(ABD) is on the
far side (its cap on ``C``'s side lies inside the empty circle(ABC)). For ``X`` inside,
circle(ABX)'s far cap lies inside circle(ABD)'s and misses ``D``, so the set of landmarks
inside strictly shrinks: repeating ends at an empty circle, the Delaunay neighbour of
``ABC`` across ``AB``. The same descent from the empty diametral circle of Fact 1 (every
landmark is outside it) finds a first triangle.

Fact 6 (hull). ``AB`` is a hull edge iff every other landmark is on ``C``'s side; Facts 3-4
decide it, usually long before ``n - 3`` candidates are tried.

Fact 7 (safety). The robot changes behaviour only when its reading changes, so it never
starts a move whose end is not certain: every move is a navigation of Algorithm 5, which
terminates by Theorem 1, part of one, or a slide along the bisector of two landmarks
``A, B`` from one remembered circle through them toward the center of the descent's end
(:meth:`~distorder.robot.strategies.navigate.Navigator.slide_out`), which ends where the last
tracked landmark known to be inside leaves the circle: never a slide along a Voronoi edge
beyond a hull edge, which would not end, nor one from the midpoint of ``AB`` (a right angle
at ``D``), where its two directions cancel. The slide does the steps of a descent (Fact 5) in
one motion and one navigation.

Fact 8 (memory). Circumcenter readings and midpoint readings (angle types) already measured
are reused, never re-measured (:class:`~distorder.robot.strategies.navigate.Navigator`).

Three more facts, on what is known so far, make the walk cheaper:

Fact 9 (planarity). Delaunay triangles do not overlap, so an edge lies in at most two of
them. If ``AD`` or ``BD`` already lies in two known triangles, ``ABD`` is not a Delaunay
triangle: ``D`` is not the neighbour across ``AB`` and is never tried for it (it may still
serve an ascent, which asks only for sides).

Fact 10 (hull certificate). Let ``R`` be the union of Delaunay triangles found so far,
adjacent ones sharing an edge, every landmark a vertex of one of them, and let the edges
that lie in one triangle only form a single cycle through each of their vertices once.
Then ``R`` is a closed disk bounded by that cycle (a connected planar surface with one
boundary curve). If moreover the angle of ``R`` at every boundary vertex ``v`` is less than
180 degrees, ``R`` is a convex polygon with all landmarks as vertices, so ``R`` is the
convex hull; the Delaunay triangles tile it without overlap, so none is missing. The angle
test is one navigation: with boundary neighbours ``u, w`` of ``v`` and the triangle ``uvX``
on the boundary edge ``uv``, the angle is less than 180 degrees iff ``w`` is on ``X``'s side
of line ``uv``, iff ``X`` is inside circle(uvw) (Fact 3). When it is not, ``w`` is on the far
side of ``uv`` and the descent of Fact 5 from circle(uvw) finds the triangle across ``uv``:
no navigation is wasted. A vertex whose fan is a single triangle needs no test. With ``n``
hull vertices this costs at most one navigation per hull edge, where the ascent of Fact 6
costs about two.

Fact 11 (diametral circle). Let ``ABC`` be a Delaunay triangle and ``m`` the reading at the
midpoint of ``AB`` (Algorithm 1 visits it to learn angle types; Fact 8 keeps it). The
landmarks before ``A`` and ``B`` in ``m`` are those inside the circle on diameter ``AB``, a
member of the pencil of Fact 3. If ``C`` is not among them (the angle at ``C`` is acute),
that circle's cap on ``C``'s side lies inside circle(ABC), which is empty, so all of them
are on the far side: the descent of Fact 5 can start from any of them. If ``C`` is among
them (obtuse), its far cap lies inside circle(ABC)'s and all of them are on ``C``'s side.
Free, like Fact 4.

Fact 12 (hull vertices for free). The landmark farthest from any point is a vertex of the
convex hull: the disk about the point through it holds every landmark, and a landmark on
the boundary of a disk that holds them all is an extreme point. So the last label of every
reading the walk takes names a hull vertex (all of the labels tied with it on a circle
whose center the robot stands at, too), and Fact 10's angle test is skipped at a boundary
vertex ``v`` so named: ``R`` lies in the hull, so its angle at a hull vertex is at most the
hull's, less than 180 degrees. Free, like Facts 4 and 11.

Fact 13 (side test by a slide). Fact 3's side test needs no navigation to circle(ABD) when
the robot can stand exactly at the midpoint ``M`` of ``AB`` (the center of ``ABC`` itself
for a right angle at ``C``): it moves toward ``D`` until ``D`` is as near as ``A`` or ``B``,
then toward the farther of the two until they are tied, which puts it on the bisector of
``AB`` strictly on ``D``'s side of the line, and reads the circle about that point through
``A`` and ``B``, then slides along the bisector (Proposition 1) to the first circle through
``A`` and ``B`` that a tracked landmark joins or leaves. Which of ``C`` and ``D``'s
neighbours does so, or what lies inside on the way, says on which side ``D`` lies; on the
far side the slide ends at a circle through ``A`` and ``B`` on that side, where the descent
(Fact 5) goes on, most often at the neighbour itself; on ``C``'s side, with the angle at
``C`` acute, it ends back at the center of ``ABC``: a short trip and no new circumcenter.
The proof is that of :meth:`~distorder.robot.strategies.navigate.Navigator.cross`; Fact 8
keeps its verdicts (:meth:`~distorder.robot.strategies.navigate.Navigator.same_side`). Fact
10's angle test is the same side test (``w`` on ``X``'s side of ``uv``), so it is done the
same way, from the midpoint of a boundary edge: near the hull, not out at the center of
circle(uvw); and there the slide on ``X``'s side also ends where two landmarks whose order
differs at the midpoint and at the center of ``uvX`` are tied (step (5) of
:meth:`~distorder.robot.strategies.navigate.Navigator.cross`), most often near the midpoint,
not back at that center (convex n = 300, seed 1: the hull certificate's path 6,196 -> 464,
the walk's path over the circumcenter MST 199 -> 125). So is the side test of a missing
landmark across a deferred edge (:func:`probe_side`).

Fact 14 (crossing from the center). From the center of the Delaunay triangle ``ABC``,
sliding along the bisector of ``AB`` toward its midpoint (TOWARD the farther of the two),
only landmarks on the far side of ``AB`` can join the circle through ``A`` and ``B`` about
the robot, as long as ``C`` stays outside it; the first to join is the neighbour across
``AB`` if it is tracked, and the slide ends at the midpoint, at rest, if none joins
(:meth:`~distorder.robot.strategies.navigate.Navigator.from_center`, proved there). One
motion, along the Voronoi edge between the two circumcenters, replaces the visit to the
midpoint and the side tests from it whenever the neighbour's circumcenter lies between the
center of ``ABC`` and the midpoint (the angle at the neighbour obtuse); otherwise the robot
is at the midpoint, on its way.

Fact 15 (across an obtuse angle, seen from the center; ours). Let ``ABC`` be a Delaunay
triangle whose angle at ``C`` is obtuse, so that its center ``O`` lies beyond ``AB``. A
landmark farther from ``C`` than from ``A`` and from ``B`` lies across ``AB`` (the wedge at
``O`` where ``C`` is the farthest of the three lies wholly beyond the line), and which of
the three a landmark ``X`` sees farthest is read at ``O``, by a glance toward ``X``
(:meth:`~distorder.robot.Robot.glance`: the order just after the robot begins TOWARD(``X``),
read without moving): all along the ray from ``O`` toward ``X`` they are in the order ``X``
sees them (:meth:`~distorder.robot.strategies.navigate.Navigator.seen_from`). With such an
``X``, the slide from ``O`` along the bisector of ``AB``, away from its midpoint, ends
(``X`` joins the circle through ``A`` and ``B`` at the latest) and only landmarks across
``AB`` join it: one motion along the Voronoi edge to the neighbour's center, where the
crossing from the midpoint went from ``O`` back to it and out again past ``O``. Whether the
angle at ``C`` is obtuse is told by a glance along the slide from ``O`` toward the midpoint
(``C`` inside the circle through ``A`` and ``B`` just after ``O``, or outside: then the
crossing of Fact 14 goes on from ``O``).
(:meth:`~distorder.robot.strategies.navigate.Navigator.past_center`, proved there; the walk
does it wherever the robot stands at ``O``, and in convex mode for good goes back to ``O``
for it, sighting at most :data:`SIGHTINGS` landmarks chosen by :func:`sighting_candidates`.
Glances cost no path: when a landmark's sighting and the angle's test were motions to the
first event and back, they were tried in convex mode for good only, since from the far
center of a sliver on the hull each was a trip across the set.)

Motions that end at rest (:class:`~distorder.robot.motion.Rest`: the robot feels that it
has stopped, as the paper's Algorithm 3 stops when the robot "fails to move"; it learns no
distance): the midpoint of an edge is reached by a slide along its bisector from anywhere
(Lemma 1'), and a circumcenter by Algorithm 3 from wherever the robot stands, run until the
three are tied or the robot rests at the midpoint of the side opposite an obtuse angle,
then Algorithm 4 (Lemma 3'), so the walk visits no landmark but the first, and
needs no angle type before a navigation (:mod:`~distorder.robot.strategies.navigate`).

Order of work (planning, which decides nothing): pending edges are taken last-found-first,
which keeps the robot near where it just was; in convex position, of two edges found
together the longer first (:func:`longer_first`: the shorter is most often a hull edge,
which then waits for Fact 10 untried). What memory says is used first; then, from the center
of ``ABC`` (in convex mode for good the robot goes back there, by Lemma 3'), Fact 15 where
the robot stands there, then the crossing of Fact 14; if it ends at the midpoint of ``AB``
(or the robot was elsewhere, and goes there by Lemma 1'; Fact 8 keeps the reading), Fact 11
decides the side of every landmark inside the diametral circle, and the candidates are
ranked by their distance from the midpoint, not from the center of ``ABC`` (the neighbour
across ``AB`` lies just outside circle(ABC) on the far side, near the diametral circle;
landmarks near the center of ``ABC`` are as often across its other edges, whose circles
through ``A`` and ``B`` are large: a failed try there is a long trip out and back). What
memory says is used first (:func:`known_sides`: Facts 3, 4, 11, 13); then candidates near
the midpoint are tried (:func:`across`, ranked by :meth:`WalkState.tier`, and of the nearest
few the one :meth:`WalkState.likely_far` puts on the far side), by a slide wherever Fact 13
applies (up to :data:`SLIDE_TRIES` found on ``C``'s side with the angle at ``C`` acute,
which are cheap, do not count as tries for the ``"navigations"`` objective,
:data:`PATH_TRIES` in all for ``"path"``; a slide out to a nearly collinear candidate's far
circle is what a navigation to it would cost, and most often ends far sooner, proof (4) of
:meth:`~distorder.robot.strategies.navigate.Navigator.cross`), else by a navigation to
circle(ABD). The crossing from the center tracks the first :data:`CENTER_WATCH` landmarks
outside circle(ABC). Once every landmark is placed, the neighbours of ``A`` and ``B`` along
the rim are tried first and the landmarks off it last (:func:`closing_candidates`: a vertex
of a missing triangle is on the rim). An edge whose nearest candidates fail, or, in convex
position, that lies behind the walk's frontier (:meth:`WalkState.behind`), is deferred as a
suspected hull edge (in convex mode before any motion); when nothing else is pending, Fact
10 certifies the deferred edges at once, visiting the midpoints of the boundary's edges, the
corner nearest to the robot first, or, while landmarks are still missing, a deferred edge is
tried with a missing landmark (:func:`probe`, by the slide of Fact 13 where it applies:
:func:`probe_side`); when every landmark is placed but the boundary is several cycles, an
edge of a hole is crossed among the hole's vertices (:func:`hole_vertices`); an ascent (Fact
6) is the last resort.

Objective (:data:`OBJECTIVES`). ``"path"`` (the default) defers every suspected hull edge to
Fact 10, whose tests are slides near the hull (Fact 13); ``"navigations"`` defers them only
in convex position and otherwise certifies each by the ascent of Fact 6 at once, whose ever
larger circles through the edge make the path longer, now without saving navigations
(Fact 13's verdicts on the known side reach no new circumcenter:
``benchmarks/bench_paths.py``).

What the path still costs, beyond the circumcenters (``benchmarks/bench_paths.py``): the
slides along the Voronoi edges between circumcenters and the legs of the side tests (Fact
13's first leg ends near the midpoint,
:data:`~distorder.robot.strategies.navigate.EARLY`); the tries that find the candidate on
``C``'s side, whose verdict needs the slide back to the center of ``ABC`` (on the inner
side no landmark joins a circle through the edge before its third vertex does, since that
triangle's circle is empty; Fact 10's corner tests end sooner, at a pair's tie). In convex
position the tries at hull edges, trips from the medial axis out to the hull and back, were
most of the path until :func:`longer_first` (convex n = 300, seed 1: 3,441 then, of which
Fact 10's tour 716 and the 128 chords crossed from a center beyond them 1,860; 1,615 with
Fact 15 and the pairs of more landmarks in Fact 10's tests
(:data:`~distorder.robot.strategies.navigate.SWAPS`), of which the tour 343, the 112 chords
crossed past their center 65 and 17 before the latch 320; see ``hull_slides`` in
``benchmarks/bench_paths.py`` for what a trip per hull edge costs). An edge whose known
triangle has its center beyond the edge (the angle opposite obtuse) is crossed, unless Fact
15 sees a landmark across it, by a trip from that center to the edge's midpoint and back out
past it, since Fact 13 needs a point on the candidate's side, near the line, and the
crossing from the center (Fact 14) cannot meet the neighbour's center, which lies farther
out: in convex position before Fact 15 the costly interior crossings (about 20 units for a
Voronoi edge of 0.1 to 0.6, n = 300, seed 1), on uniform sets the chains of slivers whose
centers lie far outside the hull, each link a trip out from the hull and back (uniform n =
1,000, seed 5: one chain, out to 7,685 units, cost about 35,000 of the 75,300 units of path,
where out to its far end and back is 15,400; from the center of such a sliver every
landmark lies in a narrow cone toward the set, and none is seen past its obtuse vertex).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Collection, Container, Iterable, Iterator, Mapping
from enum import Enum
from itertools import islice
from typing import Literal

from .. import ContradictionError, Robot
from ..sensor import Reading
from .navigate import BEYOND, Inside, Navigator, outside
from .result import (
    LearnResult,
    Progress,
    Triangle,
    chain_cycle,
    edge,
    hull_from_triangles,
    triple,
)

__all__ = [
    "DEFERRED",
    "OBJECTIVES",
    "RESUMED_TRIES",
    "Deferred",
    "Eliminated",
    "WalkState",
    "across",
    "boundary_cycle",
    "certify_hull",
    "closing_candidates",
    "descend",
    "first_triangle",
    "known_sides",
    "learn_walk",
    "longer_first",
    "nearest_candidate",
    "probe",
    "walk",
]

Edge = tuple[str, str]
Objective = Literal["path", "navigations"]

RESUMED_TRIES = 3
"""Nearest candidates tried again when a deferred edge is taken back for its ascent (those
tried before are eliminated): an interior edge deferred on a clustered set is then most
often crossed near where it is, not by an ascent through circles far away."""

CONVEX_SETTLED = 10
"""Edges settled (or deferred) before :meth:`WalkState.convex_mode` may say that hull edges
are common (with fewer, the two edges of the first triangle deferred on a uniform set were
enough to switch to the convex planning for good)."""

CONVEX_SURE = 0.3
"""The share of hull edges among at least ``2 CONVEX_SETTLED`` settled (and at least
``CONVEX_SETTLED`` hull edges) that keeps :meth:`WalkState.convex_mode` on for good.
Measured (the walk before :func:`longer_first`, n = 100, seeds 1-10, the largest share over
each run with at least 20 settled): 0.34 to 0.43 in convex position, at most 0.25 on uniform
and 0.26 on clustered sets. The count of hull edges, and a closed fan ending it, keep it off
small sets that are not in convex position: uniform and clustered, n = 20 to 80, seeds
31-110, 632 of 640 runs had the path they had before :func:`longer_first` (one 21% longer,
three shorter); without them, uniform n = 20 seed 15 went from 1,556 to 6,327."""

SLIDE_TRIES = 6
"""For the ``"navigations"`` objective, candidates found on ``C``'s side across an edge by a
slide from its midpoint with the angle at ``C`` acute
(:meth:`~distorder.robot.strategies.navigate.Navigator.cross`) that do not count toward
:meth:`WalkState.nearest_tries`: such a slide costs a short trip and no navigation, but
tells less (Fact 4 eliminates only what is inside the circle where it stopped). The nearest
tries after them are slides too, where Fact 13 applies (a navigation to circle(ABD) for a
nearly collinear ``D`` went out to its far center: uniform and clustered sets of 50 to 300
landmarks, seeds 1-10, the largest path over the circumcenter MST fell from 43.5 to 10.6
and every median with it, ``benchmarks/bench_paths.py``). For ``"path"`` every slide counts
(:meth:`WalkState.free_slides`): with 6 free, then 3 tries, the medians over those sets
were 5.0 to 8.1; with none, then :data:`PATH_TRIES`, 4.8 to 6.5."""

PATH_TRIES = 2
"""Nearest tries across an edge for the ``"path"`` objective before it is deferred as a
suspected hull edge (3 for ``"navigations"``; 1 made one run of 50 landmarks 77 times the
circumcenter MST, a deferred interior edge found late and far away)."""

POOL = 12
"""Candidates nearest to an edge's midpoint among which :meth:`WalkState.likely_far` takes
the one most likely on the far side."""

CENTER_WATCH = 12
"""Landmarks tracked by the crossing from the center (Fact 14,
:meth:`~distorder.robot.strategies.navigate.Navigator.from_center`): the first outside
circle(ABC) at its center, not known on ``C``'s side and allowed by Fact 9 (the neighbour
across ``AB`` lies just outside circle(ABC))."""

OBJECTIVES: tuple[Objective, ...] = ("path", "navigations")
"""What the walk's planning favours, when the two conflict (see the module docstring)."""


def descend(nav: Navigator, A: str, B: str, D: str, near: Reading | None = None) -> Triangle:
    """Fact 5 (descent): from circle(ABD), step to circle(ABX) for an ``X`` inside, until the
    circle is empty.

    Any ``X`` inside works; the one to hope for is the neighbour itself, whose circle is the
    last of the pencil through ``A`` and ``B`` to open on that side. ``near`` is the reading
    at the center of the empty circle(ABC) on the other side: the landmark inside that comes
    first there lies just outside circle(ABC), as the neighbour does. Without it, the
    landmark nearest to the current center is taken.

    Parameters
    ----------
    nav
        The navigator (its robot moves; every circumcenter reading is remembered).
    A, B
        A Delaunay edge, or any pair whose circles hold nothing on the far side of ``AB``
        from ``D`` (Fact 5's premise).
    D
        The landmark whose circle the descent starts from.
    near
        The reading at the center of the Delaunay triangle on the other side, if known.

    Returns
    -------
    Triangle
        The Delaunay triangle on ``AB`` on ``D``'s side, sorted.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> nav.inside("A", "B", "K")  # circle(ABK) holds D and E, on K's side of AB
    ['D', 'E']
    >>> descend(nav, "A", "B", "K"), nav.robot.counters.navigations
    (('A', 'B', 'D'), 2)
    """
    tried: set[str] = set()  # Fact 5: the inside strictly shrinks, so no D comes back
    while True:
        inside = nav.circle(A, B, D)
        if not inside or D in tried:  # (only a noisy sensor brings one back: stop there)
            return triple(A, B, D)
        tried.add(D)
        end = nav.slide_out(A, B, D, near)  # Fact 7: the rest of the descent in one slide
        if end is not None:
            (D,) = set(end) - {A, B}
            continue
        D = (inside.nearest(near, 1) if near is not None else inside.head(1))[0]


class WalkState:
    """What the walk has learned so far: its triangles, and what it suspects (to plan).

    ``third[e]`` lists the third vertices of the known triangles on edge ``e`` (one or two),
    ``fan[v]`` counts the known triangles at ``v``, ``deferred`` holds the suspected hull
    edges with their triangle, in the order they were deferred. ``far_at[v]``: the landmarks
    whose circle through a hull edge at ``v`` certified by an ascent held all others, most
    recent first; neighbouring hull edges have neighbouring such landmarks, so they are the
    first to try for the next one. ``hull`` and ``interior`` count the edges settled (or
    deferred) each way: where hull edges are common, a failed first candidate already
    suggests one. ``objective`` is :data:`OBJECTIVES`'s choice; ``midpoints``: whether an
    edge's midpoint is visited before it is crossed and the candidates ranked from there
    (the whole walk), or ranked from the center of its known triangle (filling the hole a
    removed landmark leaves, :func:`~distorder.robot.strategies.patrol.without`, where that
    measured shorter and cheaper); ``resumed_tries``: :data:`RESUMED_TRIES`; ``slides``:
    whether side tests are slides where Fact 13 applies (the whole walk, with exact
    readings), and then edges deferred untried (:meth:`behind`) are no evidence for
    :meth:`convex_mode` (on a uniform set, the first triangle's deferred edges would
    switch it to the convex planning for good).

    Examples
    --------
    >>> plan = WalkState()
    >>> plan.add(("A", "B", "D"))  # its three edges, each with its third vertex, to cross
    [('A', 'B', 'D'), ('A', 'D', 'B'), ('B', 'D', 'A')]
    >>> plan.crossed("A", "B"), plan.possible("A", "B", "C")
    (False, True)
    """

    def __init__(
        self,
        objective: Objective = "path",
        midpoints: bool = True,
        resumed_tries: int = RESUMED_TRIES,
        slides: bool = False,
    ) -> None:
        if objective not in OBJECTIVES:
            raise ValueError(
                f"unknown objective {objective!r}; choose one of {', '.join(OBJECTIVES)}"
            )
        self.objective = objective
        self.midpoints = midpoints  # visit an edge's midpoint and rank candidates from it
        self.resumed_tries = resumed_tries  # nearest tries when a deferred edge is resumed
        self.slides = slides  # side tests by a slide from the midpoint (Navigator.cross)
        self.triangles: set[Triangle] = set()
        self.third: dict[Edge, list[str]] = {}
        self.rim: dict[str, set[str]] = {}  # the edges in one known triangle, as neighbours
        self.fan: Counter[str] = Counter()
        self.deferred: dict[Edge, Triangle] = {}
        self.sides: dict[Edge, tuple[tuple[int, bool], Eliminated]] = {}  # for probe()
        self.far_at: dict[str, list[str]] = {}
        self.hull = 0
        self.interior = 0
        self.unseen = 0  # of the hull count: edges deferred by behind(), untried
        self.closing = False  # every landmark is in a known triangle (set by walk, exact)
        self.convex = False  # in convex mode for good (convex_mode)
        self.inner = False  # a landmark's fan of known triangles has closed
        self.came_from: dict[Triangle, Triangle] = {}  # the triangle each was crossed from
        self.sight_calls = 0  # edges across an obtuse angle where Fact 15 sighted
        self.sight_hits = 0  # and those it crossed
        self._unplaced: set[str] | None = None

    @classmethod
    def inexact(cls) -> WalkState:
        """The planning for readings that are not exact (a noisy sensor): as before the walk
        planned for path length (see :func:`learn_walk`'s ``exact``)."""
        return cls("navigations", midpoints=False, resumed_tries=0)

    # -- knowledge ----------------------------------------------------------------------------
    def add(self, t: Triangle) -> list[tuple[str, str, str]]:
        """Record the Delaunay triangle ``t``; returns its edges ``(A, B, C)`` that now have
        one known triangle (``C`` the third vertex), the edges still to cross."""
        if t in self.triangles:
            return []
        self.triangles.add(t)
        self.fan.update(t)
        if self._unplaced is not None:
            self._unplaced.difference_update(t)
        a, b, c = t
        new = []
        for x, y, z in ((a, b, c), (a, c, b), (b, c, a)):
            on = self.third.setdefault((x, y), [])
            on.append(z)
            if len(on) == 1:
                new.append((x, y, z))
                self.rim.setdefault(x, set()).add(y)
                self.rim.setdefault(y, set()).add(x)
            else:
                self.deferred.pop((x, y), None)
            if len(on) == 2:  # no longer on the rim (a noisy memory may add a third)
                for u, v in ((x, y), (y, x)):
                    self.rim[u].discard(v)
                    if not self.rim[u]:
                        del self.rim[u]
                        self.inner = True  # u's fan is closed: u is inside the hull
                        self.convex = False  # not in convex position (convex_mode)
        return new

    def boundary_cycle(self, labels: tuple[str, ...]) -> list[str] | None:
        """:func:`boundary_cycle` of the known triangles, from the edges in one of them kept
        as triangles are added: the same cycle, in time linear in its length, not in the
        number of triangles (Fact 10 is asked again after every triangle it finds).

        Examples
        --------
        >>> plan = WalkState()
        >>> _ = plan.add(("A", "B", "D")), plan.add(("B", "D", "E"))
        >>> plan.boundary_cycle(("A", "B", "D", "E"))
        ['A', 'B', 'E', 'D']
        >>> plan.boundary_cycle(("A", "B", "D", "E", "F")) is None  # F is missing
        True
        """
        if len(self.fan) != len(labels):
            return None
        try:
            return chain_cycle(self.rim)
        except ValueError:
            return None

    def unplaced(self, labels: Iterable[str]) -> set[str]:
        """The landmarks of ``labels`` in no known triangle, kept up to date as triangles
        are added (``labels``, all the landmarks walked, is read at the first call only)."""
        if self._unplaced is None:
            self._unplaced = set(labels).difference(self.fan)
        return self._unplaced

    def crossed(self, A: str, B: str) -> bool:
        """Whether edge ``AB`` already has its two triangles."""
        return len(self.third.get(edge(A, B), ())) >= 2

    def possible(self, A: str, B: str, D: str) -> bool:
        """Fact 9: ``ABD`` can still be a Delaunay triangle."""
        return len(self.third.get(edge(A, D), ())) < 2 and len(self.third.get(edge(B, D), ())) < 2

    def tier(self, A: str, B: str, D: str) -> int:
        """How unpromising ``D`` is as the neighbour across ``AB``: 0 best, 2 worst.

        2: once every landmark is placed (:attr:`closing`), ``D`` is not on the rim (the
        edges in one known triangle; see :func:`closing_candidates`), or ``AD`` or ``BD``
        is a suspected hull edge (which cannot take a second triangle),
        or ``D`` ends the fan of known triangles at ``A`` (or ``B``) while that fan has at
        most two triangles: closing it with ``ABD`` would need the fan to span more than
        180 degrees, which two Delaunay triangles rarely do. 1: otherwise. 0: in convex
        mode, ``D`` is in no known triangle yet (the walk's frontier is where new triangles
        are; behind it, every landmark is on the known side).
        """
        if self.closing and D not in self.rim:
            return 2  # its fan is closed: no new triangle has it (see closing_candidates)
        for V in (A, B):
            e = edge(V, D)
            if e in self.deferred or (len(self.third.get(e, ())) == 1 and self.fan[V] <= 2):
                return 2
        return 0 if self.convex_mode() and D not in self.fan else 1

    def behind(self, A: str, B: str, D: str) -> bool:
        """In convex mode, whether ``AB`` lies behind the walk's frontier, so that it is
        most likely a hull edge and not worth a try with ``D``, its best candidate: ``D`` is
        already in a known triangle, or so are two of ``A``'s and two of ``B``'s.

        A planning rule, measured rather than proved: on three 200-point sets each of the
        ``circle`` layout and of a parabola, all 613 edges it deferred were hull edges; on
        random convex polygons, 133 of 216 were interior edges (found later by
        :func:`probe`), and the rule costs about nothing there."""
        if not self.convex_mode():
            return False
        return self.tier(A, B, D) > 0 or min(self.fan[A], self.fan[B]) >= 2

    def convex_mode(self) -> bool:
        """Hull edges are common: more than a quarter of at least :data:`CONVEX_SETTLED`
        settled edges, or, for good, more than :data:`CONVEX_SURE` of at least twice as many
        once, and at least :data:`CONVEX_SETTLED` hull edges (:func:`longer_first` leaves
        hull edges untried, which then are no evidence), until a landmark's fan of known
        triangles closes (:attr:`inner`).

        A closed fan proves the set is not in convex position: every edge at that landmark
        lies in two Delaunay triangles, and an edge of the hull lies in one, so the
        landmark is not a vertex of the hull. From then on only the first rule holds."""
        if self.convex:
            return True
        hull = self.hull - (self.unseen if self.slides else 0)
        settled = hull + self.interior
        if (
            not self.inner
            and settled >= 2 * CONVEX_SETTLED
            and hull >= CONVEX_SETTLED
            and hull > CONVEX_SURE * settled
        ):
            self.convex = True
        return settled >= CONVEX_SETTLED and hull > 0.25 * settled

    def for_good(self) -> bool:
        """Whether :meth:`convex_mode` holds for good (its second rule, which it latches in
        :attr:`convex` when asked)."""
        return self.convex_mode() and self.convex

    def sightings_pay(self) -> bool:
        """Whether the crossings of Fact 15 are still tried: through the first
        :data:`SIGHT_TRIAL` edges across an obtuse angle where it sighted, and then while it
        crossed at least :data:`SIGHT_RATE` of them (a
        planning rule, which decides nothing: where few landmarks are ever seen past an
        obtuse vertex, each try is up to :data:`SIGHTINGS` glances for nothing, which cost
        no path but the time to compute them)."""
        return self.sight_calls < SIGHT_TRIAL or self.sight_hits >= SIGHT_RATE * self.sight_calls

    def watch(
        self, nav: Navigator, rank: Reading, A: str, B: str, D: str, eliminated: Eliminated
    ) -> list[str]:
        """The candidates after ``D`` (at most two, nearest in ``rank`` first, not
        eliminated, allowed by Fact 9) to track in :meth:`Navigator.cross`: the first of
        them to join a circle through ``A`` and ``B`` stops the slide, often at the
        neighbour itself."""
        got: list[str] = []
        for x in islice(rank, 24):
            if x != D and x not in eliminated and self.possible(A, B, x):
                got.append(x)
                if len(got) == 2:
                    break
        return got

    def likely_far(
        self, rank: Reading, at_c: Reading, A: str, B: str, C: str, D: str, eliminated: Eliminated
    ) -> str:
        """Of ``D`` and the next candidates in ``rank`` (the reading at the midpoint ``M``
        of ``AB``; at most :data:`POOL` in all, not eliminated, allowed by Fact 9, of no
        worse :meth:`tier`), the one most likely on the far side of ``AB`` from ``C``: a
        planning rule, which decides nothing.

        ``M`` and the center ``O`` of ``ABC`` both lie on the bisector of ``AB``, so the
        bisector of ``MO`` is parallel to ``AB``, halfway to ``O``: with the angle at ``C``
        acute (``O`` on ``C``'s side), every landmark on the far side is nearer to ``M``
        than to ``O``, and with it obtuse (``O`` on the far side) every landmark on ``C``'s
        side is. The readings compare no distances from two points, but ranks: the one
        taken is the candidate ranked earliest at ``M`` relative to its rank at ``O``
        (acute), or at ``O`` relative to ``M`` (obtuse), the nearest to ``M`` on a tie.
        Measured on 300-landmark sets, seeds 1-5: 73% of the slides of :func:`across` find
        their candidate on the far side (uniform; 72% clustered), against 65% (58%) trying
        the nearest to ``M`` first, and the path is shorter (``benchmarks/bench_paths.py``).
        """
        if rank is at_c or self.convex_mode():
            return D
        worst = self.tier(A, B, D)
        pool = [D]
        for x in islice(rank, rank.position(D) + 1, rank.position(D) + 1 + 4 * POOL):
            if x in eliminated or not self.possible(A, B, x) or self.tier(A, B, x) > worst:
                continue
            pool.append(x)
            if len(pool) == POOL:
                break
        if len(pool) == 1:
            return D
        sign = 1 if rank.closer(A, C) else -1  # the angle at C acute: M is the far one

        def key(x: str) -> tuple[int, int]:
            at_m = rank.position(x)
            return sign * (at_m - at_c.position(x)), at_m

        return min(pool, key=key)

    def nearest_tries(self) -> int:
        """Candidates tried nearest-first before an edge is treated as a likely hull edge:
        fewer for the ``"path"`` objective, whose suspected hull edges wait for Fact 10 (a
        try that fails is a trip to the midpoint and back; interior edges so deferred are
        most often crossed from the other side, or by :func:`probe`)."""
        if self.convex_mode():
            return 1
        return PATH_TRIES if self.objective == "path" else 3

    def free_slides(self) -> int:
        """:data:`SLIDE_TRIES` for the ``"navigations"`` objective; none for ``"path"``,
        where every slide counts as a try."""
        return 0 if self.objective == "path" else SLIDE_TRIES

    @staticmethod
    def side_stamp(nav: Navigator, A: str, B: str) -> tuple[int, bool]:
        """What :attr:`sides` caches :func:`known_sides` against: the number of remembered
        circles through ``A`` and ``B`` and whether their midpoint's reading is known."""
        return len(nav.circles_through(A, B)), nav.midpoint_reading(A, B) is not None

    def certified(self, A: str, B: str, far: str | None) -> None:
        """Note the hull edge ``AB`` certified by an ascent whose last circle was ``ABfar``."""
        self.hull += 1
        if far is not None:
            for v in (A, B):
                self.far_at.setdefault(v, []).insert(0, far)
                del self.far_at[v][4:]

    def pinches(self) -> set[str]:
        """The vertices the known boundary passes twice or more: four or more neighbours
        along the edges in one known triangle (:attr:`rim`)."""
        return {v for v, around in self.rim.items() if len(around) > 2}

    def resume(self, within: Container[str] = ()) -> tuple[str, str, str]:
        """Take back a deferred edge for its ascent: of those with both ends ``within`` (if
        one is, else of all), and of them those at a pinch of the known boundary (if one
        is), the last next to a hull edge certified by an ascent (its far landmark is the
        first to try), else the last.

        A planning rule, which decides nothing. A pinch is a vertex ``v`` with four or more
        neighbours along the edges in one known triangle: its fan of known triangles has
        two gaps or more, each between two of those edges, and at most one gap holds the
        outside of the hull at ``v`` (a single wedge), so at least two of them are interior
        edges, with the missing triangles across; there Fact 10's premise fails (the
        boundary is no simple cycle), and the certificate waits for them. Before, edges away
        from the pinch were taken back first, hull edges certified one by one by ascents.
        Diagnostic runs, path over the circumcenter MST, the largest: uniform n = 10 to 40,
        seeds 1-30, 7.7 -> 6.5, n = 20 to 80, seeds 31-90, 10.0 -> 4.0; clustered 9.7 -> 6.4
        and 13.3 -> 4.7; 41 of those 780 runs shorter (by more than 1%), 10 longer (clustered
        n = 30, seed 4: 3.91 -> 6.24); n = 50 to 300 at seeds 1-10, the convex layout,
        parabolas and random convex polygons the same."""
        keys = [e for e in self.deferred if e[0] in within and e[1] in within] or list(
            self.deferred
        )
        pinch = self.pinches()
        keys = [e for e in keys if pinch & set(e)] or keys
        e = next((k for k in reversed(keys) if self.far_at.keys() & set(k)), keys[-1])
        return self.deferred.pop(e)

    def defer(self, A: str, B: str, C: str) -> None:
        """Set edge ``AB`` of triangle ``ABC`` aside as a suspected hull edge."""
        self.deferred[edge(A, B)] = (A, B, C)
        self.hull += 1


def known_sides(nav: Navigator, A: str, B: str, C: str) -> tuple[Eliminated, str | None]:
    """What memory says about sides of ``AB`` (``ABC`` a Delaunay triangle, its center
    remembered), without moving.

    Returns the landmarks known to be on ``C``'s side (with ``A, B, C``), and a landmark
    known to be on the far side, nearest to the center of ``ABC``, or None. Uses every
    remembered circle through ``A`` and ``B`` (Facts 3-4), the reading at the midpoint
    of ``AB`` if it was visited (Fact 11) and the verdicts of slides (Fact 13).

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> on_c_side, far = known_sides(nav, "A", "B", "D")  # only circle(ABD) is known
    >>> sorted(on_c_side), far
    (['A', 'B', 'D'], None)
    """
    eliminated, far, diametral = _known(nav, A, B, C)
    at_c = nav.circumcenter(A, B, C)
    # of the diametral circle's landmarks (the far side), only the nearest to the center
    nearest = [] if diametral is None else diametral.nearest(at_c, 1, skip=eliminated)
    far = [x for x in far if x not in eliminated] + nearest
    return eliminated, (at_c.first_of(far) if far else None)


def _known(nav: Navigator, A: str, B: str, C: str) -> tuple[Eliminated, list[str], Inside | None]:
    """:func:`known_sides` before the ranking, read from memory alone (it never moves, nor
    needs the center of ``ABC``): the landmarks known on ``C``'s side, those remembered
    circles put on the far side (Fact 3), and the circle on diameter ``AB`` if Fact 11 puts
    what it holds on the far side (else None)."""
    eliminated = Eliminated((A, B, C))
    eliminated.update(nav.same_side(A, B, C))  # proved by slides (Navigator.cross)
    far: list[str] = []
    for Z in nav.circles_through(A, B):
        if Z in eliminated:
            continue
        if nav.circumcenter(A, B, Z).closer(C, A):  # Fact 3: Z on C's side
            eliminated.add(Z)
            eliminated.update(nav.circle(A, B, Z))  # Fact 4
        else:
            far.append(Z)
    m = nav.midpoint_reading(A, B)
    if m is not None:  # Fact 11
        diametral = Inside(m, (A, B))
        if C not in diametral:
            return eliminated, far, diametral
        eliminated.update(diametral)
    return eliminated, far, None


class Eliminated:
    """The landmarks known to be on ``C``'s side of ``AB`` (Facts 3, 4, 11): some listed,
    and the insides of circles (:class:`~distorder.robot.strategies.navigate.Inside`),
    which are tested, not read: a circle through ``A`` and ``B`` may hold half of the
    landmarks.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> from distorder.robot.strategies.navigate import Inside
    >>> e = Eliminated(("a", "b", "c"))
    >>> e.update(Inside(Reading(("e", "a", "b", "d", "f"), {2, 3}), ("a", "b", "d")))
    >>> "e" in e, "f" in e, sorted(e)
    (True, False, ['a', 'b', 'c', 'e'])
    """

    def __init__(self, labels: Iterable[str] = ()) -> None:
        self.listed: set[str] = set(labels)
        self.circles: list[Inside] = []

    def add(self, x: str) -> None:
        """Eliminate ``x``."""
        self.listed.add(x)

    def update(self, labels: Iterable[str]) -> None:
        """Eliminate ``labels``: an :class:`Inside` is kept as it is, to be tested."""
        if isinstance(labels, Inside):
            self.circles.append(labels)
        else:
            self.listed.update(labels)

    def __contains__(self, x: object) -> bool:
        return x in self.listed or any(x in c for c in reversed(self.circles))

    def __iter__(self) -> Iterator[str]:
        """Every eliminated landmark once (reads every circle: for tests and examples)."""
        seen = set(self.listed)
        yield from self.listed
        for c in self.circles:
            for x in c:
                if x not in seen:
                    seen.add(x)
                    yield x


class Deferred(Enum):
    """What :func:`across` returns, when asked to (``defer=True``), instead of starting an
    ascent blind: the edge is a suspected hull edge, set aside for Fact 10."""

    EDGE = "deferred"


DEFERRED = Deferred.EDGE
"""The one value of :class:`Deferred`."""


def closing_candidates(plan: WalkState, A: str, B: str, eliminated: Eliminated) -> list[str]:
    """Once every landmark is placed (:attr:`WalkState.closing`), the landmarks to try first
    across the pending edge ``AB``: its ends' neighbours along the rim (the edges in one
    known triangle), not eliminated, allowed by Fact 9; empty before. A planning rule,
    which decides nothing.

    Why the rim: a vertex ``Y`` of a missing Delaunay triangle that is in a known triangle
    has, in its fan, an edge between a known triangle and a missing one, which lies in one
    known triangle: ``Y`` is on the rim (a vertex all of whose edges lie in two known
    triangles has its fan closed, and no new triangle). The missing triangle across ``AB``
    most often closes a gap of the rim next to ``A`` or ``B`` (the sliver triangles on the
    hull, found last, share vertices with the known ones). With :meth:`WalkState.tier`
    putting the landmarks off the rim last, on uniform and clustered n = 50, 100, 300,
    seeds 1-10 (diagnostic runs like ``benchmarks/bench_paths.py``), the median path over
    the circumcenter MST went from 2.55, 2.72, 2.82 to 2.52, 2.65, 2.76 (uniform) and from
    2.88, 2.95, 2.81 to 2.79, 2.84, 2.72 (clustered), the largest from 3.07, 3.08, 3.54 to
    3.06, 2.95, 3.49 and from 3.54, 3.33, 3.21 to 3.37, 3.17, 3.00; navigations per
    triangle no more. At n = 1,000 (seeds 1-10) the medians went from 2.95 to 2.91
    (uniform) and 2.67 to 2.62 (clustered), the clustered largest from 2.91 to 2.86, but
    the uniform largest from 3.67 to 4.10: on seed 5 (3.48 to 4.10) both rim neighbours
    of an interior edge near the hull were on the known side, the edge was deferred
    from a sliver's center far outside, and the chain of slivers beyond it was reached
    later from its near end, each link out from the hull and back (an edge whose known
    triangle's center lies beyond it, the angle opposite obtuse, is crossed from its
    midpoint: Fact 13's point on the candidate's side is near the line). Such chains,
    not this rule, set the largest ratios; more tries before deferring did worse on the
    sets of 50 to 300 (diagnostic runs).
    """
    if not plan.closing:
        return []
    return [
        x
        for V in (A, B)
        for x in plan.rim.get(V, ())
        if x not in (A, B) and x not in eliminated and plan.possible(A, B, x)
    ]


def nearest_candidate(
    nav: Navigator, at_c: Reading, A: str, B: str, eliminated: Eliminated, plan: WalkState
) -> tuple[str | None, bool]:
    """The landmark to try first across ``AB``: of those not eliminated that Fact 9 allows,
    the nearest to the center of ``ABC`` (``at_c``) of the best :meth:`WalkState.tier`, or
    None if there is none; and whether any landmark is not eliminated at all.

    Once every landmark is placed, the nearest in ``at_c`` of :func:`closing_candidates`,
    if there is one. Else it reads ``at_c`` only as far as it must: up to the first
    candidate of the lowest tier that can occur (0 in convex mode while some landmark not
    eliminated is in no known triangle, else 1), or until every landmark not eliminated
    has been read. In convex mode
    the tier-0 candidates are exactly the landmarks not eliminated in no known triangle;
    once they are fewer than the labels read, the nearest of them is compared directly.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> plan = WalkState()
    >>> at_c = Reading(("A", "B", "D", "E", "K", "G") + tuple("CHFIJL"), {1, 2})
    >>> nearest_candidate(nav, at_c, "A", "B", Eliminated("ABDE"), plan)
    ('K', True)
    """
    # at most this many are not eliminated (the listed are labels of nav's readings)
    left = len(nav.labels) - len(eliminated.listed)
    if left <= 0:
        return None, False
    near = closing_candidates(plan, A, B, eliminated)
    if near:
        return at_c.first_of(near), True
    unplaced: set[str] | None = None
    floor = 1
    if plan.convex_mode():
        unplaced = plan.unplaced(nav.labels)
        if any(x not in eliminated for x in unplaced):
            floor = 0
    best, best_tier = None, 3
    seen = 0
    check = 16
    for i, x in enumerate(at_c):
        if x in eliminated:
            continue
        seen += 1
        if plan.possible(A, B, x):
            t = plan.tier(A, B, x)
            if t < best_tier:
                best, best_tier = x, t
                if t <= floor:
                    return best, True
        if seen >= left:
            return best, True  # every landmark not eliminated has been read
        if floor == 0 and i >= check:
            check *= 2
            assert unplaced is not None
            if len(unplaced) <= i:  # the tier-0 candidates: compare them directly
                return at_c.first_of(x for x in unplaced if x not in eliminated), True
    return best, seen > 0


SIGHTINGS = 200
"""Landmarks sighted at most from the center of a triangle whose angle opposite the edge to
cross is obtuse (Fact 15, :func:`sighting_candidates`): each is a glance, and a crossing
that sees none goes by the midpoint, a trip of about the width of the set in convex
position. When each was a short motion to the first event and back (diagnostic runs, path
over the circumcenter MST, convex n = 300, seeds 1-3: 21.1, 20.5, 28.8 with 24; 20.7, 20.6,
28.7 with 48; 20.7, 17.7, 25.9 with 96 (and with 200); n = 1,000, seed 1: 23.5, 21.8, 17.0
(16.8). Points ``(x, x^2)`` with integer ``x``, where none is seen across (the trial of
:meth:`WalkState.sightings_pay` ends them), n = 300: path 6.58e8 before Fact 15, 6.55e8.
With 96, convex n = 300, seeds 1, 4 and 10, crossed 3 of 182 chords across an obtuse angle
by their midpoint where a landmark across came 103 to 112 places down the list of candidates
(within the first two places for half of the others; a world-side count); with 200 the
largest path of seeds 1-10 fell from 32.4 to 31.7 times the MST and seed 10's from 28.0 to
26.7, the others the same, in the same CPU time (convex n = 1,000, seeds 2 and 4: 18.0 s of
CPU with either))."""
SIGHT_TRIAL = 10
"""Edges across an obtuse angle where Fact 15 sighted, before :meth:`WalkState.sightings_pay`
judges them (a review's mirrored integer parabola, n = 300: path over the circumcenter MST
4.23 without Fact 15, 4.73 with a trial of 20, 4.39 with 10; convex and circle paths the
same with either, n = 100 and 300, diagnostic runs)."""
SIGHT_RATE = 0.25
"""The least share of them that must cross for more to be tried (see
:meth:`WalkState.sightings_pay`)."""
SIGHT_SCAN = 64
"""The fewest of the farthest landmarks from a center among which
:func:`sighting_candidates` chooses (half of all, where that is more)."""
SIGHT_NARROW = 512
"""The most of them outside convex mode for good, where the walk sights at every obtuse
center it stands at, so that a crossing reads a bounded part of the reading (diagnostic
runs, path over the circumcenter MST, before the latch: convex n = 300, seed 4, 18.8 with
half of all, 150, and 40.4 with 64; convex n = 1,000, seed 4, 31.1 with half, 500, and 99.0
with 256)."""


def sighting_candidates(
    at_c: Reading, prev: Reading | None, eliminated: Container[str], wide: bool = True
) -> Iterator[str]:
    """The landmarks to sight from the center ``O`` of a Delaunay triangle before crossing its
    edge outward (:meth:`~distorder.robot.strategies.navigate.Navigator.past_center`; a
    planning rule, which decides nothing), none of them ``eliminated`` (known on the
    triangle's side of the edge). Of the farthest half of the landmarks seen from ``O``
    (``at_c``, the reading there; at least :data:`SIGHT_SCAN`; ``wide`` false: at most
    :data:`SIGHT_NARROW`), in turn the farthest and the one that came nearest since ``prev``, the
    reading at the center the triangle was found from (fewest places from the end there
    against here): a landmark seen across an edge whose opposite angle is obtuse lies in
    the wedge at ``O`` opposite that angle's vertex (Fact 15), which points away from it
    across the strip of triangles in convex position, and the motion from ``prev`` to
    ``O`` ran along one side of that wedge.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> o, prev = Reading(tuple("abcdef")), Reading(tuple("abcfed"))
    >>> list(sighting_candidates(o, prev, eliminated={"f"}))  # d came nearest since prev
    ['e', 'd', 'c', 'b', 'a']
    """
    scan = max(SIGHT_SCAN, len(at_c) // 2 if wide else min(len(at_c) // 2, SIGHT_NARROW))
    tail = list(islice(reversed(at_c), scan))
    far = [x for x in tail if x not in eliminated]
    if prev is None:
        yield from far
        return
    from_end = {x: i for i, x in enumerate(tail)}
    before = {x: i for i, x in enumerate(islice(reversed(prev), 2 * scan))}
    came = sorted(far, key=lambda x: before.get(x, 2 * scan) - from_end[x])
    given: set[str] = set()
    for pair in zip(far, came, strict=True):
        for x in pair:
            if x not in given:
                given.add(x)
                yield x


def across(
    nav: Navigator,
    A: str,
    B: str,
    C: str,
    plan: WalkState | None = None,
    defer: bool = False,
    resumed: bool = False,
    among: Container[str] | None = None,
) -> Triangle | Literal[Deferred.EDGE] | None:
    """The Delaunay triangle on the far side of edge ``AB`` of Delaunay triangle ``ABC``, or
    None when ``AB`` is a hull edge (Facts 3-6, 9).

    Order of work: first, every remembered circle through ``A`` and ``B`` (free side tests);
    then a few candidates nearest to the midpoint of ``AB`` (by a slide, Fact 13, where it
    applies and ``plan.slides``), skipping those Fact 9 rules out, taking the best
    :meth:`WalkState.tier` first and of the nearest few the one
    :meth:`WalkState.likely_far` prefers (on the far side, the nearest is most often the
    neighbour itself; see :meth:`WalkState.nearest_tries`); then, suspecting a
    hull edge, either :data:`DEFERRED` (``defer`` and convex mode: Fact 10 will settle it) or
    an ascent through ever larger circles through ``A`` and ``B``: the far landmark of a hull
    edge already certified at ``A`` or ``B``, else the landmark farthest from the last
    center. ``resumed``: the nearest candidates were tried before; try the next
    :attr:`WalkState.resumed_tries` before the ascent. ``among``: the only landmarks that
    can be the neighbour (the others are eliminated; see :func:`walk`).

    Returns
    -------
    Triangle, DEFERRED or None
        The triangle across ``AB`` (sorted); :data:`DEFERRED` only if ``defer``; None for a
        hull edge.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> across(nav, "A", "D", "B"), across(nav, "A", "B", "D")  # AB is a hull edge
    (('A', 'D', 'G'), None)
    """
    plan = plan if plan is not None else WalkState()
    at_c = nav.circumcenter(A, B, C)
    if plan.midpoints and nav.midpoint_reading(A, B) is None and among is None:
        eliminated, far = known_sides(nav, A, B, C)  # what is known costs nothing
        if far is not None:
            plan.interior += 1
            return descend(nav, A, B, far, at_c)  # Fact 5
        if defer and plan.convex_mode():  # a suspected hull edge waits, unvisited
            found, others = nearest_candidate(nav, at_c, A, B, eliminated, plan)
            if found is not None and plan.behind(A, B, found):
                plan.unseen += 1
                return DEFERRED
        # Fact 14: from the center of ABC, on the way to the midpoint
        watch = outside(at_c, C, (A, B), eliminated, CENTER_WATCH)
        # Fact 15, across an obtuse angle: in convex mode for good from the center (gone
        # back to), else where the robot stands at it (its glances cost no path)
        if plan.sightings_pay() and (plan.for_good() or nav.at_center(A, B, C)):
            nav.goto_center(A, B, C)
            prev = plan.came_from.get(triple(A, B, C))
            past = nav.past_center(
                A,
                B,
                C,
                lambda: outside(at_c, C, (A, B), eliminated, BEYOND, 2 * BEYOND),
                sighting_candidates(
                    at_c,
                    None if prev is None else nav.circumcenter(*prev),
                    eliminated,
                    wide=plan.for_good(),
                ),
                SIGHTINGS,
            )
            if isinstance(past, tuple) or (past is None and nav.at_center(A, B, C)):
                plan.sight_calls += 1  # the angle obtuse: a landmark seen across, or none
            if isinstance(past, tuple):
                plan.sight_hits += 1
                plan.interior += 1
                (D,) = set(past) - {A, B}
                return descend(nav, A, B, D, at_c)  # Fact 5 from circle(ABD)
        reached = nav.from_center(A, B, C, at_c, [x for x in watch if plan.possible(A, B, x)])
        if reached is not None:
            plan.interior += 1
            (D,) = set(reached) - {A, B}
            return descend(nav, A, B, D, at_c)  # Fact 5 from circle(ABD)
    # the midpoint of AB, remembered or visited once (see the module docstring)
    rank = nav.midpoint(A, B) if plan.midpoints else at_c
    eliminated, far = known_sides(nav, A, B, C)  # what is known costs nothing
    if far is not None:
        plan.interior += 1
        return descend(nav, A, B, far, at_c)  # Fact 5
    if among is not None:
        eliminated.update(x for x in nav.labels if x not in among)
    nearest = plan.resumed_tries if resumed else plan.nearest_tries()
    r = at_c
    tried = slid = 0
    last = None
    while True:
        ascent = tried >= nearest
        if not ascent:
            found, others = nearest_candidate(nav, rank, A, B, eliminated, plan)  # Fact 9
            if not others:
                plan.certified(A, B, last)
                return None  # Fact 6: every landmark is on C's side
            if found is None:
                tried = nearest
                continue
            D = (
                found
                if found in closing_candidates(plan, A, B, eliminated)
                else plan.likely_far(rank, at_c, A, B, C, found, eliminated)
            )
            if defer and plan.behind(A, B, D):
                plan.unseen += 1  # deferred untried: no evidence for convex_mode
                return DEFERRED  # a suspected hull edge: Fact 10 settles it with the others
        else:
            known = [x for v in (A, B) for x in plan.far_at.get(v, [])[:2] if x not in eliminated]
            if not known:  # the farthest from the last center of those not eliminated
                known = [x for x in islice((x for x in reversed(r) if x not in eliminated), 1)]
            if not known:
                plan.certified(A, B, last)
                return None  # Fact 6: every landmark is on C's side
            if defer and (plan.objective == "path" or (nearest == 1 and plan.convex_mode())):
                return DEFERRED  # Fact 10 settles suspected hull edges together, and cheaper
            D = known[0]
        last = D
        if plan.slides and not ascent:
            got = nav.cross(
                A, B, C, D, at_c, plan.watch(nav, rank, A, B, D, eliminated), eliminated
            )
            if got is not None:  # the side test by a slide from the midpoint of AB
                far_side, what = got
                if far_side:
                    return _beyond(nav, plan, A, B, what, at_c)
                if slid < plan.free_slides() and rank.closer(A, C) and not plan.convex_mode():
                    slid += 1  # (it does not count toward the nearest tries)
                else:  # C obtuse: the slide went out as far as a try would; in convex
                    tried += 1  # position a far candidate is a long trip toward it
                eliminated.add(D)  # on C's side, with all inside that circle (Fact 4)
                if what is not None:
                    assert isinstance(what, Inside)
                    eliminated.update(what)
                    eliminated.update(what.abc)  # with the landmark that joined, if one did
                continue
        tried += 1
        r = nav.circumcenter(A, B, D)
        if not r.closer(C, A):
            plan.interior += 1
            return descend(nav, A, B, D, at_c)  # Fact 3: D on the far side; Fact 5
        eliminated.add(D)  # Fact 3: C inside circle(ABD), D is on C's side
        eliminated.update(nav.circle(A, B, D))  # Fact 4


def hole_vertices(rim: Mapping[str, Collection[str]], extreme: Container[str]) -> set[str]:
    """The vertices of the components of the known boundary (``rim``: each vertex's
    neighbours along the edges in one known triangle) that hold no known hull vertex
    (Fact 12): the boundaries of holes in the known triangles, and of what lies inside them.

    *Proof.* Every hull vertex lies on the outer boundary of the union of the known
    triangles, which lies in the hull, so the component holding a known hull vertex is
    the outer one. A missing Delaunay triangle inside a hole has its vertices on the
    boundaries of the region of missing triangles it lies in (each vertex has a known
    triangle, since every landmark is placed, and a missing one, so an edge between them
    is in one known triangle), and none on the outer component, which that region does
    not meet.

    Examples
    --------
    >>> rim = {"a": {"b", "c"}, "b": {"a", "c"}, "c": {"a", "b"},
    ...        "d": {"e", "f"}, "e": {"d", "f"}, "f": {"d", "e"}}
    >>> sorted(hole_vertices(rim, extreme={"a"}))
    ['d', 'e', 'f']
    """
    seen: set[str] = set()
    holes: set[str] = set()
    for v in rim:
        if v in seen:
            continue
        seen.add(v)
        part, stack = [], [v]
        while stack:
            x = stack.pop()
            part.append(x)
            for y in rim[x]:
                if y not in seen:
                    seen.add(y)
                    stack.append(y)
        if not any(x in extreme for x in part):
            holes.update(part)
    return holes


def boundary_cycle(triangles: set[Triangle], labels: tuple[str, ...]) -> list[str] | None:
    """The premise of Fact 10: the cycle of edges in one triangle only, if every label is a
    vertex and those edges form one cycle through each of their vertices once; else None.

    Examples
    --------
    >>> boundary_cycle({("A", "B", "D"), ("B", "D", "E")}, ("A", "B", "D", "E"))
    ['A', 'B', 'E', 'D']
    >>> boundary_cycle({("A", "B", "D")}, ("A", "B", "D", "E")) is None  # E is missing
    True
    """
    if len({v for t in triangles for v in t}) != len(labels):
        return None
    try:
        return hull_from_triangles(triangles)
    except ValueError:
        return None


def certify_hull(
    nav: Navigator,
    triangles: set[Triangle],
    corners: frozenset[Triangle] = frozenset(),
    slides: bool = False,
    plan: WalkState | None = None,
) -> Literal[True] | Triangle | None:
    """Fact 10: True if the triangles are provably all the Delaunay triangles (of the
    landmarks ``nav`` sees); a new Delaunay triangle if a boundary vertex has an angle of
    more than 180 degrees (found across it); None if the premise fails (a landmark missing,
    or the boundary not one simple cycle). ``corners``: boundary corners ``(u, v, w)``
    (sorted) already known to be convex, which need no test. ``plan``: the walk's state, whose
    triangles these are: its boundary and third vertices, kept as they were found, are read
    instead of recomputed from all the triangles (without it, a state is built from them).

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world.verify import true_triangles
    >>> from distorder.world import World
    >>> L = default_landmarks()
    >>> certify_hull(Navigator(World(L).robot()), set(true_triangles(L)))
    True
    """
    if plan is None:  # triangles from elsewhere: the walk's state of them, built once
        plan = WalkState()
        for t in triangles:
            plan.add(t)
    cycle = plan.boundary_cycle(nav.labels)
    if cycle is None:
        return None
    # the tests in any order prove the same: each next at the untested corner nearest to
    # the robot (its reading, read only as far as that one, tells it for free), a tour
    # nearest-first, not the cycle's order from where it happens to begin
    k = len(cycle)
    at = {v: i for i, v in enumerate(cycle)}

    def untold(v: str) -> tuple[str, str, str, str] | None:
        """The corner at ``v`` to test, ``(u, w, X, Z)`` (``w`` to be placed against edge
        ``uv`` of triangle ``uvX``; ``Z`` the third vertex on ``vw``), or None if what is
        known already says its angle is less than 180 degrees."""
        i = at[v]
        u, w = cycle[i - 1], cycle[(i + 1) % k]
        if triple(u, v, w) in triangles or triple(u, v, w) in corners:
            return None  # the fan at v is one triangle (its angle is less than 180 degrees)
        if v in nav.extreme:
            return None  # Fact 12: a hull vertex, where the angle of R is less than 180
        (X,) = plan.third[edge(u, v)]
        (Z,) = plan.third[edge(v, w)]
        if _acute(nav, u, v, X) and not _acute(nav, w, v, Z):
            u, w, X, Z = w, u, Z, X  # test from the edge whose angle opposite is obtuse
        if w in _known(nav, u, v, X)[0] or u in _known(nav, w, v, Z)[0]:
            # memory (a slide's verdict, remembered circles through the edge, its midpoint:
            # Facts 3, 4, 11, 13) puts w on X's side of uv, or u on Z's side of vw: the
            # same turn of the boundary at v, seen from either edge
            return None
        return u, w, X, Z

    todo = {v for v in cycle if untold(v) is not None}
    while todo:
        v = next(x for x in nav.sense() if x in todo)
        todo.discard(v)
        test = untold(v)  # (the tests before may have told it since)
        if test is None:
            continue
        u, w, X, Z = test
        i = at[v]
        at_x = nav.circumcenter(u, v, X)
        # the midpoint of uv: remembered, or visited now (Lemma 1', from the last one:
        # along the boundary, the next is near) where the robot can rest there
        m = None
        if slides:
            m = nav.midpoint(u, v) if nav.farthest_start else nav.midpoint_reading(u, v)
        if m is not None:  # the side test by a slide from the midpoint of uv, near the hull
            diametral = Inside(m, (u, v))
            near_v = [cycle[(i + j) % k] for j in (2, -2, 3, -3)]  # along R's boundary
            more = [x for x in islice(m, 16) if x not in diametral][:5] + near_v
            more = [x for x in dict.fromkeys(more) if x not in (u, v, w, X)]
            got = nav.cross(u, v, X, w, at_x, more, swaps=True)
            if got is not None:
                far_side, what = got
                if not far_side:
                    continue  # w on X's side of uv: the angle at v is less than 180 degrees
                assert isinstance(what, tuple)
                (Y,) = set(what) - {u, v}
                return descend(nav, u, v, Y, at_x)  # across uv: Fact 5 from circle(uvY)
        if nav.circumcenter(u, v, w).closer(X, u):
            continue  # Fact 3: w on X's side of uv, the angle at v is less than 180 degrees
        return descend(nav, u, v, w, at_x)  # w across uv: Fact 5
    return True


def _acute(nav: Navigator, A: str, B: str, C: str) -> bool:
    """Whether the angle at ``C`` of the Delaunay triangle ``ABC`` is known to be acute or
    right, or is not known (the midpoint of ``AB`` not visited): a planning rule for
    :func:`certify_hull`, which decides nothing. With it obtuse, the center of ``ABC`` lies
    beyond ``AB`` and the side test from the midpoint (case (3b) of
    :meth:`~distorder.robot.strategies.navigate.Navigator.cross`) ends where the first of the
    landmarks near it joins, not back at the center of ``ABC``."""
    m = nav.midpoint_reading(A, B)
    return m is None or not m.closer(C, A)


def probe(nav: Navigator, plan: WalkState) -> tuple[Triangle, str] | None:
    """While landmarks are missing from the known triangles: the deferred edge ``AB`` (with
    its triangle ``ABC``) and a missing landmark ``M`` to try across it; None if there is
    none: the pair whose circumcenter reading puts ``M`` nearest, among those not known
    (:func:`known_sides`) to be on ``C``'s side. One side test with ``M`` (Fact 3) then
    either finds the triangle across ``AB`` (Fact 5) or is remembered, and the next probe
    skips ``M`` for ``AB`` (Fact 4)."""
    missing = plan.unplaced(nav.labels)
    best: tuple[int, Triangle, str] | None = None
    for e, (A, B, C) in plan.deferred.items():
        stamp = plan.side_stamp(nav, A, B)
        cached = plan.sides.get(e)
        if cached is None or cached[0] != stamp:  # new circles through AB since: recompute
            cached = plan.sides[e] = (stamp, known_sides(nav, A, B, C)[0])
        eliminated = cached[1]
        if all(x in eliminated for x in missing):
            continue  # no landmark to try across AB
        for i, x in enumerate(nav.circumcenter(A, B, C)):  # read only as far as needed
            if best is not None and i >= best[0]:
                break
            if x in missing and x not in eliminated:
                best = (i, (A, B, C), x)
                break
    return None if best is None else (best[1], best[2])


def _beyond(
    nav: Navigator, plan: WalkState, A: str, B: str, what: object, at_c: Reading
) -> Triangle:
    """A slide's verdict that the candidate lies across ``AB``
    (:meth:`~distorder.robot.strategies.navigate.Navigator.cross`): the robot stands at the
    center of circle(ABX) (``what``), ``X`` across, where the descent of Fact 5 goes on."""
    assert isinstance(what, tuple)
    plan.interior += 1
    (X,) = set(what) - {A, B}
    return descend(nav, A, B, X, at_c)  # Fact 5 from circle(ABX)


def probe_side(nav: Navigator, plan: WalkState, A: str, B: str, C: str, M: str) -> Triangle | None:
    """The side test of :func:`probe`'s landmark ``M`` across the deferred edge ``AB`` of
    ``ABC``: the triangle across ``AB`` if ``M`` is on the far side (Fact 5), else None,
    with ``M`` (and what the test proves with it) on ``C``'s side for the next probe.

    With ``plan.slides`` and exact readings, what memory says with the midpoint of ``AB``
    (:func:`known_sides`, Fact 11), else the slide of Fact 13 from there where its premise
    holds (:meth:`~distorder.robot.strategies.navigate.Navigator.cross`, with its step (5):
    on ``C``'s side it ends near the midpoint): near ``AB``, where the center of
    circle(ABM) is far out when ``M`` is nearly collinear with ``A`` and ``B``; else at that
    center (Fact 3)."""
    at_c = nav.circumcenter(A, B, C)
    if plan.slides and plan.midpoints and nav.farthest_start:  # (exact readings)
        rank = nav.midpoint(A, B)
        eliminated, far = known_sides(nav, A, B, C)  # with the midpoint's (Fact 11)
        if far is not None:
            plan.interior += 1
            return descend(nav, A, B, far, at_c)  # Fact 5
        e = edge(A, B)
        if M in eliminated:  # (what probe read was older: a slide's verdict since)
            plan.sides[e] = (plan.side_stamp(nav, A, B), eliminated)
            return None
        more = plan.watch(nav, rank, A, B, M, eliminated)
        # (swaps: on C's side the slide may end at a pair's tie near M, see (5))
        got = nav.cross(A, B, C, M, at_c, more, eliminated, swaps=True)
        if got is not None:
            far_side, what = got
            if far_side:
                return _beyond(nav, plan, A, B, what, at_c)
            # M on C's side (Navigator.same_side), with all inside the circle where the
            # slide ended (Fact 4)
            eliminated = known_sides(nav, A, B, C)[0]
            if what is not None:
                assert isinstance(what, Inside)
                eliminated.update(what)
            plan.sides[e] = (plan.side_stamp(nav, A, B), eliminated)
            return None
    if not nav.circumcenter(A, B, M).closer(C, A):  # Fact 3: M across AB
        plan.interior += 1
        return descend(nav, A, B, M, at_c)  # Fact 5
    return None


def first_triangle(nav: Navigator) -> Triangle:
    """Facts 1 and 5: go to the landmark nearest the robot, take its nearest neighbour, and
    descend from the empty circle on their diameter: with a robot that can rest at the
    midpoint, by a slide from there to the first circle a landmark joins on the side of the
    third nearest (:meth:`~distorder.robot.strategies.navigate.Navigator.open_side`), else
    from the circle through the third nearest.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> first_triangle(nav), nav.robot.counters.navigations
    (('A', 'B', 'D'), 1)
    """
    A = nav.sense().first
    nav.robot.toward(A, track=(A,))  # the others need not be watched on the way
    _, B, D = nav.sense().head(3)  # Fact 1: AB is a Delaunay edge
    opened = nav.open_side(A, B, D)  # from its midpoint, by a slide (if it can rest there)
    if opened is not None:
        (D,) = set(opened) - {A, B}
    return descend(nav, A, B, D)


def longer_first(
    nav: Navigator, plan: WalkState, e: tuple[str, str, str], pending: list[tuple[str, str, str]]
) -> tuple[str, str, str]:
    """In convex mode for good (:attr:`WalkState.convex`), of the edge ``e`` just taken from
    ``pending`` and the next, two edges of one known triangle at a vertex ``V`` (found
    together), the longer: the other is put back to wait (a planning rule, which decides
    nothing). In convex position the walk goes along a strip of triangles, each with a
    short hull edge and a long chord to the next; crossed first, the chord finds the next
    triangle, and the hull edge, behind the frontier then (:meth:`WalkState.behind`), waits
    for Fact 10 untried, where tried first it was a trip from the medial axis out to the
    hull and back (convex n = 100, seed 1: 48 hull edges so tried cost 2,392 of a path of
    3,676). Which is longer is read by
    :meth:`~distorder.robot.strategies.navigate.Navigator.nearer_to`, a short motion from
    the triangle's center and back; with the robot elsewhere, ``e`` is taken.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot(), farthest_start=True)
    >>> plan = WalkState()  # not in convex mode: the edge taken is the one crossed
    >>> longer_first(nav, plan, ("A", "B", "D"), [("A", "D", "B")])
    ('A', 'B', 'D')
    """
    if not pending or not plan.for_good():
        return e
    A, B, C = e
    X, Y, Z = pending[-1]
    if {X, Y, Z} != {A, B, C} or plan.crossed(X, Y):
        return e
    (V,) = {A, B} & {X, Y}
    P, Q = ({A, B} - {V}).pop(), ({X, Y} - {V}).pop()
    if nav.nearer_to(V, P, Q) != P:
        return e  # VP is the longer (or the robot is not at the center: as it was)
    pending[-1] = e
    return X, Y, Z


def walk(
    nav: Navigator,
    plan: WalkState,
    pending: list[tuple[str, str, str]],
    corners: frozenset[Triangle] = frozenset(),
) -> set[Triangle]:
    """Complete the Delaunay triangulation of the landmarks ``nav`` sees, from the triangles
    in ``plan`` and the edges ``pending`` (``(A, B, C)``: edge ``AB`` of known triangle
    ``ABC``, still to cross); edges with one known triangle that are not pending are known
    hull edges. Returns all the triangles. See the module docstring for the order of work;
    it rests on Facts 3-11 and 13.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> nav = Navigator(World(default_landmarks()).robot())
    >>> plan = WalkState()
    >>> triangles = walk(nav, plan, plan.add(first_triangle(nav)))
    >>> len(triangles), nav.robot.counters.navigations
    (15, 27)
    """

    def found(t: Triangle | None) -> None:
        if t is not None:
            pending.extend(plan.add(t))
            plan.closing = nav.exact and len(plan.fan) == len(nav.labels)

    # A test asked again with nothing learned and no move since it was last asked would be
    # asked forever: with exact readings that never happens (Facts 3-5, 10); inexact stops
    # can contradict what memory says (a noisy sensor's repeated navigation reads afresh)
    asked: dict[object, tuple[int, int]] = {}

    def again(test: object, what: str) -> None:
        stamp = (len(plan.triangles), nav.robot.counters.runs)
        if asked.get(test) == stamp:
            raise ContradictionError(f"{what}: the readings contradict each other")
        asked[test] = stamp

    while True:
        if pending:
            A, B, C = pending.pop()
            if plan.crossed(A, B):
                continue
            A, B, C = longer_first(nav, plan, (A, B, C), pending)  # (its choice is uncrossed)
            t = across(nav, A, B, C, plan, defer=True)
            if t is DEFERRED:
                plan.defer(A, B, C)
            else:
                if t is not None and t not in plan.triangles:
                    plan.came_from[t] = triple(A, B, C)
                found(t)
            continue
        if not plan.deferred:
            return plan.triangles
        missing = len(plan.fan) < len(nav.labels)  # Fact 10's premise fails: probe instead
        settled = (
            None if missing else certify_hull(nav, plan.triangles, corners, plan.slides, plan)
        )  # Fact 10
        if settled is True:
            return plan.triangles
        if settled is not None:
            if settled in plan.triangles:  # Fact 10 finds a triangle across a boundary edge
                again(settled, f"the hull certificate found {','.join(settled)} again")
            found(settled)
            continue
        target = probe(nav, plan) if missing else None
        if target is not None:
            (A, B, C), M = target
            again((edge(A, B), M), f"the side test of {M} across edge {A},{B} is asked again")
            found(probe_side(nav, plan, A, B, C, M))
            continue
        # every landmark placed, the boundary several cycles (Fact 10's premise fails):
        # the missing triangles inside a hole have their vertices on it (or on what lies
        # inside it): an edge of a hole is crossed among those
        holes = set() if missing or not nav.extreme else hole_vertices(plan.rim, nav.extreme)
        t = across(nav, *plan.resume(holes), plan, resumed=True, among=holes or None)
        assert t is not DEFERRED  # only defer=True defers
        found(t)


def learn_walk(
    robot: Robot,
    *,
    progress: Progress | None = None,
    objective: Objective = "path",
    exact: bool = True,
) -> LearnResult:
    """Learn the Delaunay triangulation by walking across triangle edges.

    A navigation is one circumcenter reached for the first time (Algorithm 5); the count is
    linear in ``n``: under two per Delaunay triangle on uniform sets and under three in
    convex position. See the module docstring for the facts this rests on (Facts 1-13) and
    for ``objective`` (``"path"`` or ``"navigations"``, :data:`OBJECTIVES`); the result's
    ``extra["objective"]`` says which was used. ``exact=False`` (the noisy sensor's guard,
    :func:`~distorder.robot.strategies.noisy.learn_noisy`, passes it) plans as the walk did
    before it planned for path length: no midpoint visit before a crossing, the ascent at
    once for a resumed edge, the ``"navigations"`` objective, and neither Fact 12 nor the
    robot's "not moved" (they rest on exact readings and exact stops). Measured with
    ``benchmarks/bench_noise.py --quick --only walk --sigmas 1,4 --seeds 10``: edge F1
    0.969 and 0.883 at 1 and 4 dB, against 0.962 and 0.785 with the path planning.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> res = learn_walk(World(default_landmarks()).robot())
    >>> len(res.triangles), res.counters["navigations"] < 220
    (15, True)
    """
    if len(robot.labels) < 3:
        raise ValueError("need at least 3 landmarks")
    plan = WalkState(objective, slides=True)  # refuses an unknown objective before moving
    if not exact:
        plan = WalkState.inexact()
        objective = plan.objective
    nav = Navigator(robot, progress, exact=exact, farthest_start=exact)
    triangles = walk(nav, plan, plan.add(first_triangle(nav)))
    # the readings at the midpoints it visited serve later tasks (the Gabriel graph)
    return LearnResult.build(
        "walk",
        robot.labels,
        triangles,
        robot,
        nav.memory,
        midpoints=nav.midpoints,
        objective=objective,
    )
