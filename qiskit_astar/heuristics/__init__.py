"""Heuristics for A*: the batched protocol, the closed-form ones, QAOA-A*'s and CQRW-A*'s.

Every heuristic answers :meth:`Heuristic.evaluate` for a batch of node indices of one graph,
towards that graph's goal, and reports typed :class:`HeuristicStats`.
"""

from __future__ import annotations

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
