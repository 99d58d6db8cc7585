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

from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from qiskit.primitives import BaseEstimatorV2, BaseSamplerV2
from qiskit.providers import BackendV2

from .._validate import check_flag, check_int, check_real
from ..exceptions import BackendError
from .base import Runner
from .cache import TranspileCache
from .checkpoint import JobCheckpoints
from .device import DeviceBackend, is_runtime_backend
from .exact import ExactBackend, Reference
from .ibm import FakeDeviceBackend, IBMBackend, credentials_source, fake_device_names
from .mitigation import Mitigation
from .sampling import MAX_SHOTS

__all__ = [
    "BACKEND_NAMES",
    "RUNTIME_SUPPORTED",
    "BackendConfig",
    "available_backends",
    "backend_record",
    "get_backend",
    "is_backend_object",
]

BACKEND_NAMES = "exact, aer, aer-shots, fake:NAME (e.g. fake:FakeFez), ibm or ibm:NAME"

RUNTIME_SUPPORTED = "0.50-0.51"
"""qiskit-ibm-runtime versions the fake and ibm backends are tested with (client-side primitives)."""

DEFAULT_SHOTS = 1024
"""Shots per row on a sampling backend when none are given."""


def _is_device(name: str) -> bool:
    return name.startswith("fake:") or name == "ibm" or name.startswith("ibm:")


def _is_sampling(name: str) -> bool:
    return name == "aer-shots" or _is_device(name)


@dataclass(frozen=True, kw_only=True)
class BackendConfig:
    """Which backend, with which settings: everything that produced a backend's numbers."""

    name: str = "aer"
    """One of :data:`BACKEND_NAMES`."""
    shots: int | None = None
    """Shots per row on sampling backends (default 1024); must be None for exact and aer."""
    seed: int | None = 0
    """Simulator and transpiler seed."""
    optimization_level: int | None = None
    """Transpiler level for devices, 0-3 (None: 2); must be None off devices."""
    device: str = "CPU"
    """Aer's device: CPU or GPU."""
    resilience_level: int | None = None
    """IBM Estimator resilience level 0-2."""
    twirling: bool = False
    """Gate and measurement twirling (IBM)."""
    dd: str | None = None
    """Dynamical decoupling sequence (IBM: XX, XpXm, XY4)."""
    session: bool = False
    """One IBM Session instead of a Batch."""
    cache_dir: str | None = None
    """Cache folder (transpiled templates go to its ``transpiled/``); None: the user cache."""
    disk_cache: bool = True
    """Keep transpiled templates on disk."""
    checkpoint_dir: str | None = None
    """Keep each finished job's results here (``--run-dir``)."""
    max_rows: int | None = None
    """Rows per job; larger batches become several jobs."""
    noise_scale: float = 1.0
    """``fake:NAME`` only: every error rate of the device's noise model times this, and T1,
    T2 divided by it (0: no noise; 2: a device twice as noisy), in [0, 10]."""
    mitigation: str | None = None
    """Devices only: ``readout`` (M3), ``zne`` (two-qubit gate folding, scales 1, 3, 5,
    Richardson extrapolation), ``both``, or None / ``none``: see :mod:`.mitigation`."""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise TypeError(f"BackendConfig.name must be a str, got {type(self.name).__name__}.")
        if self.shots is not None:
            check_int(self.shots, "BackendConfig.shots", low=1, high=MAX_SHOTS)
            if not _is_sampling(self.name):
                raise ValueError(
                    f"backend {self.name!r} computes exact values; use aer-shots for {self.shots} shots."
                )
        if self.seed is not None:
            check_int(self.seed, "BackendConfig.seed", low=0)
        if self.optimization_level is not None:
            check_int(self.optimization_level, "BackendConfig.optimization_level", low=0, high=3)
        if self.resilience_level is not None:
            check_int(self.resilience_level, "BackendConfig.resilience_level", low=0, high=2)
        for flag in ("twirling", "session", "disk_cache"):
            check_flag(getattr(self, flag), f"BackendConfig.{flag}")
        # an option that changes nothing is an error, naming it and why
        ibm = self.name == "ibm" or self.name.startswith("ibm:")
        object.__setattr__(
            self, "mitigation", Mitigation.parse(self.mitigation, "BackendConfig.mitigation").name
        )
        device_only = {
            "optimization_level": self.optimization_level,
            "twirling": self.twirling,
            "dd": self.dd,
            "mitigation": self.mitigation,
        }
        for what, value in device_only.items():
            if value not in (None, False) and not self.is_device:
                raise ValueError(
                    f"BackendConfig.{what} applies to devices (fake:NAME, ibm[:NAME]); backend "
                    f"{self.name!r} runs no ISA circuits."
                )
        for what, value in {"session": self.session, "resilience_level": self.resilience_level}.items():
            if value not in (None, False) and not ibm and not self.name.startswith("fake:"):
                raise ValueError(f"BackendConfig.{what} applies to ibm[:NAME] only, not {self.name!r}.")
        if self.max_rows is not None:
            check_int(self.max_rows, "BackendConfig.max_rows", low=1)
        check_real(self.noise_scale, "BackendConfig.noise_scale", low=0, high=10)
        if self.noise_scale != 1 and not self.name.startswith("fake:"):
            raise ValueError(
                "BackendConfig.noise_scale scales a fake device's noise model; "
                f"{self.name!r} has none to scale."
            )

    @property
    def is_device(self) -> bool:
        """Whether the name is a device: ``fake:NAME`` (its ISA and noise model) or ``ibm[:NAME]``."""
        return _is_device(self.name)

    @property
    def sampled_shots(self) -> int | None:
        """The shots a sampling backend takes per row (the default when none were given)."""
        if not _is_sampling(self.name):
            return None
        return DEFAULT_SHOTS if self.shots is None else self.shots

    def to_dict(self) -> dict[str, Any]:
        """The settings, JSON-ready (reproduction cells record them)."""
        return asdict(self)


def is_backend_object(obj: Any) -> bool:
    """Whether ``obj`` is a Qiskit object :func:`get_backend` wraps: a ``BackendV2``, a
    ``BaseSamplerV2`` or a ``BaseEstimatorV2``.
    """
    return isinstance(obj, (BackendV2, BaseSamplerV2, BaseEstimatorV2))


_COMMON = {"cache_dir", "disk_cache", "checkpoint_dir", "max_rows"}
"""Settings of every runner: where its caches and checkpoints go, rows per job."""


def _common(
    cache_dir: str | None, disk_cache: bool, checkpoint_dir: str | None, max_rows: int | None
) -> dict[str, Any]:
    """The keyword arguments every runner takes, from the settings of :data:`_COMMON`."""
    return {
        "cache": TranspileCache(
            False if not disk_cache else (None if cache_dir is None else Path(cache_dir) / "transpiled")
        ),
        "checkpoints": None if checkpoint_dir is None else JobCheckpoints(checkpoint_dir),
        "max_rows": max_rows,
    }


def _refuse(given: dict[str, Any], allowed: set[str], what: str, why: str) -> None:
    extra = sorted(k for k, v in given.items() if k not in allowed and v not in (None, False))
    if extra:
        raise ValueError(
            f"{', '.join(extra)} {'does' if len(extra) == 1 else 'do'} not apply to {what}: {why}."
        )


def _from_object(obj: Any, settings: dict[str, Any]) -> Runner:
    """The runner of a user's Qiskit object, with the settings that apply to it."""
    known = {f.name for f in fields(BackendConfig)} - {"name", "device"}
    unknown = sorted(set(settings) - known)
    if unknown:
        raise TypeError(
            f"get_backend() got unknown settings {', '.join(unknown)}; known: {', '.join(sorted(known))}."
        )
    common = _common(
        settings.get("cache_dir"),
        settings.get("disk_cache", True) is not False,
        settings.get("checkpoint_dir"),
        settings.get("max_rows"),
    )
    level = settings.get("optimization_level")
    level = 2 if level is None else check_int(level, "optimization_level", low=0, high=3)
    if isinstance(obj, (BaseSamplerV2, BaseEstimatorV2)):
        from .primitives import EstimatorBackend, SamplerBackend, primitive_backend  # imports Aer

        sampler = isinstance(obj, BaseSamplerV2)
        what = f"a {type(obj).__name__} passed as the backend"
        allowed = _COMMON | {"shots"} if sampler else set(_COMMON)
        if primitive_backend(obj) is not None:
            allowed |= {"optimization_level"}
        why = (
            "a primitive you configured keeps its own options (set twirling, dynamical decoupling, "
            "resilience, precision or seeds on it)"
        )
        _refuse(settings, allowed, what, why)
        if sampler:
            return SamplerBackend(obj, shots=settings.get("shots"), optimization_level=level, **common)
        return EstimatorBackend(obj, optimization_level=level, **common)
    shots = settings.get("shots")
    shots = DEFAULT_SHOTS if shots is None else check_int(shots, "shots", low=1, high=MAX_SHOTS)
    device_settings = {
        "shots": shots,
        "seed": settings.get("seed", 0),
        "optimization_level": level,
        "twirling": bool(settings.get("twirling", False)),
        "dd": settings.get("dd"),
        "mitigation": settings.get("mitigation"),
    }
    if not is_runtime_backend(obj):
        _refuse(
            settings,
            _COMMON | {"shots", "seed", "optimization_level", "mitigation"},
            f"{obj.name} ({type(obj).__name__})",
            "it runs through BackendSamplerV2, which has no runtime options",
        )
        return DeviceBackend(obj, **device_settings, **common)
    if type(obj).__module__.startswith("qiskit_ibm_runtime.fake_provider"):
        _refuse(
            settings,
            _COMMON | {"shots", "seed", "optimization_level", "twirling", "dd", "noise_scale", "mitigation"},
            f"the fake device {type(obj).__name__}",
            "it runs in local testing mode from sampler bitstrings",
        )
        return FakeDeviceBackend(
            obj, **device_settings, noise_scale=settings.get("noise_scale", 1.0), **common
        )
    return IBMBackend(
        device=obj,
        resilience_level=settings.get("resilience_level"),
        session=bool(settings.get("session", False)),
        **device_settings,
        **common,
    )


def get_backend(config: Any = "aer", *, reference: Reference | None = None, **settings: Any) -> Runner:
    """The runner for ``config``: a name (with ``settings`` as in :class:`BackendConfig`), a
    :class:`BackendConfig`, or a Qiskit object.

    ``exact`` evaluates a model's numpy reference, so it needs ``reference`` (the model);
    the other backends run any template. Construction submits no job and opens no connection.

    A Qiskit object is the caller's: it is wrapped, never closed and never reconfigured.

    - any ``BackendV2``: ISA circuits for its Target at ``optimization_level``, run with
      ``shots`` (default 1024) through qiskit-ibm-runtime's Sampler (IBM backends and fakes;
      ``twirling`` and ``dd`` apply there, ``resilience_level`` and ``session`` on IBM
      hardware) or ``BackendSamplerV2`` (any other provider);
    - a ``BaseSamplerV2``: its bitstrings, with its own default shots unless ``shots`` is given;
    - a ``BaseEstimatorV2``: its expectation values (probabilities through Z-strings, for
      templates of at most 8 qubits).

    A setting that does not apply to the object is refused, naming it.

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
        BackendError: the name is unknown, ``exact`` has no reference, or ``ibm`` has no
            credentials.
        ValueError: a setting is out of range or does not suit the backend (shots on an exact one).

    """
    if is_backend_object(config):
        return _from_object(config, settings)
    if isinstance(config, str):
        config = BackendConfig(name=config, **settings)
    elif not isinstance(config, BackendConfig):
        raise TypeError(
            "get_backend() config must be a name, a BackendConfig, a BackendV2, a BaseSamplerV2 or a "
            f"BaseEstimatorV2, got {type(config).__name__}."
        )
    elif settings:
        raise TypeError("get_backend() takes settings either in the BackendConfig or as keywords, not both.")
    c = config
    common = _common(c.cache_dir, c.disk_cache, c.checkpoint_dir, c.max_rows)
    name, shots = c.name, c.sampled_shots
    if name == "exact":
        if reference is None:
            raise BackendError(
                "the exact backend computes a model's numpy reference: pass reference=model; a bare "
                "circuit can only run on a circuit backend such as 'aer'."
            )
        return ExactBackend(reference, **common)
    if name in ("aer", "aer-shots"):
        from .aer import AerBackend, AerShotsBackend  # qiskit-aer is imported only when asked for

        if name == "aer":
            return AerBackend(device=c.device, **common)
        return AerShotsBackend(shots=shots or DEFAULT_SHOTS, seed=c.seed, device=c.device, **common)
    if not _is_device(name):
        raise BackendError(f"unknown backend {name!r}; choose {BACKEND_NAMES}.")
    level = 2 if c.optimization_level is None else c.optimization_level
    if name.startswith("fake:"):
        return FakeDeviceBackend(
            name.removeprefix("fake:"),
            shots=shots or DEFAULT_SHOTS,
            seed=c.seed,
            optimization_level=level,
            resilience_level=c.resilience_level,
            twirling=c.twirling,
            dd=c.dd,
            noise_scale=c.noise_scale,
            mitigation=c.mitigation,
            **common,
        )
    return IBMBackend(
        name.removeprefix("ibm").removeprefix(":") or None,
        shots=shots or DEFAULT_SHOTS,
        seed=c.seed,
        optimization_level=level,
        session=c.session,
        resilience_level=c.resilience_level,
        twirling=c.twirling,
        dd=c.dd,
        mitigation=c.mitigation,
        **common,
    )


def available_backends() -> list[dict[str, Any]]:
    """Each backend kind with whether it can run here and, if not, why (no network calls)."""
    from importlib.metadata import version

    from qiskit_aer import AerSimulator

    devices = AerSimulator().available_devices()
    fakes = [n for n in fake_device_names() if "V2" not in n]
    creds = credentials_source()
    runtime = f"qiskit-ibm-runtime {version('qiskit-ibm-runtime')} (supported: {RUNTIME_SUPPORTED})"
    return [
        {"name": "exact", "available": True, "detail": "numpy/scipy reference, no circuits"},
        {"name": "aer", "available": True, "detail": f"Aer statevector on {', '.join(devices)}"},
        {"name": "aer-shots", "available": True, "detail": "Aer SamplerV2, seeded shots"},
        {
            "name": "fake:NAME",
            "available": True,
            "detail": f"{len(fakes)} fake devices, e.g. {', '.join(fakes[:4])}; {runtime}",
        },
        {
            "name": "ibm[:NAME]",
            "available": creds is not None,
            "detail": (f"credentials from {creds}" if creds else "no credentials found") + f"; {runtime}",
        },
        {
            "name": "BackendV2 object",
            "available": True,
            "detail": "Python API: any provider's backend (service.backend(...), AerSimulator, "
            "GenericBackendV2, a fake device), ISA for its Target",
        },
        {
            "name": "BaseSamplerV2 object",
            "available": True,
            "detail": "Python API: a sampler you configured (StatevectorSampler, runtime SamplerV2, "
            "Aer SamplerV2); its options are kept",
        },
        {
            "name": "BaseEstimatorV2 object",
            "available": True,
            "detail": "Python API: an estimator you configured; probabilities (CQRW) through Z-strings "
            "for at most 8 qubits",
        },
    ]


def backend_record(backend: Any) -> dict[str, Any]:
    """What a run's backend is, JSON-ready, for the records that decide whether a stored result
    may be reused (reproduction cells): a :class:`BackendConfig`'s settings (folders left out),
    or a Qiskit object's description by content (class, provider version, options, Target).
    """
    if isinstance(backend, BackendConfig):
        return {k: v for k, v in backend.to_dict().items() if k not in ("cache_dir", "checkpoint_dir")}
    with get_backend(backend, disk_cache=False) as runner:
        return runner.describe()
