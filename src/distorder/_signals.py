"""SIGTERM as an exception, where a command has something to undo before it ends (one
place: the study closes its cluster, a picture removes its unfinished file).

Examples
--------
>>> import os, signal
>>> class Stopped(BaseException): ...
>>> with sigterm_raises(Stopped) as caught:
...     try:
...         os.kill(os.getpid(), signal.SIGTERM)
...     except Stopped:
...         print("stopped, caught:", caught)
stopped, caught: True
>>> signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
True
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["sigterm_raises"]


@contextmanager
def sigterm_raises(error: type[BaseException]) -> Iterator[bool]:
    """While inside, SIGTERM (``kill``, ``timeout``, a batch system's end of a job) raises
    ``error`` instead of ending the process at once, if it would end it at once (its
    handler is the default) and this is the main thread (the only one Python runs signal
    handlers in). Yields whether it does; a handler someone else set stays as it is.
    """
    catch = (
        threading.current_thread() is threading.main_thread()
        and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    )

    def stop(signum: int, frame: object) -> None:
        raise error

    if catch:
        signal.signal(signal.SIGTERM, stop)
    try:
        yield catch
    finally:
        if catch:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
