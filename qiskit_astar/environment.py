"""Environments: a rectangular domain, polygonal obstacles, a start and a goal (SPEC 3).

An :class:`Environment` is immutable and validated when it is made. It is read from and
written to GeoJSON, read from Moving AI ``.map`` files, or generated for the paper's six
scenarios by :func:`generate_scenario`.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, TypeAlias

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import MultiPolygon, Point, Polygon, box, mapping, shape

from .exceptions import EnvironmentError_

__all__ = [
    "SCENARIOS",
    "Environment",
    "Scenario",
    "ScenarioProblem",
    "generate_scenario",
    "load_movingai_map",
    "load_movingai_scen",
]

Obstacle: TypeAlias = Polygon | MultiPolygon


def _point(value: Iterable[float], what: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise EnvironmentError_(f"{what} must be a pair of numbers x, y, got {value!r}.") from exc
    if not (math.isfinite(x) and math.isfinite(y)):
        raise EnvironmentError_(f"{what} must be finite, got ({x}, {y}).")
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
        if not (xmin < xmax and ymin < ymax):
            raise EnvironmentError_(
                f"Environment.bounds must have xmin < xmax and ymin < ymax, got {self.bounds!r}."
            )
        object.__setattr__(self, "bounds", (xmin, ymin, xmax, ymax))
        obstacles = tuple(self.obstacles)
        for i, ob in enumerate(obstacles):
            if not isinstance(ob, Polygon | MultiPolygon):
                raise EnvironmentError_(
                    f"obstacle {i} must be a shapely Polygon or MultiPolygon, got {type(ob).__name__}."
                )
            if ob.is_empty:
                raise EnvironmentError_(f"obstacle {i} is empty.")
            if not ob.is_valid:
                raise EnvironmentError_(
                    f"obstacle {i} is not a valid polygon: {shapely.is_valid_reason(ob)}."
                )
        object.__setattr__(self, "obstacles", obstacles)
        if self.origin is not None:
            object.__setattr__(self, "origin", _point(self.origin, "Environment.origin"))
        for what in ("start", "goal"):
            p = _point(getattr(self, what), f"Environment.{what}")
            object.__setattr__(self, what, p)
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise EnvironmentError_(
                    f"{what} {p} is outside the domain [{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}]."
                )
            if not self.is_free(p):
                raise EnvironmentError_(f"{what} {p} is inside or on an obstacle.")

    # ----------------------------------------------------------------- geometry
    @property
    def domain(self) -> Polygon:
        """The domain rectangle as a shapely Polygon."""
        return box(*self.bounds)

    @cached_property
    def union(self) -> Any:
        """The union of all obstacles (a shapely geometry, empty when there are none)."""
        return shapely.union_all(self.obstacles) if self.obstacles else Polygon()

    @cached_property
    def tree(self) -> shapely.STRtree:
        """An STR-tree over the obstacles, for bulk intersection queries."""
        return shapely.STRtree(np.asarray(self.obstacles, dtype=object))

    def blocked(self, geometries: np.ndarray) -> np.ndarray:
        """For an array of shapely geometries, whether each touches some obstacle."""
        hit = np.zeros(len(geometries), dtype=bool)
        if self.obstacles and len(geometries):
            hit[self.tree.query(geometries, predicate="intersects")[0]] = True
        return hit

    @property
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
        """Distances ``d(p, O_i)`` of each point to each obstacle, shape ``(len(points), m)``."""
        pts = shapely.points(np.asarray(points, dtype=float).reshape(-1, 2))
        obs = np.asarray(self.obstacles, dtype=object)
        if obs.size == 0:
            return np.zeros((len(pts), 0))
        return shapely.distance(pts[:, None], obs[None, :])

    def fingerprint(self) -> str:
        """A SHA-256 of the canonical GeoJSON, label excluded: equal problems, equal prints."""
        data = self.to_geojson()
        data.pop("name", None)
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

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
        return Environment(**fields)

    # ----------------------------------------------------------------- GeoJSON
    def to_geojson(self) -> dict[str, Any]:
        """The environment as a GeoJSON FeatureCollection (SPEC 3)."""
        features: list[dict[str, Any]] = [
            {"type": "Feature", "properties": {}, "geometry": mapping(ob)} for ob in self.obstacles
        ]
        for role in ("start", "goal"):
            features.append(
                {
                    "type": "Feature",
                    "properties": {"role": role},
                    "geometry": {"type": "Point", "coordinates": list(getattr(self, role))},
                }
            )
        out: dict[str, Any] = {
            "type": "FeatureCollection",
            "bbox": list(self.bounds),
            "features": features,
        }
        if self.origin is not None:
            out["origin"] = list(self.origin)
        if self.name:
            out["name"] = self.name
        return _listify(out)

    def save_geojson(self, path: str | Path) -> None:
        """Write :meth:`to_geojson` to ``path`` atomically."""
        from ._io import atomic_write_text

        atomic_write_text(Path(path), json.dumps(self.to_geojson(), indent=1) + "\n")

    @classmethod
    def from_geojson(
        cls,
        data: dict[str, Any],
        *,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        name: str = "",
    ) -> Environment:
        """Build an environment from a GeoJSON FeatureCollection.

        ``start`` and ``goal`` override the Point features with ``role`` start/goal.

        Raises:
            EnvironmentError_: the collection is malformed, holds a non-polygon obstacle or an
                invalid polygon, or lacks a bbox, start or goal.

        """
        if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
            got = data.get("type") if isinstance(data, dict) else type(data).__name__
            raise EnvironmentError_(f"GeoJSON must be a FeatureCollection, got {got!r}.")
        bbox = data.get("bbox")
        if not isinstance(bbox, list) or len(bbox) != 4:
            raise EnvironmentError_(
                f"GeoJSON needs a top-level 'bbox' [xmin, ymin, xmax, ymax] (the domain), got {bbox!r}."
            )
        features = data.get("features")
        if not isinstance(features, list):
            raise EnvironmentError_("GeoJSON 'features' must be a list.")
        obstacles: list[Obstacle] = []
        points: dict[str, tuple[float, float]] = {}
        for i, feat in enumerate(features):
            if not isinstance(feat, dict) or not isinstance(feat.get("geometry"), dict):
                raise EnvironmentError_(f"GeoJSON feature {i} has no geometry object.")
            geom_type = feat["geometry"].get("type")
            role = (feat.get("properties") or {}).get("role")
            try:
                geom = shape(feat["geometry"])
            except Exception as exc:  # shapely raises several types for bad coordinates
                raise EnvironmentError_(f"GeoJSON feature {i} ({geom_type}) is malformed: {exc}.") from exc
            if geom_type == "Point" and role in ("start", "goal"):
                points[role] = (geom.x, geom.y)
            elif geom_type in ("Polygon", "MultiPolygon"):
                if not geom.is_valid:
                    raise EnvironmentError_(
                        f"GeoJSON feature {i} is not a valid polygon: {shapely.is_valid_reason(geom)}."
                    )
                obstacles.append(geom)
            else:
                raise EnvironmentError_(
                    f"GeoJSON feature {i} has geometry {geom_type!r}; obstacles must be Polygon or "
                    "MultiPolygon, points need property role 'start' or 'goal'."
                )
        if start is not None:
            points["start"] = _point(start, "start")
        if goal is not None:
            points["goal"] = _point(goal, "goal")
        for role in ("start", "goal"):
            if role not in points:
                raise EnvironmentError_(
                    f"no {role}: add a Point feature with property role={role!r} or pass --{role}."
                )
        origin = data.get("origin")
        return cls(
            bounds=tuple(bbox),  # type: ignore[arg-type]
            obstacles=tuple(obstacles),
            start=points["start"],
            goal=points["goal"],
            origin=None if origin is None else _point(origin, "GeoJSON 'origin'"),
            name=name or str(data.get("name", "")),
        )

    @classmethod
    def load_geojson(cls, path: str | Path, **kwargs: Any) -> Environment:
        """Read :meth:`from_geojson` from a file."""
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except OSError as exc:
            raise EnvironmentError_(f"cannot read {path}: {exc.strerror}.") from exc
        except json.JSONDecodeError as exc:
            raise EnvironmentError_(f"{path} is not JSON: {exc}.") from exc
        kwargs.setdefault("name", path.stem)
        return cls.from_geojson(data, **kwargs)


def _listify(obj: Any) -> Any:
    """Turn the tuples that shapely's ``mapping`` returns into lists (canonical JSON)."""
    if isinstance(obj, dict):
        return {k: _listify(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_listify(v) for v in obj]
    return obj


# ---------------------------------------------------------------------- Moving AI
_PASSABLE = frozenset(".GS")
_BLOCKED = frozenset("@OTW")


def _read_movingai_grid(path: Path) -> list[str]:
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise EnvironmentError_(f"cannot read {path}: {exc.strerror}.") from exc
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if len(parts) == 2:
            header[parts[0]] = parts[1]
        i += 1
    try:
        height, width = int(header["height"]), int(header["width"])
    except (KeyError, ValueError) as exc:
        raise EnvironmentError_(
            f"{path} is not a Moving AI map: it needs 'height H', 'width W' and 'map' lines."
        ) from exc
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
        start=default_start if start is None else _point(start, "start"),
        goal=default_goal if goal is None else _point(goal, "goal"),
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


def load_movingai_scen(path: str | Path) -> list[ScenarioProblem]:
    """Read the problems of a Moving AI ``.scen`` file (version 1)."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise EnvironmentError_(f"cannot read {path}: {exc.strerror}.") from exc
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
                )
            )
        except ValueError as exc:
            raise EnvironmentError_(f"{path}:{n}: {exc}.") from exc
    return problems


# ---------------------------------------------------------------------- generator
@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One of the paper's experimental settings (section 4.1, SPEC 8)."""

    name: str
    """Short name, ``"<size>-<density %>"``."""
    size: int
    """The domain is ``[0, size] x [0, size]``."""
    density: float
    """Target fraction of the domain covered by obstacles."""
    obstacles: int
    """Number of obstacles."""
    start: tuple[float, float]
    """Start point."""
    goal: tuple[float, float]
    """Goal point."""


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(name="20-17", size=20, density=0.17, obstacles=4, start=(2, 2), goal=(18, 18)),
        Scenario(name="20-30", size=20, density=0.30, obstacles=8, start=(2, 2), goal=(18, 18)),
        Scenario(name="20-35", size=20, density=0.35, obstacles=13, start=(2, 2), goal=(18, 18)),
        Scenario(name="30-17", size=30, density=0.17, obstacles=7, start=(2, 2), goal=(28, 28)),
        Scenario(name="30-30", size=30, density=0.30, obstacles=10, start=(2, 2), goal=(28, 28)),
        Scenario(name="30-35", size=30, density=0.35, obstacles=32, start=(2, 2), goal=(28, 28)),
    )
}
"""The paper's six scenarios by name."""

_DENSITY_TOLERANCE = 0.001  # the generator aims well inside the promised one point


def _star_polygon(rng: np.random.Generator, centre: np.ndarray, radius: float) -> Polygon:
    """A random simple polygon, star-shaped about ``centre`` (sorted angles, random radii)."""
    n = int(rng.integers(5, 10))
    angles = (np.arange(n) + rng.uniform(0, 0.8, n)) * (2 * np.pi / n)  # gaps < pi: simple
    radii = radius * rng.uniform(0.55, 1.0, n)
    xy = centre + np.column_stack((radii * np.cos(angles), radii * np.sin(angles)))
    return Polygon(xy)


def generate_scenario(name: str, *, seed: int = 0, max_attempts: int = 500) -> Environment:
    """Generate one of the paper's scenarios (SPEC 3, 8) reproducibly from a seed.

    Random simple polygons, as many as the paper says, are placed uniformly and scaled
    together until the union covers the target density (within 0.1 percentage points); a
    layout is kept only if start and goal are free, at least half a unit from any obstacle,
    and joined in the default ``knn`` graph.

    Example:
        >>> env = generate_scenario("20-30", seed=1)
        >>> abs(env.density - 0.30) < 0.01, len(env.obstacles)
        (True, 8)

    Raises:
        ValueError: the name is not one of :data:`SCENARIOS`, or no layout was found.

    """
    from .graph import GraphConfig, build_graph

    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; choose one of {', '.join(SCENARIOS)}.")
    sc = SCENARIOS[name]
    rng = np.random.default_rng([seed, sc.size, round(sc.density * 100), sc.obstacles])
    domain = box(0, 0, sc.size, sc.size)
    area = domain.area
    keep_clear = shapely.union_all([Point(sc.start).buffer(0.5), Point(sc.goal).buffer(0.5)])
    for _ in range(max_attempts):
        centres = rng.uniform(0, sc.size, size=(sc.obstacles, 2))
        base_r = math.sqrt(sc.density * area / sc.obstacles / math.pi)
        shapes = [_star_polygon(rng, c, 1.0) for c in centres]

        def covered(scale: float, shapes: list[Polygon] = shapes, centres: np.ndarray = centres) -> float:
            polys = [
                shapely.affinity.scale(p, scale, scale, origin=(c[0], c[1]))
                for p, c in zip(shapes, centres, strict=True)
            ]
            return shapely.union_all(polys).intersection(domain).area / area

        lo, hi = 0.0, 4.0 * base_r
        if covered(hi) < sc.density:
            continue
        for _ in range(60):
            mid = (lo + hi) / 2
            got = covered(mid)
            if abs(got - sc.density) <= _DENSITY_TOLERANCE:
                break
            lo, hi = (mid, hi) if got < sc.density else (lo, mid)
        else:
            continue
        obstacles = tuple(
            shapely.affinity.scale(p, mid, mid, origin=(c[0], c[1]))
            for p, c in zip(shapes, centres, strict=True)
        )
        if shapely.union_all(obstacles).intersects(keep_clear):
            continue
        env = Environment(
            bounds=(0, 0, sc.size, sc.size),
            obstacles=obstacles,
            start=sc.start,
            goal=sc.goal,
            name=f"{name}/seed{seed}",
        )
        graph = build_graph(env, GraphConfig())
        if graph.connected():
            return env
    raise ValueError(f"no layout for scenario {name!r} with seed {seed} in {max_attempts} attempts.")
