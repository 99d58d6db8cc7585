"""Runners: the only code that transpiles and runs circuits.

:func:`get_backend` makes a :class:`Runner` from a name (:mod:`.registry`) or from a Qiskit
object (any ``BackendV2``: :mod:`.device`; a ``BaseSamplerV2`` or ``BaseEstimatorV2``:
:mod:`.primitives`); each is a context manager and runs a parametric template for a
``(N, P)`` array of parameter rows as ONE job with one PUB (:mod:`.base`). The template is
transpiled once per target (:mod:`.cache`); finished jobs can be kept on disk
(:mod:`.checkpoint`); what produced a number is recorded by content (:mod:`.provenance`);
:mod:`.resources` counts gates, estimates success and QPU time; :mod:`.timing` measures a
dry run's local time.

The names are imported on first use, and Qiskit with the first that needs it: the settings
(:mod:`.config`, :mod:`.names`) and the accounting (:mod:`.usage`) need none.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .available import available_backends
    from .base import Runner
    from .cache import TranspileCache, default_cache_dir
    from .checkpoint import JobCheckpoints
    from .compact import CompactSampler
    from .config import BackendConfig
    from .estimate import Estimate
    from .exact import ExactBackend, Reference
    from .names import BACKEND_NAMES
    from .registry import backend_record, get_backend, is_backend_object
    from .resources import JobPlan, device_report, job_plan, template_report
    from .timing import LocalTime, measured_local_time
    from .usage import Usage

__all__ = [
    "BACKEND_NAMES",
    "BackendConfig",
    "CompactSampler",
    "Estimate",
    "ExactBackend",
    "JobCheckpoints",
    "JobPlan",
    "LocalTime",
    "Reference",
    "Runner",
    "TranspileCache",
    "Usage",
    "available_backends",
    "backend_record",
    "default_cache_dir",
    "device_report",
    "get_backend",
    "is_backend_object",
    "job_plan",
    "measured_local_time",
    "template_report",
]

_getattr, __dir__ = lazy_exports(
    __name__,
    {
        "BACKEND_NAMES": ".names",
        "BackendConfig": ".config",
        "CompactSampler": ".compact",
        "Estimate": ".estimate",
        "ExactBackend": ".exact",
        "JobCheckpoints": ".checkpoint",
        "JobPlan": ".resources",
        "LocalTime": ".timing",
        "Reference": ".exact",
        "Runner": ".base",
        "TranspileCache": ".cache",
        "Usage": ".usage",
        "available_backends": ".available",
        "backend_record": ".registry",
        "default_cache_dir": ".cache",
        "device_report": ".resources",
        "get_backend": ".registry",
        "is_backend_object": ".registry",
        "job_plan": ".resources",
        "measured_local_time": ".timing",
        "template_report": ".resources",
    },
)


def __getattr__(name: str) -> Any:
    """A public name, imported on first use; ``Backend``: the deprecated name of
    :class:`Runner` (it collided with ``qiskit.providers.Backend``), kept for one release.
    """
    if name == "Backend":
        warnings.warn(
            "qiskit_astar.backends.Backend is deprecated: it is now called Runner (it is not a "
            "qiskit.providers.Backend); the old name goes in the next release.",
            DeprecationWarning,
            stacklevel=2,
        )
        return _getattr("Runner")
    return _getattr(name)
