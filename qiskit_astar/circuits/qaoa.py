"""The QAOA circuit of QAOA-A* (paper 3.5, SPEC 5) as one parametric template. Pure: it
builds circuits and operators and never runs them.

Eight qubits are prepared with the state encoding of eq 18-21 (position on q0-q3, direction to
the goal on q4-q5, distance to the goal on q6-q7), then ``p`` layers of the problem unitary
``exp(-i gamma H_P)`` and the X mixer ``exp(-i beta sum X_j)`` are applied (eq 14, 17). ``H_P``
is diagonal and expanded exactly in Z-strings, ``H_P = sum_S h_S Z_S``; ``exp(-i gamma H_P)``
is the product of the 255 parity rotations whose angles ``2 gamma h_S`` are the parameters
``phase[...]``. Everything that changes from node to node is a parameter, so a batch of nodes
is one PUB of rows for ONE template per ``p``. :mod:`qiskit_astar.models.qaoa` computes the
rows from a graph.
"""

from __future__ import annotations

from collections.abc import Sequence

from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import SparsePauliOp

__all__ = ["NUM_QUBITS", "TERMS", "qaoa_template", "z_observables"]

NUM_QUBITS = 8
"""Register size of SPEC 5 (eq 18)."""

TERMS = (1 << NUM_QUBITS) - 1
"""Non-identity Z-strings of the 8-qubit diagonal: phase parameters per layer."""


def _diagonal_phases(qc: QuantumCircuit, phase: Sequence) -> None:
    """Apply ``prod_S exp(-i phase[S-1]/2 Z_S)`` over all 255 masks S, Gray-code style.

    Masks are grouped by their highest qubit t; walking the lower bits in Gray-code order
    keeps the parity of ``{t} u T`` on qubit t with one CX per step, so the whole diagonal
    costs 2**n - 2 CX gates instead of a CX ladder per term.
    """
    for t in range(NUM_QUBITS):
        qc.rz(phase[(1 << t) - 1], t)
        if t == 0:
            continue
        for i in range(1, 1 << t):
            flip = (i & -i).bit_length() - 1  # the bit that changes between Gray codes i-1, i
            qc.cx(flip, t)
            mask = (i ^ (i >> 1)) | (1 << t)
            qc.rz(phase[mask - 1], t)
        qc.cx(t - 1, t)  # the last Gray code is 1 << (t-1): undo it


def qaoa_template(p: int, slots: int) -> QuantumCircuit:
    """The parametric QAOA circuit for ``p`` layers (no measurement).

    Parameters: ``enc[0..7]`` (encoding angles of eq 19-21), ``phase[l*255 + S-1]`` (the
    angle of ``Z_S`` in layer ``l``: ``2 gamma_l h_S``, computed per node by
    :meth:`qiskit_astar.models.qaoa.QAOAModel.rows`) and ``beta[0..p-1]``. The circuit is the
    same for every slot count; ``slots`` is checked and recorded in its name.

    Example:
        >>> qc = qaoa_template(1, 8)
        >>> qc.num_qubits, qc.num_parameters, qc.count_ops()["cx"]
        (8, 264, 254)

    """
    if not 1 <= slots <= 1 << NUM_QUBITS:
        raise ValueError(f"slots must be in [1, {1 << NUM_QUBITS}], got {slots}.")
    enc = ParameterVector("enc", NUM_QUBITS)
    phase = ParameterVector("phase", p * TERMS)
    beta = ParameterVector("beta", p)
    qc = QuantumCircuit(NUM_QUBITS, name=f"qaoa_p{p}_k{slots}")
    # eq 19-21: q0 RY, q1 RX (x); q2 RY, q3 RX (y); q4 RY, q5 RZ (direction); q6 RY, q7 RZ (distance)
    for q, gate in enumerate((qc.ry, qc.rx, qc.ry, qc.rx, qc.ry, qc.rz, qc.ry, qc.rz)):
        gate(enc[q], q)
    for layer in range(p):
        _diagonal_phases(qc, phase[layer * TERMS : (layer + 1) * TERMS])  # exp(-i gamma H_P)
        for q in range(NUM_QUBITS):
            qc.rx(2 * beta[layer], q)  # exp(-i beta X_q)
    return qc


def z_observables() -> list[SparsePauliOp]:
    """``Z_j`` on each of the eight qubits (eq 24)."""
    return [SparsePauliOp.from_sparse_list([("Z", [j], 1.0)], NUM_QUBITS) for j in range(NUM_QUBITS)]
