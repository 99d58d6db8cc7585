"""QAOA parameter optimisation (Alg. 1 lines 5, 33-36) and the on-disk parameter cache.

``(gamma, beta)`` are optimised once per search by minimising ``<H_P>`` of the start node
with COBYLA from a seeded ``U(0, 2 pi)^(2p)`` point, through the chosen backend (one job per
objective evaluation, with shots on a sampling backend), and then reused for every node.
The optimum is cached as JSON under the user's cache directory, keyed by everything it
depends on; writes are atomic and a corrupt entry is reported once and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize

from ._io import atomic_write_text
from .backends import Backend
from .backends.cache import default_cache_dir
from .circuits.qaoa import QAOAModel

__all__ = ["DEFAULT_MAXITER", "OptimizedParameters", "ParameterCache", "optimize_qaoa"]

DEFAULT_MAXITER = 60
"""COBYLA's iteration limit: one job each on a circuit backend."""


@dataclass(frozen=True, kw_only=True)
class OptimizedParameters:
    """The outcome of one QAOA optimisation."""

    gamma: tuple[float, ...]
    """Problem-unitary angles, one per layer."""
    beta: tuple[float, ...]
    """Mixer angles, one per layer."""
    energy: float
    """``<H_P>`` of the start node at the optimum."""
    evaluations: int
    """Objective evaluations COBYLA made."""


def optimize_qaoa(
    model: QAOAModel, backend: Backend, *, seed: int = 0, maxiter: int = DEFAULT_MAXITER
) -> OptimizedParameters:
    """Minimise ``<H_P>`` of the start node over ``(gamma, beta)`` with COBYLA.

    ``maxiter = 60`` and ``tol = 1e-3`` by default: on the 30-35 and 20-30 scenarios (seed 0)
    150 iterations (tol 1e-4) lower the energy by 0.04 and 0.05 %, at 2.5 times the jobs.
    """
    p = model.config.p
    start = np.array([model.graph.start])
    x0 = np.random.default_rng(seed).uniform(0, 2 * np.pi, 2 * p)
    count = 0

    def objective(x: np.ndarray) -> float:
        nonlocal count
        count += 1
        rows = model.rows(start, x[:p], x[p:])
        probs = backend.probabilities(model.template, rows, exact=model.exact_probabilities).values
        return float(model.energy(probs, start)[0])

    res = minimize(objective, x0, method="COBYLA", tol=1e-3, options={"maxiter": maxiter, "rhobeg": 0.5})
    return OptimizedParameters(
        gamma=tuple(float(v) for v in res.x[:p]),
        beta=tuple(float(v) for v in res.x[p:]),
        energy=float(res.fun),
        evaluations=count,
    )


class ParameterCache:
    """Optimised QAOA parameters on disk, one JSON file per key."""

    def __init__(self, directory: str | Path | None = None) -> None:
        base = Path(directory) if directory is not None else default_cache_dir()
        self.directory = base / "qaoa"
        self._reported: set[str] = set()

    @staticmethod
    def key(fields: dict[str, Any]) -> str:
        """SHA-256 of the canonical JSON of ``fields``."""
        return hashlib.sha256(json.dumps(fields, sort_keys=True, default=str).encode()).hexdigest()

    def load(self, key: str) -> OptimizedParameters | None:
        """The cached optimum for ``key``, or None (a corrupt file is reported once)."""
        path = self.directory / f"{key}.json"
        if not path.exists():
            return None
        try:
            data = json.loads(path.read_text())
            return OptimizedParameters(
                gamma=tuple(float(v) for v in data["gamma"]),
                beta=tuple(float(v) for v in data["beta"]),
                energy=float(data["energy"]),
                evaluations=int(data["evaluations"]),
            )
        except (OSError, ValueError, KeyError, TypeError) as exc:
            if key not in self._reported:
                self._reported.add(key)
                warnings.warn(
                    f"ignoring corrupt QAOA parameter cache entry {path.name} "
                    f"({type(exc).__name__}); optimising again",
                    RuntimeWarning,
                    stacklevel=3,
                )
            return None

    def store(self, key: str, params: OptimizedParameters, fields: dict[str, Any]) -> None:
        """Write the optimum atomically, with the fields it was keyed by (for humans)."""
        payload = {**asdict(params), "key_fields": fields}
        try:
            atomic_write_text(self.directory / f"{key}.json", json.dumps(payload, indent=1, default=str))
        except OSError as exc:
            warnings.warn(f"cannot write QAOA parameter cache: {exc}", RuntimeWarning, stacklevel=3)
