"""The exit statuses of the ``qiskit-astar`` command (what each one means, in one place)."""

from __future__ import annotations

__all__ = ["EXIT_ERROR", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_MISMATCH", "EXIT_NO_PATH"]

EXIT_MISMATCH = 1
"""``scen``: some problems do not match the published optima (or have no path on our graph)."""
EXIT_ERROR = 2
"""A declared check refused the input (one line naming it)."""
EXIT_NO_PATH = 3
"""No path between start and goal."""
EXIT_INTERRUPTED = 130
"""Ctrl-C (SIGINT)."""
EXIT_INTERNAL = 70
"""An unexpected error (a bug): the traceback is printed. No other status means this."""
