"""The one way files are written and read (``qiskit_astar._io``): a file is replaced whole or
not at all, appended lines survive a killed process, and read errors name the file. The
oracles are the file system itself (modes from the umask, what a folder holds) and plain
``open``."""

from __future__ import annotations

import os
import stat
import subprocess
import sys

import pytest

from qiskit_astar import _io
from qiskit_astar.exceptions import FileAccessError, FileFormatError


@pytest.fixture
def umask():
    old = os.umask(0o022)
    yield 0o022
    os.umask(old)


def test_a_write_makes_its_missing_folders(tmp_path):
    path = tmp_path / "a" / "b" / "c.txt"
    _io.atomic_write_text(path, "é\n")
    assert path.read_bytes() == "é\n".encode()


def test_a_written_file_has_the_modes_a_plain_write_gives_under_the_umask(tmp_path, umask):
    ours, plain = tmp_path / "ours.txt", tmp_path / "plain.txt"
    _io.atomic_write_text(ours, "x")
    plain.write_text("x")  # the oracle: open() under the same umask
    assert stat.S_IMODE(ours.stat().st_mode) == stat.S_IMODE(plain.stat().st_mode) == 0o644


@pytest.mark.parametrize(
    ("failure", "said"),
    [
        (OSError(28, "No space left on device"), "No space left on device"),
        (OSError(), "OSError"),
        (KeyboardInterrupt(), None),
    ],
)
def test_a_failed_write_leaves_the_old_file_whole_and_no_temporary_file(tmp_path, monkeypatch, failure, said):
    path = tmp_path / "result.json"
    path.write_text("old")
    renamed = []

    def replace(src, dst):
        renamed.append((src, dst))
        raise failure

    monkeypatch.setattr(_io.os, "replace", replace)
    with pytest.raises(FileAccessError if isinstance(failure, OSError) else KeyboardInterrupt) as info:
        _io.atomic_write_text(path, "new")
    if said is not None:  # the error's own words, or its type where it has none
        assert str(info.value) == f"cannot write {path}: {said}."
    ((src, dst),) = renamed
    # the temporary file was a hidden sibling (same folder: the rename is atomic), now gone
    assert os.path.dirname(src) == str(tmp_path) and os.path.basename(src).startswith(".result.json.")
    assert src.endswith(".tmp") and dst == path
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]
    assert path.read_text() == "old"


def test_the_bytes_reach_the_disk_before_the_rename(tmp_path, monkeypatch):
    order = []
    monkeypatch.setattr(_io.os, "fsync", lambda fd: order.append("fsync"))
    real = os.replace
    monkeypatch.setattr(_io.os, "replace", lambda a, b: (order.append("replace"), real(a, b)))
    _io.atomic_write_bytes(tmp_path / "f", b"abc")
    assert order == ["fsync", "replace"] and (tmp_path / "f").read_bytes() == b"abc"


def test_a_folder_that_cannot_be_made_is_named(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(FileAccessError, match=f"cannot write {blocker / 'x.txt'}"):
        _io.atomic_write_text(blocker / "x.txt", "x")


def test_reading_strips_a_byte_order_mark_and_names_a_byte_that_is_not_utf8(tmp_path):
    bom, bad = tmp_path / "bom.map", tmp_path / "bad.map"
    bom.write_bytes(b"\xef\xbb\xbftype octile\n")
    bad.write_bytes(b"ab\xffc")
    assert _io.read_text(bom) == "type octile\n"
    with pytest.raises(FileFormatError, match=rf"^{bad} is not UTF-8 text \(byte 2\)\.$"):
        _io.read_text(bad)
    with pytest.raises(FileAccessError, match=f"cannot read {tmp_path / 'missing'}"):
        _io.read_text(tmp_path / "missing")


def test_appended_lines_are_in_the_file_at_once_and_synced_at_most_once_a_second(tmp_path, monkeypatch):
    clock, synced = [100.0], []
    monkeypatch.setattr(_io.time, "monotonic", lambda: clock[0])
    monkeypatch.setattr(_io.os, "fsync", lambda fd: synced.append((clock[0], fd)))
    path = tmp_path / "rows.jsonl"
    path.write_text('{"old": 1}\n')
    with _io.LineAppender(path) as out:
        fd = out._fh.fileno()
        out.append('{"a": 1}')
        assert path.read_text() == '{"old": 1}\n{"a": 1}\n'  # flushed: a killed process keeps it
        clock[0] += 1.0
        out.append('{"b": 2}')  # a second, not more, since the last sync
        clock[0] += 0.1
        out.append('{"c": 3}')
        clock[0] += 0.5
        out.append('{"d": 4}')
        assert synced == [(101.1, fd)]
    assert synced == [(101.1, fd), (101.6, fd)]  # and once more on closing
    assert path.read_text().splitlines() == ['{"old": 1}', '{"a": 1}', '{"b": 2}', '{"c": 3}', '{"d": 4}']


def test_an_append_that_fails_is_named(tmp_path, monkeypatch):
    out = _io.LineAppender(tmp_path / "rows.jsonl")

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_io.os, "fsync", full)
    monkeypatch.setattr(_io.time, "monotonic", lambda: out._synced + 2.0)
    said = f"cannot write {tmp_path / 'rows.jsonl'}: No space left on device."
    with pytest.raises(FileAccessError) as info:
        out.append("{}")
    assert str(info.value) == said
    with pytest.raises(FileAccessError) as info:
        out.close()
    assert str(info.value) == said
    assert out._fh.closed
    with pytest.raises(FileAccessError, match="cannot write"):
        _io.LineAppender(tmp_path / "no" / "such" / "folder.jsonl")


def test_appended_lines_are_utf8_whatever_the_locale(tmp_path):
    """An ASCII locale (as a Windows code page would) writes the same UTF-8 bytes."""
    path = tmp_path / "rows.jsonl"
    code = (  # ASCII source: the command line itself is read in the locale's encoding
        f"from qiskit_astar._io import LineAppender\nwith LineAppender({str(path)!r}) as out:\n"
        "    out.append('\\u00e9')"
    )
    here = os.path.dirname(os.path.dirname(_io.__file__))  # the package this test imported
    env = {**os.environ, "LC_ALL": "POSIX", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0", "PYTHONPATH": here}
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)
    assert path.read_bytes() == "é\n".encode()
