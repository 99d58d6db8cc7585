"""qiskit_astar: quantum-heuristic A* path planning (QAOA-A*, CQRW-A*) with Qiskit.

The workflow names: build an :class:`Environment` (or generate one of the paper's scenarios),
:func:`plan` a path with a named planner, and read the :class:`PlanResult`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._lazy import lazy_exports
from ._version import __version__

if TYPE_CHECKING:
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


_LAZY = {  # where each public name lives: imported on first use, so that ``import qiskit_astar``
    # and ``--version`` import no Qiskit
    "BackendConfig": ".backends",
    "BackendError": ".exceptions",
    "CQRWConfig": ".models",
    "Environment": ".environment",
    "EnvironmentError_": ".exceptions",
    "ExactModel": ".models",
    "Graph": ".graph",
    "GraphConfig": ".graph",
    "GraphError": ".exceptions",
    "GraphKind": ".graph",
    "Model": ".models",
    "NoPathError": ".exceptions",
    "PLANNERS": ".planner",
    "PlanResult": ".result",
    "Planner": ".planner",
    "QAOAConfig": ".models",
    "QiskitAStarError": ".exceptions",
    "QuantumHeuristic": ".heuristics",
    "QuantumPlanner": ".planner",
    "Runner": ".backends",
    "SCENARIOS": ".scenarios",
    "astar": ".search",
    "bounded": ".heuristics",
    "build_graph": ".graph",
    "generate_scenario": ".scenarios",
    "get_backend": ".backends",
    "load_geojson": ".io",
    "load_movingai_map": ".io",
    "load_movingai_scen": ".io",
    "plan": ".planner",
    "save_geojson": ".io",
}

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


_getattr, __dir__ = lazy_exports(__name__, _LAZY)


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use; ``Backend``: the deprecated name
    of :class:`Runner`, kept for one release.
    """
    if name == "Backend":
        return importlib.import_module(".backends", __name__).__getattr__("Backend")
    return _getattr(name)
