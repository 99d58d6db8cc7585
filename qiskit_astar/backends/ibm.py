"""IBM devices: ``fake:NAME`` (qiskit-ibm-runtime's fake devices) and ``ibm[:NAME]`` (IBM Quantum).

Both are device runners (:mod:`.device`): ISA circuits for the device's Target, sampled, with
the runner's mitigation around the sampler. A fake device is simulated locally with its noise
model (the compacted simulation, or the runtime's local testing mode with twirling or dynamical
decoupling). ``ibm`` runs on IBM Quantum in Batch mode (or one Session), opened when the first
job is submitted and closed with the runner; expectation values come from the same bitstrings
and the same mitigation as on a fake device, unless ``resilience_level`` asks for IBM's own
Estimator (:class:`ResilientExecutor`). It needs credentials: ``QISKIT_IBM_TOKEN`` in the
environment or a saved account. They are checked offline, and the token is never printed,
logged, cached or stored in results.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError
from .available import credentials_source
from .base import Executor, Ran, Runner
from .cache import TranspileCache
from .compile import TargetCompiler
from .device import device_executor
from .mitigation import Mitigation
from .names import fake_device_key, runner_name
from .primitives import EstimatorExecutor, SamplerExecutor

__all__ = [
    "HOW_TO_CONFIGURE",
    "ResilientExecutor",
    "fake_device",
    "fake_device_names",
    "ibm_runner",
]

HOW_TO_CONFIGURE = (
    "set QISKIT_IBM_TOKEN (and QISKIT_IBM_INSTANCE) in the environment, or save an account once "
    "with QiskitRuntimeService.save_account(token=..., instance=..., set_as_default=True)"
)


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


def fake_device(name: str) -> Any:
    """A fake device by class name (``FakeFez``), backend name (``fake_fez``) or city (``fez``)."""
    from qiskit_ibm_runtime import fake_provider

    names = fake_device_names()
    for cls_name in names:
        if fake_device_key(cls_name) == fake_device_key(name):
            return getattr(fake_provider, cls_name)()
    raise BackendError(
        f"unknown fake device {name!r}; choose one of {', '.join(n for n in names if 'V2' not in n)}."
    )


def _service_device(name: str, device_name: str | None, min_qubits: int) -> Any:
    """The IBM device ``device_name`` (None: the least busy operational one with at least
    ``min_qubits`` qubits), looked up on the service with the saved or environment credentials.
    """
    from qiskit_ibm_runtime import QiskitRuntimeService

    try:
        # The token is read by the runtime itself from the environment or the account file;
        # it never passes through this package's variables or messages.
        kwargs: dict[str, Any] = {}
        if os.environ.get("QISKIT_IBM_TOKEN"):
            kwargs["token"] = os.environ["QISKIT_IBM_TOKEN"]
            if os.environ.get("QISKIT_IBM_INSTANCE"):
                kwargs["instance"] = os.environ["QISKIT_IBM_INSTANCE"]
        service = QiskitRuntimeService(**kwargs)
        if device_name is None:
            return service.least_busy(operational=True, simulator=False, min_num_qubits=min_qubits)
        return service.backend(device_name)
    except Exception as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        token = os.environ.get("QISKIT_IBM_TOKEN")
        if token:
            reason = reason.replace(token, "***")  # the service's reason, never the token
        raise BackendError(
            f"{name}: cannot reach IBM Quantum ({type(exc).__name__}: {reason}); check the account "
            "and the network."
        ) from None


class _Mode:
    """The Batch (or Session) an IBM runner's jobs run in: opened with the first job, closed
    with the runner, never the device itself.
    """

    def __init__(self, device: Callable[[], Any], session: bool) -> None:
        self._device = device
        self.session = session
        self._opened: Any = None

    def __call__(self) -> Any:
        if self._opened is None:
            from qiskit_ibm_runtime import Batch, Session

            self._opened = (Session if self.session else Batch)(backend=self._device())
        return self._opened

    def close(self) -> None:
        if self._opened is not None:
            self._opened.close()
            self._opened = None


class ResilientExecutor:
    """IBM's own mitigation of expectation values: the runtime's ``Estimator`` at a resilience
    level (its TREX, ZNE or PEC), on the unmeasured ISA circuit; probabilities and calibrations
    still come from the sampler.
    """

    measured = True
    runs_circuits = True
    max_probability_qubits: int | None = None

    def __init__(self, sampling: SamplerExecutor, mode: Callable[[], Any], resilience_level: int) -> None:
        self.sampling = sampling
        self.name = sampling.name
        self._mode = mode
        self.resilience_level = resilience_level

    def probabilities(self, *args: Any, **kwargs: Any) -> Ran:
        return self.sampling.probabilities(*args, **kwargs)

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        return self.sampling.sample_circuits(circuits, shots=shots, seed=seed)

    def expectation_values(
        self, circuit: QuantumCircuit, values: np.ndarray, observables: list[SparsePauliOp],
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        from qiskit_ibm_runtime.executor_estimator import Estimator  # the runtime: ~1 s to import

        unmeasured = TranspileCache.derived(
            circuit, "unmeasured", lambda: circuit.remove_final_measurements(inplace=False)
        )
        estimator = Estimator(mode=self._mode())
        estimator.options.resilience_level = self.resilience_level
        if shots is not None:
            estimator.options.default_shots = shots
        executor = EstimatorExecutor(estimator, name=self.name, description={})
        return executor.expectation_values(unmeasured, values, observables, shots=shots, seed=seed)

    def shots_per_row(self, shots: int | None) -> int | None:
        return self.sampling.shots_per_row(shots)

    def describe(self) -> dict[str, Any]:
        out = self.sampling.describe()
        out["mitigation"] = {**out.get("mitigation", {}), "resilience_level": self.resilience_level}
        return out

    def close(self) -> None:
        self.sampling.close()


def ibm_runner(
    device_name: str | None = None,
    *,
    device: Any = None,
    shots: int,
    seed: int | None = 0,
    optimization_level: int = 2,
    twirling: bool = False,
    dd: str | None = None,
    mitigation: str | Mitigation | None = None,
    session: bool = False,
    resilience_level: int | None = None,
    min_qubits: int = 8,
    **common: Any,
) -> Runner:
    """The runner of an IBM device in Batch mode (or one Session): ``device_name`` (None: the
    least busy one with ``min_qubits`` qubits), looked up when the first circuit needs it, or a
    ``device`` object (a fake device runs the same code path through the runtime's local
    testing mode, which is how the tests exercise it offline).

    Args:
        device_name: the device on the service (None: the least busy one).
        device: a ``BackendV2`` instead (an IBM backend object, or a fake device).
        shots: shots per row.
        seed: the transpiler's seed (and a fake device's simulation seeds).
        optimization_level: the transpiler's, 0-3.
        twirling: gate and measurement twirling.
        dd: a dynamical decoupling sequence.
        mitigation: readout, zne, both or None (:mod:`.mitigation`), around the sampler.
        session: one Session instead of a Batch.
        resilience_level: IBM's own Estimator for expectation values, at this level (instead of
            ``mitigation``).
        min_qubits: the least busy device has at least this many qubits.
        **common: as :class:`~qiskit_astar.backends.base.Runner`.

    Raises:
        BackendError: no device object is given and no credentials are found.

    """
    if device is None and credentials_source() is None:
        raise BackendError(f"ibm: no IBM Quantum credentials found; {HOW_TO_CONFIGURE}.")
    name = runner_name("ibm", device_name if device is None else device.name)
    found: Any = device if device is not None else (lambda: _service_device(name, device_name, min_qubits))
    compiler = TargetCompiler(found, optimization_level=optimization_level, seed=seed)
    mode = _Mode(lambda: compiler.device, session)
    sampling = device_executor(
        compiler,
        name=name,
        kind="ibm",
        shots=shots,
        twirling=twirling,
        dd=dd,
        mode=mode,
        close=mode.close,
        described={"mode": "session" if session else "batch"},
    )
    executor: Executor = sampling
    if resilience_level is not None:
        executor = ResilientExecutor(sampling, mode, resilience_level)
    return Runner(
        executor, compiler, shots=shots, seed=seed, mitigation=Mitigation.parse(mitigation), **common
    )
