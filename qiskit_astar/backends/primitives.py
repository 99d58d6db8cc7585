"""A primitive the caller configured, as a runner: any ``BaseSamplerV2`` or ``BaseEstimatorV2``.

The primitive is the caller's: it is never closed, and its options are read (and reported,
with the mitigation they switch on) but never changed. Its circuits are ISA circuits for its
backend's Target where it has one (qiskit-ibm-runtime's primitives, ``BackendSamplerV2``,
``BackendEstimatorV2``), else the template in Aer's basis with no layout (``StatevectorSampler``,
``StatevectorEstimator``, Aer's primitives).

- A sampler gives probabilities and I/Z expectation values from its bitstrings, with the
  shots it returns (its ``default_shots`` unless ``shots`` is given, which goes into the PUB).
- An estimator gives expectation values. Probabilities of an ``n``-qubit template come from
  the ``2**n`` Z-string observables (``p(x) = 2**-n sum_S (-1)**|S & x| <Z_S>``), for at most
  :data:`ESTIMATOR_PROBABILITY_QUBITS` qubits: CQRW-A*'s walk (4 qubits by default) runs on
  an estimator, and what needs more qubits is refused with what to pass instead.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.providers import BackendV2
from qiskit.quantum_info import Pauli, SparsePauliOp
from qiskit.transpiler import generate_preset_pass_manager

from ..exceptions import BackendError
from .aer import aer_pass_manager, aer_target_key
from .base import Estimate, Runner, bind_columns
from .config import SETTING
from .device import is_runtime_backend
from .provenance import mitigation_of, object_options, provenance, target_fingerprint
from .sampling import SampledExpectations, frequencies_estimate, sampled_estimate

__all__ = ["ESTIMATOR_PROBABILITY_QUBITS", "EstimatorBackend", "SamplerBackend", "primitive_backend"]

ESTIMATOR_PROBABILITY_QUBITS = 8
"""Widest template whose probabilities an estimator gives (through 2**8 = 256 observables)."""


def primitive_backend(primitive: Any) -> Any:
    """The ``BackendV2`` a primitive runs on (``backend`` attribute or method), or None."""
    found = getattr(primitive, "backend", None)
    if callable(found) and not isinstance(found, BackendV2):
        try:
            found = found()
        except Exception:  # a method that needs arguments or a service: no backend known
            found = None
    return found if isinstance(found, BackendV2) else None


class _PrimitiveRunner(Runner):
    """What the sampler and estimator runners share: the caller's primitive, its backend's
    Target (if any) for ISA circuits, its description.
    """

    kind = ""

    def __init__(self, primitive: Any, *, optimization_level: int = 2, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.primitive = primitive
        self._backend = primitive_backend(primitive)
        self.optimization_level = optimization_level
        where = f"({self._backend.name})" if self._backend is not None else ""
        self.name = f"{self.kind}:{type(primitive).__name__}{where}"
        if self._backend is None or not is_runtime_backend(self._backend):
            self.frontier_rows = 256  # a simulator: a job's fixed cost is worth many rows
        self._fingerprint: str | None = None

    @property
    def target(self) -> Any:
        return None if self._backend is None else self._backend.target

    @property
    def device(self) -> Any:
        """The primitive's backend (None: it simulates on its own)."""
        return self._backend

    def _target_key(self) -> dict[str, Any]:
        if self._backend is None:
            return aer_target_key()
        if self._fingerprint is None:
            self._fingerprint = target_fingerprint(self._backend.target)
        return {"backend": self._backend.name, "target": self._fingerprint, "level": self.optimization_level}

    def _transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        if self._backend is None:
            return aer_pass_manager().run(circuit)
        pm = generate_preset_pass_manager(
            optimization_level=self.optimization_level, backend=self._backend, seed_transpiler=0
        )
        return pm.run(circuit)

    def _check_width(self, template: QuantumCircuit) -> None:
        if self._backend is not None and template.num_qubits > self._backend.num_qubits:
            raise BackendError(
                f"the circuit has {template.num_qubits} qubits but {self._backend.name} has "
                f"{self._backend.num_qubits}."
            )

    def _run(self, pubs: list[Any]) -> Any:
        t = time.perf_counter()
        try:
            job = self.primitive.run(pubs)
            result = job.result()
        except Exception as exc:
            raise BackendError(f"{self.name} job failed: {type(exc).__name__}: {exc}") from exc
        try:
            self.usage.qpu_seconds += float(job.usage())  # IBM's own count; simulators have none
        except Exception:
            pass
        return result[0], time.perf_counter() - t

    def describe(self) -> dict[str, Any]:
        options = object_options(self.primitive)
        mitigation = mitigation_of(options)
        described: dict[str, Any] = {
            **super().describe(),
            "primitive": provenance(self.primitive),
            "options": options,
            "mitigation": mitigation,
            "mitigation_applied": bool(mitigation),
        }
        if self._backend is not None:
            described["device"] = self._backend.name
            described["provider"] = provenance(self._backend)
            described["target"] = self._target_key()["target"]
            described["optimization_level"] = self.optimization_level
        return described


class SamplerBackend(SampledExpectations, _PrimitiveRunner):
    """A caller's ``BaseSamplerV2``: probabilities and I/Z expectations from its bitstrings.

    Args:
        sampler: the primitive (left open, its options untouched).
        shots: shots per row, put in each PUB; None: the sampler's own default.
        optimization_level: transpiler level for the sampler's backend's Target, if it has one.
        **kwargs: as :class:`~qiskit_astar.backends.base.Runner`.

    """

    kind = "sampler"

    def __init__(self, sampler: Any, *, shots: int | None = None, **kwargs: Any) -> None:
        super().__init__(sampler, **kwargs)
        if shots is not None:
            shots = SETTING["shots"].check(shots, label="shots")
        self.shots = shots

    def shots_per_row(self) -> int | None:
        if self.shots is not None:
            return self.shots
        opts = object_options(self.primitive)
        default = opts.get("default_shots", opts.get("options", {}).get("default_shots"))
        return default if isinstance(default, int) else None

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        circuit = self.transpiled(template, measured=True)
        values = bind_columns(template, circuit, rows)
        pub = (circuit, values) if self.shots is None else (circuit, values, self.shots)
        result, seconds = self._run([pub])
        bits = getattr(result.data, "meas", None)
        if bits is None:
            raise BackendError(f"{self.name} returned no 'meas' register for the measured circuit.")
        est = sampled_estimate(bits, len(rows), template.num_qubits)
        self._account(rows, seconds, est.shots)
        return est


def _z_strings(num_qubits: int) -> list[SparsePauliOp]:
    """The ``2**n`` Z-strings ``Z_S``, S read as an integer (bit j: Z on qubit j)."""
    bits = (np.arange(1 << num_qubits)[:, None] >> np.arange(num_qubits)) & 1
    x = np.zeros(num_qubits, dtype=bool)
    return [SparsePauliOp(Pauli((row.astype(bool), x))) for row in bits]


class EstimatorBackend(_PrimitiveRunner):
    """A caller's ``BaseEstimatorV2``: expectation values; probabilities through Z-strings.

    ``Estimate.shots`` is the shots the estimator's result metadata reports, else ``1 /
    precision**2`` when it reports a target precision above zero, else None (exact values).
    """

    kind = "estimator"
    max_probability_qubits = ESTIMATOR_PROBABILITY_QUBITS

    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        isa = self.transpiled(template)
        values = bind_columns(template, isa, rows)
        mapped = [o.apply_layout(isa.layout) if isa.layout is not None else o for o in observables]
        result, seconds = self._run([(isa, mapped, values[:, None, :])])
        n, k = len(rows), len(observables)
        evs = np.asarray(result.data.evs, dtype=float).reshape(n, k)
        stds = getattr(result.data, "stds", None)
        stderr = None if stds is None else np.asarray(stds, dtype=float).reshape(n, k)
        meta = result.metadata or {}
        shots = meta.get("shots")
        precision = meta.get("target_precision")
        if shots is None and precision:
            shots = max(1, round(1 / float(precision) ** 2))
        if shots is None and stderr is not None and not stderr.any():
            stderr = None  # an exact estimator reports zero deviations
        self._account(rows, seconds, None if shots is None else int(shots))
        return Estimate(evs, stderr, None if shots is None else int(shots))

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        n = template.num_qubits
        if n > ESTIMATOR_PROBABILITY_QUBITS:
            raise BackendError(
                f"{self.name} gives expectation values; the probabilities of this {n}-qubit template "
                f"would take 2**{n} observables (at most 2**{ESTIMATOR_PROBABILITY_QUBITS}): pass a "
                "BaseSamplerV2 or a BackendV2 instead."
            )
        est = self._expectation_values(template, rows, _z_strings(n))
        states = np.arange(1 << n)
        parity = (np.bitwise_count(states[:, None] & states[None, :]) & 1).astype(np.int64)
        signs = 1 - 2 * parity  # (S, x)
        probs = np.clip(est.values @ signs / (1 << n), 0.0, None)
        probs /= probs.sum(axis=1, keepdims=True)
        return Estimate(probs) if est.shots is None else frequencies_estimate(probs, est.shots)
