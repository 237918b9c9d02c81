"""The README's commands stay true: the lines of its "Using it" block, run in order in a
fresh folder as a newcomer would paste them, all succeed."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from distorder.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"


def _using_it() -> list[str]:
    text = README.read_text()
    section = text[text.index("## Using it") :]
    block = re.search(r"```sh\n(.*?)```", section, re.S)
    assert block is not None
    return [line.split("#")[0].strip() for line in block.group(1).splitlines() if line.strip()]


@pytest.mark.slow
def test_the_using_it_block_runs_in_order(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    lines = _using_it()
    assert all(line.startswith("distorder ") for line in lines)
    for line in lines:
        assert main(shlex.split(line)[1:]) == 0, (line, capsys.readouterr())
    assert len(lines) >= 10
    for out in ("result.json", "result.png", "run.gif", "eu.png", "preimages.png"):
        assert (tmp_path / out).stat().st_size > 100, out


def test_the_python_examples_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks
    exec(compile("\n".join(blocks), "README.md", "exec"), {})  # one session, in order
    assert "matches_qhull=True" in capsys.readouterr().out
