"""The IBM path against qiskit-ibm-runtime's own client code, offline: the runtime's unit-test
mocks of its service with a server that runs what the client sends (``tests/ibm_service``).
A run is interrupted the ways a real one is (killed, Ctrl-C, a failed or cancelled job,
a recalibration) and resumed; the service must never receive more jobs than an uninterrupted
run, and every job is named by its id.
"""

from __future__ import annotations

import json

import pytest
from ibm_service.server import Killed

from conftest import IBM_DEVICE
from qiskit_astar.backends import TranspileCache
from qiskit_astar.cli import main

PLAN = ["plan", "--scenario", "20-17", "--planner", "cqrw", "--preset", "hardware", "--backend", "ibm"]
PLAN += ["--shots", "200", "--yes", "--json"]
DEVICE = IBM_DEVICE


@pytest.fixture
def server(ibm_service):
    return ibm_service


def _plan(capsys, *extra):
    """One run of the command, as a new process would start it (nothing kept in memory)."""
    TranspileCache.forget()
    code = main([*PLAN, *extra])
    out, err = capsys.readouterr()
    return code, (json.loads(out) if code == 0 else None), err


@pytest.fixture
def uninterrupted(server, capsys, tmp_path):
    code, result, err = _plan(capsys, "--run-dir", str(tmp_path / "whole"))
    assert code == 0, err
    jobs = len(server.submitted)
    server.submitted.clear()
    return jobs, result


def test_an_uninterrupted_run_records_every_job_by_id(server, uninterrupted, tmp_path):
    jobs, result = uninterrupted
    records = sorted((tmp_path / "whole" / "jobs").glob("*.submitted.json"))
    assert jobs >= 2 and len(records) == jobs
    ids = {json.loads(p.read_text())["job_id"] for p in records}
    assert ids == set(server._jobs)  # every job the service received, by the id it gave
    record = json.loads(records[0].read_text())
    assert record["device"] == DEVICE and record["shots"] == [200]
    assert json.loads((tmp_path / "whole" / "jobs" / "run.json").read_text())["device"] == DEVICE
    assert result["qpu_seconds"] == pytest.approx(2.5 * jobs) and result["qpu_pending_jobs"] == 0


@pytest.mark.parametrize("when", ["in-flight", "after-the-first-job"])
def test_killed_then_resumed_submits_no_job_twice(server, uninterrupted, capsys, tmp_path, when):
    jobs, whole = uninterrupted
    run = str(tmp_path / "run")
    server.interrupt = (1 if when == "in-flight" else 2, Killed())
    with pytest.raises(Killed):
        _plan(capsys, "--run-dir", run)
    before = len(server.submitted)
    code, resumed, err = _plan(capsys, "--run-dir", run, "--resume")
    assert code == 0, err
    assert len(server.submitted) == jobs  # the killed run's jobs were fetched, not paid again
    assert resumed["path"] == whole["path"] and resumed["length"] == whole["length"]
    assert resumed["retrieved_jobs"] == before - (0 if when == "in-flight" else 1)


def test_ctrl_c_leaves_the_job_for_resume_and_names_it(server, uninterrupted, capsys, tmp_path):
    jobs, whole = uninterrupted
    run = str(tmp_path / "run")
    server.interrupt = (1, KeyboardInterrupt())
    code, _, err = _plan(capsys, "--run-dir", run)
    (job_id,) = server.submitted
    assert code == 130 and f"job {job_id} on {DEVICE} is left running" in err
    assert server._jobs[job_id].status != "CANCELLED"
    code, resumed, err = _plan(capsys, "--run-dir", run, "--resume")
    assert code == 0 and len(server.submitted) == jobs and resumed["path"] == whole["path"]


def test_ctrl_c_without_a_run_folder_cancels_the_job_and_names_it(server, capsys):
    server.interrupt = (1, KeyboardInterrupt())
    code, _, err = _plan(capsys)
    (job_id,) = server.submitted
    assert code == 130 and f"job {job_id} on {DEVICE} cancelled" in err
    assert server._jobs[job_id].status == "CANCELLED"


@pytest.mark.parametrize("final", ["FAILED", "CANCELLED"])
def test_a_job_that_ends_without_a_result_is_named_and_resubmitted_only_when_asked(
    server, uninterrupted, capsys, tmp_path, final
):
    jobs, whole = uninterrupted
    run = str(tmp_path / "run")
    server.finals = [final]
    code, _, err = _plan(capsys, "--run-dir", run)
    (job_id,) = server.submitted
    last = err.splitlines()[-1]  # after the job plan: one line
    assert (
        code == 2 and last.startswith("qiskit-astar: error: ") and f"job {job_id} on {DEVICE} failed" in last
    )
    code, _, err = _plan(capsys, "--run-dir", run, "--resume")
    status = "ERROR" if final == "FAILED" else "CANCELLED"
    assert code == 2 and f"job {job_id} on {DEVICE} is {status}" in err and "--resubmit-failed" in err
    assert len(server.submitted) == 1  # nothing paid again without being asked
    code, resumed, err = _plan(capsys, "--run-dir", run, "--resume", "--resubmit-failed")
    assert code == 0, err
    assert len(server.submitted) == jobs + 1 and resumed["path"] == whole["path"]


def test_a_result_with_items_missing_names_its_job(server, capsys):
    server.drop_items = 1
    code, _, err = _plan(capsys)
    (job_id,) = server.submitted
    assert code == 2 and f"job {job_id} on {DEVICE}" in err


def test_a_recalibration_between_the_kill_and_the_resume_reruns_nothing(
    server, uninterrupted, capsys, tmp_path
):
    jobs, whole = uninterrupted
    run = str(tmp_path / "run")
    server.interrupt = (2, Killed())
    with pytest.raises(Killed):
        _plan(capsys, "--run-dir", run)
    server.recalibrate(DEVICE, 1.5)
    code, resumed, err = _plan(capsys, "--run-dir", run, "--resume")
    assert code == 0, err
    assert f"{DEVICE}'s calibration moved since this run folder's first job" in err
    assert len(server.submitted) == jobs and resumed["path"] == whole["path"]


def test_a_resume_runs_on_the_pinned_device(server, uninterrupted, capsys, tmp_path):
    code, _, err = _plan(capsys, "--run-dir", str(tmp_path / "whole"), "--resume", "--backend", "ibm:other")
    assert code == 2 and f"holds jobs of {DEVICE}, not of other" in err


def test_pending_usage_is_never_printed_as_zero(server, capsys):
    server.usage_pending = True
    TranspileCache.forget()
    code = main([*PLAN[:-1]])  # the table, and the QPU line
    out, err = capsys.readouterr()
    assert code == 0 and "QPU time used pending" in err and "QPU time used 0.0" not in err


def _in_a_process(store, *argv, kill_after=0):
    import subprocess
    import sys
    from pathlib import Path

    client = Path(__file__).resolve().parent.parent / "ibm_service" / "client.py"
    proc = subprocess.run(
        [sys.executable, str(client), str(store), str(kill_after), *PLAN, *argv],
        capture_output=True,
        text=True,
    )
    return proc.returncode, proc.stdout, proc.stderr


def test_a_killed_process_resumed_by_another_pays_no_job_twice(tmp_path):
    """Each command in a process of its own; the first is killed (as SIGKILL kills it) while its
    second job runs; the service, which outlives both, receives no more jobs than a whole run."""
    from ibm_service.server import FakeApiBackendSpecs, Server

    def fresh(name):
        server = Server([FakeApiBackendSpecs(backend_name="FakeGuadalupeV2")], {DEVICE: "FakeGuadalupeV2"})
        server.store = str(tmp_path / name)
        server._save()
        return server.store

    whole = fresh("whole.pkl")
    code, out, err = _in_a_process(whole, "--run-dir", str(tmp_path / "a"))
    assert code == 0, err
    jobs, path = len(Server.load(whole).submitted), json.loads(out)["path"]
    store = fresh("killed.pkl")
    code, out, err = _in_a_process(store, "--run-dir", str(tmp_path / "b"), kill_after=2)
    assert code == 137 and out == "" and len(Server.load(store).submitted) == 2
    code, out, err = _in_a_process(store, "--run-dir", str(tmp_path / "b"), "--resume")
    assert code == 0, err
    assert len(Server.load(store).submitted) == jobs and json.loads(out)["path"] == path
