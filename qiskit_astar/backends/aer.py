"""Aer backends: ``aer`` (statevector, exact values) and ``aer-shots`` (seeded sampling)."""

from __future__ import annotations

import functools
import time
from typing import Any

import numpy as np
import qiskit_aer
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp
from qiskit.transpiler import PassManager
from qiskit.transpiler.preset_passmanagers import generate_preset_pass_manager
from qiskit_aer import AerSimulator
from qiskit_aer.primitives import EstimatorV2 as AerEstimator
from qiskit_aer.primitives import SamplerV2 as AerSampler

from ..exceptions import BackendError, InvalidValue
from .base import Estimate, Runner, bind_columns
from .config import SETTING
from .sampling import SampledExpectations, sampled_estimate

__all__ = ["AerBackend", "AerShotsBackend", "aer_pass_manager", "aer_target_key"]

# Small parametric circuits: bind at run time and skip gate fusion (20x faster).
_OPTIONS = {"runtime_parameter_bind_enable": True, "fusion_enable": False}


@functools.cache
def aer_pass_manager(device: str = "CPU") -> PassManager:
    """Level-1 preset pass manager for Aer's statevector target, made once per process: making
    one costs about 0.5 s (plugin discovery), which ``transpile()`` pays on every call. The same
    passes as ``transpile(circuit, backend=sim, optimization_level=1, seed_transpiler=0)``.
    """
    sim = AerSimulator(method="statevector", device=device, **_OPTIONS)
    return generate_preset_pass_manager(optimization_level=1, backend=sim, seed_transpiler=0)


def aer_target_key() -> dict[str, Any]:
    """The transpile cache's target key of :func:`aer_pass_manager`'s circuits."""
    return {"backend": "aer_simulator", "aer": qiskit_aer.__version__, "level": 1}


class _AerBase(Runner):
    def __init__(self, *, device: str = "CPU", **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if device not in ("CPU", "GPU"):
            raise InvalidValue(f"Aer device must be one of CPU, GPU, got {device!r}.")
        self.simulator_device = device
        self._sim = AerSimulator(method="statevector", device=device, **_OPTIONS)

    def _target_key(self) -> dict[str, Any]:
        return aer_target_key()

    def _transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        # Aer runs neither PauliEvolutionGate nor other high-level gates: synthesise them.
        return aer_pass_manager(self.simulator_device).run(circuit)

    def describe(self) -> dict[str, Any]:
        return {
            **super().describe(),
            "device": self.simulator_device,
            "aer": qiskit_aer.__version__,
        }


class AerBackend(_AerBase):
    """Aer statevector simulation: exact probabilities and expectation values."""

    name = "aer"
    frontier_rows = 256  # a job costs ~55 ms (qiskit-aer assembles the circuit), a row ~1 ms

    def __init__(self, *, device: str = "CPU", **kwargs: Any) -> None:
        super().__init__(device=device, **kwargs)
        self._estimator = AerEstimator(options={"backend_options": {"device": device, **_OPTIONS}})

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        circuit = self._prepare(template, "probabilities", lambda: self._with_probabilities(template))
        values = bind_columns(template, circuit, rows)
        binds = [{p: values[:, j] for j, p in enumerate(circuit.parameters)}] if values.shape[1] else None
        t = time.perf_counter()
        try:
            result = self._sim.run(circuit, parameter_binds=binds).result()
        except Exception as exc:
            raise BackendError(f"Aer statevector job failed: {exc}") from exc
        probs = np.array([result.data(i)["p"] for i in range(len(rows))])
        self._account(rows, time.perf_counter() - t)
        return Estimate(probs)

    def _with_probabilities(self, template: QuantumCircuit) -> QuantumCircuit:
        circuit = self.transpiled(template).copy()
        circuit.save_probabilities(label="p")
        return circuit

    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        circuit = self.transpiled(template)
        values = bind_columns(template, circuit, rows)
        t = time.perf_counter()
        try:
            # (N, 1, P) parameters against K observables broadcast to (N, K).
            job = self._estimator.run([(circuit, observables, values[:, None, :])])
            evs = np.asarray(job.result()[0].data.evs)
        except Exception as exc:
            raise BackendError(f"Aer estimator job failed: {exc}") from exc
        self._account(rows, time.perf_counter() - t)
        return Estimate(evs.reshape(len(rows), len(observables)))


class AerShotsBackend(SampledExpectations, _AerBase):
    """Aer sampling: seeded bitstrings from ``SamplerV2``, estimates with standard errors.

    (Aer's ``EstimatorV2`` with a precision only adds Gaussian noise to the exact value; this
    backend really samples.)
    """

    name = "aer-shots"
    frontier_rows = 256

    def __init__(
        self,
        *,
        shots: int = 1024,
        seed: int | None = 0,
        device: str = "CPU",
        **kwargs: Any,
    ) -> None:
        super().__init__(device=device, **kwargs)
        self.shots = SETTING["shots"].check(shots, label="shots")
        self.seed = seed
        self._sampler = AerSampler(
            default_shots=shots,
            seed=seed,
            options={"backend_options": {"device": device, **_OPTIONS}},
        )

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        circuit = self.transpiled(template, measured=True)
        values = bind_columns(template, circuit, rows)
        t = time.perf_counter()
        try:
            bits = self._sampler.run([(circuit, values)]).result()[0].data.meas
        except Exception as exc:
            raise BackendError(f"Aer sampler job failed: {exc}") from exc
        est = sampled_estimate(bits, len(rows), template.num_qubits)
        self._account(rows, time.perf_counter() - t, est.shots)
        return est

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "seed": self.seed}
