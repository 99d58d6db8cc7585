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
    """Quantum time the service reported for its jobs (its job metrics; 0 locally), those
    whose usage it still reports as pending left out."""
    qpu_pending: int = 0
    """Jobs whose quantum time the service still reported as pending when their result came."""
    retrieved_jobs: int = 0
    """Jobs an earlier run submitted, found again on the service by their recorded id (not
    submitted again)."""

    def qpu_text(self) -> str:
        """The quantum time as a person reads it: pending usage said as pending, never as 0."""
        if self.qpu_pending and self.qpu_seconds == 0:
            return f"pending ({self.qpu_pending} job(s) not yet counted by the service)"
        pending = f" (+ {self.qpu_pending} job(s) still pending)" if self.qpu_pending else ""
        return f"{self.qpu_seconds:.1f} s{pending}"

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy."""
        return asdict(self)

    def copy(self) -> Usage:
        """A snapshot of the totals so far."""
        return replace(self)

    def since(self, earlier: Usage) -> Usage:
        """What was done after ``earlier`` (a :meth:`copy` of these totals)."""
        return Usage(**{f.name: getattr(self, f.name) - getattr(earlier, f.name) for f in fields(self)})
