"""The ``qiskit-astar`` command: :func:`main` parses (:mod:`.parser`) and dispatches (:mod:`.commands`)."""

from __future__ import annotations

import sys
import traceback
import warnings
from collections.abc import Sequence

from .._version import __version__
from ..exceptions import BackendError, InputError, NoPathError, PluginError

__all__ = ["EXIT_ERROR", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_MISMATCH", "EXIT_NO_PATH", "main"]

from .status import EXIT_ERROR, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_MISMATCH, EXIT_NO_PATH


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; return its exit status: 0 done, 1 ``scen`` found mismatches, 2 a
    declared check refused the input (one line on stderr naming it, also when stdout is closed;
    a plugin's failure, naming the plugin), 3 no path, 70 any other exception (a bug of ours:
    its traceback on stderr), 130 interrupted.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("default")  # each run says its warnings once (a fresh registry)
        warnings.showwarning = _one_line_warning
        return _main(argv)


def _one_line_warning(message: Warning | str, category: type[Warning], *_: object, **__: object) -> None:
    """Warnings as one line on stderr, as the CLI's errors are (no file, line or source)."""
    print(f"qiskit-astar: warning: {str(message).removeprefix('qiskit-astar: ')}", file=sys.stderr)


def _main(argv: Sequence[str] | None) -> int:
    if list(sys.argv[1:] if argv is None else argv) == ["--version"]:  # before importing Qiskit
        print(f"qiskit-astar {__version__}")
        return 0
    from . import commands, parser  # they import the planners, and Qiskit: not for --version

    argparser = parser.build_parser()
    try:
        args = argparser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a one-line usage error
        return int(exc.code or 0) if not isinstance(exc.code, str) else EXIT_ERROR
    if sys.stdout is None:  # started with stdout closed: the results would go nowhere
        print(
            "qiskit-astar: error: standard output is closed; nothing to write the results to.",
            file=sys.stderr,
        )
        return EXIT_ERROR
    try:
        code = commands.COMMANDS[args.command](parser.check_arguments(args))
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        sys.stderr.write("qiskit-astar: error: standard output closed before the results were written.\n")
        return EXIT_ERROR
    except NoPathError as exc:
        print(f"qiskit-astar: no path: {exc}", file=sys.stderr)
        return EXIT_NO_PATH
    except (InputError, PluginError, BackendError) as exc:  # a declared refusal, naming what
        text = parser.named(exc, args.command)
        print(f"qiskit-astar: error: {' '.join(text.split())}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt as exc:  # a JobsInterrupted says what became of the jobs in flight
        print(f"qiskit-astar: interrupted{': ' + str(exc) if str(exc) else ''}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (Exception, SystemExit):  # a bug of ours: never exit with a status that means something else
        traceback.print_exc()
        print(
            "qiskit-astar: internal error (the traceback above is a bug: please report it)", file=sys.stderr
        )
        return EXIT_INTERNAL
