"""ISA plans on fake devices, eager one-job plans, job plan and --yes gate, checkpoints."""

from __future__ import annotations

import json

import pytest
from qiskit import QuantumCircuit
from qiskit_ibm_runtime.fake_provider import FakeManilaV2
from shapely.geometry import box

from qiskit_astar import BackendError, Environment, build_graph, plan
from qiskit_astar.backends import BackendConfig, get_backend
from qiskit_astar.backends.cache import TranspileCache
from qiskit_astar.cli import main
from qiskit_astar.models import CQRWConfig, CQRWModel
from qiskit_astar.planner import PLANNERS

HARDWARE = dict(PLANNERS["cqrw"].presets["hardware"])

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


@pytest.mark.usefixtures("new_process")
def test_eager_plan_on_fake_fez_is_one_isa_job(tiny):
    TranspileCache.forget()  # as in a new process: the plan transpiles
    backend = get_backend("fake:FakeFez", shots=400, disk_cache=False)
    r = plan(tiny, planner="cqrw", schedule="eager", preset="hardware", backend=backend)
    assert r.jobs == 1 and r.circuits == r.heuristic_evaluations - 1 and r.shots == 400 * r.circuits
    model = CQRWModel(build_graph(tiny), CQRWConfig(**HARDWARE))
    isa = backend.transpiled(model.template, measured=True)
    assert backend.usage.transpiles == 1  # the plan's own transpile: this one came from memory
    target = backend.device.target
    for inst in isa.data:
        if inst.operation.name in ("barrier", "measure"):
            continue
        qubits = tuple(isa.find_bit(q).index for q in inst.qubits)
        assert target.instruction_supported(inst.operation.name, qubits)
    assert r.length >= r.optimal_length - 1e-9
    assert r.stats.backend_settings["mitigation_applied"] is False  # none was asked for


def test_failed_second_of_three_jobs_then_resume(tiny, tmp_path):
    graph = build_graph(tiny)
    settings = {
        "shots": 100,
        "disk_cache": False,
        "max_rows": -(-(len(graph.reachable) - 1) // 3),  # three chunks
        "checkpoint_dir": str(tmp_path / "jobs"),
    }
    first = get_backend("aer-shots", **settings)
    real = first.executor.probabilities
    calls = []

    def failing(template, rows, *args, **kwargs):
        calls.append(len(rows))
        if len(calls) == 2:
            raise BackendError("job 1234-fake on aer-shots failed: injected failure")
        return real(template, rows, *args, **kwargs)

    first.executor.probabilities = failing  # type: ignore[method-assign]
    with pytest.raises(BackendError, match="job 1234-fake on aer-shots failed: injected failure"):
        plan(tiny, planner="cqrw", graph=graph, backend=first)
    assert len(list((tmp_path / "jobs").glob("*.npz"))) == 1
    second = get_backend("aer-shots", **settings)
    r = plan(tiny, planner="cqrw", graph=graph, backend=second)
    assert r.stats.usage.resumed_jobs == 1 and r.jobs == 2  # exactly the missing jobs
    assert len(list((tmp_path / "jobs").glob("*.npz"))) == 3
    uninterrupted = get_backend("aer-shots", **{**settings, "checkpoint_dir": None})
    full = plan(tiny, planner="cqrw", graph=graph, backend=uninterrupted)
    assert r.path == full.path and r.expansions == full.expansions  # seeded per job: same values


@pytest.mark.parametrize(
    "damage",
    [lambda b: b[: len(b) // 2], lambda b: b"", lambda b: b"PK\x03\x04 not a zip"],
    ids=["truncated", "empty", "foreign"],
)
def test_damaged_checkpoint_is_recomputed_not_fatal(tiny, tmp_path, damage):
    """Regression: EOFError / BadZipFile tracebacks until the files were deleted."""
    graph = build_graph(tiny)
    settings = {"shots": 100, "disk_cache": False, "checkpoint_dir": str(tmp_path / "jobs")}
    before = plan(tiny, planner="cqrw", graph=graph, backend=get_backend("aer-shots", **settings))
    (ckpt,) = (tmp_path / "jobs").glob("*.npz")
    ckpt.write_bytes(damage(ckpt.read_bytes()))
    with pytest.warns(RuntimeWarning, match="ignoring damaged job checkpoint"):
        after = plan(tiny, planner="cqrw", graph=graph, backend=get_backend("aer-shots", **settings))
    assert after.stats.usage.resumed_jobs == 0 and after.jobs == 1 and after.path == before.path
    again = plan(tiny, planner="cqrw", graph=graph, backend=get_backend("aer-shots", **settings))
    assert again.stats.usage.resumed_jobs == 1 and again.jobs == 0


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
    assert code == 0 and d["jobs"] == d["heuristic_batches"] and d["backend"] == "ibm:fake_manila"
    assert d["schedule"] == "frontier" and "frontier schedule:" in err
    assert TOKEN not in out + err
    assert all(TOKEN.encode() not in p.read_bytes() for p in tmp_path.rglob("*") if p.is_file())


def test_job_plan_estimate_from_device_timing(tiny):
    graph = build_graph(tiny)
    backend = get_backend("fake:FakeManilaV2", shots=1000, disk_cache=False)
    cqrw = PLANNERS["cqrw"]
    jp = cqrw.job_plan(graph, cqrw.make_config("hardware"), backend)
    rows = len(graph.reachable) - 1
    assert jp.heuristic_jobs == 1 and jp.rows == rows
    assert jp.estimated_qpu_seconds == pytest.approx(rows * 1000 * jp.shot_seconds)
    # the device's own numbers: one shot is the ISA schedule plus the repetition delay
    isa = backend.transpiled(CQRWModel(graph, cqrw.make_config("hardware")).template, measured=True)
    delay = backend.device.configuration().default_rep_delay
    assert jp.shot_seconds == pytest.approx(isa.estimate_duration(backend.device.target, unit="s") + delay)
    fez = get_backend("fake:FakeFez", shots=1000, disk_cache=False)
    qaoa = PLANNERS["qaoa"].job_plan(graph, PLANNERS["qaoa"].make_config(), fez)
    assert qaoa.setup_jobs == 0 and qaoa.rows == rows  # optimised on the exact model
    on_device = PLANNERS["qaoa"].job_plan(graph, PLANNERS["qaoa"].make_config(optimize_on="backend"), fez)
    assert on_device.setup_jobs == 60 and on_device.rows == 60 + rows
    local = cqrw.job_plan(graph, cqrw.make_config(), get_backend("aer"), schedule="eager")
    assert not local.on_device and local.rows == rows and local.estimated_qpu_seconds is None


@pytest.mark.filterwarnings("error::DeprecationWarning:qiskit_astar")
def test_twirled_plan_on_a_fake_device_takes_the_shots_it_returns(capsys):
    """Regression: with twirling the service returns randomizations x shots per
    randomization (1024 for 1000); the old code reshaped with the requested count and failed."""
    argv = [
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        "cqrw",
        "--preset",
        "hardware",
        "--backend",
        "fake:FakeManilaV2",
    ]
    code = main([*argv, "--shots", "1000", "--twirling", "--dd", "XY4", "--schedule", "eager", "--json"])
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert code == 0, err
    assert d["backend_settings"]["mitigation"] == {"twirling": True, "dd": "XY4"}
    assert d["backend_settings"]["mitigation_applied"] is True
    per_row = d["shots"] / d["circuits"]
    assert per_row >= 1000 and per_row == int(per_row)  # what came back, not what was asked
    assert d["device_error"]["mean"] < 0.5
    qaoa = [*argv[:4], "qaoa", *argv[5:]]
    code = main([*qaoa, "--resilience-level", "1"])
    assert code == 2 and "--resilience-level applies to IBM Quantum" in capsys.readouterr().err
    code = main([*argv, "--backend", "ibm:ibm_fez", "--resilience-level", "1"])  # cqrw estimates nothing
    err = capsys.readouterr().err
    assert code == 2 and "--resilience-level applies to planners whose heuristic asks for expectation" in err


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
    assert code == 0
    devices = ["fez", "torino", "marrakesh", "kingston", "sherbrooke", "brisbane", "kyiv"]
    assert [r["transpiled"]["device"] for r in reports] == [f"fake_{d}" for d in devices]
    # Fez, against qiskit's own transpiler and the device Target's error rates
    from qiskit.transpiler import generate_preset_pass_manager
    from qiskit_ibm_runtime.fake_provider import FakeFez

    from qiskit_astar import generate_scenario

    fez = FakeFez()
    template = CQRWModel(build_graph(generate_scenario("30-35")), CQRWConfig(**HARDWARE)).template.copy()
    template.measure_all()
    isa = generate_preset_pass_manager(optimization_level=2, backend=fez, seed_transpiler=0).run(template)
    two = [i for i in isa.data if len(i.qubits) == 2 and i.operation.name != "barrier"]
    success = 1.0
    for inst in isa.data:
        if inst.operation.name == "barrier":
            continue
        props = fez.target[inst.operation.name].get(tuple(isa.find_bit(q).index for q in inst.qubits))
        if props is not None and props.error is not None:
            success *= 1 - props.error
    assert reports[0]["transpiled"]["two_qubit_gates"] == len(two)
    assert reports[0]["transpiled"]["estimated_success"] == pytest.approx(success)
    model = CQRWModel(build_graph(generate_scenario("30-35")), CQRWConfig(**HARDWARE))
    assert reports[0]["trotter_error"] == pytest.approx(model.circuit_diagnostics()["trotter_error"])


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
    from qiskit_astar.backends.ibm import _Mode

    closed = []
    real = _Mode.close
    monkeypatch.setattr(_Mode, "close", lambda self: closed.append(self._opened is not None) or real(self))
    env = Environment(bounds=(0, 0, 4, 4), start=(0, 0), goal=(3, 2))
    plan(env, planner="cqrw", preset="hardware", backend=BackendConfig(name="ibm:fake_manila", shots=50))
    assert closed == [True]  # the Batch plan() opened through its own backend was closed


def test_ibm_connection_error_keeps_the_service_reason_not_the_token(monkeypatch):
    """Regression: the message hid the service's reason."""
    import qiskit_ibm_runtime

    class _Refusing:
        def __init__(self, **kwargs):
            raise RuntimeError(f"403 Client Error: Forbidden: bad instance for token {kwargs['token']}")

    monkeypatch.setenv("QISKIT_IBM_TOKEN", TOKEN)
    monkeypatch.setattr(qiskit_ibm_runtime, "QiskitRuntimeService", _Refusing)
    with pytest.raises(
        BackendError, match="403 Client Error: Forbidden: bad instance for token \\*\\*\\*"
    ) as info:
        _ = get_backend("ibm:ibm_fez").device
    assert TOKEN not in str(info.value)


def test_reproduce_on_a_fake_device_reports_the_isa_cost(tmp_path):
    from qiskit_astar.experiments import ReproductionSettings, reproduce
    from qiskit_astar.experiments.report import device_rows, markdown_report, summarize
    from qiskit_astar.scenarios import generate_scenario

    backend = BackendConfig(name="fake:FakeManilaV2", shots=64, cache_dir=str(tmp_path))
    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("cqrw",),
        backend=backend,
        preset="hardware",
        cache_dir=str(tmp_path),
    )
    cells = reproduce(settings)
    (row,) = device_rows(cells, settings)
    cell = cells[0].planners["cqrw"]
    model = CQRWModel(
        build_graph(generate_scenario("20-17", seed=0)),
        CQRWConfig(qubits=2, steps=1, formula="lie", rotations="ladder"),
    )
    with get_backend(backend) as device:
        isa = device.transpiled(model.template, measured=True)
        shot = (
            isa.estimate_duration(device.device.target, unit="s")
            + device.device.configuration().default_rep_delay
        )
    assert row.two_qubit_gates == sum(
        1 for i in isa.data if i.operation.num_qubits == 2 and i.operation.name != "barrier"
    )
    assert row.qpu_seconds == pytest.approx(cell.shots * shot)
    assert row.rows == cell.circuits and cell.shots == 64 * cell.circuits
    assert 0 < row.estimated_success < 1 and row.device_error == cell.device_error
    assert row.exact_spread == cell.exact_spread and row.shots == cell.shots
    md = markdown_report(summarize(cells, settings.labels()), settings, cells)
    assert "On the device: `fake:FakeManilaV2`" in md
    assert f"| {cell.device_error:.3f} | {cell.exact_spread:.3f} | {row.two_qubit_gates} |" in md


@pytest.mark.parametrize("scale", [0.0, 0.5, 2.0])
def test_the_estimated_success_of_a_scaled_fake_device_scales_its_error_rates(scale):
    """It was FakeManila's own at every noise_scale (0.547 for FakeFez at noise 0)."""
    from qiskit_astar.backends import device_report
    from qiskit_astar.backends.compact import _restricted_target, active_qubits

    qc = QuantumCircuit(2)
    qc.h(0)
    qc.cx(0, 1)
    with get_backend("fake:FakeManilaV2", noise_scale=scale) as runner:
        report = device_report(qc, runner)
        isa = runner.transpiled(qc, measured=True)
        qubits = active_qubits(isa)
        noisy = _restricted_target(runner.target, qubits, scale)  # the noise model's own rates
    remap = {q: i for i, q in enumerate(qubits)}
    expected = 1.0
    for inst in isa.data:
        if inst.operation.name in ("barrier", "delay"):
            continue
        qargs = tuple(remap[isa.find_bit(q).index] for q in inst.qubits)
        expected *= 1.0 - noisy[inst.operation.name][qargs].error
    assert report["estimated_success"] == pytest.approx(expected)
    assert (report["estimated_success"] == 1.0) == (scale == 0.0)
