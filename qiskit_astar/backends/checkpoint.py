"""A run folder's jobs: each finished job's results on disk, so that a resumed run submits only
the jobs that did not finish (``plan --run-dir DIR --resume``), and each job submitted to a
service recorded by the id the service gave it, the moment the service gave it.

A checkpoint is a content-addressed ``.npz`` file: its name is the job's
:data:`~.identity.JOB` key (the runner's description, the template's content, the
observables, the parameter rows and the seeds), and the file records that key again. A file
that does not parse, records another key, or holds arrays of the wrong shape or non-finite
values is reported once and the job runs again; it is never fatal.

A submission (``job-KEY-N.submitted.json``: the N-th primitive job of checkpoint KEY) records
the service's job id, the device, the shots, the digests of the ISA circuits sent and when; it
is written before the result is waited for, so a run killed while its job is queued or
running finds it again by id (:func:`recording` is how a runner tells the executor which
checkpoint a job belongs to). The folder's ``run.json`` pins the device and its calibration
(the Target's fingerprint) at the first submission: a resume runs on that device, with the
circuits transpiled then.
"""

from __future__ import annotations

import contextlib
import contextvars
import io
import json
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_bytes, atomic_write_text, read_bytes
from .._schema import Flag, Number, Record, Seq, Text, read_json
from ..exceptions import FileFormatError, InputError
from .config import MAX_SHOTS
from .estimate import Estimate

__all__ = ["PINNED_SCHEMA", "SUBMISSION_SCHEMA", "JobCheckpoints", "Slot", "current_slot", "recording"]

_HEX = Text(pattern=r"[0-9a-f]{16,64}")

SUBMISSION_SCHEMA = Record(
    {
        "job_id": Text(pattern=r"[A-Za-z0-9_.:-]{1,128}"),
        "device": Text(),
        "submitted": Text(),
        "shots": Seq(Number(low=0, high=10**9, integer=True)),
        "circuits": Seq(_HEX),
        "options": Record(
            {
                "shots": Number(low=1, high=MAX_SHOTS, integer=True),
                "twirling": Flag(),
                "dd": Text(optional=True),
                "session": Flag(),
            }
        ),
    }
)
"""A job as it was submitted: the service's id, the device, shots per PUB, the digests of the
ISA circuits sent, the time and the sampler's options (shots, twirling, dd, session)."""

PINNED_SCHEMA = Record({"device": Text(), "target": _HEX})
"""``run.json``: the device a run folder's jobs run on, and its Target's fingerprint then."""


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
    """Finished jobs' estimates in ``directory``, one file per job, and the jobs submitted to a
    service, by id.
    """

    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self._reported: set[str] = set()
        self._pin_checked = False

    # ------------------------------------------------------------------ submitted jobs
    def _submission_path(self, key: str, call: int) -> Path:
        return self.directory / f"job-{key}-{call}.submitted.json"

    def submission(self, key: str, call: int) -> dict[str, Any] | None:
        """The record of the ``call``-th job of checkpoint ``key`` if one was submitted; a record
        that does not parse is reported and treated as none.
        """
        path = self._submission_path(key, call)
        if not path.exists():
            return None
        try:
            return dict(read_json(path, SUBMISSION_SCHEMA))
        except InputError as exc:
            warnings.warn(f"ignoring damaged job record {path.name} ({exc})", RuntimeWarning, stacklevel=4)
            return None

    def record_submission(
        self, key: str, call: int, *, job_id: str, device: str, shots: list[int], circuits: list[str],
        options: Any,
    ) -> None:  # fmt: skip
        """Write what was submitted, atomically, before its result is waited for."""
        record = {
            "job_id": job_id,
            "device": device,
            "submitted": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "shots": shots,
            "circuits": circuits,
            "options": options,
        }
        atomic_write_text(self._submission_path(key, call), json.dumps(record, indent=1, default=str))

    def pinned(self) -> dict[str, str] | None:
        """The device this folder's jobs run on and its Target's fingerprint at the first
        submission (None: nothing submitted yet).
        """
        path = self.directory / "run.json"
        if not path.exists():
            return None
        return dict(read_json(path, PINNED_SCHEMA))

    def pin(self, device: str, target: str) -> None:
        """Record the device and its calibration, once (the first submission's; ``run.json`` is
        read once per folder object, not for every job).
        """
        if not self._pin_checked:
            if self.pinned() is None:
                atomic_write_text(
                    self.directory / "run.json", json.dumps({"device": device, "target": target}, indent=1)
                )
            self._pin_checked = True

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


@dataclass
class Slot:
    """The checkpoint a runner is computing now: the executor records the jobs it submits for
    it, and finds again the ones an earlier run submitted.
    """

    checkpoints: JobCheckpoints
    key: str
    calls: int = 0

    def next_call(self) -> int:
        """The place of the next primitive job within this checkpoint."""
        self.calls += 1
        return self.calls - 1


_SLOT: contextvars.ContextVar[Slot | None] = contextvars.ContextVar("qiskit_astar_slot", default=None)


@contextlib.contextmanager
def recording(checkpoints: JobCheckpoints, key: str) -> Iterator[Slot]:
    """Within this block, the jobs submitted belong to checkpoint ``key``."""
    slot = Slot(checkpoints, key)
    token = _SLOT.set(slot)
    try:
        yield slot
    finally:
        _SLOT.reset(token)


def current_slot() -> Slot | None:
    """The checkpoint being computed (None: no run folder, or no job of one)."""
    return _SLOT.get()
