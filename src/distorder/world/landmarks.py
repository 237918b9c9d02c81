"""Labelled landmarks, one import away: the value type, files, general position, layouts.

The code lives in four modules, re-exported here (and from :mod:`distorder.world`):

- :mod:`~distorder.world.landmark_set`: :class:`Landmarks`, :class:`LandmarkError`, labels
  and the two text forms (CSV, JSON) it is written in;
- :mod:`~distorder.world.landmark_files`: reading CSV and JSON files with input limits,
  and the shipped samples;
- :mod:`~distorder.world.position`: general position (Section II-A), decided exactly;
- :mod:`~distorder.world.layouts`: random layouts in general position, the demo's set.

Examples
--------
>>> L = generate(20, seed=3)
>>> validate(L) is L
True
"""

from .landmark_files import (
    DELIMITERS,
    LABEL_COLUMNS,
    MAX_FIELD,
    MAX_FILE_BYTES,
    MAX_LINE,
    SAMPLES,
    WRITTEN_CHECKED,
    as_written,
    label_key,
    load,
    parse_csv,
    parse_json,
    read_stdin,
    read_text,
    sample,
)
from .landmark_set import FORMATS, LandmarkError, Landmarks, as_landmarks, default_labels
from .layouts import LAYOUTS, MAX_GENERATED, check_count, default_landmarks, generate
from .position import (
    BRUTE_FORCE_LIMIT,
    MAX_COORDINATE,
    Violation,
    find_collinear,
    find_empty_cocircular,
    find_equidistant,
    find_shared_position,
    integer_frame,
    validate,
    violation,
)

__all__ = [
    "BRUTE_FORCE_LIMIT",
    "DELIMITERS",
    "FORMATS",
    "LABEL_COLUMNS",
    "LAYOUTS",
    "MAX_COORDINATE",
    "MAX_FIELD",
    "MAX_FILE_BYTES",
    "MAX_GENERATED",
    "MAX_LINE",
    "SAMPLES",
    "WRITTEN_CHECKED",
    "LandmarkError",
    "Landmarks",
    "Violation",
    "as_landmarks",
    "as_written",
    "check_count",
    "default_labels",
    "default_landmarks",
    "find_collinear",
    "find_empty_cocircular",
    "find_equidistant",
    "find_shared_position",
    "generate",
    "integer_frame",
    "label_key",
    "load",
    "parse_csv",
    "parse_json",
    "read_stdin",
    "read_text",
    "sample",
    "validate",
    "violation",
]
