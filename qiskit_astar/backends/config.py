""":class:`BackendConfig`: which backend, with which settings, each declared once with the
backend kinds it applies to (pure Python: nothing here imports Qiskit).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ..params import Context, Scope, check_fields, declared, setting
from .names import (
    CIRCUIT_KINDS,
    DEVICE_KINDS,
    RUNTIME_KINDS,
    SAMPLING_KINDS,
    BackendName,
    parse_backend,
)

__all__ = ["DD_SEQUENCES", "DEFAULT_SHOTS", "MAX_SHOTS", "MITIGATIONS", "BackendConfig"]

MAX_SHOTS = 1_000_000
"""Most shots per circuit a runner takes."""

DEFAULT_SHOTS = 1024
"""Shots per row on a sampling backend when none are given."""

DD_SEQUENCES = ("XX", "XpXm", "XY4")
"""Dynamical-decoupling sequences of qiskit-ibm-runtime."""

MITIGATIONS = ("none", "readout", "zne", "both")
"""What a device runner does to its sampled estimates (:mod:`.mitigation`)."""

_SAMPLING = Scope(backends=SAMPLING_KINDS, label="sampling backends")
_SEEDED = Scope(backends=SAMPLING_KINDS - {"sampler"}, label="backends we seed")
_DEVICES = Scope(backends=DEVICE_KINDS | {"sampler", "estimator"}, label="devices")
_MITIGATED = Scope(backends=SAMPLING_KINDS, label="sampling backends")
_RUNTIME = Scope(backends=RUNTIME_KINDS, label="qiskit-ibm-runtime devices")
_IBM = Scope(backends=frozenset({"ibm"}), label="IBM Quantum")
_FAKE = Scope(backends=frozenset({"fake"}), label="fake devices")
_AER = Scope(backends=frozenset({"aer", "aer-shots"}), label="Aer")
_CIRCUITS = Scope(backends=CIRCUIT_KINDS, label="circuit backends")


@dataclass(frozen=True, kw_only=True)
class BackendConfig:
    """Which backend, with which settings: everything that produced a backend's numbers.

    Each setting applies to some kinds of backend only (its declaration says which); one
    given for another kind is refused, naming it, since it would change nothing.
    """

    name: str = setting("aer", kind="text", help="exact, aer, aer-shots, fake:NAME or ibm[:NAME]")
    """One of :data:`~qiskit_astar.backends.BACKEND_NAMES`."""
    shots: int | None = setting(
        None,
        kind="int",
        low=1,
        high=MAX_SHOTS,
        optional=True,
        unit="shots",
        applies=_SAMPLING,
        help=f"shots per circuit on sampling backends (default {DEFAULT_SHOTS})",
    )
    """Shots per row on sampling backends (None: 1024)."""
    seed: int | None = setting(
        0,
        kind="int",
        low=0,
        high=2**32 - 1,
        optional=True,
        applies=_SEEDED,
        cli=False,
        help="simulator and transpiler seed",
    )
    """Simulator and transpiler seed (None: unseeded)."""
    optimization_level: int | None = setting(
        None,
        kind="int",
        low=0,
        high=3,
        optional=True,
        applies=_DEVICES,
        help="transpiler level for devices (default 2)",
    )
    """Transpiler level for devices, 0-3 (None: 2)."""
    device: str = setting("CPU", choices=("CPU", "GPU"), applies=_AER, cli=False, help="Aer's device")
    """Aer's device: CPU or GPU."""
    resilience_level: int | None = setting(
        None,
        kind="int",
        low=0,
        high=2,
        optional=True,
        applies=_IBM.also(excludes=("mitigation",), planner="estimates"),
        help="IBM Estimator resilience level 0-2 (IBM's own mitigation of expectation values)",
    )
    """IBM Estimator resilience level 0-2 (for planners whose heuristic asks for expectation
    values: QAOA-A*; CQRW-A* reads probabilities, which no Estimator gives)."""
    twirling: bool = setting(False, applies=_RUNTIME, help="gate and measurement twirling")
    """Gate and measurement twirling (qiskit-ibm-runtime devices)."""
    dd: str | None = setting(
        None,
        kind="choice",
        choices=DD_SEQUENCES,
        optional=True,
        applies=_RUNTIME,
        help="dynamical decoupling sequence (XX, XpXm, XY4)",
    )
    """Dynamical decoupling sequence (qiskit-ibm-runtime devices: XX, XpXm, XY4)."""
    session: bool = setting(False, applies=_IBM, help="one IBM Session instead of a Batch")
    """One IBM Session instead of a Batch."""
    resubmit_failed: bool = setting(
        False,
        applies=_IBM,
        effect="output",
        help="on a resumed run, submit again the recorded jobs that failed or were cancelled",
    )
    """On a resumed run, submit again the jobs the run folder records that failed or were
    cancelled on the service (by default such a job is reported by its id and nothing is
    submitted)."""
    cache_dir: str | None = setting(
        None,
        effect="output",
        kind="path",
        optional=True,
        applies=_CIRCUITS,
        help="cache folder (default $QISKIT_ASTAR_CACHE_DIR or the user cache)",
    )
    """Cache folder (transpiled templates go to its ``transpiled/``); None: the user cache."""
    disk_cache: bool = setting(
        True, applies=_CIRCUITS, cli=False, effect="output", help="keep transpiled templates on disk"
    )
    """Keep transpiled templates on disk."""
    checkpoint_dir: str | None = setting(
        None,
        kind="path",
        optional=True,
        cli=False,
        effect="output",
        help="keep each finished job's results here",
    )
    """Keep each finished job's results here (``--run-dir``)."""
    max_rows: int | None = setting(
        None,
        effect="run",
        kind="int",
        low=1,
        high=10_000_000,
        optional=True,
        cli=False,
        help="rows per job; larger batches become several jobs",
    )
    """Rows per job; larger batches become several jobs."""
    noise_scale: float = setting(
        1.0,
        low=0,
        high=10,
        applies=_FAKE,
        help="every error rate of the fake device's noise model times this, 0-10",
    )
    """``fake:NAME`` only: every error rate of the device's noise model times this, and T1,
    T2 divided by it (0: no noise; 2: a device twice as noisy), in [0, 10]. It scales the
    compacted simulation's noise model, with twirling and dd as without."""
    mitigation: str | None = setting(
        None,
        kind="choice",
        choices=MITIGATIONS,
        optional=True,
        applies=_MITIGATED,
        help="readout (M3), zne (two-qubit gate folding at 1, 3, 5, Richardson extrapolation) or both",
    )
    """Sampling backends: ``readout`` (M3), ``zne`` (two-qubit gate folding, scales 1, 3, 5,
    Richardson extrapolation), ``both``, or None / ``none``: see :mod:`.mitigation`. Applied
    around whatever samples, IBM hardware included (where ``resilience_level`` asks IBM's own
    Estimator instead)."""

    def __post_init__(self) -> None:
        parsed = parse_backend(self.name, "BackendConfig.name")
        if self.mitigation == "none":
            object.__setattr__(self, "mitigation", None)
        check_fields(self, Context(backend=parsed.kind, backend_text=f"backend {self.name!r}"))

    @property
    def parsed(self) -> BackendName:
        """The parsed name (its kind and device)."""
        return parse_backend(self.name)

    @property
    def is_device(self) -> bool:
        """Whether the name is a device: ``fake:NAME`` (its ISA and noise model) or ``ibm[:NAME]``."""
        return self.parsed.is_device

    @property
    def sampled_shots(self) -> int | None:
        """The shots a sampling backend takes per row (the default when none were given)."""
        if not self.parsed.sampling:
            return None
        return DEFAULT_SHOTS if self.shots is None else self.shots

    def to_dict(self) -> dict[str, Any]:
        """The settings, JSON-ready (reproduction cells record them)."""
        return asdict(self)


BACKEND_PARAMS = declared(BackendConfig)
"""The declarations of :class:`BackendConfig`'s fields."""

SETTING = {p.name: p for p in BACKEND_PARAMS}
"""The same declarations by name: the runners check their own arguments with them."""
