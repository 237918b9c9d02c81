"""The ``distorder`` command line.

Every command checks what it is asked before any work: the landmarks (validated exactly),
every output path (its folder exists, it is not a folder, its suffix is one distorder
writes, ffmpeg is there for ``.mp4``), ``--delta`` against the landmarks' extent, and the
strategy's size limit. The command line names no strategy: it asks the registry
(:mod:`distorder.robot.strategies`) what each one offers.

Exit status: 0 when the run ends and its result matches the exact ground truth (with a
noisy sensor: when it ends, its result a guess scored by F1); 1 when it ends but the result
differs from the truth (or a patrol check fails); 2 for bad input or
usage, with one line on stderr naming the problem, before any work; 3 when the run cannot
finish (its budget of sensor events is spent, or the polling engine's robot, misled by
stale readings, gets stuck or would move away forever), one line; 130 when interrupted.
Anything else is a bug in distorder and ends in a traceback, to be reported.

Examples
--------
>>> main(["validate", "sample:european-capitals"])
sample:european-capitals: 49 landmarks in general position
0
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import difflib
import functools
import json
import math
import os
import re
import secrets
import sys
import tempfile
import typing
import warnings
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, TextIO

import numpy as np

from . import __version__
from ._words import many
from .learning import attach
from .progress import progress
from .robot import (
    BudgetError,
    ContradictionError,
    DegenerateError,
    Equidistant,
    MotionError,
    Robot,
)
from .robot.strategies import DEFAULT, STRATEGIES, LearnResult, StrategyInfo, info
from .robot.strategies.drive import drive_patrol
from .robot.strategies.graphs import (
    ROUTING_RULES,
    LandmarkReadings,
    gabriel_graph,
    nearest_neighbour_graph,
    relative_neighbourhood_graph,
    route,
)
from .robot.strategies.noisy import check_votes, learn_noisy
from .robot.strategies.result import edges_of
from .robot.strategies.smallest import smallest_patrol
from .study.cli import Terminated, add_study_commands, integer
from .study.spec import StudyError
from .world import World
from .world.bounds import BOUNDS, BoundTooLarge
from .world.drive import check_laps
from .world.engine.base import Budget
from .world.graphs import (
    GraphCheck,
    check_graph,
    route_metrics,
    true_gabriel_graph,
    true_nearest_neighbour_graph,
    true_rng,
)
from .world.landmark_files import DECIMAL, NONFINITE
from .world.landmark_files import number as coordinate
from .world.landmarks import (
    LAYOUTS,
    MAX_COORDINATE,
    MAX_GENERATED,
    SAMPLES,
    LandmarkError,
    Landmarks,
    check_count,
    default_landmarks,
    generate,
    label_key,
    load,
)
from .world.sensors import Sensor, make_sensor, sensor_words
from .world.verify import (
    Verification,
    circumcenters,
    path_lower_bound,
    true_hull,
    true_triangles,
    verify_patrol,
)
from .world.world import DEFAULT_STEP, DELTA_MAX, DELTA_MIN, step_problem

if TYPE_CHECKING:  # the pictures are imported when drawn (matplotlib is slow to load)
    from .viz.animate import Patrol

__all__ = ["EXIT_RUN_FAILED", "EXIT_USAGE", "UsageError", "build_parser", "main"]

EXIT_USAGE = 2
EXIT_RUN_FAILED = 3

PICTURES = (".png", ".svg", ".pdf", ".jpg", ".jpeg")
"""What ``--plot`` and ``demo --out`` write: the format follows the suffix."""
MAX_ANIMATION_DPI = 300
"""The finest ``--dpi`` of a GIF or MP4: each of its frames is drawn at it (at 1200 a frame
is 12,769 x 9,300 pixels and takes 15 s; 200 of them, most of an hour)."""
VIEWERS = (".html", ".htm")
ANIMATIONS = (".gif", ".mp4", *VIEWERS)
LANDMARK_FILES = (".csv", ".json")
JSON_FILES = (".json",)

FRAMES = 200
"""The most frames of a GIF or MP4 animation, unless ``--frames`` says otherwise."""

MAX_LAPS = 1000
"""The most laps of a patrol driven (each is a navigation per edge of its cycle)."""

NOTICE_SECONDS = 10.0
"""A run expected to take longer than this says so before it starts."""

LANDMARKS_HELP = (
    "CSV (x,y[,label]) or JSON landmark file, - for standard input, or sample:NAME with NAME "
    "one of " + ", ".join(SAMPLES)
)


class UsageError(Exception):
    """A problem with what the user asked for (exit code 2)."""


class _Once(argparse._StoreAction):
    """An option's value, refused when the option is given again with another value
    (argparse kept the last: ``--protect l4 --protect l9`` protected l9 alone)."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        given: dict[str, tuple[str, Any]] = namespace.__dict__.setdefault(GIVEN, {})
        if self.dest in given and given[self.dest][1] != values:
            first = given[self.dest][0]
            raise argparse.ArgumentError(
                None,
                f"{self.option_strings[-1]} given twice ({first!r}, then {_written(values)!r}): "
                "give it once",
            )
        given[self.dest] = (_written(values), values)
        super().__call__(parser, namespace, values, option_string)


GIVEN = "_options_given"
"""Where :class:`_Once` keeps the options given so far (dropped from the parsed namespace)."""


def _written(value: Any) -> str:
    """An option's value as the command line wrote it (a list of --graphs joined again)."""
    return ",".join(map(str, value)) if isinstance(value, list) else str(value)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see '{self.prog} --help')")

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        """An option that takes a value is given once (:class:`_Once`)."""
        optional = bool(args) and str(args[0]).startswith("-")
        if optional and kwargs.get("action", "store") == "store" and kwargs.get("nargs") is None:
            kwargs["action"] = _Once
        return super().add_argument(*args, **kwargs)

    def _check_value(self, action: argparse.Action, value: Any) -> None:
        """A choice not among the choices, with the one it may have meant (``--strategy
        Walk``: walk; choices are matched as written, as ``--graphs`` matches its names)."""
        choices = action.choices
        if choices is not None and isinstance(value, str) and value not in choices:
            hint = _did_you_mean(value, [str(c) for c in choices])
            if hint:
                raise argparse.ArgumentError(action, f"invalid choice: {value!r}{hint}")
        super()._check_value(action, value)


def _did_you_mean(text: str, choices: Sequence[str]) -> str:
    """``' (did you mean walk?)'`` for a near miss of one of ``choices`` (the same letters
    in another case first, then the closest spelling), else ``''``.

    Examples
    --------
    >>> _did_you_mean("NN", ["nn", "gabriel"]), _did_you_mean("gabrel", ["nn", "gabriel"])
    (' (did you mean nn?)', ' (did you mean gabriel?)')
    >>> _did_you_mean("zz", ["nn", "gabriel"])
    ''
    """
    near = [c for c in choices if c.lower() == text.lower()]
    near = near or difflib.get_close_matches(text, choices, n=1)
    return f" (did you mean {near[0]}?)" if near else ""


def _kinds(suffixes: Sequence[str]) -> str:
    """``'.png, .svg or .pdf'``."""
    return ", ".join(suffixes[:-1]) + " or " + suffixes[-1] if len(suffixes) > 1 else suffixes[0]


def _duration(seconds: float) -> str:
    """Roughly how long, in words: ``'about 11 minutes'``."""
    for unit, size in (("day", 86400), ("hour", 3600), ("minute", 60)):
        if seconds >= 1.5 * size:
            return f"about {seconds / size:,.0f} {unit}s"
    return f"about {max(1, round(seconds))} s"


# -- checks before any work -----------------------------------------------------------------------
def _names(labels: Iterable[str]) -> str:
    """Labels for a line of output: separated by spaces, or by commas where one has a space
    (``Rome, San Marino`` is two capitals, ``Rome San Marino`` could be three); a label with
    a comma or a quote in double quotes, as ``--protect`` and CSV read it back.

    Examples
    --------
    >>> _names(["l1", "l2"]), _names(["Rome", "San Marino"]), _names(["a", "d,e"])
    ('l1 l2', 'Rome, San Marino', 'a, "d,e"')
    """
    labels = [
        f'"{x.replace(chr(34), chr(34) * 2)}"' if re.search(r'[,"]', x) else x for x in labels
    ]
    return (", " if any(re.search(r"[\s,]", x) for x in labels) else " ").join(labels)


def _label_list(text: str) -> list[str]:
    """The labels of a comma-separated option (``--protect``), read as one CSV row: a label
    with a comma is written in double quotes (``--protect '"d,e",a'``).

    Examples
    --------
    >>> _label_list('l4, l9'), _label_list('"d,e",a'), _label_list('l4,,l9')
    (['l4', 'l9'], ['d,e', 'a'], ['l4', '', 'l9'])
    """
    (row,) = list(csv.reader([text], skipinitialspace=True)) or [[]]
    return [label_key(p) for p in row]


def _check_overwrite(args: argparse.Namespace, outputs: Mapping[str, Sequence[str]]) -> None:
    """Refuse an output that would replace the landmark file read (two outputs cannot be
    one file: each option takes its own suffixes)."""
    source = getattr(args, "landmarks", None)
    if not (isinstance(source, str) and source != "-" and Path(source).is_file()):
        return  # ("-": standard input, read; as an output, standard output)
    for option in outputs:
        path = getattr(args, option.lstrip("-"))
        if path not in (None, "-") and Path(path).exists() and Path(path).samefile(source):
            raise UsageError(f"{option} {path}: is the landmark file read; write elsewhere")


def _check_output(path: str | None, allowed: Sequence[str], option: str) -> None:
    """Refuse (:class:`UsageError`) an output path that cannot be written as asked: a folder,
    a suffix not in ``allowed``, a folder that does not exist or is not writable, or an
    ``.mp4`` without ffmpeg. Nothing is written."""
    if path is None:
        return
    if not path.strip():  # Path("") is ".", the current folder
        raise UsageError(f"{option} {path!r}: the name is empty; name a {_kinds(allowed)} file")
    p = Path(path)
    if p.is_dir():
        raise UsageError(
            f"{option} {path}: is a folder; name a file in it, such as {p / ('out' + allowed[0])}"
        )
    if p.suffix.lower() not in allowed:
        got = f"a {p.suffix} file" if p.suffix else "a file without a suffix"
        raise UsageError(f"{option} {path}: cannot write {got}; name a {_kinds(allowed)} file")
    _check_folder(p.parent, path, option)
    if p.exists() and not os.access(p, os.W_OK):
        raise UsageError(f"{option} {path}: permission denied; write elsewhere")
    if p.suffix.lower() == ".mp4":
        from .viz.animate import FFMPEG_HINT, ffmpeg_executable

        if ffmpeg_executable() is None:
            raise UsageError(
                f"{option} {path}: MP4 needs ffmpeg: {FFMPEG_HINT}; or write a .gif or .html"
            )


def _check_folder(folder: Path, path: str, option: str) -> None:
    """Refuse (:class:`UsageError`) writing into ``folder`` for ``option path``: it does not
    exist (nothing creates it: a typo would leave a tree of folders), is a file, or does not
    take new files."""
    if not folder.is_dir():
        why = (
            "is a file, not a folder; write"
            if folder.exists()
            else "does not exist: create it, or write"
        )
        raise UsageError(f"{option} {path}: {folder} {why} elsewhere")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {path}: permission denied; write elsewhere")
    try:  # os.access trusts permission bits; a file system may still refuse (read-only, /proc)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        raise UsageError(
            f"{option} {path}: {folder} does not take new files ({e.strerror}); write elsewhere"
        ) from None


def _check_output_folder(path: str | None, option: str) -> None:
    """Refuse an output folder (``report --png``) that cannot be written as asked: a file,
    a folder whose own folder does not exist (the command makes the folder named, as
    ``mkdir`` does, and no more), or one not writable."""
    if path is None:
        return
    if not path.strip():  # Path("") is ".": the current folder, unasked
        raise UsageError(f"{option} {path!r}: the name is empty; name a folder")
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise UsageError(f"{option} {path}: is a file; name a folder")
    _check_folder(p if p.is_dir() else p.parent, path, option)


def _check_delta(world: World, args: argparse.Namespace) -> None:
    """Refuse a polling step the run could not finish with, or that says nothing."""
    if getattr(args, "engine", "exact") != "polling":
        return
    delta = args.delta if args.delta is not None else world.default_delta
    given = f"--delta {delta}" if args.delta is not None else f"the default --delta {delta:.3g}"
    problem = step_problem(world, delta, _start_point(args, world), given, "--delta")
    if problem is not None:
        raise UsageError(problem)


def _check_reach(world: World, args: argparse.Namespace) -> None:
    """Say before a polling run that it will likely spend its budget: a Delaunay
    circumcenter (every strategy reaches them all) lies farther from the landmarks than a
    run's event budget lets the polling robot slide, one event about every step (the budget
    scales with the step: the same travel at every ``--delta``, :class:`Budget`)."""
    if getattr(args, "engine", "exact") != "polling" or getattr(args, "quiet", False):
        return
    L = world.landmarks
    truth = true_triangles(L)
    with np.errstate(all="ignore"):
        centers = circumcenters(L, truth)
    lo, hi = L.xy.min(axis=0), L.xy.max(axis=0)
    beyond = np.hypot(*np.maximum(0.0, np.maximum(lo - centers, centers - hi)).T)
    reach = Budget.BASE * world.default_delta
    if not len(beyond) or not beyond.max() > reach:
        return
    far = truth[int(np.nanargmax(beyond))]
    print(
        f"distorder: the circumcenter of {_names(list(far))} lies {beyond.max():.3g} beyond the "
        f"landmarks, farther than a polling run's budget lets it slide ({reach:.3g}, one "
        "event a step at the default --delta or finer): the run will likely stop with a spent "
        "budget (exit 3); the exact engine reaches it",
        file=sys.stderr,
    )


def _check_size(strategy: StrategyInfo, n: int, args: argparse.Namespace) -> None:
    """Refuse a strategy above its size limit without ``--force``; say how long a long run
    will take before it starts."""
    if strategy.navigations is None:
        return
    navs = many(strategy.navigations(n), "navigation")
    cost = f"{strategy.cost.format(n=n)} = {navs}" if strategy.cost else navs
    seconds = strategy.expected_seconds(n)
    took = f", {_duration(seconds)}" if seconds is not None else ""
    makes = f"--strategy {strategy.name} on {many(n, 'landmark')} makes {cost}{took}"
    other = info(DEFAULT)
    if strategy.force_above is not None and n > strategy.force_above and not args.force:
        instead = f"use --strategy {other.name}, or " if other is not strategy else ""
        raise UsageError(f"{makes}; {instead}add --force to run it anyway")
    if seconds is not None and seconds > NOTICE_SECONDS and not args.quiet:
        instead = f"; --strategy {other.name} makes {other.cost}" if other is not strategy else ""
        print(f"distorder: {makes}{instead}", file=sys.stderr)


def _strategy(world: World, args: argparse.Namespace, *, patrols: bool = False) -> StrategyInfo:
    """The chosen strategy, after every check of the run it is about to make (the start, the
    polling step, the size of the set)."""
    strategy = info(args.strategy)
    if patrols and strategy.patrol is None:
        able = [s.name for s in STRATEGIES.values() if s.patrol is not None]
        raise UsageError(
            f"--strategy {strategy.name} cannot patrol; use --strategy {' or '.join(able)}"
        )
    objective = getattr(args, "objective", None)
    if objective is not None and objective not in strategy.objectives:
        able = [s.name for s in STRATEGIES.values() if objective in s.objectives]
        raise UsageError(
            f"--objective {objective}: --strategy {strategy.name} has no choice of objective; "
            f"use --strategy {' or '.join(able)}"
        )
    _start(getattr(args, "start", None), world)
    _check_delta(world, args)
    _check_reach(world, args)
    _check_size(strategy, len(world.landmarks), args)
    return strategy


def _load(args: argparse.Namespace) -> Landmarks:
    """The command's landmark file, validated (its progress shown unless ``--quiet``)."""
    return load(args.landmarks, quiet=getattr(args, "quiet", False))


def _start_point(args: argparse.Namespace, world: World) -> tuple[float, float]:
    """Where the robot started, as a point (for the path's lower bound)."""
    start = _start(getattr(args, "start", None), world)
    if start is None:
        return world.default_start
    return world.landmarks[start] if isinstance(start, str) else start


def _start(text: str | None, world: World) -> tuple[float, float] | str | None:
    """``--start``: a landmark's whole label first (it may hold a comma, or spell a point),
    else ``X,Y``."""
    if text is None:
        return None
    label = label_key(text)
    if label in world.landmarks.labels:
        return label
    parts = text.split(",")
    if len(parts) == 2:
        try:  # decimals as a landmark file's (1_0 and 1e-400 were read as 10 and 0)
            x, y = (coordinate(part, f"--start {text!r}") for part in parts)
        except LandmarkError as e:
            hint = "; expected X,Y or a landmark label" if str(e).endswith("number") else ""
            raise UsageError(f"{e}{hint}") from None
        if max(abs(x), abs(y)) > MAX_COORDINATE:  # as the landmarks' (a path overflows)
            raise UsageError(f"--start {text!r}: coordinates are at most {MAX_COORDINATE:g}")
        return x, y
    what = "expected X,Y or a landmark label" if "," in text else "no such landmark"
    raise UsageError(f"--start {text!r}: {what}")


# -- running ------------------------------------------------------------------------------------
def _learn_with_robot(
    world: World, args: argparse.Namespace, strategy: StrategyInfo
) -> tuple[LearnResult, Robot, LearnResult]:
    """Run the strategy; returns the result with the world's facts attached, the robot,
    and the result as the strategy returned it (what a later strategy may be given)."""
    # a long run's trajectory is big: kept only for an animation or laps to check
    keep = bool(getattr(args, "animate", None)) or bool(getattr(args, "laps", 0))
    robot = world.robot(
        start=_start(getattr(args, "start", None), world),
        engine=args.engine,
        delta=args.delta,
        keep_trajectory=keep,
    )
    n = len(world.landmarks)
    total = strategy.navigations(n) if strategy.navigations is not None else None
    bar = progress(total, "navigations", quiet=args.quiet)
    objective = getattr(args, "objective", None)
    function = strategy.function
    if objective is not None:
        function = functools.partial(function, objective=objective)
    try:
        if world.sensor.noisy:
            votes = getattr(args, "votes", None)
            more = {} if votes is None else {"votes": votes}
            own = learn_noisy(robot, function, strategy.name, progress=bar, **more)
        else:
            own = function(robot, progress=bar)
    finally:
        bar.close()
    return attach(world, robot, own), robot, own


def _finite(doc: Any) -> Any:
    """``doc`` with every number beyond the float range (a path of 1e398 sums to ``inf``)
    written as ``null``: JSON has no infinity (``Infinity`` is refused by strict parsers).

    Examples
    --------
    >>> _finite({"stats": {"path_length": float("inf"), "navigations": 3}, "x": [1.5]})
    {'stats': {'path_length': None, 'navigations': 3}, 'x': [1.5]}
    """
    if isinstance(doc, float):
        return doc if math.isfinite(doc) else None
    if isinstance(doc, dict):
        return {k: _finite(v) for k, v in doc.items()}
    if isinstance(doc, list | tuple):
        return [_finite(v) for v in doc]
    return doc


def _write_json(path: str, doc: dict[str, Any], width: int = 0) -> None:
    """``doc`` as JSON to ``path``, said in a line as the pictures are (``json: PATH``, the
    name right-aligned in ``width``: learn's summary), or to standard output for ``-``
    (where :func:`main` keeps it for the JSON alone: the summary goes to standard error)."""
    text = json.dumps(_finite(doc), indent=1, allow_nan=False) + "\n"
    if path == "-":
        (_STDOUT or sys.stdout).write(text)
        return
    try:
        Path(path).write_text(text)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror}") from None
    print(f"{'json':>{width}}: {path}")


_STDOUT: Any = None
"""Standard output while :func:`main` sends what it prints to standard error (``--json -``)."""


def _triangle_count(k: int, n: int) -> str:
    """``k`` learned triangles of ``n`` landmarks, with a note where no triangulation has as
    many: one of ``n`` points with ``h`` on the hull has ``2n - 2 - h <= 2n - 5`` triangles.

    Examples
    --------
    >>> _triangle_count(48, 30), _triangle_count(4000, 1500)
    ('48', '4,000  (more than the 2,995 any triangulation of 1,500 landmarks has: they overlap)')
    """
    most = 2 * n - 5
    if k <= most:
        return f"{k:,}"
    return (
        f"{k:,}  (more than the {most:,} any triangulation of {many(n, 'landmark')} has: "
        "they overlap)"
    )


def _differences(ver: Verification | GraphCheck, shown: int = 3) -> str:
    """The triangles (or edges) missing and extra, counted, the first ``shown`` of each
    named (all of them are in ``--json``).

    Examples
    --------
    >>> from distorder.world.verify import Verification
    >>> extra = [list("abd"), list("bcd"), list("acd"), list("abe")]
    >>> _differences(Verification(False, [list("abc")], extra, False, 0, "exact"))
    'missing 1 triangle (a b c), extra 4 triangles (a b d; b c d; a c d; and 1 more; all in --json)'
    """

    def listed(ts: Sequence[Sequence[str]]) -> str:
        names = [" ".join(t) for t in ts[:shown]]
        more = len(ts) - shown
        return "; ".join(names + ([f"and {more:,} more; all in --json"] if more > 0 else []))

    noun = "edge" if isinstance(ver, GraphCheck) else "triangle"  # (a picture counts edges)
    parts = [
        f"{what} {many(len(ts), noun)} ({listed(ts)})"
        for what, ts in (("missing", ver.missing), ("extra", ver.extra))
        if ts
    ]
    return ", ".join(parts) or "the hull"


COUNTS = {
    "exact": {
        "primitives": "straight TOWARD/AWAY motions",
        "sensor events": "tracked bisectors crossed",
        "slides": "motions along a bisector, Proposition 1",
        "glances": "orders read as a motion begins, without moving",
    },
    "polling": {
        "primitives": "changes of primitive between polls, mostly zig-zags across bisectors",
        "sensor events": "changes of reading seen at polls, one poll every --delta of travel",
    },
}
"""What the summary's counts count, on each engine."""


def _summary(
    landmarks: Landmarks,
    result: LearnResult,
    out: TextIO,
    engine: str,
    start: tuple[float, float] | None = None,
) -> None:
    c = result.counters
    assert result.path_length is not None  # the world attaches it (learn)
    ver: Verification = result.verification
    verdict = (
        "matches the exact Delaunay triangulation"
        if ver.matches_qhull
        else f"DIFFERS from the exact Delaunay triangulation: {_differences(ver)}"
    )
    notes = COUNTS.get(engine, {})

    def count(name: str, key: str) -> tuple[str, str]:
        return name, f"{c[key]:,}" + (f"  ({notes[name]})" if name in notes else "")

    rows = [
        ("landmarks", f"{len(landmarks):,}"),
        ("strategy", result.strategy)
        if "objective" not in result.extra
        else ("strategy", f"{result.strategy} (objective: {result.extra['objective']})"),
        ("triangles", _triangle_count(len(result.triangles), len(landmarks))),
        ("edges", f"{len(result.edges):,}"),
        (
            "hull",
            (_names(result.hull) or f"({_no_hull(result)})")
            + ("" if ver.hull_matches else "  (DIFFERS from the true hull)"),
        ),
        count("navigations", "navigations"),
        count("primitives", "primitives"),
        count("sensor events", "sensor_events"),
        count("slides", "slides"),
        count("glances", "glances"),
        ("path length", _length(result.path_length) + _bound(landmarks, result, ver, start)),
        ("wall time", f"{result.wall_time:.2f} s"),
        ("verification", verdict),
    ]
    scores = result.extra.get("scores")
    if scores is not None and result.extra.get("sensor", {}).get("model", "exact") != "exact":
        votes = result.extra.get("votes")
        tail = "" if votes is None else f"; {many(votes, 'vote')} at each point"
        rows.append(("sensor", sensor_words(result.extra["sensor"]) + tail))
        for name, key in (("edge F1", "edges"), ("triangle F1", "triangles")):
            sc = scores[key]
            rows.append(
                (
                    name,
                    f"{sc['f1']:.3f} (precision {sc['precision']:.3f}, recall {sc['recall']:.3f})",
                )
            )
        rows.append(("hull F1", f"{scores['hull']['f1']:.3f}"))
        unsettled = result.extra.get("unsettled", [])
        rows.append(("unsettled", " ".join(f"{a}-{b}" for a, b, _ in unsettled) or "none"))
        if result.extra.get("stop_reason"):
            rows.append(("stopped", str(result.extra["stop_reason"])))
    elif not ver.matches_qhull and engine == "polling":
        rows.append(
            (
                "hint",
                "the polling robot moves in straight legs of --delta (its stops refined "
                "to about --delta/512), and a nearly cocircular quadruple can mislead "
                "it: a smaller --delta, or the exact engine",
            )
        )
    for k, v in rows:
        print(f"{k:>14}: {v}", file=out)


def _no_hull(result: LearnResult) -> str:
    """Why ``result`` has no hull (Algorithm 8 reads it from triangles that tile a disk).

    Examples
    --------
    >>> from distorder.robot.strategies.result import LearnResult
    >>> closed = [("a", "b", "c"), ("a", "b", "d"), ("a", "c", "d"), ("b", "c", "d")]
    >>> _no_hull(LearnResult("walk", list("abcd"), closed, [], [], {}, extra={"hull_error": "x"}))
    'the 4 triangles learned do not tile a disk (x)'
    """
    if not result.triangles:
        return "no triangles learned"
    why = result.extra.get("hull_error")
    tile = f"the {many(len(result.triangles), 'triangle')} learned do not tile a disk"
    return tile + (f" ({why})" if why else "")


def _bound(
    landmarks: Landmarks,
    result: LearnResult,
    ver: Verification,
    start: tuple[float, float] | None = None,
) -> str:
    """' (circumcenter MST B, ratio R; the walk's own lower bound from its start B2, ratio
    R2)': the MST over the true Delaunay circumcenters (the learned triangles when
    verification found them equal to the truth), the common yardstick, and the bound proved
    for the strategy (:mod:`distorder.world.bounds`) where it has one, each computed on its
    own (one that floats cannot give leaves the other) and, where it is not given, the
    reason said. The paper's bound costs about a tenth of its run (C(n, 3) circumcenters
    for C(n, 3) navigations) and is computed up to
    :data:`~distorder.world.bounds.PAPER_TRIPLES_MAX` triples."""

    truth = result.triangles if ver.matches_qhull else true_triangles(landmarks)
    path = float(result.path_length or 0.0)
    parts = []
    lb = _float_bound(lambda: path_lower_bound(landmarks, truth))
    if isinstance(lb, str):
        parts.append(f"no circumcenter MST: {lb}")
    elif lb > 0:  # the yardstick every strategy is compared by, which counts no start
        parts.append(f"circumcenter MST {_length(lb)}, ratio {_times(path / lb)}")
    own = BOUNDS.get(result.strategy)
    if own is not None:  # the bound proved for this strategy, from where it started
        b = _float_bound(lambda: own(landmarks, start))
        name = f"the {result.strategy}'s own lower bound"
        if isinstance(b, str):
            parts.append(f"{name}: {b}")
        elif b > 0:
            parts.append(f"{name} from its start {_length(b)}, ratio {_times(path / b)}")
    return f"  ({'; '.join(parts)})" if parts else ""


def _float_bound(bound: typing.Callable[[], float]) -> float | str:
    """A float yardstick, or why there is none: where floats overflow (a circumcenter of a
    sliver beyond 1e308), or the bound refuses its size."""
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            value = bound()
    except FloatingPointError:
        return "beyond what floats hold at this scale"
    except BoundTooLarge as e:  # (paper_lower_bound above PAPER_TRIPLES_MAX triples)
        return f"not computed ({e})"
    return value if math.isfinite(value) else "beyond what floats hold at this scale"


def _length(x: float) -> str:
    """A length for the summary: six significant digits (every digit of the integer part
    where it has more), with thousands separators; an exponent only outside 1e-3 to 1e15.

    Examples
    --------
    >>> _length(1590890.4), _length(109.92917), _length(3.162278), _length(1.4e300)
    ('1,590,890', '109.929', '3.16228', '1.4e+300')
    """
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    if not 1e-3 <= abs(x) < 1e15:
        return f"{x:.6g}"
    decimals = max(0, 5 - math.floor(math.log10(abs(x))))
    text = f"{x:,.{decimals}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def _times(ratio: float) -> str:
    """A ratio for the summary: one decimal, or three digits where it is huge.

    Examples
    --------
    >>> _times(9.44), _times(93816.64), _times(3.8e297)
    ('9.4', '93,816.6', '3.8e+297')
    """
    return f"{ratio:,.1f}" if ratio < 1e6 else f"{ratio:.3g}"


def _save(ax: Any, path: str, dpi: float | None) -> None:
    """Write a picture at ``dpi`` (``--dpi``; ``None``: at least 800 px on the long side),
    or one line naming why it cannot be written."""
    from .viz import save

    try:
        save(ax.figure, path, dpi=dpi)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror}") from None


def _plot_result(
    path: str,
    L: Landmarks,
    result: LearnResult,
    dpi: float | None = None,
    hull: bool = False,
    **options: Any,
) -> None:
    """The result's picture (:func:`~distorder.viz.plot_result`) with a title saying what
    was learned: the triangles, or with ``hull`` the hull read from them (Algorithm 8)."""
    from .viz import new_axes, plot_result

    ax = new_axes()
    plot_result(L, result, ax, **options)
    ver, scores = result.verification, result.extra.get("scores")
    if ver is not None and not ver.matches_qhull and scores is not None:  # a noisy run's guess
        f1 = scores["edges"]["f1"]
        learned = f"{many(len(result.triangles), 'triangle')} learned (edge F1 {f1:.3f})"
    else:
        learned = many(len(result.triangles), "Delaunay triangle")
    if hull:
        learned = f"convex hull of {many(len(result.hull), 'landmark')} from {learned}"
    ax.set_title(
        f"{result.strategy}: {learned}, {many(result.counters['navigations'], 'navigation')}",
        fontsize=10,
    )
    _save(ax, path, dpi)


def _patrol(
    L: Landmarks,
    strategy: StrategyInfo,
    own: LearnResult,
    robot: Robot,
    protect: list[str],
    ver: Verification,
) -> tuple[list[str], list[str], dict[str, object]] | None:
    """Algorithm 9 the strategy's way from its own result (what the robot side may be
    given: nothing the world attached), checked; ``None`` (and a line on stdout) when the
    verification ``ver`` found the learned triangulation wrong, for a patrol set computed
    from it would be wrong too."""
    if not (ver.matches_qhull and ver.hull_matches):
        print(
            f"the learned triangulation DIFFERS from the exact one ({_differences(ver)}): "
            "no patrol set computed"
        )
        return None
    assert strategy.patrol is not None  # checked by _strategy(patrols=True)
    W, cycle = strategy.patrol(robot, own, protect)
    return W, cycle, verify_patrol(L, protect, W)


def _protect(text: str, L: Landmarks) -> list[str]:
    """The labels of ``--protect``: known, and none on the convex hull of all landmarks; a
    whole label first (it may hold a comma), else a comma-separated list."""
    whole = label_key(text)
    if not whole:
        raise UsageError("--protect: name at least one landmark")
    protect = [whole] if whole in L.labels else list(dict.fromkeys(_label_list(text)))
    if not all(protect):  # as --graphs: an item left out is a typo, not nothing
        raise UsageError(
            f"--protect {text!r} has an empty item: name landmarks separated by single commas"
        )
    unknown = [p for p in protect if p not in L.labels]
    if unknown:
        kind = "landmark" if len(unknown) == 1 else "landmarks"
        raise UsageError(f"--protect: unknown {kind} {_names(unknown)}")
    on_hull = sorted(set(protect).intersection(true_hull(L)))
    if on_hull:
        are = "is" if len(on_hull) == 1 else "are"
        raise UsageError(
            f"--protect: {', '.join(on_hull)} {are} on the convex hull of all landmarks, where "
            "no patrol can go around; name landmarks inside the hull"
        )
    return protect


# -- commands -----------------------------------------------------------------------------------
def cmd_learn(args: argparse.Namespace) -> int:
    L = _load(args)
    world = World(L, check=False, sensor=args.sensor_model)
    strategy = _strategy(world, args)
    result, robot, _ = _learn_with_robot(world, args, strategy)
    ver = result.verification
    _summary(L, result, sys.stdout, args.engine, _start_point(args, world))
    doc = result.to_dict()
    if "objective" in result.extra:  # what the strategy's planning favoured (walk)
        doc["objective"] = result.extra["objective"]
    doc["sensor"] = world.sensor.params()
    if "votes" in result.extra:  # the readings that voted at each point (noisy sensors)
        doc["votes"] = result.extra["votes"]
    doc["engine"] = world.engine(robot)
    if doc["verification"] is not None:
        scores = result.extra["scores"]
        for name, key in (
            ("edges", "edges"),
            ("triangles", "triangles"),
            ("hull_vertices", "hull"),
        ):
            doc["verification"][name] = {k: scores[key][k] for k in ("precision", "recall", "f1")}
        doc["verification"]["edges"]["confidence"] = result.extra.get("edge_confidence")
        doc["verification"]["edges"]["unsettled"] = result.extra.get("unsettled", [])
    graphs_ok, graphs = True, dict[str, list[tuple[str, str]]]()
    if args.graphs:
        graphs_ok, graphs = _graphs(L, result, robot, args.graphs, doc)
    if args.json:
        _write_json(args.json, doc, width=14)
    _pictures(args, world, robot, result, graphs=graphs or None)
    return 0 if (ver.matches_qhull or world.sensor.noisy) and graphs_ok else 1


def _pictures(
    args: argparse.Namespace,
    world: World,
    robot: Robot,
    result: LearnResult,
    patrol: Patrol | None = None,
    width: int = 14,
    **options: Any,
) -> None:
    """``--plot`` (the result, with ``options`` such as a patrol set) and ``--animate``
    (with ``patrol``, a :class:`~distorder.viz.animate.Patrol`, drawn over it), each said
    in a line whose name is right-aligned in ``width`` (learn's summary; 0: patrol's)."""
    if args.plot:
        _plot_result(args.plot, world.landmarks, result, args.dpi, **options)
        print(f"{'plot':>{width}}: {args.plot}")
    if args.animate:
        from .viz import animate

        frames = animate(
            world,
            world.record(robot),
            args.animate,
            budget=args.frames or FRAMES,
            quiet=args.quiet,
            result=result,
            dpi=int(args.dpi or 100),
            patrol=patrol,
        )
        print(f"{'animation':>{width}}: {args.animate} ({many(frames, 'frame')})")


GRAPHS = ("nn", "gabriel", "rng")
"""The graphs ``learn --graphs`` offers (:mod:`distorder.robot.strategies.graphs`)."""


def _graphs(
    L: Landmarks, result: LearnResult, robot: Robot, names: list[str], doc: dict[str, Any]
) -> tuple[bool, dict[str, list[tuple[str, str]]]]:
    """Learn the proximity graphs ``names`` with the robot after the triangulation, check
    each on the world side, print a line each and add them to the JSON ``doc``. Returns
    whether all match the truth, and the graphs learned (for the picture)."""
    before = robot.counters.navigations
    at = LandmarkReadings(robot)
    true_edges = edges_of(true_triangles(L))  # the candidates of GG and RNG
    learned: dict[str, list[tuple[str, str]]] = {}
    truth: dict[str, list[tuple[str, str]]] = {}
    for name in names:
        if name == "nn":
            learned[name] = nearest_neighbour_graph(at)
            truth[name] = true_nearest_neighbour_graph(L)
        elif name == "gabriel":
            # the midpoints the strategy remembers cost nothing
            learned[name] = gabriel_graph(robot, result.edges, result.extra.get("midpoints"))[0]
            truth[name] = true_gabriel_graph(L, true_edges)
        else:
            learned[name] = relative_neighbourhood_graph(at, result.edges)
            truth[name] = true_rng(L, true_edges)
    checks = {name: check_graph(learned[name], truth[name]) for name in names}
    spent = robot.counters.navigations - before
    for name in names:
        c = checks[name]
        verdict = "matches the truth" if c.matches else f"DIFFERS: {_differences(c)}"
        print(f"{name + ' graph':>14}: {many(len(learned[name]), 'edge')}, {verdict}")
    print(f"{'graphs cost':>14}: {many(spent, 'navigation')} more")
    doc["graphs"] = {name: [list(e) for e in learned[name]] for name in names}
    doc["graphs_verification"] = {name: checks[name].as_dict() for name in names}
    doc["stats"]["graph_navigations"] = spent
    return all(c.matches for c in checks.values()), learned


def _lap_points(world: World, robot: Robot) -> Any:
    """The recorded points of the laps driven (the record's "lap k: u,v" navigations)."""
    rec = world.record(robot)
    idx = sorted(
        {i for name, s, e in rec.navigations if name.startswith("lap ") for i in range(s, e + 1)}
    )
    return world.trajectory_points(rec)[idx] if idx else None


def _plot_patrol(
    path: str,
    world: World,
    robot: Robot,
    result: LearnResult,
    protect: list[str],
    W: list[str],
    cycle: list[str],
    doc: dict[str, Any],
    dpi: float | None,
) -> None:
    from .viz import new_axes
    from .viz.tasks import plot_patrol

    ax = new_axes()
    greedy = (doc["greedy_W"], doc["greedy_cycle"]) if "greedy_W" in doc else None
    laps = _lap_points(world, robot) if world.record(robot).trajectory else None
    plot_patrol(world.landmarks, result.edges, protect, W, cycle, ax, greedy=greedy, laps=laps)
    _save(ax, path, dpi)
    print(f"plot: {path}")


def cmd_route(args: argparse.Namespace) -> int:
    L = _load(args)
    for option, lab in (("--from", args.source), ("--to", args.target)):
        if lab not in L.labels:
            raise UsageError(f"{option} {lab!r}: no such landmark")
    if args.source == args.target:
        raise UsageError(
            f"--from {args.source!r} --to {args.target!r}: the same landmark; a route joins "
            "two landmarks"
        )
    world = World(L, check=False)
    strategy = _strategy(world, args)
    result, robot, _ = _learn_with_robot(world, args, strategy)
    ver = result.verification
    if not ver.matches_qhull:
        print(
            f"the learned triangulation DIFFERS from the exact one ({_differences(ver)}): "
            "no route planned"
        )
        return 1
    before = robot.counters.navigations
    path = route(robot, result.edges, args.source, args.target, rule=args.rule)
    m = route_metrics(L, path, edges_of(true_triangles(L)))
    print(f"route ({args.rule}, {many(len(path) - 1, 'hop')}): {_names(path)}")
    print(
        f"length {_length(m['length'])}: {m['length'] / m['straight']:.3f} times the straight "
        f"line ({_length(m['straight'])}), {m['length'] / m['shortest_in_graph']:.3f} times "
        f"the shortest route in the Delaunay graph ({_length(m['shortest_in_graph'])})"
    )
    print(f"navigations: {before:,} to learn, {robot.counters.navigations - before:,} to route")
    if args.plot:
        from .viz import new_axes
        from .viz.tasks import plot_route

        ax = new_axes()
        plot_route(L, result.edges, path, ax, rule=args.rule)
        _save(ax, args.plot, args.dpi)
        print(f"plot: {args.plot}")
    if args.json:
        _write_json(
            args.json,
            {
                "route": path,
                "rule": args.rule,
                **m,
                "stats": {
                    "navigations": before,
                    "route_navigations": robot.counters.navigations - before,
                },
            },
        )
    return 0


def cmd_preimages(args: argparse.Namespace) -> int:
    L = _load(args)
    if len(L) > 25:
        raise UsageError(
            f"{many(len(L), 'landmark')} have {many(len(L) * (len(L) - 1) // 2, 'bisector')}; "
            "the preimage map is drawn for at most 25"
        )
    from .viz import new_axes, plot_preimages, preimage_faces
    from .viz.preimages import drawable

    try:
        L, note = drawable(L)
    except ValueError as e:
        raise UsageError(f"{args.landmarks}: {e}") from None
    ax = new_axes()
    plot_preimages(L, ax)
    title = f"preimages of the distance-ordering sensor ({len(L)} landmarks)"
    ax.set_title(title if note is None else f"{title}\n{note}", fontsize=10)
    _save(ax, args.plot, args.dpi)
    print(f"{many(len(preimage_faces(L)), 'preimage face')} in view; wrote {args.plot}")
    return 0


def cmd_hull(args: argparse.Namespace) -> int:
    L = _load(args)
    world = World(L, check=False)
    result = _learn_with_robot(world, args, _strategy(world, args))[0]
    ver = result.verification
    if args.plot:  # the hull over the triangles it was read from
        _plot_result(args.plot, L, result, args.dpi, hull=True)
    print(_names(result.hull) or f"no hull: {_no_hull(result)}")
    spent = many(result.counters["navigations"], "navigation")
    print(
        f"{many(len(result.hull), 'hull landmark')}, {spent}; "
        + ("matches the true hull" if ver.hull_matches else "DIFFERS from the true hull"),
        file=sys.stdout,
    )
    if args.json:
        _write_json(
            args.json,
            {
                "hull": result.hull,
                **({} if result.hull else {"hull_error": _no_hull(result)}),
                "matches_qhull": ver.hull_matches,
                "stats": result.to_dict()["stats"],
            },
        )
    if args.plot:
        print(f"plot: {args.plot}")
    return 0 if ver.hull_matches else 1


def cmd_patrol(args: argparse.Namespace) -> int:
    L = _load(args)
    protect = _protect(args.protect, L)
    world = World(L, check=False)
    strategy = _strategy(world, args, patrols=True)
    result, robot, own = _learn_with_robot(world, args, strategy)
    learned = robot.counters.navigations
    done = _patrol(L, strategy, own, robot, protect, result.verification)
    if done is None:
        return 1
    W, cycle, check = done
    doc: dict[str, Any] = {"protect": protect}
    ok = bool(check["valid"] and check["minimal"])
    if args.smallest:
        greedy, greedy_cycle = W, cycle
        W, cycle = smallest_patrol(robot, protect, memory=own.memory, edges=result.edges)
        if len(greedy) == len(W):  # the greedy W is a smallest one too, and grew from M
            W, cycle = greedy, greedy_cycle
        check = verify_patrol(L, protect, W)
        ok = bool(check["valid"]) and len(W) <= len(greedy)
        doc["greedy_W"] = greedy
        doc["greedy_cycle"] = greedy_cycle
    print(f"protect: {_names(protect)}")
    print(f"W ({len(W)}{', smallest' if args.smallest else ''}): {_names(W)}")
    if args.smallest:
        print(f"greedy W ({len(doc['greedy_W'])}, Algorithm 9): {_names(doc['greedy_W'])}")
    print(f"patrol cycle: {_names(cycle)}")
    if args.smallest:
        print("valid and smallest" if ok else f"CHECK FAILED: {check}")
    else:
        print("valid and minimal" if ok else f"CHECK FAILED: {check}")
    patrolled = robot.counters.navigations
    if args.laps:
        drive_patrol(robot, cycle, args.laps)
        laps = check_laps(world, robot, cycle, args.laps, protect)
        ok = ok and laps.inside
        verdict = (
            "every protected landmark strictly inside every lap"
            if laps.inside
            else f"LOOP CHECK FAILED: {'; '.join(laps.failures)}"
        )
        print(f"drove {many(laps.laps, 'lap')} of {_length(laps.lap_length)}: {verdict}")
        doc.update(laps=laps.laps, lap_length=laps.lap_length, laps_check=laps.as_dict())
    stats = {
        "navigations": learned,
        "patrol_navigations": patrolled - learned,
        "lap_navigations": robot.counters.navigations - patrolled,
        "path_length": world.path_length(robot),
    }
    print(
        f"navigations: {stats['navigations']:,} to learn, {stats['patrol_navigations']:,} more "
        f"to find W, {stats['lap_navigations']:,} to drive"
    )
    if args.plot:
        _plot_patrol(args.plot, world, robot, result, protect, W, cycle, doc, args.dpi)
        args.plot = None  # drawn: _pictures only animates
    patrol = None
    if args.animate:  # W drawn over the animation from the navigation that found it
        from .viz.animate import Patrol

        patrol = Patrol(W, cycle, protect, patrolled)
    _pictures(args, world, robot, result, patrol=patrol, width=0)
    if args.json:
        doc.update(W=W, cycle=cycle, check=check, stats=stats)
        _write_json(args.json, doc)
    return 0 if ok else 1


SEED_BITS = 32
"""``random`` without ``--seed`` draws a seed of this many bits (ten digits at most, to
type back), says it, and so the set can be made again."""


def cmd_random(args: argparse.Namespace) -> int:
    check_count(args.n)  # before any work
    drawn = args.seed is None
    seed = secrets.randbits(SEED_BITS) if drawn else args.seed
    L = generate(args.n, seed=seed, layout=args.layout, quiet=False)
    again = f"; --seed {seed} makes it again" if drawn else ""
    if args.out and args.out != "-":
        made = {"layout": args.layout, "seed": seed}  # (the JSON file keeps how it was made)
        try:
            L.save(args.out, generated=made)
        except OSError as e:
            raise UsageError(f"cannot write {args.out}: {e.strerror}") from None
        which = "drawn seed" if drawn else "seed"
        print(
            f"wrote {many(len(L), 'landmark')} ({args.layout}, {which} {seed}) to {args.out}"
            + again
        )
    else:
        sys.stdout.write(L.to_csv())
        if drawn:  # standard output is the set: the seed on standard error
            print(f"distorder: the seed drawn was {seed}{again}", file=sys.stderr)
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    L = _load(args)
    name = "<stdin>" if args.landmarks == "-" else args.landmarks
    print(f"{name}: {many(len(L), 'landmark')} in general position")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    L = default_landmarks()
    world = World(L)
    strategy = _strategy(world, args, patrols=True)
    out = sys.stdout
    print(
        f"distorder demo: {many(len(L), 'landmark')} {' '.join(L.labels)} "
        "(positions hidden from the robot)",
        file=out,
    )
    robot = world.robot(engine=args.engine, delta=args.delta)
    print(f"{'start':<26} {robot.sense()}", file=out)
    steps: list[tuple[str, Any]] = [
        ("TOWARD(E)", lambda: robot.toward("E")),
        ("TOWARD(K) until K = E", lambda: robot.toward("K", until=Equidistant("E", "K"))),
        ("AWAY(E) until H is first", lambda: robot.away("E", until=lambda rd: rd.first == "H")),
    ]
    for name, act in steps:
        before = robot.counters.sensor_events
        act()
        print(
            f"{name:<26} {robot.sense()}   "
            f"({many(robot.counters.sensor_events - before, 'sensor event')})",
            file=out,
        )
    print("", file=out)
    result, robot, own = _learn_with_robot(world, args, strategy)
    _summary(L, result, out, args.engine, _start_point(args, world))
    protect = ["K"]
    done = _patrol(L, strategy, own, robot, protect, result.verification)
    if done is None:
        return 1
    W, cycle, check = done
    _plot_result(args.out, L, result, args.dpi, patrol=W, protect=protect)
    print(
        f"{'patrol':>14}: protect {_names(protect)} with W = {_names(W)}, "
        f"cycle {_names(cycle)}"
        f" ({'valid, minimal' if check['valid'] and check['minimal'] else 'CHECK FAILED'})",
        file=out,
    )
    print(f"{'picture':>14}: {Path(args.out).resolve()}", file=out)
    return 0 if result.verification.matches_qhull and check["valid"] else 1


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command; each option's help says what it does and its default."""
    p = _Parser(
        prog="distorder",
        description="A robot that senses only the order of distances "
        "to landmarks learns their Delaunay triangulation (Katsev & LaValle, IROS 2011).",
        epilog="exit status: 0 done and verified (with a noisy --sensor: done, scored by "
        "F1); 1 done, but the result differs from the exact truth; 2 bad input or usage "
        "(one line, before any work); 3 the run could not finish (budget spent, or the "
        "polling robot stuck). Run 'distorder COMMAND --help' for a command's options.",
    )
    p.add_argument("--version", action="version", version=f"distorder {__version__}")
    sub = p.add_subparsers(
        dest="command", parser_class=_Parser, title="commands", metavar="COMMAND"
    )
    strategies = "; ".join(f"{s.name}: {s.description}" for s in STRATEGIES.values())
    forced = ", ".join(
        f"{s.name} above {s.force_above:,} landmarks"
        for s in STRATEGIES.values()
        if s.force_above is not None
    )

    def engine_opts(sp: argparse.ArgumentParser, noisy: bool = False) -> None:
        sp.add_argument(
            "--engine",
            choices=("exact", "polling"),
            default=None,
            help="how motion is simulated: exact (event to event, in rational arithmetic) or "
            "polling (the sensor read every --delta of travel, Section II-B) "
            + ("(default: exact; polling for a noisy --sensor)" if noisy else "(default: exact)"),
        )
        sp.add_argument(
            "--delta",
            type=_real,
            default=None,
            help="the polling engine's travel between readings; refused without --engine "
            f"polling, and outside {DELTA_MIN:g} to {DELTA_MAX:g} of the landmarks' extent, "
            f"their width plus height (default: {DEFAULT_STEP:g} of the extent)",
        )
        sp.add_argument(
            "--quiet",
            action="store_true",
            help="no progress bar and no notice (of a long run before it starts, of columns "
            "of the landmark file not read) (the bar shows only on a terminal anyway)",
        )
        sp.add_argument(
            "--strategy",
            choices=list(STRATEGIES),
            default=DEFAULT,
            help=f"how the robot explores (default: {DEFAULT}). {strategies}",
        )
        sp.add_argument(
            "--objective",
            choices=sorted({o for s in STRATEGIES.values() for o in s.objectives}),
            default=None,
            help="what the strategy's planning favours where the two conflict: path or "
            "navigations (default: the strategy's own, path for walk, navigations with a "
            "noisy --sensor; with navigations the walk tests each edge it suspects on the "
            "hull at once, where path waits for one certificate of the whole hull, which is "
            "shorter and saves navigations too)",
        )
        sp.add_argument(
            "--force",
            action="store_true",
            help=f"run even where a strategy refuses a large set ({forced or 'none does'})",
        )

    def learn_opts(sp: argparse.ArgumentParser, noisy: bool = False) -> None:
        sp.add_argument("landmarks", help=LANDMARKS_HELP)
        sp.add_argument(
            "--start",
            help="where the robot starts: X,Y or a landmark's label; a whole label is read "
            "first, so a label with a comma (or one that spells X,Y) names its landmark "
            "(default: below and left of the landmarks)",
        )
        sp.add_argument(
            "--json",
            metavar="OUT.json",
            help="also write the result as JSON; - writes it to standard output, the summary "
            "to standard error (default: none)",
        )
        engine_opts(sp, noisy)

    def sensor_opts(sp: argparse.ArgumentParser) -> None:
        g = sp.add_argument_group("sensor (the ideal order, or a radio robot's noisy one)")
        g.add_argument(
            "--sensor",
            choices=("exact", "rssi", "flip"),
            default="exact",
            help="exact: the ideal order; rssi: signal strength with log-distance path loss "
            "and noise; flip: adjacent pairs swapped with probability --p (default: exact)",
        )
        g.add_argument(
            "--sigma",
            type=_real,
            default=None,
            help="rssi noise sigma, dB, at every poll (default: 0)",
        )
        g.add_argument(
            "--gamma", type=_real, default=None, help="rssi path-loss exponent gamma (default: 2.5)"
        )
        g.add_argument(
            "--offset-sigma",
            type=_real,
            default=None,
            help="rssi static transmit offsets sigma_P, dB (default: 0)",
        )
        g.add_argument(
            "--p",
            type=_real,
            default=None,
            help="flip sensor: probability of each adjacent swap (default: 0.05)",
        )
        g.add_argument(
            "--polls",
            type=integer,
            default=None,
            help="polls per reading, ordered by their median (rssi) or mean rank (flip); while "
            "moving, the same over the last POLLS readings (default: 1, unfiltered)",
        )
        g.add_argument(
            "--shadowing",
            type=_shadowing,
            default=None,
            metavar="SIGMA,DC",
            help="rssi static shadowing: sigma_S dB, correlated over DC world units "
            "(default: none)",
        )
        g.add_argument(
            "--tie-db",
            type=_real,
            default=None,
            help="readings closer than this are a tie: dB (rssi) or mean ranks (flip) (default: 0)",
        )
        g.add_argument(
            "--hysteresis",
            type=_real,
            default=None,
            help="the margin past which a stop's labels count as switched, in the same units "
            "(default: rssi, one standard deviation of the filtered noise; flip, 0)",
        )
        g.add_argument(
            "--window",
            type=integer,
            default=None,
            help="readings in the moving window while moving (default: --polls when there "
            "is noise to filter, else 1)",
        )
        g.add_argument(
            "--seed", type=_seed, default=None, help="the seed of the sensor's noise (default: 0)"
        )
        g.add_argument(
            "--votes",
            type=integer,
            default=None,
            help="noisy sensors: fresh readings that vote at each circumcenter and midpoint "
            "(default: 5)",
        )

    pictures = _kinds(PICTURES[:4])

    def dpi_opt(sp: argparse.ArgumentParser) -> None:
        animated = any("--animate" in a.option_strings for a in sp._actions)
        frames = f", a .gif or .mp4 --animate at most {MAX_ANIMATION_DPI}" if animated else ""
        sp.add_argument(
            "--dpi",
            type=_real,
            default=None,
            help=f"pixels per inch of the pictures written, 10 to 1200{frames} "
            "(default: at least 800 px on the long side)",
        )

    sp = sub.add_parser("learn", help="learn the Delaunay triangulation (and check it)")
    learn_opts(sp, noisy=True)
    sensor_opts(sp)
    sp.add_argument(
        "--plot",
        metavar="OUT",
        help=f"draw the learned triangulation and hull: {pictures} (default: none)",
    )
    sp.add_argument(
        "--animate",
        metavar="OUT",
        help="animate the run: .gif, .mp4 (needs ffmpeg) or .html viewer (default: none)",
    )
    sp.add_argument(
        "--frames",
        type=integer,
        default=None,
        help="at most this many frames of a .gif or .mp4 --animate, 2 to 5,000 (default: "
        f"{FRAMES}; the .html viewer keeps up to 5,000)",
    )
    sp.add_argument(
        "--graphs",
        type=_graph_list,
        default=[],
        metavar="LIST",
        help="also learn these proximity graphs, comma-separated: "
        f"{', '.join(GRAPHS)} (nearest neighbour, Gabriel, relative neighbourhood); the "
        "minimum spanning tree is not decidable from the sensor (docs/graphs.md) "
        "(default: none)",
    )
    dpi_opt(sp)
    sp.set_defaults(
        func=cmd_learn, outputs={"--json": JSON_FILES, "--plot": PICTURES, "--animate": ANIMATIONS}
    )
    sp = sub.add_parser("preimages", help="draw the sensor's preimages (the paper's Fig. 2)")
    sp.add_argument("landmarks", help=LANDMARKS_HELP + " (at most 25 landmarks)")
    sp.add_argument("--plot", metavar="OUT", required=True, help=f"the picture: {pictures}")
    dpi_opt(sp)
    sp.set_defaults(func=cmd_preimages, outputs={"--plot": PICTURES})
    sp = sub.add_parser("hull", help="learn the convex hull (Algorithm 8)")
    learn_opts(sp)
    sp.add_argument(
        "--plot",
        metavar="OUT",
        help=f"draw the hull over the learned triangulation: {pictures} (default: none)",
    )
    dpi_opt(sp)
    sp.set_defaults(func=cmd_hull, outputs={"--json": JSON_FILES, "--plot": PICTURES})
    sp = sub.add_parser("patrol", help="a minimal patrol set around --protect (Algorithm 9)")
    learn_opts(sp)
    sp.add_argument(
        "--protect",
        required=True,
        help="comma-separated labels of landmarks inside the convex hull to patrol around; "
        "a whole label is read first, so one label with a comma names its landmark, and in "
        "a list such a label is written in double quotes ('\"d,e\",a')",
    )
    sp.add_argument(
        "--smallest",
        action="store_true",
        help="a smallest W (a shortest cycle of side tests), with Algorithm 9's greedy W "
        "beside it (default: Algorithm 9's minimal W)",
    )
    sp.add_argument(
        "--laps",
        type=integer,
        default=0,
        help="then drive this many laps of hull(W) with TOWARD, checked on the world side "
        "(default: 0, none)",
    )
    sp.add_argument(
        "--plot",
        metavar="OUT",
        help=f"draw W and its cycle (and the greedy W, the laps): {pictures} (default: none)",
    )
    sp.add_argument(
        "--animate",
        metavar="OUT",
        help="animate the run, W from the navigation that finds it, M, and the laps: .gif, "
        ".mp4, or .html (default: none)",
    )
    sp.add_argument(
        "--frames",
        type=integer,
        default=None,
        help="at most this many frames of a .gif or .mp4 --animate, 2 to 5,000 (default: "
        f"{FRAMES})",
    )
    dpi_opt(sp)
    sp.set_defaults(
        func=cmd_patrol,
        outputs={"--json": JSON_FILES, "--plot": PICTURES, "--animate": ANIMATIONS},
    )
    sp = sub.add_parser(
        "route", help="learn, then drive from one landmark to another along learned edges"
    )
    learn_opts(sp)
    sp.add_argument(
        "--from", dest="source", type=label_key, required=True, help="the landmark to start at"
    )
    sp.add_argument(
        "--to",
        dest="target",
        type=label_key,
        required=True,
        help="the landmark to reach, another than --from (a route to itself is refused)",
    )
    sp.add_argument(
        "--rule",
        choices=ROUTING_RULES,
        default="greedy",
        help="greedy: the neighbour nearest the target; short: the nearest neighbour that is "
        "closer to the target (default: greedy)",
    )
    sp.add_argument(
        "--plot", metavar="OUT", help=f"draw the route on the map: {pictures} (default: none)"
    )
    dpi_opt(sp)
    sp.set_defaults(func=cmd_route, outputs={"--json": JSON_FILES, "--plot": PICTURES})
    sp = sub.add_parser("random", help="generate random landmarks in general position")
    sp.add_argument("n", type=integer, help=f"how many landmarks, 3 to {MAX_GENERATED:,}")
    sp.add_argument(
        "--seed",
        type=_seed,
        default=None,
        help="seed of the random generator: the same seed, the same set (default: a new "
        "seed each time, said on output and kept in a .json --out, to make the set again)",
    )
    sp.add_argument(
        "--layout",
        choices=LAYOUTS,
        default="uniform",
        help="uniform in a 100 x 100 square, clustered around a few centres, near a circle, "
        "or on a convex curve far from a circle (the last two in convex position) "
        "(default: uniform)",
    )
    sp.add_argument(
        "-o",
        "--out",
        metavar="OUT",
        help="the file to write: .csv or .json, or - for CSV on standard output (default: -)",
    )
    sp.set_defaults(func=cmd_random, outputs={"--out": LANDMARK_FILES})
    sp = sub.add_parser("validate", help="check a landmark file for general position")
    sp.add_argument("landmarks", help=LANDMARKS_HELP)
    sp.set_defaults(func=cmd_validate)
    sp = sub.add_parser("demo", help="the robot at work on the built-in landmarks")
    engine_opts(sp)
    sp.add_argument(
        "-o",
        "--out",
        metavar="OUT",
        default="distorder-demo.png",
        help=f"where to draw the result: {pictures} (default: distorder-demo.png)",
    )
    dpi_opt(sp)
    sp.set_defaults(func=cmd_demo, outputs={"--out": PICTURES})
    add_study_commands(sub)
    for name, lines in EXAMPLES.items():  # each command's help ends with what to type
        sp = sub.choices[name]
        sp.formatter_class = argparse.RawDescriptionHelpFormatter
        sp.epilog = "examples:\n" + "\n".join(f"  {line}" for line in lines)
    return p


EXAMPLES = {
    "learn": [
        "distorder random 30 --seed 1 --out landmarks.csv",
        "distorder learn landmarks.csv --json result.json        # walk, verified",
        "distorder learn landmarks.csv --strategy paper          # Algorithm 7",
        "distorder learn landmarks.csv --plot result.png --animate run.html",
        "distorder learn few.csv --engine polling --delta 0.05   # sensor polled every δ",
        "distorder learn few.csv --sensor rssi --sigma 2         # a noisy radio sensor",
        "distorder random 30 | distorder learn - --json - | jq .stats",
    ],
    "preimages": ["distorder preimages few.csv --plot preimages.png   # at most 25 landmarks"],
    "hull": [
        "distorder hull landmarks.csv",
        "distorder hull sample:european-capitals --plot hull.png",
    ],
    "patrol": [
        "distorder patrol landmarks.csv --protect l4              # by walking",
        "distorder patrol landmarks.csv --protect l4,l9 --strategy paper",
        "distorder patrol landmarks.csv --protect l4,l9 --smallest --laps 2",
    ],
    "route": ["distorder route landmarks.csv --from l1 --to l20 --plot route.png"],
    "random": [
        "distorder random 30 --seed 1 --out landmarks.csv",
        "distorder random 8 --seed 2 --out few.csv",
        "distorder random 200 --layout clustered --out c.json",
        "distorder random 10                                    # CSV to standard output",
    ],
    "validate": ["distorder validate landmarks.csv"],
    "demo": ["distorder demo", "distorder demo --out demo.svg"],
    "study": [
        "distorder study studies/readme.toml --out runs/readme --dry-run",
        "distorder study studies/readme.toml --out runs/readme --workers 0  # a plain loop",
        "distorder study studies/readme.toml --out runs/readme --workers 2  # on Dask",
    ],
    "report": ["distorder report runs/readme --out report.html --png plots"],
}
"""What a command's ``--help`` shows at its end, each line a command that runs."""


def _graph_list(text: str) -> list[str]:
    """``--graphs``: known names, each once, as written (``NN`` is refused with what it
    may mean, as a choice of ``--strategy`` is), no item empty (``nn,,rng``, ``,nn``)."""
    names = [t.strip() for t in text.split(",")]
    choose = f"choose from {', '.join(GRAPHS)}"
    if not all(names):
        raise argparse.ArgumentTypeError(
            f"{text!r} has an empty item: name graphs separated by single commas; {choose}"
        )
    if any(t.lower() == "mst" for t in names):
        raise argparse.ArgumentTypeError(
            "mst: the minimum spanning tree cannot be decided by comparisons with a common "
            "endpoint (two sets with the same readings have different trees: docs/graphs.md)"
        )
    bad = [t for t in names if t not in GRAPHS]
    if bad:
        raise argparse.ArgumentTypeError(
            f"unknown graph {bad[0]!r}{_did_you_mean(bad[0], GRAPHS)}; {choose}"
        )
    return list(dict.fromkeys(names))


def _check_args(args: argparse.Namespace) -> None:
    """What can be checked from the arguments alone, before reading any file."""
    _check_sensor(args)
    if getattr(args, "laps", 0) < 0:
        raise UsageError(f"--laps must be 0 or more, got {args.laps}")
    if getattr(args, "delta", None) is not None:
        if not (args.delta > 0 and math.isfinite(args.delta)):
            raise UsageError(f"--delta must be positive and finite, got {args.delta}")
        if args.engine != "polling":
            raise UsageError(
                "--delta is the polling engine's step: add --engine polling (the exact engine "
                "moves from event to event and takes no step)"
            )
    if getattr(args, "frames", None) is not None:
        from .viz.html import MAX_FRAMES

        if not 2 <= args.frames <= MAX_FRAMES:  # the viewer's cap (a GIF frame takes 0.1 s)
            raise UsageError(f"--frames must be from 2 to {MAX_FRAMES:,}, got {args.frames}")
        if not args.animate:
            raise UsageError("--frames is the number of frames of --animate: add --animate OUT")
        if Path(args.animate).suffix.lower() in VIEWERS:
            raise UsageError(
                "--frames is the number of frames of a .gif or .mp4: the .html viewer keeps "
                f"every change of reading, up to {MAX_FRAMES:,} (drop --frames)"
            )
    if getattr(args, "laps", 0) > MAX_LAPS:
        raise UsageError(f"--laps must be at most {MAX_LAPS:,}, got {args.laps}")
    outputs = getattr(args, "outputs", {})
    dpi = getattr(args, "dpi", None)
    drawn = [o for o in outputs if o != "--json"]
    pictures = [p for p in (getattr(args, o.lstrip("-")) for o in drawn) if p]
    if dpi is not None and not pictures:
        raise UsageError(f"--dpi is the resolution of a picture: add {' or '.join(drawn)} OUT")
    if dpi is not None and all(Path(p).suffix.lower() in VIEWERS for p in pictures):
        # (the viewer draws in the browser, at the screen's resolution: --dpi was ignored)
        raise UsageError(
            f"--dpi is the resolution of a picture: the .html viewer {pictures[0]} is drawn "
            "by the browser at the screen's; add --plot OUT, or drop --dpi"
        )
    for option, allowed in outputs.items():
        path = getattr(args, option.lstrip("-"))
        if not (path == "-" and set(allowed) <= {*JSON_FILES, *LANDMARK_FILES}):
            _check_output(path, allowed, option)  # (-: text to standard output)
    _check_overwrite(args, outputs)
    for option in getattr(args, "folders", ()):
        _check_output_folder(getattr(args, option.lstrip("-")), option)
    if dpi is not None and not (10 <= dpi <= 1200):
        raise UsageError(f"--dpi must be between 10 and 1200, got {dpi}")
    moving = getattr(args, "animate", None)
    frames = moving is not None and Path(moving).suffix.lower() not in VIEWERS
    if dpi is not None and frames and dpi > MAX_ANIMATION_DPI:
        raise UsageError(
            f"--dpi {dpi}: --animate {moving} draws every frame at it; a .gif or .mp4 takes "
            f"at most --dpi {MAX_ANIMATION_DPI} (frames about 3,200 pixels wide): draw a "
            "finer --plot in a run of its own"
        )


SENSOR_OPTIONS = (
    "--sigma",
    "--gamma",
    "--offset-sigma",
    "--shadowing",
    "--p",
    "--polls",
    "--tie-db",
    "--hysteresis",
    "--window",
    "--seed",
)
"""The sensor's options; each sets the parameter of its name (``--offset-sigma``:
``offset_sigma``)."""


def _parameter(option: str) -> str:
    """The sensor parameter (and argparse destination) an option sets."""
    return option[2:].replace("-", "_")


@functools.cache
def _models_taking(parameter: str) -> tuple[str, ...]:
    """The sensor models with a parameter of this name (read from their fields, as a
    study's axes are: :func:`distorder.study.spec.sensor_axes`)."""
    return tuple(
        str(cls().params()["model"])
        for cls in typing.get_args(Sensor)
        if parameter in {f.name for f in dataclasses.fields(cls) if f.init}
    )


class _Written(float):
    """A number given on the command line, which a message echoes as it was written
    (``--delta -2`` is ``-2``, not ``-2.0``; ``1e-5`` is not ``1e-05``): its ``str`` and
    ``repr`` are the text, its value the float.

    Examples
    --------
    >>> d = _real("-2")
    >>> f"got {d}", f"got {d!r}", d * 2, d == -2.0
    ('got -2', 'got -2', -4.0, True)
    """

    text: str

    def __new__(cls, text: str) -> _Written:
        self = super().__new__(cls, text)
        self.text = str(text).strip()
        return self

    def __reduce__(self) -> tuple[type[_Written], tuple[str]]:  # (copied and pickled whole)
        return type(self), (self.text,)

    def __str__(self) -> str:
        return self.text

    __repr__ = __str__


def _real(text: str) -> float:
    """A number option (``--delta``, ``--sigma``, ...), kept as written for messages: a
    decimal as in a landmark file (``2_5`` was read as 25), or NaN or infinity, which each
    option's own check refuses naming the option."""
    word = text.strip().lower().lstrip("+-")
    if not (DECIMAL.fullmatch(text.strip()) or word in NONFINITE):
        raise argparse.ArgumentTypeError(f"invalid number {text!r}")
    return _Written(text)


def _seed(text: str) -> int:
    """A seed: a non-negative integer (numpy's generators take no other)."""
    try:
        v = integer(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"invalid seed {text!r}: give an integer") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"invalid seed {v}: seeds are at least 0")
    return v


def _shadowing(text: str) -> tuple[float, float]:
    """``SIGMA,DC``: the shadowing field's sigma (dB) and correlation distance."""
    parts = text.split(",")
    try:
        if len(parts) == 2:
            return _real(parts[0]), _real(parts[1])
    except argparse.ArgumentTypeError:
        pass
    raise argparse.ArgumentTypeError(
        f"invalid shadowing {text!r}: give SIGMA,DC (dB, world units), e.g. 4,10"
    )


def _option_words(message: str) -> str:
    """A sensor's message in the command line's words: ``offset_sigma`` is ``--offset-sigma``.

    >>> _option_words("offset_sigma must be finite and at least 0, got -1.0")
    '--offset-sigma must be finite and at least 0, got -1.0'
    """
    for option in SENSOR_OPTIONS:
        if message.startswith(_parameter(option) + " "):
            return option + message[len(_parameter(option)) :]
    return message


def _check_sensor(args: argparse.Namespace) -> None:
    """The sensor from --sensor and its parameters (refused in one line), and the engine."""
    model = getattr(args, "sensor", "exact")
    given = {  # none on a command without a sensor (random's --seed is its own)
        option: getattr(args, _parameter(option))
        for option in SENSOR_OPTIONS
        if hasattr(args, "sensor") and getattr(args, _parameter(option), None) is not None
    }
    for option in given:
        takes = _models_taking(_parameter(option))
        if model not in takes:
            needs = " or ".join(f"--sensor {m}" for m in takes)
            raise UsageError(f"{option} applies to {needs} only, not --sensor {model}")
    votes = getattr(args, "votes", None)
    if votes is not None:
        if model == "exact":
            raise UsageError("--votes applies to a noisy --sensor (rssi or flip) only")
        try:
            check_votes(votes)
        except ValueError as e:
            raise UsageError(f"--{e}") from None
    if model != "exact" and getattr(args, "objective", None) == "path":
        raise UsageError(
            "--objective path plans on exact readings; with a noisy --sensor the walk plans "
            "for navigations (leave --objective out)"
        )
    if model == "exact":
        args.sensor_model = None
    else:
        if args.engine == "exact":
            raise UsageError(f"--sensor {model} is noisy: it runs on --engine polling only")
        # what is not given: the model's own defaults
        params: dict[str, Any] = {_parameter(o): v for o, v in given.items()}
        try:
            args.sensor_model = make_sensor(model, **params)
        except ValueError as e:
            raise UsageError(f"--sensor {model}: {_option_words(str(e))}") from None
    if getattr(args, "engine", "exact") is None:
        args.engine = "exact" if model == "exact" else "polling"


def _run_failed(e: MotionError, engine: str | None) -> str:
    """The one line for a run that could not finish."""
    msg = f"run failed: {e}"
    if isinstance(e, DegenerateError):
        msg += " (--strategy paper reads such hulls from its memory)"
    if isinstance(e, ContradictionError) and engine == "polling":
        msg += " (the polling robot moves in straight legs of --delta: a smaller --delta)"
    if isinstance(e, BudgetError) and engine == "polling":
        msg += (
            " (the polling engine takes a sensor event every --delta of travel, and far"
            " circumcenters are far: a larger --delta, fewer landmarks or another --strategy)"
        )
    return msg


_POINT = re.compile(r"-[0-9.][0-9.eE+-]*,[+-]?[0-9.][0-9.eE+-]*")


def _negative_points(argv: Sequence[str]) -> list[str]:
    """``--start -5,-5`` as ``--start=-5,-5``: argparse takes a value that begins with a
    dash for an option, and a start below and left of the landmarks is a natural one (a
    negative ``--shadowing`` is read so too, to be refused by what it means).

    Examples
    --------
    >>> _negative_points(["learn", "f.csv", "--start", "-5,-5.5", "--quiet"])
    ['learn', 'f.csv', '--start=-5,-5.5', '--quiet']
    >>> _negative_points(["learn", "f.csv", "--start", "-q"])
    ['learn', 'f.csv', '--start', '-q']
    """
    out: list[str] = []
    for arg in argv:
        if out and out[-1] in ("--start", "--shadowing") and _POINT.fullmatch(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def _options_before_the_command(argv: Sequence[str], parser: argparse.ArgumentParser) -> None:
    """``distorder --seed 1 random 10``: a command's option written before the command is
    refused naming it and where it goes (argparse took its value for the command).

    >>> _options_before_the_command(["--quiet", "learn", "f.csv"], build_parser())
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    distorder.cli.UsageError: --quiet is an option of 'learn': write it after the command, ...
    """
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    first = argv[0] if argv else ""
    option = first.split("=")[0]
    program = parser._option_string_actions  # -h, --help, --version (or a prefix of one)
    if not option.startswith("-") or any(o.startswith(option) for o in program):
        return
    for at, command in enumerate(argv):
        own = sub.choices.get(command)
        if own is None:
            continue
        actions = [a for o, a in own._option_string_actions.items() if o.startswith(option)]
        if actions and not (at == 1 and "=" not in first and actions[0].nargs != 0):
            written = " ".join(argv[:at])  # the option and the value argparse took
            raise UsageError(
                f"{option} is an option of '{command}': write it after the command, "
                f"'distorder {command} ... {written}'"
            )


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``distorder`` console script; returns the exit code (see the
    module docstring). Our own warnings (a picture's missing glyphs) are one line on
    standard error, as the command says everything else (:func:`_notice`)."""
    with warnings.catch_warnings():
        warnings.showwarning = _notice
        return _main(argv)


_SHOWWARNING = warnings.showwarning


def _notice(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    """A warning of this package as ``distorder: notice: ...``, without the file and source
    line Python shows (which say nothing to the command's user); others as Python shows
    them."""
    if category.__module__.split(".")[0] == "distorder":
        print(f"distorder: notice: {message}", file=sys.stderr)
    else:
        _SHOWWARNING(message, category, filename, lineno, file, line)


def _main(argv: Sequence[str] | None) -> int:
    """:func:`main`'s work."""
    args: argparse.Namespace | None = None
    parser = build_parser()
    try:
        argv = list(sys.argv[1:] if argv is None else argv)
        _options_before_the_command(argv, parser)
        args, extra = parser.parse_known_args(_negative_points(argv))
        vars(args).pop(GIVEN, None)
        if extra:  # named with the command whose options they are not
            where = f"distorder {args.command}" if args.command else "distorder"
            raise UsageError(f"unrecognized arguments: {' '.join(extra)} (see '{where} --help')")
        if args.command is None:
            parser.print_help(sys.stderr)
            return EXIT_USAGE
        _check_args(args)
        if getattr(args, "json", None) != "-":
            return int(args.func(args))
        global _STDOUT
        _STDOUT = sys.stdout
        try:  # the JSON alone on standard output, for a pipe: the summary beside it
            with contextlib.redirect_stdout(sys.stderr):
                return int(args.func(args))
        finally:
            _STDOUT = None
    except (UsageError, LandmarkError, StudyError) as e:
        print(f"distorder: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except MotionError as e:
        engine = getattr(args, "engine", None)
        if engine != "polling" and not isinstance(e, (BudgetError, DegenerateError)):
            raise  # the exact engine on validated landmarks never gets stuck: a bug
        print(f"distorder: {_run_failed(e, engine)}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except Terminated:
        print("distorder: terminated (SIGTERM); the runs done are kept", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("distorder: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
