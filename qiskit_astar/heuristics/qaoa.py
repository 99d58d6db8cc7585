"""The QAOA-A* heuristic (eq 25): ``(1 + alpha * sum_j |<Z_j>|) * d(n, g)``; ``h(goal) = 0``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..backends import Runner
from ..models.qaoa import QAOAModel
from .base import DeviceError, Evaluations, QuantumStats
from .qaoa_parameters import OptimizedParameters

__all__ = ["QAOAHeuristic", "QAOAStats"]


@dataclass(frozen=True, kw_only=True)
class QAOAStats(QuantumStats):
    """What a QAOA-A* heuristic did."""

    cache: str
    """Where the parameters came from: ``hit``, ``miss``, ``off`` (no cache) or ``given``."""
    optimized_on: str
    """Where they were optimised: ``exact`` (the numpy model) or ``backend``."""
    optimizer_evaluations: int
    """Objective evaluations made for this plan (0 when the parameters were not optimised here)."""
    qaoa_energy: float
    """``<H_P>`` of the start node at the parameters."""
    qaoa_gamma: list[float]
    """Problem-unitary angles."""
    qaoa_beta: list[float]
    """Mixer angles."""
    bound: float
    """``1 + 8 alpha``: h / d(n, g) and the path's ratio to the optimum are at most this."""
    device_error: dict[str, float] | None
    """``{max, mean}`` of ``|h_backend - h_exact| / d(n, g)`` over the evaluated nodes; None on exact."""


class QAOAHeuristic:
    """The QAOA-A* heuristic of eq 25: ``(1 + alpha * sum_j |<Z_j>|) * d(n, g)``; ``h(goal) = 0``.

    ``<Z_j>`` come from the 8-qubit QAOA state of the node (:mod:`qiskit_astar.models.qaoa`)
    at ``parameters``, optimised once for the start node
    (:func:`~qiskit_astar.heuristics.qaoa_parameters.find_parameters`) and reused. Each
    ``evaluate`` call is one job on ``backend`` for the whole batch. By default A* asks on the
    ``frontier`` schedule: the same values and path as Algorithm 1's per-expansion schedule,
    at a few jobs instead of one per expansion.

    Not admissible for ``alpha > 0``, whatever the paper says: ``|<Z_j>| <= 1``, so
    ``d(n, g) <= h(n) <= (1 + 8 alpha) d(n, g)``, and A* returns a path of cost at most
    ``1 + 8 alpha`` times the optimum (weighted A*), not the optimum. Default alpha = 0.1:
    within 1.8 times the optimum. ``bounded(h, 1)`` restores optimality.

    Construction runs nothing: ``backend`` is used by :meth:`evaluate` only.
    """

    name = "qaoa"
    default_schedule = "frontier"  # few jobs, rows close to lazy's (benchmarks/bench_schedules.py)

    def __init__(
        self,
        model: QAOAModel,
        backend: Runner,
        parameters: OptimizedParameters,
        *,
        provenance: str = "given",
    ) -> None:
        if not isinstance(model, QAOAModel):
            raise TypeError(f"QAOAHeuristic() model must be a QAOAModel, got {type(model).__name__}.")
        if not isinstance(backend, Runner):
            raise TypeError(f"QAOAHeuristic() backend must be a Runner, got {type(backend).__name__}.")
        p = model.config.p
        if len(parameters.gamma) != p or len(parameters.beta) != p:
            raise ValueError(f"QAOAHeuristic() parameters must have {p} gamma and {p} beta values.")
        self.model, self.backend, self.parameters = model, backend, parameters
        self.graph, self.config = model.graph, model.config
        self.provenance = provenance
        self._evaluated = Evaluations()

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        d = self.graph.distances_to_goal(nodes_arr)
        out = np.zeros(len(nodes_arr))
        todo = nodes_arr != self.graph.goal
        if todo.any():
            rows = self.model.rows(nodes_arr[todo], self.parameters.gamma, self.parameters.beta)
            z = self.backend.expectation_values(self.model.template, rows, self.model.observables).values
            out[todo] = (1 + self.config.alpha * np.abs(z).sum(axis=1)) * d[todo]
            self._evaluated.add(nodes_arr[todo], rows, out[todo])
        return out

    def device_error(self) -> DeviceError | None:
        """For a circuit backend, ``|h_backend - h_exact| / d(n, g)`` over the nodes evaluated so
        far, h_exact from the model's numpy statevectors (microseconds a node); computed once.
        """
        if not self.backend.runs_circuits:
            return None

        def against_exact(nodes: np.ndarray, rows: np.ndarray, values: np.ndarray) -> DeviceError:
            z = self.model.exact_z(rows)
            exact = (1 + self.config.alpha * np.abs(z).sum(axis=1)) * self.graph.distances_to_goal(nodes)
            return DeviceError.between(values, exact, self.graph, nodes)

        return self._evaluated.summarise("device_error", against_exact, None)

    def stats(self) -> QAOAStats:
        made_here = self.provenance in ("miss", "off")
        return QAOAStats(
            **QuantumStats.backend_fields(self.backend),
            cache=self.provenance,
            optimized_on=self.config.optimize_on.value,
            optimizer_evaluations=self.parameters.evaluations if made_here else 0,
            qaoa_energy=self.parameters.energy,
            qaoa_gamma=list(self.parameters.gamma),
            qaoa_beta=list(self.parameters.beta),
            bound=self.config.bound,
            device_error=None if (e := self.device_error()) is None else e.to_dict(),
        )
