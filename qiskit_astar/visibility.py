"""The geometry of the exact ``vertices`` graph (SPEC 3): free space, the corners where a
shortest path can bend, and which corner pairs see each other.

Dijkstra over these corners plus start and goal gives the exact Euclidean shortest path among
the polygons: the lower bound of every planner's length. :func:`qiskit_astar.graph.build_graph`
turns these arrays into a :class:`~qiskit_astar.graph.Graph`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import shapely

from .environment import Environment

__all__ = ["FreeSpace", "free_space", "visible_pairs"]

_EPS = 1e-9


class FreeSpace(NamedTuple):
    """Closed free space and the points a shortest path may bend at."""

    region: shapely.Geometry
    """The domain minus the obstacles, prepared for predicates."""
    corners: np.ndarray
    """Reflex corners of the free space, pinch points removed, shape ``(C, 2)``."""
    pinch: np.ndarray
    """Points where the free space's boundary touches itself (zero-width passages)."""


def free_space(env: Environment) -> FreeSpace:
    """Closed free space F, its reflex corners, and its pinch points (where its boundary touches
    itself, closing a zero-width passage); corners at a pinch point are dropped.
    """
    free = env.domain.difference(env.union) if env.obstacles else env.domain
    free = shapely.orient_polygons(free)  # exteriors counter-clockwise: free space on the left
    polys = list(getattr(free, "geoms", [free]))
    rings = [r for p in polys for r in (p.exterior, *p.interiors)]
    tree = shapely.STRtree(rings)
    left, right = tree.query(rings, predicate="intersects")
    pinch = []
    for i, j in zip(left, right, strict=True):
        if i < j:
            touch = rings[i].intersection(rings[j])
            pinch.extend(shapely.get_coordinates(touch))
    corners = np.unique(np.concatenate([_reflex_corners(r) for r in rings]), axis=0)
    pinch_arr = np.unique(np.asarray(pinch).reshape(-1, 2), axis=0)
    if len(pinch_arr) and len(corners):
        far = np.min(np.linalg.norm(corners[:, None] - pinch_arr[None], axis=2), axis=1) > _EPS
        corners = corners[far]
    shapely.prepare(free)
    return FreeSpace(free, corners, pinch_arr)


def _reflex_corners(ring: shapely.LinearRing) -> np.ndarray:
    """Ring vertices where the free space (on the ring's left) turns right: the only places a
    shortest path can bend.
    """
    xy = shapely.get_coordinates(ring)[:-1]
    if len(xy) < 3:
        return np.zeros((0, 2))
    a = xy - np.roll(xy, 1, axis=0)
    b = np.roll(xy, -1, axis=0) - xy
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return xy[cross < -_EPS * np.hypot(*a.T) * np.hypot(*b.T)]


def visible_pairs(space: FreeSpace, points: np.ndarray) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, of ``points`` whose segment lies in the free space and
    passes through no pinch point, shape ``(E, 2)``.
    """
    n = len(points)
    iu, ju = np.triu_indices(n, k=1)
    segments = shapely.linestrings(np.stack((points[iu], points[ju]), axis=1))
    ok = shapely.covered_by(segments, space.region)
    if len(space.pinch):
        ok &= ~shapely.intersects(segments, shapely.multipoints(space.pinch))
    return np.column_stack((iu, ju))[ok]
