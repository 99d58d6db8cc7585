"""What produced a number, by content: a Qiskit object's class, provider package and version,
options (never credentials), and a fingerprint of a ``Target``.

Two objects that share a name (two ``StatevectorSampler`` with other seeds, two backends
called ``fake_fez`` with other calibrations) describe themselves differently, so job
checkpoints, caches and resumed reproduction cells never mix their results.

Options are recorded from an allow-list of the option names Qiskit's, Aer's and
qiskit-ibm-runtime's primitives have (:data:`KNOWN_OPTIONS`), never by a deny-list: an option
of another name is left out of the record, and if it is set, the object is *undescribable*
(:func:`describable`): what it computed is never read back from a checkpoint, a cache or a
resumed cell, since two such objects could differ unseen. So is an object whose state we
cannot write down (a sampler seeded from a NumPy generator).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
from collections.abc import Mapping
from importlib import metadata
from typing import Any

import numpy as np

__all__ = [
    "KNOWN_OPTIONS",
    "backend_options",
    "describable",
    "mitigation_of",
    "object_options",
    "provenance",
    "target_fingerprint",
]

KNOWN_OPTIONS = frozenset(
    {
        # Qiskit's and Aer's primitives
        "default_shots", "default_precision", "seed", "seed_simulator", "options", "backend_options",
        "run_options", "abelian_grouping", "method", "device", "precision", "shots",
        "max_parallel_threads", "max_parallel_experiments", "max_parallel_shots", "fusion_enable",
        "fusion_threshold", "fusion_max_qubit", "runtime_parameter_bind_enable", "noise_model",
        "coupling_map", "basis_gates", "shot_branching_enable", "batched_shots_gpu",
        # qiskit-ibm-runtime's
        "resilience_level", "optimization_level", "max_execution_time", "dynamical_decoupling", "enable",
        "sequence_type", "extra_slack_distribution", "scheduling_method", "skip_reset_qubits",
        "execution", "init_qubits", "rep_delay", "scheduler_timing", "stretch_values", "meas_type",
        "twirling", "enable_gates", "enable_measure", "group", "num_randomizations",
        "shots_per_randomization", "strategy", "simulator", "angle_decimals", "layer_noise_model",
        "warn_absent", "experimental", "environment", "log_level", "job_tags", "private", "image",
        "resilience", "measure_mitigation", "measure_noise_learning", "pec_mitigation", "pec",
        "max_overhead", "noise_gain", "zne_mitigation", "zne", "amplifier", "noise_factors",
        "extrapolator", "extrapolated_noise_factors",
    }
)  # fmt: skip
"""Option names recorded; any other is left out (and makes the object undescribable if set)."""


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
        str(k): _jsonable(v, depth + 1) for k, v in items.items() if str(k) in KNOWN_OPTIONS and not _unset(v)
    }


def _hidden(value: Any, depth: int = 0) -> bool:
    """Whether ``value`` holds what the record leaves out: an option of an unknown name that is
    set, or an object it cannot write down by content.
    """
    if depth > 8:
        return True
    if value is None or _unset(value) or isinstance(value, bool | str | int | float | np.generic):
        return False
    if callable(getattr(value, "model_dump", None)) and not isinstance(value, type):
        return _hidden(value.model_dump(), depth + 1)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return _hidden({f.name: getattr(value, f.name, None) for f in dataclasses.fields(value)}, depth + 1)
    if isinstance(value, Mapping):
        return any(
            (str(k) not in KNOWN_OPTIONS and v not in (None, False, "", [], {}) and not _unset(v))
            or (str(k) in KNOWN_OPTIONS and _hidden(v, depth + 1))
            for k, v in value.items()
            if not str(k).startswith("_")
        )
    if isinstance(value, list | tuple | set | frozenset):
        return any(_hidden(v, depth + 1) for v in value)
    if callable(getattr(value, "to_dict", None)) or isinstance(getattr(value, "name", None), str):
        return False  # a noise model, a coupling map: written down by content or name
    return True


def describable(obj: Any) -> bool:
    """Whether :func:`object_options` writes down everything the object's results depend on
    (no set option of an unknown name, no object such as a NumPy ``Generator``).
    """
    values = {attr: getattr(obj, attr, None) for attr in ("default_shots", "default_precision", "seed")}
    options = getattr(obj, "options", None)
    if options is not None and not callable(options):
        values["options"] = options
    return not _hidden({k: v for k, v in values.items() if not callable(v)})


def _same(a: Any, b: Any) -> bool:
    try:
        return type(a) is type(b) and bool(a == b)
    except Exception:  # an array or an object without a truth value: compared by identity
        return a is b


def backend_options(backend: Any) -> tuple[dict[str, Any], bool]:
    """The options a caller changed on a ``BackendV2`` (those that differ from its class's
    defaults: ``AerSimulator(seed_simulator=1)`` gives ``{"seed_simulator": 1}``), JSON-ready
    and without credentials, and whether that record holds all of them (:func:`describable`).
    """
    try:
        current = dict(backend.options.items())
        defaults = dict(type(backend)._default_options().items())
    except Exception:  # no options object: nothing the caller could have changed
        return {}, True
    changed = {k: v for k, v in current.items() if k not in defaults or not _same(defaults[k], v)}
    return _mapping(changed, 0), not _hidden(changed)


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
