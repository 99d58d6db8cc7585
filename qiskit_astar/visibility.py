"""The geometry of the exact ``vertices`` graph: free space, the corners where a
shortest path can bend, and which corner pairs see each other.

Dijkstra over these corners plus start and goal gives the exact Euclidean shortest path among
the polygons: the lower bound of every planner's length. :func:`qiskit_astar.graph.build_graph`
turns these arrays into a :class:`~qiskit_astar.graph.Graph`; :func:`exact_shortest_path` finds
the same path without building the graph: A* over the corners, testing visibility only from the
corners it expands (the reference optimum of every plan).
"""

from __future__ import annotations

import heapq
from typing import NamedTuple

import numpy as np
import shapely

from .environment import Environment
from .exceptions import GraphError

__all__ = ["FreeSpace", "exact_shortest_path", "free_space", "visible", "visible_pairs"]

_EPS = 1e-9


class FreeSpace(NamedTuple):
    """Closed free space and the points a shortest path may bend at."""

    region: shapely.Geometry
    """The domain minus the obstacles, prepared for predicates."""
    corners: np.ndarray
    """Reflex corners of the free space, pinch points removed, shape ``(C, 2)``."""
    pinch: np.ndarray
    """Points where the free space's boundary touches itself (zero-width passages)."""
    parts: np.ndarray
    """The polygons of the obstacles' union (a segment is blocked where it enters one's interior)."""
    tree: shapely.STRtree
    """Spatial index of ``parts``."""
    before: np.ndarray
    """Each corner's previous vertex along its ring, shape ``(C, 2)``."""
    after: np.ndarray
    """Each corner's next vertex along its ring, shape ``(C, 2)``."""
    core: np.ndarray
    """Raster of cells lying wholly inside the obstacles' interior (a segment through one is
    surely blocked), indexed ``[ix, iy]`` from the domain's lower-left corner."""
    cell: float
    """The raster's cell size."""
    origin: np.ndarray
    """The raster's lower-left corner (the domain's)."""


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
    found = np.concatenate([_reflex_corners(r) for r in rings])  # (C, 3, 2): corner, previous, next
    _, first = np.unique(found[:, 0], axis=0, return_index=True)
    found = found[np.sort(first)]
    pinch_arr = np.unique(np.asarray(pinch).reshape(-1, 2), axis=0)
    if len(pinch_arr) and len(found):
        far = np.min(np.linalg.norm(found[:, 0, None] - pinch_arr[None], axis=2), axis=1) > env.tolerance
        found = found[far]
    shapely.prepare(free)
    parts = shapely.get_parts(env.union) if env.obstacles else np.array([], dtype=object)
    core, cell = _interior_raster(env)
    return FreeSpace(
        free,
        found[:, 0],
        pinch_arr,
        parts,
        shapely.STRtree(parts),
        found[:, 1],
        found[:, 2],
        core,
        cell,
        np.asarray(env.bounds[:2], dtype=float),
    )


def _interior_raster(env: Environment, cells: int = 1024, finest: float = 0.25) -> tuple[np.ndarray, float]:
    """Cells of side ``max(extent / cells, finest)`` whose whole square lies in the interior of
    the obstacles: their centres are inside the union eroded by half a cell's diagonal.
    """
    xmin, ymin, xmax, ymax = env.bounds
    cell = max(max(xmax - xmin, ymax - ymin) / cells, finest)
    nx_, ny_ = max(int(np.ceil((xmax - xmin) / cell)), 1), max(int(np.ceil((ymax - ymin) / cell)), 1)
    if not env.obstacles:
        return np.zeros((nx_, ny_), dtype=bool), cell
    core = env.union.buffer(-cell * 0.75)
    if core.is_empty:
        return np.zeros((nx_, ny_), dtype=bool), cell
    shapely.prepare(core)
    gx, gy = np.meshgrid(
        xmin + cell * (np.arange(nx_) + 0.5), ymin + cell * (np.arange(ny_) + 0.5), indexing="ij"
    )
    return shapely.contains_xy(core, gx, gy), cell


def _surely_blocked(space: FreeSpace, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segments with a sample point (one per two cell lengths) in a :attr:`FreeSpace.core` cell."""
    step = 2 * space.cell
    counts = (np.hypot(*(b - a).T) // step).astype(np.intp) + 2
    seg = np.repeat(np.arange(len(a)), counts)
    t = np.arange(len(seg)) - np.repeat(np.cumsum(counts) - counts, counts)
    t = t / np.repeat(counts - 1, counts)
    nx_, ny_ = space.core.shape
    origin = space.origin
    ix = np.clip(
        ((a[seg, 0] + t * (b[seg, 0] - a[seg, 0]) - origin[0]) / space.cell).astype(np.intp), 0, nx_ - 1
    )
    iy = np.clip(
        ((a[seg, 1] + t * (b[seg, 1] - a[seg, 1]) - origin[1]) / space.cell).astype(np.intp), 0, ny_ - 1
    )
    hit = space.core.ravel()[ix * ny_ + iy]
    return np.bincount(seg[hit], minlength=len(a)) > 0


def _reflex_corners(ring: shapely.LinearRing) -> np.ndarray:
    """Ring vertices where the free space (on the ring's left) turns right: the only places a
    shortest path can bend; each with its previous and next ring vertex, shape ``(R, 3, 2)``.
    """
    xy = shapely.get_coordinates(ring)[:-1]
    if len(xy) < 3:
        return np.zeros((0, 3, 2))
    prev, nxt = np.roll(xy, 1, axis=0), np.roll(xy, -1, axis=0)
    a, b = xy - prev, nxt - xy
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    reflex = cross < -_EPS * np.hypot(*a.T) * np.hypot(*b.T)
    return np.stack((xy, prev, nxt), axis=1)[reflex]


def visible(space: FreeSpace, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether each segment ``a[i] b[i]`` lies in the closed free space and passes through no
    pinch point: it enters the interior of no polygon of the obstacles' union (DE-9IM
    ``T********``, tested only against the polygons whose boxes it meets). The domain is a box,
    so a segment between two of its points stays in it.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = np.ones(len(a), dtype=bool)
    if len(space.parts) and len(a):
        ok &= ~_surely_blocked(space, a, b)  # a cheap raster first; exact below
    todo = np.flatnonzero(ok)
    segments = shapely.linestrings(np.stack((a[todo], b[todo]), axis=1))
    if len(space.parts) and len(todo):
        seg, part = space.tree.query(segments)  # boxes only: the exact test follows
        inside = shapely.relate_pattern(segments[seg], space.parts[part], "T********")
        ok[todo[seg[inside]]] = False
    if len(space.pinch) and len(todo):
        ok[todo] &= ~shapely.intersects(segments, shapely.multipoints(space.pinch))
    return ok


def visible_pairs(space: FreeSpace, points: np.ndarray) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, of ``points`` whose segment lies in the free space and
    passes through no pinch point, shape ``(E, 2)``.
    """
    iu, ju = np.triu_indices(len(points), k=1)
    return np.column_stack((iu, ju))[visible(space, points[iu], points[ju])]


def _pulled_length(space: FreeSpace, path: np.ndarray) -> float:
    """The length of ``path`` (a free path's vertices) pulled taut greedily: from each vertex,
    straight to the farthest later one it sees. A free path, so an upper bound of the optimum.
    """
    total, i, last = 0.0, 0, len(path) - 1
    while i < last:
        later = np.arange(i + 1, last + 1)
        seen = visible(space, np.broadcast_to(path[i], (len(later), 2)), path[later])
        j = int(later[seen].max()) if seen.any() else i + 1
        total += float(np.hypot(*(path[j] - path[i])))
        i = j
    return total


def exact_shortest_path(
    env: Environment, *, through: np.ndarray | None = None, max_corners: int = 20_000
) -> np.ndarray:
    """The vertices of the exact Euclidean shortest path from ``env.start`` to ``env.goal``.

    A* over the reflex corners with the straight-line heuristic (consistent, so each corner is
    final when expanded): visibility is tested only from an expanded corner, and only to the
    corners it would improve. The same corners and the same visibility test as the ``vertices``
    graph, so the same optimum as Dijkstra on it, without its all-pairs visibility.
    It is computed relative to the domain's lower-left corner (:meth:`Environment.local`), so
    it is as exact far from the origin as at it. ``through``, the vertices of any free path from
    start to goal (a search graph's optimal path), pulled taut, bounds the optimum's length:
    corners that no path that short can visit (outside the ellipse ``g + d + h <= bound``) are
    never tested. Every corner of an optimal
    path is inside it, so the result is unchanged.

    Raises:
        GraphError: more than ``max_corners`` corners, or the goal cannot be reached.

    Example:
        >>> from shapely.geometry import box
        >>> env = Environment(bounds=(0, 0, 4, 4), obstacles=[box(1, 1, 3, 3)], start=(0, 0), goal=(4, 4))
        >>> path = exact_shortest_path(env)
        >>> path.tolist()
        [[0.0, 0.0], [3.0, 1.0], [4.0, 4.0]]

    """
    offset = np.asarray(env.offset)
    env = env.local()  # exact far from the origin: geometry relative to the domain's corner
    through = None if through is None else np.asarray(through, dtype=float) - offset
    space = free_space(env)
    if len(space.corners) > max_corners:
        raise GraphError(
            f"the exact optimum would search {len(space.corners):,} corners, more than its limit of "
            f"{max_corners:,}."
        )
    points = np.vstack((space.corners, env.start, env.goal))
    start, goal = len(points) - 2, len(points) - 1
    if env.start == env.goal:
        return points[[start, goal]] + offset
    n = len(space.corners)
    before = np.vstack((space.before, [env.start, env.goal]))
    after = np.vstack((space.after, [env.start, env.goal]))

    def tangent(u: int, cand: np.ndarray) -> np.ndarray:
        """A path bends at a corner only if it arrives along a supporting line of the obstacle
        there: both ring neighbours on one side of the line from ``u`` (start and goal pass).
        """
        d = points[cand] - points[u]
        a, b = before[cand] - points[cand], after[cand] - points[cand]
        ca = d[:, 0] * a[:, 1] - d[:, 1] * a[:, 0]
        cb = d[:, 0] * b[:, 1] - d[:, 1] * b[:, 0]
        scale = np.hypot(*d.T) * (np.hypot(*a.T) + np.hypot(*b.T)) * _EPS
        return (cand >= n) | (ca * cb >= -scale * scale) | (np.abs(ca) <= scale) | (np.abs(cb) <= scale)

    h = np.hypot(*(points - points[goal]).T)
    bound = (
        np.inf
        if through is None
        else _pulled_length(space, np.asarray(through, float)) * (1 + 1e-9) + env.tolerance
    )
    g = np.full(len(points), np.inf)
    parent = np.full(len(points), -1, dtype=np.intp)
    closed = np.zeros(len(points), dtype=bool)
    g[start] = 0.0
    heap = [(h[start], start)]
    while heap:
        _, u = heapq.heappop(heap)
        if closed[u]:
            continue
        if u == goal:
            break
        closed[u] = True
        cand = np.flatnonzero(~closed)
        step = np.hypot(*(points[cand] - points[u]).T)
        keep = (g[u] + step < g[cand]) & (g[u] + step + h[cand] <= bound) & tangent(u, cand)
        cand, step = cand[keep], step[keep]
        seen = visible(space, np.broadcast_to(points[u], (len(cand), 2)), points[cand])
        for v, d in zip(cand[seen], step[seen], strict=True):
            g[v], parent[v] = g[u] + d, u
            heapq.heappush(heap, (g[v] + h[v], int(v)))
    if not np.isfinite(g[goal]):
        raise GraphError("the goal cannot be reached from the start in the free space.")
    path = [goal]
    while path[-1] != start:
        path.append(int(parent[path[-1]]))
    return points[path[::-1]] + offset
