"""Transpile once per target: an in-memory and on-disk (QPY) cache of transpiled templates.

The key is a SHA-256 of the template's structure (instructions, qubits, parameter
expressions by name), the target's identity (backend name, version, calibration date,
optimisation level, seed) and the qiskit version, so a second process with the same
template and target loads the circuit instead of transpiling it. Writes are atomic; a
corrupt or stale file is reported with a warning, ignored and rewritten; other entries are
never touched.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import qiskit
from qiskit import QuantumCircuit, qpy

from .._io import atomic_write_bytes, read_bytes

__all__ = ["TranspileCache", "default_cache_dir", "template_structure"]

_FORMAT = 1
CACHE_ENV = "QISKIT_ASTAR_CACHE_DIR"


def default_cache_dir() -> Path:
    """``$QISKIT_ASTAR_CACHE_DIR``, else the user cache directory (``XDG_CACHE_HOME`` on Linux)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    import platformdirs

    return Path(platformdirs.user_cache_dir("qiskit-astar"))


def template_structure(circuit: QuantumCircuit) -> list[Any]:
    """A JSON-able description of the circuit that two identical builds share.

    QPY bytes are no good as a key: they hold the parameters' random UUIDs.
    """
    out: list[Any] = [circuit.num_qubits, circuit.num_clbits]
    for inst in circuit.data:
        out.append(
            [
                inst.operation.name,
                [circuit.find_bit(q).index for q in inst.qubits],
                [circuit.find_bit(c).index for c in inst.clbits],
                [str(p) for p in inst.operation.params],
            ]
        )
    return out


class TranspileCache:
    """Transpiled circuits by key, in memory and (unless ``directory`` is False) on disk."""

    def __init__(self, directory: Path | str | None | bool = None) -> None:
        if directory is False:
            self.directory: Path | None = None
        elif directory is None or directory is True:
            self.directory = default_cache_dir() / "transpiled"
        else:
            self.directory = Path(directory)
        self._memory: dict[str, QuantumCircuit] = {}

    def key(self, circuit: QuantumCircuit, target: dict[str, Any]) -> str:
        """The cache key of ``circuit`` transpiled for ``target``."""
        payload = {
            "format": _FORMAT,
            "qiskit": qiskit.__version__,
            "target": target,
            "structure": template_structure(circuit),
        }
        return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()

    def get(
        self,
        circuit: QuantumCircuit,
        target: dict[str, Any],
        transpile: Callable[[QuantumCircuit], QuantumCircuit],
    ) -> tuple[QuantumCircuit, bool]:
        """The transpiled circuit and whether it came from the cache."""
        key = self.key(circuit, target)
        if key in self._memory:
            return self._memory[key], True
        loaded = self._load(key)
        if loaded is not None:
            self._memory[key] = loaded
            return loaded, True
        isa = transpile(circuit)
        isa.metadata = {**(isa.metadata or {}), "qiskit_astar_key": key}
        self._memory[key] = isa
        self._store(key, isa)
        return isa, False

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
