"""The ``distorder`` command line.

Every command that reads landmarks validates them first. Bad input ends with exit code 2
and one line on stderr; no traceback reaches a user.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn, TextIO

from .learning import attach
from .progress import Progress
from .robot import BudgetError, Equidistant, MotionError, Robot
from .robot.strategies import STRATEGIES, LearnResult, get, patrol, patrol_walk
from .study.cli import add_study_commands
from .world import World
from .world.landmarks import (
    LAYOUTS,
    SAMPLES,
    LandmarkError,
    Landmarks,
    default_landmarks,
    generate,
    load,
)
from .world.verify import (
    Verification,
    path_lower_bound,
    true_triangles,
    verify_patrol,
)

EXIT_USAGE = 2

LANDMARKS_HELP = (
    "CSV (x,y[,label]) or JSON landmark file, or sample:NAME with NAME one of " + ", ".join(SAMPLES)
)


class UsageError(Exception):
    """A problem with what the user asked for (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def _start(text: str | None) -> tuple[float, float] | str | None:
    if text is None:
        return None
    parts = text.split(",")
    if len(parts) == 2:
        try:
            x, y = float(parts[0]), float(parts[1])
        except ValueError:
            raise UsageError(f"--start {text!r}: expected X,Y or a landmark label") from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise UsageError(f"--start {text!r}: coordinates must be finite")
        return x, y
    return text


def _robot(world: World, args: argparse.Namespace) -> Robot:
    start = _start(getattr(args, "start", None))
    if isinstance(start, str) and start not in world.landmarks.labels:
        raise UsageError(f"--start {start!r}: no such landmark")
    keep = bool(getattr(args, "animate", None))  # a long run's trajectory is big: only if asked
    return world.robot(start=start, engine=args.engine, delta=args.delta, keep_trajectory=keep)


def _learn(world: World, args: argparse.Namespace) -> LearnResult:
    return _learn_with_robot(world, args)[0]


def _learn_with_robot(
    world: World, args: argparse.Namespace
) -> tuple[LearnResult, Robot, LearnResult]:
    """Run the strategy; returns the result with the world's facts attached, the robot,
    and the result as the strategy returned it (what a later strategy may be given)."""
    strategy = get(args.strategy)
    robot = _robot(world, args)
    n = len(world.landmarks)
    total = math.comb(n, 3) if args.strategy == "paper" else None
    bar = Progress(total, "navigations", quiet=args.quiet)
    try:
        own = strategy(robot, progress=bar)
    finally:
        bar.close()
    return attach(world, robot, own), robot, own


def _write_json(path: str, doc: dict[str, Any]) -> None:
    try:
        Path(path).write_text(json.dumps(doc, indent=1) + "\n")
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror}") from None


def _summary(landmarks: Landmarks, result: LearnResult, out: TextIO, engine: str) -> None:
    c = result.counters
    ver: Verification = result.verification
    verdict = (
        "matches Qhull"
        if ver.matches_qhull
        else (f"DIFFERS from Qhull: missing {ver.missing}, extra {ver.extra}")
    )
    rows = [
        ("landmarks", str(len(landmarks))),
        ("strategy", result.strategy),
        ("triangles", str(len(result.triangles))),
        ("edges", str(len(result.edges))),
        (
            "hull",
            (" ".join(result.hull) or "(the triangles do not tile a disk)")
            + ("" if ver.hull_matches else "  (DIFFERS from Qhull)"),
        ),
        ("navigations", str(c["navigations"])),
        ("primitives", str(c["primitives"])),
        ("sensor events", str(c["sensor_events"])),
        ("slides", str(c["slides"])),
        ("path length", f"{result.path_length:.6g}" + _bound(landmarks, result, ver)),
        ("wall time", f"{result.wall_time:.2f} s"),
        ("verification", verdict),
    ]
    if not ver.matches_qhull and engine == "polling":
        rows.append(("hint", "the sensor is polled every --delta: a smaller one is more exact"))
    for k, v in rows:
        print(f"{k:>14}: {v}", file=out)


def _bound(landmarks: Landmarks, result: LearnResult, ver: Verification) -> str:
    """' (lower bound B, ratio R)': the MST over the true Delaunay circumcenters (the
    learned triangles when verification found them equal to the truth)."""
    truth = result.triangles if ver.matches_qhull else true_triangles(landmarks)
    lb = path_lower_bound(landmarks, truth)
    path = float(result.path_length or 0.0)
    return f"  (lower bound {lb:.6g}, ratio {path / lb:.1f})" if lb > 0 else ""


# -- commands -----------------------------------------------------------------------------------
def _check_suffix(path: str | None, allowed: tuple[str, ...], option: str) -> None:
    if path is not None and Path(path).suffix.lower() not in allowed:
        raise UsageError(f"{option} {path}: expected a {' or '.join(allowed)} file")


def _plot_result(path: str, L: Landmarks, result: LearnResult, **options: Any) -> None:
    from .viz import new_axes, plot_result, save

    ax = new_axes()
    plot_result(L, result, ax, **options)
    ax.set_title(
        f"{result.strategy}: {len(result.triangles)} Delaunay triangles, "
        f"{result.counters['navigations']} navigations",
        fontsize=10,
    )
    try:
        save(ax.figure, path)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror}") from None


def cmd_learn(args: argparse.Namespace) -> int:
    _check_suffix(args.plot, (".png", ".pdf", ".svg"), "--plot")
    _check_suffix(args.animate, (".gif", ".mp4", ".html"), "--animate")
    L = load(args.landmarks)
    world = World(L, check=False)
    result, robot, _ = _learn_with_robot(world, args)
    ver = result.verification
    _summary(L, result, sys.stdout, args.engine)
    if args.json:
        _write_json(args.json, result.to_dict())
    if args.plot:
        _plot_result(args.plot, L, result)
        print(f"{'plot':>14}: {args.plot}")
    if args.animate:
        from .viz import animate

        frames = animate(
            world,
            world.record(robot),
            args.animate,
            budget=args.frames,
            quiet=args.quiet,
            result=result,
        )
        print(f"{'animation':>14}: {args.animate} ({frames} frames)")
    return 0 if ver.matches_qhull else 1


def cmd_preimages(args: argparse.Namespace) -> int:
    _check_suffix(args.plot, (".png", ".pdf", ".svg"), "--plot")
    L = load(args.landmarks)
    if len(L) > 25:
        raise UsageError(
            f"{len(L)} landmarks have {len(L) * (len(L) - 1) // 2} bisectors; "
            "the preimage map is drawn for at most 25"
        )
    from .viz import new_axes, plot_preimages, preimage_faces, save

    ax = new_axes()
    plot_preimages(L, ax)
    ax.set_title(f"preimages of the distance-ordering sensor ({len(L)} landmarks)", fontsize=10)
    try:
        save(ax.figure, args.plot)
    except OSError as e:
        raise UsageError(f"cannot write {args.plot}: {e.strerror}") from None
    print(f"{len(preimage_faces(L))} preimage faces in view; wrote {args.plot}")
    return 0


def cmd_hull(args: argparse.Namespace) -> int:
    L = load(args.landmarks)
    result = _learn(World(L, check=False), args)
    ver = result.verification
    print(" ".join(result.hull))
    print(
        f"{len(result.hull)} hull landmarks, {result.counters['navigations']} navigations; "
        + ("matches Qhull" if ver.hull_matches else "DIFFERS from Qhull"),
        file=sys.stdout,
    )
    if args.json:
        _write_json(
            args.json,
            {
                "hull": result.hull,
                "matches_qhull": ver.hull_matches,
                "stats": result.to_dict()["stats"],
            },
        )
    return 0 if ver.hull_matches else 1


def _patrol(
    L: Landmarks, result: LearnResult, robot: Robot, protect: list[str]
) -> tuple[list[str], list[str], dict[str, object]]:
    """Algorithm 9: from the complete memory (paper), or by walking into holes (walk)."""
    if result.memory is not None and result.memory.complete:
        W = patrol(result.memory, protect)
        cycle = result.memory.hull(W)
    elif result.strategy == "walk":
        W, cycle = patrol_walk(robot, result, protect)
    else:
        raise UsageError(f"strategy {result.strategy!r} cannot patrol; use 'paper' or 'walk'")
    return W, cycle, verify_patrol(L, protect, W)


def cmd_patrol(args: argparse.Namespace) -> int:
    L = load(args.landmarks)
    protect = [p.strip() for p in args.protect.split(",") if p.strip()]
    unknown = [p for p in protect if p not in L.labels]
    if not protect or unknown:
        raise UsageError(
            f"--protect: unknown landmarks {', '.join(unknown)}"
            if unknown
            else "--protect: name at least one landmark"
        )
    world = World(L, check=False)
    _, robot, own = _learn_with_robot(world, args)
    learned = robot.counters.navigations
    W, cycle, check = _patrol(L, own, robot, protect)
    print(f"protect: {' '.join(protect)}")
    print(f"W ({len(W)}): {' '.join(W)}")
    print(f"patrol cycle: {' '.join(cycle)}")
    print("valid and minimal" if check["valid"] and check["minimal"] else f"CHECK FAILED: {check}")
    stats = {
        "navigations": learned,
        "patrol_navigations": robot.counters.navigations - learned,
        "path_length": world.path_length(robot),
    }
    print(
        f"navigations: {stats['navigations']:,} to learn, {stats['patrol_navigations']:,} more "
        "to patrol"
    )
    if args.json:
        _write_json(
            args.json,
            {"protect": protect, "W": W, "cycle": cycle, "check": check, "stats": stats},
        )
    return 0 if check["valid"] and check["minimal"] else 1


def cmd_random(args: argparse.Namespace) -> int:
    L = generate(args.n, seed=args.seed, layout=args.layout)
    if args.out:
        try:
            L.save(args.out)
        except OSError as e:
            raise UsageError(f"cannot write {args.out}: {e.strerror}") from None
        print(f"wrote {len(L)} landmarks ({args.layout}, seed {args.seed}) to {args.out}")
    else:
        sys.stdout.write(L.to_csv())
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    L = load(args.landmarks)
    print(f"{args.landmarks}: {len(L)} landmarks in general position")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    L = default_landmarks()
    world = World(L)
    out = sys.stdout
    print(
        f"distorder demo: {len(L)} landmarks {' '.join(L.labels)} "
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
            f"{name:<26} {robot.sense()}   ({robot.counters.sensor_events - before} sensor events)",
            file=out,
        )
    print("", file=out)
    args.strategy, args.start = "paper", None
    result, robot, own = _learn_with_robot(world, args)
    ver = result.verification
    _summary(L, result, out, args.engine)
    protect = ["K"]
    W, cycle, check = _patrol(L, own, robot, protect)
    _plot_result(args.out, L, result, patrol=W, protect=protect)
    print(
        f"{'patrol':>14}: protect {' '.join(protect)} with W = {' '.join(W)}, "
        f"cycle {' '.join(cycle)}"
        f" ({'valid, minimal' if check['valid'] and check['minimal'] else 'CHECK FAILED'})",
        file=out,
    )
    print(f"{'picture':>14}: {Path(args.out).resolve()}", file=out)
    return 0 if ver.matches_qhull and check["valid"] else 1


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="distorder",
        description="A robot that senses only the order of distances "
        "to landmarks learns their Delaunay triangulation (Katsev & LaValle, IROS 2011).",
    )
    sub = p.add_subparsers(dest="command", parser_class=_Parser, required=True)

    def engine_opts(sp: argparse.ArgumentParser) -> None:
        sp.add_argument(
            "--engine",
            choices=("exact", "polling"),
            default="exact",
            help="exact event-to-event motion, or a sensor polled every --delta of travel",
        )
        sp.add_argument(
            "--delta", type=float, default=None, help="polling step (default 0.2%% of the extent)"
        )
        sp.add_argument("--quiet", action="store_true", help="no progress bar")

    def learn_opts(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("landmarks", help=LANDMARKS_HELP)
        sp.add_argument("--strategy", choices=sorted(STRATEGIES), default="paper")
        sp.add_argument("--start", help="robot start: X,Y or a landmark label")
        sp.add_argument("--json", metavar="OUT", help="write the result as JSON")
        engine_opts(sp)

    sp = sub.add_parser("learn", help="learn the Delaunay triangulation")
    learn_opts(sp)
    sp.add_argument("--plot", metavar="OUT.png", help="draw the learned triangulation and hull")
    sp.add_argument("--animate", metavar="OUT", help="animate the run: .gif, .mp4 or .html viewer")
    sp.add_argument(
        "--frames", type=int, default=200, help="frame budget of --animate (default 200)"
    )
    sp.set_defaults(func=cmd_learn)
    sp = sub.add_parser("preimages", help="draw the sensor's preimages (Fig. 2)")
    sp.add_argument("landmarks", help=LANDMARKS_HELP)
    sp.add_argument("--plot", metavar="OUT.png", required=True)
    sp.set_defaults(func=cmd_preimages)
    sp = sub.add_parser("hull", help="learn the convex hull (Algorithm 8)")
    learn_opts(sp)
    sp.set_defaults(func=cmd_hull)
    sp = sub.add_parser("patrol", help="a minimal patrol set around --protect (Algorithm 9)")
    learn_opts(sp)
    sp.add_argument("--protect", required=True, help="comma-separated labels to patrol around")
    sp.set_defaults(func=cmd_patrol)
    sp = sub.add_parser("random", help="generate random landmarks in general position")
    sp.add_argument("n", type=int)
    sp.add_argument("--seed", type=int, default=None)
    sp.add_argument("--layout", choices=LAYOUTS, default="uniform")
    sp.add_argument("--out", help="file to write (.csv or .json); stdout (CSV) if absent")
    sp.set_defaults(func=cmd_random)
    sp = sub.add_parser("validate", help="check a landmark file for general position")
    sp.add_argument("landmarks", help=LANDMARKS_HELP)
    sp.set_defaults(func=cmd_validate)
    sp = sub.add_parser("demo", help="the robot at work on the built-in landmarks")
    engine_opts(sp)
    sp.add_argument("--out", default="distorder-demo.png", help="where to draw the result")
    sp.set_defaults(func=cmd_demo)
    add_study_commands(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``distorder`` console script; returns the exit code."""
    try:
        args = build_parser().parse_args(argv)
        if getattr(args, "delta", None) is not None and not (
            args.delta > 0 and math.isfinite(args.delta)
        ):
            raise UsageError(f"--delta must be positive and finite, got {args.delta}")
        if getattr(args, "frames", None) is not None and args.frames < 2:
            raise UsageError(f"--frames must be at least 2, got {args.frames}")
        if getattr(args, "n", None) is not None and args.n < 3:
            raise UsageError(f"need at least 3 landmarks, got {args.n}")
        return int(args.func(args))
    except (UsageError, LandmarkError, MotionError, ValueError, KeyError) as e:
        msg = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        if isinstance(e, BudgetError) and getattr(args, "engine", None) == "polling":
            msg += (
                " (the polling engine takes a sensor event every --delta of travel, and far"
                " circumcenters are far: a larger --delta, fewer landmarks or --strategy walk)"
            )
        print(f"distorder: error: {msg}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("distorder: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
