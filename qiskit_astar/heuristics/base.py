"""The heuristic protocol A* asks and the typed statistics a heuristic reports."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar, runtime_checkable

import numpy as np

from ..backends.usage import Usage
from ..exceptions import HeuristicError

if TYPE_CHECKING:
    from ..backends import Runner

__all__ = ["DeviceError", "Evaluations", "Heuristic", "HeuristicStats", "QuantumStats", "real_values"]

_T = TypeVar("_T")


class Evaluations:
    """What a quantum heuristic evaluated, batch by batch: nodes, parameter rows and values;
    and a diagnostic over all of them, recomputed only when new batches came in (never per
    batch, never twice for the same nodes).
    """

    def __init__(self) -> None:
        self._batches: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._memo: dict[str, tuple[int, Any]] = {}

    def add(self, nodes: np.ndarray, rows: np.ndarray, values: np.ndarray) -> None:
        """Record one batch."""
        self._batches.append((nodes, rows, values))

    @property
    def submitted(self) -> tuple[int, int]:
        """``(batches, rows)`` recorded so far."""
        return len(self._batches), sum(len(b[0]) for b in self._batches)

    def summarise(
        self, key: str, compute: Callable[[np.ndarray, np.ndarray, np.ndarray], _T], empty: _T
    ) -> _T:
        """``compute(nodes, rows, values)`` over every batch so far (``empty`` before the first),
        remembered under ``key`` until the next batch.
        """
        if not self._batches:
            return empty
        count, value = self._memo.get(key, (0, None))
        if count < len(self._batches):
            arrays = (np.concatenate([b[i] for b in self._batches]) for i in range(3))
            value = compute(*arrays)
            self._memo[key] = (len(self._batches), value)
        return value


@dataclass(frozen=True, kw_only=True)
class DeviceError:
    """How far a backend's heuristic values are from the exact ones, in units of the
    distance to the goal: ``|h_backend - h_exact| / d(n, g)`` over the evaluated nodes, beside
    the spread of ``h_exact / d(n, g)`` over the same nodes: the heuristic's own variation from
    node to node, which a larger device error washes out.
    """

    max: float
    """Largest over the nodes."""
    mean: float
    """Mean over the nodes."""
    spread: float
    """Standard deviation of ``h_exact / d(n, g)`` over the nodes."""

    @classmethod
    def between(cls, values: np.ndarray, exact: np.ndarray, graph: Any, nodes: np.ndarray) -> DeviceError:
        """The error of ``values`` against ``exact`` at ``nodes`` (the goal excluded)."""
        d = graph.distances_to_goal(nodes)
        keep = d > 0
        exact = np.asarray(exact)
        err = np.abs(np.asarray(values) - exact)[keep] / d[keep]
        if not err.size:
            return cls(max=0.0, mean=0.0, spread=0.0)
        return cls(max=float(err.max()), mean=float(err.mean()), spread=float(np.std(exact[keep] / d[keep])))

    def to_dict(self) -> dict[str, float]:
        """JSON-ready form."""
        return {"max": self.max, "mean": self.mean, "spread": self.spread}


@dataclass(frozen=True, kw_only=True)
class HeuristicStats:
    """Counts of what a heuristic did; all zero for a closed-form one."""

    backend: str | None = None
    """Backend name (quantum heuristics)."""
    usage: Usage = field(default_factory=Usage)
    """What its backend ran for it: jobs, circuits, shots, transpiles, times (all zero for a
    closed form)."""

    PUBLISHED_USAGE: ClassVar[dict[str, str]] = {"jobs": "jobs", "circuits": "circuits", "shots": "shots"}
    """The usage counts :meth:`to_dict` publishes: its key -> the :class:`Usage` field."""

    @property
    def jobs(self) -> int:
        """Primitive jobs submitted."""
        return self.usage.jobs

    @property
    def circuits(self) -> int:
        """Circuit executions (parameter rows run, per noise scale and calibration circuit)."""
        return self.usage.circuits

    @property
    def shots(self) -> int:
        """Shots taken in all, as the primitives returned them."""
        return self.usage.shots

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: the backend and its common counts first, then the class's own fields."""
        own = asdict(self)
        del own["usage"]
        counts = {key: getattr(self.usage, name) for key, name in self.PUBLISHED_USAGE.items()}
        return {"backend": own.pop("backend"), **counts, **own}


@dataclass(frozen=True, kw_only=True)
class QuantumStats(HeuristicStats):
    """What a heuristic's backend did, beside the common counts."""

    backend_settings: dict[str, Any]
    """The backend's own description (what produced the numbers)."""
    device_error: dict[str, float] | None = None
    """``{max, mean}`` of ``|h_backend - h_exact| / d(n, g)`` over the evaluated nodes, h_exact
    from the model's numpy reference, and ``spread``, the standard deviation of
    ``h_exact / d(n, g)`` over them; None on the exact backend."""

    PUBLISHED_USAGE: ClassVar[dict[str, str]] = {
        **HeuristicStats.PUBLISHED_USAGE,
        "transpiles": "transpiles",
        "transpile_cache_hits": "cache_hits",
        "transpile_seconds": "transpile_seconds",
        "run_seconds": "run_seconds",
        "resumed_jobs": "resumed_jobs",
        "retrieved_jobs": "retrieved_jobs",
        "qpu_seconds": "qpu_seconds",
        "qpu_pending_jobs": "qpu_pending",
    }

    @staticmethod
    def backend_fields(backend: Runner) -> dict[str, Any]:
        """The fields of this class read from ``backend``: its name, a snapshot of its usage
        (its totals so far) and its description.
        """
        return {
            "backend": backend.name,
            "usage": backend.usage.copy(),
            "backend_settings": backend.describe(),
        }


@runtime_checkable
class Heuristic(Protocol):
    """What A* needs from a heuristic: batched values towards the graph's goal."""

    name: str
    """Short name used in reports."""
    default_schedule: str
    """When A* asks for values unless told otherwise: ``eager``, ``lazy`` or ``frontier``."""

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Heuristic values of ``nodes`` (indices into the graph), shape ``(len(nodes),)``."""
        ...

    def stats(self) -> HeuristicStats:
        """Counts of what the heuristic did (jobs, circuits, shots, ...)."""
        ...


def real_values(given: Any, who: str) -> np.ndarray:
    """What ``who`` returned as float64, refused unless it is real numbers (a complex value
    would lose its imaginary part silently).

    Raises:
        HeuristicError: naming ``who`` and the dtype it returned.

    """
    raw = np.asarray(given)
    if raw.dtype.kind not in "biuf":
        raise HeuristicError(f"{who} returned values of dtype {raw.dtype}; they must be real numbers.")
    return raw.astype(np.float64)
