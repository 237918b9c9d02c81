"""Counts in words, as every message and picture of distorder writes them (one place).

Examples
--------
>>> many(1, "navigation"), many(4060, "navigation")
('1 navigation', '4,060 navigations')
"""

from __future__ import annotations

__all__ = ["many"]


def many(k: int, noun: str) -> str:
    """``k`` of ``noun``, with thousands separators and the plural's ``s`` where it is one.

    Examples
    --------
    >>> many(0, "poll"), many(1, "Dask worker"), many(12345, "label")
    ('0 polls', '1 Dask worker', '12,345 labels')
    """
    return f"{k:,} {noun}" + ("" if k == 1 else "s")
