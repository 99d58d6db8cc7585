"""What can run here, told without importing Qiskit (``qiskit-astar backends`` answers in the
time of a classical command): the installed distributions' metadata, and where IBM Quantum
credentials would come from. Nothing is read out of a credential, and nothing calls the network.
"""

from __future__ import annotations

import json
import os
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from .._io import read_text
from ..exceptions import InputError

__all__ = [
    "CURRENT_FAKES",
    "GPU_BUILDS",
    "RUNTIME_SUPPORTED",
    "SAVED_ACCOUNTS",
    "available_backends",
    "credentials_source",
]

RUNTIME_SUPPORTED = "0.50-0.51"
"""qiskit-ibm-runtime versions the fake and ibm backends are tested with (client-side primitives)."""

SAVED_ACCOUNTS = Path("~", ".qiskit", "qiskit-ibm.json")
"""Where ``QiskitRuntimeService.save_account`` keeps accounts by default (and where
``QiskitRuntimeService()`` looks for them)."""

GPU_BUILDS = ("qiskit-aer-gpu", "qiskit-aer-gpu-cu11")
"""The distributions of Aer built for CUDA."""

CURRENT_FAKES = (
    "FakeFez",
    "FakeTorino",
    "FakeMarrakesh",
    "FakeKingston",
    "FakeSherbrooke",
    "FakeBrisbane",
    "FakeKyiv",
)
"""Current Heron (first four) and Eagle devices among qiskit-ibm-runtime's fake devices."""


def _installed(distribution: str) -> str | None:
    try:
        return version(distribution)
    except PackageNotFoundError:
        return None


def credentials_source() -> str | None:
    """Where IBM Quantum credentials would come from: ``QISKIT_IBM_TOKEN``, or the accounts
    saved in :data:`SAVED_ACCOUNTS` (their names only); ``None`` when there are none. An
    unreadable account file means no usable account.
    """
    if os.environ.get("QISKIT_IBM_TOKEN"):
        return "environment variable QISKIT_IBM_TOKEN"
    try:
        accounts = json.loads(read_text(SAVED_ACCOUNTS.expanduser()))
    except (InputError, ValueError):
        return None
    names = (
        sorted(n for n, a in accounts.items() if isinstance(a, dict)) if isinstance(accounts, dict) else []
    )
    return f"saved account {', '.join(names)}" if names else None


def available_backends() -> list[dict[str, Any]]:
    """Each backend kind with whether it can run here and, if not, why (no network calls)."""
    builds = [f"{d} {v}" for d in ("qiskit-aer", *GPU_BUILDS) if (v := _installed(d))]
    gpu = [b for b in builds if b.split()[0] in GPU_BUILDS]
    devices = f"CPU, or GPU where CUDA finds one ({gpu[0]})" if gpu else "CPU"
    aer = ", ".join(builds) or "qiskit-aer not installed"
    creds = credentials_source()
    runtime = f"qiskit-ibm-runtime {_installed('qiskit-ibm-runtime')} (supported: {RUNTIME_SUPPORTED})"
    return [
        {"name": "exact", "available": True, "detail": "numpy/scipy reference, no circuits"},
        {"name": "aer", "available": True, "detail": f"Aer statevector on {devices}; {aer}"},
        {"name": "aer-shots", "available": True, "detail": f"Aer SamplerV2, seeded shots; {aer}"},
        {
            "name": "fake:NAME",
            "available": True,
            "detail": f"qiskit-ibm-runtime's fake devices, e.g. {', '.join(CURRENT_FAKES[:4])}; {runtime}",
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
