"""The CQRW-A* heuristic (Alg. 2 line 28): ``alpha / p_goal + (1 - alpha) * d(n, g)``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..models.cqrw import CQRWModel
from .base import QuantumStats
from .quantum import QuantumHeuristic

__all__ = ["CQRWHeuristic", "CQRWStats"]


@dataclass(frozen=True, kw_only=True)
class CQRWStats(QuantumStats):
    """What a CQRW-A* heuristic did."""

    trotter_error: float
    """Largest total variation distance, over the evaluated nodes, between the product
    formula's and the ideal walk's distributions (numpy, exact)."""
    mean_p_goal: float | None
    """Mean ``p_goal`` over the evaluated nodes (the ``cqrw-flat`` control's constant)."""
    cqrw: dict[str, Any]
    """The walk's settings."""


class CQRWHeuristic(QuantumHeuristic):
    """The CQRW-A* heuristic of Alg. 2 line 28: ``alpha / p_goal + (1 - alpha) * d(n, g)``.

    ``p_goal`` is the walk's probability at the goal when the goal is in the node's local
    subgraph, else the proximity-weighted sum ``sum_j P_j / (1 + d(v_j, g))`` (eq 33);
    it is floored at ``1 / (2 shots)`` when estimated from shots (at 1e-12 otherwise, so that
    ``h`` stays finite). ``h(goal) = 0``. The probabilities come from the Trotterised walk
    (:mod:`qiskit_astar.models.cqrw`), one job per batch on ``backend``; the ``exact`` backend
    gives the ideal walk. Not admissible: ``alpha / p_goal`` has no bound; ``bounded(h, w)``
    gives one.

    The Trotter and device errors of ``stats()`` are computed once, when asked, over the
    nodes evaluated so far; never per batch.
    """

    name = "cqrw"

    model_type = CQRWModel
    stats_type = CQRWStats

    def rows(self, nodes: np.ndarray) -> np.ndarray:
        return self.model.rows(nodes)

    def values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        est = self.backend.probabilities(self.model.template, rows)
        return self._values(nodes, est.values, est.shots)

    def exact_values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """From the exact product formula (what the circuit computes), so that the device error
        and the Trotter error never mix (numpy: 0.07 s for 500 rows of the default walk).
        """
        return self._values(nodes, self.model.product_formula_probabilities(rows), None)

    def _values(self, batch: np.ndarray, probs: np.ndarray, shots: int | None) -> np.ndarray:
        """Alg. 2 line 28 for each node of ``batch`` from its walk's probabilities."""
        g, cfg = self.graph, self.config
        dgoal = g.distances_to_goal()
        floor = 1 / (2 * shots) if shots else 1e-12
        out = np.empty(len(batch))
        for r, n in enumerate(batch):
            loc = self.model.local_nodes(int(n))
            p = probs[r, : len(loc)]
            hit = np.flatnonzero(loc == g.goal)
            p_goal = p[hit[0]] if len(hit) else float(np.sum(p / (1 + dgoal[loc])))
            out[r] = cfg.alpha / max(p_goal, floor) + (1 - cfg.alpha) * dgoal[n]
        return out

    def trotter_error(self) -> float:
        """Over the nodes evaluated so far, the largest total variation distance between the
        product formula's and the ideal walk's distributions (numpy, computed once).
        """

        def tvd(nodes: np.ndarray, rows: np.ndarray, values: np.ndarray) -> float:
            product = self.model.product_formula_probabilities(rows)
            ideal = self.model.reference_probabilities(rows)
            return float((0.5 * np.abs(product - ideal).sum(axis=1)).max())

        return self.summarise("trotter_error", tvd, 0.0)

    def mean_p_goal(self) -> float | None:
        """Mean ``p_goal`` (as used, floor included) over the nodes evaluated so far: what the
        ``cqrw-flat`` control puts in place of every node's own; None before the
        first evaluation or when ``alpha = 0`` (p_goal then plays no part).
        """
        alpha = self.config.alpha
        if alpha == 0:
            return None

        def mean(nodes: np.ndarray, rows: np.ndarray, values: np.ndarray) -> float:
            walk = values - (1 - alpha) * self.graph.distances_to_goal(nodes)  # alpha / p_goal
            return float(np.mean(alpha / walk))

        return self.summarise("mean_p_goal", mean, None)

    def stats_fields(self) -> dict[str, Any]:
        return {
            "trotter_error": self.trotter_error(),
            "mean_p_goal": self.mean_p_goal(),
            "cqrw": self.config.to_dict(),
        }
