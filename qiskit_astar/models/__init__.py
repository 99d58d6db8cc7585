"""Models: planner settings, graph -> parameter rows, and the numpy references of the
templates in :mod:`qiskit_astar.circuits`. Nothing here runs a circuit.
"""

from __future__ import annotations

from .cqrw import CQRWConfig, CQRWModel
from .qaoa import QAOAConfig, QAOAModel

__all__ = ["CQRWConfig", "CQRWModel", "QAOAConfig", "QAOAModel"]
