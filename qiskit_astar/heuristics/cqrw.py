"""The CQRW-A* heuristic (Alg. 2 line 28): ``alpha / p_goal + (1 - alpha) * d(n, g)``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..backends import Backend
from ..models.cqrw import CQRWModel
from .base import QuantumStats

__all__ = ["CQRWHeuristic", "CQRWStats"]


@dataclass(frozen=True, kw_only=True)
class CQRWStats(QuantumStats):
    """What a CQRW-A* heuristic did."""

    trotter_error: float
    """Largest total variation distance, over the evaluated nodes, between the product
    formula's and the ideal walk's distributions (numpy, exact)."""
    cqrw: dict[str, Any]
    """The walk's settings."""


class CQRWHeuristic:
    """The CQRW-A* heuristic of Alg. 2 line 28: ``alpha / p_goal + (1 - alpha) * d(n, g)``.

    ``p_goal`` is the walk's probability at the goal when the goal is in the node's local
    subgraph, else the proximity-weighted sum ``sum_j P_j / (1 + d(v_j, g))`` (eq 33, SPEC 6);
    it is floored at ``1 / (2 shots)`` when estimated from shots (at 1e-12 otherwise, so that
    ``h`` stays finite). ``h(goal) = 0``. The probabilities come from the Trotterised walk
    (:mod:`qiskit_astar.models.cqrw`), one job per batch on ``backend``; the ``exact`` backend
    gives the ideal walk. Not admissible: ``alpha / p_goal`` has no bound; ``bounded(h, w)``
    gives one.

    The Trotter error of ``stats()`` is computed once, when asked, over the nodes evaluated
    so far; never per batch.
    """

    name = "cqrw"
    default_schedule = "frontier"  # few jobs, rows close to lazy's (benchmarks/bench_schedules.py)

    def __init__(self, model: CQRWModel, backend: Backend) -> None:
        if not isinstance(model, CQRWModel):
            raise TypeError(f"CQRWHeuristic() model must be a CQRWModel, got {type(model).__name__}.")
        if not isinstance(backend, Backend):
            raise TypeError(f"CQRWHeuristic() backend must be a Backend, got {type(backend).__name__}.")
        self.model, self.backend = model, backend
        self.graph, self.config = model.graph, model.config
        self._rows: list[np.ndarray] = []
        self._trotter: tuple[int, float] = (0, 0.0)  # (rows covered, max TVD)

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        g, cfg, model = self.graph, self.config, self.model
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        out = np.zeros(len(nodes_arr))
        todo = np.flatnonzero(nodes_arr != g.goal)
        if len(todo) == 0:
            return out
        batch = nodes_arr[todo]
        rows = model.rows(batch)
        est = self.backend.probabilities(model.template, rows)
        self._rows.append(rows)
        dgoal = g.distances_to_goal()
        floor = 1 / (2 * est.shots) if est.shots else 1e-12
        for r, n in enumerate(batch):
            loc = model.local_nodes(int(n))
            p = est.values[r, : len(loc)]
            hit = np.flatnonzero(loc == g.goal)
            p_goal = p[hit[0]] if len(hit) else float(np.sum(p / (1 + dgoal[loc])))
            out[todo[r]] = cfg.alpha / max(p_goal, floor) + (1 - cfg.alpha) * dgoal[n]
        return out

    def trotter_error(self) -> float:
        """Max TVD between product formula and ideal walk over the nodes evaluated so far."""
        done, worst = self._trotter
        if done < len(self._rows):
            fresh = np.concatenate(self._rows[done:])
            worst = max(worst, float(self.model.trotter_errors(fresh).max()))
            self._trotter = (len(self._rows), worst)
        return worst

    def stats(self) -> CQRWStats:
        return CQRWStats(
            **QuantumStats.backend_fields(self.backend),
            trotter_error=self.trotter_error(),
            cqrw=self.config.to_dict(),
        )
