"""The contract between a quantum planner's model and the rest of the package: :class:`Model`.

A model maps graph nodes to parameter *rows* of one template circuit (its heuristic's
``rows(nodes)`` asks it). The runner binds a row's column ``c`` to the template parameter
``model.parameters[c]``: the order is the
model's, declared once, so a template whose parameters Qiskit sorts into another order
(``QuantumCircuit.parameters`` is sorted by name: ``phi`` before ``theta``) is still bound as
the model meant. A model whose template has one parameter, or none, need not declare it.

:func:`check_model` holds the contract where a model is built (at registration, for a probe
graph, and at every plan), so a plugin that breaks it is refused naming what it lacks before
anything runs, instead of failing inside a backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from qiskit import QuantumCircuit
    from qiskit.circuit import Parameter

__all__ = ["COLUMNS", "ExactModel", "Model", "ModelError", "check_model", "row_parameters"]

COLUMNS = "qiskit_astar.columns"
"""The template metadata key that records a model's column order (parameter names) for the
runners, which see only the template."""


class ModelError(TypeError):
    """A model breaks the contract of :class:`Model` (what it lacks is in the message)."""


@runtime_checkable
class Model(Protocol):
    """What a quantum planner's model provides (``QAOAModel``, ``CQRWModel``, a plugin's)."""

    @property
    def graph(self) -> Any:
        """The :class:`~qiskit_astar.graph.Graph` it was built for."""
        ...

    @property
    def config(self) -> Any:
        """The planner's config it was built with."""
        ...

    @property
    def template(self) -> QuantumCircuit:
        """The parametric circuit every row binds, columns in :func:`row_parameters` order."""
        ...


@runtime_checkable
class ExactModel(Model, Protocol):
    """A model the ``exact`` backend can run: it has the template's numpy reference."""

    def reference_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """The template's ideal measurement probabilities ``(len(rows), 2**num_qubits)``."""
        ...


def row_parameters(model: Any) -> tuple[Parameter, ...]:
    """The template parameters of the columns of ``model.rows()``: ``model.parameters`` where
    declared, else ``template.parameters`` (a template of at most one parameter).
    """
    declared = getattr(model, "parameters", None)
    return tuple(model.template.parameters if declared is None else declared)


def check_model(model: Any, *, exact: bool) -> None:
    """Refuse ``model`` unless it provides :class:`Model` (and :class:`ExactModel` when
    ``exact``), and, if its template has more than one parameter, declares ``parameters``
    naming each of them once; then record the column order on the template's metadata.

    Raises:
        ModelError: what the model lacks, in one line.

    """
    from qiskit import QuantumCircuit  # the check of a model's circuit: a quantum planner's plans only
    from qiskit.circuit import Parameter

    kind = type(model).__name__
    template = getattr(model, "template", None)
    if not isinstance(template, QuantumCircuit):
        raise ModelError(f"its model {kind} has no template QuantumCircuit (got {type(template).__name__}).")
    for name in ("graph", "config"):
        if not hasattr(model, name):
            raise ModelError(f"its model {kind} has no {name} attribute (the heuristic reads it).")
    if exact and not callable(getattr(model, "reference_probabilities", None)):
        raise ModelError(
            f"its model {kind} has no reference_probabilities(rows), which the exact backend and the "
            "device error need; add it, or declare the planner with exact=False."
        )
    names = [p.name for p in template.parameters]
    declared = getattr(model, "parameters", None)
    if declared is None:
        if len(names) > 1:
            raise ModelError(
                f"its model {kind}'s template has {len(names)} parameters ({', '.join(names)}, in "
                "Qiskit's order, sorted by name) and the model does not say which column of rows() "
                "binds which: declare model.parameters, the template's Parameters in column order."
            )
        return
    if not isinstance(declared, Sequence) or not all(isinstance(p, Parameter) for p in declared):
        raise ModelError(f"its model {kind}'s parameters must be a sequence of the template's Parameters.")
    given = [p.name for p in declared]
    if sorted(given) != sorted(names):
        raise ModelError(
            f"its model {kind}'s parameters ({', '.join(given) or 'none'}) must name each parameter of "
            f"its template ({', '.join(names) or 'none'}) once."
        )
    if given != [p.name for p in template.parameters]:
        template.metadata = {**(template.metadata or {}), COLUMNS: given}
