"""The backend interface: parametric template + parameter rows in, numpy arrays out.

A backend runs a parametric ``QuantumCircuit`` (the *template*, without measurements) for a
``(N, P)`` array of parameter *rows*, ``P = template.num_parameters`` in the order of
``template.parameters`` (sorted by name), as ONE primitive job holding one PUB, and returns

- :meth:`Runner.probabilities`: ``(N, 2**n)`` basis-state probabilities (Qiskit bit order:
  qubit 0 is the least significant bit), or
- :meth:`Runner.expectation_values`: ``(N, K)`` values of ``K`` observables,

with their standard errors when estimated from shots. The template is transpiled once per
target (see :mod:`.cache`) and every row is bound to the same transpiled circuit.
"""

from __future__ import annotations

import abc
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, fields, replace
from types import TracebackType
from typing import Any, TypeVar

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError, InvalidValue
from .cache import TranspileCache, template_structure
from .checkpoint import JobCheckpoints
from .config import SETTING
from .estimate import Estimate

__all__ = ["Estimate", "Runner", "Usage", "bind_columns"]

_TRANSPILED: dict[tuple[int, bool, str], tuple[QuantumCircuit, QuantumCircuit]] = {}
"""Templates transpiled in this process, by (template object, measured, target): the models
share one template object per settings, so a new backend for the same target (one per
``plan()``) skips the disk cache's structure walk and QPY load. Holds the template, so an id
is never reused while its entry lives; the oldest entries go beyond ``_TRANSPILED_MAX``."""

_TRANSPILED_MAX = 32

_T = TypeVar("_T")


@dataclass
class Usage:
    """Running totals of what a backend did (accumulated over its lifetime)."""

    jobs: int = 0
    """Primitive jobs submitted."""
    pubs: int = 0
    """PUBs in those jobs."""
    rows: int = 0
    """Parameter rows bound."""
    circuits: int = 0
    """Circuit executions (one per row)."""
    shots: int = 0
    """Shots taken in all."""
    transpiles: int = 0
    """Templates transpiled (cache misses)."""
    cache_hits: int = 0
    """Templates found in the transpile cache."""
    transpile_seconds: float = 0.0
    """Time spent transpiling or loading transpiled templates."""
    run_seconds: float = 0.0
    """Time spent in jobs (submission to result)."""
    resumed_jobs: int = 0
    """Jobs whose results were read from checkpoints instead of being submitted."""
    qpu_seconds: float = 0.0
    """Quantum time the service reported for its jobs (``job.usage()``; 0 locally)."""

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy."""
        return asdict(self)

    def copy(self) -> Usage:
        """A snapshot of the totals so far."""
        return replace(self)

    def since(self, earlier: Usage) -> Usage:
        """What was done after ``earlier`` (a :meth:`copy` of these totals)."""
        return Usage(**{f.name: getattr(self, f.name) - getattr(earlier, f.name) for f in fields(self)})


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
            f"rows[{r}, {c}] (parameter {template.parameters[c].name!r}) is {rows[r, c]}, "
            "not a finite number."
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


class Runner(abc.ABC):
    """Runs parametric templates for many parameter rows; the only code that executes circuits.

    Not a ``qiskit.providers.Backend``: a runner stands between a planner and what executes
    its circuits (a numpy reference, Aer, any ``BackendV2``, a user's ``BaseSamplerV2`` or
    ``BaseEstimatorV2``), transpiles each template once per target, binds every parameter row
    to it and submits one job per batch. :func:`~qiskit_astar.backends.get_backend` makes one.

    A runner is a context manager: whoever creates one closes it (an IBM Batch or Session that
    the runner opened is released; an object the caller passed in is never closed).
    Construction runs nothing.

    Args:
        cache: the transpile cache (default: in memory and in the user cache folder).
        checkpoints: when given, each finished job's results are kept there, and a job whose
            results are already there (same backend, settings, template, observables, rows) is
            not submitted again.
        max_rows: rows per job; larger batches are split into several jobs (None: no limit).

    """

    name: str = ""
    """The name :func:`~qiskit_astar.backends.get_backend` knows it by."""
    shots: int | None = None
    """Shots per row requested; ``None`` for exact (statevector or numpy) values."""
    max_probability_qubits: int | None = None
    """Widest template whose probabilities this runner gives (None: any that fits in memory)."""
    runs_circuits: bool = True
    """Whether values come from circuits (False for the exact backend's numpy reference)."""
    frontier_rows: int = 48
    """The ``frontier`` schedule's batch size unless one is given: 48 on devices, where each
    row costs shots of QPU time; simulators, where a job's fixed cost is worth tens of rows,
    take more."""

    def __init__(
        self,
        *,
        cache: TranspileCache | None = None,
        checkpoints: JobCheckpoints | None = None,
        max_rows: int | None = None,
    ) -> None:
        self.cache = cache if cache is not None else TranspileCache()
        self.checkpoints = checkpoints
        self.max_rows = None if max_rows is None else SETTING["max_rows"].check(max_rows, label="max_rows")
        self.usage = Usage()
        # per template object: (template kept alive so its id stays unique, prepared circuit)
        self._prepared: dict[tuple[int, str], tuple[QuantumCircuit, Any]] = {}

    def __enter__(self) -> Runner:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # ------------------------------------------------------------------ public API
    def probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        """Basis-state probabilities ``(N, 2**n)`` of ``template`` bound to each row."""
        rows = _check_rows(template, rows)
        if template.num_qubits > 20:
            raise InvalidValue(f"probabilities of {template.num_qubits} qubits would not fit in memory.")
        return self._chunked(
            lambda r: self._probabilities(template, r),
            rows,
            width=1 << template.num_qubits,
            key=lambda: ["probabilities", template_structure(template)],
        )

    def expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: Sequence[SparsePauliOp | str]
    ) -> Estimate:
        """Values ``(N, K)`` of ``K`` observables on ``template`` bound to each row."""
        rows = _check_rows(template, rows)
        obs = _as_observables(observables, template.num_qubits)
        return self._chunked(
            lambda r: self._expectation_values(template, r, obs),
            rows,
            width=len(obs),
            key=lambda: ["expectation_values", template_structure(template), [str(o) for o in obs]],
        )

    def transpiled(self, template: QuantumCircuit, *, measured: bool = False) -> QuantumCircuit:
        """The template as this backend runs it (ISA for devices), from the cache when possible."""
        return self._prepare(
            template,
            "measured" if measured else "plain",
            lambda: self._transpiled(template, measured),
        )

    @property
    def target(self) -> Any:
        """The ``Target`` whose ISA the circuits are transpiled to; None off devices (Aer's
        statevector, the exact reference, a primitive without a backend).
        """
        return None

    def shots_per_row(self) -> int | None:
        """Shots each row takes (None: exact values); a primitive's own default where the
        runner sets none.
        """
        return self.shots

    def describe(self) -> dict[str, Any]:
        """Name, kind and settings for reports (what produced a result)."""
        return {"name": self.name, "shots": self.shots}

    def close(self) -> None:  # noqa: B027 - a no-op unless the backend holds a connection
        """Release what the backend holds open (an IBM Batch or Session); nothing locally."""

    # ------------------------------------------------------------------ for subclasses
    @abc.abstractmethod
    def _probabilities(self, template: QuantumCircuit, rows: np.ndarray) -> Estimate:
        """One job for a chunk of rows."""

    @abc.abstractmethod
    def _expectation_values(
        self, template: QuantumCircuit, rows: np.ndarray, observables: list[SparsePauliOp]
    ) -> Estimate:
        """One job for a chunk of rows."""

    def _target_key(self) -> dict[str, Any]:
        """What the transpiled circuit depends on besides the template."""
        raise BackendError(f"backend {self.name!r} does not transpile circuits.")

    def _transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        raise BackendError(f"backend {self.name!r} does not transpile circuits.")

    def _check_width(self, template: QuantumCircuit) -> None:  # noqa: B027 - optional hook
        """Raise when the template is wider than the target (devices override this)."""

    def _prepare(self, template: QuantumCircuit, variant: str, build: Callable[[], _T]) -> _T:
        """``build()`` once per template object and variant (a transpiled or folded circuit, a
        compacted simulation, a calibration); later calls reuse it for free.
        """
        key = (id(template), variant)
        if key not in self._prepared or self._prepared[key][0] is not template:
            self._prepared[key] = (template, build())
        return self._prepared[key][1]  # type: ignore[no-any-return]

    def _transpiled(self, template: QuantumCircuit, measured: bool) -> QuantumCircuit:
        self._check_width(template)
        t = time.perf_counter()
        target = self._target_key()
        memo = (id(template), measured, json.dumps(target, sort_keys=True, default=str))
        held = _TRANSPILED.get(memo)
        if held is not None and held[0] is template:  # this process transpiled it already
            isa, hit = held[1], True
        else:
            circuit = template.copy()
            if measured:
                circuit.measure_all()
            isa, hit = self.cache.get(circuit, target, self._transpile)
            _TRANSPILED[memo] = (template, isa)
            while len(_TRANSPILED) > _TRANSPILED_MAX:
                _TRANSPILED.pop(next(iter(_TRANSPILED)))
        self.usage.transpile_seconds += time.perf_counter() - t
        if hit:
            self.usage.cache_hits += 1
        else:
            self.usage.transpiles += 1
        return isa

    def _account(self, rows: np.ndarray, seconds: float, shots: int | None = None) -> None:
        """Count one job of ``rows`` that took ``seconds`` with ``shots`` per row (as returned)."""
        self.usage.jobs += 1
        self.usage.pubs += 1
        self.usage.rows += len(rows)
        self.usage.circuits += len(rows)
        self.usage.shots += len(rows) * (shots or 0)
        self.usage.run_seconds += seconds

    def _chunked(
        self,
        run: Callable[[np.ndarray], Estimate],
        rows: np.ndarray,
        *,
        width: int,
        key: Callable[[], list[Any]],
    ) -> Estimate:
        """Run ``rows`` in jobs of at most ``max_rows``, through the checkpoints if any.

        ``key()`` (the template's structure, a walk over every instruction) is only computed
        when checkpoints are kept.
        """
        size = self.max_rows or len(rows)
        chunks = [rows[i : i + size] for i in range(0, len(rows), size)]
        if self.checkpoints is None:
            parts = [run(c) for c in chunks]
        else:
            description = [self.describe(), key()]
            parts = []
            for c in chunks:
                job = self.checkpoints.key(description, c)
                est = self.checkpoints.load(job, (len(c), width))
                if est is None:
                    est = run(c)
                    self.checkpoints.store(job, est)
                else:
                    self.usage.resumed_jobs += 1
                parts.append(est)
        if len(parts) == 1:
            return parts[0]
        values = np.concatenate([p.values for p in parts])
        errs = None if parts[0].stderr is None else np.concatenate([p.stderr for p in parts])  # type: ignore[misc]
        return Estimate(values, errs, parts[0].shots)


def bind_columns(template: QuantumCircuit, circuit: QuantumCircuit, rows: np.ndarray) -> np.ndarray:
    """Columns of ``rows`` (ordered like ``template.parameters``) for ``circuit.parameters``.

    A transpiled or reloaded circuit has new Parameter objects with the same names, and may
    have lost parameters that the optimiser removed; rows are matched by name.
    """
    names = [p.name for p in template.parameters]
    try:
        cols = [names.index(p.name) for p in circuit.parameters]
    except ValueError as exc:
        raise BackendError(f"transpiled circuit has a parameter the template lacks: {exc}") from exc
    return rows[:, cols]
