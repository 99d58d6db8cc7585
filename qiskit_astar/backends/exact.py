"""The ``exact`` backend: a model's own numpy/scipy reference, no circuits at all."""

from __future__ import annotations

import time
from typing import Any, Protocol

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError
from .base import Ran, Runner
from .compile import NoCompiler
from .estimate import Estimate
from .sampling import diagonal_expectations

__all__ = ["ExactBackend", "Reference", "ReferenceExecutor"]


class Reference(Protocol):
    """A model with a numpy formulation of its template (QAOAModel, CQRWModel)."""

    @property
    def template(self) -> QuantumCircuit:
        """The parametric circuit the reference stands for."""
        ...

    def reference_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, 2**n)`` basis-state probabilities of the template's rows."""
        ...


class ReferenceExecutor:
    """Evaluates a model's numpy reference instead of running its template: the reference every
    circuit backend is tested against. It runs no circuits (it counts no jobs, no circuits), and
    refuses any circuit but its model's template (or an equal build).
    """

    name = "exact"
    measured = False
    runs_circuits = False
    max_probability_qubits: int | None = None

    def __init__(self, reference: Reference) -> None:
        if not callable(getattr(reference, "reference_probabilities", None)):
            raise BackendError(
                f"the exact backend computes a model's numpy reference, and "
                f"{type(reference).__name__} has no reference_probabilities(rows)."
            )
        self.reference = reference

    def _call(self, template: QuantumCircuit, rows: np.ndarray) -> tuple[np.ndarray, float]:
        own = self.reference.template  # the reference is a function of the rows: same template, same values
        if template is not own and (template.name, template.num_parameters) != (own.name, own.num_parameters):
            raise BackendError(
                f"the exact backend computes the numpy reference of {type(self.reference).__name__}; "
                f"it cannot run the circuit {template.name!r}: use a circuit backend such as 'aer'."
            )
        t = time.perf_counter()
        values = np.asarray(self.reference.reference_probabilities(rows), dtype=float)
        if values.ndim != 2 or len(values) != len(rows) or values.shape[1] > 1 << template.num_qubits:
            raise BackendError(
                f"{type(self.reference).__name__}.reference_probabilities() returned shape {values.shape} "
                f"for {len(rows)} rows of a {template.num_qubits}-qubit template."
            )
        return values, time.perf_counter() - t

    def probabilities(
        self, template: QuantumCircuit, rows: np.ndarray, circuit: QuantumCircuit, values: np.ndarray,
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        probs, seconds = self._call(template, rows)
        full = np.zeros((len(probs), 1 << template.num_qubits))
        full[:, : probs.shape[1]] = probs  # ancillas past the reference's qubits are |0>
        return Ran(Estimate(full), seconds, circuits=0, pubs=0)

    def expectation_values(
        self, circuit: QuantumCircuit, values: np.ndarray, observables: list[SparsePauliOp],
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        probs, seconds = self._call(circuit, values)
        n = int(np.log2(probs.shape[1]))
        mine = []
        for k, obs in enumerate(observables):  # drop the ancilla qubits, where each term is I
            if (obs.paulis.x[:, n:] | obs.paulis.z[:, n:]).any():
                raise BackendError(f"observable {k} acts on a qubit the model's reference does not hold.")
            mine.append(
                SparsePauliOp(obs.paulis.delete(list(range(n, obs.num_qubits)), qubit=True), obs.coeffs)
            )
        return Ran(diagonal_expectations(probs, mine, None), seconds, circuits=0, pubs=0)

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        raise BackendError("the exact backend samples nothing.")

    def shots_per_row(self, shots: int | None) -> int | None:
        return None

    def describe(self) -> dict[str, Any]:
        return {}

    def close(self) -> None:
        """Nothing to release."""


def ExactBackend(reference: Reference, **common: Any) -> Runner:
    """The ``exact`` runner of ``reference`` (a model): its numpy values, no circuits.

    Example:
        >>> from qiskit_astar.graph import build_graph
        >>> from qiskit_astar.models import CQRWConfig, CQRWModel
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> model = CQRWModel(build_graph(generate_scenario("20-17")), CQRWConfig(qubits=2))
        >>> probs = ExactBackend(model).probabilities(model.template, model.rows([0])).values
        >>> probs.shape, bool(np.isclose(probs.sum(), 1.0))
        ((1, 4), True)

    """
    return Runner(ReferenceExecutor(reference), NoCompiler(), frontier_rows=256, **common)
