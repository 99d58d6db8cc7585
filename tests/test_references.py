"""The CLI and parameter references committed under docs/reference/ are what the package
generates now: a changed option, range or help text fails here until ``make references``."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _generated() -> dict[Path, str]:
    spec = importlib.util.spec_from_file_location("references", ROOT / "docs" / "references.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.references()


@pytest.mark.skipif(
    sys.version_info[:2] != (3, 11), reason="argparse words --help per Python version; made on 3.11"
)
@pytest.mark.parametrize("name", ["cli.md", "parameters.md"])
def test_the_committed_reference_is_what_the_package_generates(name):
    (text,) = (t for p, t in _generated().items() if p.name == name)
    committed = (ROOT / "docs" / "reference" / name).read_text(encoding="utf-8")
    assert committed == text, f"docs/reference/{name} is stale: run make references"


def test_the_cli_reference_holds_every_commands_every_option():
    from qiskit_astar.cli.options import commands

    text = (ROOT / "docs" / "reference" / "cli.md").read_text(encoding="utf-8")
    for command in commands().values():
        assert f"## `qiskit-astar {command.name}`" in text
        section = text.split(f"## `qiskit-astar {command.name}`")[1].split("\n## ")[0]
        for option in command.options:
            if not option.positional:
                assert option.flags[0] in section, (command.name, option.flags[0])
