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
    sys.modules["results"] = module  # a dataclass finds its module there
    spec.loader.exec_module(module)
    yield module
    del sys.modules["results"]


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


_BENCH = """
import sys
rows = {"a": ("3", "0.25"), "b": ("5", "0.50")}
if "--quick" in sys.argv:
    rows.pop("b")
for name, (count, ratio) in rows.items():
    print(f"{name} {count} {ratio} 1.7 s")
"""


def _published(results, tmp_path, script):
    (tmp_path / "bench.py").write_text(script)
    folder = tmp_path / "study"
    results.run("study", [sys.executable, str(tmp_path / "bench.py")], folder, "c0ffee", False)
    return folder, json.loads((folder / "RECORD.json").read_text())


def test_the_check_reruns_a_sample_and_names_each_result_that_changed(results, tmp_path, capsys):
    sample = results.Sample(("--quick",), (r"^(?P<key_n>\w) (?P<count>\d+) (?P<ratio>[\d.]+) [\d.]+ s$",))
    folder, record = _published(results, tmp_path, _BENCH)
    record["command"] = f"python {tmp_path / 'bench.py'}"  # outside the repository: kept absolute
    assert results.check_output("study", folder, record, sample) == []  # the times may differ
    assert "1 of its 2 published rows rerun" in capsys.readouterr().out
    (tmp_path / "bench.py").write_text(_BENCH.replace('"0.25"', '"0.26"'))
    assert results.check_output("study", folder, record, sample) == [
        "study: a ratio: published 0.25, HEAD 0.26"
    ]
    (tmp_path / "bench.py").write_text(_BENCH.replace('"a"', '"c"'))
    (found,) = results.check_output("study", folder, record, sample)
    assert "gave none of the published rows" in found  # a check that compares nothing fails


def test_every_published_benchmark_declares_its_check_and_each_pattern_reads_a_row(results):
    published = sorted(p.parent.name for p in (ROOT / "docs" / "results").glob("*/RECORD.json"))
    benchmarks = [n for n in published if not (ROOT / "docs" / "results" / n / "cells").is_dir()]
    assert sorted(results.SAMPLES) == benchmarks  # a new study needs its check (or None, with why)
    for name, sample in results.SAMPLES.items():
        if sample is None:
            continue
        rows = results._rows((ROOT / "docs" / "results" / name / "output.txt").read_text(), sample)
        for pattern in sample.patterns:
            assert any(k[0] == pattern for k in rows), (name, pattern)


def test_the_command_of_a_sample_sets_each_option_once(results, tmp_path):
    record = {
        "command": "python -m qiskit_astar.cli reproduce --seeds 10 --controls --grid start=0,1 --out x"
    }
    argv = results._command(record, tmp_path, seeds="1", grid=None, scenarios="20-17")
    assert argv == [
        sys.executable, "-m", "qiskit_astar.cli", "reproduce", "--controls",
        "--seeds", "1", "--scenarios", "20-17", "--out", str(tmp_path),
    ]  # fmt: skip
