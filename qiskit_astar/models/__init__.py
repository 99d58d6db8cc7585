"""Models: planner settings, graph -> parameter rows, and the numpy references of the
templates in :mod:`qiskit_astar.circuits`. Nothing here runs a circuit.
"""

from __future__ import annotations

from .cqrw import CQRWConfig, CQRWModel
from .model import ExactModel, Model, ModelError, check_model, row_parameters
from .qaoa import QAOAConfig, QAOAModel

__all__ = [
    "CQRWConfig",
    "CQRWModel",
    "ExactModel",
    "Model",
    "ModelError",
    "QAOAConfig",
    "QAOAModel",
    "check_model",
    "row_parameters",
]
