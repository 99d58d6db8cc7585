"""qiskit_astar: quantum-heuristic A* path planning (QAOA-A*, CQRW-A*) with Qiskit.

The workflow names: build an :class:`Environment` (or generate one of the paper's scenarios),
:func:`plan` a path with a named heuristic, and read the :class:`PlanResult`.
"""

from __future__ import annotations

from .environment import (
    SCENARIOS,
    Environment,
    generate_scenario,
    load_movingai_map,
    load_movingai_scen,
)
from .exceptions import BackendError, EnvironmentError_, GraphError, NoPathError, QiskitAStarError
from .graph import Graph, GraphConfig, GraphKind, build_graph
from .heuristics import bounded
from .planner import PLANNERS, plan
from .result import PlanResult
from .search import astar

__all__ = [
    "PLANNERS",
    "SCENARIOS",
    "BackendError",
    "Environment",
    "EnvironmentError_",
    "Graph",
    "GraphConfig",
    "GraphError",
    "GraphKind",
    "NoPathError",
    "PlanResult",
    "QiskitAStarError",
    "astar",
    "bounded",
    "build_graph",
    "generate_scenario",
    "load_movingai_map",
    "load_movingai_scen",
    "plan",
]

__version__ = "0.1.0"
