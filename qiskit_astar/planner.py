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

__all__ = ["PLANNERS", "PRESETS", "References", "job_plan", "make_heuristic", "plan", "references"]

HeuristicFactory = Callable[..., Heuristic]

PLANNERS: dict[str, HeuristicFactory] = {
    **CLASSICAL_HEURISTICS,
    "qaoa": QAOAHeuristic,
    "cqrw": CQRWHeuristic,
}
"""Planner (heuristic) names and their factories ``factory(graph, **options)``."""


PRESETS: dict[str, dict[str, dict[str, Any]]] = {
    "default": {"qaoa": {}, "cqrw": {}},
    "hardware": {
        # The 8-qubit QAOA model needs 254 CX for its diagonal at any p: p = 1 is all that
        # can be cut. Its estimated success on current devices stays low (qiskit-astar circuits).
        "qaoa": {"p": 1},
        # Four local nodes, one Lie-Trotter step: 7 two-qubit gates on FakeFez, estimated
        # success about 0.97, at a Trotter error (max TVD) of 0.014 on 30-35 seed 0.
        "cqrw": {"qubits": 2, "steps": 1, "formula": "lie"},
    },
}
"""Named settings of the quantum planners; ``hardware`` keeps ISA circuits small."""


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
    # a backend made here from its name is closed here (an IBM Batch must not stay open)
    owned = getattr(h, "backend", None) if isinstance((options or {}).get("backend"), str) else None
    if bound is not None:
        h = bounded(h, bound, g)
    try:
        result = astar(g, h, eager=eager)
    finally:
        if owned is not None:
            owned.close()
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


def job_plan(graph: Graph, planner: str, options: dict[str, Any], *, eager: bool = True) -> dict[str, Any]:
    """What a quantum plan will submit, and an estimate of its QPU time, before it runs.

    QPU seconds = rows x shots x (the ISA circuit's duration + the device's repetition delay),
    from the device's own timing data; service overheads come on top.
    """
    from .backends import Backend
    from .backends.resources import device_report

    backend = options["backend"]
    if not isinstance(backend, Backend) or not hasattr(backend, "device"):
        raise ValueError("job_plan needs a device backend object (fake:NAME or ibm[:NAME]).")
    if planner == "qaoa":
        from .circuits.qaoa import QAOAConfig, QAOAModel

        template = QAOAModel(graph, QAOAConfig(p=options.get("p", 1))).template
        from .optimize import DEFAULT_MAXITER as maxiter

        setup: dict[str, Any] = {
            "jobs": maxiter,
            "rows": maxiter,
            "why": "COBYLA on the start node (at most)",
        }
    elif planner == "cqrw":
        from .circuits.cqrw import CQRWConfig, CQRWModel

        keys = ("qubits", "gamma", "time", "steps", "formula", "beta", "lam", "alpha")
        template = CQRWModel(graph, CQRWConfig(**{k: options[k] for k in keys if k in options})).template
        setup = {"jobs": 0, "rows": 0, "why": ""}
    else:
        raise ValueError(f"job_plan is for quantum planners, got {planner!r}.")
    report = device_report(template, backend)
    rows = max(len(graph.reachable) - 1, 0) if eager else None
    shots = int(backend.shots or 0)
    heuristic_jobs = 1 if eager else None
    if eager and backend.max_rows:
        heuristic_jobs = -(-(rows or 0) // backend.max_rows)
    total_rows = setup["rows"] + (rows or 0)
    return {
        "backend": backend.name,
        "device": report["device"],
        "setup_jobs": setup["jobs"],
        "setup": setup["why"],
        "heuristic_jobs": heuristic_jobs if eager else "one per expansion (not known in advance)",
        "pubs_per_job": 1,
        "rows": total_rows,
        "shots_per_row": shots,
        "shot_seconds": report["shot_seconds"],
        "estimated_qpu_seconds": total_rows * shots * report["shot_seconds"],
        "estimated_success": report["estimated_success"],
        "two_qubit_gates": report["two_qubit_gates"],
    }
