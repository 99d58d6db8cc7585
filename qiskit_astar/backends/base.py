"""The runner: parametric template + parameter rows in, numpy arrays out, composed of parts.

A :class:`Runner` runs a parametric ``QuantumCircuit`` (the *template*, without measurements)
for a ``(N, P)`` array of parameter *rows*, ``P = template.num_parameters``, as ONE job per
batch. Columns are bound in the order the model declared (:func:`columns`: recorded on the
template's metadata by :func:`~qiskit_astar.models.model.check_model`), else in
``template.parameters`` order (Qiskit sorts it by name). It returns

- :meth:`Runner.probabilities`: ``(N, 2**n)`` basis-state probabilities (Qiskit bit order:
  qubit 0 is the least significant bit), or
- :meth:`Runner.expectation_values`: ``(N, K)`` values of ``K`` observables,

with their standard errors when estimated from shots. It is made of parts, none of which
subclasses another (qiskit-algorithms' ``QAOA(sampler, optimizer, transpiler)`` is the model):

- an :class:`Executor`: what executes (a model's numpy reference, Aer's statevector, any
  ``BaseSamplerV2`` or ``BaseEstimatorV2``, the fast noisy sampler of a fake device);
- a compiler (:mod:`.compile`): how the template becomes the circuit the executor runs (ISA
  circuits for a device's Target), through the one transpile cache (:mod:`.cache`);
- a :class:`~qiskit_astar.backends.mitigation.Mitigation` policy, applied around whatever
  executes, so that no path can skip it; each sample of one mitigated estimate (each noise
  scale, each calibration) draws its own seed, spawned from the runner's;
- the accounting (:class:`~.usage.Usage`): jobs, circuits, shots, QPU seconds.

:meth:`Runner.describe` is built from the parts, so two runners that differ in any part
describe themselves differently (job checkpoints and caches never mix them), and a part whose
state cannot be described (a sampler seeded from a NumPy generator) makes the runner
undescribable: nothing it computed is ever read back from a checkpoint.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from types import TracebackType
from typing import Any, Protocol

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError, InvalidValue
from ..models.model import COLUMNS
from ..params import Param, Scope, register_owner
from .cache import TranspileCache
from .checkpoint import JobCheckpoints, recording
from .config import SETTING
from .estimate import Estimate
from .identity import CALIBRATION, JOB
from .mitigation import (
    CALIBRATION_SHOTS,
    Mitigation,
    assignment_matrices,
    calibration_circuits,
    fold_two_qubit_gates,
    mitigated,
    readout_corrected,
)
from .sampling import diagonal_expectations
from .usage import Usage

__all__ = ["RUNNER_PARAMS", "Estimate", "Executor", "Ran", "Runner", "bind_columns", "columns"]

RUNNER_PARAMS = register_owner(
    "Runner",
    (
        dataclasses.replace(  # the backends' seed, declared once: its range is theirs
            SETTING["seed"],
            applies=Scope(),
            cli=False,
            help="the seed every sample's own seed is spawned from",
        ),
        Param(
            name="frontier_rows",
            kind="int",
            low=1,
            high=1_000_000,
            default=48,
            effect="run",
            help="the frontier schedule's batch size unless one is given",
        ),
    ),
)
"""The :class:`Runner` arguments checked by declaration (``shots`` and ``max_rows`` are
:class:`~.config.BackendConfig`'s)."""
_PARAM = {p.name: p for p in RUNNER_PARAMS}


@dataclass(frozen=True)
class Ran:
    """What one job of an executor gave back."""

    estimate: Estimate
    """Its values (and standard errors, shots per circuit as returned)."""
    seconds: float
    """Submission to result."""
    circuits: int
    """Circuits it ran (one per row, unless the executor is no circuit runner)."""
    pubs: int = 1
    """PUBs it held."""
    qpu_seconds: float | None = 0.0
    """The service's own count of quantum time (0 locally; None while the service still
    reports it as pending)."""
    retrieved: bool = False
    """Whether the job was one an earlier run submitted, found again by its id."""


class Executor(Protocol):
    """What executes a runner's circuits: one job per call."""

    name: str
    """How the runner is named (``aer``, ``fake:FakeFez``, ``sampler:StatevectorSampler``)."""
    measured: bool
    """Whether it runs measured circuits (samplers) or unmeasured ones (statevector, estimators)."""
    runs_circuits: bool
    """False for a model's numpy reference."""
    max_probability_qubits: int | None
    """Widest template whose probabilities it gives (None: any that fits in memory)."""

    def probabilities(
        self, template: QuantumCircuit, rows: np.ndarray, circuit: QuantumCircuit, values: np.ndarray,
        *, shots: int | None, seed: int | None,
    ) -> Ran:  # fmt: skip
        """``(N, 2**n)`` probabilities of ``circuit`` bound to ``values`` (the template's
        ``rows``, by the circuit's parameters), in one job.
        """
        ...

    def expectation_values(
        self, circuit: QuantumCircuit, values: np.ndarray, observables: list[SparsePauliOp],
        *, shots: int | None, seed: int | None,
    ) -> Ran | None:  # fmt: skip
        """``(N, K)`` values in one job, where the executor computes them natively; None: the
        runner derives them from :meth:`probabilities` (I/Z observables).
        """
        ...

    def sample_circuits(self, circuits: list[QuantumCircuit], *, shots: int, seed: int | None) -> Ran:
        """Probabilities of unparametrised measured circuits (readout calibrations), one job."""
        ...

    def shots_per_row(self, shots: int | None) -> int | None:
        """The shots each row takes when the runner asks for ``shots`` (None: its default)."""
        ...

    def describe(self) -> dict[str, Any]:
        """What executes, by content (never a credential)."""
        ...

    def close(self) -> None:
        """Release what it holds open (an IBM Batch or Session it opened)."""
        ...


def _check_rows(template: QuantumCircuit, rows: np.ndarray) -> np.ndarray:
    rows = np.asarray(rows, dtype=float)
    if rows.ndim == 1 and template.num_parameters == 0:
        rows = rows.reshape(-1, 0)
    p = template.num_parameters
    if rows.ndim != 2 or rows.shape[1] != p:
        raise InvalidValue(
            f"rows must have shape (N, {p}) for the template's {p} parameters, got {rows.shape}."
        )
    if len(rows) == 0:
        raise InvalidValue("rows is empty: pass at least one row of parameter values.")
    bad = np.argwhere(~np.isfinite(rows))
    if len(bad):
        r, c = bad[0]
        raise InvalidValue(
            f"rows[{r}, {c}] (parameter {columns(template)[c]!r}) is {rows[r, c]}, not a finite number."
        )
    return rows


def _as_observables(observables: Sequence[Any], num_qubits: int) -> list[SparsePauliOp]:
    out = []
    for k, obs in enumerate(observables):
        op = obs if isinstance(obs, SparsePauliOp) else SparsePauliOp(obs)
        if op.num_qubits != num_qubits:
            raise InvalidValue(
                f"observable {k} acts on {op.num_qubits} qubits, the template has {num_qubits}."
            )
        out.append(op)
    return out


class Runner:
    """Runs parametric templates for many parameter rows, from its parts; the only code that
    executes circuits.

    Not a ``qiskit.providers.Backend``: a runner stands between a planner and what executes
    its circuits, transpiles each template once per target, binds every parameter row to it
    and submits one job per batch. :func:`~qiskit_astar.backends.get_backend` makes one from a
    name or a Qiskit object. A runner is a context manager: whoever creates one closes it (an
    IBM Batch or Session it opened is released; an object the caller passed in is never
    closed). Construction runs nothing.

    Args:
        executor: what executes (:class:`Executor`).
        compiler: how the template becomes the executor's circuit (:mod:`.compile`).
        shots: shots per row (None: exact values, or a primitive's own default).
        seed: the seed every sample's own seed is spawned from (None: unseeded).
        mitigation: what is done to the sampled estimates (:mod:`.mitigation`: a Mitigation,
            or its name).
        cache: the transpile cache (default: in memory and in the user cache folder).
        checkpoints: when given, each finished job's results are kept there, and a job whose
            results are already there (same runner, template, observables, rows) is not
            submitted again.
        max_rows: rows per job; larger batches are split into several jobs (None: no limit).
        frontier_rows: the ``frontier`` schedule's batch size unless one is given (48 on
            devices, where each row costs shots of QPU time; simulators take more).

    """

    def __init__(
        self,
        executor: Executor,
        compiler: Any,
        *,
        shots: int | None = None,
        seed: int | None = None,
        mitigation: Mitigation | str | None = None,
        cache: TranspileCache | None = None,
        checkpoints: JobCheckpoints | None = None,
        max_rows: int | None = None,
        frontier_rows: int = 48,
    ) -> None:
        self.executor = executor
        self.compiler = compiler
        self.name = executor.name
        self.shots = None if shots is None else SETTING["shots"].check(shots, label="shots")
        self.seed = _PARAM["seed"].check(seed, label="Runner seed")
        self.mitigation = Mitigation.parse(mitigation)
        self.cache = cache if cache is not None else TranspileCache()
        self.checkpoints = checkpoints
        self.max_rows = None if max_rows is None else SETTING["max_rows"].check(max_rows, label="max_rows")
        self.frontier_rows = _PARAM["frontier_rows"].check(frontier_rows, label="Runner frontier_rows")
        self.usage = Usage()
        self._jobs = 0
        self._calibrations: dict[str, list[np.ndarray]] = {}
        if self.mitigation.kind is not None and not executor.measured:
            raise InvalidValue(f"mitigation corrects sampled estimates; {self.name} samples nothing.")

    def __enter__(self) -> Runner:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def close(self) -> None:
        """Release what the executor holds open (an IBM Batch or Session); nothing locally."""
        self.executor.close()

    # ------------------------------------------------------------------ what it is
    @property
    def runs_circuits(self) -> bool:
        """Whether values come from circuits (False for a model's numpy reference)."""
        return self.executor.runs_circuits

    @property
    def max_probability_qubits(self) -> int | None:
        """Widest template whose probabilities this runner gives (None: any that fits in memory)."""
        return self.executor.max_probability_qubits

    @property
    def target(self) -> Any:
        """The ``Target`` the circuits are transpiled to; None off devices."""
        return self.compiler.target

    @property
    def device(self) -> Any:
        """The ``BackendV2`` the circuits run on (None: no device)."""
        return getattr(self.compiler, "device", None)

    def shots_per_row(self) -> int | None:
        """Shots each row takes (None: exact values); a primitive's own default where the runner
        sets none.
        """
        return self.executor.shots_per_row(self.shots)

    def describe(self) -> dict[str, Any]:
        """What produced this runner's numbers, built from its parts: executor, compiler,
        mitigation, shots and seed. Two runners that differ in any part differ here.
        """
        out: dict[str, Any] = {"name": self.name, "shots": self.shots, "seed": self.seed}
        applied: dict[str, Any] = {}
        describable = True
        for part in (self.executor.describe(), self.compiler.describe()):
            part = dict(part)
            applied.update(part.pop("mitigation", {}))
            describable = describable and part.pop("describable", True)
            for key, value in part.items():
                if key in out:
                    raise BackendError(f"internal: two parts of {self.name} describe {key!r}")
                out[key] = value
        if self.mitigation.kind is not None:
            applied["estimates"] = self.mitigation.to_dict()
        out["mitigation"] = applied
        out["mitigation_applied"] = bool(applied)
        out["describable"] = describable
        return out

    # ------------------------------------------------------------------ circuits
    def transpiled(self, template: QuantumCircuit, *, measured: bool = False) -> QuantumCircuit:
        """The template as this runner runs it (ISA for devices), from the one transpile cache."""
        t = time.perf_counter()
        self.compiler.check_width(template)
        circuit = template
        if measured:
            circuit = template.copy()
            circuit.measure_all()
        isa, hit = self.cache.get(circuit, self.compiler.key(), self.compiler.transpile)
        self.usage.transpile_seconds += time.perf_counter() - t
        if hit:
            self.usage.cache_hits += 1
        else:
            self.usage.transpiles += 1
        return isa

    def _circuit(self, template: QuantumCircuit, scale: int) -> QuantumCircuit:
        """The circuit the executor runs: measured if it samples, folded to noise ``scale``."""
        if not self.executor.runs_circuits:
            return template
        isa = self.transpiled(template, measured=self.executor.measured)
        if scale == 1:
            return isa
        return self.cache.derived(
            isa, f"fold-{scale}", partial(fold_two_qubit_gates, isa, scale, self.target)
        )

    # ------------------------------------------------------------------ public API
    def probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        """Basis-state probabilities ``(N, 2**n)`` of ``template`` bound to each row."""
        rows = _check_rows(template, rows)
        if template.num_qubits > 20:
            raise InvalidValue(f"probabilities of {template.num_qubits} qubits would not fit in memory.")
        limit = self.max_probability_qubits
        if limit is not None and template.num_qubits > limit:
            raise BackendError(
                f"{self.name} gives expectation values; the probabilities of this "
                f"{template.num_qubits}-qubit template would take 2**{template.num_qubits} observables "
                f"(at most 2**{limit}): pass a BaseSamplerV2 or a BackendV2 instead."
            )
        return self._chunked(
            partial(self._mitigated, template, None),
            rows,
            width=1 << template.num_qubits,
            key={"kind": "probabilities", "circuit": template, "observables": None},
        )

    def expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: Sequence[SparsePauliOp | str]
    ) -> Estimate:
        """Values ``(N, K)`` of ``K`` observables on ``template`` bound to each row."""
        rows = _check_rows(template, rows)
        obs = _as_observables(observables, template.num_qubits)
        return self._chunked(
            partial(self._mitigated, template, obs),
            rows,
            width=len(obs),
            key={
                "kind": "expectation_values",
                "circuit": template,
                "observables": [[[p, c.real, c.imag] for p, c in o.to_list()] for o in obs],
            },
        )

    # ------------------------------------------------------------------ one job (or a few)
    def _seeds(self, n: int, job: int) -> list[int | None]:
        """``n`` independent seeds for the samples of one estimate (its noise scales, its
        calibration), spawned from :attr:`seed` and the job's place in this runner's sequence
        (a resumed job keeps its place, so a resumed run draws the seeds of the first).
        """
        if self.seed is None:
            return [None] * n
        children = np.random.SeedSequence([self.seed, job]).spawn(n)
        return [int(c.generate_state(1, dtype=np.uint32)[0]) for c in children]

    def _mitigated(
        self, template: QuantumCircuit, observables: list[SparsePauliOp] | None, rows: np.ndarray, job: int
    ) -> Estimate:
        """One estimate of ``rows`` through the mitigation policy: at each noise scale (its own
        seed) the executor's own expectation values where it has them and no readout correction
        is asked for, else sampled probabilities, readout-corrected if asked (its calibration
        with a seed of its own) and reduced to the observables; extrapolated over the scales.
        """
        policy = self.mitigation
        seeds = self._seeds(len(policy.scales) + 1, job)

        def sample(scale: int, seed: int | None) -> Estimate:
            circuit = self._circuit(template, scale)
            values = bind_columns(template, circuit, rows) if self.runs_circuits else rows
            if observables is not None and not policy.readout:
                ran = self.executor.expectation_values(
                    circuit, values, observables, shots=self.shots, seed=seed
                )
                if ran is not None:
                    self._account(ran, len(rows))
                    return ran.estimate
            ran = self.executor.probabilities(template, rows, circuit, values, shots=self.shots, seed=seed)
            self._account(ran, len(rows))
            est = ran.estimate
            if policy.readout:
                return readout_corrected(est, self._readout(template, seeds[-1]), observables=observables)
            return est if observables is None else diagonal_expectations(est.values, observables, est.shots)

        return mitigated(policy, sample, seeds[:-1])

    def _readout(self, template: QuantumCircuit, seed: int | None) -> list[np.ndarray]:
        """The assignment matrices of the template's measured qubits, calibrated once per ISA
        circuit (one job of two circuits, :data:`~.mitigation.CALIBRATION_SHOTS` shots each).
        """
        isa = self.transpiled(template, measured=True)
        key = CALIBRATION(circuit=isa)
        if key not in self._calibrations:
            zeros, ones = calibration_circuits(isa)
            ran = self.executor.sample_circuits([zeros, ones], shots=CALIBRATION_SHOTS, seed=seed)
            self._account(ran, 0)
            self._calibrations[key] = assignment_matrices(ran.estimate.values[0], ran.estimate.values[1])
        return self._calibrations[key]

    def _account(self, ran: Ran, rows: int) -> None:
        """Count one job: its rows, circuits, PUBs, shots (as returned), time and QPU seconds."""
        u = self.usage
        u.jobs += 1 if ran.circuits or ran.pubs else 0
        u.pubs += ran.pubs
        u.rows += rows
        u.circuits += ran.circuits
        u.shots += ran.circuits * int(ran.estimate.shots or 0)
        u.run_seconds += ran.seconds
        if ran.qpu_seconds is None:
            u.qpu_pending += 1
        else:
            u.qpu_seconds += ran.qpu_seconds
        u.retrieved_jobs += ran.retrieved

    def _chunked(
        self,
        run: Callable[[np.ndarray, int], Estimate],
        rows: np.ndarray,
        *,
        width: int,
        key: dict[str, Any],
    ) -> Estimate:
        """Run ``rows`` in jobs of at most ``max_rows``, through the checkpoints if any (and if
        the runner can be described: an undescribable one never reads a checkpoint back). A
        checkpoint is keyed on :data:`~.identity.JOB`: this runner's description, ``key`` (what
        is asked, of which template), the job's rows and the seeds its samples draw.
        """
        size = self.max_rows or len(rows)
        chunks = [rows[i : i + size] for i in range(0, len(rows), size)]
        first, self._jobs = self._jobs, self._jobs + len(chunks)  # a resumed job keeps its place
        description = self.describe() if self.checkpoints is not None else None
        if self.checkpoints is None or description is None or not description["describable"]:
            parts = [run(c, first + i) for i, c in enumerate(chunks)]
        else:
            # a device runner is what runs on its device, however it was asked for ("ibm" then,
            # "ibm:DEVICE" on the resume that the run folder pinned): the device is named below
            runner = {k: v for k, v in description.items() if not (k == "name" and "device" in description)}
            parts = []
            for i, c in enumerate(chunks):
                seeds = self._seeds(len(self.mitigation.scales) + 1, first + i)
                job = JOB(runner=runner, rows=c, seeds=seeds, **key)[:32]
                est = self.checkpoints.load(job, (len(c), width))
                if est is None:
                    with recording(self.checkpoints, job):  # a service's jobs are recorded by id
                        est = run(c, first + i)
                    self.checkpoints.store(job, est)
                else:
                    self.usage.resumed_jobs += 1
                parts.append(est)
        if len(parts) == 1:
            return parts[0]
        values = np.concatenate([p.values for p in parts])
        errs = None if parts[0].stderr is None else np.concatenate([p.stderr for p in parts])
        return Estimate(values, errs, parts[0].shots)


def columns(template: QuantumCircuit) -> list[str]:
    """The parameter names of the columns of rows for ``template``: the model's declared order
    (``template.metadata["qiskit_astar.columns"]``), else ``template.parameters`` order.
    """
    declared = (template.metadata or {}).get(COLUMNS)
    return list(declared) if declared is not None else [p.name for p in template.parameters]


def bind_columns(template: QuantumCircuit, circuit: QuantumCircuit, rows: np.ndarray) -> np.ndarray:
    """Columns of ``rows`` (ordered by :func:`columns`) for ``circuit.parameters``.

    A transpiled or reloaded circuit has new Parameter objects with the same names, and may
    have lost parameters that the optimiser removed; rows are matched by name.
    """
    names = columns(template)
    try:
        cols = [names.index(p.name) for p in circuit.parameters]
    except ValueError as exc:
        raise BackendError(f"transpiled circuit has a parameter the template lacks: {exc}") from exc
    return rows[:, cols]


def checked(estimate: Estimate, shape: tuple[int, ...], who: str, *, probabilities: bool = False) -> Estimate:
    """``estimate`` if its values have ``shape`` and are finite (probabilities in [0, 1] summing
    to 1, expectation values no larger than their observables allow), else BackendError naming
    ``who``: what a primitive returns is checked before anything uses it.
    """
    values = np.asarray(estimate.values, dtype=float)
    if values.shape != shape:
        raise BackendError(f"{who} returned values of shape {values.shape}, expected {shape}.")
    if not np.isfinite(values).all():
        raise BackendError(f"{who} returned values that are not finite numbers (NaN or infinite).")
    if probabilities and (np.abs(values.sum(axis=1) - 1) > 1e-6).any():
        raise BackendError(f"{who} returned probabilities that do not sum to 1.")
    if estimate.stderr is not None:
        err = np.asarray(estimate.stderr, dtype=float)
        if err.shape != shape or not (np.isfinite(err) & (err >= 0)).all():
            raise BackendError(f"{who} returned standard errors that are not finite numbers >= 0.")
    return estimate
