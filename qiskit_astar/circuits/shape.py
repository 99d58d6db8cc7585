"""The shape of the templates, as plain values: the register size, the choices a template is
built from, and the counts that follow from them. No Qiskit here, so the planners' settings (and
the command line's options declared from them) load without it; the circuits are built by
:mod:`qiskit_astar.circuits.qaoa` and :mod:`qiskit_astar.circuits.cqrw`.
"""

from __future__ import annotations

from .._choices import Choice

__all__ = [
    "NUM_QUBITS",
    "TERMS",
    "Formula",
    "Rotations",
    "Synthesis",
    "index_qubits",
    "phase_terms",
    "product_formula_schedule",
    "uses_flag",
]

NUM_QUBITS = 8
"""Register size (eq 18)."""

TERMS = (1 << NUM_QUBITS) - 1
"""Non-identity Z-strings of the 8-qubit diagonal: phase parameters per layer (gray)."""


class Synthesis(Choice):
    """Two exact syntheses of ``exp(-i gamma H_P)``."""

    GRAY = "gray"
    """All 255 Z-strings of the 8-qubit diagonal in Gray-code order: 254 CX per layer."""
    FLAG = "flag"
    """``H_P = 1 - F (x) D'``: the projector F of the unused index bits onto ``|0...0>`` computed
    into an ancilla flag, the m-qubit diagonal D' on the index qubits plus the flag, uncomputed
    (74 CX per layer for m = 5; 8 + 7 - m qubits)."""


def index_qubits(slots: int) -> int:
    """M = ceil(log2(slots)): the qubits that hold a neighbour's slot."""
    return max(0, (int(slots) - 1).bit_length())


def uses_flag(synthesis: Synthesis | str, slots: int) -> bool:
    """Whether the flag synthesis applies: it needs at least two unused index bits (m <= 6);
    with more neighbours the template falls back to the gray synthesis.
    """
    return Synthesis.parse(synthesis, "synthesis") is Synthesis.FLAG and index_qubits(slots) <= NUM_QUBITS - 2


def phase_terms(synthesis: Synthesis | str, slots: int) -> int:
    """Phase parameters per layer: 255 for gray, ``2**(m + 1) - 1`` for flag."""
    return (1 << (index_qubits(slots) + 1)) - 1 if uses_flag(synthesis, slots) else TERMS


class Formula(Choice):
    """Product formulas for ``exp(-i H T)``."""

    LIE = "lie"
    """First order: ``(prod_k e^{-i c_k dt P_k})^N``."""
    SUZUKI2 = "suzuki2"
    """Second order (symmetric): half steps forward, full step on the last term, back."""


def product_formula_schedule(terms: int, formula: Formula) -> list[tuple[int, float]]:
    """One step of the product formula: (term index, fraction of ``c_k dt``)."""
    if formula is Formula.LIE:
        return [(k, 1.0) for k in range(terms)]
    forward = [(k, 0.5) for k in range(terms - 1)]
    return forward + [(terms - 1, 1.0)] + forward[::-1]


class Rotations(Choice):
    """How each Pauli rotation ``exp(-i c dt P)`` of the product formula is written."""

    LADDER = "ladder"
    """Basis change, a CX parity ladder, RZ, undone: smallest for the 2-qubit hardware walk."""
    PPR = "ppr"
    """qiskit's ``PauliProductRotationGate`` over the term's support, synthesised by the
    transpiler: 1,774 instead of 3,258 two-qubit gates for the default walk on FakeFez."""
