"""Plan results: the path, its length next to both optima, counts and timings."""

from __future__ import annotations

import math
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .backends import Usage
from .environment import Environment
from .exceptions import GraphError
from .graph import Graph, GraphKind
from .heuristics import HeuristicStats
from .search import SearchResult, SearchStats
from .visibility import exact_shortest_path

__all__ = ["PlanResult", "References", "Timings", "format_table", "references"]


@dataclass(frozen=True, kw_only=True)
class References:
    """The optima a plan is judged against."""

    optimal_length: float
    """Dijkstra on the search graph."""
    exact_length: float | None
    """The exact Euclidean shortest path's length: the ``vertices`` graph's optimum, found by
    :func:`~qiskit_astar.visibility.exact_shortest_path` (None beyond its corner limit)."""
    seconds: float
    """Time it took to compute both (once: later plans on the graph share them)."""
    graph: str | None = None
    """:attr:`~qiskit_astar.graph.Graph.fingerprint` of the graph they were computed on (None:
    not computed on a graph, e.g. a benchmark's published optimum); ``plan`` refuses them for
    any other graph."""


_KNOWN: OrderedDict[str, References] = OrderedDict()
_KNOWN_SIZE = 64


def references(graph: Graph) -> References:
    """The Dijkstra optimum of ``graph`` and the exact continuous optimum of its environment:
    computed once per graph content (environment and settings) in a process, then shared by
    every plan on it, so that a plan pays for its search, not for references already known.
    """
    known = _KNOWN.get(graph.fingerprint)
    if known is not None:
        _KNOWN.move_to_end(graph.fingerprint)
        return known
    refs = _compute_references(graph)
    _KNOWN[graph.fingerprint] = refs
    while len(_KNOWN) > _KNOWN_SIZE:
        _KNOWN.popitem(last=False)
    return refs


def _compute_references(graph: Graph) -> References:
    t = time.perf_counter()
    optimal = graph.optimal_length()
    if graph.kind is GraphKind.VERTICES:
        exact: float | None = optimal
    else:
        try:  # A* over the corners, pruned by the graph's optimal path: no all-pairs visibility
            through = graph.points[graph.shortest_path()] if np.isfinite(optimal) else None
            path = exact_shortest_path(graph.env, through=through)
            exact = float(np.hypot(*np.diff(path, axis=0).T).sum())
        except GraphError:
            exact = None
    return References(
        optimal_length=optimal, exact_length=exact, seconds=time.perf_counter() - t, graph=graph.fingerprint
    )


@dataclass(frozen=True, kw_only=True)
class Timings:
    """Wall-clock seconds of the parts of one plan."""

    graph: float
    """Building the search graph."""
    heuristic: float
    """Inside heuristic evaluations (circuits included for quantum heuristics)."""
    search: float
    """The A* loop, heuristic time excluded."""
    reference: float
    """Computing the Dijkstra and exact continuous optima for the report (0 when they were
    known: computed for the same graph earlier in the process, or passed in)."""
    total: float
    """The whole plan, end to end (``setup`` left out)."""
    setup: float = 0.0
    """One-time work of the process that this plan paid before it started: loading the
    compiled search (0 for every plan after a process's first); not in ``total``."""


@dataclass(frozen=True, kw_only=True)
class PlanResult:
    """One planner's answer on one problem, with the numbers needed to judge it honestly.

    ``length`` is always the recomputed length of ``path``; ``optimal_length`` is Dijkstra's
    optimum on the same graph, and ``exact_length`` the exact Euclidean shortest path among
    the polygons (``None`` when the environment has too many corners to compute it).
    """

    planner: str
    """Heuristic name (``bounded(...)`` when a bound was applied)."""
    graph: str
    """Graph kind."""
    graph_settings: dict[str, Any]
    """The graph's settings (k, resolution)."""
    environment: str
    """Environment label."""
    start: tuple[float, float]
    """Start point."""
    goal: tuple[float, float]
    """Goal point."""
    path: tuple[tuple[float, float], ...]
    """The path's vertices as coordinates, start to goal."""
    path_nodes: tuple[int, ...]
    """The path's vertex indices in the graph."""
    length: float
    """Euclidean length of ``path``."""
    optimal_length: float
    """Shortest start-goal length on the same graph (Dijkstra)."""
    exact_length: float | None
    """Exact continuous optimum (visibility graph over obstacle corners)."""
    search: SearchStats
    """What the search did (expansions, evaluations, batches and their times)."""
    schedule: str
    """When A* asked for heuristic values: ``eager``, ``lazy`` or ``frontier``."""
    batch_rows: int | None = None
    """The ``frontier`` schedule's most rows per batch (None for ``eager`` and ``lazy``)."""
    density: float
    """Fraction of the domain covered by obstacles."""
    seconds: Timings
    """Timings."""
    mean_h_over_d: float | None = None
    """Mean ``h(n) / d(n, g)`` over the nodes the heuristic evaluated, the goal excluded: its
    average strength (the weight of the weighted-A* control)."""
    settings: dict[str, Any] | None = None
    """A quantum planner's config, every field (None for a closed form): what produced the
    values, recorded beside them."""
    seed: int | None = None
    """The seed of a planner that draws random numbers (QAOA-A*'s optimiser start); None for
    one that draws none."""
    stats: HeuristicStats = field(default_factory=HeuristicStats, compare=False, repr=False)
    """The heuristic's statistics, as its typed object (``QAOAStats``, ``CQRWStats``, a
    plugin's class): the backend's counts of this plan and the planner's own numbers."""

    @classmethod
    def assemble(
        cls,
        env: Environment,
        graph: Graph,
        found: SearchResult,
        *,
        planner: str,
        stats: HeuristicStats,
        schedule: str,
        batch_rows: int | None,
        refs: References | None,
        started: float,
        graph_seconds: float,
        settings: dict[str, Any] | None,
        seed: int | None,
        setup_seconds: float = 0.0,
    ) -> PlanResult:
        """The result of the search ``found`` on ``graph``, judged against its references
        (``refs``, or those of :func:`references`); ``started`` is the plan's
        ``time.perf_counter()`` at its start.
        """
        t = time.perf_counter()
        ref = refs if refs is not None else references(graph)
        reference_seconds = time.perf_counter() - t
        s = found.stats
        return cls(
            planner=planner,
            graph=graph.kind.value,
            graph_settings=graph.config.to_dict(),
            environment=env.name,
            start=env.start,
            goal=env.goal,
            path=tuple(map(tuple, graph.points[list(found.path)].tolist())),
            path_nodes=found.path,
            length=graph.path_length(found.path),
            optimal_length=ref.optimal_length,
            exact_length=ref.exact_length,
            search=s,
            schedule=schedule,
            batch_rows=batch_rows,
            density=env.density,
            seconds=Timings(
                graph=graph_seconds,
                heuristic=s.heuristic_seconds,
                search=s.search_seconds,
                reference=reference_seconds,
                total=time.perf_counter() - started,
                setup=setup_seconds,
            ),
            mean_h_over_d=found.mean_h_over_d(graph),
            settings=settings,
            seed=seed,
            stats=stats,
        )

    @property
    def expansions(self) -> int:
        """Nodes expanded by A*."""
        return self.search.expansions

    @property
    def generated(self) -> int:
        """Open-list insertions."""
        return self.search.generated

    @property
    def reopenings(self) -> int:
        """Closed nodes re-opened."""
        return self.search.reopenings

    @property
    def heuristic_evaluations(self) -> int:
        """Nodes whose heuristic was computed."""
        return self.search.heuristic_evaluations

    @property
    def heuristic_batches(self) -> int:
        """Calls of the heuristic (one job each for a quantum heuristic)."""
        return self.search.heuristic_batches

    @property
    def jobs(self) -> int:
        """Primitive jobs submitted."""
        return self.stats.jobs

    @property
    def circuits(self) -> int:
        """Circuit executions (parameter rows run)."""
        return self.stats.circuits

    @property
    def shots(self) -> int:
        """Shots taken in all (0 for exact simulation)."""
        return self.stats.shots

    @property
    def backend(self) -> str | None:
        """Backend name for quantum heuristics."""
        return self.stats.backend

    @property
    def usage(self) -> Usage | None:
        """What this plan ran on its backend (jobs, circuits, shots, transpiles, QPU seconds);
        None for a closed-form heuristic.
        """
        return self.stats.usage if self.stats.backend is not None else None

    @property
    def ratio(self) -> float:
        """``length / optimal_length``: 1 for an optimal planner (and for start == goal)."""
        if self.optimal_length > 0:
            return self.length / self.optimal_length
        return 1.0 if self.length == 0 else math.nan

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dictionary (the ``plan --json`` object)."""
        d = asdict(self)
        del d["stats"]
        search = d.pop("search")
        del search["heuristic_seconds"], search["search_seconds"]  # in "seconds" already
        d.update(search)
        d.update(self.stats.to_dict())  # the common counts and the planner's own, top level
        d["path"] = [list(p) for p in self.path]
        d["path_nodes"] = list(self.path_nodes)
        d["start"], d["goal"] = list(self.start), list(self.goal)
        d["ratio"] = self.ratio
        d["eager"] = self.schedule == "eager"  # the key plan --json had before schedules
        return d


def format_table(results: Sequence[PlanResult]) -> str:
    """A plain-text table of planners side by side: length, optima, counts, time."""
    head = (
        "planner",
        "length",
        "optimal",
        "exact",
        "ratio",
        "expanded",
        "h evals",
        "batches",
        "jobs",
        "circuits",
        "shots",
        "seconds",
    )
    rows = [head]
    for r in results:
        rows.append(
            (
                r.planner,
                f"{r.length:.3f}",
                f"{r.optimal_length:.3f}",
                "-" if r.exact_length is None else f"{r.exact_length:.3f}",
                f"{r.ratio:.3f}",
                str(r.expansions),
                str(r.heuristic_evaluations),
                str(r.heuristic_batches),
                str(r.jobs),
                str(r.circuits),
                str(r.shots),
                f"{r.seconds.total:.3f}",
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    lines = [
        "  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(row, widths, strict=True)))
        for row in rows
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    setup = sum(r.seconds.setup for r in results)
    if setup > 0:
        lines.append(
            f"one-time set-up of this process (not in seconds): {setup:.3f} s loading the compiled search"
        )
    if any(r.circuits and not r.shots for r in results):
        lines.append(
            "shots 0 beside circuits: exact expectation values (a statevector backend takes no shots)"
        )
    return "\n".join(lines)
