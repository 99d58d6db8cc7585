from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import SparsePauliOp, Statevector

from qiskit_astar import BackendError
from qiskit_astar.backends import BackendConfig, TranspileCache, available_backends, get_backend
from qiskit_astar.backends import base as backends_base

Z8 = [SparsePauliOp("I" * (7 - j) + "Z" + "I" * j) for j in range(8)]


def random_template(n=8, p=40, seed=0):
    rng = np.random.default_rng(seed)
    th = ParameterVector("θ", p)
    qc = QuantumCircuit(n)
    for j in range(p):
        [qc.rx, qc.ry, qc.rz][int(rng.integers(3))](th[j], int(rng.integers(n)))
        if j % 3 == 2:
            a, b = rng.choice(n, 2, replace=False)
            qc.cx(int(a), int(b))
    return qc


@pytest.fixture(scope="module")
def template():
    return random_template()


@pytest.fixture(scope="module")
def rows():
    return np.random.default_rng(1).uniform(-np.pi, np.pi, (1000, 40))


def _statevector(qc, rows):
    states = [Statevector(qc.assign_parameters(r)) for r in rows]
    evs = np.array([[s.expectation_value(o).real for o in Z8] for s in states])
    return evs, np.array([s.probabilities() for s in states])


def test_aer_agrees_with_statevector_in_one_job(template, rows, tmp_path):
    aer = get_backend("aer", cache_dir=str(tmp_path))
    evs = aer.expectation_values(template, rows, Z8)
    assert aer.usage.jobs == 1 and aer.usage.rows == 1000 and evs.stderr is None
    probs = aer.probabilities(template, rows)
    assert aer.usage.jobs == 2 and aer.usage.transpiles == 1  # transpiled once, bound twice
    ref_evs, ref_probs = _statevector(template, rows)
    np.testing.assert_allclose(evs.values, ref_evs, atol=1e-10)
    np.testing.assert_allclose(probs.values, ref_probs, atol=1e-10)


def test_aer_shots_within_five_standard_errors(template, rows):
    sh = get_backend("aer-shots", shots=4096, seed=11)
    est = sh.expectation_values(template, rows[:200], Z8)
    ref, ref_probs = _statevector(template, rows[:200])
    z = np.abs(est.values - ref) / np.maximum(est.stderr, 1e-9)
    assert z.max() < 5
    assert sh.usage.jobs == 1 and sh.usage.shots == 200 * 4096
    probs = sh.probabilities(template, rows[:50])
    np.testing.assert_allclose(probs.values.sum(axis=1), 1)
    # where the binomial is near-Gaussian (4096 p >= 20), within 5 of its standard errors
    true = ref_probs[:50]
    big = true >= 20 / 4096
    z = np.abs(probs.values - true)[big] / np.sqrt(true * (1 - true) / 4096)[big]
    assert big.sum() > 500 and z.max() < 5


def test_aer_shots_is_seeded(template, rows):
    a = get_backend("aer-shots", shots=256, seed=3).probabilities(template, rows[:5]).values
    b = get_backend("aer-shots", shots=256, seed=3).probabilities(template, rows[:5]).values
    np.testing.assert_array_equal(a, b)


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


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (
            lambda b, t: b.probabilities(t, np.zeros((3, 39))),
            ValueError,
            r"rows must have shape \(N, 40\) for the template's 40 parameters, got \(3, 39\)",
        ),
        (
            lambda b, t: b.probabilities(t, np.full((2, 40), np.nan)),
            ValueError,
            r"rows\[0, 0\] \(parameter 'θ\[0\]'\) is nan, not a finite number",
        ),
        (
            lambda b, t: b.expectation_values(t, np.zeros((1, 40)), ["ZZ"]),
            ValueError,
            "observable 0 acts on 2 qubits, the template has 8",
        ),
    ],
)
def test_bad_rows(template, call, error, match):
    with pytest.raises(error, match=match):
        call(get_backend("aer", disk_cache=False), template)


def test_unknown_and_misused_backends():
    with pytest.raises(BackendError, match="unknown backend 'qpu'; choose exact, aer, aer-shots"):
        get_backend("qpu")
    with pytest.raises(BackendError, match="unknown fake device 'FakeNowhere'"):
        get_backend("fake:FakeNowhere")
    with pytest.raises(ValueError, match="computes exact values; use aer-shots"):
        get_backend("aer", shots=100)
    with pytest.raises(
        BackendError, match="the exact backend computes a model's numpy reference: pass reference="
    ):
        get_backend("exact")
    with pytest.raises(TypeError, match=r"get_backend\(\) config must be a name, .*, got int"):
        get_backend(3)


@pytest.mark.parametrize(
    ("settings", "error", "match"),
    [
        (
            {"name": "aer-shots", "shots": 0},
            ValueError,
            r"BackendConfig.shots must be an integer in \[1, 1e\+06\], got 0",
        ),
        ({"name": "aer-shots", "shots": -5}, ValueError, r"BackendConfig.shots must be an integer in"),
        (
            {"name": "aer-shots", "shots": 2.5},
            TypeError,
            r"BackendConfig.shots must be an integer .* got float",
        ),
        (
            {"name": "fake:FakeFez", "optimization_level": 4},
            ValueError,
            r"optimization_level must be an integer in \[0, 3\]",
        ),
        (
            {"name": "aer", "max_rows": 0},
            ValueError,
            r"BackendConfig.max_rows must be an integer >= 1, got 0",
        ),
    ],
)
def test_backend_settings_are_checked_not_reinterpreted(settings, error, match):
    """Regression: --shots 0 became 1024."""
    with pytest.raises(error, match=match):
        BackendConfig(**settings)


def test_default_shots_only_when_none_are_given():
    assert get_backend("aer-shots").shots == 1024
    assert get_backend("aer-shots", shots=7).shots == 7


def test_circuit_wider_than_device():
    wide = QuantumCircuit(6)
    wide.h(range(6))
    with pytest.raises(BackendError, match="the circuit has 6 qubits but fake_manila has 5"):
        get_backend("fake:FakeManilaV2").transpiled(wide)


def test_sampling_rejects_non_diagonal_observables(template):
    sh = get_backend("aer-shots", shots=16)
    with pytest.raises(BackendError, match="observable 0 .* is not diagonal"):
        sh.expectation_values(template, np.zeros((1, 40)), ["IIIIIIIX"])


def test_chunking_splits_jobs(template, rows):
    aer = get_backend("aer", disk_cache=False, max_rows=300)
    est = aer.probabilities(template, rows)
    assert aer.usage.jobs == 4 and est.values.shape == (1000, 256)


_REUSE = """
import json, sys
sys.path.insert(0, {tests!r})
from test_backends import random_template
from qiskit_astar.backends import get_backend
b = get_backend("fake:FakeManilaV2", cache_dir={cache!r})
b.transpiled(random_template(4, 6))
print(json.dumps(b.usage.to_dict()))
"""


def test_second_process_reuses_disk_cache(tmp_path):
    code = _REUSE.format(tests=os.path.dirname(__file__), cache=str(tmp_path))
    runs = [
        json.loads(
            subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        )
        for _ in range(2)
    ]
    assert runs[0]["transpiles"] == 1 and runs[0]["cache_hits"] == 0
    assert runs[1]["transpiles"] == 0 and runs[1]["cache_hits"] == 1


def test_truncated_cache_entry_is_rebuilt(tmp_path):
    qc = random_template(4, 6)
    get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path)).transpiled(qc)
    (entry,) = (tmp_path / "transpiled").glob("*.qpy")
    other = tmp_path / "transpiled" / "unrelated.qpy"
    other.write_bytes(b"keep me")
    entry.write_bytes(entry.read_bytes()[: entry.stat().st_size // 2])  # cut mid-write
    backends_base._TRANSPILED.clear()  # as in a new process: the disk cache is read again
    fresh = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    with pytest.warns(RuntimeWarning, match="ignoring corrupt transpile cache entry"):
        isa = fresh.transpiled(qc)
    assert fresh.usage.transpiles == 1 and isa.num_qubits == 5
    assert other.read_bytes() == b"keep me"
    backends_base._TRANSPILED.clear()
    again = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again.transpiled(qc)
    assert again.usage.cache_hits == 1


def test_a_template_is_transpiled_once_per_process_and_target(tmp_path):
    qc = random_template(4, 6)
    first = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    isa = first.transpiled(qc)
    second = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path / "empty"))  # nothing on disk
    assert second.transpiled(qc) is isa and second.usage.cache_hits == 1 and second.usage.transpiles == 0
    other = random_template(4, 6)  # an equal circuit, another object: not taken from the memo
    third = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path / "empty2"))
    assert third.transpiled(other) is not isa and third.usage.transpiles == 1


def test_cache_key_ignores_parameter_identity():
    cache = TranspileCache(False)
    assert cache.key(random_template(3, 5), {"t": 1}) == cache.key(random_template(3, 5), {"t": 1})
    assert cache.key(random_template(3, 5), {"t": 1}) != cache.key(random_template(3, 5), {"t": 2})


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

    from qiskit_astar.backends.ibm import IBMBackend

    qc = QuantumCircuit(2)
    th = ParameterVector("t", 1)
    qc.ry(th[0], 0)
    qc.cx(0, 1)
    ibm = IBMBackend(device=FakeManilaV2(), shots=1000, twirling=False)
    rows = np.array([[0.0], [np.pi]])
    probs = ibm.probabilities(qc, rows)
    assert probs.values[0, 0] > 0.8 and probs.values[1, 3] > 0.8
    evs = ibm.expectation_values(qc, rows, ["ZZ", "IZ"])
    assert evs.values.shape == (2, 2) and evs.stderr is not None
    assert abs(evs.values[1, 1] + 1) < 0.3
    ibm.close()
    assert ibm.usage.jobs == 2


def test_available_backends_lists_every_kind():
    names = [b["name"] for b in available_backends()]
    objects = ["BackendV2 object", "BaseSamplerV2 object", "BaseEstimatorV2 object"]
    assert names == ["exact", "aer", "aer-shots", "fake:NAME", "ibm[:NAME]", *objects]


def test_backend_is_a_deprecated_alias_of_runner():
    import qiskit_astar
    from qiskit_astar import backends

    with pytest.warns(DeprecationWarning, match="now called Runner .*not a qiskit.providers.Backend"):
        assert backends.Backend is backends.Runner
    with pytest.warns(DeprecationWarning, match="now called Runner"):
        assert qiskit_astar.Backend is qiskit_astar.Runner
