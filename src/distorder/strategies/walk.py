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
terminates by Theorem 1, or part of one.

Fact 8 (memory). Circumcenter readings and midpoint readings (angle types) already measured
are reused, never re-measured (:class:`~distorder.strategies.navigate.Navigator`).

Before any new navigation for an edge, every circle through its endpoints already in memory
is used (free side tests); candidates are then tried as :func:`across` says. Pending edges
are taken last-found-first, which keeps the robot near where it just was.
"""

from __future__ import annotations

from ..robot import Robot
from ..sensor import Reading
from .navigate import Navigator
from .result import LearnResult, Triangle


def _tri(a: str, b: str, c: str) -> Triangle:
    x, y, z = sorted((a, b, c))
    return x, y, z


def descend(nav: Navigator, A: str, B: str, D: str, near: Reading | None = None) -> Triangle:
    """Fact 5: from circle(ABD), step to circle(ABX) for an ``X`` inside, until the circle
    is empty. Returns the Delaunay triangle on ``AB`` on ``D``'s side.

    Any ``X`` inside works; the one to hope for is the neighbour itself, whose circle is the
    last of the pencil through ``A`` and ``B`` to open on that side. ``near`` is the reading
    at the center of the empty circle(ABC) on the other side: the landmark inside that comes
    first there lies just outside circle(ABC), as the neighbour does. Without it, the
    landmark nearest to the current center is taken.
    """
    while True:
        inside = nav.inside(A, B, D)
        if not inside:
            return _tri(A, B, D)
        D = min(inside, key=near.position) if near is not None else inside[0]


class WalkMemory:
    """What the walk has learned about hull edges so far (used to plan, never to decide).

    ``far_at[v]``: the landmarks whose circle through a certified hull edge at ``v`` held
    all others (the last circle of its ascent), most recent first. Neighbouring hull edges
    have neighbouring such landmarks, so they are the first to try for the next one.
    ``hull`` and ``interior`` count the edges settled each way: where hull edges are
    common (points in convex position), a failed first candidate already suggests one.
    """

    def __init__(self) -> None:
        self.far_at: dict[str, list[str]] = {}
        self.hull = 0
        self.interior = 0

    def nearest_tries(self) -> int:
        """Candidates tried nearest-first before an edge is treated as a likely hull edge."""
        settled = self.hull + self.interior
        return 1 if settled >= 10 and self.hull > 0.25 * settled else 3

    def certified(self, A: str, B: str, far: str | None) -> None:
        self.hull += 1
        if far is not None:
            for v in (A, B):
                self.far_at.setdefault(v, []).insert(0, far)
                del self.far_at[v][4:]


DEFER = ("", "", "")
"""What :func:`across` returns, when asked to, instead of starting an ascent blind."""


def across(
    nav: Navigator,
    A: str,
    B: str,
    C: str,
    plan: WalkMemory | None = None,
    defer: bool = False,
    resumed: bool = False,
) -> Triangle | None:
    """The Delaunay triangle on the far side of edge ``AB`` of Delaunay triangle ``ABC``, or
    None when ``AB`` is a hull edge (Facts 3-6).

    Order of work: first, every remembered circle through ``A`` and ``B`` (free side tests);
    then a few candidates nearest to the center of ``ABC`` (on the far side, the nearest is
    most often the neighbour itself; see :meth:`WalkMemory.nearest_tries`); then, suspecting
    a hull edge, an ascent through ever larger circles through ``A`` and ``B``: the far
    landmark of a hull edge already certified at ``A`` or ``B``, else the landmark farthest
    from the last center.
    """
    plan = plan if plan is not None else WalkMemory()
    at_c = nav.circumcenter(A, B, C)
    eliminated = {A, B, C}
    for Z in nav.circles_through(A, B):  # what is known costs nothing
        if Z in eliminated:
            continue
        if nav.circumcenter(A, B, Z).closer(C, A):  # Fact 3: Z on C's side
            eliminated.add(Z)
            eliminated.update(nav.inside(A, B, Z))  # Fact 4
        else:
            plan.interior += 1
            return descend(nav, A, B, Z, at_c)  # Fact 5
    nearest = plan.nearest_tries() if defer or not resumed else 0
    r = at_c
    tried = 0
    last = None
    while True:
        ascent = tried >= nearest
        remaining = [x for x in (r if ascent else at_c).order if x not in eliminated]
        if not remaining:
            plan.certified(A, B, last)
            return None  # Fact 6: every landmark is on C's side
        if not ascent:
            D = remaining[0]
        else:
            known = [x for v in (A, B) for x in plan.far_at.get(v, [])[:2] if x not in eliminated]
            if not known and defer and tried == nearest == 1:  # hull edges are common here
                return DEFER  # a hull edge next to a certified one is cheaper: come back later
            D = known[0] if known else remaining[-1]
        tried += 1
        last = D
        r = nav.circumcenter(A, B, D)
        if not r.closer(C, A):
            plan.interior += 1
            return descend(nav, A, B, D, at_c)  # Fact 3: D on the far side; Fact 5
        eliminated.add(D)  # Fact 3: C inside circle(ABD), D is on C's side
        eliminated.update(nav.inside(A, B, D))  # Fact 4


def first_triangle(nav: Navigator) -> Triangle:
    """Facts 1 and 5: go to the landmark nearest the robot, take its nearest neighbour, and
    descend from the empty circle on their diameter."""
    robot = nav.robot
    A = robot.sense().first
    robot.toward(A)
    at_a = robot.sense()
    B = at_a.order[1]  # Fact 1: AB is a Delaunay edge
    return descend(nav, A, B, at_a.order[2])


def learn_walk(robot: Robot, *, progress: object = None) -> LearnResult:
    """Learn the Delaunay triangulation by walking across triangle edges.

    A navigation is one circumcenter reached for the first time (Algorithm 5); the count is
    linear in ``n`` (about three per Delaunay triangle on uniform sets). See the module
    docstring for the facts this rests on.

    Examples
    --------
    >>> from distorder.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> res = learn_walk(World(default_landmarks()).robot())
    >>> len(res.triangles), res.counters["navigations"] < 220
    (15, True)
    """
    if len(robot.labels) < 3:
        raise ValueError("need at least 3 landmarks")
    nav = Navigator(robot, progress)
    t0 = first_triangle(nav)
    triangles = {t0}
    sides: dict[tuple[str, str], int] = {}  # edge -> triangles known on it (at most 2)
    pending: list[tuple[str, str, str]] = []

    def add(t: Triangle) -> None:
        a, b, c = t
        for x, y, z in ((a, b, c), (a, c, b), (b, c, a)):
            sides[(x, y)] = sides.get((x, y), 0) + 1
            if sides[(x, y)] == 1:
                pending.append((x, y, z))

    add(t0)
    plan = WalkMemory()
    deferred: list[tuple[str, str, str]] = []
    while pending or deferred:
        if pending:
            A, B, C = pending.pop()
            defer = True
        else:  # only suspected hull edges are left: first those next to a certified one
            k = next(
                (
                    i
                    for i, e in enumerate(deferred)
                    if plan.far_at.get(e[0]) or plan.far_at.get(e[1])
                ),
                -1,
            )
            A, B, C = deferred.pop(k)
            defer = False  # its nearest candidates were tried before it was deferred
        if sides[(A, B)] >= 2:
            continue
        t = across(nav, A, B, C, plan, defer, resumed=not defer)
        if t == DEFER:
            deferred.append((A, B, C))
        elif t is not None and t not in triangles:
            triangles.add(t)
            add(t)
    return LearnResult.build("walk", robot.labels, triangles, robot, nav.memory)
