"""Backends by name (SPEC 7): :class:`BackendConfig` says which and how, :func:`get_backend`
makes one.

================  ==========================================================  ============
name              what                                                        when
================  ==========================================================  ============
``exact``         a model's own numpy/scipy reference, no circuits            always
``aer``           Aer statevector: exact probabilities and expectations       default, CI
``aer-shots``     Aer ``SamplerV2`` bitstrings, seeded                        CI
``fake:NAME``     qiskit-ibm-runtime fake device, ISA, device noise model     CI (tiny)
``ibm[:NAME]``    IBM Quantum, Batch mode, ISA, mitigation options            credentials
================  ==========================================================  ============
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from .._validate import check_flag, check_int
from ..exceptions import BackendError
from .base import Backend
from .cache import TranspileCache
from .checkpoint import JobCheckpoints
from .exact import ExactBackend, Reference
from .sampling import MAX_SHOTS

__all__ = ["BACKEND_NAMES", "RUNTIME_SUPPORTED", "BackendConfig", "available_backends", "get_backend"]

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
    optimization_level: int = 2
    """Transpiler level for devices, 0-3."""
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
        check_int(self.optimization_level, "BackendConfig.optimization_level", low=0, high=3)
        if self.resilience_level is not None:
            check_int(self.resilience_level, "BackendConfig.resilience_level", low=0, high=2)
        for flag in ("twirling", "session", "disk_cache"):
            check_flag(getattr(self, flag), f"BackendConfig.{flag}")
        if self.max_rows is not None:
            check_int(self.max_rows, "BackendConfig.max_rows", low=1)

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


def get_backend(
    config: str | BackendConfig = "aer", *, reference: Reference | None = None, **settings: Any
) -> Backend:
    """The backend that ``config`` names (a name, with ``settings`` as in :class:`BackendConfig`).

    ``exact`` evaluates a model's numpy reference, so it needs ``reference`` (the model);
    the other backends run any template. Construction submits no job and opens no connection.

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
    if isinstance(config, str):
        config = BackendConfig(name=config, **settings)
    elif not isinstance(config, BackendConfig):
        raise TypeError(f"get_backend() config must be a str or BackendConfig, got {type(config).__name__}.")
    elif settings:
        raise TypeError("get_backend() takes settings either in the BackendConfig or as keywords, not both.")
    c = config
    cache = TranspileCache(
        False if not c.disk_cache else (None if c.cache_dir is None else Path(c.cache_dir) / "transpiled")
    )
    common: dict[str, Any] = {
        "cache": cache,
        "checkpoints": None if c.checkpoint_dir is None else JobCheckpoints(c.checkpoint_dir),
        "max_rows": c.max_rows,
    }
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
    from .ibm import FakeDeviceBackend, IBMBackend  # qiskit-ibm-runtime takes about a second to import

    if name.startswith("fake:"):
        return FakeDeviceBackend(
            name.removeprefix("fake:"),
            shots=shots or DEFAULT_SHOTS,
            seed=c.seed,
            optimization_level=c.optimization_level,
            resilience_level=c.resilience_level,
            twirling=c.twirling,
            dd=c.dd,
            **common,
        )
    return IBMBackend(
        name.removeprefix("ibm").removeprefix(":") or None,
        shots=shots or DEFAULT_SHOTS,
        seed=c.seed,
        optimization_level=c.optimization_level,
        session=c.session,
        resilience_level=c.resilience_level,
        twirling=c.twirling,
        dd=c.dd,
        **common,
    )


def available_backends() -> list[dict[str, Any]]:
    """Each backend kind with whether it can run here and, if not, why (no network calls)."""
    from importlib.metadata import version

    from qiskit_aer import AerSimulator

    from .ibm import credentials_source, fake_device_names  # qiskit-ibm-runtime, as above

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
    ]
