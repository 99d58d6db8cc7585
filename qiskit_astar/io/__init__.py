"""Readers and writers of environments: GeoJSON and Moving AI ``.map`` / ``.scen`` files.

Every error names the file and the item (feature, line) that is wrong.
"""

from __future__ import annotations

from .geojson import environment_from_geojson, environment_to_geojson, load_geojson, save_geojson
from .movingai import ScenarioProblem, load_movingai_map, load_movingai_scen

__all__ = [
    "ScenarioProblem",
    "environment_from_geojson",
    "environment_to_geojson",
    "load_geojson",
    "load_movingai_map",
    "load_movingai_scen",
    "save_geojson",
]
