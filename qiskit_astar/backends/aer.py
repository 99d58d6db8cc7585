"""Aer's executors: ``aer`` (statevector, exact values) and ``aer-shots`` (sampled bitstrings).

``aer`` runs the template's circuit in Aer's statevector simulator, all rows in one job with
the parameters bound at run time, and gives exact probabilities (``save_probabilities``) and
expectation values (Aer's ``EstimatorV2``). ``aer-shots`` is Aer's ``SamplerV2`` through the
common sampler path (:class:`~qiskit_astar.backends.primitives.SamplerExecutor`), a sampler of
its own for each job's seed. (Aer's ``EstimatorV2`` with a precision only adds Gaussian noise
to the exact value; ``aer-shots`` really samples.)
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import qiskit_aer
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp
from qiskit_aer import AerSimulator
from qiskit_aer.primitives import EstimatorV2 as AerEstimator
from qiskit_aer.primitives import SamplerV2 as AerSampler

from ..exceptions import BackendError
from .base import Ran, Runner, checked
from .cache import TranspileCache
from .compile import AER_OPTIONS, AerCompiler
from .estimate import Estimate
from .primitives import SamplerExecutor

__all__ = ["AerStatevector", "aer_runner", "aer_shots_runner"]


def _with_probabilities(circuit: QuantumCircuit) -> QuantumCircuit:
    out = circuit.copy()
    out.save_probabilities(label="p")
    return out


class AerStatevector:
    """Aer's statevector simulation: exact probabilities and expectation values, one job each."""

    name = "aer"
    measured = False
    runs_circuits = True
    max_probability_qubits: int | None = None

    def __init__(self, device: str = "CPU") -> None:
        self.aer_device = device
        self._sim = AerSimulator(method="statevector", device=device, **AER_OPTIONS)
        self._estimator = AerEstimator(options={"backend_options": {"device": device, **AER_OPTIONS}})

    def probabilities(
        self, template: QuantumCircuit, rows: np.ndarray, circuit: QuantumCircuit, values: np.ndarray,
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        saving = TranspileCache.derived(circuit, "probabilities", lambda: _with_probabilities(circuit))
        binds = [{p: values[:, j] for j, p in enumerate(saving.parameters)}] if values.shape[1] else None
        t = time.perf_counter()
        try:
            result = self._sim.run(saving, parameter_binds=binds).result()
            probs = np.array([result.data(i)["p"] for i in range(len(rows))])
        except Exception as exc:
            raise BackendError(f"Aer statevector job failed: {type(exc).__name__}: {exc}") from exc
        est = checked(Estimate(probs), (len(rows), 1 << template.num_qubits), "Aer", probabilities=True)
        return Ran(est, time.perf_counter() - t, circuits=len(rows))

    def expectation_values(
        self, circuit: QuantumCircuit, values: np.ndarray, observables: list[SparsePauliOp],
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        t = time.perf_counter()
        try:  # (N, 1, P) parameters against K observables broadcast to (N, K)
            evs = np.asarray(
                self._estimator.run([(circuit, observables, values[:, None, :])]).result()[0].data.evs
            )
        except Exception as exc:
            raise BackendError(f"Aer estimator job failed: {type(exc).__name__}: {exc}") from exc
        est = checked(
            Estimate(evs.reshape(len(values), len(observables))), (len(values), len(observables)), "Aer"
        )
        return Ran(est, time.perf_counter() - t, circuits=len(values))

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        raise BackendError("aer gives exact values: it samples nothing.")

    def shots_per_row(self, shots: int | None) -> int | None:
        return None

    def describe(self) -> dict[str, Any]:
        return {"device": self.aer_device, "aer": qiskit_aer.__version__}

    def close(self) -> None:
        """Nothing to release."""


def aer_runner(*, device: str = "CPU", **common: Any) -> Runner:
    """The ``aer`` runner: exact values from Aer's statevector (a job costs about 55 ms, a row
    about 1 ms, so the frontier takes 256 rows a job).
    """
    return Runner(AerStatevector(device), AerCompiler(device), frontier_rows=256, **common)


def aer_shots_runner(*, shots: int, seed: int | None, device: str = "CPU", **common: Any) -> Runner:
    """The ``aer-shots`` runner: Aer ``SamplerV2`` bitstrings, each job with its own seed
    spawned from ``seed``.
    """
    options = {"backend_options": {"device": device, **AER_OPTIONS}}

    def sampler(job_seed: int | None) -> AerSampler:
        return AerSampler(default_shots=shots, seed=job_seed, options=options)

    executor = SamplerExecutor(
        name="aer-shots",
        make=sampler,
        description={"sampler": "qiskit-aer SamplerV2", "device": device, "aer": qiskit_aer.__version__},
    )
    return Runner(executor, AerCompiler(device), shots=shots, seed=seed, frontier_rows=256, **common)
