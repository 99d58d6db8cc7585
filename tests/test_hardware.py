"""Issue 7: ISA plans on fake devices, eager one-job plans, job plan and --yes gate, checkpoints."""

from __future__ import annotations

import json

import pytest
from qiskit_ibm_runtime.fake_provider import FakeManilaV2
from shapely.geometry import box

from qiskit_astar import BackendError, Environment, build_graph, plan
from qiskit_astar.backends import get_backend
from qiskit_astar.circuits.cqrw import CQRWConfig, CQRWModel
from qiskit_astar.cli import main
from qiskit_astar.planner import PRESETS, job_plan

TOKEN = "FAKE-TOKEN-never-shown-42"


@pytest.fixture
def tiny():
    return Environment(
        bounds=(0, 0, 5, 5),
        obstacles=[box(2.2, 1.2, 2.8, 3.8)],
        start=(1, 2),
        goal=(4, 2),
        name="tiny",
    )


def test_eager_plan_on_fake_fez_is_one_isa_job(tiny):
    backend = get_backend("fake:FakeFez", shots=400, no_disk_cache=True)
    r = plan(
        tiny,
        planner="cqrw",
        eager=True,
        options={"backend": backend, **PRESETS["hardware"]["cqrw"]},
    )
    assert r.jobs == 1 and r.circuits == r.heuristic_evaluations - 1 and r.shots == 400 * r.circuits
    model = CQRWModel(build_graph(tiny), CQRWConfig(**PRESETS["hardware"]["cqrw"]))
    isa = backend.transpiled(model.template, measured=True)
    assert backend.usage.transpiles == 1  # the plan's own transpile: this one came from memory
    target = backend.device.target
    for inst in isa.data:
        if inst.operation.name in ("barrier", "measure"):
            continue
        qubits = tuple(isa.find_bit(q).index for q in inst.qubits)
        assert target.instruction_supported(inst.operation.name, qubits)
    assert r.length >= r.optimal_length - 1e-9
    assert r.extra["backend_settings"]["mitigation_applied"] is False


def test_failed_second_of_three_jobs_then_resume(tiny, tmp_path):
    graph = build_graph(tiny)
    first = get_backend("aer-shots", shots=100, no_disk_cache=True)
    first.max_rows = -(-(len(graph.reachable) - 1) // 3)  # three chunks
    first.checkpoint_dir = tmp_path / "jobs"
    real = first._probabilities
    calls = []

    def failing(template, rows, exact):
        calls.append(len(rows))
        if len(calls) == 2:
            raise BackendError("job 1234-fake on aer-shots failed: injected failure")
        return real(template, rows, exact)

    first._probabilities = failing
    with pytest.raises(BackendError, match="job 1234-fake on aer-shots failed: injected failure"):
        plan(tiny, planner="cqrw", graph=graph, options={"backend": first})
    assert len(list((tmp_path / "jobs").glob("*.npz"))) == 1
    second = get_backend("aer-shots", shots=100, no_disk_cache=True)
    second.max_rows, second.checkpoint_dir = first.max_rows, tmp_path / "jobs"
    r = plan(tiny, planner="cqrw", graph=graph, options={"backend": second})
    assert r.extra["resumed_jobs"] == 1 and r.jobs == 2  # exactly the missing jobs
    assert len(list((tmp_path / "jobs").glob("*.npz"))) == 3


class _FakeService:
    def __init__(self, **kwargs):
        assert kwargs.get("token") == TOKEN

    def backend(self, name):
        return FakeManilaV2()

    def least_busy(self, **kwargs):
        return FakeManilaV2()


@pytest.fixture
def fake_account(monkeypatch):
    import qiskit_ibm_runtime

    monkeypatch.setenv("QISKIT_IBM_TOKEN", TOKEN)
    monkeypatch.setattr(qiskit_ibm_runtime, "QiskitRuntimeService", _FakeService)


def test_ibm_plan_prints_the_job_plan_and_needs_yes(fake_account, capsys, tmp_path):
    argv = [
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        "cqrw",
        "--preset",
        "hardware",
        "--backend",
        "ibm:fake_manila",
        "--shots",
        "200",
        "--json",
    ]
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert "job plan on ibm:fake_manila (fake_manila)" in err and "estimated QPU time" in err
    assert "nothing submitted: pass --yes" in err and TOKEN not in err
    code = main([*argv, "--yes", "--run-dir", str(tmp_path)])
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert code == 0 and d["jobs"] == 1 and d["backend"] == "ibm:fake_manila"
    assert TOKEN not in out + err
    assert all(TOKEN.encode() not in p.read_bytes() for p in tmp_path.rglob("*") if p.is_file())


def test_job_plan_estimate_from_device_timing(tiny):
    graph = build_graph(tiny)
    backend = get_backend("fake:FakeManilaV2", shots=1000, no_disk_cache=True)
    jp = job_plan(graph, "cqrw", {"backend": backend, **PRESETS["hardware"]["cqrw"]})
    rows = len(graph.reachable) - 1
    assert jp["heuristic_jobs"] == 1 and jp["rows"] == rows
    assert jp["estimated_qpu_seconds"] == pytest.approx(rows * 1000 * jp["shot_seconds"])
    assert 2e-4 < jp["shot_seconds"] < 1e-3 and 0 < jp["estimated_success"] <= 1
    fez = get_backend("fake:FakeFez", shots=1000, no_disk_cache=True)
    qaoa = job_plan(graph, "qaoa", {"backend": fez})
    assert qaoa["setup_jobs"] == 60 and qaoa["rows"] == 60 + rows
    with pytest.raises(ValueError, match="needs a device backend"):
        job_plan(graph, "cqrw", {"backend": get_backend("aer")})


def test_mitigation_reported_not_applied_on_fake(capsys):
    code = main(
        [
            "plan",
            "--scenario",
            "20-17",
            "--planner",
            "cqrw",
            "--preset",
            "hardware",
            "--backend",
            "fake:FakeManilaV2",
            "--shots",
            "100",
            "--twirling",
            "--dd",
            "XY4",
            "--json",
        ]
    )
    d = json.loads(capsys.readouterr().out)
    assert code == 0
    assert d["backend_settings"]["mitigation"] == {"twirling": True, "dd": "XY4"}
    assert d["backend_settings"]["mitigation_applied"] is False


def test_run_dir_needs_resume(tmp_path, capsys):
    (tmp_path / "jobs").mkdir()
    (tmp_path / "jobs" / "job-x.npz").write_bytes(b"x")
    code = main(
        [
            "plan",
            "--scenario",
            "20-17",
            "--planner",
            "cqrw",
            "--backend",
            "exact",
            "--run-dir",
            str(tmp_path),
        ]
    )
    assert code == 2 and "pass --resume" in capsys.readouterr().err


def test_circuits_all_fakes_with_success(capsys):
    code = main(["circuits", "--planner", "cqrw", "--preset", "hardware", "--all-fakes", "--json"])
    reports = json.loads(capsys.readouterr().out)
    assert code == 0 and len(reports) == 7
    assert all(0 < r["transpiled"]["estimated_success"] <= 1 for r in reports)
    assert reports[0]["trotter_error"] < 0.05


def test_reproduce_on_ibm_needs_yes(fake_account, capsys):
    code = main(
        [
            "reproduce",
            "--scenarios",
            "20-17",
            "--planners",
            "euclidean,cqrw",
            "--backend",
            "ibm:fake_manila",
            "--shots",
            "100",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "job plan on ibm:fake_manila (fake_manila): 1 plans, each" not in err
    assert "job plan on ibm:fake_manila" in err and "nothing submitted: pass --yes" in err


def test_plan_closes_the_batch_it_opened(fake_account, monkeypatch):
    from qiskit_astar.backends.ibm import IBMBackend

    closed = []
    real = IBMBackend.close
    monkeypatch.setattr(
        IBMBackend, "close", lambda self: closed.append(self._batch is not None) or real(self)
    )
    env = Environment(bounds=(0, 0, 4, 4), start=(0, 0), goal=(3, 2))
    plan(
        env,
        planner="cqrw",
        options={"backend": "ibm:fake_manila", "shots": 50, **PRESETS["hardware"]["cqrw"]},
    )
    assert closed == [True]  # the Batch plan() opened through its own backend was closed
