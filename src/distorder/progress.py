"""A minimal progress bar for long runs (learning, rendering), on stderr."""

from __future__ import annotations

import math
import sys
import time
from typing import TextIO


class Progress:
    """A progress bar on stderr, shown only for runs longer than ``delay`` seconds, only
    when stderr is a terminal and not ``quiet``."""

    def __init__(
        self,
        total: int | None,
        what: str,
        *,
        quiet: bool = False,
        stream: TextIO | None = None,
        delay: float = 2.0,
    ) -> None:
        self.stream = stream or sys.stderr
        self.enabled = not quiet and self.stream.isatty()
        self.total, self.what, self.delay = total, what, delay
        self.count = 0
        self.t0 = time.perf_counter()
        self._last = 0.0
        self._shown = False

    def update(self, n: int = 1) -> None:
        self.count += n
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self.t0 < self.delay or now - self._last < 0.1:
            return
        self._last = now
        self._shown = True
        el = now - self.t0
        if self.total:
            frac = min(1.0, self.count / self.total)
            bar = "#" * int(30 * frac)
            eta = el * (1 - frac) / frac if frac > 0 else math.inf
            line = (
                f"\r[{bar:<30}] {100 * frac:5.1f}% {self.count}/{self.total} {self.what}, "
                f"ETA {eta:4.0f}s"
            )
        else:
            line = f"\r{self.count} {self.what}, {el:.0f}s"
        self.stream.write(line)
        self.stream.flush()

    def close(self) -> None:
        if self._shown:
            self.stream.write("\n")
            self.stream.flush()
