"""Heuristics for A*: a batched protocol and the classical ones (SPEC 4).

Every heuristic answers :meth:`Heuristic.evaluate` for a batch of node indices of one graph,
towards that graph's goal. A* asks for all new neighbours of an expanded node in one call, or
for every node at once in eager mode, so a quantum heuristic can run one job per batch.

================  ============================================  =============================
name              value                                         admissible
================  ============================================  =============================
``zero``          0 (A* becomes Dijkstra)                        yes
``euclidean``     d(n, g) (eq 11)                               yes, and consistent
``octile``        max(dx, dy) + (sqrt 2 - 1) min(dx, dy)        yes on ``grid8``, consistent
``influence``     d(n, g) (1 + sum_i 1 / d(n, O_i)^2) (eq 13)   no
================  ============================================  =============================

:func:`bounded` clips any heuristic to ``w * d(n, g)``: with ``w = 1`` the result is
admissible whatever the base, and A* then returns an optimal path.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from .graph import Graph, GraphKind

if TYPE_CHECKING:
    from .backends import Backend

__all__ = [
    "CLASSICAL_HEURISTICS",
    "BoundedHeuristic",
    "CQRWHeuristic",
    "QAOAHeuristic",
    "EuclideanHeuristic",
    "Heuristic",
    "InfluenceHeuristic",
    "OctileHeuristic",
    "ZeroHeuristic",
    "bounded",
]


@runtime_checkable
class Heuristic(Protocol):
    """What A* needs from a heuristic."""

    name: str
    """Short name used in reports."""

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Heuristic values of ``nodes`` (indices into the graph), shape ``(len(nodes),)``."""
        ...

    def stats(self) -> dict[str, Any]:
        """Counts of what the heuristic did (jobs, circuits, shots, ...); may be empty."""
        ...


class _GraphHeuristic(abc.ABC):
    """Shared base: holds the graph and turns node lists into index arrays."""

    name = ""
    eager_default = True  # closed form: one vectorised call over all nodes is cheapest

    def __init__(self, graph: Graph) -> None:
        self.graph = graph

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        return self._values(np.asarray(nodes, dtype=np.intp))

    @abc.abstractmethod
    def _values(self, nodes: np.ndarray) -> np.ndarray:
        """Values for an index array."""

    def stats(self) -> dict[str, Any]:
        return {}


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
        if graph.kind is not GraphKind.GRID8:
            raise ValueError(
                f"the octile heuristic is admissible on grid8 graphs only, got {graph.kind.value}; "
                "use euclidean."
            )
        super().__init__(graph)

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        d = np.abs(self.graph.points[nodes] - self.graph.points[self.graph.goal])
        lo, hi = d.min(axis=1), d.max(axis=1)
        return hi + (math.sqrt(2) - 1) * lo


class InfluenceHeuristic(_GraphHeuristic):
    """The paper's "Classical-A*" heuristic (eq 12-13): d(n, g) * (1 + sum_i 1/d(n, O_i)^2).

    Not admissible: near an obstacle it can exceed the true remaining cost many times over,
    so A* with it returns longer paths than the optimum on the same graph.
    """

    name = "influence"

    def __init__(self, graph: Graph) -> None:
        if graph.kind is GraphKind.VERTICES:
            raise ValueError(
                "the influence heuristic is undefined on the vertices graph (its nodes lie on "
                "obstacles, where 1/d^2 is infinite); use knn or grid8."
            )
        super().__init__(graph)

    def _values(self, nodes: np.ndarray) -> np.ndarray:
        return self.graph.distances_to_goal(nodes) * (1.0 + self.graph.influence[nodes])


class BoundedHeuristic:
    """``min(h(n), w * d(n, g))``: a weighted-A* bound on any heuristic (SPEC 4).

    With ``w >= 1`` the search returns a path of cost at most ``w`` times the optimum on the
    same graph (Pohl 1970; Likhachev et al. 2003); with ``w = 1`` it is optimal.
    """

    def __init__(self, base: Heuristic, w: float, graph: Graph) -> None:
        if not (isinstance(w, int | float) and math.isfinite(w) and w >= 1):
            raise ValueError(f"the bound w must be a number >= 1, got {w!r}.")
        self.base, self.w, self.graph = base, float(w), graph
        self.name = f"bounded({base.name}, {w:g})"
        self.eager_default = bool(getattr(base, "eager_default", False))

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        cap = self.w * self.graph.distances_to_goal(nodes)
        return np.minimum(np.asarray(self.base.evaluate(nodes), dtype=float), cap)

    def stats(self) -> dict[str, Any]:
        return self.base.stats()


def bounded(h: Heuristic, w: float, graph: Graph | None = None) -> BoundedHeuristic:
    """Clip ``h`` to ``w * d(n, g)`` (SPEC 4).

    Example:
        >>> from qiskit_astar.environment import generate_scenario
        >>> from qiskit_astar.graph import build_graph
        >>> g = build_graph(generate_scenario("20-30", seed=0))
        >>> h = bounded(InfluenceHeuristic(g), 1.0)
        >>> bool(np.all(h.evaluate(range(g.num_nodes)) <= g.distances_to_goal() + 1e-12))
        True

    """
    graph = graph if graph is not None else getattr(h, "graph", None)
    if graph is None:
        raise TypeError("bounded() needs the graph: pass graph= for a heuristic without .graph.")
    return BoundedHeuristic(h, w, graph)


CLASSICAL_HEURISTICS: dict[str, type[_GraphHeuristic]] = {
    "zero": ZeroHeuristic,
    "euclidean": EuclideanHeuristic,
    "octile": OctileHeuristic,
    "influence": InfluenceHeuristic,
}
"""Classical heuristics by name; each is built as ``cls(graph)``."""


def _backend(backend: str | Backend, *, shots: int | None, seed: int, cache_dir: str | None) -> Backend:
    """A backend object: ``backend`` itself, or the one it names."""
    if not isinstance(backend, str):
        return backend
    from .backends import get_backend

    return get_backend(backend, shots=shots, seed=seed, cache_dir=cache_dir)


def _backend_stats(backend: Backend) -> dict[str, Any]:
    u = backend.usage
    return {
        "backend": backend.name,
        "jobs": u.jobs,
        "circuits": u.circuits,
        "shots": u.shots,
        "transpiles": u.transpiles,
        "transpile_cache_hits": u.cache_hits,
        "transpile_seconds": u.transpile_seconds,
        "run_seconds": u.run_seconds,
        "resumed_jobs": u.resumed_jobs,
        "qpu_seconds": u.qpu_seconds,
        "backend_settings": backend.describe(),
    }


class QAOAHeuristic:
    """The QAOA-A* heuristic of eq 25: ``(1 + alpha * sum_j |<Z_j>|) * d(n, g)``; ``h(goal) = 0``.

    ``<Z_j>`` come from the 8-qubit QAOA state of the node (:mod:`qiskit_astar.circuits.qaoa`)
    with ``(gamma, beta)`` optimised once for the start node and reused (cached on disk). Each
    ``evaluate`` call is one job for the whole batch. By default A* evaluates every reachable
    node in one job before searching (eager): the same values and path as Algorithm 1's
    per-expansion schedule (``eager=False``), at one job instead of one per expansion; Aer
    spends about 25 ms assembling the circuit for every job, whatever its size.

    Not admissible for ``alpha > 0``, whatever the paper says: ``|<Z_j>| <= 1``, so
    ``d(n, g) <= h(n) <= (1 + 8 alpha) d(n, g)``, and A* returns a path of cost at most
    ``1 + 8 alpha`` times the optimum (weighted A*), not the optimum. Default alpha = 0.1:
    within 1.8 times the optimum. ``bounded(h, 1)`` restores optimality.
    """

    eager_default = True  # one job for the whole plan; --lazy gives Algorithm 1's job per expansion

    def __init__(
        self,
        graph: Graph,
        *,
        p: int = 1,
        alpha: float = 0.1,
        weights: tuple[float, float, float] = (1.0, 1.0, 1.0),
        backend: str | Backend = "aer",
        shots: int | None = None,
        seed: int = 0,
        cache: bool = True,
        cache_dir: str | None = None,
    ) -> None:
        from . import __version__
        from .circuits.qaoa import QAOAConfig, QAOAModel
        from .optimize import ParameterCache, optimize_qaoa

        self.graph = graph
        self.config = QAOAConfig(p=p, alpha=alpha, weights=weights)
        self.name = "qaoa"
        self.model = QAOAModel(graph, self.config)
        self.backend = _backend(backend, shots=shots, seed=seed, cache_dir=cache_dir)
        fields = {
            "model": {"p": self.config.p, "weights": list(self.config.weights)},
            "environment": graph.env.fingerprint(),
            "start": list(graph.env.start),
            "goal": list(graph.env.goal),
            "graph": graph.config.to_dict(),
            "backend": self.backend.name,
            "shots": self.backend.shots,
            "seed": seed,
            "version": __version__,
        }
        store = ParameterCache(cache_dir) if cache else None
        key = ParameterCache.key(fields)
        found = store.load(key) if store is not None else None
        self.cache_status = "off" if store is None else ("hit" if found else "miss")
        if found is None:
            found = optimize_qaoa(self.model, self.backend, seed=seed)
            if store is not None:
                store.store(key, found, fields)
        self.parameters = found
        self.optimizer_evaluations = 0 if self.cache_status == "hit" else found.evaluations

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        d = self.graph.distances_to_goal(nodes_arr)
        out = np.zeros(len(nodes_arr))
        todo = nodes_arr != self.graph.goal
        if todo.any():
            rows = self.model.rows(nodes_arr[todo], self.parameters.gamma, self.parameters.beta)
            z = self.backend.expectation_values(
                self.model.template, rows, self.model.observables, exact=self.model.exact_z
            ).values
            out[todo] = (1 + self.config.alpha * np.abs(z).sum(axis=1)) * d[todo]
        return out

    def stats(self) -> dict[str, Any]:
        return {
            **_backend_stats(self.backend),
            "cache": self.cache_status,
            "optimizer_evaluations": self.optimizer_evaluations,
            "qaoa_energy": self.parameters.energy,
            "qaoa_gamma": list(self.parameters.gamma),
            "qaoa_beta": list(self.parameters.beta),
            "bound": self.config.bound,
        }


class CQRWHeuristic:
    """The CQRW-A* heuristic of Alg. 2 line 28: ``alpha / p_goal + (1 - alpha) * d(n, g)``.

    ``p_goal`` is the walk's probability at the goal when the goal is in the node's local
    subgraph, else the proximity-weighted sum ``sum_j P_j / (1 + d(v_j, g))`` (eq 33, SPEC 6);
    it is floored at ``1 / (2 shots)`` when estimated from shots (at 1e-12 otherwise, so that
    ``h`` stays finite). ``h(goal) = 0``. The probabilities come from the Trotterised walk
    circuit (:mod:`qiskit_astar.circuits.cqrw`), one job per batch; the ``exact`` backend uses
    the ideal walk. Not admissible: ``alpha / p_goal`` has no bound; ``bounded(h, w)`` gives one.

    ``stats()["trotter_error"]`` is the largest total variation distance, over the evaluated
    nodes, between the product formula's and the ideal walk's distributions (numpy, exact).
    """

    eager_default = True  # one job per plan; Aer assembles the ~5,000-gate template per job

    def __init__(
        self,
        graph: Graph,
        *,
        qubits: int = 4,
        gamma: float = 0.25,
        time: float = 1.0,
        steps: int = 3,
        formula: str = "suzuki2",
        beta: float = 1.0,
        lam: float = 1.0,
        alpha: float = 0.2,
        backend: str | Backend = "aer",
        shots: int | None = None,
        seed: int = 0,
        cache_dir: str | None = None,
    ) -> None:
        from .circuits.cqrw import CQRWConfig, CQRWModel, Formula

        self.graph = graph
        self.config = CQRWConfig(
            qubits=qubits,
            gamma=gamma,
            time=time,
            steps=steps,
            formula=Formula.parse(formula, "CQRWConfig.formula"),
            beta=beta,
            lam=lam,
            alpha=alpha,
        )
        self.name = "cqrw"
        self.model = CQRWModel(graph, self.config)
        self.backend = _backend(backend, shots=shots, seed=seed, cache_dir=cache_dir)
        self.trotter_error = 0.0

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        g, cfg, model = self.graph, self.config, self.model
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        out = np.zeros(len(nodes_arr))
        todo = np.flatnonzero(nodes_arr != g.goal)
        if len(todo) == 0:
            return out
        batch = nodes_arr[todo]
        rows = model.rows(batch)
        ideal = model.ideal_probabilities(rows)
        probs = self.backend.probabilities(model.template, rows, exact=lambda _: ideal).values
        self.trotter_error = max(self.trotter_error, float(model.trotter_errors(rows, ideal).max()))
        dgoal = g.distances_to_goal()
        floor = 1 / (2 * self.backend.shots) if self.backend.shots else 1e-12
        for r, n in enumerate(batch):
            loc = model.local_nodes(int(n))
            p = probs[r, : len(loc)]
            hit = np.flatnonzero(loc == g.goal)
            p_goal = p[hit[0]] if len(hit) else float(np.sum(p / (1 + dgoal[loc])))
            out[todo[r]] = cfg.alpha / max(p_goal, floor) + (1 - cfg.alpha) * dgoal[n]
        return out

    def stats(self) -> dict[str, Any]:
        return {
            **_backend_stats(self.backend),
            "trotter_error": self.trotter_error,
            "cqrw": self.config.to_dict(),
        }
