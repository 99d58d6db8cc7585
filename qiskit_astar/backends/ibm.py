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

from ..exceptions import BackendError, InvalidValue
from .base import Estimate, bind_columns
from .compact import Compacted, compact
from .config import SETTING
from .device import DD_SEQUENCES, DeviceBackend
from .mitigation import CALIBRATION_SHOTS
from .sampling import counts_estimate

__all__ = [
    "DD_SEQUENCES",
    "FakeDeviceBackend",
    "IBMBackend",
    "credentials_source",
    "fake_device",
    "fake_device_names",
]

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


class FakeDeviceBackend(DeviceBackend):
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
        noise_scale: float = 1.0,
        **kwargs: Any,
    ) -> None:
        if noise_scale != 1 and (twirling or dd):
            raise InvalidValue(
                "noise_scale scales the noise model of the compacted simulation, and twirling and dd "
                "run through the runtime's local testing mode, whose noise model is the device's own."
            )
        if resilience_level is not None:
            raise InvalidValue(
                "resilience_level is an Estimator option, and fake:NAME estimates from sampler "
                "bitstrings (the client-side Estimator simulates every qubit of the device); use "
                "twirling / dd here, or ibm[:NAME] for resilience."
            )
        super().__init__(
            fake_device(device) if isinstance(device, str) else device,
            shots=shots,
            optimization_level=optimization_level,
            seed=seed,
            twirling=twirling,
            dd=dd,
            **kwargs,
        )
        self.name = f"fake:{type(self.device).__name__}"
        self.noise_scale = SETTING["noise_scale"].check(noise_scale, label="noise_scale")

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "noise_scale": self.noise_scale}

    def _sample(self, template: QuantumCircuit, rows: np.ndarray, scale: int) -> Estimate:
        """Without twirling or DD: the ISA circuit (folded to noise ``scale``) compacted onto its
        active qubits with the device's noise restricted to them (:mod:`.compact`), one Aer run
        for all rows; the same distribution as local testing mode. With them: the runtime's.
        """
        compacted = self._compacted(template, scale)
        if compacted is None:
            return super()._sample(template, rows, scale)
        values = bind_columns(template, compacted.circuit, rows)
        t = time.perf_counter()
        counts = self._simulate(compacted, values, int(self.shots or 0))
        self._account(rows, time.perf_counter() - t, self.shots)
        return counts_estimate(counts, template.num_qubits, int(self.shots or 0))

    def _compacted(self, template: QuantumCircuit, scale: int) -> Compacted | None:
        """The compacted form of the (folded) ISA circuit; None on the runtime's path (twirling,
        DD, or delays in the circuit: relaxation during them is the runtime's to add).
        """
        if self.twirling or self.dd:
            return None
        isa = self._isa(template, scale)
        return self._prepare(
            template, f"compacted-{scale}", lambda: compact(isa, self.target, self.name, self.noise_scale)
        )

    def _simulate(self, compacted: Compacted, values: np.ndarray, shots: int) -> list[dict[str, int]]:
        try:
            return compacted.counts(values, shots=shots, seed=self.seed)
        except Exception as exc:
            raise BackendError(f"{self.name}: the noisy simulation failed: {exc}") from exc

    def _calibration_probabilities(
        self, zeros: QuantumCircuit, ones: QuantumCircuit, num_bits: int
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.twirling or self.dd:
            return super()._calibration_probabilities(zeros, ones, num_bits)
        out = []
        for circ in (zeros, ones):
            compacted = compact(circ, self.target, self.name, self.noise_scale)
            assert compacted is not None  # measurements and X gates only: no delays
            counts = self._simulate(compacted, np.empty((1, 0)), CALIBRATION_SHOTS)
            out.append(counts_estimate(counts, num_bits, CALIBRATION_SHOTS).values[0])
        return out[0], out[1]


class IBMBackend(DeviceBackend):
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
            device,
            shots=shots,
            optimization_level=optimization_level,
            seed=seed,
            twirling=twirling,
            dd=dd,
            **kwargs,
        )
        if resilience_level not in (None, 0, 1, 2):
            raise InvalidValue(f"resilience_level must be 0, 1 or 2, got {resilience_level!r}.")
        if device is None and credentials_source() is None:
            raise BackendError(f"ibm: no IBM Quantum credentials found; {HOW_TO_CONFIGURE}.")
        self.device_name = device_name
        self.resilience_level = resilience_level
        self.session = session
        self.min_qubits = min_qubits
        self._batch: Any = None
        if device is not None:
            device_name = device.name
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

    def close(self) -> None:
        """Close the Batch or Session this runner opened, if any (never the device itself)."""
        if self._batch is not None:
            self._batch.close()
            self._batch = None
            self._sampler_obj = None

    def describe(self) -> dict[str, Any]:
        """The device the jobs run on (resolved: never "least busy"), its Target's fingerprint
        and the mitigation requested.
        """
        mitigation = {"resilience_level": self.resilience_level, "twirling": self.twirling, "dd": self.dd}
        return {
            **super().describe(),
            "mitigation": {k: v for k, v in mitigation.items() if v not in (None, False)},
            "mitigation_applied": any(v not in (None, False, 0) for v in mitigation.values()),
            "mode": "session" if self.session else "batch",
        }
