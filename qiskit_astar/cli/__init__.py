"""The ``qiskit-astar`` command: :func:`main` parses (:mod:`.parser`) and dispatches (:mod:`.commands`)."""

from __future__ import annotations

import argparse
import re
import sys
import traceback
import warnings
from collections.abc import Sequence

from ..exceptions import NoPathError, QiskitAStarError
from .commands import COMMANDS, EXIT_MISMATCH
from .parser import EXIT_ERROR, build_parser

__all__ = ["EXIT_ERROR", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_MISMATCH", "EXIT_NO_PATH", "main"]

EXIT_NO_PATH = 3
"""No path between start and goal."""
EXIT_INTERRUPTED = 130
"""Ctrl-C (SIGINT)."""
EXIT_INTERNAL = 70
"""An unexpected error (a bug): the traceback is printed. No other status means this."""


def _flags(parser: argparse.ArgumentParser) -> dict[str, str]:
    """Python parameter names (``batch_rows``) -> the flag that sets them (``--batch-rows``),
    over every subcommand: library errors name parameters, the CLI names flags.
    """
    out: dict[str, str] = {}
    stack = [parser]
    while stack:
        p = stack.pop()
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                stack.extend(action.choices.values())
            elif action.option_strings and action.dest not in ("help", "version"):
                out[action.dest] = max(action.option_strings, key=len)
    return out


def _in_flags(message: str, flags: dict[str, str]) -> str:
    """``message`` with the parameters the CLI sets through flags written as those flags: names
    with an underscore (``batch_rows``, ``BackendConfig.optimization_level``) and ``name=True``.
    """
    message = re.sub(r"(?<![.\w])([a-z_]+)=True\b", lambda m: flags.get(m.group(1), m.group(0)), message)
    message = re.sub(r"\b[A-Z]\w*\.([a-z_]+)\b", lambda m: flags.get(m.group(1), m.group(0)), message)
    return re.sub(r"(?<![.\w])[a-z]+(?:_[a-z]+)+\b", lambda m: flags.get(m.group(0), m.group(0)), message)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; return its exit status: 0 done, 1 ``scen`` found mismatches, 2 bad input
    (one line on stderr, also when stdout is closed), 3 no path, 70 an internal error (a bug:
    its traceback on stderr), 130 interrupted.
    """
    with warnings.catch_warnings():
        warnings.showwarning = _one_line_warning
        return _main(argv)


def _one_line_warning(message: Warning | str, category: type[Warning], *_: object, **__: object) -> None:
    """Warnings as one line on stderr, as the CLI's errors are (no file, line or source)."""
    print(f"qiskit-astar: warning: {str(message).removeprefix('qiskit-astar: ')}", file=sys.stderr)


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a one-line usage error
        return int(exc.code or 0)
    if sys.stdout is None:  # started with stdout closed: the results would go nowhere
        print(
            "qiskit-astar: error: standard output is closed; nothing to write the results to.",
            file=sys.stderr,
        )
        return EXIT_ERROR
    try:
        code = COMMANDS[args.command](args)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        sys.stderr.write("qiskit-astar: error: standard output closed before the results were written.\n")
        return EXIT_ERROR
    except NoPathError as exc:
        print(f"qiskit-astar: no path: {exc}", file=sys.stderr)
        return EXIT_NO_PATH
    except (QiskitAStarError, ValueError, TypeError, OSError, ImportError) as exc:
        print(f"qiskit-astar: error: {_in_flags(str(exc), _flags(parser))}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("qiskit-astar: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception:  # a bug: never exit with a status that means something else
        traceback.print_exc()
        print(
            "qiskit-astar: internal error (the traceback above is a bug: please report it)", file=sys.stderr
        )
        return EXIT_INTERNAL
