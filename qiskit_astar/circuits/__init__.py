"""Pure circuit builders: parametric templates and operators. Nothing here runs a circuit;
:mod:`qiskit_astar.backends` does, and :mod:`qiskit_astar.models` computes the rows.
"""

from __future__ import annotations

from .cqrw import Formula, cqrw_template, even_y_paulis
from .qaoa import NUM_QUBITS, qaoa_template, z_observables

__all__ = ["NUM_QUBITS", "Formula", "cqrw_template", "even_y_paulis", "qaoa_template", "z_observables"]
