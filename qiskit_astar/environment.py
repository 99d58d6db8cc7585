"""Environments: a rectangular domain, polygonal obstacles, a start and a goal.

An :class:`Environment` is immutable and validated when it is made. The readers and writers
are in :mod:`qiskit_astar.io` (GeoJSON, Moving AI); the paper's scenarios in
:mod:`qiskit_astar.scenarios`.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, TypeAlias

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import MultiPolygon, Point, Polygon, box, mapping

from ._geometry_core import rectangle_distances
from .exceptions import EnvironmentError_, InvalidType
from .params import SMALLEST_NORMAL, is_subnormal

__all__ = ["Environment", "Obstacle", "as_point"]

_GEOMETRY_CACHES = ("union", "tree", "_rectangles", "_obstacles_json", "density", "_local_geometry")
"""Cached properties that depend on the bounds, obstacles and origin only."""

_FEW_PARTS = 64  # above this many union parts, near_xy queries the STR-tree instead of buffering

Obstacle: TypeAlias = Polygon | MultiPolygon


def as_point(value: Iterable[float], what: str) -> tuple[float, float]:
    """``value`` as a finite ``(x, y)``, else
    :class:`~qiskit_astar.exceptions.EnvironmentError_` naming ``what``.
    """
    try:
        x, y = (float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise EnvironmentError_(f"{what} must be a pair of numbers x, y, got {value!r}.") from exc
    if not (math.isfinite(x) and math.isfinite(y)):
        raise EnvironmentError_(f"{what} must be finite, got ({x}, {y}).")
    if is_subnormal(x) or is_subnormal(y):
        raise EnvironmentError_(
            f"{what} has a subnormal coordinate ({x:g}, {y:g}): write 0 or a normal number."
        )
    return (x, y)


@dataclass(frozen=True, kw_only=True, eq=False)
class Environment:
    """A 2-D planning problem: domain ``[xmin, xmax] x [ymin, ymax]``, obstacles, start, goal.

    Obstacles are closed sets (eq 3): a point on an obstacle's boundary is not free. Obstacles
    may overlap or touch each other; where they touch, the zero-width passage is closed.

    Example:
        >>> from shapely.geometry import box
        >>> env = Environment(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)],
        ...                   start=(1, 1), goal=(9, 1))
        >>> round(env.density, 3)
        0.16

    """

    bounds: tuple[float, float, float, float]
    """Domain ``(xmin, ymin, xmax, ymax)``; ``xmin < xmax`` and ``ymin < ymax``."""
    obstacles: tuple[Obstacle, ...] = ()
    """Valid shapely Polygons or MultiPolygons."""
    start: tuple[float, float]
    """Start point; inside the domain and outside every obstacle."""
    goal: tuple[float, float]
    """Goal point; inside the domain and outside every obstacle."""
    origin: tuple[float, float] | None = None
    """A point of the sampling lattice (eq 4); ``None`` means ``(xmin, ymin)``."""
    name: str = ""
    """A label for reports (scenario name, file name)."""

    def __post_init__(self) -> None:
        try:
            xmin, ymin, xmax, ymax = (float(b) for b in self.bounds)
        except (TypeError, ValueError) as exc:
            raise EnvironmentError_(
                f"Environment.bounds must be (xmin, ymin, xmax, ymax), got {self.bounds!r}."
            ) from exc
        if not all(math.isfinite(b) for b in (xmin, ymin, xmax, ymax)):
            raise EnvironmentError_(f"Environment.bounds must be finite, got {self.bounds!r}.")
        if any(is_subnormal(b) for b in (xmin, ymin, xmax, ymax)):
            raise EnvironmentError_(
                f"Environment.bounds has a subnormal coordinate, got {self.bounds!r}: write 0 or a "
                "normal number."
            )
        if not (xmin < xmax and ymin < ymax):
            raise EnvironmentError_(
                f"Environment.bounds must have xmin < xmax and ymin < ymax, got {self.bounds!r}."
            )
        if not (math.isfinite(xmax - xmin) and math.isfinite(ymax - ymin)):
            raise EnvironmentError_(
                f"Environment.bounds span more than a float can hold (width {xmax - xmin}, height "
                f"{ymax - ymin}), got {self.bounds!r}."
            )
        object.__setattr__(self, "bounds", (xmin, ymin, xmax, ymax))
        _check_scale(self.bounds)
        _check_precision(self.bounds)
        object.__setattr__(self, "obstacles", _checked_obstacles(self.obstacles))
        if self.origin is not None:
            object.__setattr__(self, "origin", as_point(self.origin, "Environment.origin"))
        self._check_endpoints()

    def _check_endpoints(self) -> None:
        xmin, ymin, xmax, ymax = self.bounds
        for what in ("start", "goal"):
            p = as_point(getattr(self, what), f"Environment.{what}")
            object.__setattr__(self, what, p)
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise EnvironmentError_(
                    f"{what} {p} is outside the domain [{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}]."
                )
            if not self.is_free(p):
                raise EnvironmentError_(f"{what} {p} is inside or on an obstacle.")

    # ----------------------------------------------------------------- geometry
    @property
    def offset(self) -> tuple[float, float]:
        """The domain's lower-left corner: the origin of :meth:`local` coordinates."""
        return (self.bounds[0], self.bounds[1])

    @property
    def tolerance(self) -> float:
        """:data:`TOLERANCE` times the domain's larger side: the distance below which two points
        are one, in the environment's own units.
        """
        xmin, ymin, xmax, ymax = self.bounds
        return TOLERANCE * max(xmax - xmin, ymax - ymin)

    def local(self) -> Environment:
        """The same environment with the domain's lower-left corner at ``(0, 0)``.

        Geometry is computed there (unions, buffers, visibility, tolerances), so it is as
        exact for a scene in projected coordinates millions of metres from the origin as for
        one at the origin; results are translated back by :attr:`offset`.
        """
        if self.offset == (0.0, 0.0):
            return self
        if "_local" not in self.__dict__:
            dx, dy = -self.bounds[0], -self.bounds[1]
            base = self._local_geometry  # shared by environments of one geometry (a map's problems)
            base.union  # noqa: B018 - computed once there, shared by every local copy
            start, goal = (self.start[0] + dx, self.start[1] + dy), (self.goal[0] + dx, self.goal[1] + dy)
            self.__dict__["_local"] = base.replace(start=start, goal=goal, name=self.name)
        return self.__dict__["_local"]

    @cached_property
    def _local_geometry(self) -> Environment:
        dx, dy = -self.bounds[0], -self.bounds[1]
        moved = object.__new__(Environment)
        values: dict[str, Any] = {
            "bounds": (0.0, 0.0, self.bounds[2] + dx, self.bounds[3] + dy),
            "obstacles": tuple(shapely.affinity.translate(ob, dx, dy) for ob in self.obstacles),
            "start": (self.start[0] + dx, self.start[1] + dy),
            "goal": (self.goal[0] + dx, self.goal[1] + dy),
            "origin": None if self.origin is None else (self.origin[0] + dx, self.origin[1] + dy),
            "name": self.name,
        }
        for name, value in values.items():
            object.__setattr__(moved, name, value)
        return moved

    @property
    def domain(self) -> Polygon:
        """The domain rectangle as a shapely Polygon."""
        return box(*self.bounds)

    @cached_property
    def union(self) -> Any:
        """The union of all obstacles (a shapely geometry, empty when there are none), prepared."""
        union = shapely.union_all(self.obstacles) if self.obstacles else Polygon()
        shapely.prepare(union)
        return union

    @cached_property
    def tree(self) -> shapely.STRtree:
        """An STR-tree over the obstacles, for bulk intersection queries."""
        return shapely.STRtree(np.asarray(self.obstacles, dtype=object))

    def blocked_xy(self, points: np.ndarray) -> np.ndarray:
        """For ``(N, 2)`` coordinates, whether each point touches some obstacle (no geometries made)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if not self.obstacles:
            return np.zeros(len(points), dtype=bool)
        return shapely.intersects_xy(self.union, points[:, 0], points[:, 1])

    def near_xy(self, points: np.ndarray, distance: float) -> np.ndarray:
        """For ``(N, 2)`` coordinates, ``True`` for every point within ``distance`` of an obstacle
        (and possibly a few slightly farther).

        A union of few parts (a maze's walls) is buffered by 1 % more than ``distance``, which
        covers the chords that approximate the buffer's round corners, and the points are
        tested against it without making point geometries; buffering hundreds of parts merges
        them, which costs more than an STR-tree ``dwithin`` query of the points, used then.
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if not self.obstacles:
            return np.zeros(len(points), dtype=bool)
        if shapely.get_num_geometries(self.union) > _FEW_PARTS:
            near = np.zeros(len(points), dtype=bool)
            near[self.tree.query(shapely.points(points), predicate="dwithin", distance=distance)[0]] = True
            return near
        grown = self.union.buffer(distance * 1.01 + self.tolerance)
        shapely.prepare(grown)
        return shapely.intersects_xy(grown, points[:, 0], points[:, 1])

    def blocked(self, geometries: np.ndarray) -> np.ndarray:
        """For an array of shapely geometries, whether each touches some obstacle."""
        hit = np.zeros(len(geometries), dtype=bool)
        if self.obstacles and len(geometries):
            hit[self.tree.query(geometries, predicate="intersects")[0]] = True
        return hit

    @cached_property
    def density(self) -> float:
        """Fraction of the domain's area covered by the union of the obstacles."""
        if not self.obstacles:
            return 0.0
        return float(self.union.intersection(self.domain).area / self.domain.area)

    @property
    def lattice_origin(self) -> tuple[float, float]:
        """The lattice point that candidate points are counted from (eq 4)."""
        return self.origin if self.origin is not None else (self.bounds[0], self.bounds[1])

    def is_free(self, point: Sequence[float]) -> bool:
        """Whether ``point`` lies outside every obstacle (boundaries are not free)."""
        return not self.blocked(np.array([Point(point)], dtype=object))[0]

    def obstacle_distances(self, points: np.ndarray) -> np.ndarray:
        """Distances ``d(p, O_i)`` of each point to each obstacle, shape ``(len(points), m)``.

        Axis-aligned rectangles (every obstacle of a Moving AI map) are measured by a compiled
        loop, the other polygons by shapely; both are exact.
        """
        xy = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 2))
        rect, boxes = self._rectangles
        if rect.all():
            return rectangle_distances(xy, boxes)
        out = np.empty((len(xy), len(self.obstacles)))
        if rect.any():
            out[:, rect] = rectangle_distances(xy, boxes)
        if not rect.all():
            obs = np.asarray(self.obstacles, dtype=object)[~rect]
            out[:, ~rect] = shapely.distance(shapely.points(xy)[:, None], obs[None, :])
        return out

    @cached_property
    def _rectangles(self) -> tuple[np.ndarray, np.ndarray]:
        """Which obstacles are axis-aligned rectangles, and their bounds ``(xmin, ymin, xmax, ymax)``."""
        bounds = np.array([ob.bounds for ob in self.obstacles]).reshape(-1, 4)
        area = (bounds[:, 2] - bounds[:, 0]) * (bounds[:, 3] - bounds[:, 1])
        is_rect = np.array(
            [
                isinstance(ob, Polygon) and not ob.interiors and ob.area == a
                for ob, a in zip(self.obstacles, area, strict=True)
            ],
            dtype=bool,
        )
        return is_rect, bounds[is_rect]

    def influence(self, points: np.ndarray) -> np.ndarray:
        """Obstacle influence ``I(p) = sum_i 1 / d(p, O_i)^2`` (eq 12) of each point; inf on an
        obstacle, 0 without obstacles. Computed in chunks, so memory stays bounded.
        """
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        out = np.zeros(len(xy))
        if not self.obstacles:
            return out
        step = max(1, 4_000_000 // len(self.obstacles))
        with np.errstate(divide="ignore"):
            for i in range(0, len(xy), step):
                out[i : i + step] = np.sum(1.0 / self.obstacle_distances(xy[i : i + step]) ** 2, axis=1)
        return out

    def fingerprint(self) -> str:
        """A SHA-256 of the geometry, start, goal and lattice origin (label excluded): equal
        problems, equal prints. Cache keys use it.

        The text hashed is ``json.dumps`` of ``{"bounds", "goal", "obstacles", "origin",
        "start"}`` with sorted keys and no spaces; the obstacles' part is serialised once per
        geometry (environments made by :meth:`replace` share it).
        """
        part = {"bounds": self.bounds, "goal": self.goal, "origin": self.origin, "start": self.start}
        pieces = {k: json.dumps(v, sort_keys=True, separators=(",", ":")) for k, v in part.items()}
        pieces["obstacles"] = self._obstacles_json
        text = "{" + ",".join(f'"{k}":{pieces[k]}' for k in sorted(pieces)) + "}"
        return hashlib.sha256(text.encode()).hexdigest()

    @cached_property
    def _obstacles_json(self) -> str:
        return json.dumps([mapping(ob) for ob in self.obstacles], sort_keys=True, separators=(",", ":"))

    def replace(self, **changes: Any) -> Environment:
        """A copy with some fields changed (validated again)."""
        fields: dict[str, Any] = {
            "bounds": self.bounds,
            "obstacles": self.obstacles,
            "start": self.start,
            "goal": self.goal,
            "origin": self.origin,
            "name": self.name,
        }
        fields.update(changes)
        same = all(fields[k] is getattr(self, k) for k in ("bounds", "obstacles", "origin"))
        if not same:
            return Environment(**fields)
        # The same geometry (a .scen file's problems on one map): the obstacles are not checked
        # again, and what was computed of them is shared.
        new = object.__new__(Environment)
        for name, value in fields.items():
            object.__setattr__(new, name, value)
        for cached in _GEOMETRY_CACHES:
            if cached in self.__dict__:
                new.__dict__[cached] = self.__dict__[cached]
        new._check_endpoints()
        return new


SIZES = (1e-100, 1e100)
"""The widths and heights a domain may have: geometry is computed to :data:`TOLERANCE` of the
domain's size, and its area, density and tolerances must be ordinary floats."""

TOLERANCE = 1e-9
"""How close two points are to count as one, and how far a buffer reaches past a distance, as
a fraction of the domain's size (:attr:`Environment.tolerance`): a scene and its copy scaled by
any factor give the same graph."""


def _check_scale(bounds: tuple[float, float, float, float]) -> None:
    """Refuse a domain whose size a float cannot compute with (its area or tolerances)."""
    low, high = SIZES
    width, height = bounds[2] - bounds[0], bounds[3] - bounds[1]
    if not (low <= width <= high and low <= height <= high):
        raise EnvironmentError_(
            f"Environment.bounds {bounds!r}: width {width:g} and height {height:g} must each lie in "
            f"[{low:g}, {high:g}] (give the coordinates in other units)."
        )


def _check_precision(bounds: tuple[float, float, float, float]) -> None:
    """Refuse a domain so small for how far it lies from the origin that a float cannot hold
    its points to a millionth of its size (a 30 m scene at 1e16 m: steps of 2 m).
    """
    xmin, ymin, xmax, ymax = bounds
    step = max(math.ulp(max(abs(xmin), abs(xmax))), math.ulp(max(abs(ymin), abs(ymax))))
    size = min(xmax - xmin, ymax - ymin)
    if step > size * 1e-6:
        raise EnvironmentError_(
            f"Environment.bounds {bounds!r}: at this distance from the origin a float holds coordinates "
            f"to steps of {step:g}, more than a millionth of the domain's size ({size:g}); give the "
            "coordinates relative to a nearer origin."
        )


def _checked_obstacles(given: Any) -> tuple[Obstacle, ...]:
    """The obstacles as a tuple, each a valid non-empty Polygon or MultiPolygon."""
    try:
        obstacles = tuple(given)
    except TypeError:
        raise InvalidType(
            f"Environment.obstacles must be a sequence of shapely Polygons, got {type(given).__name__}."
        ) from None
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Polygon | MultiPolygon):
            raise EnvironmentError_(
                f"obstacle {i} must be a shapely Polygon or MultiPolygon, got {type(ob).__name__}."
            )
        if ob.is_empty:
            raise EnvironmentError_(f"obstacle {i} is empty.")
        if not ob.is_valid:
            raise EnvironmentError_(f"obstacle {i} is not a valid polygon: {shapely.is_valid_reason(ob)}.")
    if obstacles:  # GEOS's prepared and plain predicates disagree beside a subnormal coordinate
        coords, which = shapely.get_coordinates(np.asarray(obstacles, dtype=object), return_index=True)
        tiny = (np.abs(coords) > 0) & (np.abs(coords) < SMALLEST_NORMAL)
        if tiny.any():
            row = int(np.argmax(tiny.any(axis=1)))
            value = float(coords[row][tiny[row]][0])
            raise EnvironmentError_(
                f"obstacle {int(which[row])} has a subnormal coordinate ({value:g}): "
                "write 0 or a normal number."
            )
    return obstacles
