"""The ``exact`` backend: a model's own numpy/scipy formulation, no circuits at all."""

from __future__ import annotations

import time

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError
from .base import Backend, Estimate, ExactFn

__all__ = ["ExactBackend"]


class ExactBackend(Backend):
    """Evaluates the ``exact`` function that a model passes along with its template.

    It is the reference every circuit backend is tested against. It counts no jobs and no
    circuits, since it runs none.
    """

    name = "exact"

    def _call(self, exact: ExactFn | None, rows: np.ndarray) -> Estimate:
        if exact is None:
            raise BackendError(
                "the exact backend needs the model's own formulation (exact=...); a bare "
                "circuit can only run on a circuit backend such as 'aer'."
            )
        t = time.perf_counter()
        values = np.asarray(exact(rows), dtype=float)
        self.usage.rows += len(rows)
        self.usage.run_seconds += time.perf_counter() - t
        return Estimate(values)

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray, exact: ExactFn | None) -> Estimate:
        return self._call(exact, rows)

    def _expectation_values(
        self,
        template: QuantumCircuit,
        rows: np.ndarray,
        observables: list[SparsePauliOp],
        exact: ExactFn | None,
    ) -> Estimate:
        return self._call(exact, rows)
