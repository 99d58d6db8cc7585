"""Any ``qiskit.providers.BackendV2`` as a runner: ISA circuits for its ``Target``, sampled.

The template is transpiled with the preset pass manager at ``optimization_level`` for the
backend (where the Target has error rates, the best of several seeds by estimated success),
once per template and Target *content* (the transpile cache key holds a fingerprint
of the Target's instructions, qubits, errors and durations, not only the backend's name).
Circuits run through qiskit-ibm-runtime's client-side ``Sampler`` for IBM backends and their
fakes (where twirling and dynamical decoupling apply) and through Qiskit's
``BackendSamplerV2`` for any other provider's backend (Aer, ``GenericBackendV2``, IonQ, IQM,
AQT, Braket ...). Expectation values of I/Z observables come from the same bitstrings.
"""

from __future__ import annotations

import time
from functools import partial
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.primitives import BackendSamplerV2
from qiskit.quantum_info import SparsePauliOp
from qiskit.transpiler import generate_preset_pass_manager

from ..exceptions import BackendError, InvalidValue
from .base import Estimate, Runner, bind_columns
from .config import SETTING
from .mitigation import (
    CALIBRATION_SHOTS,
    Mitigation,
    assignment_matrices,
    calibration_circuits,
    fold_two_qubit_gates,
    mitigated,
)
from .provenance import provenance, target_fingerprint
from .resources import estimated_success
from .sampling import SampledExpectations, diagonal_expectations, sampled_estimate

__all__ = ["DD_SEQUENCES", "DeviceBackend", "is_runtime_backend"]

DD_SEQUENCES = ("XX", "XpXm", "XY4")
"""Dynamical-decoupling sequences of qiskit-ibm-runtime."""

SUCCESS_SEEDS = 16
"""Transpiler seeds tried where the Target has error rates: the ISA circuit with the highest
estimated success is kept (seed, seed + 1, ...). On FakeFez, QAOA-A*'s hardware circuit of
20-17 and 30-35 at level 2: 166 two-qubit gates and success 0.534 as the best of 4 seeds, 160
and 0.547 as the best of 16 (``qiskit-astar circuits --backend fake:FakeFez --json``); once per
template and Target (cached)."""


def is_runtime_backend(device: Any) -> bool:
    """Whether ``device`` comes from qiskit-ibm-runtime (an IBM backend or one of its fakes)."""
    return type(device).__module__.startswith("qiskit_ibm_runtime")


class DeviceBackend(SampledExpectations, Runner):
    """Runs templates on a ``BackendV2`` object: ISA circuits for its Target, sampled bitstrings.

    Args:
        device: the backend (yours: it is never closed or reconfigured here).
        shots: shots per row.
        optimization_level: preset pass manager level, 0-3.
        seed: transpiler seed, and the simulator seed where the backend simulates.
        twirling, dd: gate and measurement twirling, dynamical decoupling (qiskit-ibm-runtime
            backends only: ``BackendSamplerV2`` has neither).
        mitigation: ``readout`` (M3), ``zne`` (two-qubit gate folding at scales 1, 3, 5 and
            Richardson extrapolation), ``both``, or None (:mod:`.mitigation`); its circuits
            and shots are counted in :attr:`usage` like the heuristic's.
        **kwargs: as :class:`~qiskit_astar.backends.base.Runner`.

    """

    def __init__(
        self,
        device: Any,
        *,
        shots: int = 1024,
        optimization_level: int = 2,
        seed: int | None = 0,
        twirling: bool = False,
        dd: str | None = None,
        mitigation: str | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.shots = SETTING["shots"].check(shots, label="shots")
        self.mitigation = Mitigation.parse(mitigation)
        self.optimization_level = SETTING["optimization_level"].check(
            optimization_level, label="optimization_level"
        )
        if dd is not None and dd not in DD_SEQUENCES:
            raise InvalidValue(f"dd must be one of {', '.join(DD_SEQUENCES)}, got {dd!r}.")
        self.twirling, self.dd = twirling, dd
        self.seed = seed
        self._device = device
        self._fingerprint: tuple[int, str] | None = None
        self._sampler_obj: Any = None
        if device is not None:
            self.name = f"backend:{device.name}"
            if (twirling or dd) and not is_runtime_backend(device):
                raise InvalidValue(
                    f"twirling and dd are qiskit-ibm-runtime options; {device.name} "
                    f"({type(device).__name__}) runs through BackendSamplerV2, which has neither."
                )

    @property
    def device(self) -> Any:
        """The ``BackendV2`` the circuits run on."""
        return self._device

    @property
    def target(self) -> Any:
        return self.device.target

    def target_fingerprint(self) -> str:
        """The fingerprint of the device's Target (computed once per Target object)."""
        target = self.target
        if self._fingerprint is None or self._fingerprint[0] != id(target):
            self._fingerprint = (id(target), target_fingerprint(target))
        return self._fingerprint[1]

    def _target_key(self) -> dict[str, Any]:
        dev = self.device
        return {
            "backend": dev.name,
            "class": provenance(dev)["class"],
            "target": self.target_fingerprint(),
            "level": self.optimization_level,
            "seed": self.seed,
            "seeds_tried": SUCCESS_SEEDS,
        }

    def _transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        """The preset pass manager's ISA circuit; where the Target has error rates, the one with
        the highest estimated success over :data:`SUCCESS_SEEDS` seeds (its metadata says which).
        """
        first = self.seed or 0
        best: tuple[float, int, QuantumCircuit] | None = None
        for seed in range(first, first + SUCCESS_SEEDS):
            pm = generate_preset_pass_manager(
                optimization_level=self.optimization_level, backend=self.device, seed_transpiler=seed
            )
            isa = pm.run(circuit)
            success = estimated_success(isa, self.target)
            if success is None:  # no error rates: nothing to choose by
                return isa
            if best is None or success > best[0]:
                best = (success, seed, isa)
        assert best is not None
        isa = best[2]
        isa.metadata = {**(isa.metadata or {}), "transpile_seed": best[1], "seeds_tried": SUCCESS_SEEDS}
        return isa

    def _check_width(self, template: QuantumCircuit) -> None:
        if template.num_qubits > self.device.num_qubits:
            raise BackendError(
                f"the circuit has {template.num_qubits} qubits but {self.device.name} has "
                f"{self.device.num_qubits}."
            )

    def _mode(self) -> Any:
        return self.device

    def _options(self, primitive: Any) -> Any:
        """Twirling, dynamical decoupling and the simulator seed on a runtime primitive's options."""
        opts = primitive.options
        if self.twirling:
            opts.twirling.enable_gates = True
            opts.twirling.enable_measure = True
        if self.dd:
            opts.dynamical_decoupling.enable = True
            opts.dynamical_decoupling.sequence_type = self.dd
        if self.seed is not None:
            opts.simulator.seed_simulator = self.seed
        return primitive

    def _sampler(self) -> Any:
        """The sampler for this device, made once: the runtime's client-side one for IBM
        backends and fakes, ``BackendSamplerV2`` for any other.
        """
        if self._sampler_obj is None:
            if is_runtime_backend(self.device):
                from qiskit_ibm_runtime.executor_sampler import Sampler  # the runtime: ~1 s to import

                sampler = self._options(Sampler(mode=self._mode()))
                sampler.options.default_shots = self.shots
            else:
                sampler = BackendSamplerV2(
                    backend=self.device, options={"default_shots": self.shots, "seed_simulator": self.seed}
                )
            self._sampler_obj = sampler
        return self._sampler_obj

    def _run(self, primitive: Any, pubs: list[Any]) -> Any:
        job = primitive.run(pubs)
        try:
            result = job.result()
        except Exception as exc:
            raise BackendError(f"job {job.job_id()} on {self.name} failed: {exc}") from exc
        try:
            self.usage.qpu_seconds += float(job.usage())  # the service's own count
        except Exception:  # local simulators have no usage
            pass
        return result

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        """The sampled probabilities, mitigated as :attr:`mitigation` says."""
        if self.mitigation.kind is None:
            return self._sample(template, rows, 1)
        sample, calibrate = partial(self._sample, template, rows), partial(self._readout, template)
        return mitigated(self.mitigation, sample, calibrate)

    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        """I/Z expectation values from the sampled probabilities; with ZNE, extrapolated from
        each scale's expectation values, so that their standard errors propagate.
        """
        if self.mitigation.kind is None:
            return super()._expectation_values(template, rows, observables)

        def reduce(est: Estimate) -> Estimate:
            values = diagonal_expectations(est.values, observables, est.shots)
            return Estimate(values.values, values.stderr, est.shots)

        sample, calibrate = partial(self._sample, template, rows), partial(self._readout, template)
        return mitigated(self.mitigation, sample, calibrate, reduce)

    def _isa(self, template: QuantumCircuit, scale: int) -> QuantumCircuit:
        """The measured ISA circuit, its two-qubit gates folded to noise ``scale``."""
        isa = self.transpiled(template, measured=True)
        if scale == 1:
            return isa
        return self._prepare(
            template, f"folded-{scale}", lambda: fold_two_qubit_gates(isa, scale, self.target)
        )

    def _sample(self, template: QuantumCircuit, rows: np.ndarray, scale: int) -> Estimate:
        """One sampler job of ``rows`` at noise ``scale``."""
        isa = self._isa(template, scale)
        values = bind_columns(template, isa, rows)
        t = time.perf_counter()
        bits = self._run(self._sampler(), [(isa, values)])[0].data.meas
        est = sampled_estimate(bits, len(rows), template.num_qubits)
        self._account(rows, time.perf_counter() - t, est.shots)
        return est

    def _readout(self, template: QuantumCircuit) -> list[np.ndarray]:
        """The assignment matrices of the template's measured qubits, calibrated once (one job
        of two circuits, :data:`~.mitigation.CALIBRATION_SHOTS` shots each).
        """
        return self._prepare(template, "readout", lambda: self._calibrate(template))

    def _calibrate(self, template: QuantumCircuit) -> list[np.ndarray]:
        zeros, ones = calibration_circuits(self.transpiled(template, measured=True))
        t = time.perf_counter()
        probs = self._calibration_probabilities(zeros, ones, template.num_qubits)
        u = self.usage  # one job of two circuits; no parameter rows
        u.jobs, u.pubs, u.circuits = u.jobs + 1, u.pubs + 2, u.circuits + 2
        u.shots += 2 * CALIBRATION_SHOTS
        u.run_seconds += time.perf_counter() - t
        return assignment_matrices(*probs)

    def _calibration_probabilities(
        self, zeros: QuantumCircuit, ones: QuantumCircuit, num_bits: int
    ) -> tuple[np.ndarray, np.ndarray]:
        result = self._run(
            self._sampler(), [(zeros, None, CALIBRATION_SHOTS), (ones, None, CALIBRATION_SHOTS)]
        )
        out = []
        for pub in result:
            est = sampled_estimate(pub.data.meas, 1, num_bits)
            out.append(est.values[0])
        return out[0], out[1]

    def describe(self) -> dict[str, Any]:
        dev = self.device
        mitigation: dict[str, Any] = {
            k: v for k, v in {"twirling": self.twirling, "dd": self.dd}.items() if v
        }
        if self.mitigation.kind is not None:
            mitigation["estimates"] = self.mitigation.to_dict()
        return {
            **super().describe(),
            "device": dev.name,
            "num_qubits": dev.num_qubits,
            "seed": self.seed,
            "optimization_level": self.optimization_level,
            "provider": provenance(dev),
            "target": self.target_fingerprint(),
            "sampler": "qiskit-ibm-runtime Sampler" if is_runtime_backend(dev) else "BackendSamplerV2",
            "mitigation": mitigation,
            "mitigation_applied": bool(mitigation),
        }
