"""A study's results: a Parquet dataset, one row per run, committed atomically.

Rows are written in small files: each batch of finished runs goes to a hidden temporary
file, flushed to disk, then renamed to ``part-*.parquet`` (a rename is atomic), so a study
killed at any moment leaves whole files only: nothing half-written, nothing twice. Readers
(``pandas.read_parquet(DIR)``, pyarrow) skip names that begin with ``.`` or ``_``, so the
temporary files and the lock are invisible to them. The same study again skips the runs
whose ``run_id`` is already in a file. A lock file keeps two studies out of one folder.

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
"""

from __future__ import annotations

import fcntl
import os
import uuid
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq

from .spec import RESULT_COLUMNS, StudyError

__all__ = ["RESULT_COLUMNS", "Store", "schema"]


def schema(params: Mapping[str, str]) -> pa.Schema:
    """The rows' schema: ``run_id``, the parameter columns, then :data:`RESULT_COLUMNS`."""
    columns = {"run_id": "string", **params, **RESULT_COLUMNS}
    return pa.schema([(k, pa.type_for_alias(t)) for k, t in columns.items()])


class Store:
    """The Parquet dataset in ``directory`` (created if missing), locked while open."""

    def __init__(self, directory: str | Path, params: Mapping[str, str]) -> None:
        self.directory = Path(directory)
        self.schema = schema(params)
        try:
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
        self._ids = self._read_ids()

    def _read_ids(self) -> set[str]:
        files = sorted(self.directory.glob("part-*.parquet"))
        if not files:
            return set()
        have = pq.read_schema(files[0])
        if not have.equals(self.schema):
            theirs, ours = set(have.names), set(self.schema.names)
            diff = sorted(theirs ^ ours) or ["the column types"]
            raise StudyError(
                f"{self.directory}: its rows have other columns ({', '.join(diff)}): another "
                "study or version of distorder wrote them; choose a new --out"
            )
        table = ds.dataset([str(f) for f in files], format="parquet").to_table(columns=["run_id"])
        return set(table.column("run_id").to_pylist())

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
        table = pa.Table.from_pylist([{k: r.get(k) for k in names} for r in rows], self.schema)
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
        """Release the folder's lock."""
        self._lock.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
