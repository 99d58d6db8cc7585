"""Write the committed references under docs/reference/ (``make references``): every command's
``--help`` and every declared parameter, generated from the declarations. A test holds the
committed files equal to what the installed package generates, so they are never stale.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def references() -> dict[Path, str]:
    """Each reference file and the text it holds."""
    import qiskit_astar.experiments  # noqa: F401 - registers the studies' parameters
    from qiskit_astar.cli.options import reference
    from qiskit_astar.cli.parser import help_reference

    head = (
        "# Parameter reference\n\nEvery declared setting of the command line and of the Python API, "
        "generated from the declarations (`docs/parameters.md` says how to read it).\n\n"
    )
    return {
        HERE / "reference" / "cli.md": help_reference() + "\n",
        HERE / "reference" / "parameters.md": head + reference() + "\n",
    }


def main() -> None:
    """Write every reference file."""
    for path, text in references().items():
        path.parent.mkdir(exist_ok=True)
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path.relative_to(HERE.parent)}", file=sys.stderr)


if __name__ == "__main__":
    main()
