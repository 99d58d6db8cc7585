"""Reuse by identity: every declared key misses when any one input changes and hits in a new
process for the same inputs; the collisions that keys made of names caused, with their
negative controls (a key made of names, as before, gives the wrong value in the same test).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from qiskit import ClassicalRegister, QuantumCircuit, QuantumRegister
from qiskit.circuit import Parameter
from qiskit.circuit.library import PauliEvolutionGate
from qiskit.quantum_info import SparsePauliOp, Statevector

from qiskit_astar.backends import CompactSampler, TranspileCache, get_backend
from qiskit_astar.backends.identity import KEYS, KINDS, digest


def _evolution(op: str) -> QuantumCircuit:
    """exp(-i t op) on |+>."""
    t = Parameter("t")
    qc = QuantumCircuit(1)
    qc.h(0)
    qc.append(PauliEvolutionGate(SparsePauliOp(op), t), [0])
    return qc


def _mixer(gate: str) -> QuantumCircuit:
    inner = QuantumCircuit(1, name="mixer")
    getattr(inner, gate)(0)
    outer = QuantumCircuit(1)
    outer.ry(Parameter("a"), 0)
    outer.append(inner.to_gate(), [0])
    return outer


def _measured(registers: str) -> QuantumCircuit:
    """X on qubit 0 of two, measured into one 2-bit register or two 1-bit registers a, b."""
    q = QuantumRegister(2, "q")
    cregs = [ClassicalRegister(2, "c")] if registers == "one" else [ClassicalRegister(1, n) for n in "ab"]
    qc = QuantumCircuit(q, *cregs)
    qc.x(0)
    qc.measure([0, 1], [0, 1])
    return qc


SAMPLES = {
    "circuit": (_evolution("Z"), _evolution("X")),
    "json": ({"level": 2, "seed": 0}, {"level": 2, "seed": 1}),
    "array": (np.zeros((2, 3)), np.array([[0.0, 0, 0], [0, 0, 1e-12]])),
    "text": ("2.6.3", "2.6.4"),
}
"""Two different values of each kind of key input."""

CASES = [(k, name) for k, key in sorted(KEYS.items()) for name in sorted(key.inputs)]


def _base(key: str) -> dict:
    return {name: SAMPLES[kind][0] for name, kind in KEYS[key].inputs.items()}


def test_every_kind_has_samples():
    assert set(SAMPLES) == set(KINDS)  # a new kind needs two values here to be tested


@pytest.mark.parametrize(("key", "name"), CASES, ids=[f"{k}-{n}" for k, n in CASES])
def test_changing_any_one_declared_input_changes_the_key(key, name):
    values = _base(key)
    changed = {**values, name: SAMPLES[KEYS[key].inputs[name]][1]}
    assert KEYS[key](**values) != KEYS[key](**changed)
    assert KEYS[key](**values) == KEYS[key](**_base(key))  # equal inputs built again: the same key


@pytest.mark.parametrize("key", sorted(KEYS))
def test_a_key_takes_exactly_its_declared_inputs(key):
    values = _base(key)
    with pytest.raises(TypeError, match="missing"):
        KEYS[key](**dict(list(values.items())[1:]))
    with pytest.raises(TypeError, match="unknown"):
        KEYS[key](**values, extra=1)


_IN_ANOTHER_PROCESS = """
import json, sys
sys.path.insert(0, {here!r})
from test_identity import KEYS, _base
print(json.dumps({{k: KEYS[k](**_base(k)) for k in KEYS}}))
"""


def test_the_same_inputs_give_the_same_keys_in_another_process():
    code = _IN_ANOTHER_PROCESS.format(here=os.path.dirname(__file__))
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert json.loads(out.stdout) == {k: KEYS[k](**_base(k)) for k in KEYS}


@pytest.mark.parametrize(
    ("one", "other"),
    [
        (_evolution("Z"), _evolution("X")),  # same name, time and qubits; another operator
        (_mixer("x"), _mixer("z")),  # two sub-circuit gates both named "mixer"
        (_measured("one"), _measured("two")),  # the same gates into other classical registers
    ],
    ids=["pauli-evolution", "named-subcircuit", "registers"],
)
def test_circuits_that_print_alike_have_different_keys(one, other):
    assert digest("circuit", one) != digest("circuit", other)
    assert digest("circuit", one) == digest("circuit", one.copy())


def test_a_circuit_edited_in_place_gets_a_new_key():
    qc = _evolution("Z")
    before = digest("circuit", qc)
    qc.data[1] = qc.data[1].replace(operation=PauliEvolutionGate(SparsePauliOp("Y"), qc.parameters[0]))
    assert digest("circuit", qc) != before and len(qc.data) == 2  # the same length, another gate


def _by_name(circuit, target):
    """The key made of names, qubits and printed parameters that the transpile cache once used:
    the negative control of the collisions below."""
    parts = [circuit.num_qubits, circuit.num_clbits]
    for inst in circuit.data:
        parts.append([inst.operation.name, [circuit.find_bit(q).index for q in inst.qubits]])
        parts.append([str(p) for p in inst.operation.params])
    return hashlib.sha256(json.dumps([parts, target], default=str).encode()).hexdigest()


def _x_after(op: str, runner) -> float:
    return float(runner.expectation_values(_evolution(op), np.array([[0.4]]), ["X"]).values[0, 0])


@pytest.mark.parametrize("by_name", [False, True], ids=["content", "names-negative-control"])
def test_two_evolutions_of_one_time_on_one_runner(tmp_path, monkeypatch, by_name):
    if by_name:
        monkeypatch.setattr(TranspileCache, "key", lambda self, c, t: _by_name(c, t))
    TranspileCache.forget()
    runner = get_backend("aer", cache_dir=str(tmp_path))
    first = _x_after("Z", runner)
    second = _x_after("X", runner)
    TranspileCache.forget()
    oracle = [
        Statevector(_evolution(op).assign_parameters([0.4])).expectation_value(SparsePauliOp("X")).real
        for op in ("Z", "X")
    ]
    assert first == pytest.approx(oracle[0], abs=1e-9)
    assert oracle == pytest.approx([np.cos(0.8), 1.0])
    assert (second == pytest.approx(oracle[1], abs=1e-9)) is not by_name


_MIXER_PROCESS = """
import sys
sys.path.insert(0, {here!r})
import numpy as np
from test_identity import _mixer
from qiskit_astar.backends import get_backend
r = get_backend("aer", cache_dir={cache!r})
print(float(r.expectation_values(_mixer({gate!r}), np.array([[0.0]]), ["Z"]).values[0, 0]))
"""


def test_named_subcircuits_are_told_apart_across_processes(tmp_path):
    def z_after(gate: str) -> float:
        code = _MIXER_PROCESS.format(here=os.path.dirname(__file__), cache=str(tmp_path), gate=gate)
        return float(
            subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        )

    assert z_after("x") == pytest.approx(-1.0)  # X|0> = |1>
    assert z_after("z") == pytest.approx(1.0)  # written after the other, into the same folder
    assert len(list((tmp_path / "transpiled").glob("*.qpy"))) == 2


def test_compact_sampler_reads_each_register_layout_from_its_own_circuit():
    from qiskit import transpile
    from qiskit_ibm_runtime.fake_provider import FakeManilaV2

    device = FakeManilaV2()
    sampler = CompactSampler(device, seed=3, noise_scale=0.0)
    one, two = (transpile(_measured(r), device, seed_transpiler=0) for r in ("one", "two"))
    (first,) = sampler.run([one]).result()
    (second,) = sampler.run([two]).result()
    (fresh,) = CompactSampler(device, seed=3, noise_scale=0.0).run([two]).result()
    assert first.data.c.get_counts() == {"01": 1024}  # qubit 0 flipped: bit 0 of c
    assert second.data.a.get_counts() == fresh.data.a.get_counts() == {"1": 1024}
    assert second.data.b.get_counts() == fresh.data.b.get_counts() == {"0": 1024}


def _template() -> QuantumCircuit:
    qc = QuantumCircuit(2)
    qc.ry(Parameter("a"), 0)
    qc.cx(0, 1)
    return qc


def test_a_checkpoint_is_read_back_only_by_the_runner_that_wrote_it(tmp_path):
    rows = np.array([[0.3], [1.1]])
    with get_backend("aer-shots", shots=100, seed=1, checkpoint_dir=str(tmp_path)) as few:
        few.probabilities(_template(), rows)
    with get_backend("aer-shots", shots=5000, seed=1, checkpoint_dir=str(tmp_path)) as many:
        est = many.probabilities(_template(), rows)
    assert many.usage.resumed_jobs == 0 and est.shots == 5000 and many.usage.shots == 2 * 5000
    with get_backend("aer-shots", shots=100, seed=1, checkpoint_dir=str(tmp_path)) as again:
        again.probabilities(_template(), rows)
    assert again.usage.resumed_jobs == 1 and again.usage.shots == 0


def test_a_checkpoint_records_the_seeds_its_job_drew(tmp_path):
    """The same rows as a run's second job are not its first job: each draws its own seed."""
    rows = np.array([[0.3], [1.1]])
    with get_backend("aer-shots", shots=100, seed=1, checkpoint_dir=str(tmp_path)) as first:
        first.probabilities(_template(), rows)
        first.probabilities(_template(), rows)
    assert first.usage.resumed_jobs == 0 and first.usage.jobs == 2
    with get_backend("aer-shots", shots=100, seed=1, checkpoint_dir=str(tmp_path)) as resumed:
        resumed.probabilities(_template(), rows)
        resumed.probabilities(_template(), rows)
    assert resumed.usage.resumed_jobs == 2 and resumed.usage.jobs == 0
