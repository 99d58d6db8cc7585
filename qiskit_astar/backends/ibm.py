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
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError, JobsInterrupted, first_line
from .available import credentials_source
from .base import Executor, Ran, Runner
from .cache import TranspileCache
from .checkpoint import JobCheckpoints, Slot
from .compile import TargetCompiler
from .device import device_executor
from .identity import digest
from .mitigation import Mitigation
from .names import fake_device_key, runner_name
from .primitives import EstimatorExecutor, SamplerExecutor

__all__ = [
    "HOW_TO_CONFIGURE",
    "IBMJobs",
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
        reason = first_line(exc, type(exc).__name__)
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


_FAILED = ("ERROR", "CANCELLED")
"""Final states of a job on the service that give no result."""


class IBMJobs:
    """An IBM runner's jobs on the service, by the id the service gave each.

    Within a run folder (:mod:`.checkpoint`), each job is recorded the moment the service
    accepts it, with its device, shots and the digests of the ISA circuits sent; the first
    also pins the device and its calibration. A resumed run asks the service for each recorded
    job by id (``QiskitRuntimeService.job``): a finished one gives its result, a queued or
    running one is waited for, a failed or cancelled one is reported by id (and submitted
    again only with ``resubmit_failed``). A Ctrl-C while waiting leaves the job running where a
    run folder can fetch it later, and cancels it where nothing could (it would be paid for
    nothing); the message names it either way. On a fake device (the runtime's local testing
    mode) there is no service to ask: nothing is recorded.
    """

    def __init__(
        self, compiler: TargetCompiler, *, options: dict[str, Any], resubmit_failed: bool = False
    ) -> None:
        self.compiler = compiler
        self.options = options
        self.resubmit_failed = resubmit_failed

    @property
    def _service(self) -> Any:
        return getattr(self.compiler.device, "service", None)

    def label(self, job: Any) -> str:
        return f"job {job.job_id()} on {self.compiler.device.name}"

    def record(self, slot: Slot, call: int, job: Any, pubs: list[Any]) -> None:
        if self._service is None:
            return
        device = self.compiler.device.name
        slot.checkpoints.pin(device, self.compiler.fingerprint())
        slot.checkpoints.record_submission(
            slot.key,
            call,
            job_id=job.job_id(),
            device=device,
            shots=[int(p[2]) if len(p) > 2 and p[2] is not None else 0 for p in pubs],
            circuits=[digest("circuit", p[0]) for p in pubs],
            options=self.options,
        )

    def retrieve(self, record: dict[str, Any], who: str) -> Any:
        job_id, device = record["job_id"], record["device"]
        service = self._service
        if service is None:
            return None
        if device != self.compiler.device.name:
            raise BackendError(
                f"{who}: the run folder's job {job_id} ran on {device}, this run is on "
                f"{self.compiler.device.name}; resume on {device} (the folder's run.json pins it)."
            )
        try:
            job = service.job(job_id)
            status = str(job.status())
        except Exception as exc:
            raise BackendError(
                f"{who}: cannot find the run folder's job {job_id} on {device}: {type(exc).__name__}: "
                f"{first_line(exc)}"
            ) from None
        if status not in _FAILED:
            return job  # finished: its result; queued or running: waited for
        reason = _error_message(job)
        if self.resubmit_failed:
            warnings.warn(
                f"job {job_id} on {device} is {status} ({reason}); submitting it again",
                RuntimeWarning,
                stacklevel=4,
            )
            return None
        raise BackendError(
            f"{who} job {job_id} on {device} is {status} ({reason}); nothing was submitted again: "
            "pass --resubmit-failed (resubmit_failed=True) to submit it again."
        )

    def interrupted(self, job: Any, *, kept: bool) -> JobsInterrupted:
        label = self.label(job)
        if kept and self._service is not None:
            return JobsInterrupted(
                f"{label} is left running on the service: --resume fetches its result "
                f"(or cancel it: QiskitRuntimeService().job({job.job_id()!r}).cancel())."
            )
        try:
            job.cancel()
        except Exception as exc:
            return JobsInterrupted(f"{label} could not be cancelled ({type(exc).__name__}): it may run on.")
        return JobsInterrupted(f"{label} cancelled (no run folder could fetch its result later).")


def _error_message(job: Any) -> str:
    try:
        return first_line(job.error_message())
    except Exception:  # a job that cannot say
        return first_line(None)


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
        self.jobs = sampling.jobs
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
        executor = EstimatorExecutor(estimator, name=self.name, description={}, jobs=self.jobs)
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
    resubmit_failed: bool = False,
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
        resubmit_failed: on a resumed run, submit again the recorded jobs that failed or were
            cancelled (default: report them by id and stop).
        min_qubits: the least busy device has at least this many qubits.
        **common: as :class:`~qiskit_astar.backends.base.Runner`.

    A run folder (``checkpoints``) that holds submitted jobs pins its device: a resume runs
    there (never on another least busy one), with the circuits transpiled for the calibration
    of the first submission (a later calibration is said in one warning, not rerun).

    Raises:
        BackendError: no device object is given and no credentials are found, or the run
            folder's jobs ran on another device than ``device_name``.

    """
    checkpoints: JobCheckpoints | None = common.get("checkpoints")
    pinned = checkpoints.pinned() if checkpoints is not None and device is None else None
    if checkpoints is not None and pinned is not None:
        if device_name not in (None, pinned["device"]):
            raise BackendError(
                f"ibm: the run folder {checkpoints.directory} holds jobs of {pinned['device']}, not "
                f"of {device_name}: resume with --backend ibm:{pinned['device']}."
            )
        device_name = pinned["device"]
    if device is None and credentials_source() is None:
        raise BackendError(f"ibm: no IBM Quantum credentials found; {HOW_TO_CONFIGURE}.")
    name = runner_name("ibm", device_name if device is None else device.name)
    found: Any = device if device is not None else (lambda: _service_device(name, device_name, min_qubits))
    compiler = TargetCompiler(
        found,
        optimization_level=optimization_level,
        seed=seed,
        calibration=None if pinned is None else pinned["target"],
    )
    jobs = IBMJobs(
        compiler,
        options={"shots": shots, "twirling": twirling, "dd": dd, "session": session},
        resubmit_failed=resubmit_failed,
    )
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
        jobs=jobs,
    )
    executor: Executor = sampling
    if resilience_level is not None:
        executor = ResilientExecutor(sampling, mode, resilience_level)
    return Runner(
        executor, compiler, shots=shots, seed=seed, mitigation=Mitigation.parse(mitigation), **common
    )
