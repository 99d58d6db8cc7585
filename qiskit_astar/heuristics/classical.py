"""The closed-form heuristics, each built as ``cls(graph)``, and :func:`bounded`.

================  ============================================  =============================
name              value                                         admissible
================  ============================================  =============================
``zero``          0 (A* becomes Dijkstra)                        yes
``euclidean``     d(n, g) (eq 11)                               yes, and consistent
``octile``        max(dx, dy) + (sqrt 2 - 1) min(dx, dy)        yes on ``grid8``, consistent
``influence``     d(n, g) (1 + sum_i 1 / d(n, O_i)^2) (eq 13)   no
affine            c + w d(n, g), 0 at the goal                  iff c = 0 and w <= 1
================  ============================================  =============================

:class:`AffineHeuristic` is the classical control of a quantum heuristic: weighted
A* with QAOA-A*'s mean ``h / d`` as ``w``, or CQRW-A* with ``p_goal`` replaced by its mean.

:func:`bounded` clips any heuristic to ``w * d(n, g)``: with ``w = 1`` the result is
admissible whatever the base, and A* then returns an optimal path.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence

import numpy as np

from ..exceptions import InvalidType, InvalidValue
from ..graph import Graph, GraphKind, check_influence_defined
from ..params import Param, register_owner
from .base import Heuristic, HeuristicStats

__all__ = [
    "AffineHeuristic",
    "BoundedHeuristic",
    "EuclideanHeuristic",
    "InfluenceHeuristic",
    "OctileHeuristic",
    "ZeroHeuristic",
    "bounded",
]


class _GraphHeuristic(abc.ABC):
    """Shared base: holds the graph and turns node lists into index arrays."""

    name = ""
    default_schedule = "eager"  # closed form: one vectorised call over all nodes is cheapest

    def __init__(self, graph: Graph) -> None:
        if not isinstance(graph, Graph):
            raise InvalidType(f"{type(self).__name__}() graph must be a Graph, got {type(graph).__name__}.")
        self.graph = graph

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        return self._values(np.asarray(nodes, dtype=np.intp))

    @abc.abstractmethod
    def _values(self, nodes: np.ndarray) -> np.ndarray:
        """Values for an index array."""

    def stats(self) -> HeuristicStats:
        return HeuristicStats()


class ZeroHeuristic(_GraphHeuristic):
    """h = 0: A* expands nodes in Dijkstra order."""

    name = "zero"

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        return np.zeros(len(nodes))


class EuclideanHeuristic(_GraphHeuristic):
    """Straight-line distance to the goal (eq 11): admissible and consistent on every graph."""

    name = "euclidean"

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        return self.graph.distances_to_goal(nodes)


class OctileHeuristic(_GraphHeuristic):
    """Octile distance: the exact free-space cost of 8-connected moves; for ``grid8`` only."""

    name = "octile"

    def __init__(self, graph: Graph) -> None:
        super().__init__(graph)
        if graph.kind is not GraphKind.GRID8:
            raise InvalidValue(
                f"the octile heuristic is admissible on grid8 graphs only, got {graph.kind.value}; "
                "use euclidean."
            )

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        (x, y), goal = self.graph.columns, self.graph.goal
        dx, dy = np.abs(x[nodes] - x[goal]), np.abs(y[nodes] - y[goal])
        lo = np.minimum(dx, dy)
        lo *= math.sqrt(2) - 1
        return np.add(np.maximum(dx, dy, out=dx), lo, out=dx)


class InfluenceHeuristic(_GraphHeuristic):
    """The paper's "Classical-A*" heuristic (eq 12-13): d(n, g) * (1 + sum_i 1/d(n, O_i)^2).

    Not admissible: near an obstacle it can exceed the true remaining cost many times over,
    so A* with it returns longer paths than the optimum on the same graph.
    """

    name = "influence"

    def __init__(self, graph: Graph) -> None:
        super().__init__(graph)
        check_influence_defined(graph, "the influence heuristic")

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        return self.graph.distances_to_goal(nodes) * (1.0 + self.graph.influence_of(nodes))


_AFFINE = {
    p.name: p
    for p in register_owner(
        "AffineHeuristic",
        (
            Param(name="weight", kind="real", low=0, high=1e6, help="w of h = w d(n, g) + offset"),
            Param(name="offset", kind="real", low=0, high=1e12, default=0.0, help="offset of h off the goal"),
        ),
    )
}


class AffineHeuristic(_GraphHeuristic):
    """``offset + weight * d(n, g)``, and 0 at the goal: weighted A* for ``offset = 0``.

    Not admissible for ``weight > 1`` or ``offset > 0``; with ``offset = 0`` the path costs at
    most ``weight`` times the optimum on the graph.

    Example:
        >>> from qiskit_astar.graph import build_graph
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> g = build_graph(generate_scenario("20-30", seed=0))
        >>> h = AffineHeuristic(g, weight=1.3, name="weighted")
        >>> float(h.evaluate([g.start])[0] / g.distances_to_goal([g.start])[0])
        1.3

    """

    def __init__(self, graph: Graph, *, weight: float, offset: float = 0.0, name: str = "affine") -> None:
        super().__init__(graph)
        self.weight = _AFFINE["weight"].check(weight)
        self.offset = _AFFINE["offset"].check(offset)
        self.name = name

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        out = self.offset + self.weight * self.graph.distances_to_goal(nodes)
        return np.where(nodes == self.graph.goal, 0.0, out)


class BoundedHeuristic:
    """``min(h(n), w * d(n, g))``: a weighted-A* bound on any heuristic.

    With ``w >= 1`` the search returns a path of cost at most ``w`` times the optimum on the
    same graph (Pohl 1970; Likhachev et al. 2003); with ``w = 1`` it is optimal.
    """

    def __init__(self, base: Heuristic, w: float, graph: Graph) -> None:
        if isinstance(w, bool) or not (isinstance(w, int | float) and math.isfinite(w) and w >= 1):
            raise InvalidValue(f"the bound w must be a number >= 1, got {w!r}.")
        self.base, self.w, self.graph = base, float(w), graph
        self.name = f"bounded({base.name}, {w:g})"
        self.default_schedule = base.default_schedule

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        cap = self.w * self.graph.distances_to_goal(nodes)
        return np.minimum(np.asarray(self.base.evaluate(nodes), dtype=float), cap)

    def stats(self) -> HeuristicStats:
        return self.base.stats()


def bounded(h: Heuristic, w: float, graph: Graph | None = None) -> BoundedHeuristic:
    """Clip ``h`` to ``w * d(n, g)``.

    Example:
        >>> from qiskit_astar.graph import build_graph
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> g = build_graph(generate_scenario("20-30", seed=0))
        >>> h = bounded(InfluenceHeuristic(g), 1.0)
        >>> bool(np.all(h.evaluate(range(g.num_nodes)) <= g.distances_to_goal() + 1e-12))
        True

    """
    graph = graph if graph is not None else getattr(h, "graph", None)
    if graph is None:
        raise InvalidType("bounded() needs the graph: pass graph= for a heuristic without .graph.")
    return BoundedHeuristic(h, w, graph)
