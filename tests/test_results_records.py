"""``make results``' records (benchmarks/results.py): the command as run from the repository
root, the commit read before the study, and nothing published by a study that fails."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def results():
    spec = importlib.util.spec_from_file_location("results", ROOT / "benchmarks" / "results.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_record_holds_no_machine_path(results):
    command = results.recorded_command(
        [sys.executable, str(ROOT / "benchmarks" / "bench_floor.py"), "--out", "/elsewhere"]
    )
    assert command == "python benchmarks/bench_floor.py --out /elsewhere"


def test_a_study_is_published_whole_with_the_commit_it_was_given(results, tmp_path):
    folder = tmp_path / "study"
    results.run("study", [sys.executable, "-c", "print('table')"], folder, "c0ffee", False)
    record = json.loads((folder / "RECORD.json").read_text())
    assert (folder / "output.txt").read_text() == "table\n"
    assert record["commit"] == "c0ffee" and record["command"] == "python -c 'print('\"'\"'table'\"'\"')'"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study"]  # no staging folder left


def test_a_failed_study_leaves_the_published_one_as_it_was(results, tmp_path):
    folder = tmp_path / "study"
    results.run("study", [sys.executable, "-c", "print('first')"], folder, "c0ffee", False)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    with pytest.raises(SystemExit, match="study: exit 3"):
        results.run(
            "study", [sys.executable, "-c", "print('second'); raise SystemExit(3)"], folder, "d00d", False
        )
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study"]
