"""The ``qiskit-astar`` command: :func:`main` parses (:mod:`.parser`) and dispatches (:mod:`.commands`)."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence

from ..exceptions import NoPathError, QiskitAStarError
from .commands import COMMANDS
from .parser import EXIT_ERROR, build_parser

__all__ = ["EXIT_ERROR", "EXIT_NO_PATH", "main"]

EXIT_NO_PATH = 3


def _flags(parser: argparse.ArgumentParser) -> dict[str, str]:
    """Python parameter names with an underscore (``batch_rows``) -> the flag that sets them
    (``--batch-rows``), over every subcommand: library errors name parameters, the CLI flags.
    """
    out: dict[str, str] = {}
    stack = [parser]
    while stack:
        p = stack.pop()
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                stack.extend(action.choices.values())
            elif "_" in action.dest and action.option_strings:
                out[action.dest] = max(action.option_strings, key=len)
    return out


def _in_flags(message: str, flags: dict[str, str]) -> str:
    """``message`` with each parameter name that the CLI sets through a flag written as that flag."""
    return re.sub(r"\b[a-z]+(?:_[a-z]+)+\b", lambda m: flags.get(m.group(0), m.group(0)), message)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; return its exit status (0 ok, 2 bad input, 3 no path)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a one-line usage error
        return int(exc.code or 0)
    try:
        return COMMANDS[args.command](args)
    except NoPathError as exc:
        print(f"qiskit-astar: no path: {exc}", file=sys.stderr)
        return EXIT_NO_PATH
    except (QiskitAStarError, ValueError, TypeError, OSError, ImportError) as exc:
        print(f"qiskit-astar: error: {_in_flags(str(exc), _flags(parser))}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("qiskit-astar: interrupted", file=sys.stderr)
        return 130
