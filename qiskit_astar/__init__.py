"""qiskit_astar: quantum-heuristic A* path planning (QAOA-A*, CQRW-A*) with Qiskit.

The workflow names: build an :class:`Environment` (or generate one of the paper's scenarios),
:func:`plan` a path with a named planner, and read the :class:`PlanResult`.
"""

from __future__ import annotations

from . import backends as _backends
from ._version import __version__
from .backends import BackendConfig, Runner, get_backend
from .environment import Environment
from .exceptions import BackendError, EnvironmentError_, GraphError, NoPathError, QiskitAStarError
from .graph import Graph, GraphConfig, GraphKind, build_graph
from .heuristics import QuantumHeuristic, bounded
from .io import load_geojson, load_movingai_map, load_movingai_scen, save_geojson
from .models import CQRWConfig, ExactModel, Model, QAOAConfig
from .planner import PLANNERS, Planner, QuantumPlanner, plan
from .result import PlanResult
from .scenarios import SCENARIOS, generate_scenario
from .search import astar

__all__ = [
    "PLANNERS",
    "SCENARIOS",
    "BackendConfig",
    "BackendError",
    "CQRWConfig",
    "Environment",
    "EnvironmentError_",
    "ExactModel",
    "Graph",
    "GraphConfig",
    "GraphError",
    "GraphKind",
    "Model",
    "NoPathError",
    "PlanResult",
    "Planner",
    "QAOAConfig",
    "QiskitAStarError",
    "QuantumHeuristic",
    "QuantumPlanner",
    "Runner",
    "__version__",
    "astar",
    "bounded",
    "build_graph",
    "generate_scenario",
    "get_backend",
    "load_geojson",
    "load_movingai_map",
    "load_movingai_scen",
    "plan",
    "save_geojson",
]


def __getattr__(name: str) -> object:
    """``Backend``: the deprecated name of :class:`Runner`, kept for one release."""
    if name == "Backend":
        return _backends.__getattr__("Backend")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
