"""Runners by name or from a Qiskit object: :class:`BackendConfig` says which and how,
:func:`get_backend` makes one.

================  ==========================================================  ============
name              what                                                        when
================  ==========================================================  ============
``exact``         a model's own numpy/scipy reference, no circuits            always
``aer``           Aer statevector: exact probabilities and expectations       default, CI
``aer-shots``     Aer ``SamplerV2`` bitstrings, seeded                        CI
``fake:NAME``     qiskit-ibm-runtime fake device, ISA, device noise model     CI (tiny)
``ibm[:NAME]``    IBM Quantum, Batch mode, ISA, mitigation options            credentials
================  ==========================================================  ============

Besides the names, :func:`get_backend` (and so ``plan(backend=...)``) takes the objects a
Qiskit user holds: any ``qiskit.providers.BackendV2`` (an IBM backend from
``QiskitRuntimeService().backend(...)``, a fake device, ``AerSimulator``, ``GenericBackendV2``,
another provider's backend), or a configured ``BaseSamplerV2`` / ``BaseEstimatorV2``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from qiskit.primitives import BaseEstimatorV2, BaseSamplerV2
from qiskit.providers import BackendV2

from ..exceptions import BackendError, InvalidType
from ..params import BACKEND_KINDS, Context, refuse_inapplicable
from .base import Runner
from .cache import TranspileCache
from .checkpoint import JobCheckpoints
from .config import BACKEND_PARAMS, DEFAULT_SHOTS, BackendConfig
from .device import device_runner
from .exact import ExactBackend, Reference
from .ibm import fake_device, ibm_runner
from .mitigation import Mitigation
from .names import BACKEND_NAMES, kind_of, runner_name

__all__ = [
    "BACKEND_NAMES",
    "BackendConfig",
    "backend_record",
    "get_backend",
    "is_backend_object",
]


def is_backend_object(obj: Any) -> bool:
    """Whether ``obj`` is a Qiskit object :func:`get_backend` wraps: a ``BackendV2``, a
    ``BaseSamplerV2`` or a ``BaseEstimatorV2``.
    """
    return isinstance(obj, (BackendV2, BaseSamplerV2, BaseEstimatorV2))


def _common(
    cache_dir: str | None, disk_cache: bool, checkpoint_dir: str | None, max_rows: int | None
) -> dict[str, Any]:
    """The keyword arguments every runner takes: where its caches and checkpoints go, rows per job."""
    return {
        "cache": TranspileCache(
            False if not disk_cache else (None if cache_dir is None else Path(cache_dir) / "transpiled")
        ),
        "checkpoints": None if checkpoint_dir is None else JobCheckpoints(checkpoint_dir),
        "max_rows": max_rows,
    }


_OBJECT_PARAMS = {p.name: p for p in BACKEND_PARAMS if p.name not in ("name", "device")}
"""The settings :func:`get_backend` takes beside a Qiskit object: BackendConfig's, declared once."""


def _from_object(obj: Any, settings: dict[str, Any]) -> Runner:
    """The runner of a user's Qiskit object, with the settings given beside it (each checked by
    its declaration, and refused where it does not apply to the object's kind).
    """
    unknown = sorted(set(settings) - set(_OBJECT_PARAMS))
    if unknown:
        raise InvalidType(
            f"get_backend() got unknown settings {', '.join(unknown)}; "
            f"known: {', '.join(sorted(_OBJECT_PARAMS))}."
        )
    given = {k: _OBJECT_PARAMS[k].check(v, label=k) for k, v in settings.items() if v is not None}
    kind = kind_of(obj)
    what = f"{type(obj).__name__} ({BACKEND_KINDS[kind]})"
    refuse_inapplicable(
        [p for p in _OBJECT_PARAMS.values() if p.name in given],
        Context(backend=kind, backend_text=what, given=frozenset(given)),
        label=lambda p: p.name,
    )
    common = _common(
        given.get("cache_dir"),
        given.get("disk_cache", True),
        given.get("checkpoint_dir"),
        given.get("max_rows"),
    )
    level = given.get("optimization_level", 2)
    mitigation = Mitigation.parse(given.get("mitigation"))
    if kind in ("sampler", "estimator"):
        from .primitives import primitive_runner  # imports Aer

        return primitive_runner(
            obj,
            shots=given.get("shots"),
            optimization_level=given.get("optimization_level"),
            mitigation=mitigation,
            **common,
        )
    device_settings: dict[str, Any] = {
        "shots": given.get("shots", DEFAULT_SHOTS),
        "seed": given.get("seed", 0),
        "optimization_level": level,
        "twirling": given.get("twirling", False),
        "dd": given.get("dd"),
        "mitigation": mitigation,
    }
    if kind == "ibm":
        return ibm_runner(
            device=obj,
            resilience_level=given.get("resilience_level"),
            session=given.get("session", False),
            resubmit_failed=given.get("resubmit_failed", False),
            **device_settings,
            **common,
        )
    name = runner_name(kind, type(obj).__name__ if kind == "fake" else obj.name)
    return device_runner(
        obj, name=name, kind=kind, noise_scale=given.get("noise_scale", 1.0), **device_settings, **common
    )


def get_backend(config: Any = "aer", *, reference: Reference | None = None, **settings: Any) -> Runner:
    """The runner for ``config``: a name (with ``settings`` as in :class:`BackendConfig`), a
    :class:`BackendConfig`, or a Qiskit object.

    ``exact`` evaluates a model's numpy reference, so it needs ``reference`` (the model);
    the other backends run any template. Construction submits no job and opens no connection.

    A Qiskit object is the caller's: it is wrapped, never closed and never reconfigured, and it
    runs with the options the caller set on it.

    - any ``BackendV2``: ISA circuits for its Target at ``optimization_level``, run with
      ``shots`` (default 1024): a qiskit-ibm-runtime fake device through the compacted noisy
      simulation (:class:`~qiskit_astar.backends.CompactSampler`), or the runtime's Sampler
      with ``twirling`` or ``dd``; an IBM device through the runtime's Sampler in a Batch (or
      ``session``); any other provider's backend through ``BackendSamplerV2``;
    - a ``BaseSamplerV2``: its bitstrings, with its own default shots unless ``shots`` is given;
    - a ``BaseEstimatorV2``: its expectation values (probabilities through Z-strings, for
      templates of at most 8 qubits).

    ``mitigation`` (readout, zne, both) applies around whatever samples. A setting that does
    not apply to the object is refused, naming it.

    Example:
        >>> import numpy as np
        >>> from qiskit import QuantumCircuit
        >>> from qiskit.circuit import Parameter
        >>> qc = QuantumCircuit(1)
        >>> _ = qc.ry(Parameter("t"), 0)
        >>> with get_backend("aer") as backend:
        ...     est = backend.expectation_values(qc, np.array([[0.0], [np.pi]]), ["Z"])
        >>> np.round(est.values[:, 0], 6).tolist(), backend.usage.jobs
        ([1.0, -1.0], 1)

    Raises:
        BackendError: ``exact`` has no reference, the fake device is unknown, or ``ibm`` has no
            credentials.
        InvalidValue: the name is unknown, or a setting is out of range or does not apply to
            the backend (shots on an exact one).

    """
    if is_backend_object(config):
        return _from_object(config, settings)
    if isinstance(config, str):
        config = BackendConfig(name=config, **settings)
    elif not isinstance(config, BackendConfig):
        raise InvalidType(
            "get_backend() config must be a name, a BackendConfig, a BackendV2, a BaseSamplerV2 or a "
            f"BaseEstimatorV2, got {type(config).__name__}."
        )
    elif settings:
        raise InvalidType(
            "get_backend() takes settings either in the BackendConfig or as keywords, not both."
        )
    c = config
    common = _common(c.cache_dir, c.disk_cache, c.checkpoint_dir, c.max_rows)
    parsed, shots = c.parsed, c.sampled_shots
    mitigation = Mitigation.parse(c.mitigation)
    if parsed.kind == "exact":
        if reference is None:
            raise BackendError(
                "the exact backend computes a model's numpy reference: pass reference=model; a bare "
                "circuit can only run on a circuit backend such as 'aer'."
            )
        return ExactBackend(reference, **common)
    if parsed.kind in ("aer", "aer-shots"):
        from .aer import aer_runner, aer_shots_runner  # qiskit-aer is imported only when asked for

        if parsed.kind == "aer":
            return aer_runner(device=c.device, **common)
        return aer_shots_runner(
            shots=shots or DEFAULT_SHOTS, seed=c.seed, device=c.device, mitigation=mitigation, **common
        )
    device_settings: dict[str, Any] = {
        "shots": shots or DEFAULT_SHOTS,
        "seed": c.seed,
        "optimization_level": 2 if c.optimization_level is None else c.optimization_level,
        "twirling": c.twirling,
        "dd": c.dd,
        "mitigation": mitigation,
    }
    if parsed.kind == "fake":
        device = fake_device(parsed.device or "")
        name = runner_name("fake", type(device).__name__)
        return device_runner(
            device, name=name, kind="fake", noise_scale=c.noise_scale, **device_settings, **common
        )
    return ibm_runner(
        parsed.device,
        session=c.session,
        resilience_level=c.resilience_level,
        resubmit_failed=c.resubmit_failed,
        **device_settings,
        **common,
    )


def backend_record(backend: Any) -> dict[str, Any]:
    """What a run's backend is, JSON-ready, for the records that decide whether a stored result
    may be reused (reproduction cells): a :class:`BackendConfig`'s settings (folders left out),
    or a Qiskit object's description by content (class, provider version, options, Target).
    """
    if isinstance(backend, BackendConfig):
        return {
            k: v
            for k, v in backend.to_dict().items()
            if k not in ("cache_dir", "checkpoint_dir", "resubmit_failed")
        }
    with get_backend(backend, disk_cache=False) as runner:
        return runner.describe()
