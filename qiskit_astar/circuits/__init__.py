"""Pure circuit builders: parametric templates and their numpy references. Nothing here runs
a circuit; :mod:`qiskit_astar.backends` does.
"""

from __future__ import annotations

from .cqrw import CQRWConfig, CQRWModel, Formula, cqrw_template
from .qaoa import QAOAConfig, QAOAModel, qaoa_template

__all__ = [
    "CQRWConfig",
    "CQRWModel",
    "Formula",
    "QAOAConfig",
    "QAOAModel",
    "cqrw_template",
    "qaoa_template",
]
