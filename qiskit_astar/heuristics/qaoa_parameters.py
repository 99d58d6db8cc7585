"""QAOA parameter optimisation (Alg. 1 lines 5, 33-36) and the on-disk parameter cache.

``(gamma, beta)`` are optimised once per search by minimising ``<H_P>`` of the start node
with COBYLA from a seeded ``U(0, 2 pi)^(2p)`` point, and then reused for every node. By
default (``QAOAConfig.optimize_on = "exact"``) the energy is the model's numpy one
(microseconds), so no set-up job reaches any backend; ``"backend"`` is Algorithm 1's way:
one job per objective evaluation through the plan's backend, with its shots.
:func:`find_parameters` is the explicit step a planner calls before it builds the heuristic:
it reads the cache, or optimises and writes it.

The cache holds one JSON file per key, written atomically, with the fields it was keyed by.
An entry is used only if it records exactly those fields and parses into ``p`` finite angles
of each kind; anything else is reported once and recomputed, never used and never fatal.
"""

from __future__ import annotations

import functools
import json
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import backends
from .._choices import Choice
from .._io import atomic_write_text
from .._schema import AnyJSON, Flag, Number, Record, Seq, read_json
from .._version import __version__
from ..backends.identity import QAOA_PARAMETERS
from ..exceptions import FileFormatError, InputError, InvalidValue
from ..models.qaoa import OptimizeOn, QAOAModel

if TYPE_CHECKING:
    from ..backends import Runner

__all__ = [
    "DEFAULT_MAXITER",
    "ENTRY_SCHEMA",
    "OBJECTIVE_DIGITS",
    "Minimizer",
    "OptimizedParameters",
    "ParameterCache",
    "ParameterSource",
    "cobyla",
    "find_parameters",
    "optimize_qaoa",
]

DEFAULT_MAXITER = 60
"""COBYLA's iteration limit: one job each on a circuit backend."""

_TOL, _RHOBEG = 1e-3, 0.5
"""COBYLA's tolerance and initial step."""

OBJECTIVE_DIGITS = 9
"""Decimals of ``<H_P>`` the optimiser sees. Two circuits of one unitary (the flag and gray
syntheses) give energies that agree to ~1e-16 and differ in the last bits; an optimiser that
sees those bits takes other steps in a flat valley and stops elsewhere (gamma 5.36 against 5.42
on 20-30). Rounded to 1e-9, far below any effect on a plan and far above rounding, both give
the same values, so the optimiser takes the same steps and returns the same parameters."""

Minimizer = Callable[[Callable[[np.ndarray], float], np.ndarray], Any]
"""``minimizer(fun, x0)``: a result with ``x``, ``fun`` and ``success`` (scipy's
``OptimizeResult``; wrap qiskit-algorithms' optimizers, whose ``Minimizer`` takes ``jac`` and
``bounds`` too, as ``lambda fun, x0: opt.minimize(fun, x0)``)."""


def cobyla(fun: Callable[[np.ndarray], float], x0: np.ndarray, *, maxiter: int = DEFAULT_MAXITER) -> Any:
    """The default :data:`Minimizer`: scipy's COBYLA, ``tol = 1e-3``, ``rhobeg = 0.5``, at most
    ``maxiter`` evaluations (``success`` is False when it stopped there, before ``tol``).
    """
    from scipy.optimize import minimize  # scipy.optimize only where parameters are optimised: 0.1-0.2 s

    return minimize(fun, x0, method="COBYLA", tol=_TOL, options={"maxiter": maxiter, "rhobeg": _RHOBEG})


@dataclass(frozen=True, kw_only=True)
class OptimizedParameters:
    """The outcome of one QAOA optimisation."""

    gamma: tuple[float, ...]
    """Problem-unitary angles, one per layer."""
    beta: tuple[float, ...]
    """Mixer angles, one per layer."""
    energy: float
    """``<H_P>`` of the start node at the optimum."""
    evaluations: int
    """Objective evaluations the optimiser made."""
    converged: bool = False
    """Whether the optimiser met its tolerance (False: it stopped at its evaluation limit)."""


def optimize_qaoa(
    model: QAOAModel,
    backend: Runner,
    *,
    seed: int = 0,
    maxiter: int = DEFAULT_MAXITER,
    minimizer: Minimizer | None = None,
) -> OptimizedParameters:
    """Minimise ``<H_P>`` of the start node over ``(gamma, beta)``, from a start drawn with
    ``seed``, with ``minimizer`` (None: :func:`cobyla` with ``maxiter``).

    The objective is rounded to :data:`OBJECTIVE_DIGITS` decimals, so the result does not depend
    on floating-point rounding (the flag and gray syntheses give the same parameters). COBYLA's
    ``maxiter = 60`` and ``tol = 1e-3``: on the 30-35 and 20-30 scenarios (seed 0) 150
    iterations (tol 1e-4) lower the energy by 0.04 and 0.05 %, at 2.5 times the jobs; whether
    it met ``tol`` is recorded (``converged``).
    """
    p = model.config.p
    start = np.array([model.graph.start])
    x0 = np.random.default_rng(seed).uniform(0, 2 * np.pi, 2 * p)
    if not model.config.cost_layer:  # gamma = 0: only beta is optimised
        x0[:p] = 0.0
    count = 0

    def angles(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (x[:p] if model.config.cost_layer else np.zeros(p)), x[p:]

    def objective(x: np.ndarray) -> float:
        nonlocal count
        count += 1
        rows = model.rows(start, *angles(x))
        probs = backend.probabilities(model.template, rows).values
        return round(float(model.energy(probs, start)[0]), OBJECTIVE_DIGITS)

    res = (minimizer or functools.partial(cobyla, maxiter=maxiter))(objective, x0)
    gamma, beta = angles(np.asarray(res.x, dtype=float))
    return OptimizedParameters(
        gamma=tuple(float(v) for v in gamma),
        beta=tuple(float(v) for v in beta),
        energy=float(res.fun),
        evaluations=count,
        converged=bool(getattr(res, "success", False)),
    )


def _key_fields(model: QAOAModel, backend: Runner, seed: int, maxiter: int) -> dict[str, Any]:
    """Everything the optimum depends on: the whole config (every field, so one added later is
    in the key too), the optimiser's settings, the problem, and the runner it is optimised on
    as it describes itself (class, options, seed, Target, mitigation; "exact" for the model).
    """
    g = model.graph
    return {
        "config": model.config.to_dict(),
        "optimizer": {
            "method": "COBYLA",
            "tol": _TOL,
            "rhobeg": _RHOBEG,
            "maxiter": maxiter,
            "objective_digits": OBJECTIVE_DIGITS,
        },
        "environment": g.env.fingerprint(),
        "start": list(g.env.start),
        "goal": list(g.env.goal),
        "graph": g.config.to_dict(),
        "backend": backend.describe(),
        "seed": seed,
        "version": __version__,
    }


_ANGLE = Number(low=-1e6, high=1e6)
"""A QAOA angle as the optimiser leaves it (COBYLA from a U(0, 2 pi) start moves it by a few steps)."""

ENTRY_SCHEMA = Record(
    {
        "gamma": Seq(_ANGLE, min_len=1, max_len=16),
        "beta": Seq(_ANGLE, min_len=1, max_len=16),
        "energy": Number(low=0, high=1),
        "evaluations": Number(low=0, high=10**6, integer=True),
        "converged": Flag(),
        "key_fields": AnyJSON(),
    }
)
"""A parameter cache entry, ``qaoa/KEY.json``: the optimum (``<H_P>`` of costs scaled to [0, 1]
lies in [0, 1]) and the fields it was keyed by (``KEY`` is their hash)."""


class ParameterCache:
    """Optimised QAOA parameters on disk, one JSON file per key, under ``directory/qaoa``."""

    def __init__(self, directory: str | Path | None = None) -> None:
        base = Path(directory) if directory is not None else backends.default_cache_dir()
        self.directory = base / "qaoa"
        self._reported: set[str] = set()

    @staticmethod
    def key(fields: dict[str, Any]) -> str:
        """The entry's :data:`~qiskit_astar.backends.identity.QAOA_PARAMETERS` key (every field
        declared there, no other).
        """
        return QAOA_PARAMETERS(**fields)

    def _canonical(self, fields: dict[str, Any]) -> Any:
        return json.loads(json.dumps(fields, sort_keys=True, default=str))

    def load(self, fields: dict[str, Any], p: int) -> OptimizedParameters | None:
        """The cached optimum for ``fields`` (``p`` layers), or None. An entry is used only if
        it parses into :data:`ENTRY_SCHEMA` with ``p`` angles of each kind and records exactly
        ``fields``, whose key is its file's name; anything else is reported once and ignored.
        """
        key = self.key(fields)
        path = self.directory / f"{key}.json"
        if not path.exists():
            return None
        try:
            angles = Seq(_ANGLE, length=p)
            data = read_json(path, Record({**ENTRY_SCHEMA.fields, "gamma": angles, "beta": angles}))
            if data["key_fields"] != self._canonical(fields):  # its name is the key of another problem
                raise FileFormatError(f"{path}: it records another problem than the one of its name.")
            return OptimizedParameters(
                gamma=tuple(float(v) for v in data["gamma"]),
                beta=tuple(float(v) for v in data["beta"]),
                energy=float(data["energy"]),
                evaluations=int(data["evaluations"]),
                converged=bool(data["converged"]),
            )
        except InputError as exc:
            if key not in self._reported:
                self._reported.add(key)
                warnings.warn(
                    f"ignoring corrupt QAOA parameter cache entry {path.name} ({exc}); optimising again",
                    RuntimeWarning,
                    stacklevel=3,
                )
            return None

    def store(self, fields: dict[str, Any], params: OptimizedParameters) -> None:
        """Write the optimum atomically, with the fields it was keyed by."""
        payload = {**asdict(params), "key_fields": self._canonical(fields)}
        try:
            atomic_write_text(self.directory / f"{self.key(fields)}.json", json.dumps(payload, indent=1))
        except OSError as exc:
            warnings.warn(f"cannot write QAOA parameter cache: {exc}", RuntimeWarning, stacklevel=3)


class ParameterSource(Choice):
    """Where a QAOA-A* plan's parameters came from."""

    HIT = "hit"
    """Read from the parameter cache."""
    MISS = "miss"
    """Optimised for this plan and written to the cache."""
    OFF = "off"
    """Optimised for this plan; no cache."""
    GIVEN = "given"
    """Given by the caller."""

    @property
    def optimised_here(self) -> bool:
        """Whether this plan ran the optimiser."""
        return self in (ParameterSource.MISS, ParameterSource.OFF)


def find_parameters(
    model: QAOAModel,
    backend: Runner,
    *,
    seed: int = 0,
    cache: ParameterCache | None = None,
    maxiter: int = DEFAULT_MAXITER,
    minimizer: Minimizer | None = None,
) -> tuple[OptimizedParameters, ParameterSource]:
    """The QAOA parameters of ``model``'s start node and where they came from.

    Returns ``(parameters, source)``: ``HIT`` (read from ``cache``), ``MISS`` (optimised and
    written to ``cache``) or ``OFF`` (no cache, or a ``minimizer`` of the caller's: what it does
    cannot be written down in a key, so nothing it found is cached or read back). ``backend`` is used only
    when the model's config says ``optimize_on="backend"``; else the exact model is.
    """
    if model.config.optimize_on is OptimizeOn.EXACT:
        backend = backends.ExactBackend(model)
    limit, width = backend.max_probability_qubits, model.template.num_qubits
    if limit is not None and width > limit:
        raise InvalidValue(
            f"qaoa with optimize_on='backend' minimises <H_P> from the probabilities of its {width}-qubit "
            f"circuit, which {backend.name} gives for at most {limit} qubits: pass a BaseSamplerV2 or a "
            "BackendV2, or use optimize_on='exact'."
        )
    fields = _key_fields(model, backend, seed, maxiter)
    if minimizer is not None:
        cache = None
    if cache is not None:
        found = cache.load(fields, model.config.p)
        if found is not None:
            return found, ParameterSource.HIT
    params = optimize_qaoa(model, backend, seed=seed, maxiter=maxiter, minimizer=minimizer)
    if cache is None:
        return params, ParameterSource.OFF
    cache.store(fields, params)
    return params, ParameterSource.MISS
