"""Circuits and oracles the backend tests share: a random parametric template, the eight Z
observables, and Qiskit's Statevector values of its rows."""

from __future__ import annotations

import numpy as np
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import SparsePauliOp, Statevector

Z8 = [SparsePauliOp("I" * (7 - j) + "Z" + "I" * j) for j in range(8)]
"""The eight single-qubit Z observables of an 8-qubit template."""


def random_template(n=8, p=40, seed=0):
    """A random parametric circuit: ``p`` single-qubit rotations on ``n`` qubits, a CX every third."""
    rng = np.random.default_rng(seed)
    th = ParameterVector("θ", p)
    qc = QuantumCircuit(n)
    for j in range(p):
        [qc.rx, qc.ry, qc.rz][int(rng.integers(3))](th[j], int(rng.integers(n)))
        if j % 3 == 2:
            a, b = rng.choice(n, 2, replace=False)
            qc.cx(int(a), int(b))
    return qc


def statevector_values(qc, rows):
    """Statevector's ``<Z_j>`` (for :data:`Z8`) and probabilities of each row: the oracle."""
    states = [Statevector(qc.assign_parameters(r)) for r in rows]
    evs = np.array([[s.expectation_value(o).real for o in Z8] for s in states])
    return evs, np.array([s.probabilities() for s in states])
