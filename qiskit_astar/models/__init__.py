"""Models: planner settings, graph -> parameter rows, and the numpy references of the
templates in :mod:`qiskit_astar.circuits`. Nothing here runs a circuit, and nothing imports
Qiskit before a template is built: the settings load with the command line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CQRWConfig": ".cqrw",
        "CQRWModel": ".cqrw",
        "ExactModel": ".model",
        "Model": ".model",
        "ModelError": ".model",
        "QAOAConfig": ".qaoa",
        "QAOAModel": ".qaoa",
        "check_model": ".model",
        "row_parameters": ".model",
    },
)
