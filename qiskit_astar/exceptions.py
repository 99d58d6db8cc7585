"""The package's exception hierarchy, by origin.

Every failure raised on purpose by :mod:`qiskit_astar` derives from :class:`QiskitAStarError`,
so a caller can catch one type. What a failure means depends on who caused it:

- :class:`InputError`: a declared check refused the caller's input (a value, a file, a
  missing optional package) and says which. Its subclasses for values and types also derive
  from ``ValueError`` and ``TypeError``, as Python's conventions ask. The command line exits
  with status 2 and one line.
- :class:`PluginError`: a planner from another distribution failed; the message names it.
  Also status 2: the fix is in the plugin, not here.
- :class:`BackendError`: a backend is unknown, unavailable, or one of its jobs failed.
- :class:`NoPathError`: start and goal are not connected (status 3).
- :class:`HeuristicError`: a heuristic broke its contract (values that are not finite
  numbers, the wrong shape). From a plugin or a heuristic object of the caller's it becomes
  the caller's error; from one of ours it is our bug.

Anything else that escapes (a ``KeyError``, a NumPy or SciPy error) is a bug of ours: the
command line prints its traceback and exits with status 70, never 2.
"""

from __future__ import annotations

__all__ = [
    "BackendError",
    "EnvironmentError_",
    "FileAccessError",
    "FileFormatError",
    "GraphError",
    "HeuristicError",
    "InputError",
    "InvalidType",
    "InvalidValue",
    "JobsInterrupted",
    "MissingDependency",
    "NoPathError",
    "PluginError",
    "QiskitAStarError",
    "first_line",
]


def first_line(value: object, default: str = "no reason given") -> str:
    """The first line of ``value``'s text (an exception's message, a service's reason), or
    ``default`` when it has none: how a one-line error quotes what another library said.
    """
    text = str(value).strip() if value is not None else ""
    return text.splitlines()[0] if text else default


class QiskitAStarError(Exception):
    """Base class of every error raised by qiskit_astar."""


class InputError(QiskitAStarError):
    """A declared check refused the caller's input; the message names what and which."""


class InvalidValue(InputError, ValueError):
    """A value is outside what its parameter declares (range, choices, where it applies)."""


class InvalidType(InputError, TypeError):
    """A value has a type its parameter does not take."""


class FileFormatError(InputError, ValueError):
    """A file (or a stored record) does not hold what its format declares; the message names
    the file, the line or field, and what is wrong.
    """


class FileAccessError(InputError, OSError):
    """A file or folder the caller named cannot be read or written (missing, a folder where a
    file was expected, no permission, a full disk); the message names it and why.
    """


class MissingDependency(InputError, ImportError):
    """An optional package that a requested feature needs is not installed (the message says
    which extra to install).
    """


class EnvironmentError_(InputError, ValueError):
    """An environment (bounds, obstacles, start, goal or a file describing them) is invalid."""


class GraphError(InputError, ValueError):
    """A graph cannot be built with the requested settings."""


class NoPathError(QiskitAStarError):
    """No path joins start and goal in the graph (like networkx's ``NetworkXNoPath``)."""


class BackendError(QiskitAStarError):
    """A backend is unknown, unavailable, or one of its jobs failed."""


class PluginError(QiskitAStarError):
    """A planner from another distribution failed while it was loaded, checked or run."""


class HeuristicError(QiskitAStarError):
    """A heuristic returned values that break its contract (shape, finiteness, sign)."""


class JobsInterrupted(KeyboardInterrupt):
    """Ctrl-C while jobs on a service were running: the message names each by id and says
    what became of it (cancelled, or left running for ``--resume`` to fetch).
    """
