"""A planner from outside the package, for the plugin tests: ``coin``, a one-qubit heuristic.

Each node's obstacle influence turns a qubit by ``theta = pi * min(1, I(n) / scale)``, and
``h(n) = d(n, g) * (1 + alpha * (1 - <Z>) / 2)``: near obstacles, a longer estimate. It has a
template, a model that maps nodes to parameter rows (with the numpy reference the exact
backend needs), a heuristic and its registry entry, as a plugin author would write them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from qiskit import QuantumCircuit
from qiskit.circuit import Parameter

from qiskit_astar.heuristics import QuantumHeuristic
from qiskit_astar.planner import QuantumPlanner


@dataclass(frozen=True, kw_only=True)
class CoinConfig:
    alpha: float = 0.1
    coin_scale: float = field(default=1.0, metadata={"cli": "influence at which the coin is flipped"})

    def __post_init__(self):
        if not self.coin_scale > 0:
            raise ValueError(f"CoinConfig.coin_scale must be > 0, got {self.coin_scale!r}.")

    def to_dict(self):
        return asdict(self)


class CoinModel:
    def __init__(self, graph, config):
        self.graph, self.config = graph, config
        theta = Parameter("theta")
        self.template = QuantumCircuit(1, name="coin")
        self.template.ry(theta, 0)

    def rows(self, nodes):
        influence = self.graph.influence_of(np.asarray(nodes, dtype=np.intp))
        return (math.pi * np.minimum(1.0, influence / self.config.coin_scale))[:, None]

    def reference_probabilities(self, rows):
        half = np.asarray(rows)[:, 0] / 2
        return np.column_stack((np.cos(half) ** 2, np.sin(half) ** 2))


class CoinHeuristic(QuantumHeuristic):
    name = "coin"
    model_type = CoinModel

    def rows(self, nodes):
        return self.model.rows(nodes)

    def values(self, nodes, rows):
        z = self.backend.expectation_values(self.model.template, rows, ["Z"]).values[:, 0]
        return self._h(nodes, z)

    def exact_values(self, nodes, rows):
        p = self.model.reference_probabilities(rows)
        return self._h(nodes, p[:, 0] - p[:, 1])

    def _h(self, nodes, z):
        return self.graph.distances_to_goal(nodes) * (1 + self.config.alpha * (1 - z) / 2)


def planner():
    return QuantumPlanner(
        name="coin",
        summary="a one-qubit coin turned by the obstacle influence (a plugin)",
        heuristic=CoinHeuristic,
        build=lambda model, backend, *, seed, cache: CoinHeuristic(model, backend),
        config=CoinConfig,
        model=CoinModel,
        presets={"default": {}, "hardware": {}},
        label="Coin-A*",
    )
