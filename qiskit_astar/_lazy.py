"""A package's public names, imported from their modules on first use (PEP 562).

The packages whose modules import Qiskit (:mod:`~qiskit_astar.backends`,
:mod:`~qiskit_astar.circuits`, and those that reach them) export their names this way, so that
importing a qiskit-free module of theirs, or the package root, does not import Qiskit: the
command line's ``--help`` and a classical plan never do. Each package lists the same names
under ``TYPE_CHECKING`` for type checkers; a test holds the two lists equal.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, where: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module ``__getattr__`` and ``__dir__`` of ``package``, whose public name ``name``
    lives in its module ``where[name]`` (relative to the package, e.g. ``".base"``).
    """
    namespace = sys.modules[package].__dict__

    def __getattr__(name: str) -> Any:
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(where[name], package), name)
        namespace[name] = value  # the next access is a plain attribute
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(where))

    return __getattr__, __dir__
