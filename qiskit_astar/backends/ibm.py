"""IBM targets: ``fake:NAME`` (qiskit-ibm-runtime local testing mode) and ``ibm[:NAME]``.

Both transpile the template to the device's ISA once (``generate_preset_pass_manager``),
map observables with ``apply_layout``, and run through qiskit-ibm-runtime's client-side
primitives (``executor_sampler.Sampler``, ``executor_estimator.Estimator``, since 0.50; the
older ``SamplerV2`` / ``EstimatorV2`` are deprecated). Shot counts are read from the returned
bits: with twirling the service returns randomizations x shots per randomization. A fake
device runs locally on Aer with the device's noise model (keep sizes small); twirling and
dynamical decoupling apply there as on hardware. ``ibm`` runs on IBM Quantum in Batch mode
(or a Session) and needs credentials: ``QISKIT_IBM_TOKEN`` in the environment or a saved
account. They are checked offline and the
token is never printed, logged, cached or stored in results.
"""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp
from qiskit.transpiler import generate_preset_pass_manager

from .._validate import check_int
from ..exceptions import BackendError
from .base import Backend, Estimate, bind_columns
from .sampling import MAX_SHOTS, SampledExpectations, sampled_estimate

__all__ = [
    "DD_SEQUENCES",
    "FakeDeviceBackend",
    "IBMBackend",
    "credentials_source",
    "fake_device",
    "fake_device_names",
]

DD_SEQUENCES = ("XX", "XpXm", "XY4")
"""Dynamical-decoupling sequences of qiskit-ibm-runtime."""

HOW_TO_CONFIGURE = (
    "set QISKIT_IBM_TOKEN (and QISKIT_IBM_INSTANCE) in the environment, or save an account once "
    "with QiskitRuntimeService.save_account(token=..., instance=..., set_as_default=True)"
)


def credentials_source() -> str | None:
    """Where IBM Quantum credentials would come from, without reading them out or calling the
    network; ``None`` when there are none.
    """
    if os.environ.get("QISKIT_IBM_TOKEN"):
        return "environment variable QISKIT_IBM_TOKEN"
    try:
        from qiskit_ibm_runtime import QiskitRuntimeService

        accounts = QiskitRuntimeService.saved_accounts()
    except Exception:  # an unreadable account file means no usable account
        return None
    if accounts:
        return f"saved account {', '.join(sorted(accounts))}"
    return None


def fake_device_names() -> list[str]:
    """Class names of the qiskit-ibm-runtime fake devices (BackendV2)."""
    from qiskit.providers import BackendV2
    from qiskit_ibm_runtime import fake_provider

    names = []
    for name in dir(fake_provider):
        obj = getattr(fake_provider, name)
        if name.startswith("Fake") and isinstance(obj, type) and issubclass(obj, BackendV2):
            names.append(name)
    return sorted(names)


def _norm(name: str) -> str:
    n = name.lower().replace("_", "").replace("-", "")
    n = n.removeprefix("fake")
    return n.removesuffix("v2")


def fake_device(name: str) -> Any:
    """A fake device by class name (``FakeFez``), backend name (``fake_fez``) or city (``fez``)."""
    from qiskit_ibm_runtime import fake_provider

    names = fake_device_names()
    for cls_name in names:
        if _norm(cls_name) == _norm(name):
            return getattr(fake_provider, cls_name)()
    raise BackendError(
        f"unknown fake device {name!r}; choose one of {', '.join(n for n in names if 'V2' not in n)}."
    )


class _RuntimeBackend(Backend):
    """ISA transpilation and runtime primitives on a ``BackendV2`` device."""

    def __init__(
        self,
        *,
        shots: int,
        optimization_level: int,
        seed: int | None,
        twirling: bool = False,
        dd: str | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.shots = check_int(shots, "shots", low=1, high=MAX_SHOTS)
        self.optimization_level = check_int(optimization_level, "optimization_level", low=0, high=3)
        if dd is not None and dd not in DD_SEQUENCES:
            raise ValueError(f"dd must be one of {', '.join(DD_SEQUENCES)}, got {dd!r}.")
        self.twirling, self.dd = twirling, dd
        self.seed = seed

    @property
    def device(self) -> Any:
        """The ``BackendV2`` the circuits run on."""
        raise BackendError("no device")  # pragma: no cover - overridden

    def _target_key(self) -> dict[str, Any]:
        dev = self.device
        props = dev.properties() if hasattr(dev, "properties") else None
        return {
            "backend": dev.name,
            "version": str(getattr(dev, "backend_version", "")),
            "num_qubits": dev.num_qubits,
            "calibration": str(getattr(props, "last_update_date", "")) if props else "",
            "level": self.optimization_level,
            "seed": self.seed,
        }

    def _transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        pm = generate_preset_pass_manager(
            optimization_level=self.optimization_level,
            backend=self.device,
            seed_transpiler=self.seed,
        )
        return pm.run(circuit)

    def _check_width(self, template: QuantumCircuit) -> None:
        if template.num_qubits > self.device.num_qubits:
            raise BackendError(
                f"the circuit has {template.num_qubits} qubits but {self.device.name} has "
                f"{self.device.num_qubits}."
            )

    def _mode(self) -> Any:
        return self.device

    def _options(self, primitive: Any) -> Any:
        """Twirling, dynamical decoupling and the simulator seed on a primitive's options."""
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
        from qiskit_ibm_runtime.executor_sampler import Sampler

        sampler = self._options(Sampler(mode=self._mode()))
        sampler.options.default_shots = self.shots
        return sampler

    def _run(self, primitive: Any, pubs: list[Any]) -> Any:
        job = primitive.run(pubs)
        try:
            result = job.result()
        except Exception as exc:
            raise BackendError(f"job {job.job_id()} on {self.name} failed: {exc}") from exc
        try:
            self.usage.qpu_seconds += float(job.usage())  # the service's own count
        except Exception:  # local testing mode has no usage
            pass
        return result

    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        isa = self.transpiled(template, measured=True)
        values = bind_columns(template, isa, rows)
        t = time.perf_counter()
        bits = self._run(self._sampler(), [(isa, values)])[0].data.meas
        est = sampled_estimate(bits, len(rows), template.num_qubits)
        self._account(rows, time.perf_counter() - t, est.shots)
        return est


class FakeDeviceBackend(SampledExpectations, _RuntimeBackend):
    """A qiskit-ibm-runtime fake device through local testing mode (Aer with its noise model).

    Expectation values are estimated from the sampler's bitstrings (I/Z observables), since the
    local Estimator with a device noise model takes minutes for a hundred rows.
    """

    def __init__(
        self,
        device: str | Any,
        *,
        shots: int = 1024,
        optimization_level: int = 2,
        seed: int | None = 0,
        twirling: bool = False,
        dd: str | None = None,
        resilience_level: int | None = None,
        **kwargs: Any,
    ) -> None:
        if resilience_level is not None:
            raise ValueError(
                "--resilience-level is an Estimator option, and fake:NAME estimates from sampler "
                "bitstrings (the client-side Estimator simulates every qubit of the device); use "
                "--twirling / --dd here, or ibm[:NAME] for resilience."
            )
        super().__init__(
            shots=shots, optimization_level=optimization_level, seed=seed, twirling=twirling, dd=dd, **kwargs
        )
        self._device = fake_device(device) if isinstance(device, str) else device
        self.name = f"fake:{type(self._device).__name__}"

    @property
    def device(self) -> Any:
        return self._device

    def describe(self) -> dict[str, Any]:
        return {
            **super().describe(),
            "device": self._device.name,
            "num_qubits": self._device.num_qubits,
            "optimization_level": self.optimization_level,
            "mitigation": {k: v for k, v in {"twirling": self.twirling, "dd": self.dd}.items() if v},
            "mitigation_applied": bool(self.twirling or self.dd),
        }


class IBMBackend(_RuntimeBackend):
    """IBM Quantum hardware through qiskit-ibm-runtime, in Batch mode (or one Session).

    ``device_name=None`` picks the least busy operational device with enough qubits.
    ``device=`` takes a ``BackendV2`` directly (a fake device runs the same code path through
    the runtime's local testing mode, which is how the tests exercise it offline).
    """

    def __init__(
        self,
        device_name: str | None = None,
        *,
        shots: int = 1024,
        optimization_level: int = 2,
        seed: int | None = 0,
        resilience_level: int | None = None,
        twirling: bool = False,
        dd: str | None = None,
        session: bool = False,
        device: Any = None,
        min_qubits: int = 8,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            shots=shots, optimization_level=optimization_level, seed=seed, twirling=twirling, dd=dd, **kwargs
        )
        if resilience_level not in (None, 0, 1, 2):
            raise ValueError(f"resilience_level must be 0, 1 or 2, got {resilience_level!r}.")
        if device is None and credentials_source() is None:
            raise BackendError(f"ibm: no IBM Quantum credentials found; {HOW_TO_CONFIGURE}.")
        self.device_name = device_name
        self.resilience_level = resilience_level
        self.session = session
        self.min_qubits = min_qubits
        self._device = device
        self._batch: Any = None
        self.name = "ibm" if device_name is None else f"ibm:{device_name}"

    @property
    def device(self) -> Any:
        if self._device is None:
            from qiskit_ibm_runtime import QiskitRuntimeService

            try:
                # The token is read by the runtime itself from the environment or the account
                # file; it never passes through this package's variables or messages.
                kwargs: dict[str, Any] = {}
                if os.environ.get("QISKIT_IBM_TOKEN"):
                    kwargs["token"] = os.environ["QISKIT_IBM_TOKEN"]
                    if os.environ.get("QISKIT_IBM_INSTANCE"):
                        kwargs["instance"] = os.environ["QISKIT_IBM_INSTANCE"]
                service = QiskitRuntimeService(**kwargs)
                if self.device_name is None:
                    self._device = service.least_busy(
                        operational=True, simulator=False, min_num_qubits=self.min_qubits
                    )
                else:
                    self._device = service.backend(self.device_name)
            except Exception as exc:
                reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
                token = os.environ.get("QISKIT_IBM_TOKEN")
                if token:
                    reason = reason.replace(token, "***")  # the service's reason, never the token
                raise BackendError(
                    f"{self.name}: cannot reach IBM Quantum ({type(exc).__name__}: {reason}); check "
                    "the account and the network."
                ) from None
        return self._device

    def _mode(self) -> Any:
        if self._batch is None:
            from qiskit_ibm_runtime import Batch, Session

            self._batch = (Session if self.session else Batch)(backend=self.device)
        return self._batch

    def close(self) -> None:
        """Close the Batch or Session, if one was opened."""
        if self._batch is not None:
            self._batch.close()
            self._batch = None

    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        from qiskit_ibm_runtime.executor_estimator import Estimator

        isa = self.transpiled(template)
        values = bind_columns(template, isa, rows)
        mapped = [obs.apply_layout(isa.layout) for obs in observables]
        estimator = self._options(Estimator(mode=self._mode()))
        estimator.options.default_shots = self.shots
        if self.resilience_level is not None:
            estimator.options.resilience_level = self.resilience_level
        t = time.perf_counter()
        data = self._run(estimator, [(isa, mapped, values[:, None, :])])[0].data
        self._account(rows, time.perf_counter() - t, self.shots)
        n, k = len(rows), len(observables)
        return Estimate(np.asarray(data.evs).reshape(n, k), np.asarray(data.stds).reshape(n, k), self.shots)

    def describe(self) -> dict[str, Any]:
        return {
            **super().describe(),
            "device": self.device_name or "least busy",
            "optimization_level": self.optimization_level,
            "mitigation": {
                "resilience_level": self.resilience_level,
                "twirling": self.twirling,
                "dd": self.dd,
            },
            "mode": "session" if self.session else "batch",
        }
