"""Study specifications: a TOML grid whose every combination is one learning run.

A spec names one grid (``[grid]``) or several (``[[grid]]``, their runs united). An axis
is a list of values, or one value; ``seeds`` may also be a range ``{from = 1, to = 20}``
(both ends included). The landmark set of a run is either generated, exactly as
``distorder random N --seed S --layout L`` writes it (axes ``layout``, ``n``, ``seeds``), or
read from ``landmarks`` (files, relative to the spec's folder, or ``sample:NAME``). Every
keyword parameter of :func:`distorder.learn` that takes one value (``engine``, ``delta``,
``start``, ``votes``, and whatever a later version adds) is an axis under its own name.
``sensor`` names a model of :mod:`distorder.world.sensors` (``exact``, the default,
``rssi``, ``flip``) and each scalar parameter of the model is an axis too (``sigma``,
``polls``, ``p``, ...; its ``seed`` is ``sensor_seed``, by default the run's ``seed``, so
a row is ``distorder learn F --sensor rssi --sigma S --polls K --seed SEED``); a noisy
sensor runs on the polling engine unless the grid names another. Any other name, or a
parameter that a grid's sensor does not have, is an error, found before any run starts;
so is what the command line refuses: ``delta`` on the exact engine, ``votes`` with the ideal
sensor, a ``start`` that is no label of a run's set (generated sets are labelled ``l1`` to
``ln``), more than :data:`MAX_LANDMARKS` landmarks, a strategy above its size limit
(:attr:`~distorder.robot.strategies.StrategyInfo.force_above`) unless forced, and a spec of
more than :data:`MAX_RUNS` runs (counted before they are listed).

Examples
--------
>>> spec = parse_spec('''
... [grid]
... strategy = ["walk", "paper"]
... n = [10, 20]
... seeds = {from = 1, to = 3}
... ''')
>>> len(spec.runs), spec.runs[0].params["layout"], spec.runs[0].params["engine"]
(12, 'uniform', 'exact')
>>> parse_spec('[grid]\\nstrategy = "walk"\\nn = 10\\nseeds = 1\\nnoise = [0.1]')
Traceback (most recent call last):
...
distorder.study.spec.StudyError: <spec>: [grid] noise: no such parameter; the axes are ...
>>> noisy = parse_spec('[grid]\\nstrategy = "walk"\\nn = 10\\nseeds = 1\\nsensor = "flip"\\n'
...     'p = [0.0, 0.1]')
>>> [(r.params["engine"], r.params["p"], r.params["sensor_seed"]) for r in noisy.runs]
[('polling', 0.0, 1), ('polling', 0.1, 1)]
>>> parse_spec('[grid]\\nstrategy = "walk"\\nn = 10\\nseeds = 1\\nsensor = "flip"\\nsigma = 1')
Traceback (most recent call last):
...
distorder.study.spec.StudyError: <spec>: [grid] sigma: the flip sensor has no such parameter; ...
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import itertools
import json
import math
import tomllib
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from ..learning import learn
from ..robot.strategies import DEFAULT, STRATEGIES, info
from ..robot.strategies.noisy import Guard
from ..world.landmark_set import default_labels
from ..world.landmarks import (
    LAYOUTS,
    MAX_GENERATED,
    LandmarkError,
    Landmarks,
    check_count,
    generate,
    load,
)
from ..world.sensors import Sensor, make_sensor
from ..world.world import World, step_problem

__all__ = [
    "COLUMN_TYPES",
    "LANDMARK_AXES",
    "MAX_LANDMARKS",
    "MAX_RUNS",
    "NOISY_ONLY",
    "RESULT_COLUMNS",
    "Run",
    "Spec",
    "StudyError",
    "learn_axes",
    "load_spec",
    "parameter_columns",
    "parse_spec",
    "sensor_axes",
    "step_refusal",
]


class StudyError(ValueError):
    """A study that cannot run as asked (one line naming the culprit; exit code 2)."""


#: The axes that choose a run's landmark set, with their column types.
LANDMARK_AXES: dict[str, str] = {
    "strategy": "string",
    "layout": "string",
    "n": "int64",
    "seed": "int64",
    "landmarks": "string",
}
#: What a run measured, after its parameters (types of the Parquet columns; here, not in
#: the store, so that a worker imports no pyarrow).
RESULT_COLUMNS: dict[str, str] = {
    "triangles": "int64",
    "navigations": "int64",
    "per_triangle": "float64",
    "primitives": "int64",
    "sensor_events": "int64",
    "slides": "int64",
    "glances": "int64",
    "path_length": "float64",
    "path_bound": "float64",
    "correct": "bool",
    "f1": "float64",
    "precision": "float64",
    "recall": "float64",
    "wall_time": "float64",
    "cpu_time": "float64",
    "peak_memory": "int64",
    "error": "string",
    "traceback": "string",
}
#: The column type of each Python type an axis may hold.
COLUMN_TYPES: dict[type, str] = {bool: "bool", int: "int64", float: "float64", str: "string"}
#: learn's parameters that only a noisy sensor uses (null in an ideal sensor's row).
NOISY_ONLY = ("votes",)
#: The most runs a spec may have, counted before they are listed: 10^6 runs take about
#: 18 s and 1 GB to list (200,000 took 3.6 s and 0.2 GB) before the first one starts.
MAX_RUNS = 1_000_000
#: The most landmarks a generated set may have: those :func:`generate` draws (one limit
#: for studies and ``distorder random``).
MAX_LANDMARKS = MAX_GENERATED
#: The largest integer a Parquet ``int64`` column holds (a larger seed could be drawn from,
#: but its row could not be written).
INT64_MAX = 2**63 - 1
#: The axes that seed a generator: numpy's take no negative seed (the command line's
#: ``--seed`` refuses one too).
SEED_AXES = ("seeds", "sensor_seed")
_NOT_AXES = frozenset({"verify", "budget"})  # keyword parameters of learn that are no axis
_TINY = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])  # a trial run checks learn's options


def _column_type(hint: Any) -> str | None:
    """The column type of a parameter annotated ``hint``: that of its first type that is
    a single string or number (``float | None`` is ``float64``), else ``None``."""
    args = typing.get_args(hint) if isinstance(hint, types.UnionType) else (hint,)
    scalar = [COLUMN_TYPES[a] for a in args if a in COLUMN_TYPES]
    return scalar[0] if scalar else None


@cache
def learn_axes() -> dict[str, tuple[str, Any]]:
    """The keyword parameters of :func:`distorder.learn` that a grid may vary: name ->
    (column type, default). A parameter whose type admits a single string or number is
    an axis; its column type is that of the first such type.

    Examples
    --------
    >>> learn_axes()["engine"], learn_axes()["delta"]
    (('string', 'exact'), ('float64', None))
    """
    hints = typing.get_type_hints(learn)
    out: dict[str, tuple[str, Any]] = {}
    for p in inspect.signature(learn).parameters.values():
        if p.kind is not p.KEYWORD_ONLY or p.name in _NOT_AXES:
            continue
        kind = _column_type(hints.get(p.name))
        if kind is not None:
            out[p.name] = (kind, p.default)
    if "engine" in out and out["engine"][1] is None:
        # learn's engine=None is the sensor's own engine: the ideal sensor's exact one (a
        # grid naming engine = "exact" is the same run); a noisy sensor's grid sets polling
        out["engine"] = (out["engine"][0], "exact")
    return out


@cache
def sensor_axes() -> dict[str, dict[str, tuple[str, Any]]]:
    """Each sensor model of :data:`distorder.world.sensors.Sensor` -> the axes of its
    scalar parameters: name -> (column type, default). The sensor's ``seed`` is the axis
    ``sensor_seed`` (its default, ``None``, is the run's seed).

    Examples
    --------
    >>> axes = sensor_axes()
    >>> list(axes), axes["exact"], axes["rssi"]["sigma"], axes["flip"]["polls"]
    (['exact', 'rssi', 'flip'], {}, ('float64', 0.0), ('int64', 1))
    """
    out: dict[str, dict[str, tuple[str, Any]]] = {}
    for cls in typing.get_args(Sensor):
        hints = typing.get_type_hints(cls)
        axes: dict[str, tuple[str, Any]] = {}
        for f in dataclasses.fields(cls):
            kind = _column_type(hints[f.name]) if f.init else None
            if kind is not None:
                name = "sensor_seed" if f.name == "seed" else f.name
                axes[name] = (kind, None if f.name == "seed" else f.default)
        out[str(cls().params()["model"])] = axes
    return out


def _sensor_columns() -> dict[str, str]:
    """``sensor`` and every sensor parameter's column, each once, with its type."""
    out = {"sensor": "string"}
    for axes in sensor_axes().values():
        out |= {k: t for k, (t, _) in axes.items()}
    return out


@dataclass(frozen=True, eq=False)
class Run:
    """One learning run: its parameters (one per column, ``None`` where a parameter does
    not apply), its id (a hash of them) and, for a landmark file, the set itself."""

    run_id: str
    params: dict[str, Any]
    landmark_set: Landmarks | None = None

    def landmarks(self) -> Landmarks:
        """The run's landmark set (generated as ``distorder random`` does, or read)."""
        if self.landmark_set is not None:
            return self.landmark_set
        p = self.params
        return generate(p["n"], seed=p["seed"], layout=p["layout"])

    def options(self) -> dict[str, Any]:
        """The keyword arguments of :func:`distorder.learn` this run sets (with its
        ``sensor`` if that is noisy)."""
        out = {k: self.params[k] for k in learn_axes() if self.params[k] is not None}
        sensor = _sensor(self.params)
        if sensor is not None:
            out["sensor"] = sensor
        return out


def _sensor(params: Mapping[str, Any]) -> Sensor | None:
    """The noisy sensor a run's parameters name (``None`` for the ideal one)."""
    model = params.get("sensor")
    if model in (None, "exact"):
        return None
    kw = {
        ("seed" if k == "sensor_seed" else k): params[k]
        for k in sensor_axes()[model]
        if params[k] is not None
    }
    return make_sensor(model, **kw)


def parameter_columns() -> dict[str, str]:
    """Every parameter column of a study's rows -> its type (``string``, ``int64``,
    ``float64``, ``bool``).

    Examples
    --------
    >>> cols = parameter_columns()
    >>> cols["n"], cols["delta"], cols["sigma"], cols["polls"]
    ('int64', 'float64', 'float64', 'int64')
    """
    learned = {k: t for k, (t, _) in learn_axes().items()}
    return {**LANDMARK_AXES, **learned, **_sensor_columns()}


@dataclass(frozen=True)
class Spec:
    """A parsed study: its name, its description (``None`` if it has none) and its runs,
    each once, in the order the grids give them."""

    name: str
    runs: tuple[Run, ...]
    description: str | None = None

    @property
    def columns(self) -> dict[str, str]:
        """Parameter column -> column type (:func:`parameter_columns`)."""
        return parameter_columns()


def run_id(params: Mapping[str, Any], digest: str | None = None) -> str:
    """A hash of a run's parameters (and of its landmark file's contents): parameters left
    at :func:`distorder.learn`'s defaults do not count, so naming a default changes no id.

    Examples
    --------
    >>> a = run_id({"strategy": "walk", "n": 10, "engine": "exact", "delta": None})
    >>> a == run_id({"strategy": "walk", "n": 10}), len(a)
    (True, 16)
    """
    defaults = {k: d for k, (_, d) in learn_axes().items()} | {"sensor": "exact"}
    key = {
        k: v for k, v in params.items() if v is not None and (k not in defaults or v != defaults[k])
    }
    if digest is not None:
        key["landmarks_digest"] = digest
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]


def load_spec(path: str | Path, *, force: bool = False) -> Spec:
    """Read and parse the spec file ``path`` (landmark files relative to its folder;
    ``force``: as :func:`parse_spec`'s)."""
    p = Path(path)
    try:  # utf-8-sig: a byte-order mark (Windows editors write one) is dropped
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise StudyError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise StudyError(f"{p}: is a directory, not a spec file") from None
    except UnicodeDecodeError:
        raise StudyError(f"{p}: not UTF-8 text (TOML is UTF-8): save it as UTF-8") from None
    except OSError as e:
        raise StudyError(f"{p}: cannot read ({e.__class__.__name__})") from None
    return parse_spec(text, source=str(p), base=p.parent, default_name=p.stem, force=force)


def parse_spec(
    text: str,
    *,
    source: str = "<spec>",
    base: Path = Path("."),
    default_name: str = "study",
    force: bool = False,
) -> Spec:
    """Parse a study spec (see the module docstring); every problem is a :class:`StudyError`
    naming the spec, the grid and the axis, raised before any run starts. ``force`` runs a
    strategy above its size limit (the command line's ``--force``).

    Examples
    --------
    >>> parse_spec('[grid]\\nstrategy = "paper"\\nn = 2500\\nseeds = 1')
    Traceback (most recent call last):
    ...
    distorder.study.spec.StudyError: <spec>: [grid] strategy = 'paper', n = 2,500: C(2500, 3) ...
    >>> len(parse_spec('[grid]\\nstrategy = "paper"\\nn = 2500\\nseeds = 1', force=True).runs)
    1
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{source}: {e}") from None
    unknown = sorted(set(doc) - {"study", "grid"})
    if unknown:
        raise StudyError(f"{source}: unknown table [{unknown[0]}]; a spec has [study] and [grid]")
    study = doc.get("study", {})
    if not isinstance(study, dict) or set(study) - {"name", "description"}:
        raise StudyError(f"{source}: [study] takes name and description")
    for key, value in study.items():
        if not isinstance(value, str):
            raise StudyError(f"{source}: [study] {key} = {value!r}: expected a string")
    grids = doc.get("grid")
    if isinstance(grids, dict):
        grids = [grids]
    if not grids or not isinstance(grids, list):
        raise StudyError(f"{source}: no [grid] table")
    runs: dict[str, Run] = {}
    for i, grid in enumerate(grids):
        where = f"{source}: [grid]" if len(grids) == 1 else f"{source}: [[grid]] {i + 1}"
        for run in _expand(grid, where, base, force=force, before=len(runs)):
            runs.setdefault(run.run_id, run)
    return Spec(
        name=study.get("name", default_name),
        runs=tuple(runs.values()),
        description=study.get("description"),
    )


def _values(where: str, axis: str, raw: Any, kind: str) -> Sequence[Any]:
    """The values of one axis, each checked against the axis's column type (a range of
    seeds is a :class:`range`, not listed)."""
    if axis == "seeds" and isinstance(raw, dict):
        lo, hi = raw.get("from"), raw.get("to")
        if set(raw) != {"from", "to"} or not all(type(v) is int for v in (lo, hi)):
            raise StudyError(f"{where} seeds: a range is {{from = A, to = B}} with integers")
        assert isinstance(lo, int) and isinstance(hi, int)
        if lo > hi:
            raise StudyError(f"{where} seeds: empty range from {lo} to {hi}")
        if lo < 0:
            raise StudyError(f"{where} seeds: {lo} is negative")
        if hi > INT64_MAX:
            raise StudyError(f"{where} seeds: {hi} is more than a row holds (2^63 - 1)")
        return range(lo, hi + 1)
    values = raw if isinstance(raw, list) else [raw]
    if not values:
        raise StudyError(f"{where} {axis}: an empty list (no runs)")
    for v in values:
        ok = {
            "string": isinstance(v, str),
            "int64": type(v) is int,
            "float64": type(v) in (int, float) and math.isfinite(v),
            "bool": type(v) is bool,
        }[kind]
        if not ok:
            need = {"string": "a string", "int64": "an integer", "float64": "a finite number"}
            raise StudyError(f"{where} {axis} = {v!r}: expected {need.get(kind, 'true or false')}")
        if kind == "int64" and not -INT64_MAX - 1 <= v <= INT64_MAX:
            raise StudyError(f"{where} {axis} = {v}: more than a row holds (2^63 - 1)")
        if axis in SEED_AXES and v < 0:  # numpy's generators take no negative seed
            raise StudyError(f"{where} {axis}: {v} is negative")
    return [float(v) if kind == "float64" else v for v in values]


def _sources(
    grid: dict[str, Sequence[Any]], where: str, base: Path
) -> list[tuple[dict[str, Any], Landmarks | None, str | None]]:
    """The landmark sets of a grid: (their parameters, the set if read, its digest)."""
    out: list[tuple[dict[str, Any], Landmarks | None, str | None]] = []
    if "landmarks" in grid:
        clash = [a for a in ("layout", "n", "seeds") if a in grid]
        if clash:
            raise StudyError(f"{where} landmarks: a landmark file is one set; drop {clash[0]}")
        for name in grid["landmarks"]:
            path = name if name.startswith("sample:") else str(base / name)
            try:
                L = load(path)
            except LandmarkError as e:
                raise StudyError(f"{where} landmarks: {e}") from None
            digest = hashlib.sha256(L.to_csv().encode()).hexdigest()
            out.append(({"landmarks": name, "n": len(L)}, L, digest))
        return out
    for axis in ("n", "seeds"):
        if axis not in grid:
            raise StudyError(f"{where}: no {axis} (or landmarks) to say which landmark sets")
    for layout in grid.get("layout", ["uniform"]):
        if layout not in LAYOUTS:
            raise StudyError(f"{where} layout = {layout!r}: choose one of {', '.join(LAYOUTS)}")
    for n in grid["n"]:
        try:
            check_count(n)
        except LandmarkError as e:
            raise StudyError(f"{where} n = {n:,}: {e}") from None
    for layout, n, seed in itertools.product(
        grid.get("layout", ["uniform"]), grid["n"], grid["seeds"]
    ):
        out.append(({"layout": layout, "n": n, "seed": seed}, None, None))
    return out


def _count(grid: Mapping[str, Sequence[Any]], where: str, before: int) -> None:
    """Refuse a grid whose runs, with the ``before`` of the grids above it, are more than
    :data:`MAX_RUNS`, counted from the lengths of its axes (none listed)."""
    total = math.prod(len(values) for values in grid.values())
    if before + total > MAX_RUNS:
        also = f" (with the {before:,} of the grids above)" if before else ""
        raise StudyError(
            f"{where}: {total:,} runs{also}, more than the {MAX_RUNS:,} a study may have; "
            "split it into several studies"
        )


def _size(where: str, strategy: str, n: int, force: bool) -> None:
    """Refuse (unless ``force``) a strategy on more landmarks than its registry entry allows
    (:attr:`~distorder.robot.strategies.StrategyInfo.force_above`), as the command line does."""
    s = info(strategy)
    if s.force_above is None or n <= s.force_above or force:
        return
    navs = f"{s.cost.format(n=n)} = " if s.cost else ""
    navs += f"{s.navigations(n):,} navigations" if s.navigations else "navigations"
    seconds = s.expected_seconds(n)
    took = f", about {seconds / 3600:,.0f} hours of a core" if seconds else ""
    other = f"use strategy = {DEFAULT!r}, or " if strategy != DEFAULT else ""
    raise StudyError(
        f"{where} strategy = {strategy!r}, n = {n:,}: {navs}{took}, above its limit of "
        f"{s.force_above:,} landmarks; {other}add --force to run it anyway"
    )


def _starts(
    grid: Mapping[str, Sequence[Any]],
    where: str,
    sources: list[tuple[dict[str, Any], Landmarks | None, str | None]],
) -> None:
    """Refuse a ``start`` that is no label of some run's landmark set: a read set's own
    labels, a generated one's ``l1`` to ``ln``."""
    starts = grid.get("start", ())
    generated = [s["n"] for s, L, _ in sources if L is None]
    sets: list[tuple[str, Sequence[str]]] = [
        (s["landmarks"], L.labels) for s, L, _ in sources if L is not None
    ]
    if generated:  # l1 to ln: the labels of the smallest set are in every other
        n = min(generated)
        sets.append((f"n = {n} (labels l1 to l{n})", default_labels(n)))
    for start in starts:
        for name, labels in sets:
            if start not in labels:
                raise StudyError(
                    f"{where} start = {start!r}: no landmark labelled {start!r} in {name}"
                )


def step_refusal(L: Landmarks | World, params: Mapping[str, Any]) -> str | None:
    """Why a run's polling ``delta`` is one the command line refuses for its set and start
    (:func:`~distorder.world.world.step_problem`), or None: checked for a read set before
    any run (:func:`_expand`, given the set's one :class:`World`), for a generated one when
    it is drawn (its extent is known then: the runner records the run as failed, with this
    reason)."""
    delta = params.get("delta")
    if params.get("engine") != "polling" or delta is None:
        return None
    world = L if isinstance(L, World) else World(L, check=False)
    L = world.landmarks
    start = params.get("start")
    point = world.default_start if start is None else L[start]
    return step_problem(world, delta, point, f"delta = {delta:g}", "delta =")


def _expand(raw: Any, where: str, base: Path, *, force: bool, before: int) -> list[Run]:
    """Every combination of one grid's axes as a run, after checking each axis (``before``:
    how many runs the grids above it have; ``force``: as :func:`parse_spec`'s)."""
    if not isinstance(raw, dict):
        raise StudyError(f"{where}: a grid is a table of axes")
    axes = {"strategy": "string", "layout": "string", "n": "int64", "seeds": "int64"}
    axes |= {"landmarks": "string", **{k: t for k, (t, _) in learn_axes().items()}}
    axes |= _sensor_columns()
    for axis in raw:
        if axis not in axes:
            raise StudyError(f"{where} {axis}: no such parameter; the axes are {', '.join(axes)}")
    grid = {axis: _values(where, axis, v, axes[axis]) for axis, v in raw.items()}
    if "strategy" not in grid:
        raise StudyError(f"{where}: no strategy; choose from {', '.join(sorted(STRATEGIES))}")
    for s in grid["strategy"]:
        if s not in STRATEGIES:
            raise StudyError(
                f"{where} strategy = {s!r}: choose from {', '.join(sorted(STRATEGIES))}"
            )
    _count(grid, where, before)
    models = _models(grid, where)
    sources = _sources(grid, where, base)
    for strategy in grid["strategy"]:
        for n in sorted({source["n"] for source, _, _ in sources}):
            _size(where, strategy, n, force)
    _starts(grid, where, sources)
    names = [k for k in [*learn_axes(), *_sensor_columns()] if k in grid]
    combos = [
        dict(zip(names, vs, strict=True)) for vs in itertools.product(*(grid[k] for k in names))
    ]
    defaults = {k: d for k, (_, d) in learn_axes().items()}
    for combo in combos:
        named = dict(combo)
        model = combo.setdefault("sensor", models[0])
        if model != "exact":
            combo.setdefault("engine", "polling")  # a noisy sensor's own engine
        _applies(where, {**defaults, **combo}, named, models)
        own = {k: d for k, (_, d) in sensor_axes()[model].items()}
        for strategy in grid["strategy"]:
            _trial(where, strategy, {**defaults, **own, **combo}, named)
    runs = []
    worlds: dict[str | None, World] = {}
    for (source, L, digest), strategy, opts in itertools.product(sources, grid["strategy"], combos):
        params = {
            **dict.fromkeys(LANDMARK_AXES),
            **defaults,
            **dict.fromkeys(_sensor_columns()),
            **source,
            "strategy": strategy,
            **opts,
        }
        model = params["sensor"]
        if model == "exact":
            params |= dict.fromkeys(NOISY_ONLY)  # the ideal sensor takes none (_applies)
        else:
            params |= {k: d for k, (_, d) in sensor_axes()[model].items() if k not in opts}
            if params["sensor_seed"] is None:
                params["sensor_seed"] = source.get("seed", 0)
        if L is not None:  # a read set: its world made once for all its runs
            world = worlds.get(digest)
            if world is None:
                world = worlds[digest] = World(L, check=False)
            if (why := step_refusal(world, params)) is not None:
                raise StudyError(f"{where} {source['landmarks']}: {why}")
        runs.append(Run(run_id(params, digest), params, L))
    return runs


def _applies(
    where: str, params: Mapping[str, Any], named: Mapping[str, Any], models: Sequence[str]
) -> None:
    """Refuse what a combination names but its run would not use, as the command line
    refuses ``--delta`` without ``--engine polling``: ``delta`` on another engine,
    :data:`NOISY_ONLY` parameters with the ideal sensor."""
    shown = ", ".join(f"{k} = {v!r}" for k, v in named.items())
    if params.get("delta") is not None and params["engine"] != "polling":
        raise StudyError(
            f"{where} {shown}: delta is the polling engine's step, not the {params['engine']} "
            'engine\'s (which moves from event to event): add engine = "polling" (runs on '
            "both engines: a [[grid]] for each)"
        )
    if params["sensor"] == "exact":
        for k in NOISY_ONLY:
            if named.get(k) is not None:
                noisy = ", ".join(m for m, axes in sensor_axes().items() if axes)
                both = " (runs with both: a [[grid]] for each)" if len(models) > 1 else ""
                raise StudyError(
                    f"{where} {shown}: {k} applies to a noisy sensor only, not the exact one: "
                    f"name sensor = one of {noisy}{both}"
                )


def _models(grid: Mapping[str, Sequence[Any]], where: str) -> list[str]:
    """The grid's sensor models (``exact`` if it names none), each of which must have
    every sensor parameter the grid names."""
    models = list(grid.get("sensor", ["exact"]))
    own = sensor_axes()
    for m in models:
        if m not in own:
            raise StudyError(f"{where} sensor = {m!r}: choose one of {', '.join(own)}")
    for axis in grid:
        if axis == "sensor" or axis not in _sensor_columns():
            continue
        noisy = ", ".join(x for x in own if own[x])
        for m in models:
            if axis not in own[m]:
                have = own[m]
                theirs = (
                    f"its parameters are {', '.join(have)}"
                    if have
                    else f"it takes none (name sensor = one of {noisy})"
                )
                raise StudyError(f"{where} {axis}: the {m} sensor has no such parameter; {theirs}")
    return models


def _trial(where: str, strategy: str, params: dict[str, Any], named: dict[str, Any]) -> None:
    """Learn three landmarks with these parameters (the sensor's seed aside): a value the
    code refuses is a spec error naming the parameters the grid ``named``. A polling step
    is checked as a value (a robot is made with it) and the trial learns at the default
    step: a step fine for the run's own set would take the trial's tiny one forever."""
    params = {**params, "start": None}  # a start names one of the run's own landmarks
    opts = Run("", {**dict.fromkeys(_sensor_columns()), **params, "sensor_seed": 0}).options
    try:
        options = opts()
        sensor = options.pop("sensor", None)
        if options.get("delta") is not None and options.get("engine") == "polling":
            World(_TINY).robot(engine="polling", delta=options.pop("delta"))
        if sensor is None:
            learn(_TINY, strategy, **options)
        else:  # a noisy run may fail by chance: check its options without running it
            votes = options.pop("votes")
            Guard(World(_TINY, sensor=sensor).robot(**options), max_navigations=1, votes=votes)
    except (ValueError, LandmarkError) as e:
        shown = ", ".join(f"{k} = {v!r}" for k, v in named.items() if k != "start")
        raise StudyError(f"{where} {shown}: {e}") from None
