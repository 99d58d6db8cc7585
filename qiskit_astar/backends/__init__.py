"""Runners: the only code that transpiles and runs circuits.

:func:`get_backend` makes a :class:`Runner` from a name (:mod:`.registry`) or from a Qiskit
object (any ``BackendV2``: :mod:`.device`; a ``BaseSamplerV2`` or ``BaseEstimatorV2``:
:mod:`.primitives`); each is a context manager and runs a parametric template for a
``(N, P)`` array of parameter rows as ONE job with one PUB (:mod:`.base`). The template is
transpiled once per target (:mod:`.cache`); finished jobs can be kept on disk
(:mod:`.checkpoint`); what produced a number is recorded by content (:mod:`.provenance`);
:mod:`.resources` counts gates, estimates success and QPU time.
"""

from __future__ import annotations

import warnings
from typing import Any

from .base import Runner, Usage
from .cache import TranspileCache, default_cache_dir
from .checkpoint import JobCheckpoints
from .compact import CompactSampler
from .estimate import Estimate
from .exact import ExactBackend, Reference
from .registry import (
    BACKEND_NAMES,
    BackendConfig,
    available_backends,
    backend_record,
    get_backend,
    is_backend_object,
)

__all__ = [
    "BACKEND_NAMES",
    "BackendConfig",
    "CompactSampler",
    "Estimate",
    "ExactBackend",
    "JobCheckpoints",
    "Reference",
    "Runner",
    "TranspileCache",
    "Usage",
    "available_backends",
    "backend_record",
    "default_cache_dir",
    "get_backend",
    "is_backend_object",
]


def __getattr__(name: str) -> Any:
    """``Backend``: the deprecated name of :class:`Runner` (it collided with
    ``qiskit.providers.Backend``), kept for one release.
    """
    if name == "Backend":
        warnings.warn(
            "qiskit_astar.backends.Backend is deprecated: it is now called Runner (it is not a "
            "qiskit.providers.Backend); the old name goes in the next release.",
            DeprecationWarning,
            stacklevel=2,
        )
        return Runner
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
