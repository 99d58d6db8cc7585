"""What every quantum heuristic shares: :class:`QuantumHeuristic`.

A quantum heuristic maps a batch of nodes to parameter rows of its model's template, runs
them on a backend in one call, and turns the results into values. The base class does the
rest the same way for QAOA-A*, CQRW-A* and a plugin's heuristic: the type checks, the goal
(``h(goal) = 0``, never sent to the backend), the record of what was evaluated, the device
error against the model's exact values, and the statistics.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from dataclasses import fields
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .. import backends
from ..exceptions import HeuristicError, InvalidType
from ..models.model import Model
from .base import DeviceError, Evaluations, QuantumStats, real_values

if TYPE_CHECKING:
    from ..backends import Runner

__all__ = ["QuantumHeuristic"]


class QuantumHeuristic(abc.ABC):
    """Base of the heuristics whose values come from circuits run on a backend.

    Subclasses set :attr:`name`, :attr:`model_type` and :attr:`stats_type`, and implement
    :meth:`rows` (nodes to parameter rows), :meth:`values` (one backend call for a batch) and
    :meth:`exact_values` (the same values from the model's numpy reference, for the device
    error; asked only where the model has one); :meth:`stats_fields` adds their own statistics.
    Construction runs nothing.
    """

    name: str = ""
    """Short name used in reports."""
    default_schedule: str = "frontier"
    """Few jobs, rows close to lazy's (``benchmarks/bench_schedules.py``)."""
    model_type: ClassVar[type[Any]] = Model
    """The model class the heuristic reads (any :class:`~qiskit_astar.models.Model`)."""
    stats_type: ClassVar[type[QuantumStats]] = QuantumStats
    """The statistics class :meth:`stats` returns."""

    def __init__(self, model: Any, backend: Runner) -> None:
        cls = type(self).__name__
        if not isinstance(model, self.model_type):
            raise InvalidType(
                f"{cls}() model must be a {self.model_type.__name__}, got {type(model).__name__}."
            )
        if not isinstance(backend, backends.Runner):
            raise InvalidType(f"{cls}() backend must be a Runner, got {type(backend).__name__}.")
        self.model: Any = model
        self.backend: Runner = backend
        self.graph: Any = self.model.graph
        self.config: Any = self.model.config
        self._evaluated = Evaluations()

    def evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Values of ``nodes``: one backend call for those off the goal, 0 at the goal."""
        nodes_arr = np.asarray(nodes, dtype=np.intp)
        out = np.zeros(len(nodes_arr))
        todo = nodes_arr != self.graph.goal
        if todo.any():
            batch = nodes_arr[todo]
            rows = real_values(self.rows(batch), f"{type(self).__name__}.rows()")
            width = self.model.template.num_parameters
            if rows.shape != (len(batch), width) or not np.isfinite(rows).all():
                raise HeuristicError(
                    f"{type(self).__name__}.rows() returned {rows.shape} rows for {len(batch)} nodes of a "
                    f"{width}-parameter template; they must be finite numbers, one row per node."
                )
            values = real_values(self.values(batch, rows), f"{type(self).__name__}.values()")
            if values.shape != (len(batch),) or not np.isfinite(values).all():
                raise HeuristicError(
                    f"{type(self).__name__}.values() returned values of shape {values.shape} for "
                    f"{len(batch)} nodes; they must be finite numbers, one per node."
                )
            out[todo] = values
            self._evaluated.add(batch, rows, out[todo])
        return out

    @abc.abstractmethod
    def rows(self, nodes: np.ndarray) -> np.ndarray:
        """Parameter rows of the model's template for ``nodes`` (none of them the goal)."""

    @abc.abstractmethod
    def values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The heuristic's values of ``nodes`` from one backend call on ``rows``."""

    @abc.abstractmethod
    def exact_values(self, nodes: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The values an ideal device would give: the model's numpy reference of the template
        (asked only where the model has ``reference_probabilities``; without one the heuristic
        reports no device error).
        """

    @property
    def submitted(self) -> tuple[int, int]:
        """``(calls, rows)`` sent to the backend so far (the goal is never sent)."""
        return self._evaluated.submitted

    def summarise(self, key: str, compute: Any, empty: Any) -> Any:
        """``compute(nodes, rows, values)`` over every node evaluated so far, once per new batch."""
        return self._evaluated.summarise(key, compute, empty)

    def device_error(self) -> DeviceError | None:
        """For a circuit backend, ``|h_backend - h_exact| / d(n, g)`` over the nodes evaluated so
        far; None on the exact backend. Computed once, when asked, never per batch.
        """
        has_reference = callable(getattr(self.model, "reference_probabilities", None))
        if not self.backend.runs_circuits or not has_reference:
            return None

        def against_exact(nodes: np.ndarray, rows: np.ndarray, values: np.ndarray) -> DeviceError:
            return DeviceError.between(values, self.exact_values(nodes, rows), self.graph, nodes)

        return self.summarise("device_error", against_exact, None)

    def stats_fields(self) -> dict[str, Any]:
        """The subclass's own statistics (the fields :attr:`stats_type` adds)."""
        return {}

    def stats(self) -> QuantumStats:
        """The backend's counts, the device error and :meth:`stats_fields`, as :attr:`stats_type`."""
        error = self.device_error()
        common = {**QuantumStats.backend_fields(self.backend), "device_error": error and error.to_dict()}
        names = {f.name for f in fields(self.stats_type)}
        return self.stats_type(**{k: v for k, v in common.items() if k in names}, **self.stats_fields())
