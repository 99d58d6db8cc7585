"""The QAOA-A* heuristic (eq 25): ``(1 + alpha * sum_j |<Z_j>|) * d(n, g)``; ``h(goal) = 0``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import InvalidValue
from ..models.qaoa import OptimizeOn, QAOAModel
from .base import QuantumStats
from .qaoa_parameters import OptimizedParameters, ParameterSource
from .quantum import QuantumHeuristic

if TYPE_CHECKING:
    from ..backends import Runner

__all__ = ["QAOAHeuristic", "QAOAStats"]


@dataclass(frozen=True, kw_only=True)
class QAOAStats(QuantumStats):
    """What a QAOA-A* heuristic did."""

    cache: ParameterSource
    """Where the parameters came from: ``hit``, ``miss``, ``off`` (no cache) or ``given``."""
    optimized_on: OptimizeOn
    """Where they were optimised: ``exact`` (the numpy model) or ``backend``."""
    optimizer_evaluations: int
    """Objective evaluations made for this plan (0 when the parameters were not optimised here)."""
    optimizer_converged: bool
    """Whether the optimiser that found the parameters met its tolerance (False: it stopped at
    its evaluation limit; the parameters still do not depend on rounding)."""
    qaoa_energy: float
    """``<H_P>`` of the start node at the parameters."""
    qaoa_gamma: list[float]
    """Problem-unitary angles."""
    qaoa_beta: list[float]
    """Mixer angles."""
    bound: float
    """``1 + 8 alpha``: h / d(n, g) and the path's ratio to the optimum are at most this."""


class QAOAHeuristic(QuantumHeuristic):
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
    model_type = QAOAModel
    stats_type = QAOAStats

    def __init__(
        self,
        model: QAOAModel,
        backend: Runner,
        parameters: OptimizedParameters,
        *,
        provenance: ParameterSource | str = ParameterSource.GIVEN,
    ) -> None:
        super().__init__(model, backend)
        p = model.config.p
        if len(parameters.gamma) != p or len(parameters.beta) != p:
            raise InvalidValue(f"QAOAHeuristic() parameters must have {p} gamma and {p} beta values.")
        self.parameters = parameters
        self.provenance = ParameterSource.parse(provenance, "QAOAHeuristic() provenance")

    def rows(self, nodes: np.ndarray) -> np.ndarray:
        return self.model.rows(nodes, self.parameters.gamma, self.parameters.beta)

    def values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        z = self.backend.expectation_values(self.model.template, rows, self.model.observables).values
        return self._h(nodes, z)

    def exact_values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """From the model's numpy statevectors (microseconds a node)."""
        return self._h(nodes, self.model.exact_z(rows))

    def _h(self, nodes: np.ndarray, z: np.ndarray) -> np.ndarray:
        return (1 + self.config.alpha * np.abs(z).sum(axis=1)) * self.graph.distances_to_goal(nodes)

    def stats_fields(self) -> dict[str, Any]:
        return {
            "cache": self.provenance,
            "optimized_on": self.config.optimize_on,
            "optimizer_evaluations": self.parameters.evaluations if self.provenance.optimised_here else 0,
            "optimizer_converged": self.parameters.converged,
            "qaoa_energy": self.parameters.energy,
            "qaoa_gamma": list(self.parameters.gamma),
            "qaoa_beta": list(self.parameters.beta),
            "bound": self.config.bound,
        }
