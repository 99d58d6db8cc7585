"""A plugin whose settings collide with the command line's own: ``seed`` and ``k`` are our
options' names, ``alpha`` is ours with another type, ``flip`` a bool, ``zero`` an int whose
default is 0 and ``needed`` has no default. The command line must keep working, offering them
namespaced (``--collide-seed``), typed by their own declaration.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from qiskit_astar_coin import CoinHeuristic, CoinModel

from qiskit_astar.planner import QuantumPlanner


@dataclass(frozen=True, kw_only=True)
class CollideConfig:
    seed: int = field(default=0, metadata={"cli": "a seed of the plugin's own"})
    k: int = field(default=3, metadata={"cli": "a k of the plugin's own"})
    alpha: int = field(default=1, metadata={"cli": "an integer alpha"})
    flip: bool = field(default=False, metadata={"cli": "a switch"})
    zero: int = field(default=0, metadata={"cli": "an integer that may be 0"})
    needed: float = field(metadata={"cli": "a setting without a default"})
    coin_scale: float = 1.0

    def to_dict(self):
        return asdict(self)


class CollideModel(CoinModel):
    pass


class CollideHeuristic(CoinHeuristic):
    name = "collide"
    model_type = CollideModel


def planner():
    return QuantumPlanner(
        name="collide",
        summary="settings named like the command line's own (a plugin)",
        heuristic=CollideHeuristic,
        build=lambda model, backend, *, seed, cache: CollideHeuristic(model, backend),
        config=CollideConfig,
        model=CollideModel,
        presets={"default": {"needed": 0.5}},
        label="Collide-A*",
        origin="qiskit-astar-collide",
    )
