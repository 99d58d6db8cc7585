"""The QAOA circuit of QAOA-A* (paper 3.5) as one parametric template. Pure: it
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
from qiskit.circuit.library import RCCXGate
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import InvalidValue
from .shape import NUM_QUBITS, Synthesis, index_qubits, phase_terms, uses_flag

__all__ = ["qaoa_template", "z_observables"]


def _diagonal_phases(qc: QuantumCircuit, phase: Sequence, qubits: Sequence[int]) -> None:
    """Apply ``prod_S exp(-i phase[S-1]/2 Z_S)`` over all masks S of ``qubits``, Gray-code style.

    Masks are grouped by their highest qubit t; walking the lower bits in Gray-code order
    keeps the parity of ``{t} u T`` on qubit t with one CX per step, so the whole diagonal
    costs 2**n - 2 CX gates instead of a CX ladder per term.
    """
    for t in range(len(qubits)):
        qc.rz(phase[(1 << t) - 1], qubits[t])
        if t == 0:
            continue
        for i in range(1, 1 << t):
            flip = (i & -i).bit_length() - 1  # the bit that changes between Gray codes i-1, i
            qc.cx(qubits[flip], qubits[t])
            mask = (i ^ (i >> 1)) | (1 << t)
            qc.rz(phase[mask - 1], qubits[t])
        qc.cx(qubits[t - 1], qubits[t])  # the last Gray code is 1 << (t-1): undo it


def _flag_layer(qc: QuantumCircuit, phase: Sequence, m: int) -> None:
    """``exp(i gamma F (x) D')`` (= ``exp(-i gamma H_P)`` up to a global phase): the AND of the
    negated unused index bits q_m..q7 into the last ancilla by an RCCX chain, the diagonal on
    q0..q_{m-1} plus that flag, and the chain undone, so every ancilla returns to ``|0>``.
    """
    high = list(range(m, NUM_QUBITS))
    anc = list(range(NUM_QUBITS, NUM_QUBITS + len(high) - 1))
    chain = [(high[0], high[1], anc[0])] + [(anc[i - 1], high[i + 1], anc[i]) for i in range(1, len(anc))]
    qc.x(high)
    for a, b, t in chain:
        qc.rccx(a, b, t)
    _diagonal_phases(qc, phase, [*range(m), anc[-1]])
    for a, b, t in reversed(chain):
        qc.append(RCCXGate().inverse(), [a, b, t])
    qc.x(high)


def qaoa_template(p: int, slots: int, synthesis: Synthesis | str = Synthesis.GRAY) -> QuantumCircuit:
    """The parametric QAOA circuit for ``p`` layers (no measurement).

    Parameters: ``enc[0..7]`` (encoding angles of eq 19-21), ``phase[l*T + S-1]`` (the angle of
    the Z-string ``S`` in layer ``l``, computed per node by
    :meth:`qiskit_astar.models.qaoa.QAOAModel.rows`; ``T`` = :func:`phase_terms`) and
    ``beta[0..p-1]``. The gray circuit is the same for every slot count; the flag circuit
    has ``7 - m`` ancillas after the eight model qubits, all returned to ``|0>``.

    Example:
        >>> qc = qaoa_template(1, 8)
        >>> qc.num_qubits, qc.num_parameters, qc.count_ops()["cx"]
        (8, 264, 254)
        >>> flag = qaoa_template(1, 32, "flag")  # m = 5: 2 ancillas
        >>> flag.num_qubits, flag.num_parameters, flag.count_ops()["cx"]
        (10, 72, 62)

    """
    if not 1 <= slots <= 1 << NUM_QUBITS:
        raise InvalidValue(f"slots must be in [1, {1 << NUM_QUBITS}], got {slots}.")
    flag = uses_flag(synthesis, slots)
    m = index_qubits(slots)
    terms = phase_terms(synthesis, slots)
    enc = ParameterVector("enc", NUM_QUBITS)
    phase = ParameterVector("phase", p * terms)
    beta = ParameterVector("beta", p)
    ancillas = NUM_QUBITS - m - 1 if flag else 0
    qc = QuantumCircuit(NUM_QUBITS + ancillas, name=f"qaoa_p{p}_k{slots}" + ("_flag" if flag else ""))
    # eq 19-21: q0 RY, q1 RX (x); q2 RY, q3 RX (y); q4 RY, q5 RZ (direction); q6 RY, q7 RZ (distance)
    for q, gate in enumerate((qc.ry, qc.rx, qc.ry, qc.rx, qc.ry, qc.rz, qc.ry, qc.rz)):
        gate(enc[q], q)
    for layer in range(p):
        angles = phase[layer * terms : (layer + 1) * terms]
        if flag:
            _flag_layer(qc, angles, m)
        else:
            _diagonal_phases(qc, angles, range(NUM_QUBITS))  # exp(-i gamma H_P)
        for q in range(NUM_QUBITS):
            qc.rx(2 * beta[layer], q)  # exp(-i beta X_q)
    return qc


def z_observables(num_qubits: int = NUM_QUBITS) -> list[SparsePauliOp]:
    """``Z_j`` on each of the eight model qubits (eq 24), in a register of ``num_qubits``."""
    return [SparsePauliOp.from_sparse_list([("Z", [j], 1.0)], num_qubits) for j in range(NUM_QUBITS)]
