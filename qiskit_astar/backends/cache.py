"""Transpile once per target: the one cache of transpiled templates, keyed on content.

The key is :data:`~.identity.TRANSPILED`: the circuit's whole content (its canonical QPY
serialisation: gate definitions, operators and registers included), the target's identity (a
fingerprint of its ``Target``'s content, the optimisation level and seeds) and the qiskit
version. The circuits are held in memory, one
store per process that every runner shares (an equal template built twice, a new runner for
the same target: no second transpile), and on disk as QPY, so a second process loads them
instead of transpiling. Disk writes are atomic; a corrupt or stale file is reported with a
warning, ignored and rewritten; other entries are never touched.
"""

from __future__ import annotations

import io
import os
import warnings
from collections import OrderedDict
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

import qiskit
from qiskit import QuantumCircuit, qpy

from .._io import atomic_write_bytes, read_bytes
from .identity import TRANSPILED, digest

__all__ = ["TranspileCache", "default_cache_dir"]

_FORMAT = 2
CACHE_ENV = "QISKIT_ASTAR_CACHE_DIR"
_MEMORY_MAX = 64
"""Transpiled circuits kept in memory per process (the oldest go first)."""


def default_cache_dir() -> Path:
    """``$QISKIT_ASTAR_CACHE_DIR``, else the user cache directory (``XDG_CACHE_HOME`` on Linux)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    import platformdirs

    return Path(platformdirs.user_cache_dir("qiskit-astar"))


class TranspileCache:
    """Transpiled circuits by content key: in this process's memory (shared by every runner)
    and, unless ``directory`` is False, on disk.
    """

    _memory: ClassVar[OrderedDict[str, QuantumCircuit]] = OrderedDict()
    _derived: ClassVar[OrderedDict[tuple[str, str], Any]] = OrderedDict()

    def __init__(self, directory: Path | str | None | bool = None) -> None:
        if directory is False:
            self.directory: Path | None = None
        elif directory is None or directory is True:
            self.directory = default_cache_dir() / "transpiled"
        else:
            self.directory = Path(directory)

    @classmethod
    def forget(cls) -> None:
        """Empty this process's memory of transpiled circuits (as a new process starts)."""
        cls._memory.clear()
        cls._derived.clear()

    def key(self, circuit: QuantumCircuit, target: dict[str, Any]) -> str:
        """The cache key of ``circuit`` transpiled for ``target``."""
        return TRANSPILED(circuit=circuit, target=target, qiskit=qiskit.__version__, format=_FORMAT)

    def get(
        self,
        circuit: QuantumCircuit,
        target: dict[str, Any],
        transpile: Callable[[QuantumCircuit], QuantumCircuit],
    ) -> tuple[QuantumCircuit, bool]:
        """The transpiled circuit and whether it came from the cache (memory or disk)."""
        key = self.key(circuit, target)
        if key in self._memory:
            self._memory.move_to_end(key)
            return self._memory[key], True
        loaded = self._load(key)
        if loaded is not None:
            self._remember(key, loaded)
            return loaded, True
        isa = transpile(circuit)
        isa.metadata = {**(isa.metadata or {}), "qiskit_astar_key": key}
        self._remember(key, isa)
        self._store(key, isa)
        return isa, False

    @classmethod
    def derived(cls, isa: QuantumCircuit, variant: str, build: Callable[[], Any]) -> Any:
        """``build()`` of a circuit made from ``isa`` (ZNE's folded versions of it), made once
        per ISA circuit and variant, in memory (they are fast and deterministic to make).
        """
        key = (digest("circuit", isa), variant)
        if key not in cls._derived:
            cls._derived[key] = build()
            while len(cls._derived) > _MEMORY_MAX:
                cls._derived.popitem(last=False)
        return cls._derived[key]

    def _remember(self, key: str, isa: QuantumCircuit) -> None:
        self._memory[key] = isa
        while len(self._memory) > _MEMORY_MAX:
            self._memory.popitem(last=False)

    def _path(self, key: str) -> Path | None:
        return None if self.directory is None else self.directory / f"{key}.qpy"

    def _load(self, key: str) -> QuantumCircuit | None:
        path = self._path(key)
        if path is None or not path.exists():
            return None
        try:
            loaded = qpy.load(io.BytesIO(read_bytes(path)))
            if len(loaded) != 1 or not isinstance(loaded[0], QuantumCircuit):
                raise ValueError(f"{len(loaded)} programs, expected one circuit")
            circuit = loaded[0]
        except Exception as exc:  # a truncated or foreign file: any parse error
            warnings.warn(
                f"ignoring corrupt transpile cache entry {path.name} ({type(exc).__name__}); "
                "transpiling again",
                RuntimeWarning,
                stacklevel=4,
            )
            return None
        if (circuit.metadata or {}).get("qiskit_astar_key") != key:
            warnings.warn(
                f"ignoring stale transpile cache entry {path.name}; transpiling again",
                RuntimeWarning,
                stacklevel=4,
            )
            return None
        return circuit

    def _store(self, key: str, circuit: QuantumCircuit) -> None:
        path = self._path(key)
        if path is None:
            return
        buf = io.BytesIO()
        qpy.dump(circuit, buf)
        try:
            atomic_write_bytes(path, buf.getvalue())
        except OSError as exc:  # a read-only cache must not stop a plan
            warnings.warn(f"cannot write transpile cache {path}: {exc}", RuntimeWarning, stacklevel=4)
