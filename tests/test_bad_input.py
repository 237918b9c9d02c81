"""Every class of bad landmark input: exit 2, one line naming the problem, no traceback,
within two seconds, through ``validate`` and ``learn`` alike; and the near-misses that
must be accepted (a byte-order mark, semicolons, tabs)."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder.cli import main
from distorder.world.landmarks import (
    MAX_FILE_BYTES,
    MAX_LINE,
    LandmarkError,
    Landmarks,
    load,
)

GOOD = "label,x,y\na,0,0\nb,4,0\nc,1,3\n"


def _text(content: str | bytes, name: str = "l.csv") -> Callable[[Path], Path]:
    def make(d: Path) -> Path:
        p = d / name
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content, encoding="utf-8")
        return p

    return make


def _json(doc: object) -> Callable[[Path], Path]:
    return _text(json.dumps(doc), "l.json")


def _big_integer_x(digits: int) -> Callable[[Path], Path]:
    rest = '"y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}'
    return _text('{"landmarks": [{"x": ' + "9" * digits + ", " + rest, "l.json")


def _points(*xy: tuple[str, str]) -> Callable[[Path], Path]:
    return _text("x,y\n" + "".join(f"{x},{y}\n" for x, y in xy))


def _symlink_to_dev_zero(d: Path) -> Path:
    p = d / "zero.csv"
    p.symlink_to("/dev/zero")
    return p


def _fifo(d: Path) -> Path:
    p = d / "pipe.csv"
    os.mkfifo(p)
    return p


def _directory(d: Path) -> Path:
    p = d / "folder.csv"
    p.mkdir()
    return p


def _too_large(d: Path) -> Path:
    p = d / "huge.csv"
    with open(p, "wb") as f:  # sparse: no disk used
        f.write(b"x,y\n")
        f.truncate(MAX_FILE_BYTES + 1)
    return p


def _long_line(d: Path) -> Path:
    p = d / "line.csv"
    with open(p, "w") as f:
        f.write("x,y,label\n0,0,")
        f.write("a" * (50 * 2**20))
        f.write("\n")
    return p


_NEST = 200_000

BAD: dict[str, tuple[Callable[[Path], Path], str]] = {
    "missing file": (lambda d: d / "absent.csv", "no such file"),
    "directory": (_directory, "is a directory"),
    "symlink to /dev/zero": (_symlink_to_dev_zero, "not a regular file"),
    "fifo nobody writes to": (_fifo, "empty file"),  # read at once, not waited on
    "file over the size cap": (_too_large, "at most"),
    "50 MB single line": (_long_line, f"longer than {MAX_LINE}"),
    "1 MB label": (_text("label,x,y\n" + "a" * 2**20 + ",0,0\nb,1,0\nc,0,1\n"), "longer"),
    "long label": (_text("label,x,y\n" + "a" * 1500 + ",0,0\nb,1,0\nc,0,1\n"), "too long"),
    "empty file": (_text(""), "empty file"),
    "a JSON key twice": (
        _text(
            '{"landmarks": [{"x": 0, "y": 0}, {"x": 4, "y": 0}, {"x": 1, "y": 3}],'
            ' "landmarks": []}',
            "l.json",
        ),
        "key 'landmarks' given twice",
    ),
    "blank lines only": (_text("\n  \n\n"), "empty file"),
    "not UTF-8": (_text(b"x,y\n\xff\xfe,1\n"), "not UTF-8"),
    "binary": (_text(bytes(range(256)) * 4), "not UTF-8"),
    "Latin-1, line named": (
        _text("label,x,y\na,0,0\n\u00fc,1,0\n".encode("latin-1")),
        ":3: not UTF-8",
    ),
    "UTF-16 (a spreadsheet's Unicode text)": (_text("x,y\n0,0\n".encode("utf-16")), "UTF-16"),
    "NUL in a number": (_text("x,y\n0\x00,0\n1,0\n0,1\n"), "not a number"),
    "no header": (_text("1,2\n3,4\n5,6\n"), "header"),
    "header without y": (_text("x,z\n1,2\n3,4\n5,6\n"), "header"),
    "pipe delimiter": (_text("x|y\n1|2\n3|4\n5|6\n"), "semicolons or tabs"),
    "too few fields": (_text("x,y\n0,0\n1\n0,1\n"), "expected 2 fields"),
    "an extra field": (_text("x,y,label\n0,0,a\n3,1,b,c\n1,2,d\n"), "expected 3 fields, got 4"),
    "decimal commas in a comma CSV": (_text("x,y\n1,5,2,5\n1,0\n0,1\n"), "decimal point"),
    "underscore in a number": (_points(("1_0", "0"), ("1", "0"), ("0", "1")), "'1_0'"),
    "hexadecimal": (_points(("0x10", "0"), ("1", "0"), ("0", "1")), "'0x10'"),
    "non-ASCII digits": (_points(("\u0661\u0662", "0"), ("1", "0"), ("0", "1")), "not a number"),
    "line separator in a label": (
        _text("label,x,y\na\u2028b,0,0\nb,1,0\nc,0,1\n"),
        "control character",
    ),
    "collinear as written in decimals": (
        _points(("0", "0"), ("0.1", "0.3"), ("1", "3"), ("5", "1")),
        "as written, landmarks l1, l2, l3 are collinear",
    ),
    "a grid of beacons 0.5 apart, turned": (  # steps (-0.4, 0.3) and (0.3, 0.4)
        _text(
            "x,y\n0.1,0.7\n-0.3,1.0\n-0.7,1.3\n0.4,1.1\n0.0,1.4\n-0.4,1.7\n0.7,1.5\n0.3,1.8\n"
            "-0.1,2.1\n"
        ),
        "as written",
    ),
    "equidistant as written in decimals": (
        _points(("0", "0"), ("0.3", "0.4"), ("0.5", "0"), ("2", "7")),
        "as written, landmark l1 is equidistant from l2, l3",
    ),
    "equidistant as written at 1e155 (a fuzz run's; its integers were past 2^53)": (
        _points(("0", "0"), ("3e155", "4e155"), ("5e155", "0")),
        "as written, landmark l1 is equidistant from l2, l3",
    ),
    "collinear as written 1e15 away": (
        _points(("1e15", "0"), ("1000000000000000.1", "0.3"), ("1000000000000001", "3")),
        "as written, landmarks l1, l2, l3 are collinear",
    ),
    "Latin-1 in an old Mac file, line named": (_text(b"x,y\r0,0\r1,\xfc\r"), ":3: not UTF-8"),
    "a bad number after a field over two lines": (
        _text('label,x,y,note\na,0,0,"one\ntwo"\nb,4,0,x\nc,zz,3,y\n'),
        ":5: 'zz' is not a number",  # the line it is on, not the record's number
    ),
    "UTF-32": (_text("x,y\n0,0\n".encode("utf-32")), "UTF-32"),
    "a bad number after Excel's sep= line, its line named": (
        _text("sep=;\nx;y\n0;0\n1;zz\n0;1\n"),
        ":4: 'zz' is not a number",
    ),
    "a quote never closed, its line named": (  # it said ':3: expected 3 fields, got 1'
        _text('label,x,y\na,0,0\n"b,4,0\nc,1,3\n'),
        ':3: a quote (") opened on this line is never closed',
    ),
    "longitude and latitude": (
        _text("name,lon,lat\nOslo,10.75,59.91\nRiga,24.1,56.95\nBern,7.45,46.95\n"),
        "name those columns x and y",
    ),
    "a third coordinate, z": (
        _text("id,x,y,z\na,0,0,0\nb,4,0,0\nc,1,3,7\n"),
        "column 'z' is a third coordinate",
    ),
    "a third coordinate, Z in JSON": (
        _json({"landmarks": [{"x": 0, "y": 0, "Z": 1}, {"x": 4, "y": 0}, {"x": 1, "y": 3}]}),
        "landmarks[0]: key 'Z' is a third coordinate",
    ),
    "a column named twice": (_text("x,x,y\n0,1,0\n4,5,0\n1,2,3\n"), "names column 'x' twice"),
    "one label typed two ways (NFC, NFD)": (
        _text("label,x,y\n\u00e9,0,0\ne\u0301,4,0\nb,1,3\n"),
        "duplicate label",
    ),
    "a JSON string for a number": (
        _text('{"landmarks": [{"x": "0", "y": 0}, {"x": 4, "y": 0}, {"x": 1, "y": 3}]}', "l.json"),
        'x is "0", not a number',
    ),
    "nan": (_points(("nan", "0"), ("1", "0"), ("0", "1")), "not finite"),
    "inf": (_points(("0", "-inf"), ("1", "0"), ("0", "1")), "not finite"),
    "beyond floats": (_points(("1e400", "0"), ("1", "0"), ("0", "1")), "range of floats"),
    "below floats": (_points(("1e-400", "0"), ("1", "0"), ("0", "1")), "too small"),
    # a decimal comma is read in a semicolon file, a thousands point with it is not
    "a thousands point and a decimal comma": (
        _text("x;y\n1.234,5;0\n1;0\n0;1\n"),
        "'1.234,5' is not a number",
    ),
    "a quoted comma in a comma CSV (a thousands separator?)": (
        _text('x,y\n"1,234",0\n1,0\n0,1\n'),
        "'1,234' is not a number (use a decimal point)",
    ),
    "collinear as written in decimal commas": (  # read exactly as with points
        _text("x;y\n0;0\n0,1;0,3\n1;3\n5;1\n"),
        "as written, landmarks l1, l2, l3 are collinear",
    ),
    "a 2000-digit number": (_points(("1" * 2000, "0"), ("1", "0"), ("0", "1")), "too long"),
    "text": (_points(("foo", "0"), ("1", "0"), ("0", "1")), "'foo' is not a number"),
    "empty label": (_text("label,x,y\n,0,0\nb,1,0\nc,0,1\n"), "empty label"),
    "control character in a label": (_text('label,x,y\n"a\nb",0,0\nb,1,0\nc,0,1\n'), "control"),
    "duplicate label": (_text("label,x,y\na,0,0\nb,1,0\na,0,1\n"), "duplicate label 'a'"),
    "two landmarks": (_points(("0", "0"), ("1", "0")), "at least 3"),
    "shared position": (_points(("0", "0"), ("1", "0"), ("0", "0"), ("3", "3")), "share"),
    "collinear": (_points(("0", "0"), ("1", "1"), ("2", "2"), ("5", "0")), "collinear"),
    "equidistant": (_points(("0", "0"), ("3", "4"), ("5", "0"), ("9", "7")), "equidistant"),
    "cocircular": (_points(("0", "0"), ("4", "0"), ("0", "2"), ("4", "2")), "cocircular"),
    "equidistant at 1e300": (
        _points(("0", "0"), ("3e300", "1e300"), ("1e300", "3e300"), ("2.5e300", "2.6e300")),
        "landmark l1 is equidistant from l2, l3",
    ),
    "coordinates near 1e308": (
        _points(("0", "0"), ("1e308", "1e307"), ("3e307", "1.1e308"), ("-1e308", "5e307")),
        "out of range",
    ),
    "malformed JSON": (_text("{not json", "l.json"), "malformed JSON"),
    "JSON nested 200,000 deep": (_text("[" * _NEST + "]" * _NEST, "l.json"), "nested too deeply"),
    "JSON not an object": (_json([1, 2, 3]), "'landmarks'"),
    "JSON landmarks not a list": (_json({"landmarks": {"x": 1}}), "'landmarks'"),
    "JSON entry not an object": (_json({"landmarks": [1, 2, 3]}), "'x' and 'y'"),
    "JSON missing y": (_json({"landmarks": [{"x": 1}] * 3}), "'x' and 'y'"),
    "JSON boolean coordinate": (
        _json({"landmarks": [{"x": True, "y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}),
        "not a number",
    ),
    "JSON list coordinate, echoed as written": (
        _json({"landmarks": [{"x": [1], "y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}),
        "landmarks[0]: x is [1], not a number",  # it said ["1"]
    ),
    "JSON object coordinate, echoed as written": (
        _text(
            '{"landmarks": [{"x": 0, "y": {"v": 1.50}}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}',
            "l.json",
        ),
        'landmarks[0]: y is {"v": 1.50}, not a number',
    ),
    "JSON object label": (
        _json({"landmarks": [{"label": {}, "x": 0, "y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}),
        "not text",
    ),
    "JSON NaN": (
        _text('{"landmarks": [{"x": NaN, "y": 0}, {"x": 1, "y": 0}, {"x": 0, "y": 1}]}', "l.json"),
        "not finite",
    ),
    "JSON 400-digit integer": (_big_integer_x(400), "range of floats"),
    "JSON 5000-digit integer": (_big_integer_x(5000), "too long"),
}


@pytest.mark.parametrize("command", ["validate", "learn"])
@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_is_one_line_and_exit_2_within_two_seconds(name, command, tmp_path, capsys):
    make, expected = BAD[name]
    path = make(tmp_path)
    argv = ["validate", str(path)] if command == "validate" else ["learn", str(path)]
    if command == "learn":
        argv += ["--strategy", "walk", "--quiet"]
    start = time.perf_counter()
    code = main(argv)
    elapsed = time.perf_counter() - start
    out, err = capsys.readouterr()
    assert code == 2, (name, out, err)
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("distorder: error: "), (name, err)
    assert "Traceback" not in err and expected in lines[0], (name, err)
    assert elapsed < 2.0, (name, elapsed)  # a failure bound, not a benchmark


def test_bad_input_raises_landmark_error_from_the_api(tmp_path):
    for k, (name, (make, expected)) in enumerate(sorted(BAD.items())):
        folder = tmp_path / str(k)
        folder.mkdir()
        with pytest.raises(LandmarkError) as e:
            load(make(folder))
        assert expected in str(e.value) and "\n" not in str(e.value), (name, str(e.value))


ACCEPTED = {
    "byte-order mark": "\ufeff" + GOOD,
    "byte-order mark, semicolons": "\ufeff" + GOOD.replace(",", ";"),
    "tabs": GOOD.replace(",", "\t"),
    # where the comma is the decimal mark, spreadsheets separate by semicolons (or tabs)
    "semicolons and decimal commas": "label;x;y\na;0,0;-0,0\nb;4,00;0\nc;1;3,0\n",
    "tabs and decimal commas": "label\tx\ty\na\t,0\t0\nb\t4,0e0\t0\nc\t1,0\t3\n",
    "spaces around fields": GOOD.replace(",", " , "),
    "CRLF line ends": GOOD.replace("\n", "\r\n"),
    "CR line ends (old Mac)": GOOD.replace("\n", "\r"),
    "name column": GOOD.replace("label", "name"),
    "id column": GOOD.replace("label", "id"),
    "a zero with a long exponent": GOOD.replace("a,0,0", "a,0e-30000000,0"),  # it hung
    "quoted header": GOOD.replace("label,x,y", '"label","x","y"'),
    # Excel's first line naming the separator (it wrote: header must name columns 'x' and 'y')
    "Excel's sep=; line": "sep=;\r\n" + GOOD.replace(",", ";").replace("\n", "\r\n"),
    "Excel's sep=, line after a byte-order mark": "\ufeffsep=,\n" + GOOD,
    "a column that is not a coordinate": GOOD.replace("label,x,y", "label,x,y,note")
    .replace(",0\n", ",0,-\n")
    .replace(",3\n", ",3,tower\n"),
}


@pytest.mark.parametrize("name", sorted(ACCEPTED))
def test_near_misses_are_read_with_their_labels(name, tmp_path, capsys):
    p = tmp_path / "l.csv"
    p.write_text(ACCEPTED[name], encoding="utf-8", newline="")
    L = load(p)
    assert L.labels == ("a", "b", "c") and L["b"] == (4.0, 0.0)
    assert main(["validate", str(p)]) == 0
    assert "3 landmarks in general position" in capsys.readouterr().out


def test_columns_not_read_are_named_in_one_line_on_stderr(tmp_path, capsys):
    """Extra columns (JSON keys) were dropped without a word: a notice, not an error, names
    them (the second label column too), not with --quiet, nor from the API's load."""
    p = tmp_path / "l.csv"
    p.write_text(
        GOOD.replace("label,x,y", "label,x,Note,y,name")
        .replace(",0\n", ",-,0,A\n")
        .replace(",3\n", ",t,3,C\n")
    )
    assert main(["validate", str(p)]) == 0
    out, err = capsys.readouterr()
    assert out == f"{p}: 3 landmarks in general position\n"
    assert (
        err == f"distorder: {p}: columns 'Note', 'name' not read (distorder reads x, y and "
        "the first of label, name, id)\n"
    )
    assert load(p).labels == ("a", "b", "c")
    assert main(["learn", str(p), "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    j = tmp_path / "l.json"
    rows = [{"x": 0, "y": 0, "note": 1}, {"x": 4, "y": 0, "id": "b"}, {"x": 1, "y": 3, "name": 2}]
    j.write_text(json.dumps({"landmarks": rows, "generated": {"seed": 1}}))
    assert main(["validate", str(j)]) == 0
    assert f"distorder: {j}: key 'note' not read (" in capsys.readouterr().err
    p.write_text(GOOD)
    assert main(["validate", str(p)]) == 0
    assert capsys.readouterr().err == ""


def test_a_json_file_with_a_byte_order_mark(tmp_path):
    p = tmp_path / "l.json"
    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)], ["a", "b", "c"])
    p.write_text("\ufeff" + L.to_json(), encoding="utf-8")
    assert load(p) == L
    q = tmp_path / "l.data"
    q.write_text("\ufeff" + L.to_json(), encoding="utf-8")
    assert load(q) == L  # recognised as JSON by its text


def test_save_writes_the_type_asked_for_or_refuses(tmp_path, capsys):
    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    for suffix in (".csv", ".json", ".CSV"):
        L.save(tmp_path / f"l{suffix}")
        assert load(tmp_path / f"l{suffix}") == L
    assert (tmp_path / "l.json").read_text().startswith("{")
    for name in ("l.txt", "l", "l.csv.bak"):
        with pytest.raises(LandmarkError, match=r"use \.csv or \.json"):
            L.save(tmp_path / name)
        assert not (tmp_path / name).exists()
    assert main(["random", "30", "--out", str(tmp_path / "x.txt")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and ".csv or .json" in err
    assert not (tmp_path / "x.txt").exists()


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-30, 30), st.integers(-30, 30)), min_size=3, max_size=8, unique=True
    )
)
def test_a_set_accepted_is_in_general_position_as_written(tenths):
    """Decimals are read as the nearest binary floats; a set collinear or equidistant as
    written (in tenths, brute force over Fractions) must not pass because its floats are
    not (three on a line 0.1 apart passed, and so did a grid of beacons)."""
    from fractions import Fraction
    from itertools import combinations, permutations

    from distorder.world.landmark_files import parse_csv

    text = "x,y\n" + "".join(f"{x / 10:.1f},{y / 10:.1f}\n" for x, y in tenths)
    P = [(Fraction(x, 10), Fraction(y, 10)) for x, y in tenths]
    collinear = any(
        (b[0] - a[0]) * (c[1] - a[1]) == (b[1] - a[1]) * (c[0] - a[0])
        for a, b, c in combinations(P, 3)
    )
    equidistant = any(
        (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 == (a[0] - c[0]) ** 2 + (a[1] - c[1]) ** 2
        for a, b, c in permutations(P, 3)
    )
    try:
        _validate_as_written_of(text)
        accepted = True
    except LandmarkError:
        accepted = False
    assert not (accepted and (collinear or equidistant)), text
    assert len(parse_csv(text)) == len(P)


def _validate_as_written_of(text: str) -> None:
    """``load`` of ``text`` as a file (its checks as the command line runs them)."""
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "l.csv"
        p.write_text(text)
        load(p)
