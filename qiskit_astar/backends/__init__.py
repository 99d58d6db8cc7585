"""Backends: the only code that transpiles and runs circuits (SPEC 7).

:func:`get_backend` makes one by name (:mod:`.registry`); each is a context manager and runs
a parametric template for a ``(N, P)`` array of parameter rows as ONE job with one PUB
(:mod:`.base`). The template is transpiled once per target (:mod:`.cache`); finished jobs
can be kept on disk (:mod:`.checkpoint`); :mod:`.resources` counts gates, estimates success
and QPU time.
"""

from __future__ import annotations

from .base import Backend, Usage
from .cache import TranspileCache, default_cache_dir
from .checkpoint import JobCheckpoints
from .estimate import Estimate
from .exact import ExactBackend, Reference
from .registry import BACKEND_NAMES, BackendConfig, available_backends, get_backend

__all__ = [
    "BACKEND_NAMES",
    "Backend",
    "BackendConfig",
    "Estimate",
    "ExactBackend",
    "JobCheckpoints",
    "Reference",
    "TranspileCache",
    "Usage",
    "available_backends",
    "default_cache_dir",
    "get_backend",
]
