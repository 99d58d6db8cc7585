"""Job checkpoints: each finished job's results on disk, so that a resumed run submits only
the jobs that did not finish (``plan --run-dir DIR --resume``).

A checkpoint is a content-addressed ``.npz`` file: its name hashes the backend, its settings,
the template's structure, the observables and the parameter rows, and the file records that
key again. A file that does not parse, records another key, or holds arrays of the wrong
shape or non-finite values is reported once and the job runs again; it is never fatal.
"""

from __future__ import annotations

import hashlib
import io
import json
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_bytes, read_bytes
from ..exceptions import FileFormatError
from .estimate import Estimate

__all__ = ["JobCheckpoints"]


ARRAYS = {"key": "U", "values": "f", "stderr": "f", "shots": "i"}
"""The arrays of a checkpoint and their kinds: the job's key (text), the values, their
standard errors (>= 0, optional) and the shots per row (>= 1, optional)."""


def _parse(data: bytes, key: str, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray | None, int | None]:
    """A checkpoint's arrays, each of its declared kind and shape, or FileFormatError."""
    with np.load(io.BytesIO(data), allow_pickle=False) as arrays:
        found = {name: arrays[name] for name in arrays.files}
    unknown = sorted(set(found) - set(ARRAYS))
    missing = sorted({"key", "values"} - set(found))
    if unknown or missing:
        raise FileFormatError(f"arrays {missing} missing or {unknown} unknown")
    for name, a in found.items():
        if a.dtype.kind != ARRAYS[name] and not (ARRAYS[name] == "f" and a.dtype.kind == "i"):
            raise FileFormatError(f"{name} has dtype {a.dtype}, expected kind {ARRAYS[name]!r}")
    if found["key"].shape != () or str(found["key"]) != key:
        raise FileFormatError("the file records another job")
    values = np.asarray(found["values"], dtype=float)
    stderr = np.asarray(found["stderr"], dtype=float) if "stderr" in found else None
    if values.shape != shape or (stderr is not None and stderr.shape != shape):
        raise FileFormatError(f"arrays of shape {values.shape}, expected {shape}")
    if not np.isfinite(values).all():
        raise FileFormatError("values that are not finite")
    if stderr is not None and not (np.isfinite(stderr) & (stderr >= 0)).all():
        raise FileFormatError("standard errors that are not finite numbers >= 0")
    shots = None
    if "shots" in found:
        if found["shots"].shape != () or int(found["shots"]) < 1:
            raise FileFormatError(f"shots {found['shots']!r} is not one count >= 1")
        shots = int(found["shots"])
    return values, stderr, shots


class JobCheckpoints:
    """Finished jobs' estimates in ``directory``, one file per job."""

    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self._reported: set[str] = set()

    @staticmethod
    def key(description: list[Any], rows: np.ndarray) -> str:
        """The job's key: a hash of what produced it and of its rows."""
        text = json.dumps(description, default=str, sort_keys=True).encode()
        return hashlib.sha256(text + np.ascontiguousarray(rows, dtype=float).tobytes()).hexdigest()[:32]

    def _path(self, key: str) -> Path:
        return self.directory / f"job-{key}.npz"

    def load(self, key: str, shape: tuple[int, ...]) -> Estimate | None:
        """The stored estimate of job ``key`` if it is whole and has ``shape``; else None."""
        path = self._path(key)
        if not path.exists():
            return None
        try:
            values, stderr, shots = _parse(read_bytes(path), key, shape)
        except Exception as exc:  # truncated zip, EOF, foreign file: recompute, never fail
            if key not in self._reported:
                self._reported.add(key)
                warnings.warn(
                    f"ignoring damaged job checkpoint {path} ({type(exc).__name__}: {exc}); "
                    "running the job again",
                    RuntimeWarning,
                    stacklevel=4,
                )
            return None
        return Estimate(values, stderr, shots)

    def store(self, key: str, estimate: Estimate) -> None:
        """Write the estimate of job ``key`` atomically."""
        arrays: dict[str, Any] = {"key": np.array(key), "values": estimate.values}
        if estimate.stderr is not None:
            arrays["stderr"] = estimate.stderr
        if estimate.shots is not None:
            arrays["shots"] = np.array(estimate.shots)
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        atomic_write_bytes(self._path(key), buf.getvalue())
