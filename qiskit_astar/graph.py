"""Search graphs over an environment: ``knn``, ``grid8`` and ``vertices``.

A :class:`Graph` keeps numpy arrays inside (points, undirected edge list, a symmetric CSR
adjacency) and offers a networkx view outside (:meth:`Graph.to_networkx`). All geometry is
vectorised: shapely 2 array constructors, one bulk STR-tree query per edge set, scipy's
cKDTree for nearest neighbours.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
import shapely
from scipy.sparse import csgraph
from scipy.spatial import cKDTree

from ._choices import Choice
from .environment import Environment
from .exceptions import GraphError, InvalidType
from .params import Context, Scope, check_fields, setting
from .visibility import free_space, visible_pairs

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["Graph", "GraphConfig", "GraphKind", "build_graph", "check_influence_defined"]

_EPS = 1e-9

_SHARED_CACHES = ("weights", "adjacency", "csr", "_influence_memo", "_components", "_point_tree", "columns")
"""What :meth:`Graph.with_endpoints` shares: it depends on the vertices and edges only."""


class GraphKind(Choice):
    """The graph constructions: knn, grid8, vertices."""

    KNN = "knn"
    """Lattice points, each joined to its k nearest visible vertices (ties included)."""
    GRID8 = "grid8"
    """Lattice points joined by the 8 lattice moves (Moving AI's rule on cell maps)."""
    VERTICES = "vertices"
    """Visibility graph over obstacle corners, start and goal: the exact Euclidean optimum."""


@dataclass(frozen=True, kw_only=True)
class GraphConfig:
    """How to build a graph over an environment."""

    kind: GraphKind = setting(GraphKind.KNN, help="knn (default), grid8 or vertices")
    """Which construction."""
    k: int = setting(8, low=1, high=4096, applies=Scope(graphs={"knn"}), help="neighbours for knn")
    """Nearest neighbours per vertex for ``knn`` (the paper's "moving direction 8"); in [1, 4096]."""
    resolution: float = setting(
        1.0, low=0, low_open=True, high=1e6, applies=Scope(graphs={"knn", "grid8"}), help="lattice spacing"
    )
    """Lattice spacing delta (eq 4; the paper's "step size 1") of ``knn`` and ``grid8``; > 0."""
    max_points: int = setting(
        1_000_000, effect="run", low=1, high=100_000_000, cli=False, help="largest lattice built"
    )
    """Largest number of lattice points allowed before building (a 1M-point knn graph already
    takes minutes; maze512 has 262,144)."""
    max_corners: int = setting(
        3000, effect="run", low=1, high=1_000_000, cli=False, help="largest corner set of vertices"
    )
    """Largest number of corners for ``vertices`` (all corner pairs are tested)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", GraphKind.parse(self.kind, "GraphConfig.kind"))
        check_fields(self, Context(graph=self.kind.value))

    def to_dict(self) -> dict[str, object]:
        """The settings that define the graph, for reports and cache keys."""
        return {"kind": self.kind.value, "k": int(self.k), "resolution": float(self.resolution)}


@dataclass(frozen=True, kw_only=True, eq=False)
class Graph:
    """An undirected graph with Euclidean edge weights, built by :func:`build_graph`."""

    env: Environment
    """The environment the graph was built over."""
    config: GraphConfig
    """The settings it was built with."""
    points: np.ndarray
    """Vertex coordinates, shape ``(N, 2)``."""
    edges: np.ndarray
    """Undirected edges ``(u, v)`` with ``u < v``, shape ``(E, 2)``."""
    start: int
    """Index of the start vertex."""
    goal: int
    """Index of the goal vertex."""
    local_points: np.ndarray | None = None
    """The vertices relative to the domain's lower-left corner (``points - env.offset``, held
    exactly as computed): weights, distances and influences come from these, so a graph far from
    the origin is as exact as one at it. None: derived from ``points``."""

    def __post_init__(self) -> None:
        points = np.asarray(self.points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or not np.isfinite(points).all():
            raise GraphError(
                f"Graph.points must be an (N, 2) array of finite coordinates, got shape {points.shape}."
            )
        n = len(points)
        edges = np.asarray(self.edges)
        if edges.size == 0:
            edges = np.zeros((0, 2), dtype=np.intp)
        if edges.ndim != 2 or edges.shape[1] != 2 or edges.dtype.kind not in "iu":
            raise GraphError(
                f"Graph.edges must be an (E, 2) array of vertex indices, got {edges.dtype} {edges.shape}."
            )
        if len(edges) and (edges.min() < 0 or edges.max() >= n or (edges[:, 0] == edges[:, 1]).any()):
            raise GraphError(f"Graph.edges must join two different vertices of the {n}, each in [0, {n}).")
        for name in ("start", "goal"):
            node = getattr(self, name)
            if isinstance(node, bool) or not isinstance(node, int | np.integer) or not 0 <= node < n:
                raise GraphError(f"Graph.{name} must be a vertex index in [0, {n}), got {node!r}.")
        given = self.local_points
        local = points - np.asarray(self.env.offset) if given is None else np.asarray(given, dtype=float)
        if local.shape != points.shape:
            raise GraphError(
                f"Graph.local_points must have the shape of Graph.points {points.shape}, got {local.shape}."
            )
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "edges", edges)
        object.__setattr__(self, "local_points", local)

    @property
    def local(self) -> np.ndarray:
        """:attr:`local_points`: the vertices relative to the domain's lower-left corner."""
        return self.local_points  # type: ignore[return-value]

    @property
    def kind(self) -> GraphKind:
        """The construction used."""
        return self.config.kind

    @cached_property
    def fingerprint(self) -> str:
        """SHA-256 of the environment's fingerprint and the settings: what the graph is of."""
        text = json.dumps([self.env.fingerprint(), self.config.to_dict()], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def num_nodes(self) -> int:
        """Number of vertices N."""
        return len(self.points)

    @cached_property
    def weights(self) -> np.ndarray:
        """Euclidean length of each edge (eq 8)."""
        d = self.local[self.edges[:, 0]] - self.local[self.edges[:, 1]]
        return np.hypot(d[:, 0], d[:, 1])

    @cached_property
    def adjacency(self) -> sp.csr_matrix:
        """Symmetric CSR matrix of edge weights."""
        n = self.num_nodes
        u, v = self.edges[:, 0], self.edges[:, 1]
        w = self.weights
        m = sp.coo_matrix(
            (np.concatenate((w, w)), (np.concatenate((u, v)), np.concatenate((v, u)))), shape=(n, n)
        )
        return m.tocsr()

    @cached_property
    def csr(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The adjacency's CSR arrays ``(indptr, indices, data)`` as int64, int64, float64: the
        compiled A* loop's input (one type, so it is compiled once).
        """
        a = self.adjacency
        return (
            a.indptr.astype(np.int64),
            a.indices.astype(np.int32),
            np.ascontiguousarray(a.data, dtype=np.float64),
        )

    @cached_property
    def _components(self) -> np.ndarray:
        """Connected-component label of each vertex (shared by graphs of other endpoints)."""
        return csgraph.connected_components(self.adjacency, directed=False)[1]

    @cached_property
    def reachable(self) -> np.ndarray:
        """Indices of the vertices reachable from the start, in increasing order."""
        return np.flatnonzero(self._components == self._components[self.start])

    @cached_property
    def _point_tree(self) -> cKDTree:
        return cKDTree(self.local)

    def with_endpoints(self, start: Sequence[float], goal: Sequence[float]) -> Graph:
        """The same graph searched between other vertices (e.g. the problems of a .scen file).

        Raises:
            GraphError: ``start`` or ``goal`` is not a vertex of this graph.

        """
        env = self.env.replace(start=tuple(start), goal=tuple(goal))
        ends = []
        for name in ("start", "goal"):
            p = getattr(env.local(), name)
            tol = env.tolerance
            dist, node = self._point_tree.query(p, distance_upper_bound=tol * 2)
            if not (dist < math.inf and np.all(np.abs(self.local[node] - p) <= tol)):
                raise GraphError(f"{name} {getattr(env, name)} is not a vertex of this graph.")
            ends.append(int(node))
        new = object.__new__(Graph)  # this graph's checked fields, other endpoints: nothing to check again
        for f in fields(Graph):
            object.__setattr__(new, f.name, getattr(self, f.name))
        for name, value in (("env", env), ("start", ends[0]), ("goal", ends[1])):
            object.__setattr__(new, name, value)
        for cached in _SHARED_CACHES:  # the same vertices and edges
            if cached in self.__dict__:
                new.__dict__[cached] = self.__dict__[cached]
        return new

    def neighbors(self, node: int) -> np.ndarray:
        """Indices of the vertices adjacent to ``node``."""
        a = self.adjacency
        return a.indices[a.indptr[node] : a.indptr[node + 1]]

    @cached_property
    def columns(self) -> tuple[np.ndarray, np.ndarray]:
        """:attr:`local`'s x and y, each contiguous: a whole-graph heuristic reads them several
        times faster than the columns of the ``(N, 2)`` array.
        """
        return np.ascontiguousarray(self.local[:, 0]), np.ascontiguousarray(self.local[:, 1])

    @cached_property
    def _goal_distances(self) -> np.ndarray:
        x, y = self.columns
        return np.hypot(x - x[self.goal], y - y[self.goal])

    @cached_property
    def _influence_memo(self) -> np.ndarray:
        return np.full(self.num_nodes, np.nan)

    def influence_of(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Obstacle influence I(p) = sum_i 1 / d(p, O_i)^2 (eq 12) of ``nodes``; inf on an
        obstacle. Computed once per vertex, when first asked for: a search that evaluates a
        fraction of a large map pays for that fraction only. Shared by the influence heuristic
        and both quantum models.
        """
        nodes = np.asarray(nodes, dtype=np.intp)
        memo = self._influence_memo
        todo = np.unique(nodes[np.isnan(memo[nodes])])
        if len(todo):
            memo[todo] = self.env.local().influence(self.local[todo])
        return memo[nodes]

    @property
    def influence(self) -> np.ndarray:
        """:meth:`influence_of` every vertex."""
        return self.influence_of(np.arange(self.num_nodes))

    def distances_to_goal(self, nodes: Sequence[int] | np.ndarray | None = None) -> np.ndarray:
        """Euclidean distance d(n, g) of each node (all nodes when ``nodes`` is None)."""
        if nodes is None:
            return self._goal_distances.copy()
        return self._goal_distances[np.asarray(nodes, dtype=np.intp)]

    def shortest_lengths(self, source: int | None = None) -> np.ndarray:
        """Dijkstra distances from ``source`` (default: start) to every vertex; inf if cut off."""
        src = self.start if source is None else source
        return csgraph.dijkstra(self.adjacency, directed=False, indices=src)

    @cached_property
    def _from_start(self) -> tuple[np.ndarray, np.ndarray]:
        """Dijkstra from the start, distances and predecessors: one run for the optimum and its path."""
        return csgraph.dijkstra(self.adjacency, directed=False, indices=self.start, return_predecessors=True)

    def shortest_path(self) -> list[int]:
        """Node indices of one shortest start-goal path (Dijkstra); GraphError when there is none."""
        dist, pred = self._from_start
        if not np.isfinite(dist[self.goal]):
            raise GraphError("the goal is not reachable from the start.")
        path = [self.goal]
        while path[-1] != self.start:
            path.append(int(pred[path[-1]]))
        return path[::-1]

    def optimal_length(self) -> float:
        """Length of the shortest start-goal path (inf when there is none)."""
        return float(self._from_start[0][self.goal])

    def connected(self) -> bool:
        """Whether the goal is reachable from the start."""
        return bool(self._components[self.goal] == self._components[self.start])

    def path_length(self, path: Sequence[int]) -> float:
        """Sum of edge weights along ``path``; raises if two consecutive nodes are not joined."""
        nodes = np.asarray(path, dtype=np.intp)
        if len(nodes) < 2:
            return 0.0
        w = np.asarray(self.adjacency[nodes[:-1], nodes[1:]]).ravel()
        if (w == 0).any():
            i = int(np.flatnonzero(w == 0)[0])
            raise GraphError(f"nodes {nodes[i]} and {nodes[i + 1]} are not adjacent.")
        return float(sum(w.tolist()))  # in path order, as the search sums its costs

    def to_networkx(self) -> nx.Graph:
        """A networkx view: nodes are indices with a ``pos`` attribute, edges carry ``weight``."""
        import networkx as nx

        g = nx.Graph()
        g.add_nodes_from((i, {"pos": (float(x), float(y))}) for i, (x, y) in enumerate(self.points))
        g.add_weighted_edges_from(
            (int(u), int(v), float(w)) for (u, v), w in zip(self.edges, self.weights, strict=True)
        )
        return g


def check_influence_defined(graph: Graph, who: str) -> None:
    """Refuse the ``vertices`` graph for ``who``, a user of the obstacle influence (eq 12).

    Raises:
        GraphError: the graph's nodes lie on obstacles, where 1/d^2 is infinite.

    """
    if graph.kind is GraphKind.VERTICES:
        raise GraphError(
            f"{who} uses the obstacle influence of eq 12, undefined on the vertices graph (its "
            "nodes lie on obstacles, where 1/d^2 is infinite); use knn or grid8."
        )


def build_graph(env: Environment, config: GraphConfig | None = None) -> Graph:
    """Build the graph of ``config.kind`` over ``env``.

    Example:
        >>> from shapely.geometry import box
        >>> env = Environment(bounds=(0, 0, 4, 4), obstacles=[box(1.5, 1.5, 2.5, 2.5)],
        ...                   start=(0, 0), goal=(4, 4))
        >>> g = build_graph(env, GraphConfig(kind="grid8"))
        >>> g.num_nodes, round(g.optimal_length(), 4)
        (24, 6.8284)

    Raises:
        GraphError: the lattice is too large, ``grid8`` start or goal is not a lattice point,
            or ``vertices`` has too many corners.

    """
    config = GraphConfig() if config is None else config
    if not isinstance(env, Environment):
        raise InvalidType(f"build_graph() env must be an Environment, got {type(env).__name__}.")
    if not isinstance(config, GraphConfig):
        raise InvalidType(f"build_graph() config must be a GraphConfig, got {type(config).__name__}.")
    local = env.local()  # built relative to the domain's corner: exact far from the origin
    if config.kind is GraphKind.VERTICES:
        g = _vertices_graph(local, config)
    else:
        lattice, shape = _lattice(local, config)
        free = ~local.blocked_xy(lattice)
        if config.kind is GraphKind.GRID8:
            g = _grid8_graph(local, config, lattice, shape, free)
        else:
            g = _knn_graph(local, config, lattice[free])
    if local is env:
        return g
    offset = np.asarray(env.offset)
    return Graph(
        env=env,
        config=config,
        points=g.points + offset,
        edges=g.edges,
        start=g.start,
        goal=g.goal,
        local_points=g.points,
    )


def _lattice(env: Environment, config: GraphConfig) -> tuple[np.ndarray, tuple[int, int]]:
    """Candidate points of eq 4, row-major over (x index, y index)."""
    xmin, ymin, xmax, ymax = env.bounds
    ox, oy = env.lattice_origin
    d = config.resolution
    span = ((xmax - xmin) / d + 1) * ((ymax - ymin) / d + 1)  # in floats: never an OverflowError
    if not span <= 1e15:  # far beyond any limit: the integer count below would overflow
        raise GraphError(
            f"a lattice at resolution {d:g} over a {xmax - xmin:g} x {ymax - ymin:g} domain has "
            f"{f'about {span:.3g}' if math.isfinite(span) else 'more than 1e+308'} points, which exceeds the "
            f"limit of {config.max_points:,}; use a coarser resolution."
        )
    i0, i1 = math.ceil((xmin - ox) / d - _EPS), math.floor((xmax - ox) / d + _EPS)
    j0, j1 = math.ceil((ymin - oy) / d - _EPS), math.floor((ymax - oy) / d + _EPS)
    nx_, ny_ = max(i1 - i0 + 1, 0), max(j1 - j0 + 1, 0)
    if nx_ * ny_ > config.max_points:
        raise GraphError(
            f"a lattice of {nx_} x {ny_} = {nx_ * ny_:,} points at resolution {d:g} exceeds the "
            f"limit of {config.max_points:,} points; use a coarser resolution."
        )
    xs = ox + d * np.arange(i0, i1 + 1)
    ys = oy + d * np.arange(j0, j1 + 1)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack((gx.ravel(), gy.ravel())), (nx_, ny_)


def _visible(env: Environment, points: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Mask of the pairs whose segment touches no obstacle (eq 7, closed obstacles).

    A segment that touches an obstacle has both ends within its own length of it, so only
    pairs whose two ends lie that close to an obstacle (:meth:`Environment.near_xy`) are built
    as segments and tested; the others are free.
    """
    ok = np.ones(len(pairs), dtype=bool)
    if len(pairs) == 0 or not env.obstacles:
        return ok
    a, b = points[pairs[:, 0]], points[pairs[:, 1]]
    reach = float(np.hypot(*(b - a).T).max()) * (1 + 1e-9)
    near = env.near_xy(points, reach)
    test = np.flatnonzero(near[pairs[:, 0]] & near[pairs[:, 1]])
    segments = shapely.linestrings(np.stack((a[test], b[test]), axis=1))
    ok[test] = ~env.blocked(segments)
    return ok


def _locate(points: np.ndarray, p: tuple[float, float], tol: float) -> int:
    hits = np.flatnonzero(np.all(np.abs(points - np.asarray(p)) <= tol, axis=1))
    return int(hits[0]) if len(hits) else -1


def _join_endpoints(env: Environment, points: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """Eq 6: start and goal join the vertex set (added unless they are vertices already)."""
    ends = []
    for p in (env.start, env.goal):
        node = _locate(points, p, env.tolerance)
        if node < 0:
            points = np.vstack((points, p))
            node = len(points) - 1
        ends.append(node)
    return points, ends


def _grid8_graph(
    env: Environment,
    config: GraphConfig,
    lattice: np.ndarray,
    shape: tuple[int, int],
    free: np.ndarray,
) -> Graph:
    nx_, ny_ = shape
    ids = np.full(nx_ * ny_, -1, dtype=np.intp)
    ids[free] = np.arange(int(free.sum()))
    grid = ids.reshape(nx_, ny_)
    points = lattice[free]
    ends = []
    for name in ("start", "goal"):
        node = _locate(points, getattr(env, name), env.tolerance)
        if node < 0:
            raise GraphError(
                f"{name} {getattr(env, name)} is not a point of the grid8 lattice (origin "
                f"{env.lattice_origin}, resolution {config.resolution:g}); use the knn graph."
            )
        ends.append(node)
    pairs = []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        i0, i1 = max(0, -di), nx_ - max(0, di)
        j0, j1 = max(0, -dj), ny_ - max(0, dj)
        a = grid[i0:i1, j0:j1]
        b = grid[i0 + di : i1 + di, j0 + dj : j1 + dj]
        ok = (a >= 0) & (b >= 0)
        pairs.append(np.column_stack((a[ok], b[ok])))
    cand = np.concatenate(pairs)
    cand.sort(axis=1)
    edges = cand[_visible(env, points, cand)]
    return Graph(env=env, config=config, points=points, edges=edges, start=ends[0], goal=ends[1])


def _knn_graph(env: Environment, config: GraphConfig, points: np.ndarray) -> Graph:
    points, ends = _join_endpoints(env, points)
    n = len(points)
    if n < 2:
        raise GraphError("the lattice has fewer than two free points; use a finer resolution.")
    k = min(int(config.k), n - 1)
    tree = cKDTree(points)
    dist, _ = tree.query(points, k=k + 1)
    radius = dist[:, k] * (1 + 1e-9) + env.tolerance * 1e-3  # every vertex no farther than the k-th nearest
    balls = tree.query_ball_point(points, r=radius, return_sorted=False)
    counts = np.fromiter((len(b) for b in balls), dtype=np.intp, count=n)
    u = np.repeat(np.arange(n), counts)
    v = np.fromiter((j for b in balls for j in b), dtype=np.intp, count=int(counts.sum()))
    cand = np.column_stack((u, v))[u != v]
    cand.sort(axis=1)
    cand = np.unique(cand, axis=0)
    edges = cand[_visible(env, points, cand)]
    return Graph(env=env, config=config, points=points, edges=edges, start=ends[0], goal=ends[1])


def _vertices_graph(env: Environment, config: GraphConfig) -> Graph:
    space = free_space(env)
    if len(space.corners) > config.max_corners:
        raise GraphError(
            f"the vertices graph would have {len(space.corners):,} corners, more than its limit of "
            f"{config.max_corners:,}; use the knn or grid8 graph."
        )
    points, ends = _join_endpoints(env, space.corners)
    edges = visible_pairs(space, points)
    return Graph(env=env, config=config, points=points, edges=edges, start=ends[0], goal=ends[1])
