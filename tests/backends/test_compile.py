"""The Aer compiler's pass manager: the circuits of Qiskit's own level-1 preset for Aer, made
without the transpiler's plugin discovery (which imports qiskit-ibm-runtime)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import pytest
from qiskit import QuantumCircuit
from qiskit.circuit.library import PauliEvolutionGate, QFTGate, UnitaryGate
from qiskit.quantum_info import SparsePauliOp, random_unitary
from qiskit.transpiler import generate_preset_pass_manager

from qiskit_astar import PLANNERS, build_graph, generate_scenario
from qiskit_astar.backends.compile import AER_OPTIONS, aer_pass_manager


def _templates():
    graph = build_graph(generate_scenario("20-17", seed=0))
    for name, settings in [
        ("qaoa", {"synthesis": ["gray", "flag"], "p": [1, 2]}),
        ("cqrw", {"formula": ["lie", "suzuki2"], "rotations": ["ladder", "ppr"], "qubits": [2, 4]}),
    ]:
        spec = PLANNERS[name]
        for preset in ("default", "hardware"):
            config = spec.make_config(preset)
            for field, values in settings.items():
                for value in values:
                    changed = dataclasses.replace(config, **{field: type(getattr(config, field))(value)})
                    yield f"{name}-{preset}-{field}={value}", spec.checked_model(graph, changed).template


def _others():
    ccx = QuantumCircuit(3, 3, name="ccx-measured")
    ccx.h(0)
    ccx.ccx(0, 1, 2)
    ccx.barrier()
    ccx.measure(range(3), range(3))
    wide = QuantumCircuit(4, name="qft-unitary-evolution")
    wide.append(QFTGate(3), [0, 1, 2])
    wide.append(UnitaryGate(random_unitary(4, seed=3)), [1, 3])
    wide.append(PauliEvolutionGate(SparsePauliOp(["XXZ", "YIY"], [0.3, -0.7]), time=0.4), [0, 2, 3])
    wide.h(0)
    wide.h(0)  # cancelled
    return [(c.name, c) for c in (ccx, wide)]


CIRCUITS = [*_templates(), *_others()]


@pytest.fixture(scope="module")
def preset():
    from qiskit_aer import AerSimulator

    sim = AerSimulator(method="statevector", **AER_OPTIONS)
    return generate_preset_pass_manager(optimization_level=1, backend=sim, seed_transpiler=0)


@pytest.mark.parametrize(("name", "circuit"), CIRCUITS, ids=[n for n, _ in CIRCUITS])
def test_the_aer_pass_manager_gives_the_circuits_of_qiskits_level_1_preset(preset, name, circuit):
    ours = aer_pass_manager().run(circuit)
    assert ours == preset.run(circuit)


def test_making_and_running_the_aer_pass_manager_imports_no_transpiler_plugin():
    code = (
        "import sys\nfrom qiskit import QuantumCircuit\n"
        "from qiskit_astar.backends.compile import aer_pass_manager\n"
        "qc = QuantumCircuit(3)\nqc.ccx(0, 1, 2)\naer_pass_manager().run(qc)\n"
        "print(sorted(m for m in sys.modules if m.startswith('qiskit_ibm_runtime')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
