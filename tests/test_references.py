"""The CLI and parameter references committed under docs/reference/ are what the package
generates now: a changed option, range or help text fails here until ``make references``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _generated() -> dict[Path, str]:
    """What ``make references`` writes, from a fresh process (this one's registry holds the
    test plugins other tests registered)."""
    path = str(ROOT / "docs" / "references.py")
    code = (
        "import importlib.util, json, sys\n"
        f"spec = importlib.util.spec_from_file_location('references', {path!r})\n"
        "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
        "json.dump({str(p): t for p, t in m.references().items()}, sys.stdout)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    return {Path(p): t for p, t in json.loads(done.stdout).items()}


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
