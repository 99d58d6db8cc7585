"""The Trotterised continuous-time quantum walk of CQRW-A* (paper 3.6) as one
parametric template. Pure: it builds circuits and never runs them.

The walk Hamiltonian of a node's local subgraph is a real symmetric ``2**q x 2**q`` matrix,
so it is a sum of the Pauli strings with an even number of Y (135 besides the identity for
q = 4); the template applies ``exp(-i H T)`` from ``|0>`` as ``N`` product-formula steps
(Lie-Trotter or second-order Suzuki) of the rotations ``exp(-i c_k dt P_k)``. The per-node
coefficients ``c_k dt`` are the parameters ``theta[k]``, so a batch of nodes is one PUB of rows
for ONE template per ``(q, N, formula)``; :mod:`qiskit_astar.models.cqrw` computes them.
"""

from __future__ import annotations

import itertools

from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.circuit.library import PauliProductRotationGate
from qiskit.quantum_info import Pauli

from .shape import Formula, Rotations, product_formula_schedule

__all__ = ["cqrw_template", "even_y_paulis"]


def even_y_paulis(qubits: int) -> list[Pauli]:
    """The Pauli strings with an even number of Y on ``qubits`` qubits (a basis of real
    symmetric matrices), identity excluded, in lexicographic label order.
    """
    out = []
    for letters in itertools.product("IXYZ", repeat=qubits):
        label = "".join(letters)
        if label.count("Y") % 2 == 0 and label != "I" * qubits:
            out.append(Pauli(label))
    return out


def _pauli_rotation(qc: QuantumCircuit, pauli: Pauli, angle: object) -> None:
    """Append ``exp(-i angle/2 P)``: basis change, CX parity ladder, RZ(angle), undo."""
    support = [q for q in range(pauli.num_qubits) if pauli.x[q] or pauli.z[q]]
    for q in support:
        if pauli.x[q] and pauli.z[q]:  # Y = S X S^dagger: rotate Y to Z with Sdg then H
            qc.sdg(q)
            qc.h(q)
        elif pauli.x[q]:
            qc.h(q)
    for a, b in itertools.pairwise(support):
        qc.cx(a, b)
    qc.rz(angle, support[-1])
    for a, b in reversed(list(itertools.pairwise(support))):
        qc.cx(a, b)
    for q in support:
        if pauli.x[q] and pauli.z[q]:
            qc.h(q)
            qc.s(q)
        elif pauli.x[q]:
            qc.h(q)


def cqrw_template(
    qubits: int, steps: int, formula: Formula | str, rotations: Rotations | str = Rotations.LADDER
) -> QuantumCircuit:
    """The parametric walk circuit: ``steps`` product-formula steps from ``|0>`` (no measurement).

    Parameters ``theta[k] = c_k * T / N`` for the Pauli terms of :func:`even_y_paulis`, where
    ``H = sum_k c_k P_k`` (plus a multiple of the identity: a global phase).

    Example:
        >>> qc = cqrw_template(2, 1, "lie")
        >>> qc.num_qubits, qc.num_parameters
        (2, 9)

    """
    formula = Formula.parse(formula, "formula")
    rotations = Rotations.parse(rotations, "rotations")
    paulis = even_y_paulis(qubits)
    theta = ParameterVector("theta", len(paulis))
    qc = QuantumCircuit(qubits, name=f"cqrw_q{qubits}_n{steps}_{formula.value}_{rotations.value}")
    for _ in range(steps):
        for k, frac in product_formula_schedule(len(paulis), formula):
            if rotations is Rotations.PPR:
                support = [q for q in range(qubits) if paulis[k].x[q] or paulis[k].z[q]]
                qc.append(PauliProductRotationGate(paulis[k][support], 2 * frac * theta[k]), support)
            else:
                _pauli_rotation(qc, paulis[k], 2 * frac * theta[k])
    return qc
