"""Backend names, parsed once: ``exact``, ``aer``, ``aer-shots``, ``fake:NAME``, ``ibm[:NAME]``.

:func:`parse_backend` turns a name into a :class:`BackendName` (its kind and device); every
other module asks the parsed name, never the string. :func:`kind_of` gives the kind of a Qiskit
object a caller passes instead of a name. Pure Python: the command line checks names without
importing Qiskit.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from ..exceptions import InvalidType, InvalidValue

__all__ = [
    "BACKEND_NAMES",
    "CIRCUIT_KINDS",
    "DEVICE_KINDS",
    "fake_device_key",
    "RUNTIME_KINDS",
    "SAMPLING_KINDS",
    "BackendName",
    "kind_of",
    "parse_backend",
    "runner_name",
]

BACKEND_NAMES = "exact, aer, aer-shots, fake:NAME (e.g. fake:FakeFez), ibm or ibm:NAME"

SAMPLING_KINDS = frozenset({"aer-shots", "fake", "ibm", "backend", "sampler"})
"""Backends whose values come from shots."""
DEVICE_KINDS = frozenset({"fake", "ibm", "backend"})
"""Backends with a device Target: ISA circuits, a transpiler level, mitigation."""
RUNTIME_KINDS = frozenset({"fake", "ibm"})
"""Backends run through qiskit-ibm-runtime's primitives (twirling, dynamical decoupling)."""
CIRCUIT_KINDS = frozenset({"aer", "aer-shots", "fake", "ibm", "backend", "sampler", "estimator"})
"""Backends that run circuits (all but the exact reference)."""

_DEVICE = re.compile(r"[A-Za-z][A-Za-z0-9_.-]*")


@dataclass(frozen=True)
class BackendName:
    """A parsed backend name."""

    kind: str
    """``exact``, ``aer``, ``aer-shots``, ``fake`` or ``ibm``."""
    device: str | None = None
    """The fake device (``FakeFez``) or the IBM device (``ibm_fez``); None for ``ibm``: the
    least busy device."""

    def __str__(self) -> str:
        return self.kind if self.device is None else f"{self.kind}:{self.device}"

    @property
    def sampling(self) -> bool:
        """Whether its values come from shots."""
        return self.kind in SAMPLING_KINDS

    @property
    def is_device(self) -> bool:
        """Whether it runs ISA circuits for a device Target."""
        return self.kind in DEVICE_KINDS


def parse_backend(name: Any, what: str = "backend") -> BackendName:
    """The parsed form of ``name``.

    Raises:
        InvalidType: ``name`` is not a string.
        InvalidValue: it is no backend name (the message lists them).

    Example:
        >>> parse_backend("fake:FakeFez")
        BackendName(kind='fake', device='FakeFez')
        >>> str(parse_backend("ibm"))
        'ibm'

    """
    if not isinstance(name, str):
        raise InvalidType(f"{what} must be a backend name, got {type(name).__name__} {name!r}.")
    if name in ("exact", "aer", "aer-shots", "ibm"):
        return BackendName(name)
    kind, sep, device = name.partition(":")
    if sep and kind in ("fake", "ibm") and _DEVICE.fullmatch(device):
        return BackendName(kind, device)
    raise InvalidValue(f"{what}: unknown backend {name!r}; choose {BACKEND_NAMES}.")


def fake_device_key(name: str) -> str:
    """What a fake device is known by, however it is written: ``FakeFez``, ``fake_fez``,
    ``FakeFezV2`` and ``fez`` are all ``fez``.
    """
    n = name.lower().replace("_", "").replace("-", "")
    return n.removeprefix("fake").removesuffix("v2")


def runner_name(kind: str, device: str | None = None) -> str:
    """How a runner of ``kind`` on ``device`` is named: ``aer``, ``fake:FakeFez``, ``ibm``
    (the least busy device), ``ibm:ibm_fez``, ``backend:aer_simulator``.
    """
    return kind if device is None else f"{kind}:{device}"


def kind_of(obj: Any) -> str:
    """The kind of a Qiskit object passed as a backend: ``fake`` (a qiskit-ibm-runtime fake
    device), ``ibm`` (an IBM backend), ``backend`` (any other ``BackendV2``), ``sampler`` or
    ``estimator``.

    Raises:
        InvalidType: ``obj`` is none of these.

    """
    from qiskit.primitives import BaseEstimatorV2, BaseSamplerV2
    from qiskit.providers import BackendV2

    if isinstance(obj, BaseSamplerV2):
        return "sampler"
    if isinstance(obj, BaseEstimatorV2):
        return "estimator"
    if isinstance(obj, BackendV2):
        module = type(obj).__module__
        if module.startswith("qiskit_ibm_runtime.fake_provider"):
            return "fake"
        if module.startswith("qiskit_ibm_runtime"):
            return "ibm"
        return "backend"
    raise InvalidType(
        "a backend must be a name, a BackendV2, a BaseSamplerV2 or a BaseEstimatorV2, got "
        f"{type(obj).__name__}."
    )
