"""``plan``: one call from an environment to a :class:`PlanResult` (SPEC 2)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .environment import Environment
from .exceptions import GraphError
from .graph import Graph, GraphConfig, GraphKind, build_graph
from .heuristics import CLASSICAL_HEURISTICS, CQRWHeuristic, Heuristic, QAOAHeuristic, bounded
from .result import PlanResult, Timings
from .search import astar

__all__ = ["PLANNERS", "References", "make_heuristic", "plan", "references"]

HeuristicFactory = Callable[..., Heuristic]

PLANNERS: dict[str, HeuristicFactory] = {
    **CLASSICAL_HEURISTICS,
    "qaoa": QAOAHeuristic,
    "cqrw": CQRWHeuristic,
}
"""Planner (heuristic) names and their factories ``factory(graph, **options)``."""


def make_heuristic(name: str, graph: Graph, **options: Any) -> Heuristic:
    """Build the heuristic ``name`` for ``graph``; the error lists the known names."""
    if name not in PLANNERS:
        raise ValueError(f"unknown planner {name!r}; choose one of {', '.join(PLANNERS)}.")
    return PLANNERS[name](graph, **options)


@dataclass(frozen=True, kw_only=True)
class References:
    """The optima a plan is judged against."""

    optimal_length: float
    """Dijkstra on the search graph."""
    exact_length: float | None
    """Dijkstra on the ``vertices`` graph (None when it is too large to build)."""
    seconds: float
    """Time it took to compute both."""


def references(graph: Graph) -> References:
    """Compute the Dijkstra optimum of ``graph`` and the exact continuous optimum of its env."""
    t = time.perf_counter()
    optimal = graph.optimal_length()
    if graph.kind is GraphKind.VERTICES:
        exact: float | None = optimal
    else:
        try:
            exact = build_graph(graph.env, GraphConfig(kind=GraphKind.VERTICES)).optimal_length()
        except GraphError:
            exact = None
    return References(optimal_length=optimal, exact_length=exact, seconds=time.perf_counter() - t)


def plan(
    env: Environment,
    *,
    planner: str = "euclidean",
    graph: Graph | GraphConfig | None = None,
    bound: float | None = None,
    eager: bool | None = None,
    options: dict[str, Any] | None = None,
    refs: References | None = None,
) -> PlanResult:
    """Plan a path from ``env.start`` to ``env.goal`` with A* and the named heuristic.

    Args:
        env: the environment.
        planner: heuristic name, one of :data:`PLANNERS`.
        graph: a prebuilt graph of ``env`` (to compare planners on one graph) or the settings
            to build one; default ``GraphConfig()`` (knn, k = 8, resolution 1).
        bound: if given, clip the heuristic to ``bound * d(n, g)`` (path cost <= bound * optimum).
        eager: evaluate every reachable node in one batch first (None: the heuristic's default).
        options: keyword options for the heuristic's factory.
        refs: precomputed :class:`References` for this graph (computed when None).

    Raises:
        NoPathError: start and goal are not connected.

    Example:
        >>> from qiskit_astar.environment import generate_scenario
        >>> r = plan(generate_scenario("20-30", seed=0), planner="euclidean")
        >>> r.length == r.optimal_length, r.exact_length <= r.length
        (True, True)

    """
    t0 = time.perf_counter()
    if isinstance(graph, Graph):
        g, graph_seconds = graph, 0.0
    else:
        g = build_graph(env, graph)
        graph_seconds = time.perf_counter() - t0
    h = make_heuristic(planner, g, **(options or {}))
    if bound is not None:
        h = bounded(h, bound, g)
    result = astar(g, h, eager=eager)
    ref = refs if refs is not None else references(g)
    stats = result.stats
    extra = dict(h.stats())
    counts = {key: int(extra.pop(key, 0)) for key in ("jobs", "circuits", "shots")}
    backend = extra.pop("backend", None)
    total = time.perf_counter() - t0
    return PlanResult(
        planner=h.name,
        graph=g.kind.value,
        graph_settings=g.config.to_dict(),
        environment=env.name,
        start=env.start,
        goal=env.goal,
        path=tuple((float(x), float(y)) for x, y in g.points[list(result.path)]),
        path_nodes=result.path,
        length=g.path_length(result.path),
        optimal_length=ref.optimal_length,
        exact_length=ref.exact_length,
        expansions=stats.expansions,
        generated=stats.generated,
        reopenings=stats.reopenings,
        heuristic_evaluations=stats.heuristic_evaluations,
        heuristic_batches=stats.heuristic_batches,
        eager=bool(eager if eager is not None else getattr(h, "eager_default", False)),
        density=env.density,
        seconds=Timings(
            graph=graph_seconds,
            heuristic=stats.heuristic_seconds,
            search=stats.search_seconds,
            reference=ref.seconds,
            total=total,
        ),
        backend=backend,
        extra=extra,
        **counts,
    )
