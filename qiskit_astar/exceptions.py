"""The package's exception hierarchy.

Every domain failure raised by :mod:`qiskit_astar` derives from :class:`QiskitAStarError`, so a
caller can catch one type. Bad values of plain arguments raise :class:`ValueError` or
:class:`TypeError` as usual in Python; the classes below that also derive from ``ValueError``
are the ones a user fixes by changing their input.
"""

from __future__ import annotations

__all__ = [
    "BackendError",
    "EnvironmentError_",
    "GraphError",
    "NoPathError",
    "QiskitAStarError",
]


class QiskitAStarError(Exception):
    """Base class of every error raised by qiskit_astar."""


class EnvironmentError_(QiskitAStarError, ValueError):  # noqa: N801 - builtin name is taken
    """An environment (bounds, obstacles, start, goal or a file describing them) is invalid."""


class GraphError(QiskitAStarError, ValueError):
    """A graph cannot be built with the requested settings."""


class NoPathError(QiskitAStarError):
    """No path joins start and goal in the graph (like networkx's ``NetworkXNoPath``)."""


class BackendError(QiskitAStarError):
    """A backend is unknown, unavailable, or one of its jobs failed."""
