"""What a runner did, as running totals: jobs, PUBs, rows, circuits, shots, transpiles and
their times. Plain numbers, so a plan's result holds them without importing Qiskit.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace
from typing import Any

__all__ = ["Usage"]


@dataclass
class Usage:
    """Running totals of what a runner did (accumulated over its lifetime)."""

    jobs: int = 0
    """Primitive jobs submitted."""
    pubs: int = 0
    """PUBs in those jobs."""
    rows: int = 0
    """Parameter rows bound."""
    circuits: int = 0
    """Circuit executions (one per row, per noise scale, per calibration circuit)."""
    shots: int = 0
    """Shots taken in all."""
    transpiles: int = 0
    """Templates transpiled (cache misses)."""
    cache_hits: int = 0
    """Templates found in the transpile cache."""
    transpile_seconds: float = 0.0
    """Time spent transpiling or loading transpiled templates."""
    run_seconds: float = 0.0
    """Time spent in jobs (submission to result)."""
    resumed_jobs: int = 0
    """Jobs whose results were read from checkpoints instead of being submitted."""
    qpu_seconds: float = 0.0
    """Quantum time the service reported for its jobs (``job.usage()``; 0 locally)."""

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy."""
        return asdict(self)

    def copy(self) -> Usage:
        """A snapshot of the totals so far."""
        return replace(self)

    def since(self, earlier: Usage) -> Usage:
        """What was done after ``earlier`` (a :meth:`copy` of these totals)."""
        return Usage(**{f.name: getattr(self, f.name) - getattr(earlier, f.name) for f in fields(self)})
