"""What produced a number, by content: a Qiskit object's class, provider package and version,
options (never credentials), and a fingerprint of a ``Target``.

Two objects that share a name (two ``StatevectorSampler`` with other seeds, two backends
called ``fake_fez`` with other calibrations) describe themselves differently, so job
checkpoints, caches and resumed reproduction cells never mix their results.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import re
from collections.abc import Mapping
from importlib import metadata
from typing import Any

import numpy as np

__all__ = ["mitigation_of", "object_options", "provenance", "target_fingerprint"]

_SECRET = re.compile(r"token|secret|password|passwd|api_?key|credential|auth", re.IGNORECASE)
"""Option names that may hold credentials: dropped, never recorded."""


@functools.cache
def _distributions() -> Mapping[str, list[str]]:
    return metadata.packages_distributions()


def provenance(obj: Any) -> dict[str, Any]:
    """``{"class": module.qualname, "package": distribution, "version": its version}`` of ``obj``."""
    cls = type(obj)
    top = cls.__module__.split(".")[0]
    dists = _distributions().get(top, [])
    package = dists[0] if dists else top
    try:
        version = metadata.version(package)
    except metadata.PackageNotFoundError:  # a class defined in a script or a test
        version = None
    return {"class": f"{cls.__module__}.{cls.__qualname__}", "package": package, "version": version}


def _unset(value: Any) -> bool:
    """qiskit-ibm-runtime's ``Unset`` sentinel (an option the caller left to the service)."""
    return type(value).__name__ == "UnsetType"


def _jsonable(value: Any, depth: int = 0) -> Any:
    """``value`` as JSON: scalars as they are, containers and dataclasses walked, other objects
    by their class (and a hash of ``to_dict()`` where they have one, e.g. a NoiseModel).
    """
    if depth > 8:
        return f"<{type(value).__name__}>"
    if value is None or isinstance(value, (bool, str, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, np.generic):
        return _jsonable(value.item(), depth)
    if callable(getattr(value, "model_dump", None)) and not isinstance(value, type):  # pydantic (runtime)
        return _mapping(value.model_dump(), depth)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        pairs = ((f.name, getattr(value, f.name, None)) for f in dataclasses.fields(value))
        return _mapping(dict(pairs), depth)
    if isinstance(value, Mapping):
        return _mapping(value, depth)
    if isinstance(value, (list, tuple, set, frozenset)):
        items = [_jsonable(v, depth + 1) for v in value]
        return sorted(items, key=str) if isinstance(value, (set, frozenset)) else items
    name = getattr(value, "name", None)
    if callable(getattr(value, "to_dict", None)):
        try:
            text = json.dumps(value.to_dict(), sort_keys=True, default=str)
            return {"type": type(value).__name__, "sha256": hashlib.sha256(text.encode()).hexdigest()[:16]}
        except Exception:  # a to_dict() that needs arguments or fails: the class alone
            pass
    if isinstance(name, str):
        return {"type": type(value).__name__, "name": name}
    return f"<{type(value).__name__}>"


def _mapping(items: Mapping[Any, Any], depth: int) -> dict[str, Any]:
    return {
        str(k): _jsonable(v, depth + 1)
        for k, v in items.items()
        if not str(k).startswith("_") and not _SECRET.search(str(k)) and not _unset(v)
    }


def object_options(obj: Any) -> dict[str, Any]:
    """The settings a primitive or backend carries, JSON-ready and without credentials: its
    ``options`` and the ``default_shots``, ``default_precision`` and ``seed`` that primitives
    without an options object hold.
    """
    out: dict[str, Any] = {}
    for attr in ("default_shots", "default_precision", "seed"):
        value = getattr(obj, attr, None)
        if value is not None and not callable(value):
            out[attr] = _jsonable(value)
    options = getattr(obj, "options", None)
    if options is not None and not callable(options):
        out["options"] = _jsonable(options)
    return out


def mitigation_of(options: Mapping[str, Any]) -> dict[str, Any]:
    """The error mitigation that ``object_options(...)`` show as switched on: a resilience
    level, twirling, dynamical decoupling, measurement or ZNE settings.
    """
    opts = options.get("options", {}) if isinstance(options.get("options"), Mapping) else {}
    out: dict[str, Any] = {}
    if opts.get("resilience_level") not in (None, 0):
        out["resilience_level"] = opts["resilience_level"]
    for section in ("twirling", "dynamical_decoupling", "resilience"):
        found = opts.get(section)
        if not isinstance(found, Mapping):
            continue
        switches = [v for k, v in found.items() if k.startswith("enable") or k.endswith("_mitigation")]
        if any(v is True for v in switches):  # a section's settings matter only when it is on
            out[section] = {k: v for k, v in found.items() if v not in (None, False, {}, [])}
    return out


def target_fingerprint(target: Any) -> str:
    """SHA-256 (16 hex digits) of a ``Target``'s content: its qubits, ``dt``, every instruction's
    name, parameters and qubit tuples with their error and duration.
    """
    parts: list[Any] = [target.num_qubits, target.dt]
    for name in sorted(target.operation_names):
        op = target.operation_from_name(name)
        params = [str(p) for p in getattr(op, "params", [])] if not isinstance(op, type) else ["class"]
        props = []
        for qargs, p in (target[name] or {}).items():
            props.append(
                [
                    list(qargs) if qargs is not None else None,
                    None if p is None else p.error,
                    None if p is None else p.duration,
                ]
            )
        props.sort(key=str)
        parts.append([name, params, props])
    text = json.dumps(parts, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
