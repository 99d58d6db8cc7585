"""The A* engine (SPEC 2): batched heuristic calls, re-opening, statistics.

networkx's ``astar_path`` calls its heuristic one node at a time; a quantum heuristic needs
batches (one job per batch), so this engine asks for the values of all not-yet-known
neighbours of an expanded node in one :meth:`Heuristic.evaluate` call, or, in eager mode,
for every node reachable from the start in a single call before the search begins.

Semantics, as in networkx: with an admissible heuristic (never above the true remaining
cost) the path is optimal; h = 0 makes A* Dijkstra's algorithm. Closed nodes are re-opened
when a cheaper path to them turns up, so an admissible but inconsistent heuristic still
gives the optimum. Heuristic values are memoised for one search: each node is evaluated at
most once.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .exceptions import NoPathError
from .graph import Graph
from .heuristics.base import Heuristic

__all__ = ["SearchResult", "SearchStats", "astar"]

_REOPEN_TOL = 1e-12


@dataclass(frozen=True, kw_only=True)
class SearchStats:
    """What one search did."""

    expansions: int
    """Nodes taken from the open list and expanded (re-expansions included)."""
    generated: int
    """Open-list insertions: a node reached by a cheaper path than known before."""
    reopenings: int
    """Closed nodes put back on the open list because a cheaper path was found."""
    heuristic_evaluations: int
    """Distinct nodes whose heuristic was computed."""
    heuristic_batches: int
    """Calls of ``evaluate`` (one job each for a quantum heuristic)."""
    heuristic_seconds: float
    """Wall time spent inside ``evaluate``."""
    search_seconds: float
    """Wall time of the search itself, heuristic time excluded."""


@dataclass(frozen=True, kw_only=True)
class SearchResult:
    """A path found by :func:`astar`."""

    path: tuple[int, ...]
    """Node indices from start to goal."""
    cost: float
    """Sum of the edge weights along the path."""
    stats: SearchStats
    """Counts and timings."""


class _Memo:
    """Memoised, counted and timed heuristic values for one search."""

    def __init__(self, heuristic: Heuristic, n: int, *, eager: bool) -> None:
        self.heuristic = heuristic
        self.n = n
        self.values: list[float | None] = [] if eager else [None] * n
        self.seconds = 0.0
        self.batches = 0
        self.evaluations = 0

    def _evaluate(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        t = time.perf_counter()
        out = np.asarray(self.heuristic.evaluate(nodes), dtype=np.float64)
        self.seconds += time.perf_counter() - t
        if out.shape != (len(nodes),):
            raise ValueError(
                f"heuristic {self.heuristic.name!r} returned shape {out.shape} for {len(nodes)} nodes."
            )
        if np.isnan(out).any():
            raise ValueError(f"heuristic {self.heuristic.name!r} returned NaN.")
        self.batches += 1
        self.evaluations += len(nodes)
        return out

    def fill(self, nodes: list[int]) -> None:
        """Evaluate a (small) batch of nodes."""
        for v, hv in zip(nodes, self._evaluate(nodes).tolist(), strict=True):
            self.values[v] = hv

    def fill_all(self, nodes: np.ndarray) -> None:
        """Evaluate a whole array of nodes in one call (eager mode)."""
        full = np.full(self.n, np.nan)
        full[nodes] = self._evaluate(nodes)
        self.values = full.tolist()  # type: ignore[assignment]  # NaN only where unreachable


def astar(graph: Graph, heuristic: Heuristic, *, eager: bool | None = None) -> SearchResult:
    """Find a start-goal path in ``graph`` with A*.

    Args:
        graph: the graph; its ``start`` and ``goal`` are the search's.
        heuristic: batched heuristic towards ``graph.goal``.
        eager: evaluate the heuristic for every node reachable from the start in one call
            before searching (one job for a whole plan on a quantum backend). ``None`` takes
            the heuristic's own ``eager_default``.

    Returns:
        The path, its cost and the search statistics.

    Raises:
        NoPathError: the goal cannot be reached from the start.

    Example:
        >>> from qiskit_astar.graph import build_graph
        >>> from qiskit_astar.heuristics import EuclideanHeuristic
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> g = build_graph(generate_scenario("20-17", seed=0))
        >>> r = astar(g, EuclideanHeuristic(g))
        >>> math.isclose(r.cost, g.optimal_length())
        True

    """
    t0 = time.perf_counter()
    n = graph.num_nodes
    indptr, indices, data = graph.adjacency_lists
    start, goal = graph.start, graph.goal
    if eager is None:
        eager = bool(heuristic.eager_default)
    memo = _Memo(heuristic, n, eager=eager)
    if eager:
        memo.fill_all(graph.reachable)
    else:
        memo.fill([start])
    h = memo.values
    inf = math.inf
    g = [inf] * n
    parent = [-1] * n
    closed = bytearray(n)
    g[start] = 0.0
    heap: list[tuple[float, int, int, float]] = [(h[start], 0, start, 0.0)]  # type: ignore[list-item]
    counter = 1
    expansions = reopenings = 0
    found = False
    push, pop = heapq.heappush, heapq.heappop
    while heap:
        _, _, u, gu = pop(heap)
        if closed[u] or gu > g[u]:
            continue
        if u == goal:
            found = True
            break
        closed[u] = 1
        expansions += 1
        lo, hi = indptr[u], indptr[u + 1]
        nbrs = indices[lo:hi]
        if not eager:
            todo = [v for v in nbrs if h[v] is None]
            if todo:
                memo.fill(todo)
        for v, w in zip(nbrs, data[lo:hi]):  # noqa: B905 - equal CSR slices; hot loop
            ng = gu + w
            if ng < g[v]:
                if closed[v]:
                    if ng > g[v] - _REOPEN_TOL * (1.0 + ng):
                        continue  # a rounding-level "improvement" is no reason to re-expand
                    closed[v] = 0
                    reopenings += 1
                g[v] = ng
                parent[v] = u
                push(heap, (ng + h[v], counter, v, ng))  # type: ignore[operator]
                counter += 1
    elapsed = time.perf_counter() - t0
    if not found:
        raise NoPathError(
            f"no path from start {graph.env.start} to goal {graph.env.goal} in the "
            f"{graph.kind.value} graph ({expansions} nodes expanded)."
        )
    path = [goal]
    while path[-1] != start:
        path.append(parent[path[-1]])
    path.reverse()
    stats = SearchStats(
        expansions=expansions,
        generated=counter,
        reopenings=reopenings,
        heuristic_evaluations=memo.evaluations,
        heuristic_batches=memo.batches,
        heuristic_seconds=memo.seconds,
        search_seconds=elapsed - memo.seconds,
    )
    return SearchResult(path=tuple(path), cost=g[goal], stats=stats)
