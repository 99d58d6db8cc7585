"""Heuristics for A*: the batched protocol, the closed-form ones, QAOA-A*'s and CQRW-A*'s.

Every heuristic answers :meth:`Heuristic.evaluate` for a batch of node indices of one graph,
towards that graph's goal, and reports typed :class:`HeuristicStats`. The names are imported
on first use; no module here imports Qiskit (the runners and templates do, when a quantum
heuristic first runs).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .base import Heuristic, HeuristicStats, QuantumStats
    from .classical import (
        AffineHeuristic,
        BoundedHeuristic,
        EuclideanHeuristic,
        InfluenceHeuristic,
        OctileHeuristic,
        ZeroHeuristic,
        bounded,
    )
    from .cqrw import CQRWHeuristic, CQRWStats
    from .qaoa import QAOAHeuristic, QAOAStats
    from .qaoa_parameters import OptimizedParameters, ParameterCache, find_parameters, optimize_qaoa
    from .quantum import QuantumHeuristic

__all__ = [
    "AffineHeuristic",
    "BoundedHeuristic",
    "CQRWHeuristic",
    "CQRWStats",
    "EuclideanHeuristic",
    "Heuristic",
    "HeuristicStats",
    "InfluenceHeuristic",
    "OctileHeuristic",
    "OptimizedParameters",
    "ParameterCache",
    "QAOAHeuristic",
    "QAOAStats",
    "QuantumHeuristic",
    "QuantumStats",
    "ZeroHeuristic",
    "bounded",
    "find_parameters",
    "optimize_qaoa",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "AffineHeuristic": ".classical",
        "BoundedHeuristic": ".classical",
        "CQRWHeuristic": ".cqrw",
        "CQRWStats": ".cqrw",
        "EuclideanHeuristic": ".classical",
        "Heuristic": ".base",
        "HeuristicStats": ".base",
        "InfluenceHeuristic": ".classical",
        "OctileHeuristic": ".classical",
        "OptimizedParameters": ".qaoa_parameters",
        "ParameterCache": ".qaoa_parameters",
        "QAOAHeuristic": ".qaoa",
        "QAOAStats": ".qaoa",
        "QuantumHeuristic": ".quantum",
        "QuantumStats": ".base",
        "ZeroHeuristic": ".classical",
        "bounded": ".classical",
        "find_parameters": ".qaoa_parameters",
        "optimize_qaoa": ".qaoa_parameters",
    },
)
