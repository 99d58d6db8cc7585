"""The pure-Python A* engine, kept as the reference the compiled engine is tested against.

It is the engine the package shipped before its inner loop was compiled: heapq on
``(f, counter, node, g)`` tuples, re-opening, the three schedules. ``tests/test_search.py``
checks that :func:`qiskit_astar.astar` expands the same nodes, asks for the same batches and
returns the same path and statistics as :func:`reference_astar` on many graphs.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence

import numpy as np

from qiskit_astar.exceptions import NoPathError
from qiskit_astar.graph import Graph
from qiskit_astar.heuristics.base import Heuristic
from qiskit_astar.search import Schedule, SearchResult, SearchStats

_REOPEN_TOL = 1e-12


class _Memo:
    """Memoised, counted and timed heuristic values for one search."""

    def __init__(self, heuristic: Heuristic, n: int, *, eager: bool) -> None:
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


def reference_astar(
    graph: Graph,
    heuristic: Heuristic,
    *,
    schedule: Schedule | str | None = None,
    batch_rows: int = 48,
) -> SearchResult:
    """The reference search: same arguments and result as :func:`qiskit_astar.astar`."""
    t0 = time.perf_counter()
    n = graph.num_nodes
    a = graph.adjacency
    indptr, indices, data = a.indptr.tolist(), a.indices.tolist(), a.data.tolist()
    start, goal = graph.start, graph.goal
    mode = Schedule.parse(heuristic.default_schedule if schedule is None else schedule, "schedule")
    budget = int(batch_rows)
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
