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

import time
from dataclasses import dataclass, field

import numpy as np

from ._astar_core import COUNTER, EXPANSIONS, FOUND, HEAP_FULL, NEED_VALUES, REOPENINGS, SIZE
from ._astar_core import lookahead as _lookahead_loop
from ._astar_core import run as _search_loop
from ._choices import Choice
from .environment import Environment
from .exceptions import HeuristicError, NoPathError
from .graph import Graph, GraphConfig
from .heuristics.base import Heuristic, real_values
from .heuristics.classical import ZeroHeuristic
from .params import Param, register_owner

__all__ = [
    "DEFAULT_BATCH_ROWS",
    "MAX_VALUE",
    "Schedule",
    "SearchResult",
    "SearchStats",
    "astar",
    "check_values",
    "load_compiled",
]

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


(_BATCH_ROWS,) = register_owner(
    "astar()",
    (
        Param(
            name="batch_rows",
            kind="int",
            low=1,
            high=1_000_000,
            default=DEFAULT_BATCH_ROWS,
            help="the most nodes in one frontier batch",
        ),
    ),
)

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
    values: np.ndarray | None = field(default=None, compare=False, repr=False)
    """The heuristic value of every node the search evaluated (NaN for the others)."""

    def mean_h_over_d(self, graph: Graph) -> float | None:
        """Mean ``h(n) / d(n, g)`` over the evaluated nodes off the goal: the heuristic's
        average strength, the weight of a weighted-A* control; None if none was evaluated.
        """
        if self.values is None:
            return None
        evaluated = np.flatnonzero(np.isfinite(self.values))  # not NaN (not evaluated) nor inf (cut off)
        h, d = self.values[evaluated], graph.distances_to_goal(evaluated)
        keep = d > 0
        return float(np.mean(h[keep] / d[keep])) if keep.any() else None


class _Memo:
    """Memoised, counted and timed heuristic values for one search (NaN: not evaluated yet)."""

    def __init__(self, heuristic: Heuristic, n: int) -> None:
        self.heuristic = heuristic
        self.values = np.full(n, np.nan)
        self.seconds = 0.0
        self.batches = 0
        self.evaluations = 0
        self.ratio = 1.0  # mean h / d(n, g) of the evaluated nodes: the frontier's proxy scale
        self._sums = [0.0, 0.0]

    def fill(self, nodes: np.ndarray, dgoal: np.ndarray | None = None) -> None:
        """Evaluate ``nodes`` in one call; with ``dgoal``, keep the mean h / d up to date."""
        t = time.perf_counter()
        who = f"heuristic {getattr(self.heuristic, 'name', type(self.heuristic).__name__)!r}"
        out = real_values(self.heuristic.evaluate(nodes), who)
        self.seconds += time.perf_counter() - t
        check_values(out, nodes, self.heuristic)
        self.batches += 1
        self.evaluations += len(nodes)
        self.values[nodes] = out
        if dgoal is not None:  # summed in order, as floats: the same ratio on every platform
            self._sums[0] += sum(out.tolist())
            self._sums[1] += sum(dgoal[nodes].tolist())
            if self._sums[1] > 0 and self._sums[0] > 0:
                self.ratio = self._sums[0] / self._sums[1]


MAX_VALUE = 1e100
"""Largest heuristic value taken: far beyond any path length, and far enough below the largest
float that sums and ratios of values (the search's ``g + h``, the reports' mean ``h / d``) stay
finite."""


def check_values(values: np.ndarray, nodes: np.ndarray, heuristic: object) -> None:
    """Refuse what a heuristic returned unless it is one number in ``[0, MAX_VALUE]`` per node,
    or ``inf`` (the node cannot reach the goal: A* expands it last, and statistics leave it out).

    Raises:
        HeuristicError: naming the heuristic, the first bad node and its value.

    """
    name = getattr(heuristic, "name", type(heuristic).__name__)
    if values.shape != (len(nodes),):
        raise HeuristicError(
            f"heuristic {name!r} returned values of shape {values.shape} for {len(nodes)} nodes."
        )
    bad = ~(((values >= 0) & (values <= MAX_VALUE)) | (values == np.inf))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise HeuristicError(
            f"heuristic {name!r} returned {float(values[i])!r} for node {int(nodes[i])}; its values "
            f"must be numbers in [0, {MAX_VALUE:g}], or inf for a node that cannot reach the goal."
        )


def astar(
    graph: Graph,
    heuristic: Heuristic,
    *,
    schedule: Schedule | str | None = None,
    batch_rows: int = DEFAULT_BATCH_ROWS,
) -> SearchResult:
    """Find a start-goal path in ``graph`` with A*.

    The loop runs compiled (numba, over the graph's CSR arrays); it stops whenever it needs
    heuristic values it does not have, this function asks ``heuristic`` for them in one
    batch, and the loop resumes. The first search of a new process loads the compiled code
    from numba's on-disk cache (it is compiled once, on first use after installing).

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
        >>> import math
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
    mode = Schedule.parse(heuristic.default_schedule if schedule is None else schedule, "schedule")
    budget = _BATCH_ROWS.check(batch_rows)
    indptr, indices, data = graph.csr
    n, start, goal = graph.num_nodes, graph.start, graph.goal
    memo = _Memo(heuristic, n)
    h = memo.values
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    closed = np.zeros(n, dtype=np.uint8)
    look = _Lookahead(graph, budget, closed, g) if mode is Schedule.FRONTIER else None
    if mode is Schedule.EAGER:
        memo.fill(graph.reachable)
    elif look is not None:
        memo.fill(look.batch(np.array([start]), memo, _Heap.of_start(start)), look.dgoal)
    else:
        memo.fill(np.array([start]))
    g[start] = 0.0
    heap = _Heap(min(len(indices) + 1, 1 << 16))
    heap.f[0], heap.c[0], heap.n[0], heap.g[0], heap.size = h[start], 0, start, 0.0, 1
    istate = np.array([heap.size, 1, 0, 0, -1], dtype=np.int64)
    fstate = np.zeros(1)
    missing = np.empty(int(np.diff(indptr).max(initial=0)), dtype=np.int64)
    check = mode is not Schedule.EAGER
    while True:
        status, m = _search_loop(
            indptr, indices, data, h, g, parent, closed, heap.f, heap.c, heap.n, heap.g,
            istate, fstate, goal, check, missing, _REOPEN_TOL,
        )  # fmt: skip
        heap.size = int(istate[SIZE])
        if status == NEED_VALUES:
            todo = missing[:m].copy()
            if look is None:
                memo.fill(todo)
            else:
                memo.fill(look.batch(todo, memo, heap), look.dgoal)
        elif status == HEAP_FULL:
            heap.grow(int(istate[COUNTER]), len(missing))
        else:
            break
    elapsed = time.perf_counter() - t0
    expansions = int(istate[EXPANSIONS])
    if status != FOUND:
        raise NoPathError(
            f"no path from start {graph.env.start} to goal {graph.env.goal} in the "
            f"{graph.kind.value} graph ({expansions} nodes expanded)."
        )
    stats = SearchStats(
        expansions=expansions,
        generated=int(istate[COUNTER]),
        reopenings=int(istate[REOPENINGS]),
        heuristic_evaluations=memo.evaluations,
        heuristic_batches=memo.batches,
        heuristic_seconds=memo.seconds,
        search_seconds=elapsed - memo.seconds,
    )
    return SearchResult(path=_path_to(goal, start, parent), cost=float(g[goal]), stats=stats, values=h)


_LOADED: list[bool] = []


def load_compiled() -> float:
    """Load the compiled search loops (numba's on-disk cache, or a compilation after an
    install) before a plan is timed: the seconds it took, once per process (0 after).

    A tiny search in each schedule calls every compiled function once, so the first plan of a
    process is not charged for the process's one-time set-up.
    """
    if _LOADED:
        return 0.0
    t = time.perf_counter()
    env = Environment(bounds=(0.0, 0.0, 1.0, 1.0), obstacles=(), start=(0.0, 0.0), goal=(1.0, 0.0))
    graph = Graph(
        env=env, config=GraphConfig(), points=np.array([[0.0, 0.0], [1.0, 0.0]]), edges=np.array([[0, 1]]),
        start=0, goal=1,
    )  # fmt: skip
    for schedule in Schedule:
        astar(graph, ZeroHeuristic(graph), schedule=schedule)
    _LOADED.append(True)
    return time.perf_counter() - t


def _path_to(goal: int, start: int, parent: np.ndarray) -> tuple[int, ...]:
    """The path from ``start`` to ``goal`` by following ``parent`` back from the goal."""
    path = [goal]
    while path[-1] != start:
        path.append(int(parent[path[-1]]))
    return tuple(reversed(path))


class _Heap:
    """The open list: a binary heap of keys ``(f, c)`` (``c`` the insertion counter), and each
    entry's node ``n[c]`` and path cost ``g[c]``, indexed by its counter.
    """

    def __init__(self, capacity: int) -> None:
        self.f = np.empty(capacity)
        self.c = np.empty(capacity, dtype=np.int64)
        self.n = np.empty(capacity, dtype=np.int32)
        self.g = np.empty(capacity)
        self.size = 0

    @classmethod
    def of_start(cls, start: int) -> _Heap:
        """The one-entry open list the first frontier batch looks ahead from (f = 0)."""
        heap = cls(1)
        heap.f[0], heap.c[0], heap.n[0], heap.g[0], heap.size = 0.0, 0, start, 0.0, 1
        return heap

    def grow(self, counter: int, room: int) -> None:
        """Double the keys (``size`` used) or the entries (``counter`` used), whichever lacks
        ``room`` free places (one expansion's pushes).
        """
        for names, used in ((("f", "c"), self.size), (("n", "g"), counter)):
            for name in names:
                old = getattr(self, name)
                if used + room > len(old):
                    new = np.empty(max(2 * len(old), used + room), dtype=old.dtype)
                    new[: len(old)] = old
                    setattr(self, name, new)


class _Lookahead:
    """The ``frontier`` schedule's batch: the nodes A* is about to need.

    A small best-first search runs ahead of A* from its open list: it pops nodes in order of
    ``g + h`` (``h`` known, or ``ratio * d(n, g)`` for a node not evaluated yet, ``ratio`` the
    mean h / d so far) and collects the unevaluated nodes it reaches, until ``budget``. With
    the true values it would name exactly the next nodes lazy A* evaluates.
    """

    def __init__(self, graph: Graph, budget: int, closed: np.ndarray, g: np.ndarray) -> None:
        n = graph.num_nodes
        self.graph, self.budget, self.closed, self.g = graph, budget, closed, g
        self.dgoal = graph.distances_to_goal()
        self.seen = np.zeros(n, dtype=np.int64)  # scratch, current where equal to the call's stamp
        self.mark = np.zeros(n, dtype=np.int64)
        self.best = np.zeros(n)
        self.stamp = 0

    def batch(self, missing: np.ndarray, memo: _Memo, heap: _Heap) -> np.ndarray:
        """``missing`` first, then what the lookahead reaches, at most ``budget`` nodes in all."""
        self.stamp += 1
        indptr, indices, data = self.graph.csr
        return _lookahead_loop(
            indptr, indices, data, self.dgoal, memo.values, self.closed, self.g,
            heap.f, heap.c, heap.n, heap.g, heap.size, missing, self.budget, memo.ratio,
            self.stamp, self.seen, self.best, self.mark,
        )  # fmt: skip
