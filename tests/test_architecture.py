"""The architecture contract: imports run one way (the layers of ``[tool.importlinter]`` in
pyproject.toml, from environment up to cli), none imports the package root,
function-local imports of the package's own modules stay a commented handful, and only
``backends/`` and ``circuits/`` import Qiskit (so the commands that run no circuit start
without it).
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import qiskit_astar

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
                if not base.startswith("qiskit_astar"):
                    continue
                if node.module is None:  # ``from .. import backends``: the subpackages named
                    for alias in node.names:
                        yield path, node, f"{base}.{alias.name}", id(node) in local
                else:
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
    local = list({id(n): (p, n) for p, n, _, inside in _imports() if inside}.values())  # statements
    assert len(local) <= 6, [f"{p.name}:{n.lineno}" for p, n in local]
    for path, node in local:
        line = path.read_text().splitlines()[node.lineno - 1]
        assert "#" in line, f"{path.name}:{node.lineno} needs a one-line reason"


_WRITES = {  # call -> what it is
    "open": "opening a file",
    "write_text": "a file written in place",
    "write_bytes": "a file written in place",
    "replace": "a file renamed",
    "rename": "a file renamed",
    "dump": "a file dumped",
    "savefig": "a figure saved",
    "save": "an array saved",
    "savez": "arrays saved",
    "mkstemp": "a temporary file",
}


def _file_writes(tree: ast.AST) -> list[tuple[int, str]]:
    """Calls that write a file: any of :data:`_WRITES` but those into an in-memory buffer."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
        if name not in _WRITES:
            continue
        target = node.args[0] if name in ("savefig", "save", "savez") and node.args else None
        target = node.args[1] if name == "dump" and len(node.args) > 1 else target
        if isinstance(target, ast.Name) and target.id == "buf":  # io.BytesIO / StringIO
            continue
        if name == "dump" and isinstance(f, ast.Attribute) and getattr(f.value, "id", "") == "json":
            pass  # json.dump(obj, file) writes a file
        elif name == "dump" and target is None:
            continue
        if name == "replace" and not (isinstance(f, ast.Attribute) and getattr(f.value, "id", "") == "os"):
            continue  # str.replace, dataclasses.replace
        if name == "open" and isinstance(f, ast.Attribute) and getattr(f.value, "id", "") in ("np", "Image"):
            continue
        found.append((node.lineno, _WRITES[name]))
    return found


def test_every_file_is_written_through_the_one_atomic_helper():
    """Only ``qiskit_astar/_io.py`` touches files (whole-or-nothing writes, line appends, reads
    that name the file): any other write path is a file a crash could leave torn."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "_io.py":
            continue
        for line, what in _file_writes(ast.parse(path.read_text())):
            offenders.append(f"{path.relative_to(ROOT)}:{line}: {what}")
    assert offenders == []


def test_the_write_check_sees_a_write():
    tree = ast.parse(
        "from pathlib import Path\nPath('x').write_text('y')\nfig.savefig('a.png')\nopen('f', 'w')\n"
    )
    assert [line for line, _ in _file_writes(tree)] == [2, 3, 4]


_KINDS = ("exact", "aer", "fake", "ibm", "backend", "sampler", "estimator")
_STRING_TESTS = {"startswith", "endswith", "removeprefix", "partition", "split", "rsplit", "find", "index"}


def _name_parsing(tree: ast.AST) -> list[int]:
    """Lines that take a backend name apart as a string: a string method called with a kind's
    prefix or ``":"`` (``name.startswith("fake:")``, ``name.partition(":")``), or a kind's prefix
    tested with ``in``."""

    def prefix(node: ast.AST) -> bool:
        return (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and (any(node.value.startswith(f"{k}:") for k in _KINDS) or node.value in _KINDS)
        )

    def colon(node: ast.AST) -> bool:
        return isinstance(node, ast.Constant) and node.value == ":"

    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if node.func.attr in _STRING_TESTS and node.args and prefix(node.args[0]):
                found.append(node.lineno)
            elif node.func.attr in ("partition", "split", "rsplit") and node.args and colon(node.args[0]):
                found.append(node.lineno)
        elif (
            isinstance(node, ast.Compare)
            and prefix(node.left)
            and isinstance(node.ops[0], ast.In | ast.NotIn)
        ):
            found.append(node.lineno)
    return found


def test_backend_names_are_parsed_in_one_function():
    """``backends/names.py`` parses a name into its kind and device; everything else asks the
    parsed name (or ``kind_of`` an object), never the string."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.relative_to(PACKAGE).as_posix() == "backends/names.py":
            continue
        offenders += [f"{path.relative_to(ROOT)}:{n}" for n in _name_parsing(ast.parse(path.read_text()))]
    assert offenders == []


def test_the_name_check_sees_a_parse():
    tree = ast.parse('a = name.startswith("fake:")\nb, _, c = name.partition(":")\nd = "ibm:" in name\n')
    assert _name_parsing(tree) == [1, 2, 3]


def test_version_and_the_package_import_no_qiskit():
    code = (
        "import sys, qiskit_astar\n"
        "from qiskit_astar.cli import main\n"
        "assert main(['--version']) == 0\n"
        "tops = {m.split('.')[0] for m in sys.modules}\n"
        "print(sorted(tops & {'qiskit', 'qiskit_aer', 'qiskit_ibm_runtime'}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines() == [f"qiskit-astar {qiskit_astar.__version__}", "[]"]


QISKIT = ("qiskit", "qiskit_aer", "qiskit_ibm_runtime")
BOUNDARY = ("backends", "circuits")
"""The subpackages whose modules may import Qiskit when they are imported."""


def _qiskit_imports_at_import_time(tree: ast.Module) -> list[int]:
    """Lines of the module-level imports of Qiskit (a ``TYPE_CHECKING`` block is none)."""
    found = []
    for node in tree.body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        for sub in ast.walk(node) if not isinstance(node, ast.FunctionDef | ast.ClassDef) else ():
            names = (
                [a.name for a in sub.names]
                if isinstance(sub, ast.Import)
                else [sub.module or ""]
                if isinstance(sub, ast.ImportFrom) and not sub.level
                else []
            )
            if any(n.split(".")[0] in QISKIT for n in names):
                found.append(sub.lineno)
    return found


def test_only_the_backends_and_circuits_import_qiskit_when_imported():
    offenders = [
        f"{path.relative_to(ROOT)}:{line}"
        for path in sorted(PACKAGE.rglob("*.py"))
        if path.relative_to(PACKAGE).parts[0] not in BOUNDARY
        for line in _qiskit_imports_at_import_time(ast.parse(path.read_text()))
    ]
    assert offenders == []


def test_the_qiskit_import_check_sees_one():
    tree = ast.parse(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from qiskit import QuantumCircuit\n"
        "import qiskit_aer.noise\ntry:\n    from qiskit.circuit import Parameter\nexcept ImportError:\n"
        "    pass\ndef f():\n    import qiskit\n"
    )
    assert _qiskit_imports_at_import_time(tree) == [4, 6]


def test_the_commands_that_run_no_circuit_import_no_qiskit(tmp_path):
    """Every subcommand's ``--help``, the listings, and classical plans, reproductions and
    Moving AI checks load no Qiskit, Aer or runtime module (the cold start of the command line)."""
    from qiskit_astar.cli import parser

    data = ROOT / "examples" / "data"
    subcommands = [a for a in parser.build_parser()._actions if a.dest == "command"][0].choices
    runs = [["--help"], *([name, "--help"] for name in subcommands), ["backends"], ["planners"]]
    runs += [
        ["plan", "--scenario", "20-17", "--planner", "euclidean,influence,zero", "--json"],
        ["plan", "--map", str(data / "arena.map"), "--graph", "grid8", "--planner", "octile"],
        ["scen", str(data / "arena.map"), str(data / "arena.map.scen"), "--limit", "3"],
        ["reproduce", "--planners", "euclidean,influence", "--scenarios", "20-17", "--seeds", "1",
         "--out", str(tmp_path / "run")],
    ]  # fmt: skip
    code = (
        "import contextlib, io, sys\nfrom qiskit_astar.cli import main\n"
        f"for argv in {runs!r}:\n"
        "    out, err = io.StringIO(), io.StringIO()\n"
        "    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):\n"
        "        code = main(argv)\n"
        "    loaded = sorted({m.split('.')[0] for m in sys.modules} & set(" + repr(QISKIT) + "))\n"
        "    print(code, loaded, ' '.join(argv), err.getvalue().strip()[-300:] if code else '')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    lines = out.splitlines()
    assert len(lines) == len(runs), out
    for line in lines:
        assert line.startswith("0 [] "), line


LAZY_PACKAGES = sorted(p.parent for p in PACKAGE.rglob("__init__.py") if "lazy_exports(" in p.read_text())


def _declared_exports(tree: ast.Module) -> tuple[dict[str, str], dict[str, str]]:
    """(the names imported under TYPE_CHECKING, the names given to lazy_exports): name -> module."""
    typed, assigned = {}, {}
    for node in tree.body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom)
                typed.update({a.name: "." * imp.level + (imp.module or "") for a in imp.names})
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict):
            assigned[ast.unparse(node.targets[0])] = node.value
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and ast.unparse(n.func) == "lazy_exports"]
    (call,) = calls
    where = call.args[1]
    return typed, ast.literal_eval(assigned[where.id] if isinstance(where, ast.Name) else where)


@pytest.mark.parametrize("package", LAZY_PACKAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_a_lazy_package_declares_each_name_once(package):
    """What type checkers see (the TYPE_CHECKING imports), what is imported on first use, and
    ``__all__`` name the same names, and each resolves to its module's object."""
    import importlib

    name = ".".join(package.relative_to(ROOT).parts)
    typed, where = _declared_exports(ast.parse((package / "__init__.py").read_text()))
    module = importlib.import_module(name)
    assert typed == where
    assert set(module.__all__) - {"__version__"} == set(where)
    for export, source in where.items():
        assert getattr(module, export) is getattr(importlib.import_module(source, name), export)
    assert set(where) <= set(dir(module))
