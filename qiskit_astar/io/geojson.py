"""GeoJSON in and out: a FeatureCollection whose top-level ``bbox`` is the domain,
Polygon / MultiPolygon features are obstacles, and Point features with property ``role`` =
``start`` / ``goal`` are the endpoints.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import shapely
from shapely.geometry import mapping, shape

from .._io import atomic_write_text, read_text
from .._schema import AnyJSON, Number, Record, Seq, Spec, Tagged, Text, parse_json
from ..environment import Environment, Obstacle, as_point
from ..exceptions import EnvironmentError_, FileFormatError

__all__ = [
    "GEOJSON_SCHEMA",
    "environment_from_geojson",
    "environment_to_geojson",
    "load_geojson",
    "save_geojson",
]


def environment_to_geojson(env: Environment) -> dict[str, Any]:
    """``env`` as a GeoJSON FeatureCollection.

    Example:
        >>> from shapely.geometry import box
        >>> env = Environment(bounds=(0, 0, 4, 4), obstacles=[box(1, 1, 2, 2)], start=(0, 0), goal=(4, 4))
        >>> environment_from_geojson(environment_to_geojson(env)).fingerprint() == env.fingerprint()
        True

    """
    features: list[dict[str, Any]] = [
        {"type": "Feature", "properties": {}, "geometry": mapping(ob)} for ob in env.obstacles
    ]
    for role in ("start", "goal"):
        features.append(
            {
                "type": "Feature",
                "properties": {"role": role},
                "geometry": {"type": "Point", "coordinates": list(getattr(env, role))},
            }
        )
    out: dict[str, Any] = {"type": "FeatureCollection", "bbox": list(env.bounds), "features": features}
    if env.origin is not None:
        out["origin"] = list(env.origin)
    if env.name:
        out["name"] = env.name
    return _listify(out)


def _listify(obj: Any) -> Any:
    """Turn the tuples that shapely's ``mapping`` returns into lists (canonical JSON)."""
    if isinstance(obj, dict):
        return {k: _listify(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_listify(v) for v in obj]
    return obj


def save_geojson(env: Environment, path: str | Path) -> None:
    """Write :func:`environment_to_geojson` to ``path`` atomically."""
    atomic_write_text(Path(path), json.dumps(environment_to_geojson(env), indent=1) + "\n")


_COORD = Number(low=-1e300, high=1e300)
_POSITION = Seq(_COORD, length=2)
_RING = Seq(_POSITION, min_len=4)


def _geometry(kind: str, coordinates: Spec) -> Record:
    return Record(
        {
            "type": Text(choices=(kind,)),
            "coordinates": coordinates,
            "bbox": Seq(_COORD, min_len=4, max_len=6),
        },
        optional_keys=frozenset({"bbox"}),
    )


GEOMETRY_SCHEMA = Tagged(
    "type",
    {
        "Polygon": _geometry("Polygon", Seq(_RING, min_len=1)),
        "MultiPolygon": _geometry("MultiPolygon", Seq(Seq(_RING, min_len=1), min_len=1)),
        "Point": _geometry("Point", _POSITION),
    },
)
"""A feature's geometry: an obstacle (Polygon, MultiPolygon) or an endpoint (Point), planar
``[x, y]`` positions only."""

FEATURE_SCHEMA = Record(
    {
        "type": Text(choices=("Feature",)),
        "geometry": GEOMETRY_SCHEMA,
        "properties": Record(
            {"role": Text(choices=("start", "goal"), optional=True)},
            optional_keys=frozenset({"role"}),
            extra=True,  # the user's own metadata: kept in the file, not read
            optional=True,
        ),
        "id": Text(empty=True),
        "bbox": Seq(_COORD, min_len=4, max_len=6),
    },
    optional_keys=frozenset({"properties", "id", "bbox"}),
)
"""One feature: its geometry and, for a Point, ``properties.role`` ``start`` or ``goal``."""

GEOJSON_SCHEMA = Record(
    {
        "type": Text(choices=("FeatureCollection",)),
        "bbox": Seq(_COORD, length=4),
        "features": Seq(FEATURE_SCHEMA),
        "origin": _POSITION,
        "name": Text(empty=True),
        "crs": AnyJSON(),
    },
    optional_keys=frozenset({"origin", "name", "crs"}),
)
"""An environment as a GeoJSON FeatureCollection: its ``bbox`` is the domain, its features the
obstacles and endpoints, ``origin`` a lattice point, ``name`` a label (``crs``, if present, is
not interpreted: coordinates are planar)."""


def environment_from_geojson(
    data: Any,
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    name: str = "",
    source: str = "GeoJSON",
) -> Environment:
    """Build an environment from a GeoJSON FeatureCollection (:data:`GEOJSON_SCHEMA`).

    ``start`` and ``goal`` override the Point features with ``role`` start/goal; ``source``
    names the document in errors (a file name).

    Raises:
        FileFormatError: the document does not follow the schema (naming the field).
        EnvironmentError_: a polygon is invalid, two features have one role, or the start or
            goal is missing or not free.

    """
    doc = GEOJSON_SCHEMA.check(data, f"{source}:")
    obstacles: list[Obstacle] = []
    points: dict[str, tuple[float, float]] = {}
    for i, feat in enumerate(doc["features"]):
        geometry = feat["geometry"]
        geom_type = geometry["type"]
        role = (feat.get("properties") or {}).get("role")
        if geom_type == "Point":
            if role is None:
                raise EnvironmentError_(
                    f"{source}: feature {i} is a Point without property role 'start' or 'goal'; obstacles "
                    "are Polygon or MultiPolygon."
                )
            if role in points:
                raise EnvironmentError_(f"{source}: feature {i} is a second Point with role {role!r}.")
            points[role] = as_point(geometry["coordinates"], f"{source}: feature {i} ({role})")
            continue
        if role is not None:
            raise EnvironmentError_(
                f"{source}: feature {i} has role {role!r} but is a {geom_type}, not a Point."
            )
        try:
            geom = shape(geometry)
        except Exception as exc:  # shapely raises several types for rings it cannot build
            raise EnvironmentError_(f"{source}: feature {i} ({geom_type}) is malformed: {exc}.") from exc
        if geom.is_empty or not geom.is_valid:
            reason = "empty" if geom.is_empty else shapely.is_valid_reason(geom)
            raise EnvironmentError_(f"{source}: feature {i} is not a valid polygon: {reason}.")
        obstacles.append(geom)
    if start is not None:
        points["start"] = as_point(start, "start")
    if goal is not None:
        points["goal"] = as_point(goal, "goal")
    for role in ("start", "goal"):
        if role not in points:
            raise EnvironmentError_(
                f"{source}: no {role}: add a Point feature with property role={role!r} or pass --{role}."
            )
    origin = doc.get("origin")
    try:
        return Environment(
            bounds=tuple(doc["bbox"]),
            obstacles=tuple(obstacles),
            start=points["start"],
            goal=points["goal"],
            origin=None if origin is None else as_point(origin, f"{source}: 'origin'"),
            name=name or str(doc.get("name", "")),
        )
    except EnvironmentError_ as exc:
        raise EnvironmentError_(f"{source}: {exc}") from None


def load_geojson(
    path: str | Path,
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    name: str = "",
) -> Environment:
    """Read :func:`environment_from_geojson` from a file (its stem is the default name).

    Raises:
        FileAccessError: the file cannot be read.
        FileFormatError: it is not UTF-8 strict JSON, nests too deeply, or does not follow the
            schema; the message names the file and the field.
        EnvironmentError_: it describes no valid environment.

    """
    path = Path(path)
    data = parse_json(read_text(path), AnyJSON(), str(path))
    try:
        return environment_from_geojson(
            data, start=start, goal=goal, name=name or path.stem, source=str(path)
        )
    except RecursionError:
        raise FileFormatError(f"{path} nests its geometry too deeply.") from None
