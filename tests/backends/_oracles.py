"""Oracles the backend tests share: a small parametric circuit, and Qiskit's Statevector as the
reference that sampled values must meet within their shot noise."""

from __future__ import annotations

import numpy as np
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import Statevector


def small_circuit() -> QuantumCircuit:
    """A 3-qubit parametric circuit with 6 parameters (RY and CX layers)."""
    th = ParameterVector("t", 6)
    qc = QuantumCircuit(3)
    for j in range(6):
        qc.ry(th[j], j % 3)
        qc.cx(j % 3, (j + 1) % 3)
    return qc


def assert_within_shot_noise(qc, rows, observables, est) -> None:
    """About 95 % of the sampled values within 2 standard errors of Statevector's, none beyond 5."""
    states = [Statevector(qc.assign_parameters(r)) for r in rows]
    ref = np.array([[s.expectation_value(o).real for o in observables] for s in states])
    z = np.abs(est.values - ref) / np.maximum(est.stderr, 1e-9)
    assert np.mean(z < 2) > 0.9 and z.max() < 5
