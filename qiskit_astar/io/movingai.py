"""Moving AI benchmark files (Sturtevant 2012): ``.map`` grids and ``.scen`` problem lists.

The cell in column ``x`` and row ``y`` is the unit square centred at ``(x, y)``, so with the
``grid8`` graph the 8 moves and the no-corner-cutting rule are exactly Moving AI's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon, box

from ..environment import Environment, as_point
from ..exceptions import EnvironmentError_

__all__ = ["ScenarioProblem", "load_movingai_map", "load_movingai_scen"]


def _read_lines(path: Path) -> list[str]:
    try:
        return path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise EnvironmentError_(f"cannot read {path}: {exc.strerror}.") from exc
    except UnicodeDecodeError as exc:
        raise EnvironmentError_(f"{path} is not UTF-8 text (byte {exc.start}).") from exc


MAX_SIDE = 8192
"""Largest map side accepted: larger grids exceed the graph's lattice limit anyway."""

_PASSABLE = frozenset(".GS")
_BLOCKED = frozenset("@OTW")


def _read_movingai_grid(path: Path) -> list[str]:
    lines = _read_lines(path)
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if len(parts) == 2:
            if parts[0] in header and header[parts[0]] != parts[1]:
                raise EnvironmentError_(
                    f"{path}:{i + 1}: '{parts[0]}' is given twice ({header[parts[0]]} and {parts[1]})."
                )
            header[parts[0]] = parts[1]
        i += 1
    try:
        height, width = int(header["height"]), int(header["width"])
    except (KeyError, ValueError) as exc:
        raise EnvironmentError_(
            f"{path} is not a Moving AI map: it needs 'height H', 'width W' and 'map' lines."
        ) from exc
    if not (1 <= height <= MAX_SIDE and 1 <= width <= MAX_SIDE):
        raise EnvironmentError_(
            f"{path}: height and width must be in [1, {MAX_SIDE}], got {height} x {width}."
        )
    rows = [r.rstrip("\r\n") for r in lines[i + 1 : i + 1 + height]]
    if len(rows) != height or any(len(r) < width for r in rows):
        raise EnvironmentError_(f"{path}: expected {height} rows of {width} cells after 'map'.")
    rows = [r[:width] for r in rows]
    bad = set("".join(rows)) - _PASSABLE - _BLOCKED
    if bad:
        raise EnvironmentError_(f"{path}: unknown map characters {sorted(bad)!r}.")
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


def load_movingai_scen(path: str | Path) -> list[ScenarioProblem]:
    """Read the problems of a Moving AI ``.scen`` file (version 1)."""
    path = Path(path)
    lines = _read_lines(path)
    problems = []
    for n, line in enumerate(lines, start=1):
        if not line.strip() or line.startswith("version"):
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        if len(parts) != 9:
            raise EnvironmentError_(f"{path}:{n}: expected 9 fields, got {len(parts)}.")
        try:
            problems.append(
                ScenarioProblem(
                    bucket=int(parts[0]),
                    start=(float(parts[4]), float(parts[5])),
                    goal=(float(parts[6]), float(parts[7])),
                    optimal_length=float(parts[8]),
                    line=n,
                )
            )
        except ValueError as exc:
            raise EnvironmentError_(f"{path}:{n}: {exc}.") from exc
    return problems
