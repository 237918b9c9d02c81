"""Progress bars for long runs (learning, rendering): tqdm on stderr, only on a terminal.

Examples
--------
>>> import io
>>> bar = progress(10, "navigations", stream=io.StringIO())  # not a terminal: silent
>>> bar.update(3)
>>> bar.close()
"""

from __future__ import annotations

import sys
from typing import Protocol, TextIO

from tqdm import tqdm

__all__ = ["Bar", "progress"]


class Bar(Protocol):
    """What a caller needs of a progress bar (tqdm's ``update`` and ``close``)."""

    def update(self, n: int = 1) -> object: ...

    def close(self) -> None: ...


def progress(
    total: int | None,
    what: str,
    *,
    quiet: bool = False,
    stream: TextIO | None = None,
    delay: float = 2.0,
) -> Bar:
    """A tqdm bar counting ``what`` on ``stream`` (stderr), with an ETA when ``total`` is
    known (a count and a rate otherwise). Shown only when the stream is a terminal and not
    ``quiet``, and only once the run has lasted ``delay`` seconds; it leaves no line behind.

    Examples
    --------
    >>> import io
    >>> class Terminal(io.StringIO):
    ...     def isatty(self):
    ...         return True
    >>> out = Terminal()
    >>> bar = progress(4, "navigations", stream=out, delay=0)
    >>> "0/4" in out.getvalue()  # drawn at once (delay 0), then as it goes, with an ETA
    True
    >>> bar.close()
    """
    out = stream or sys.stderr
    bar: Bar = tqdm(
        total=total,
        desc=what,
        unit="",
        file=out,
        disable=quiet or not out.isatty(),
        delay=delay,
        leave=False,
        dynamic_ncols=True,
        mininterval=0.1,
    )
    return bar
