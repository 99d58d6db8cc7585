"""The ``exact`` backend: a model's own numpy/scipy reference, no circuits at all."""

from __future__ import annotations

import time
from typing import Any, Protocol

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError
from .base import Runner
from .estimate import Estimate
from .sampling import diagonal_expectations

__all__ = ["ExactBackend", "Reference"]


class Reference(Protocol):
    """A model with a numpy formulation of its template (QAOAModel, CQRWModel)."""

    @property
    def template(self) -> QuantumCircuit:
        """The parametric circuit the reference stands for."""
        ...

    def reference_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, 2**n)`` basis-state probabilities of the template's rows."""
        ...


class ExactBackend(Runner):
    """Evaluates a model's numpy reference instead of running its template.

    It is the reference every circuit backend is tested against; expectation values of I/Z
    observables come from the reference's probabilities. It counts no jobs and no circuits,
    since it runs none, and it refuses any circuit but its model's template (or an equal build).

    Example:
        >>> from qiskit_astar.graph import build_graph
        >>> from qiskit_astar.models import CQRWConfig, CQRWModel
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> model = CQRWModel(build_graph(generate_scenario("20-17")), CQRWConfig(qubits=2))
        >>> probs = ExactBackend(model).probabilities(model.template, model.rows([0])).values
        >>> probs.shape, bool(np.isclose(probs.sum(), 1.0))
        ((1, 4), True)

    """

    name = "exact"
    runs_circuits = False
    frontier_rows = 256  # no jobs at all: a batch is one numpy call

    def __init__(self, reference: Reference, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.reference = reference

    def _call(self, template: QuantumCircuit, rows: np.ndarray) -> np.ndarray:
        own = self.reference.template  # the reference is a function of the rows: same template, same values
        if template is not own and (template.name, template.num_parameters) != (own.name, own.num_parameters):
            raise BackendError(
                f"the exact backend computes the numpy reference of {type(self.reference).__name__}; "
                f"it cannot run the circuit {template.name!r}: use a circuit backend such as 'aer'."
            )
        t = time.perf_counter()
        values = np.asarray(self.reference.reference_probabilities(rows), dtype=float)
        self.usage.rows += len(rows)
        self.usage.run_seconds += time.perf_counter() - t
        return values

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        probs = self._call(template, rows)
        full = np.zeros((len(probs), 1 << template.num_qubits))
        full[:, : probs.shape[1]] = probs  # ancillas past the reference's qubits are |0>
        return Estimate(full)

    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        probs = self._call(template, rows)
        n = int(np.log2(probs.shape[1]))
        mine = []
        for k, obs in enumerate(observables):  # drop the ancilla qubits, where each term is I
            if (obs.paulis.x[:, n:] | obs.paulis.z[:, n:]).any():
                raise BackendError(f"observable {k} acts on a qubit the model's reference does not hold.")
            mine.append(
                SparsePauliOp(obs.paulis.delete(list(range(n, obs.num_qubits)), qubit=True), obs.coeffs)
            )
        return diagonal_expectations(probs, mine, None)
