"""The A* engine: batched heuristic calls, re-opening, statistics.

networkx's ``astar_path`` calls its heuristic one node at a time; a quantum heuristic needs
batches (one job per batch), so this engine asks for heuristic values in batches, on one of
three schedules (:class:`Schedule`):

- ``lazy`` (Algorithm 1): the not-yet-known neighbours of each expanded node, one batch each.
- ``eager``: every node reachable from the start, in one batch before the search begins.
- ``frontier``: when an expanded node has neighbours without values, one batch holding them,
  the not-yet-evaluated neighbours of the next best open nodes and, while there is room,
  their neighbours, up to ``batch_rows`` nodes.

Semantics, as in networkx: with an admissible heuristic (never above the true remaining
cost) the path is optimal; h = 0 makes A* Dijkstra's algorithm; an inadmissible heuristic
(the paper's, QAOA-A*'s, CQRW-A*'s) gives a path that may be longer than the optimum.
Closed nodes are re-opened when a cheaper path to them turns up, so an admissible but
inconsistent heuristic still gives the optimum. Heuristic values are memoised for one
search: each node is evaluated at most once, and its first value is the one used. So with
the same values every schedule expands the same nodes in the same order and returns the
same path; they differ only in batches (jobs) and evaluated nodes (rows).
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ._choices import Choice
from ._validate import check_int
from .exceptions import NoPathError
from .graph import Graph
from .heuristics.base import Heuristic

__all__ = ["DEFAULT_BATCH_ROWS", "Schedule", "SearchResult", "SearchStats", "astar"]

DEFAULT_BATCH_ROWS = 48
"""Rows of a ``frontier`` batch (benchmarks/bench_schedules.py measures the choice)."""


class Schedule(Choice):
    """When A* asks for heuristic values."""

    LAZY = "lazy"
    """The new neighbours of each expanded node: one batch per expansion (Algorithm 1)."""
    EAGER = "eager"
    """Every reachable node in one batch before searching."""
    FRONTIER = "frontier"
    """Missing values plus the next best open nodes' neighbours, up to ``batch_rows``."""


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

    def __init__(self, heuristic: Heuristic, n: int, *, eager: bool) -> None:  # noqa: D107
        self.heuristic = heuristic
        self.n = n
        self.values: list[float | None] = [] if eager else [None] * n
        self.seconds = 0.0
        self.batches = 0
        self.evaluations = 0
        self.ratio = 1.0  # mean h / d(n, g) of the evaluated nodes: the frontier's proxy scale
        self._sums = [0.0, 0.0]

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

    def fill(self, nodes: list[int], dgoal: list[float] | None = None) -> None:
        """Evaluate a (small) batch of nodes; with ``dgoal``, keep the mean h / d up to date."""
        values = self._evaluate(nodes).tolist()
        for v, hv in zip(nodes, values, strict=True):
            self.values[v] = hv
        if dgoal is not None:
            self._sums[0] += sum(values)
            self._sums[1] += sum(dgoal[v] for v in nodes)
            if self._sums[1] > 0 and self._sums[0] > 0:
                self.ratio = self._sums[0] / self._sums[1]

    def fill_all(self, nodes: np.ndarray) -> None:
        """Evaluate a whole array of nodes in one call (eager mode)."""
        full = np.full(self.n, np.nan)
        full[nodes] = self._evaluate(nodes)
        self.values = full.tolist()  # type: ignore[assignment]  # NaN only where unreachable


def astar(
    graph: Graph,
    heuristic: Heuristic,
    *,
    schedule: Schedule | str | None = None,
    batch_rows: int = DEFAULT_BATCH_ROWS,
) -> SearchResult:
    """Find a start-goal path in ``graph`` with A*.

    Args:
        graph: the graph; its ``start`` and ``goal`` are the search's.
        heuristic: batched heuristic towards ``graph.goal``.
        schedule: when to ask for heuristic values (:class:`Schedule`): ``lazy``, ``eager``
            or ``frontier``; None takes the heuristic's ``default_schedule``. Values are
            memoised, so with the same values all three expand the same nodes and return the
            same path.
        batch_rows: the most nodes in one ``frontier`` batch (a batch always holds at least
            the expanded node's missing neighbours).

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
        >>> f = astar(g, EuclideanHeuristic(g), schedule="frontier", batch_rows=32)
        >>> f.path == astar(g, EuclideanHeuristic(g), schedule="lazy").path
        True

    """
    t0 = time.perf_counter()
    n = graph.num_nodes
    indptr, indices, data = graph.adjacency_lists
    start, goal = graph.start, graph.goal
    mode = Schedule.parse(heuristic.default_schedule if schedule is None else schedule, "schedule")
    budget = check_int(batch_rows, "batch_rows", low=1)
    eager, frontier = mode is Schedule.EAGER, mode is Schedule.FRONTIER
    memo = _Memo(heuristic, n, eager=eager)
    inf = math.inf
    g = [inf] * n
    parent = [-1] * n
    closed = bytearray(n)
    if eager:
        memo.fill_all(graph.reachable)
    elif frontier:
        dgoal = graph.distances_to_goal().tolist()
        look = _Lookahead(indptr, indices, data, dgoal, budget)
        memo.fill(look.batch([start], [(0.0, 0, start, 0.0)], memo.values, closed, g, memo.ratio), dgoal)
    else:
        memo.fill([start])
    h = memo.values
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
                if frontier:
                    memo.fill(look.batch(todo, heap, h, closed, g, memo.ratio), dgoal)
                else:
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


class _Lookahead:
    """The ``frontier`` schedule's batch: the nodes A* is about to need.

    A small best-first search runs ahead of A* from its open list: it pops nodes in order of
    ``g + h`` (``h`` known, or ``ratio * d(n, g)`` for a node not evaluated yet, ``ratio`` the
    mean h / d so far) and collects the unevaluated nodes it reaches, until ``budget``. With
    the true values it would name exactly the next nodes lazy A* evaluates.
    """

    def __init__(
        self, indptr: list[int], indices: list[int], weights: list[float], dgoal: list[float], budget: int
    ) -> None:
        self.indptr, self.indices, self.weights, self.dgoal, self.budget = (
            indptr,
            indices,
            weights,
            dgoal,
            budget,
        )

    def batch(
        self,
        missing: list[int],
        heap: list[tuple[float, int, int, float]],
        h: list[float | None],
        closed: bytearray,
        g: list[float],
        ratio: float,
    ) -> list[int]:
        """``missing`` first, then what the lookahead reaches, at most ``budget`` nodes in all."""
        batch = dict.fromkeys(missing)
        if len(batch) >= self.budget:
            return list(batch)
        indptr, indices, weights, dgoal = self.indptr, self.indices, self.weights, self.dgoal
        best: dict[int, float] = {}
        local = []
        for f, _, v, gv in heapq.nsmallest(self.budget, heap):
            if not closed[v] and gv <= g[v] and gv < best.get(v, math.inf):
                best[v] = gv
                hv = h[v]
                scale = hv / dgoal[v] if hv is not None and dgoal[v] > 0 else ratio
                local.append((f, v, gv, scale))
        heapq.heapify(local)
        while local:
            _, u, gu, scale = heapq.heappop(local)
            if gu > best.get(u, math.inf):
                continue
            for k in range(indptr[u], indptr[u + 1]):
                w, gw = indices[k], gu + weights[k]
                if closed[w] or gw >= best.get(w, math.inf) or gw >= g[w]:
                    continue
                hw = h[w]
                if hw is None:
                    if w not in batch:
                        batch[w] = None
                        if len(batch) >= self.budget:
                            return list(batch)
                    hw, sw = scale * dgoal[w], scale  # the parent's h / d, carried forward
                else:
                    sw = hw / dgoal[w] if dgoal[w] > 0 else scale
                best[w] = gw
                heapq.heappush(local, (gw + hw, w, gw, sw))
        return list(batch)
