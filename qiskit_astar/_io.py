"""Files in and out, through one helper each way: every file the package writes is replaced
whole or not at all (:func:`atomic_write_bytes`, or appended line by line through
:class:`LineAppender`), and every file it reads comes through :func:`read_bytes` /
:func:`read_text`, whose errors name the file. No other module opens a file.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from types import TracebackType

from .exceptions import FileAccessError, FileFormatError

__all__ = ["LineAppender", "atomic_write_bytes", "atomic_write_text", "read_bytes", "read_text"]


def _why(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def read_bytes(path: str | Path) -> bytes:
    """The bytes of ``path``; :class:`~qiskit_astar.exceptions.FileAccessError` naming it."""
    path = Path(path)
    try:
        return path.read_bytes()
    except OSError as exc:
        raise FileAccessError(f"cannot read {path}: {_why(exc)}.") from exc


def read_text(path: str | Path) -> str:
    """The UTF-8 text of ``path``, without the byte-order mark a Windows editor writes before
    it; errors name the file (and the byte that is not UTF-8).
    """
    data = read_bytes(path)
    try:
        return data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"{path} is not UTF-8 text (byte {exc.start}).") from exc


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that a reader sees the old file or the whole new one.

    The bytes go to a temporary file in the same folder, are flushed to disk, and the file is
    renamed over ``path`` (atomic on POSIX and Windows). An interrupted write leaves at most a
    stray temporary file, never a truncated ``path``.

    Raises:
        FileAccessError: the folder cannot be made or written, or the disk is full (naming ``path``).

    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise FileAccessError(f"cannot write {path}: {_why(exc)}.") from exc
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file ordinary modes
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise FileAccessError(f"cannot write {path}: {_why(exc)}.") from exc
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path: str | Path, text: str) -> None:
    """:func:`atomic_write_bytes` for UTF-8 text."""
    atomic_write_bytes(path, text.encode("utf-8"))


class LineAppender:
    """Lines appended to a file one at a time, each flushed at once (a killed process loses
    nothing written) and synced to disk at most once a second (an OS crash loses at most that
    second's lines). A line interrupted halfway is the reader's to ignore: the format of such
    a file must make a partial last line recognisable (JSON lines: it does not parse).
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self._fh = self.path.open("a", encoding="utf-8")
        except OSError as exc:
            raise FileAccessError(f"cannot write {self.path}: {_why(exc)}.") from exc
        self._synced = time.monotonic()

    def append(self, line: str) -> None:
        """Append ``line`` and a newline."""
        try:
            self._fh.write(line + "\n")
            self._fh.flush()
            if time.monotonic() - self._synced > 1.0:
                os.fsync(self._fh.fileno())
                self._synced = time.monotonic()
        except OSError as exc:
            raise FileAccessError(f"cannot write {self.path}: {_why(exc)}.") from exc

    def close(self) -> None:
        """Flush, sync and close."""
        try:
            self._fh.flush()
            os.fsync(self._fh.fileno())
        except OSError as exc:
            raise FileAccessError(f"cannot write {self.path}: {_why(exc)}.") from exc
        finally:
            self._fh.close()

    def __enter__(self) -> LineAppender:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
