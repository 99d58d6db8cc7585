"""Pure circuit builders: parametric templates and operators. Nothing here runs a circuit;
:mod:`qiskit_astar.backends` does, and :mod:`qiskit_astar.models` computes the rows. The names
are imported on first use: :mod:`.shape` (the templates' settings) needs no Qiskit.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .cqrw import cqrw_template, even_y_paulis
    from .qaoa import qaoa_template, z_observables
    from .shape import NUM_QUBITS, Formula, Rotations, Synthesis

__all__ = [
    "NUM_QUBITS",
    "Formula",
    "Rotations",
    "Synthesis",
    "cqrw_template",
    "even_y_paulis",
    "qaoa_template",
    "z_observables",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "NUM_QUBITS": ".shape",
        "Formula": ".shape",
        "Rotations": ".shape",
        "Synthesis": ".shape",
        "cqrw_template": ".cqrw",
        "even_y_paulis": ".cqrw",
        "qaoa_template": ".qaoa",
        "z_observables": ".qaoa",
    },
)
