"""The CQRW-A* heuristic (Alg. 2 line 28): ``alpha / p_goal + (1 - alpha) * d(n, g)``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..backends import Runner
from ..models.cqrw import CQRWModel
from .base import DeviceError, Evaluations, QuantumStats

__all__ = ["CQRWHeuristic", "CQRWStats"]


@dataclass(frozen=True, kw_only=True)
class CQRWStats(QuantumStats):
    """What a CQRW-A* heuristic did."""

    trotter_error: float
    """Largest total variation distance, over the evaluated nodes, between the product
    formula's and the ideal walk's distributions (numpy, exact)."""
    device_error: dict[str, float] | None
    """``{max, mean}`` of ``|h_backend - h_exact| / d(n, g)`` over the evaluated nodes, h_exact from
    the exact product formula; None on the exact backend."""
    mean_p_goal: float | None
    """Mean ``p_goal`` over the evaluated nodes (the ``cqrw-flat`` control's constant)."""
    cqrw: dict[str, Any]
    """The walk's settings."""


class CQRWHeuristic:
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
    default_schedule = "frontier"  # few jobs, rows close to lazy's (benchmarks/bench_schedules.py)

    def __init__(self, model: CQRWModel, backend: Runner) -> None:
        if not isinstance(model, CQRWModel):
            raise TypeError(f"CQRWHeuristic() model must be a CQRWModel, got {type(model).__name__}.")
        if not isinstance(backend, Runner):
            raise TypeError(f"CQRWHeuristic() backend must be a Runner, got {type(backend).__name__}.")
        self.model, self.backend = model, backend
        self.graph, self.config = model.graph, model.config
        self._evaluated = Evaluations()

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        g, model = self.graph, self.model
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        out = np.zeros(len(nodes_arr))
        todo = np.flatnonzero(nodes_arr != g.goal)
        if len(todo) == 0:
            return out
        batch = nodes_arr[todo]
        rows = model.rows(batch)
        est = self.backend.probabilities(model.template, rows)
        out[todo] = self._values(batch, est.values, est.shots)
        self._evaluated.add(batch, rows, out[todo])
        return out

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

    def diagnostics(self) -> tuple[float, DeviceError | None]:
        """Over the nodes evaluated so far: the Trotter error (max TVD between the product
        formula and the ideal walk) and, for a circuit backend, the device error against the
        exact product formula (so that the two never mix). Computed once, in numpy.
        """

        def errors(
            nodes: np.ndarray, rows: np.ndarray, values: np.ndarray
        ) -> tuple[float, DeviceError | None]:
            product = self.model.product_formula_probabilities(rows)
            ideal = self.model.reference_probabilities(rows)
            trotter = float((0.5 * np.abs(product - ideal).sum(axis=1)).max())
            if not self.backend.runs_circuits:
                return trotter, None
            return trotter, DeviceError.between(values, self._values(nodes, product, None), self.graph, nodes)

        nothing_yet: tuple[float, DeviceError | None] = (0.0, None)
        return self._evaluated.summarise("diagnostics", errors, nothing_yet)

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

        return self._evaluated.summarise("mean_p_goal", mean, None)

    def stats(self) -> CQRWStats:
        trotter, device = self.diagnostics()
        return CQRWStats(
            **QuantumStats.backend_fields(self.backend),
            trotter_error=trotter,
            device_error=None if device is None else device.to_dict(),
            mean_p_goal=self.mean_p_goal(),
            cqrw=self.config.to_dict(),
        )
