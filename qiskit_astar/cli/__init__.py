"""The ``qiskit-astar`` command: :func:`main` parses (:mod:`.parser`) and dispatches (:mod:`.commands`)."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from ..exceptions import NoPathError, QiskitAStarError
from .commands import COMMANDS
from .parser import EXIT_ERROR, build_parser

__all__ = ["EXIT_ERROR", "EXIT_NO_PATH", "main"]

EXIT_NO_PATH = 3


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; return its exit status (0 ok, 2 bad input, 3 no path)."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a one-line usage error
        return int(exc.code or 0)
    try:
        return COMMANDS[args.command](args)
    except NoPathError as exc:
        print(f"qiskit-astar: no path: {exc}", file=sys.stderr)
        return EXIT_NO_PATH
    except (QiskitAStarError, ValueError, TypeError, OSError, ImportError) as exc:
        print(f"qiskit-astar: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("qiskit-astar: interrupted", file=sys.stderr)
        return 130
