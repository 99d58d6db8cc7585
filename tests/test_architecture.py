"""The architecture contract: imports run one way (the layers of ``[tool.importlinter]`` in
pyproject.toml, from environment up to cli), none imports the package root, and
function-local imports of the package's own modules stay a commented handful.
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "qiskit_astar"
LINT = Path(sys.executable).with_name("lint-imports")


def _lint(root: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run(
        [str(LINT), "--config", str(ROOT / "pyproject.toml"), "--no-cache"],
        cwd=root,
        capture_output=True,
        text=True,
        env=env,
    )


@pytest.mark.skipif(not LINT.exists(), reason="import-linter is in the test extra")
def test_layers_contract_is_kept():
    proc = _lint(ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 kept, 0 broken" in proc.stdout


@pytest.mark.skipif(not LINT.exists(), reason="import-linter is in the test extra")
def test_a_new_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(PACKAGE, tmp_path / "qiskit_astar", ignore=shutil.ignore_patterns("__pycache__"))
    env_module = tmp_path / "qiskit_astar" / "environment.py"
    env_module.write_text(env_module.read_text() + "\n\ndef _cycle():\n    from .planner import plan\n")
    proc = _lint(tmp_path)
    assert proc.returncode != 0 and "qiskit_astar.environment -> qiskit_astar.planner" in proc.stdout


def _imports():
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text())
        local = {id(n) for f in ast.walk(tree) if isinstance(f, ast.FunctionDef) for n in ast.walk(f)}
        parts = path.relative_to(ROOT).with_suffix("").parts
        package = parts[:-1]
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = ".".join(
                        package[: len(package) - node.level + 1] + ((node.module,) if node.module else ())
                    )
                else:
                    base = node.module or ""
                if base.startswith("qiskit_astar"):
                    yield path, node, base, id(node) in local


def test_no_module_imports_the_package_root():
    root = PACKAGE / "__init__.py"
    offenders = [
        f"{p.relative_to(ROOT)}:{n.lineno}"
        for p, n, base, _ in _imports()
        if base == "qiskit_astar" and p != root
    ]
    assert offenders == []


def test_function_local_imports_are_a_commented_handful():
    local = [(p, n) for p, n, _, inside in _imports() if inside]
    assert len(local) <= 6, [f"{p.name}:{n.lineno}" for p, n in local]
    for path, node in local:
        line = path.read_text().splitlines()[node.lineno - 1]
        assert "#" in line, f"{path.name}:{node.lineno} needs a one-line reason"
