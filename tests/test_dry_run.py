"""Say how long before running: ``plan --dry-run`` prints the job plan of every circuit
backend and runs nothing of the plan; its rows are those the plan then runs (exact values)."""

from __future__ import annotations

import json
import re
from contextlib import nullcontext

import numpy as np
import pytest
from qiskit.providers.fake_provider import GenericBackendV2

from qiskit_astar import PLANNERS, build_graph, generate_scenario, get_backend, plan
from qiskit_astar.cli import main

_PLAN = re.compile(r"job plan on (\S+) .*?(\d+) heuristic jobs, 1 PUB each, (\d+) rows \(at most (\d+)\)")


def _dry_run(capsys, *argv):
    assert main(["plan", "--scenario", "20-17", *argv, "--dry-run"]) == 0
    out = capsys.readouterr()
    assert out.out == ""  # nothing planned, no table (the job plan is on stderr; --json: stdout)
    return out.err


def test_dry_run_rows_are_the_rows_the_plan_runs_on_aer(capsys):
    err = _dry_run(capsys, "--planner", "cqrw", "--backend", "aer")
    (found,) = _PLAN.findall(err)
    assert "a local simulation" in err and "estimated local time" in err and "estimated QPU" not in err
    r = plan(generate_scenario("20-17", seed=0), planner="cqrw", backend="aer")
    assert (found[0], int(found[1]), int(found[2])) == ("aer", r.jobs, r.circuits)


@pytest.mark.parametrize("backend", ["aer-shots", "fake:FakeManilaV2"])
def test_dry_run_on_shots_and_fake_devices(capsys, backend):
    err = _dry_run(
        capsys, "--planner", "cqrw", "--preset", "hardware", "--backend", backend, "--shots", "128"
    )
    (found,) = _PLAN.findall(err)
    assert found[0] == backend and "x 128 shots" in err
    assert ("estimated QPU time" in err) == backend.startswith("fake:")


def test_job_plan_of_a_generic_backend_object():
    env = generate_scenario("20-17", seed=0)
    graph = build_graph(env)
    spec = PLANNERS["cqrw"]
    config = spec.make_config("hardware")
    with get_backend(GenericBackendV2(5, seed=1), shots=100) as runner:
        jp = spec.job_plan(graph, config, runner, schedule="eager")
    assert jp.on_device and jp.rows == len(graph.reachable) - 1 and jp.shots_per_row == 100
    assert jp.estimated_qpu_seconds is not None and jp.estimated_qpu_seconds > 0


def test_dry_run_does_not_apply_to_closed_forms(capsys):
    assert main(["plan", "--scenario", "20-17", "--planner", "euclidean", "--dry-run"]) == 2
    assert "--dry-run" in capsys.readouterr().err


def test_a_plan_shows_its_progress_in_rows_when_asked(capsys, monkeypatch):
    import tqdm as tqdm_module

    import qiskit_astar.planner as planner_module

    bars = []

    class Recorded(tqdm_module.tqdm):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            bars.append(self)

    monkeypatch.setattr(planner_module, "tqdm", Recorded)
    env = generate_scenario("20-17", seed=0)
    r = plan(env, planner="cqrw", backend="exact", schedule="lazy", progress=True)
    err = capsys.readouterr().err
    (bar,) = bars
    assert bar.total == len(build_graph(env).reachable) - 1 and bar.n == r.heuristic_evaluations
    assert r.heuristic_batches > 1 and "cqrw:" in err and "row/s" in err
    quiet = plan(env, planner="cqrw", backend="exact", schedule="lazy")
    assert capsys.readouterr().err == "" and quiet.path == r.path


class _Clocked:
    """A heuristic whose every row takes two seconds of a fake clock."""

    name, default_schedule = "clocked", "lazy"

    def __init__(self, clock):
        self.clock = clock

    def evaluate(self, nodes):
        self.clock[0] += 2.0 * len(nodes)
        return [0.0] * len(nodes)


@pytest.mark.parametrize(("total", "warned"), [(100, True), (32, False), (33, True)])
def test_a_plan_whose_rows_left_would_take_over_a_minute_says_so_once(monkeypatch, total, warned):
    import warnings

    import qiskit_astar.planner as planner_module

    clock = [0.0]
    monkeypatch.setattr(planner_module.time, "perf_counter", lambda: clock[0])
    watched = planner_module._Watched(_Clocked(clock), total, None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for batch in ([1, 2], [3], [4, 5, 6]):
            watched.evaluate(batch)
    texts = [str(w.message) for w in caught]
    left = total - 2
    expected = f"took 4 s for its first 2 rows; the {left} rows that may follow would take up to {2 * left} s"
    assert [expected in t for t in texts] == ([True] if warned else [])


@pytest.mark.parametrize("where", ["a bar", "a study"])
def test_no_plan_warns_of_its_long_run_beside_a_bar_or_within_a_study(monkeypatch, where):
    import warnings

    import qiskit_astar.planner as planner_module

    clock = [0.0]
    monkeypatch.setattr(planner_module.time, "perf_counter", lambda: clock[0])
    bar = type("Bar", (), {"update": lambda self, n: None})() if where == "a bar" else None
    watched = planner_module._Watched(_Clocked(clock), 100, bar)
    with (
        warnings.catch_warnings(record=True) as caught,
        planner_module.within_study() if where == "a study" else nullcontext(),
    ):
        warnings.simplefilter("always")
        watched.evaluate([1, 2])
    assert caught == []  # the same rows warn alone (the test above): the bar shows the time left
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        planner_module._Watched(_Clocked(clock), 100, None).evaluate([1, 2])  # outside the study again
    assert len(caught) == 1


def test_a_study_reports_its_own_progress_now_and_then_with_the_time_left():
    from qiskit_astar.experiments.progress import REPORT_SECONDS, StudyProgress

    clock, lines = [0.0], []
    progress = StudyProgress(10, "cell", bar=False, report=lines.append, clock=lambda: clock[0])
    for seconds in (5.0, REPORT_SECONDS, 1.0, REPORT_SECONDS, REPORT_SECONDS):
        clock[0] += seconds
        progress.update(2)
    assert lines == [
        "cells: 4 of 10 done in 35 s; about 52 s left at this rate",
        "cells: 8 of 10 done in 1 min 06 s; about 16 s left at this rate",
    ]  # not within 30 s of the last line, nor once all are done


def test_the_long_run_warning_is_one_line_of_the_command_line(capsys, monkeypatch):
    import qiskit_astar.planner as planner_module

    monkeypatch.setattr(planner_module, "LONG_RUN_SECONDS", 0.0)
    argv = ["plan", "--scenario", "20-17", "--planner", "cqrw", "--schedule", "lazy", "--json"]
    assert main(argv) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if "rows that may follow" in line]
    assert len(lines) == 1 and lines[0].startswith("qiskit-astar: warning: cqrw took ")


NAMED = {"aer": "aer", "aer-shots": "aer-shots", "fake": "fake:FakeGuadalupeV2", "ibm": "ibm"}
"""A backend name of each kind the command line names (the other circuit kinds are objects)."""


def _files(*folders):
    return sorted(str(p) for folder in folders for p in folder.rglob("*"))


def test_every_named_circuit_kind_has_a_dry_run_case():
    from qiskit_astar.backends.names import CIRCUIT_KINDS

    assert set(NAMED) == {k for k in CIRCUIT_KINDS if k not in ("backend", "sampler", "estimator")}


@pytest.mark.parametrize("kind", sorted(NAMED))
@pytest.mark.parametrize("planner", ["qaoa", "cqrw"])
def test_a_dry_run_leaves_the_file_system_as_it_found_it(
    capsys, tmp_path, monkeypatch, request, kind, planner
):
    import os
    from pathlib import Path

    if kind == "ibm":
        request.getfixturevalue("ibm_service")
    cache, run = tmp_path / "cache", tmp_path / "run"
    cache.mkdir()
    user_cache = Path(os.environ["QISKIT_ASTAR_CACHE_DIR"])
    before = _files(cache, user_cache, tmp_path)
    argv = ["--planner", planner, "--preset", "hardware", "--backend", NAMED[kind]]
    argv += ["--shots", "64"] if kind != "aer" else []
    argv += ["--cache-dir", str(cache), "--run-dir", str(run), "--json"]
    assert main(["plan", "--scenario", "20-17", *argv, "--dry-run"]) == 0
    out = capsys.readouterr()
    assert _files(cache, user_cache, tmp_path) == before
    plan_json = json.loads(out.out)  # the job plan, as JSON
    assert plan_json["backend"].startswith(NAMED[kind].split(":")[0])
    assert plan_json["shots_per_row"] == (0 if kind == "aer" else 64)  # aer: exact values
    assert (plan_json["estimated_local_seconds"] is None) == (kind == "ibm")


@pytest.mark.parametrize(
    ("twirling", "shots", "first_row"),
    [(False, 1000, 0.5), (True, 1000, 0.5), (True, 128, 0.5), (True, 1000, 3.0), (False, 1000, "limit")],
)
def test_a_dry_run_times_one_randomization_of_a_twirled_row_and_counts_each(
    monkeypatch, twirling, shots, first_row
):
    """With twirling each randomization is a circuit of its own: the measured jobs take one
    randomization's shots (the runtime's own rule is the oracle) and a row counts them all; a
    first row slower than the limit is the only measurement, one at the limit is not."""
    from qiskit_ibm_runtime.executor.calculate_twirling_shots import calculate_twirling_shots

    from qiskit_astar.backends import timing
    from qiskit_astar.backends.config import BackendConfig

    first_row = timing.SLOW_ROW_SECONDS if first_row == "limit" else first_row
    clock, asked, template, model = [0.0], [], _template(), object()

    class Runner:  # a job of n rows takes 0.25 s + 0.1 s a row (the first: first_row), at its shots
        def __init__(self, config, reference):
            self.config, self.reference, self.jobs = config, reference, 0

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def expectation_values(self, circuit, rows, observable):
            assert circuit is template and self.reference is model and observable == ["IIZ"]
            asked.append((self.config.shots, self.config.mitigation, self.config.disk_cache, np.array(rows)))
            self.jobs += 1
            clock[0] += first_row if self.jobs == 1 else 0.25 + 0.1 * len(rows)

    monkeypatch.setattr(timing, "get_backend", Runner)
    monkeypatch.setattr(timing.time, "perf_counter", lambda: clock[0])
    config = BackendConfig(name="fake:FakeManilaV2", shots=shots, twirling=twirling, mitigation="zne")
    t = timing.measured_local_time(template, config, model)
    randomizations, each = calculate_twirling_shots(shots, "auto", "auto") if twirling else (1, shots)
    slow = first_row > timing.SLOW_ROW_SECONDS
    assert [a[:3] for a in asked] == [(each, None, False)] * (1 if slow else 3)
    assert [len(a[3]) for a in asked] == ([1] if slow else [1, 1, 3])
    rows = asked[-1][3]  # random angles over a whole period, the same in every dry run
    assert rows.shape[1] == 4 and len(np.unique(rows)) == rows.size
    assert slow or (0 <= rows.min() < 0.5 and 5.5 < rows.max() < 2 * np.pi)
    np.testing.assert_array_equal(rows[:1], asked[0][3])
    timing.measured_local_time(template, config, model)
    np.testing.assert_array_equal(asked[-1][3], rows)
    if slow:
        assert (t.per_job, t.per_row) == (0.0, pytest.approx(3.0 * randomizations))
    else:
        assert (t.per_job, t.per_row) == (pytest.approx(0.25), pytest.approx(0.1 * randomizations))
    assert t.seconds(2, 10) == pytest.approx(2 * t.per_job + 10 * t.per_row)
    per = f" of one randomization, times {randomizations}" if twirling else ""
    measured = f"on one job of 1 row{per}, its set-up included" if slow else f"on jobs of 1 and 3 rows{per}"
    assert t.how == measured


def _template():
    from qiskit.circuit import Parameter, QuantumCircuit

    qc = QuantumCircuit(3)
    for k in range(4):
        qc.rx(Parameter(f"a{k}"), k % 3)
    return qc
