"""The output folder of a study: the files a run of ours wrote there, recorded as it writes them.

``reproduce --out DIR`` writes cells, tables and figures into ``DIR`` and lists each one in
``DIR/run.json`` as it is written (atomically, like every file). ``--overwrite`` removes
exactly the files listed there, and nothing else in the folder: a user's notes or figures
beside them stay. A file this run would write that is there but no run of ours recorded is
never replaced: the run is refused, naming it.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path, PurePosixPath

from .._io import atomic_write_text, read_text
from .._schema import Number, Record, Seq, Text, parse_json
from .._version import __version__
from ..exceptions import FileAccessError, InputError, InvalidValue
from ..params import Param, Scope

__all__ = ["MANIFEST", "MANIFEST_SCHEMA", "RunFolder"]

MANIFEST = "run.json"
"""The record of what a run wrote, in its folder."""

MANIFEST_SCHEMA = Record(
    {
        "format": Number(low=1, high=1, integer=True),
        "version": Text(),
        "files": Seq(Text(pattern=r"(?!/)(?!.*(^|/)\.\.(/|$))[^\x00]+")),
    }
)
"""``run.json``: the package version that wrote it and the files, relative to the folder."""


class RunFolder:
    """A study's output folder and its record of the files our runs wrote there."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise FileAccessError(f"{self.path} is not a folder: the output of a study is a folder of files.")
        self.files, self.damaged = self._read()

    def _read(self) -> tuple[list[str], str]:
        manifest = self.path / MANIFEST
        if not manifest.exists():
            return [], ""
        try:
            record = parse_json(read_text(manifest), MANIFEST_SCHEMA, str(manifest))
        except InputError as exc:
            return [], str(exc)
        return [str(PurePosixPath(f)) for f in record["files"]], ""

    def _write(self) -> None:
        record = {"format": 1, "version": __version__, "files": sorted(set(self.files))}
        atomic_write_text(self.path / MANIFEST, json.dumps(record, indent=1) + "\n")

    def _relative(self, path: Path) -> str:
        return PurePosixPath(path.resolve().relative_to(self.path.resolve())).as_posix()

    def recorded(self, path: Path) -> bool:
        """Whether a run of ours recorded ``path`` (a file in this folder)."""
        return self._relative(path) in self.files

    def prepare(
        self, planned: Iterable[Path], *, resume: bool, overwrite: bool, ours: Iterable[Path] = ()
    ) -> None:
        """Make the folder ready for a run that will write ``planned``: refuse an earlier run's
        folder unless ``resume`` or ``overwrite``; with ``overwrite``, remove the files the
        earlier runs recorded (nothing else); refuse a planned file that is there and that
        no run of ours recorded (``ours``: files that prove their origin themselves, such
        as cells that record what produced them, pass under ``resume``).

        Raises:
            InvalidValue: an earlier run's folder without ``resume`` or ``overwrite``, or a
                file of someone else's in the way (naming it).

        """
        proven = {p.resolve() for p in ours}
        foreign = [
            p
            for p in planned
            if p.exists() and not self.recorded(p) and not (resume and p.resolve() in proven)
        ]
        if foreign:
            names = ", ".join(str(p.relative_to(self.path)) for p in foreign[:3])
            why = f" ({self.damaged})" if self.damaged else ""
            raise InvalidValue(
                f"{self.path} holds {names}{' ...' if len(foreign) > 3 else ''}, which a run would replace "
                f"but no run of ours recorded in {MANIFEST}{why}; move them or choose another folder."
            )
        earlier = [self.path / f for f in self.files if (self.path / f).exists()]
        if resume or not earlier:
            return
        if not overwrite:
            raise InvalidValue(
                f"{self.path} holds an earlier run ({len(earlier)} files such as "
                f"{earlier[0].relative_to(self.path)}); pass resume=True to continue it, overwrite=True to "
                "replace it, or choose another folder."
            )
        for old in earlier:
            old.unlink()
        self.files = []
        self._write()

    def record(self, paths: Iterable[Path]) -> None:
        """Add ``paths`` (just written) to the record."""
        added = [self._relative(p) for p in paths]
        if set(added) - set(self.files):
            self.files = sorted(set(self.files) | set(added))
            self._write()


def store_params(rows: str) -> tuple[Param, Param]:
    """``resume`` and ``overwrite`` of a study that keeps its ``rows`` (cells, problems) in
    ``out``: declared once for every study.
    """
    return (
        Param(
            name="resume",
            effect="output",
            kind="flag",
            default=False,
            applies=Scope(needs=("out",), excludes=("overwrite",)),
            help=f"reuse the {rows} in out that match this run",
        ),
        Param(
            name="overwrite",
            effect="output",
            kind="flag",
            default=False,
            applies=Scope(needs=("out",)),
            help=f"replace an earlier run's {rows} in out",
        ),
    )
