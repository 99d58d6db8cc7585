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

from .._io import atomic_write_text
from ..environment import Environment, Obstacle, as_point
from ..exceptions import EnvironmentError_

__all__ = ["environment_from_geojson", "environment_to_geojson", "load_geojson", "save_geojson"]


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
    path = Path(path)
    try:
        atomic_write_text(path, json.dumps(environment_to_geojson(env), indent=1) + "\n")
    except OSError as exc:
        raise EnvironmentError_(f"cannot write {path}: {exc.strerror}.") from exc


def environment_from_geojson(
    data: Any,
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    name: str = "",
    source: str = "GeoJSON",
) -> Environment:
    """Build an environment from a GeoJSON FeatureCollection.

    ``start`` and ``goal`` override the Point features with ``role`` start/goal; ``source``
    names the document in errors (a file name).

    Raises:
        EnvironmentError_: the collection is malformed, holds a non-polygon obstacle, an
            invalid polygon or two features of one role, or lacks a bbox, start or goal.

    """
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        got = data.get("type") if isinstance(data, dict) else type(data).__name__
        raise EnvironmentError_(f"{source} must be a FeatureCollection, got {got!r}.")
    bbox = data.get("bbox")
    if not isinstance(bbox, list) or len(bbox) != 4:
        raise EnvironmentError_(
            f"{source} needs a top-level 'bbox' [xmin, ymin, xmax, ymax] (the domain), got {bbox!r}."
        )
    features = data.get("features")
    if not isinstance(features, list):
        raise EnvironmentError_(f"{source}: 'features' must be a list.")
    obstacles: list[Obstacle] = []
    points: dict[str, tuple[float, float]] = {}
    for i, feat in enumerate(features):
        if not isinstance(feat, dict) or not isinstance(feat.get("geometry"), dict):
            raise EnvironmentError_(f"{source}: feature {i} has no geometry object.")
        geom_type = feat["geometry"].get("type")
        props = feat.get("properties")
        role = props.get("role") if isinstance(props, dict) else None
        try:
            geom = shape(feat["geometry"])
        except Exception as exc:  # shapely raises several types for bad coordinates
            raise EnvironmentError_(f"{source}: feature {i} ({geom_type}) is malformed: {exc}.") from exc
        if geom_type == "Point" and role in ("start", "goal"):
            if role in points:
                raise EnvironmentError_(f"{source}: feature {i} is a second Point with role {role!r}.")
            if geom.is_empty:
                raise EnvironmentError_(f"{source}: feature {i} ({role}) is an empty Point.")
            points[role] = as_point((geom.x, geom.y), f"{source}: feature {i} ({role})")
        elif geom_type in ("Polygon", "MultiPolygon"):
            if geom.is_empty or not geom.is_valid:
                reason = "empty" if geom.is_empty else shapely.is_valid_reason(geom)
                raise EnvironmentError_(f"{source}: feature {i} is not a valid polygon: {reason}.")
            obstacles.append(geom)
        else:
            raise EnvironmentError_(
                f"{source}: feature {i} has geometry {geom_type!r}; obstacles must be Polygon or "
                "MultiPolygon, points need property role 'start' or 'goal'."
            )
    if start is not None:
        points["start"] = as_point(start, "start")
    if goal is not None:
        points["goal"] = as_point(goal, "goal")
    for role in ("start", "goal"):
        if role not in points:
            raise EnvironmentError_(
                f"{source}: no {role}: add a Point feature with property role={role!r} or pass --{role}."
            )
    origin = data.get("origin")
    return Environment(
        bounds=tuple(bbox),  # type: ignore[arg-type]
        obstacles=tuple(obstacles),
        start=points["start"],
        goal=points["goal"],
        origin=None if origin is None else as_point(origin, f"{source}: 'origin'"),
        name=name or str(data.get("name", "")),
    )


def load_geojson(
    path: str | Path,
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    name: str = "",
) -> Environment:
    """Read :func:`environment_from_geojson` from a file (its stem is the default name).

    Raises:
        EnvironmentError_: the file cannot be read, is not UTF-8 JSON, nests too deeply, or
            describes no valid environment; the message names the file.

    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise EnvironmentError_(f"cannot read {path}: {exc.strerror}.") from exc
    except UnicodeDecodeError as exc:
        raise EnvironmentError_(f"{path} is not UTF-8 text (byte {exc.start}).") from exc
    except json.JSONDecodeError as exc:
        raise EnvironmentError_(f"{path} is not JSON: {exc}.") from exc
    except RecursionError:
        raise EnvironmentError_(f"{path} nests JSON too deeply to be a GeoJSON environment.") from None
    try:
        return environment_from_geojson(
            data, start=start, goal=goal, name=name or path.stem, source=str(path)
        )
    except RecursionError:
        raise EnvironmentError_(f"{path} nests its geometry too deeply.") from None
