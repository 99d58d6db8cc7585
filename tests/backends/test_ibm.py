"""Fake devices and the IBM code path (local testing mode), credentials never shown."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import SparsePauliOp, Statevector

from qiskit_astar.backends import BackendConfig, TranspileCache, get_backend


def test_fake_device_end_to_end_isa():
    th = ParameterVector("t", 2)
    qc = QuantumCircuit(2)
    qc.ry(th[0], 0)
    qc.cx(0, 1)
    qc.rx(th[1], 1)
    fake = get_backend("fake:FakeFez", shots=2000, disk_cache=False)
    isa = fake.transpiled(qc, measured=True)
    target = fake.device.target
    for inst in isa.data:  # every operation is native on the qubits it acts on
        if inst.operation.name in ("barrier", "measure"):
            continue
        qubits = tuple(isa.find_bit(q).index for q in inst.qubits)
        assert target.instruction_supported(inst.operation.name, qubits), inst.operation.name
    rows = np.array([[0.0, 0.0], [np.pi, 0.0], [np.pi / 2, np.pi]])
    est = fake.expectation_values(qc, rows, [SparsePauliOp("IZ"), SparsePauliOp("ZI")])
    assert fake.usage.jobs == 1
    ideal = np.array([[1, 1], [-1, -1], [0, 0]])
    assert np.abs(est.values - ideal).max() < 0.15  # device noise, 2000 shots
    assert fake.describe()["mitigation_applied"] is False


TOKEN = "SECRET-TOKEN-do-not-print-0123456789"


def _cli(home, *argv, env_extra=None):
    env = {k: v for k, v in os.environ.items() if not k.startswith("QISKIT_IBM")}
    env.update(HOME=str(home), QISKIT_ASTAR_CACHE_DIR=str(home / "cache"), **(env_extra or {}))
    return subprocess.run(
        [sys.executable, "-m", "qiskit_astar.cli", *argv], capture_output=True, text=True, env=env
    )


def test_backends_without_credentials(tmp_path):
    proc = _cli(tmp_path, "backends", "--json")
    assert proc.returncode == 0
    ibm = [b for b in json.loads(proc.stdout) if b["name"].startswith("ibm")][0]
    assert ibm["available"] is False and ibm["detail"].startswith("no credentials found; qiskit-ibm-runtime ")
    assert "(supported: 0.50-0.51)" in ibm["detail"]
    env = {k: v for k, v in os.environ.items() if not k.startswith("QISKIT_IBM")}
    env["HOME"] = str(tmp_path)
    code = (
        "from qiskit_astar.backends import get_backend\ntry:\n get_backend('ibm')\n"
        "except Exception as e:\n print(e)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert "ibm: no IBM Quantum credentials found; set QISKIT_IBM_TOKEN" in out.stdout


def test_token_never_appears(tmp_path):
    from qiskit_ibm_runtime import QiskitRuntimeService

    filename = tmp_path / ".qiskit" / "qiskit-ibm.json"
    QiskitRuntimeService.save_account(
        token=TOKEN,
        instance="crn:fake-instance",
        name="fake",
        filename=str(filename),
        set_as_default=True,
    )
    token_env = {"QISKIT_IBM_TOKEN": TOKEN}
    plan = ("plan", "--scenario", "20-17", "--planner", "qaoa,cqrw", "--preset", "hardware", "--json")
    outputs = [
        _cli(tmp_path, "backends", "--json"),
        _cli(tmp_path, "backends"),
        _cli(tmp_path, "backends", "--json", env_extra=token_env),
        _cli(tmp_path, *plan, env_extra=token_env),  # writes both caches
    ]
    for proc in outputs:
        assert proc.returncode == 0, proc.stderr
        assert TOKEN not in proc.stdout + proc.stderr
    assert json.loads(outputs[0].stdout)[-1]["available"] is True
    assert "saved account fake" in outputs[0].stdout
    written = [p for p in (tmp_path / "cache").rglob("*") if p.is_file()]
    assert {p.parent.name for p in written} == {"qaoa", "transpiled"}
    for path in written:
        assert TOKEN.encode() not in path.read_bytes()


@pytest.mark.filterwarnings("error::DeprecationWarning:qiskit_astar")
def test_ibm_code_path_through_local_testing_mode():
    from qiskit_ibm_runtime.fake_provider import FakeManilaV2

    from qiskit_astar.backends.ibm import ibm_runner

    qc = QuantumCircuit(2)
    th = ParameterVector("t", 1)
    qc.ry(th[0], 0)
    qc.cx(0, 1)
    ibm = ibm_runner(device=FakeManilaV2(), shots=1000)
    rows = np.array([[0.0], [np.pi]])
    probs = ibm.probabilities(qc, rows)
    assert probs.values[0, 0] > 0.8 and probs.values[1, 3] > 0.8
    evs = ibm.expectation_values(qc, rows, ["ZZ", "IZ"])
    assert evs.values.shape == (2, 2) and evs.stderr is not None
    assert abs(evs.values[1, 1] + 1) < 0.3
    ibm.close()
    assert ibm.usage.jobs == 2


def test_the_ibm_path_mitigates_expectation_values_and_records_it():
    """ZNE on the IBM path runs every row at its three scales and says so (it was dropped)."""
    from qiskit_ibm_runtime.fake_provider import FakeManilaV2

    from qiskit_astar.backends.ibm import ibm_runner

    qc = QuantumCircuit(2)
    th = ParameterVector("t", 1)
    qc.ry(th[0], 0)
    qc.cx(0, 1)
    rows = np.array([[0.0], [np.pi / 2], [np.pi]])
    plain = ibm_runner(device=FakeManilaV2(), shots=2000, cache=TranspileCache(False))
    zne = ibm_runner(device=FakeManilaV2(), shots=2000, mitigation="zne", cache=TranspileCache(False))
    with plain, zne:
        est = zne.expectation_values(qc, rows, ["ZZ", "IZ"])
        plain.expectation_values(qc, rows, ["ZZ", "IZ"])
    assert (zne.usage.jobs, zne.usage.circuits, zne.usage.shots) == (3, 9, 9 * 2000)
    assert (plain.usage.jobs, plain.usage.circuits) == (1, 3)
    described = zne.describe()
    assert described["mitigation_applied"] is True and described["mitigation"]["estimates"]["zne_scales"] == [
        1,
        3,
        5,
    ]
    assert plain.describe()["mitigation_applied"] is False and plain.describe() != described
    ideal = np.array(
        [
            [
                Statevector(qc.assign_parameters(r)).expectation_value(SparsePauliOp(o)).real
                for o in ("ZZ", "IZ")
            ]
            for r in rows
        ]
    )
    assert np.abs(est.values - ideal).max() < 5 * est.stderr.max()


def test_resilience_level_goes_to_ibms_own_estimator_and_excludes_ours():
    from qiskit_ibm_runtime.fake_provider import FakeManilaV2

    from qiskit_astar.backends.ibm import ibm_runner

    qc = QuantumCircuit(2)
    qc.ry(ParameterVector("t", 1)[0], 0)
    qc.cx(0, 1)
    with ibm_runner(
        device=FakeManilaV2(), shots=500, resilience_level=0, cache=TranspileCache(False)
    ) as runner:
        est = runner.expectation_values(qc, np.array([[np.pi]]), ["ZZ", "IZ"])
        assert runner.describe()["mitigation"] == {"resilience_level": 0}
    assert abs(est.values[0, 1] + 1) < 0.3 and abs(est.values[0, 0] - 1) < 0.3
    with pytest.raises(
        ValueError, match="resilience_level applies without BackendConfig.mitigation, not beside"
    ):
        BackendConfig(name="ibm:ibm_fez", resilience_level=1, mitigation="readout")


def test_the_credentials_found_are_the_accounts_the_runtime_saved(tmp_path, monkeypatch):
    from qiskit_ibm_runtime import QiskitRuntimeService

    from qiskit_astar.backends.available import credentials_source

    monkeypatch.delenv("QISKIT_IBM_TOKEN", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert credentials_source() is None
    filename = tmp_path / ".qiskit" / "qiskit-ibm.json"
    for name in ("second", "first"):
        QiskitRuntimeService.save_account(token=TOKEN, instance="crn:x", name=name, filename=str(filename))
    saved = QiskitRuntimeService.saved_accounts(filename=str(filename))
    assert (
        credentials_source() == f"saved account {', '.join(sorted(saved))}" == "saved account first, second"
    )
    monkeypatch.setenv("QISKIT_IBM_TOKEN", TOKEN)
    assert credentials_source() == "environment variable QISKIT_IBM_TOKEN"
    monkeypatch.delenv("QISKIT_IBM_TOKEN")
    for broken in ("{not json", "[1, 2]", ""):
        filename.write_text(broken)
        assert credentials_source() is None
