"""The fake devices' fast path: the ISA circuit on its active qubits with the device's noise
restricted to them samples the same distribution as the runtime's local testing mode."""

from __future__ import annotations

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit_ibm_runtime.fake_provider import FakeManilaV2
from scipy.stats import chi2

from qiskit_astar import build_graph, generate_scenario
from qiskit_astar.backends import BackendConfig, TranspileCache
from qiskit_astar.backends.compact import active_qubits, compact
from qiskit_astar.backends.ibm import FakeDeviceBackend, IBMBackend
from qiskit_astar.experiments import ReproductionSettings, reproduce
from qiskit_astar.planner import PLANNERS

GRAPH = build_graph(generate_scenario("20-17", seed=0))
CQRW = PLANNERS["cqrw"]


def test_compacted_and_local_testing_mode_sample_the_same_distribution():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    rows = model.rows(np.arange(30))
    shots = 1000
    fast = FakeDeviceBackend(FakeManilaV2(), shots=shots, seed=1, cache=TranspileCache(False))
    runtime = IBMBackend(device=FakeManilaV2(), shots=shots, seed=1, cache=TranspileCache(False))
    isa = runtime.transpiled(model.template, measured=True)  # the same ISA circuit for both ...
    assert isa == fast.transpiled(model.template, measured=True)
    runtime.seed = 2  # ... and another simulator seed: two independent samples
    a = fast.probabilities(model.template, rows).values * shots
    b = runtime.probabilities(model.template, rows).values * shots
    stat, dof = 0.0, 0
    for p, q in zip(a, b, strict=True):  # two-sample chi-square over every row's outcomes
        keep = (p + q) > 0
        stat += float(np.sum((p[keep] - q[keep]) ** 2 / (p[keep] + q[keep])))
        dof += int(keep.sum()) - 1
    assert chi2.sf(stat, dof) > 1e-3, (stat, dof)
    ideal = model.product_formula_probabilities(rows)
    assert np.abs(a / shots - ideal).max() > 0.02  # the noise is there: not the ideal walk


def test_the_compacted_circuit_and_its_noise_cover_only_the_active_qubits():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    fast = FakeDeviceBackend(FakeManilaV2(), cache=TranspileCache(False))
    isa = fast.transpiled(model.template, measured=True)
    used = active_qubits(isa)
    c = compact(isa, fast.target, fast.name)
    assert c is not None and c.qubits == used and c.circuit.num_qubits == len(used) < isa.num_qubits
    assert set(c.noise_model.noise_qubits) == set(range(len(used)))
    two = [i for i in isa.data if len(i.qubits) == 2 and i.operation.name != "barrier"]
    assert len([i for i in c.circuit.data if len(i.qubits) == 2]) == len(two)


def test_a_circuit_with_delays_is_left_to_the_runtime():
    qc = QuantumCircuit(5, 1)
    qc.x(0)
    qc.delay(1000, 0)
    qc.measure(0, 0)
    assert compact(qc, FakeManilaV2().target, "fake:FakeManilaV2") is None


def test_noise_scale_zero_is_the_ideal_walk_and_more_noise_moves_it_further():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    rows = model.rows(np.arange(30))
    ideal = model.product_formula_probabilities(rows)
    shots = 1000
    far = []
    for scale in (0.0, 1.0, 4.0):
        runner = FakeDeviceBackend(
            FakeManilaV2(), shots=shots, noise_scale=scale, cache=TranspileCache(False)
        )
        p = runner.probabilities(model.template, rows).values
        if scale == 0:  # multinomial goodness of fit against the exact product formula
            expected = ideal * shots
            keep = expected > 0
            stat = float(np.sum((p * shots - expected)[keep] ** 2 / expected[keep]))
            dof = int(keep.sum()) - len(rows)
            assert chi2.sf(stat, dof) > 1e-3, (stat, dof)
        far.append(float(np.abs(p - ideal).sum(axis=1).mean()))
    assert far[0] < far[1] < far[2]


def test_noise_scale_is_refused_where_it_changes_nothing():
    with pytest.raises(
        ValueError, match="BackendConfig.noise_scale applies to fake devices .*, not to backend 'aer'"
    ):
        BackendConfig(name="aer", noise_scale=2)
    with pytest.raises(ValueError, match="twirling and dd run through the runtime"):
        FakeDeviceBackend(FakeManilaV2(), twirling=True, noise_scale=2)


def test_a_grid_over_noise_scales_the_fake_devices_noise():
    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("cqrw",),
        preset="hardware",
        backend="fake:FakeManilaV2",
        grid=(("noise", (0.0, 4.0)),),
    )
    (cell,) = reproduce(settings)
    quiet, loud = cell.planners["cqrw[noise=0.0]"], cell.planners["cqrw[noise=4.0]"]
    assert quiet.device_error < loud.device_error
    assert cell.produced_by["planners"]["cqrw[noise=4.0]"]["backend_settings"] == {"noise_scale": 4.0}
