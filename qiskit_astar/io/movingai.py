"""Moving AI benchmark files (Sturtevant 2012): ``.map`` grids and ``.scen`` problem lists.

The cell in column ``x`` and row ``y`` is the unit square centred at ``(x, y)``, so with the
``grid8`` graph the 8 moves and the no-corner-cutting rule are exactly Moving AI's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from shapely.geometry import Polygon, box

from .._io import read_text
from .._schema import Number, Record, Spec, Text
from ..environment import Environment, as_point
from ..exceptions import EnvironmentError_, FileFormatError

__all__ = ["MAP_HEADER", "SCEN_FIELDS", "ScenarioProblem", "load_movingai_map", "load_movingai_scen"]


MAX_SIDE = 8192
"""Largest map side accepted."""

MAX_CELLS = 4096 * 4096
"""Most cells a map may have, checked from its header before its rows are parsed: an
8192 x 8192 map's obstacles take 2.5 GB, and its lattice exceeds any graph's limit."""

_PASSABLE = frozenset(".GS")
_BLOCKED = frozenset("@OTW")

MAP_HEADER = Record(
    {
        "type": Text(choices=("octile",)),
        "height": Number(low=1, high=MAX_SIDE, integer=True),
        "width": Number(low=1, high=MAX_SIDE, integer=True),
    }
)
"""The header of a ``.map`` file: ``type octile``, ``height H``, ``width W``, each once, then
``map`` and exactly H rows of W cells (``. G S`` passable, ``@ O T W`` blocked), nothing after."""

SCEN_FIELDS = (
    ("bucket", Number(low=0, high=10**9, integer=True)),
    ("map", Text()),
    ("width", Number(low=1, high=MAX_SIDE, integer=True)),
    ("height", Number(low=1, high=MAX_SIDE, integer=True)),
    ("start x", Number(low=0, high=MAX_SIDE - 1, integer=True)),
    ("start y", Number(low=0, high=MAX_SIDE - 1, integer=True)),
    ("goal x", Number(low=0, high=MAX_SIDE - 1, integer=True)),
    ("goal y", Number(low=0, high=MAX_SIDE - 1, integer=True)),
    ("optimal length", Number(low=0, high=1e12)),
)
"""The nine tab-separated fields of a ``.scen`` problem line (after a ``version 1`` line)."""


def _token(text: str, spec: Spec, where: str) -> Any:
    """One field of a text format, typed by its spec (integers and numbers from their digits)."""
    value: Any = text
    if isinstance(spec, Number):
        try:
            value = int(text) if spec.integer else float(text)
        except ValueError:
            raise FileFormatError(f"{where} must be {spec.describe()}, got {text!r}.") from None
    return spec.check(value, where)


def _read_movingai_grid(path: Path) -> list[str]:
    lines = read_text(path).split("\n")
    header: dict[str, Any] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if parts:
            if len(parts) != 2 or parts[0] not in MAP_HEADER.fields:
                raise FileFormatError(
                    f"{path}:{i + 1}: expected one of 'type octile', 'height H', 'width W' or 'map', "
                    f"got {lines[i]!r}."
                )
            if parts[0] in header:
                raise FileFormatError(f"{path}:{i + 1}: '{parts[0]}' is given twice.")
            header[parts[0]] = _token(parts[1], MAP_HEADER.fields[parts[0]], f"{path}:{i + 1}: {parts[0]}")
        i += 1
    if i == len(lines):
        raise FileFormatError(
            f"{path} is not a Moving AI map: it needs 'type', 'height', 'width' and 'map' lines."
        )
    MAP_HEADER.check(header, f"{path}:")
    height, width = header["height"], header["width"]
    if height * width > MAX_CELLS:
        raise FileFormatError(
            f"{path}: a {width} x {height} map has {width * height:,} cells, more than the "
            f"{MAX_CELLS:,} a map may have."
        )
    rows = [r.removesuffix("\r") for r in lines[i + 1 : i + 1 + height]]
    for n, row in enumerate(rows, start=i + 2):
        if len(row) != width:
            raise FileFormatError(f"{path}:{n}: a row of {len(row)} cells, expected {width}.")
        bad = set(row) - _PASSABLE - _BLOCKED
        if bad:
            raise FileFormatError(f"{path}:{n}: unknown map characters {sorted(bad)!r}.")
    if len(rows) != height:
        raise FileFormatError(f"{path}: {len(rows)} rows after 'map', expected {height}.")
    trailing = [n for n, line in enumerate(lines[i + 1 + height :], start=i + 2 + height) if line.strip()]
    if trailing:
        raise FileFormatError(f"{path}:{trailing[0]}: text after the {height} rows of the map.")
    return rows


def load_movingai_map(
    path: str | Path,
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
) -> Environment:
    """Read a Moving AI ``.map`` file as an environment.

    The cell in column ``x`` and row ``y`` is the unit square centred at ``(x, y)``; blocked
    cells (``@ O T W``) are obstacles, merged into horizontal runs. Graph points lie at cell
    centres (the lattice origin is ``(0, 0)``), so with the ``grid8`` graph the 8 moves and the
    no-corner-cutting rule are exactly Moving AI's. Without ``start``/``goal`` the first and last
    free cells are used.
    """
    path = Path(path)
    rows = _read_movingai_grid(path)
    height, width = len(rows), len(rows[0]) if rows else 0
    blocked = np.array([[c in _BLOCKED for c in r] for r in rows], dtype=bool)
    boxes: list[Polygon] = []
    for y in range(height):
        row = blocked[y]
        if not row.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate(([0], row.astype(np.int8), [0]))))
        for x0, x1 in zip(edges[::2], edges[1::2], strict=True):
            boxes.append(box(x0 - 0.5, y - 0.5, x1 - 0.5, y + 0.5))
    free = np.argwhere(~blocked)
    if len(free) == 0:
        raise EnvironmentError_(f"{path}: the map has no passable cell.")
    default_start = (float(free[0][1]), float(free[0][0]))
    default_goal = (float(free[-1][1]), float(free[-1][0]))
    return Environment(
        bounds=(-0.5, -0.5, width - 0.5, height - 0.5),
        obstacles=tuple(boxes),
        start=default_start if start is None else as_point(start, "start"),
        goal=default_goal if goal is None else as_point(goal, "goal"),
        origin=(0.0, 0.0),
        name=path.stem,
    )


@dataclass(frozen=True, kw_only=True)
class ScenarioProblem:
    """One row of a Moving AI ``.scen`` file."""

    bucket: int
    """The file's difficulty bucket."""
    start: tuple[float, float]
    """Start cell (column, row)."""
    goal: tuple[float, float]
    """Goal cell (column, row)."""
    optimal_length: float
    """The published optimal length (octile moves, no corner cutting)."""
    line: int = 0
    """The problem's line in its file (1-based; 0 when not read from a file)."""


def load_movingai_scen(
    path: str | Path, *, map_path: str | Path | None = None, size: tuple[int, int] | None = None
) -> list[ScenarioProblem]:
    """Read the problems of a Moving AI ``.scen`` file (``version 1``: :data:`SCEN_FIELDS`).

    With ``map_path`` (and its ``size``, width by height), each problem must name that map
    (its file name) and its size, and its cells must lie on it: a ``.scen`` file names the map
    it was made for.

    Raises:
        FileFormatError: a line does not have the nine fields of their types, or disagrees
            with the map; the message names the file and the line.

    """
    path = Path(path)
    lines = read_text(path).split("\n")
    problems = []
    for n, line in enumerate(lines, start=1):
        line = line.removesuffix("\r")
        if not line.strip():
            continue
        if line.startswith("version"):
            if n != 1 or line.split() not in (["version", "1"], ["version", "1.0"]):
                raise FileFormatError(f"{path}:{n}: expected 'version 1' on the first line, got {line!r}.")
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        if len(parts) != len(SCEN_FIELDS):
            raise FileFormatError(f"{path}:{n}: expected {len(SCEN_FIELDS)} fields, got {len(parts)}.")
        v = [
            _token(t.strip(), spec, f"{path}:{n}: {name}")
            for t, (name, spec) in zip(parts, SCEN_FIELDS, strict=True)
        ]
        if 0 < v[8] < 1:  # a path of moves is 0 long or at least one move
            raise FileFormatError(
                f"{path}:{n}: optimal length must be 0 or at least 1 (one move), got {parts[8].strip()!r}."
            )
        if map_path is not None and Path(v[1]).name != Path(map_path).name:
            raise FileFormatError(
                f"{path}:{n}: the problem is of map {v[1]!r}, not of {Path(map_path).name!r}."
            )
        if size is not None:
            if (v[2], v[3]) != size:
                raise FileFormatError(
                    f"{path}:{n}: the problem is of a {v[2]} x {v[3]} map, not {size[0]} x {size[1]}."
                )
            if not (v[4] < size[0] and v[6] < size[0] and v[5] < size[1] and v[7] < size[1]):
                raise FileFormatError(f"{path}:{n}: a cell outside the {size[0]} x {size[1]} map.")
        problems.append(
            ScenarioProblem(
                bucket=v[0],
                start=(float(v[4]), float(v[5])),
                goal=(float(v[6]), float(v[7])),
                optimal_length=float(v[8]),
                line=n,
            )
        )
    return problems
