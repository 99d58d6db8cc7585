"""Backends: the only code that transpiles and runs circuits (SPEC 7).

================  ==========================================================  ============
name              what                                                        when
================  ==========================================================  ============
``exact``         a model's own numpy/scipy formulation, no circuits          always
``aer``           Aer statevector: exact probabilities and expectations       default, CI
``aer-shots``     Aer ``SamplerV2`` bitstrings, seeded                        CI
``fake:NAME``     qiskit-ibm-runtime fake device, ISA, device noise model     CI (tiny)
``ibm[:NAME]``    IBM Quantum, Batch mode, ISA, mitigation options            credentials
================  ==========================================================  ============

Example:
    >>> import numpy as np
    >>> from qiskit import QuantumCircuit
    >>> from qiskit.circuit import Parameter
    >>> qc = QuantumCircuit(1)
    >>> _ = qc.ry(Parameter("t"), 0)
    >>> backend = get_backend("aer")
    >>> est = backend.expectation_values(qc, np.array([[0.0], [np.pi]]), ["Z"])
    >>> np.round(est.values[:, 0], 6).tolist(), backend.usage.jobs
    ([1.0, -1.0], 1)

"""

from __future__ import annotations

from typing import Any

from ..exceptions import BackendError
from .base import Backend, Estimate, ExactFn, Usage
from .cache import TranspileCache, default_cache_dir

__all__ = [
    "Backend",
    "Estimate",
    "ExactFn",
    "TranspileCache",
    "Usage",
    "available_backends",
    "default_cache_dir",
    "get_backend",
]

BACKEND_NAMES = "exact, aer, aer-shots, fake:NAME (e.g. fake:FakeFez), ibm or ibm:NAME"


def get_backend(
    name: str,
    *,
    shots: int | None = None,
    seed: int | None = 0,
    optimization_level: int = 2,
    cache_dir: str | None = None,
    no_disk_cache: bool = False,
    device: str = "CPU",
    resilience_level: int | None = None,
    twirling: bool = False,
    dd: str | None = None,
    session: bool = False,
) -> Backend:
    """The backend called ``name`` (see the table above).

    Raises:
        BackendError: the name is unknown, or ``ibm`` has no credentials.
        ValueError: an option does not suit the backend (shots on an exact one).

    """
    from pathlib import Path

    cache = TranspileCache(
        False if no_disk_cache else (None if cache_dir is None else Path(cache_dir) / "transpiled")
    )
    if name in ("exact", "aer") and shots is not None:
        raise ValueError(f"backend {name!r} computes exact values; use aer-shots for {shots} shots.")
    if name == "exact":
        from .exact import ExactBackend

        return ExactBackend(cache=cache)
    if name == "aer":
        from .aer import AerBackend

        return AerBackend(device=device, cache=cache)
    if name == "aer-shots":
        from .aer import AerShotsBackend

        return AerShotsBackend(shots=shots or 1024, seed=seed, device=device, cache=cache)
    if name.startswith("fake:"):
        from .ibm import FakeDeviceBackend

        return FakeDeviceBackend(
            name.removeprefix("fake:"),
            shots=shots or 1024,
            seed=seed,
            optimization_level=optimization_level,
            mitigation={"resilience_level": resilience_level, "twirling": twirling, "dd": dd},
            cache=cache,
        )
    if name == "ibm" or name.startswith("ibm:"):
        from .ibm import IBMBackend

        return IBMBackend(
            name.removeprefix("ibm").removeprefix(":") or None,
            shots=shots or 1024,
            seed=seed,
            optimization_level=optimization_level,
            session=session,
            cache=cache,
            resilience_level=resilience_level,
            twirling=twirling,
            dd=dd,
        )
    raise BackendError(f"unknown backend {name!r}; choose {BACKEND_NAMES}.")


def available_backends() -> list[dict[str, Any]]:
    """Each backend kind with whether it can run here and, if not, why (no network calls)."""
    from qiskit_aer import AerSimulator

    from .ibm import credentials_source, fake_device_names

    devices = AerSimulator().available_devices()
    fakes = [n for n in fake_device_names() if "V2" not in n]
    creds = credentials_source()
    return [
        {"name": "exact", "available": True, "detail": "numpy/scipy reference, no circuits"},
        {"name": "aer", "available": True, "detail": f"Aer statevector on {', '.join(devices)}"},
        {"name": "aer-shots", "available": True, "detail": "Aer SamplerV2, seeded shots"},
        {
            "name": "fake:NAME",
            "available": True,
            "detail": f"{len(fakes)} fake devices, e.g. {', '.join(fakes[:4])}",
        },
        {
            "name": "ibm[:NAME]",
            "available": creds is not None,
            "detail": f"credentials from {creds}" if creds else "no credentials found",
        },
    ]
