"""Reading landmark files (CSV and JSON) and the shipped samples, with input limits.

Every way a file can be wrong ends in one :class:`~distorder.world.landmark_set.LandmarkError`
line naming the file and the problem, before any work and within a bounded time and
memory: only regular files are opened (a FIFO or a device such as ``/dev/zero`` is
refused without reading), at most :data:`MAX_FILE_BYTES` are read, lines and fields are
bounded (:data:`MAX_LINE`, :data:`MAX_FIELD`), JSON nesting is bounded, and numbers are
parsed strictly (decimal notation only: no ``1_0``, ``nan``, ``inf`` or hexadecimal).
A UTF-8 byte-order mark is dropped; CSV may be separated by commas, semicolons or tabs
(in a file separated by semicolons or tabs, a decimal comma is read as a point).

Examples
--------
>>> L = parse_csv("\\ufeffname;x;y\\np;1;2\\nq;3;1\\nr;0;0\\n")
>>> L.labels, L["q"]
(('p', 'q', 'r'), (3.0, 1.0))
>>> parse_csv("x,y\\n1_0,2\\n3,1\\n0,0\\n")
Traceback (most recent call last):
...
distorder.world.landmark_set.LandmarkError: <csv>:2: '1_0' is not a number
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import stat
import sys
import unicodedata
from collections.abc import Iterable, Sequence
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

from .landmark_set import LandmarkError, Landmarks
from .position import validate, violation

__all__ = [
    "DELIMITERS",
    "LABEL_COLUMNS",
    "MAX_FIELD",
    "MAX_FILE_BYTES",
    "MAX_LINE",
    "SAMPLES",
    "WRITTEN_CHECKED",
    "as_written",
    "label_key",
    "load",
    "parse_csv",
    "parse_json",
    "read_stdin",
    "read_text",
    "sample",
]

MAX_FILE_BYTES = 64 * 2**20
"""The largest landmark file read (64 MiB, over a million landmarks)."""

MAX_LINE = 4096
"""The longest CSV line accepted, in characters."""

MAX_FIELD = 1000
"""The longest label or number accepted, in characters."""

DELIMITERS = (",", ";", "\t")
"""The CSV separators recognised, from the header line."""

LABEL_COLUMNS = ("label", "name", "id")
"""The CSV columns (JSON keys) a label is read from, the first present."""

THIRD_AXES = ("z",)
"""Columns (JSON keys) that give a landmark a third coordinate: refused, not dropped. The
landmarks lie in a plane, and the order of distances in space is not the order of their
shadows in it: ``(3, 0, 4)`` is as far from the origin as ``(5, 0, 0)``, its shadow
``(3, 0)`` nearer. Reading ``x`` and ``y`` alone would simulate another set without a
word."""


def _no_third_axis(names: Iterable[str], where: str, kind: str = "column") -> None:
    """Refuse a third coordinate (:data:`THIRD_AXES`) in one line naming it."""
    third = next((h.strip() for h in names if h.strip().lower() in THIRD_AXES), None)
    if third is not None:
        raise LandmarkError(
            f"{where}: {kind} {third!r} is a third coordinate, but landmarks lie in a plane "
            f"and dropping it would change their order of distances; remove the {kind} "
            "to use x and y alone"
        )


SAMPLES = {
    "european-capitals": "49 capitals of Europe and its neighbours, from Reykjavik to Baku: "
    "x = longitude, y = latitude in degrees (an equirectangular map), rounded to 0.01 degree",
}
"""The landmark sets shipped with distorder, by name, with what they are."""

DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
"""A number as a landmark file writes it: digits, a point, an exponent (no ``_``, no ``,``)."""
NONFINITE = {"nan", "inf", "infinity"}
"""The words (without sign, lower case) that Python reads as a float that is not finite."""
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029]")  # what could break a line


def number(value: Any, where: str) -> float:
    """A coordinate from a decimal string (or a JSON number's text), strictly: a
    :class:`~distorder.world.LandmarkError` naming ``where`` for anything else (``1_0``,
    ``2,5``, NaN, infinity, a number beyond the floats or too small for one).

    Examples
    --------
    >>> number(" -2.5e1 ", "row 2")
    -25.0
    >>> number("1_0", "row 3")
    Traceback (most recent call last):
    ...
    distorder.world.landmark_set.LandmarkError: row 3: '1_0' is not a number
    """
    if isinstance(value, bool) or not isinstance(value, str):  # as JSON spells it
        raise LandmarkError(f"{where}: {_as_json(value)} is not a number")
    text = value.strip()
    if len(text) > MAX_FIELD:
        raise LandmarkError(f"{where}: a number of {len(text)} characters is too long")
    if text.lower().lstrip("+-") in NONFINITE:
        raise LandmarkError(f"{where}: coordinate {text!r} is not finite")
    if not DECIMAL.fullmatch(text):
        hint = " (use a decimal point)" if re.fullmatch(r"[+-]?\d+,\d+", text) else ""
        raise LandmarkError(f"{where}: {text!r} is not a number{hint}")
    v = float(text)
    if math.isinf(v):
        raise LandmarkError(f"{where}: {text!r} is beyond the range of floats")
    if v == 0.0 and re.search(r"[1-9]", text.lower().split("e")[0]):
        raise LandmarkError(f"{where}: {text!r} is too small for a float (it would read as 0)")
    return v


def label_key(text: str) -> str:
    """A label in its one form: stripped, Unicode NFC (``é`` one code point however it was
    typed: macOS writes it as ``e`` and a combining accent). Labels read from files are
    kept so, and a label typed on the command line is looked up so.

    Examples
    --------
    >>> label_key(" e\u0301 ") == "\u00e9"
    True
    """
    return unicodedata.normalize("NFC", text.strip())


def _label(value: Any, where: str) -> str:
    if isinstance(value, bool) or not isinstance(value, str | int):
        raise LandmarkError(f"{where}: label {value!r} is not text")
    lab = label_key(str(value))
    if not lab:
        raise LandmarkError(f"{where}: empty label")
    if len(lab) > MAX_FIELD:
        raise LandmarkError(f"{where}: a label of {len(lab)} characters is too long")
    if _CONTROL.search(lab):
        raise LandmarkError(f"{where}: label {lab!r} contains a control character")
    return lab


def _names(header: str, delimiter: str) -> list[str]:
    return [h.strip().lower() for h in next(csv.reader([header], delimiter=delimiter), [])]


_GEOGRAPHIC = {"lon", "lng", "long", "longitude", "lat", "latitude"}


def _delimiter(header: str, source: str) -> str:
    for d in DELIMITERS:
        names = _names(header, d)
        if "x" in names and "y" in names:
            return d
    geographic = any(_GEOGRAPHIC.intersection(_names(header, d)) for d in DELIMITERS)
    hint = (
        "; to read longitude and latitude as plane coordinates (as the shipped samples do), "
        "name those columns x and y"
        if geographic
        else ""
    )
    raise LandmarkError(
        f"{source}: header must name columns 'x' and 'y', separated by commas, semicolons "
        f"or tabs (got {header[:80]!r}){hint}"
    )


def parse_csv(text: str, source: str = "<csv>") -> Landmarks:
    """Parse CSV with a header naming ``x`` and ``y`` and optionally ``label``, ``name`` or
    ``id`` (:data:`LABEL_COLUMNS`, the first present).

    The separator (comma, semicolon or tab) is the one that splits the header into
    ``x`` and ``y``; a leading byte-order mark and Excel's ``sep=;`` line are dropped. In a
    file separated by semicolons or tabs a decimal comma is read as a point (``1,5`` is
    1.5), as a spreadsheet writes numbers where the comma is the decimal mark.

    Raises
    ------
    LandmarkError
        Naming the file and line: no header, a missing or an extra field (empty fields
        after the last column, as spreadsheets write, are allowed), a bad number or label,
        or a line longer than :data:`MAX_LINE`.

    Examples
    --------
    >>> parse_csv("y,x\\n1,2\\n3,1\\n0,0\\n")["l1"]
    (2.0, 1.0)
    >>> parse_csv("x;y\\n1,5;0\\n4;0\\n0;2,25\\n")["l3"]
    (0.0, 2.25)
    """
    return _read_csv(text, source)[0]


Read = tuple[Landmarks, list[tuple[str, str]], list[str]]
"""What a file holds: the landmarks, their coordinates as written (for :func:`as_written`)
and the columns (JSON keys) it has that are not read, for :func:`load`'s notice."""


def _read_csv(text: str, source: str) -> Read:
    """:func:`parse_csv`, the coordinates as written and the columns not read."""
    text = _drop_separator_line(text.removeprefix("\ufeff"))
    lines = text.splitlines()
    for k, line in enumerate(lines, start=1):
        if len(line) > MAX_LINE:
            raise LandmarkError(f"{source}:{k}: line longer than {MAX_LINE} characters")
    first = next((k for k, line in enumerate(lines) if line.strip()), None)
    if first is None:
        raise LandmarkError(f"{source}: empty file")
    delim = _delimiter(lines[first], source)
    # universal newlines: a lone carriage return ends a line too (old Mac files), as in
    # splitlines above; a record is named by the line it starts on (a quoted field may
    # span lines)
    reader = csv.reader(io.StringIO(text, newline=None), delimiter=delim)
    rows: list[tuple[int, list[str]]] = []
    try:
        start = 1
        for r in reader:
            if any(c.strip() for c in r):
                rows.append((start, r))
            start = reader.line_num + 1
    except csv.Error as e:
        raise LandmarkError(f"{source}: not a CSV file ({e})") from None
    if rows and _unclosed_quote(text, delim):  # the last record ran on to the end of the file
        raise LandmarkError(
            f'{source}:{rows[-1][0]}: a quote (") opened on this line is never closed'
        )
    (_, head), body = rows[0], rows[1:]
    header = [h.strip().lower() for h in head]
    if "x" not in header or "y" not in header:  # a header spread over lines by quotes
        raise LandmarkError(f"{source}: header must name columns 'x' and 'y' (got {head!r})")
    twice = [h for h in ("x", "y", *LABEL_COLUMNS) if header.count(h) > 1]
    if twice:
        raise LandmarkError(f"{source}: the header names column {twice[0]!r} twice")
    _no_third_axis(head, source)
    ix, iy = header.index("x"), header.index("y")
    il = next((header.index(h) for h in LABEL_COLUMNS if h in header), None)
    ignored = [head[i].strip() for i, h in enumerate(header) if h and i not in (ix, iy, il)]
    pts: list[tuple[float, float]] = []
    written: list[tuple[str, str]] = []
    labs: list[str] = []
    width = max(i for i, h in enumerate(header) if h) + 1  # empty names after the last: none
    for k, row in body:
        where = f"{source}:{k}"
        if len(row) < width or any(c.strip() for c in row[width:]):
            # more fields than the header names: a decimal comma splits a number in two
            whole = sum(bool(re.fullmatch(r"[+-]?\d+", c.strip())) for c in row)
            hint = " (a decimal comma? use a decimal point)" if delim == "," and whole > 2 else ""
            raise LandmarkError(f"{where}: expected {width} fields, got {len(row)}{hint}")
        x, y = _decimal_point(row[ix], delim), _decimal_point(row[iy], delim)
        pts.append((number(x, where), number(y, where)))
        written.append((x.strip(), y.strip()))
        if il is not None:
            labs.append(_label(row[il], where))
    return Landmarks.from_points(pts, labs if il is not None else None), written, ignored


_DECIMAL_COMMA = re.compile(r"\s*[+-]?\d*,\d+(?:[eE][+-]?\d+)?\s*")
"""A number with a decimal comma and no point: ``1,5``, ``-0,25``, ``,5``, ``2,5e3``."""


def _decimal_point(field: str, delimiter: str) -> str:
    """A coordinate's text with its decimal comma made a point, in a file separated by
    semicolons or tabs: where the comma is the decimal mark, spreadsheets separate fields
    so, and a comma in such a field can mean nothing else; the same number, read as
    exactly as one written with a point. In a comma-separated file a comma in a quoted
    field may be a thousands separator (``"1,234"``), so it is left, and refused.

    Examples
    --------
    >>> _decimal_point("-1,25", ";"), _decimal_point("1,25", ","), _decimal_point("1.234,5", ";")
    ('-1.25', '1,25', '1.234,5')
    """
    if delimiter != "," and _DECIMAL_COMMA.fullmatch(field):
        return field.replace(",", ".")
    return field


_SEPARATOR_LINE = re.compile(r"(?:[ \t]*(?:\r\n|\r|\n))*[ \t]*sep=[,;\t][ \t]*(?:\r\n|\r|\n)", re.I)
"""Excel's first line ``sep=;`` (or ``sep=,``, a tab): the separator named, not a header."""


def _drop_separator_line(text: str) -> str:
    """``text`` without Excel's ``sep=`` line, blank in its place so that every line keeps
    its number (the header's own separator is the one read)."""
    m = _SEPARATOR_LINE.match(text)
    if m is None:
        return text
    return "\n" * len(re.findall(r"\r\n|\r|\n", m.group())) + text[m.end() :]


def _unclosed_quote(text: str, delimiter: str) -> bool:
    """Whether ``text`` ends inside a quoted field: the lenient reader took the rest of the
    file into that field (and the row was then one field short, a puzzling message); the
    strict one says so at the end of the data. Quotes come in pairs but for a stray one
    inside a field (``x"y``, read as written), so only an odd count is read again."""
    if text.count('"') % 2 == 0:
        return False
    try:
        for _ in csv.reader(io.StringIO(text, newline=None), delimiter=delimiter, strict=True):
            pass
    except csv.Error as e:
        return "end of data" in str(e)
    return False


class _Number(str):
    """The text of a JSON number, kept for :func:`_number` to parse strictly."""


_SHOWN = 60
"""At most this many characters of a JSON value are quoted in a message."""


def _as_json(value: Any) -> str:
    """A JSON value in a message as the file wrote it: its numbers as their text (a
    :class:`_Number` is a ``str``, which ``json.dumps`` quoted: ``["1"]`` for ``[1]``),
    cut at :data:`_SHOWN` characters.

    Examples
    --------
    >>> _as_json([_Number("1"), {"v": _Number("1.50")}, "a", None, True])
    '[1, {"v": 1.50}, "a", null, true]'
    >>> _as_json([_Number("1")] * 40)
    '[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,...'
    """

    def text(v: Any) -> str:
        if isinstance(v, _Number):
            return str(v)
        if isinstance(v, list):
            return "[" + ", ".join(map(text, v)) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(k)}: {text(x)}" for k, x in v.items()) + "}"
        return json.dumps(v)

    out = text(value)
    return out if len(out) <= _SHOWN else out[: _SHOWN - 3] + "..."


def _constant(name: str) -> Any:
    return _Number(name)


class _DuplicateKey(Exception):
    """A JSON object names a key twice (``json`` would keep the last silently)."""


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


def parse_json(text: str, source: str = "<json>") -> Landmarks:
    """Parse ``{"landmarks": [{"label": ..., "x": ..., "y": ...}, ...]}`` (label optional;
    ``name`` or ``id`` serve as the label too, :data:`LABEL_COLUMNS`).

    Raises
    ------
    LandmarkError
        Naming the file and the entry: malformed or too deeply nested JSON, a missing or
        bad coordinate, a bad label.

    Examples
    --------
    >>> parse_json('{"landmarks": [{"x": 0, "y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}')
    Landmarks(n=3, labels=['l1', 'l2', 'l3'])
    """
    return _read_json(text, source)[0]


def _read_json(text: str, source: str) -> Read:
    """:func:`parse_json`, the coordinates as written and the keys not read."""
    text = text.removeprefix("\ufeff")
    if not text.strip():
        raise LandmarkError(f"{source}: empty file")
    try:
        doc = json.loads(
            text,
            parse_float=_Number,
            parse_int=_Number,
            parse_constant=_constant,
            object_pairs_hook=_unique_keys,
        )
    except _DuplicateKey as e:
        raise LandmarkError(f"{source}: key {e.args[0]!r} given twice in one object") from None
    except json.JSONDecodeError as e:
        raise LandmarkError(f"{source}: malformed JSON ({e.msg} at line {e.lineno})") from None
    except RecursionError:
        raise LandmarkError(f"{source}: JSON nested too deeply") from None
    items = doc.get("landmarks") if isinstance(doc, dict) else None
    if not isinstance(items, list):
        raise LandmarkError(f"{source}: expected an object with a list 'landmarks'")
    pts: list[tuple[float, float]] = []
    written: list[tuple[str, str]] = []
    labs: list[str] = []
    ignored: dict[str, None] = {}
    for k, item in enumerate(items):
        where = f"{source}: landmarks[{k}]"
        if not isinstance(item, dict) or "x" not in item or "y" not in item:
            raise LandmarkError(f"{where}: expected an object with 'x' and 'y'")
        _no_third_axis(map(str, item), where, "key")
        for key in ("x", "y"):
            if not isinstance(item[key], _Number):  # a string, though it spells a number
                raise LandmarkError(f"{where}: {key} is {_as_json(item[key])}, not a number")
        pts.append((number(item["x"], where), number(item["y"], where)))
        written.append((str(item["x"]).strip(), str(item["y"]).strip()))
        named = next((c for c in LABEL_COLUMNS if item.get(c) is not None), None)
        labs.append(f"l{k + 1}" if named is None else _label(item[named], where))
        ignored.update(dict.fromkeys(str(x) for x in item if x not in ("x", "y", named)))
    return Landmarks.from_points(pts, labs), written, list(ignored)


def read_text(path: str | Path) -> str:
    """The text of a regular file or a pipe (``<(distorder random 10)``, a named FIFO) of
    at most :data:`MAX_FILE_BYTES`, as UTF-8.

    Raises
    ------
    LandmarkError
        For a missing file, a directory, a device (never opened), a file too large,
        unreadable, or not UTF-8.

    Examples
    --------
    >>> read_text("/dev/null")
    Traceback (most recent call last):
    ...
    distorder.world.landmark_set.LandmarkError: /dev/null: not a regular file
    """
    p = Path(path)
    try:
        st = os.stat(p)
        if stat.S_ISDIR(st.st_mode):
            raise LandmarkError(f"{p}: is a directory, not a landmark file")
        if stat.S_ISFIFO(st.st_mode):
            data = _read_pipe(p)
        elif not stat.S_ISREG(st.st_mode):
            raise LandmarkError(f"{p}: not a regular file")
        elif st.st_size > MAX_FILE_BYTES:
            raise LandmarkError(f"{p}: {st.st_size:,} bytes; at most {MAX_FILE_BYTES:,} are read")
        else:
            with open(p, "rb") as f:
                data = f.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise LandmarkError(f"{p}: no such file") from None
    except OSError as e:
        raise LandmarkError(f"{p}: cannot read ({e.strerror or e.__class__.__name__})") from None
    return _text(data, str(p))


def _read_pipe(p: Path) -> bytes:
    """A pipe's bytes, up to one more than :data:`MAX_FILE_BYTES`: opened without waiting
    for a writer (a named FIFO nobody writes to would make ``open`` wait for ever), then
    read as usual, which ends at once with nothing if no writer has it open."""
    fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK)
    try:
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb") as f:
            fd = -1
            return f.read(MAX_FILE_BYTES + 1)
    finally:
        if fd >= 0:
            os.close(fd)


def _text(data: bytes, name: str) -> str:
    """``data`` (read up to one byte more than :data:`MAX_FILE_BYTES`) as UTF-8 text."""
    if len(data) > MAX_FILE_BYTES:
        raise LandmarkError(f"{name}: more than {MAX_FILE_BYTES:,} bytes")
    if data.startswith((b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff")):
        raise LandmarkError(f"{name}: UTF-32 text; save it as CSV UTF-8")
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise LandmarkError(
            f"{name}: UTF-16 text (a spreadsheet's 'Unicode text'); save it as CSV UTF-8"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = len(re.findall(rb"\r\n|\r|\n", data[: e.start])) + 1  # as splitlines counts
        raise LandmarkError(
            f"{name}:{line}: not UTF-8 text (byte {e.start}: {data[e.start : e.start + 1]!r}); "
            "save it as UTF-8"
        ) from None


def read_stdin() -> str:
    """Standard input's text (the landmark file ``-``), as :func:`read_text` reads a file.

    Raises
    ------
    LandmarkError
        If standard input is a terminal (nothing was piped in: reading would wait for
        typing), too large, or not UTF-8.
    """
    stream = sys.stdin
    if stream is None or stream.closed:
        raise LandmarkError("-: reads the landmarks from standard input, which is closed")
    if stream.isatty():
        raise LandmarkError(
            "-: reads the landmarks from standard input, which is a terminal: pipe them in "
            "(distorder random 10 | distorder learn -)"
        )
    return _text(stream.buffer.read(MAX_FILE_BYTES + 1), "<stdin>")


def load(path: str | Path, *, check: bool = True, quiet: bool = True) -> Landmarks:
    """Load landmarks from a CSV or JSON file and (by default) validate them (unless
    ``quiet``, a large set shows the check's progress bar on a terminal, and a line on
    standard error names the columns, or JSON keys, that are not read).

    ``sample:NAME`` loads the shipped set :func:`sample` ``(NAME)`` instead, and ``-``
    reads standard input (:func:`read_stdin`; a file named ``-`` is ``./-``). A file is
    read as JSON when its name ends in ``.json`` or its text starts with ``{``.

    Raises
    ------
    LandmarkError
        With a one-line message naming the file and the problem.

    Examples
    --------
    >>> load("sample:european-capitals")["Paris"]
    (2.35, 48.86)
    """
    if isinstance(path, str) and path.startswith("sample:") and not Path(path).exists():
        return sample(path.removeprefix("sample:"))
    if isinstance(path, str) and not path.strip():
        raise LandmarkError("the landmark file's name is empty")  # Path("") is "."
    if path == "-":
        p, text = Path("<stdin>"), read_stdin()
    else:
        p = Path(path)
        text = read_text(p)
    json_file = p.suffix.lower() == ".json" or text.removeprefix("\ufeff").lstrip().startswith("{")
    L, written, ignored = (_read_json if json_file else _read_csv)(text, str(p))
    if check:
        _validate_as_written(validate(L, source=str(p), quiet=quiet), written, str(p))
    if ignored and not quiet:
        print(f"distorder: {_not_read(str(p), ignored, json_file)}", file=sys.stderr)
    return L


def _not_read(source: str, ignored: Sequence[str], json_file: bool) -> str:
    """The notice of what a file has that is not read (a notice, not an error: a file may
    carry notes beside the coordinates).

    Examples
    --------
    >>> _not_read("l.csv", ["note", "name"], False)
    "l.csv: columns 'note', 'name' not read (distorder reads x, y and the first of label, name, id)"
    """
    kind = ("key" if json_file else "column") + ("s" if len(ignored) > 1 else "")
    names = ", ".join(repr(x) for x in ignored)
    first = ", ".join(LABEL_COLUMNS)
    return f"{source}: {kind} {names} not read (distorder reads x, y and the first of {first})"


def as_written(L: Landmarks, written: Sequence[tuple[str, str]]) -> Landmarks | None:
    """The landmarks at their ``written`` decimal coordinates, all scaled by one factor (the
    least common multiple of their denominators, a divisor of a power of ten) to integers,
    moved to the first landmark and divided by their common factor: integers that are exact
    floats (a similar set: it has the same collinear, equidistant and cocircular landmarks);
    None where every written value is its float
    already (nothing was rounded), or where the scaled integers are too large to be floats
    exactly (about 16 significant digits), or for more than :data:`WRITTEN_CHECKED`.

    A file's decimals are read as the nearest binary floats (``0.3`` is
    ``0.299999999999999988898...``), on which everything is decided exactly; a uniform
    scale changes no collinearity, equidistance or cocircularity, so this set decides
    general position as written.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (0.1, 0.3), (1, 3)])
    >>> as_written(L, [("0", "0"), ("0.1", "0.3"), ("1", "3")]).points()  # collinear
    [(0.0, 0.0), (1.0, 3.0), (10.0, 30.0)]
    >>> big = Landmarks.from_points([(0, 0), (3e155, 4e155), (5e155, 0)])  # isosceles
    >>> as_written(big, [("0", "0"), ("3e155", "4e155"), ("5e155", "0")]).points()
    [(0.0, 0.0), (3.0, 4.0), (5.0, 0.0)]
    >>> exact = Landmarks.from_points([(0, 0), (0.5, 0.25), (1, 3)])
    >>> as_written(exact, [("0", "0"), ("0.5", "0.25"), ("1", "3")]) is None  # binary already
    True
    """
    if len(written) > WRITTEN_CHECKED:
        return None
    # a zero is 0 (Fraction("0e-30000000") would compute 10**30000000); any other written
    # number has an exponent within about 330 of its float's, or it was refused
    exact = [
        (Fraction(a) if x else Fraction(0), Fraction(b) if y else Fraction(0))
        for (a, b), (x, y) in zip(written, L.points(), strict=True)
    ]
    pairs = zip(L.points(), exact, strict=True)
    if all(Fraction(x) == a and Fraction(y) == b for (x, y), (a, b) in pairs):
        return None
    scale = math.lcm(*(v.denominator for pair in exact for v in pair))
    ints = [(int(a * scale), int(b * scale)) for a, b in exact]
    # moved to the first and divided by the integers' common factor, which changes no
    # predicate either (3e155, 4e155 and 5e155 are 3, 4 and 5), so that more of them fit
    ox, oy = ints[0]
    ints = [(a - ox, b - oy) for a, b in ints]
    g = math.gcd(*(v for pair in ints for v in pair)) or 1
    ints = [(a // g, b // g) for a, b in ints]
    if max(max(abs(a), abs(b)) for a, b in ints) > 2**53:
        return None
    return Landmarks.from_points([(float(a), float(b)) for a, b in ints], L.labels)


WRITTEN_CHECKED = 20_000
"""The most landmarks whose general position :func:`load` also checks as written (a second
``O(n^2 log n)`` check, about 4 s of CPU at 20,000; `benchmarks/bench_validation.py`)."""


def _validate_as_written(L: Landmarks, written: Sequence[tuple[str, str]], source: str) -> None:
    """Refuse a set in general position as read (the floats) but not as written: a grid of
    beacons spaced 0.3 apart is one, and its readings would tie where the simulation's
    do not."""
    scaled = as_written(L, written)
    found = None if scaled is None else violation(scaled)
    if found is not None:
        raise LandmarkError(
            f"{source}: as written, {found.message}, though their nearest binary floats, "
            "which distorder reads, are not: move them, or write the floats themselves"
        )


def sample(name: str) -> Landmarks:
    """A real-world landmark set shipped with distorder (see :data:`SAMPLES`), validated.

    Examples
    --------
    >>> L = sample("european-capitals")
    >>> len(L), L["Paris"]
    (49, (2.35, 48.86))
    """
    if name not in SAMPLES:
        raise LandmarkError(f"unknown sample {name!r}; choose one of {', '.join(SAMPLES)}")
    text = resources.files("distorder.world").joinpath("data", f"{name}.csv").read_text()
    L, written, _ = _read_csv(text, f"sample:{name}")
    _validate_as_written(validate(L, source=f"sample:{name}"), written, f"sample:{name}")
    return L
