"""A study's results: a Parquet dataset, one row per run, committed atomically.

Rows are written in small files: each batch of finished runs goes to a hidden temporary
file, flushed to disk, then renamed to ``part-*.parquet`` (a rename is atomic), so a study
killed at any moment leaves whole files only: nothing half-written, nothing twice. Readers
(``pandas.read_parquet(DIR)``, pyarrow) skip names that begin with ``.`` or ``_``, so the
temporary files and the lock are invisible to them. The same study again skips the runs
whose ``run_id`` is already in a file. A lock file keeps two studies out of one folder.
Each file carries the study's name and description in its schema's metadata
(:func:`studies`). :func:`read_results` reads the rows as the study counts them: every file
checked (one that is no Parquet, or has other columns, is a :class:`StudyError` naming it),
each ``run_id`` once (a file copied twice counts once).

Examples
--------
>>> import tempfile
>>> folder = tempfile.mkdtemp()
>>> with Store(folder, {"strategy": "string", "n": "int64"}) as store:
...     _ = store.commit([{"run_id": "a1", "strategy": "walk", "n": 10, "error": None}])
...     sorted(store.ids())
['a1']
>>> import pandas
>>> pandas.read_parquet(folder)[["run_id", "strategy", "n", "triangles"]].to_dict("records")
[{'run_id': 'a1', 'strategy': 'walk', 'n': 10, 'triangles': nan}]
>>> import shutil; (part,) = Path(folder).glob("part-*.parquet")
>>> _ = shutil.copy(part, Path(folder) / "part-copy.parquet")
>>> read_results(folder, ["run_id"]).num_rows
1
>>> _ = (Path(folder) / "part-bad.parquet").write_text("x,y")
>>> read_results(folder)
Traceback (most recent call last):
...
distorder.study.spec.StudyError: .../part-bad.parquet: not a Parquet file of a study (...
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import uuid
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from .spec import RESULT_COLUMNS, StudyError

__all__ = [
    "META_KEY",
    "RESULT_COLUMNS",
    "Store",
    "committed_ids",
    "part_files",
    "read_results",
    "schema",
    "studies",
]

#: The key of a part file's schema metadata that holds the study's name and description.
META_KEY = b"distorder.study"


def schema(params: Mapping[str, str]) -> pa.Schema:
    """The rows' schema: ``run_id``, the parameter columns, then :data:`RESULT_COLUMNS`."""
    columns = {"run_id": "string", **params, **RESULT_COLUMNS}
    return pa.schema([(k, pa.type_for_alias(t)) for k, t in columns.items()])


def _unreadable(path: Path, e: Exception) -> StudyError:
    """The one line for a part file pyarrow cannot read."""
    why = str(e).splitlines()[0] if str(e) else type(e).__name__
    return StudyError(
        f"{path}: not a Parquet file of a study ({why}); move it out of {path.parent}"
    )


def part_files(directory: str | Path) -> list[tuple[Path, pa.Schema]]:
    """The ``part-*.parquet`` files of ``directory``, sorted by name, each with its schema;
    a file that is no Parquet, or whose columns differ from the first one's, is a
    :class:`StudyError` naming it."""
    out: list[tuple[Path, pa.Schema]] = []
    for f in sorted(Path(directory).glob("part-*.parquet")):
        try:
            have = pq.read_schema(f)
        except (pa.ArrowInvalid, OSError) as e:
            raise _unreadable(f, e) from None
        if out and not have.equals(out[0][1]):
            first = out[0][0].name
            diff = sorted(set(have.names) ^ set(out[0][1].names)) or ["the column types"]
            raise StudyError(
                f"{f}: its columns differ from {first}'s ({', '.join(diff)}): another study "
                "or version of distorder wrote it; move it out of the folder"
            )
        out.append((f, have))
    return out


def read_results(directory: str | Path, columns: list[str] | None = None) -> pa.Table:
    """The rows of every part file of ``directory`` (only ``columns``, if given; ``run_id``
    always), each ``run_id`` once (the first file's row, by file name), as the study
    counts them; a damaged file is a :class:`StudyError` naming it."""
    wanted = None if columns is None else ["run_id", *(c for c in columns if c != "run_id")]
    tables = []
    files = part_files(directory)
    for f, _ in files:
        try:
            tables.append(pq.read_table(f, columns=wanted))
        except (pa.ArrowInvalid, OSError) as e:
            raise _unreadable(f, e) from None
    if not tables:
        return pa.table({"run_id": pa.array([], pa.string())})
    table = pa.concat_tables(tables)
    first: dict[str, int] = {}
    for i, run in enumerate(table.column("run_id").to_pylist()):
        first.setdefault(run, i)
    return table if len(first) == len(table) else table.take(sorted(first.values()))


def studies(directory: str | Path) -> list[dict[str, str]]:
    """The ``name`` (and ``description``, if any) of each study whose rows ``directory``
    holds, each once, in the order of the files: read from the files' schema metadata
    (none from files written before distorder kept it there)."""
    out: list[dict[str, str]] = []
    for _, have in part_files(directory):
        raw = (have.metadata or {}).get(META_KEY)
        if raw is not None:
            study = json.loads(raw)
            if study not in out:
                out.append(study)
    return out


def committed_ids(directory: str | Path, rows: pa.Schema) -> set[str]:
    """The ``run_id`` of every run committed in ``directory`` (none if it has no part file
    or does not exist), after checking that its rows have the columns of ``rows`` (the
    schema of :func:`schema`): a folder another study wrote is refused, by name.

    Examples
    --------
    >>> import tempfile
    >>> d = tempfile.mkdtemp()
    >>> with Store(d, {"n": "int64"}) as store:
    ...     _ = store.commit([{"run_id": "a1", "n": 5}])
    >>> committed_ids(d, schema({"n": "int64"}))
    {'a1'}
    >>> committed_ids(d, schema({"seed": "int64"}))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    distorder.study.spec.StudyError: ...: its rows have other columns (n, seed): ...
    >>> import shutil; shutil.rmtree(d)
    """
    files = part_files(directory)
    if not files:
        return set()
    have = files[0][1]
    if not have.equals(rows):
        theirs, ours = set(have.names), set(rows.names)
        diff = sorted(theirs ^ ours) or ["the column types"]
        raise StudyError(
            f"{directory}: its rows have other columns ({', '.join(diff)}): another "
            "study or version of distorder wrote them; choose a new --out"
        )
    return set(read_results(directory, ["run_id"]).column("run_id").to_pylist())


class Store:
    """The Parquet dataset in ``directory`` (created if missing), locked while open; its
    files record the study's ``name`` and ``description`` (:func:`studies`)."""

    def __init__(
        self,
        directory: str | Path,
        params: Mapping[str, str],
        *,
        name: str | None = None,
        description: str | None = None,
    ) -> None:
        self.directory = Path(directory)
        self.schema = schema(params)
        study = {"name": name, "description": description}
        meta = {k: v for k, v in study.items() if v is not None}
        self._written = self.schema.with_metadata({META_KEY: json.dumps(meta)}) if meta else None
        try:
            self._created = not self.directory.exists()  # (left as it was if nothing came)
            self.directory.mkdir(parents=True, exist_ok=True)
            self._lock = open(self.directory / ".lock", "w")  # noqa: SIM115 (held while open)
        except OSError as e:
            raise StudyError(f"{directory}: cannot write ({e.strerror})") from None
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise StudyError(f"{directory}: another study is writing there") from None
        for stale in self.directory.glob(".part-*.tmp"):  # a killed study's unfinished file
            stale.unlink()
        try:
            self._ids = self._read_ids()
        except StudyError:
            self._lock.close()
            raise

    def _read_ids(self) -> set[str]:
        return committed_ids(self.directory, self.schema)

    def ids(self) -> set[str]:
        """The ``run_id`` of every run committed in the folder."""
        return set(self._ids)

    def commit(self, rows: Iterable[Mapping[str, Any]]) -> Path | None:
        """Write ``rows`` as one new file, atomically; returns its path (``None`` if no rows).
        A column a row does not name is null."""
        rows = list(rows)
        if not rows:
            return None
        names = self.schema.names
        table = pa.Table.from_pylist(
            [{k: r.get(k) for k in names} for r in rows], self._written or self.schema
        )
        name = f"part-{uuid.uuid4().hex}.parquet"
        tmp = self.directory / f".{name}.tmp"
        with open(tmp, "wb") as f:
            pq.write_table(table, f)
            f.flush()
            os.fsync(f.fileno())
        final = self.directory / name
        os.replace(tmp, final)
        self._ids.update(str(r["run_id"]) for r in rows)
        return final

    def close(self) -> None:
        """Release the folder's lock; a folder this store created and nothing was committed
        to (a scheduler that did not answer, an interrupt before the first run) is removed,
        so that no empty folder with a lock file is left behind."""
        self._lock.close()
        if self._created and not any(self.directory.glob("part-*.parquet")):
            (self.directory / ".lock").unlink(missing_ok=True)
            with contextlib.suppress(OSError):  # (not empty: something else was put there)
                self.directory.rmdir()

    def __enter__(self) -> Store:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
