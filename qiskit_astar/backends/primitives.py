"""Executors over Qiskit primitives: any ``BaseSamplerV2`` or ``BaseEstimatorV2``.

One sampler path serves every sampling runner (Aer's ``SamplerV2`` for ``aer-shots``, the
fast noisy sampler of a fake device, qiskit-ibm-runtime's ``Sampler`` on a device or in local
testing mode, ``BackendSamplerV2`` for any other provider's backend, a caller's own sampler);
one estimator path every estimating one. What a primitive returns is checked (shape, finite
values, the number of results) before anything uses it; a failure names the primitive.

A primitive the caller passed in is the caller's: it is never closed, and its options are read
(and reported, with the mitigation they switch on) but never changed. A sampler a runner makes
for itself is made for each job with that job's own seed (:class:`SamplerExecutor`'s ``make``),
so that the samples of one estimate (ZNE's scales, a calibration) and of one run's jobs are
independent.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from qiskit import QuantumCircuit
from qiskit.primitives import BaseSamplerV2
from qiskit.providers import BackendV2
from qiskit.quantum_info import Pauli, SparsePauliOp

from ..exceptions import BackendError, InvalidValue, JobsInterrupted, first_line
from .base import Ran, Runner, checked
from .checkpoint import Slot, current_slot
from .compile import AerCompiler, TargetCompiler
from .estimate import Estimate
from .mitigation import Mitigation
from .names import kind_of
from .provenance import describable, mitigation_of, object_options, provenance
from .runtime import twirled_shots
from .sampling import frequencies_estimate, sampled_estimate

__all__ = [
    "ESTIMATOR_PROBABILITY_QUBITS",
    "EstimatorExecutor",
    "SamplerExecutor",
    "ServiceJobs",
    "primitive_backend",
    "primitive_description",
    "primitive_runner",
    "qpu_seconds",
]

ESTIMATOR_PROBABILITY_QUBITS = 8
"""Widest template whose probabilities an estimator gives (through 2**8 = 256 observables)."""

_FINEST_PRECISION = 1e-6
"""A target precision below this is an exact estimator's (StatevectorEstimator's 0.0)."""


def primitive_backend(primitive: Any) -> Any:
    """The ``BackendV2`` a primitive runs on (``backend`` attribute or method), or None."""
    found = getattr(primitive, "backend", None)
    if callable(found) and not isinstance(found, BackendV2):
        try:
            found = found()
        except Exception:  # a method that needs arguments or a service: no backend known
            found = None
    return found if isinstance(found, BackendV2) else None


def primitive_description(primitive: Any) -> dict[str, Any]:
    """A caller's primitive by content: class and version, options, the mitigation they switch
    on, and whether that is all its results depend on.
    """
    options = object_options(primitive)
    return {
        "primitive": provenance(primitive),
        "options": options,
        "mitigation": mitigation_of(options),
        "describable": describable(primitive),
    }


class ServiceJobs(Protocol):
    """How an executor's jobs on a service are recorded and found again (:mod:`.ibm`)."""

    def record(self, slot: Slot, call: int, job: Any, pubs: list[Any]) -> None:
        """Write down the job the service just accepted, before waiting for it."""
        ...

    def retrieve(self, record: dict[str, Any], who: str) -> Any:
        """The recorded job, from the service (None: submit it again)."""
        ...

    def label(self, job: Any) -> str:
        """``job ID on DEVICE``."""
        ...

    def interrupted(self, job: Any, *, kept: bool) -> JobsInterrupted:
        """What a Ctrl-C while waiting for ``job`` does to it, said by id."""
        ...


def _run(
    primitive: Any, pubs: list[Any], who: str, jobs: ServiceJobs | None = None
) -> tuple[Any, float, float | None, bool]:
    """One job of ``pubs``: its results (one per PUB, checked), seconds, QPU seconds (None:
    pending) and whether an earlier run's job was found again instead of submitting one.

    On a service (``jobs``), within a run folder's checkpoint, a job an earlier run recorded is
    asked for by id; a new one is recorded the moment the service accepts it.
    """
    t = time.perf_counter()
    slot = current_slot() if jobs is not None else None
    call = slot.next_call() if slot is not None else 0
    record = slot.checkpoints.submission(slot.key, call) if slot is not None else None
    job = jobs.retrieve(record, who) if jobs is not None and record is not None else None
    retrieved = job is not None
    if job is None:
        try:
            job = primitive.run(pubs)
        except Exception as exc:
            raise BackendError(f"{who}: the job was not accepted: {type(exc).__name__}: {exc}") from exc
        if jobs is not None and slot is not None:
            jobs.record(slot, call, job, pubs)
    label = f"{who} {jobs.label(job)}" if jobs is not None else who
    try:
        result = job.result()
    except KeyboardInterrupt:
        if jobs is None:
            raise
        raise jobs.interrupted(job, kept=slot is not None) from None
    except Exception as exc:
        failed = label if jobs is not None else f"{who} job"
        raise BackendError(f"{failed} failed: {type(exc).__name__}: {first_line(exc)}") from exc
    seconds = time.perf_counter() - t
    try:
        results = list(result)
    except TypeError:
        raise BackendError(f"{label} returned {type(result).__name__}, not a PrimitiveResult.") from None
    if len(results) != len(pubs):
        raise BackendError(f"{label} returned {len(results)} results for {len(pubs)} PUBs.")
    return results, seconds, qpu_seconds(job), retrieved


def qpu_seconds(job: Any) -> float | None:
    """The quantum seconds a service's job reports in its metrics (0 for a local job, which
    has none; None while the service reports them as pending, where ``job.usage()`` says 0).
    """
    metrics = getattr(job, "metrics", None)
    if not callable(metrics):
        return 0.0
    try:
        usage = metrics().get("usage", {})
    except Exception:  # the service cannot say yet: not counted, never counted as 0
        return None
    if (
        not usage
        or usage.get("status", "pending") == "pending"
        or usage.get("qpu_charge_time_seconds") is None
    ):
        return None
    return float(usage["qpu_charge_time_seconds"])


def _bits(pub_result: Any, who: str) -> Any:
    bits = getattr(pub_result.data, "meas", None)
    if bits is None:
        raise BackendError(f"{who} returned no 'meas' register for the measured circuit.")
    return bits


class SamplerExecutor:
    """Probabilities (and, through the runner, I/Z expectation values) from a sampler's
    bitstrings.

    Args:
        sampler: a caller's sampler: every job runs on it, with its own seeding.
        name: how the runner is named.
        make: instead of ``sampler``, for samplers the runner makes itself: ``make(seed)`` gives
            the sampler to run one job with that seed (None: unseeded).
        description: what describes it (default: :func:`primitive_description` of ``sampler``).
        close: what to call when the runner closes (an IBM Batch it opened).
        jobs: how its jobs on a service are recorded by id and found again (IBM runners).
        twirled: the runtime's sampler twirls: each PUB takes the shots its randomizations
            round up to (qiskit-ibm-runtime's own rule: 100 asked, 2 x 64 = 128 taken).

    """

    measured = True
    runs_circuits = True
    max_probability_qubits: int | None = None

    def __init__(
        self,
        sampler: Any = None,
        *,
        name: str,
        make: Callable[[int | None], Any] | None = None,
        description: dict[str, Any] | None = None,
        close: Callable[[], None] | None = None,
        jobs: ServiceJobs | None = None,
        twirled: bool = False,
    ) -> None:
        if (sampler is None) == (make is None):
            raise BackendError("internal: a sampler executor takes a sampler or a way to make one")
        self.sampler = sampler
        self.name = name
        self._make = make
        self._description = description
        self._close = close
        self.jobs = jobs
        self.twirled = twirled

    def _for(self, seed: int | None) -> Any:
        return self.sampler if self._make is None else self._make(seed)

    def probabilities(
        self, template: QuantumCircuit, rows: np.ndarray, circuit: QuantumCircuit, values: np.ndarray,
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        pub = (circuit, values) if shots is None else (circuit, values, shots)
        (result,), seconds, qpu, retrieved = _run(self._for(seed), [pub], self.name, self.jobs)
        est = sampled_estimate(_bits(result, self.name), len(rows), template.num_qubits)
        checked(est, (len(rows), 1 << template.num_qubits), self.name, probabilities=True)
        return Ran(est, seconds, circuits=len(rows), qpu_seconds=qpu, retrieved=retrieved)

    def expectation_values(self, *args: Any, **kwargs: Any) -> None:
        """None: the runner derives I/Z expectation values from the probabilities."""
        return None

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        results, seconds, qpu, retrieved = _run(
            self._for(seed), [(c, None, shots) for c in circuits], self.name, self.jobs
        )
        n = circuits[0].num_clbits
        rows = [sampled_estimate(_bits(r, self.name), 1, n).values[0] for r in results]
        return Ran(
            frequencies_estimate(np.array(rows), shots),
            seconds,
            circuits=len(circuits),
            pubs=len(circuits),
            qpu_seconds=qpu,
            retrieved=retrieved,
        )

    def shots_per_row(self, shots: int | None) -> int | None:
        if shots is not None and self.twirled:
            randomizations, each = twirled_shots(shots)
            return randomizations * each
        if shots is not None or self.sampler is None:
            return shots
        opts = object_options(self.sampler)
        default = opts.get("default_shots", opts.get("options", {}).get("default_shots"))
        return default if isinstance(default, int) else None

    def describe(self) -> dict[str, Any]:
        return (
            dict(self._description) if self._description is not None else primitive_description(self.sampler)
        )

    def close(self) -> None:
        if self._close is not None:
            self._close()


def _z_strings(num_qubits: int) -> list[SparsePauliOp]:
    """The ``2**n`` Z-strings ``Z_S``, S read as an integer (bit j: Z on qubit j)."""
    bits = (np.arange(1 << num_qubits)[:, None] >> np.arange(num_qubits)) & 1
    x = np.zeros(num_qubits, dtype=bool)
    return [SparsePauliOp(Pauli((row.astype(bool), x))) for row in bits]


class EstimatorExecutor:
    """Expectation values from an estimator; probabilities through Z-strings.

    ``Estimate.shots`` is what the estimator's result metadata reports, else ``1 / precision**2``
    for a target precision of at least :data:`_FINEST_PRECISION`, else None (exact values).
    Values past what their observables allow are kept: an estimator that adds Gaussian noise of
    its precision (``StatevectorEstimator``) returns them, and they are unbiased.
    """

    measured = False
    runs_circuits = True
    max_probability_qubits = ESTIMATOR_PROBABILITY_QUBITS

    def __init__(
        self, estimator: Any, *, name: str, description: dict[str, Any] | None = None,
        jobs: ServiceJobs | None = None,
    ) -> None:  # fmt: skip
        self.estimator = estimator
        self.name = name
        self._description = description
        self.jobs = jobs

    def expectation_values(
        self, circuit: QuantumCircuit, values: np.ndarray, observables: list[SparsePauliOp],
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        mapped = [o.apply_layout(circuit.layout) if circuit.layout is not None else o for o in observables]
        (result,), seconds, qpu, retrieved = _run(
            self.estimator, [(circuit, mapped, values[:, None, :])], self.name, self.jobs
        )
        n, k = len(values), len(observables)
        evs = np.asarray(result.data.evs, dtype=float)
        if evs.size != n * k:
            raise BackendError(f"{self.name} returned {evs.shape} values for {n} rows x {k} observables.")
        evs = evs.reshape(n, k)
        stds = getattr(result.data, "stds", None)
        stderr = None if stds is None else np.asarray(stds, dtype=float).reshape(n, k)
        meta = result.metadata or {}
        got = meta.get("shots", shots)  # the shots asked for, where the result does not say
        precision = meta.get("target_precision")
        if got is None and isinstance(precision, int | float) and precision >= _FINEST_PRECISION:
            got = max(1, round(1 / float(precision) ** 2))
        if got is None and stderr is not None and not stderr.any():
            stderr = None  # an exact estimator reports zero deviations
        est = Estimate(evs, stderr, None if got is None else int(got))
        checked(est, (n, k), self.name)
        return Ran(est, seconds, circuits=n, qpu_seconds=qpu, retrieved=retrieved)

    def probabilities(
        self, template: QuantumCircuit, rows: np.ndarray, circuit: QuantumCircuit, values: np.ndarray,
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        n = template.num_qubits
        ran = self.expectation_values(circuit, values, _z_strings(n), shots=shots, seed=seed)
        # clipped and renormalised: the nearest distribution to noisy Z-string values
        states = np.arange(1 << n)
        parity = (np.bitwise_count(states[:, None] & states[None, :]) & 1).astype(np.int64)
        signs = 1 - 2 * parity  # (S, x)
        probs = np.clip(ran.estimate.values @ signs / (1 << n), 0.0, None)
        total = probs.sum(axis=1, keepdims=True)
        if (total <= 0).any():
            raise BackendError(
                f"{self.name}'s Z-string values give no probabilities (all of a row's clipped to 0): "
                "its precision is too coarse for probabilities."
            )
        probs /= total
        shots_got = ran.estimate.shots
        est = Estimate(probs) if shots_got is None else frequencies_estimate(probs, shots_got)
        return Ran(est, ran.seconds, ran.circuits, qpu_seconds=ran.qpu_seconds, retrieved=ran.retrieved)

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        raise BackendError(f"{self.name} is an estimator: it samples no calibration circuits.")

    def shots_per_row(self, shots: int | None) -> int | None:
        return shots

    def describe(self) -> dict[str, Any]:
        return (
            dict(self._description)
            if self._description is not None
            else primitive_description(self.estimator)
        )

    def close(self) -> None:
        """A caller's estimator is the caller's to close."""


def primitive_runner(
    primitive: Any,
    *,
    shots: int | None = None,
    optimization_level: int | None = None,
    mitigation: Mitigation | None = None,
    **common: Any,
) -> Runner:
    """The runner of a caller's ``BaseSamplerV2`` or ``BaseEstimatorV2``: ISA circuits for its
    backend's Target where it has one (qiskit-ibm-runtime's primitives, ``BackendSamplerV2``),
    else the template in Aer's basis with no layout (``StatevectorSampler``, Aer's primitives).

    Args:
        primitive: the caller's (never closed, its options untouched).
        shots: shots per row, put in each PUB (a sampler's; None: its own default).
        optimization_level: transpiler level for its backend's Target (default 2).
        mitigation: what is done to a sampler's estimates (:mod:`.mitigation`).
        **common: as :class:`~qiskit_astar.backends.base.Runner`.

    Raises:
        InvalidValue: ``optimization_level`` is given for a primitive without a backend.

    """
    backend = primitive_backend(primitive)
    kind = "sampler" if isinstance(primitive, BaseSamplerV2) else "estimator"
    if optimization_level is not None and backend is None:
        raise InvalidValue(
            f"optimization_level applies to a primitive with a backend (ISA circuits for its "
            f"Target); this {type(primitive).__name__} has none."
        )
    where = f"({backend.name})" if backend is not None else ""
    name = f"{kind}:{type(primitive).__name__}{where}"
    compiler: Any = (
        AerCompiler()
        if backend is None
        else TargetCompiler(backend, optimization_level=optimization_level or 2)
    )
    executor: Any = (
        SamplerExecutor(primitive, name=name)
        if kind == "sampler"
        else EstimatorExecutor(primitive, name=name)
    )
    if (
        mitigation is not None
        and len(mitigation.scales) > 1
        and isinstance(getattr(primitive, "seed", None), int)
    ):
        warnings.warn(
            f"{name} runs every job with its own seed {primitive.seed}, so ZNE's noise scales share "
            "their shot noise (which flatters the extrapolation): pass an unseeded sampler, or a "
            "backend name or BackendV2 whose jobs are seeded independently.",
            UserWarning,
            stacklevel=4,
        )
    on_device = backend is not None and kind_of(backend) in ("fake", "ibm")
    return Runner(
        executor,
        compiler,
        shots=shots,
        mitigation=mitigation,
        frontier_rows=48 if on_device else 256,
        **common,
    )
