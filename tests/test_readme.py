"""The README and the docs' getting-started page run as written: every ``qiskit-astar``
command of their ``sh`` blocks (those that need an IBM account excepted: no test talks to the
network) exits 0 from the clone's root, the README's ``pycon`` block prints what it shows, and
each page's ``python`` blocks run, in order, in one namespace."""

from __future__ import annotations

import doctest
import re
import shlex
from pathlib import Path

import pytest

from qiskit_astar.cli import main

ROOT = Path(__file__).resolve().parent.parent
PAGES = {name: (ROOT / name).read_text() for name in ("README.md", "docs/getting_started.md")}
BLOCKS = {name: re.findall(r"```(\w+)\n(.*?)```", text, flags=re.S) for name, text in PAGES.items()}


def _commands() -> list[tuple[str, str]]:
    found = []
    for name, blocks in BLOCKS.items():
        for line in (line for lang, body in blocks if lang == "sh" for line in body.splitlines()):
            command = line.split("  #")[0].strip()
            if command.startswith("qiskit-astar ") and "--backend ibm" not in command:
                found.append((name, command))
    return found


def test_the_readme_is_short_and_the_blocks_are_found():
    assert len(PAGES["README.md"].splitlines()) <= 150
    assert len(_commands()) >= 10 and [lang for lang, _ in BLOCKS["README.md"]].count("pycon") == 1


@pytest.mark.parametrize(("page", "command"), _commands())
def test_a_command_runs_as_written(page, command, monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(ROOT)
    argv = shlex.split(command)[1:]
    for i, arg in enumerate(argv):  # what it writes goes to a temporary folder, not the clone
        if arg in ("--plot", "--out"):
            argv[i + 1] = str(tmp_path / argv[i + 1])
    if argv[0] == "reproduce" and "--out" not in argv:
        argv += ["--out", str(tmp_path / "out")]
    assert main(argv) == 0, capsys.readouterr().err


def test_the_readme_python_session_prints_what_it_shows():
    (session,) = [body for lang, body in BLOCKS["README.md"] if lang == "pycon"]
    test = doctest.DocTestParser().get_doctest(session, {}, "README.md", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0


@pytest.mark.parametrize("page", sorted(PAGES))
def test_the_python_blocks_run(page):
    namespace: dict = {}
    for lang, body in BLOCKS[page]:
        if lang == "python":
            exec(compile(body, page, "exec"), namespace)


def test_the_release_notes_name_the_version_being_made():
    """The notes since the last tag are listed under the version of pyproject.toml."""
    version = re.search(r'^version = "(.+)"$', (ROOT / "pyproject.toml").read_text(), re.M).group(1)
    text = (ROOT / "docs" / "release_notes.rst").read_text()
    assert f":unreleased-version-title: {version} (unreleased)" in text
