"""The Moving AI conformance check (SPEC 3): our optimal lengths against the published ones."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .._validate import check_int
from ..graph import GraphConfig, GraphKind, build_graph
from ..heuristics import EuclideanHeuristic, OctileHeuristic
from ..io.movingai import load_movingai_map, load_movingai_scen
from ..search import astar

__all__ = ["ScenReport", "check_scen"]


@dataclass(frozen=True, kw_only=True)
class ScenReport:
    """Our optimal lengths against the published ones of a Moving AI ``.scen`` file."""

    map: str
    """Map file name."""
    graph: str
    """Graph kind used."""
    problems: int
    """Problems checked."""
    matched: int
    """Problems whose length is within ``tolerance`` of the published optimum."""
    worst_difference: float
    """Largest absolute difference between our length and the published one."""
    tolerance: float
    """Agreement tolerance."""
    expansions: int
    """A* expansions over all problems."""
    seconds: float
    """Wall time, graph build included."""

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (the ``scen --json`` object)."""
        return asdict(self)


def check_scen(
    map_path: str | Path,
    scen_path: str | Path,
    *,
    graph: str = "grid8",
    limit: int | None = None,
    tolerance: float = 1e-3,
) -> ScenReport:
    """Solve the problems of a ``.scen`` file with A* and compare with the published optima.

    The graph is built once; each problem searches it between its own cells. ``limit`` takes
    that many problems evenly spread over the file (all buckets), not the first ones.
    """
    t0 = time.perf_counter()
    kind = GraphKind.parse(graph, "--graph")
    if kind is GraphKind.VERTICES:
        raise ValueError("scen compares grid paths; use --graph grid8 or knn.")
    problems = load_movingai_scen(scen_path)
    if limit is not None:
        limit = check_int(limit, "--limit", low=1)
        if limit < len(problems):
            pick = np.unique(np.linspace(0, len(problems) - 1, limit).round().astype(int))
            problems = [problems[i] for i in pick]
    env = load_movingai_map(map_path)
    base = build_graph(env, GraphConfig(kind=kind))
    worst, matched, expansions = 0.0, 0, 0
    for prob in problems:
        g = base.with_endpoints(prob.start, prob.goal)
        h = OctileHeuristic(g) if kind is GraphKind.GRID8 else EuclideanHeuristic(g)
        res = astar(g, h)
        diff = abs(res.cost - prob.optimal_length)
        worst = max(worst, diff)
        matched += diff <= tolerance
        expansions += res.stats.expansions
    return ScenReport(
        map=Path(map_path).name,
        graph=kind.value,
        problems=len(problems),
        matched=matched,
        worst_difference=worst,
        tolerance=tolerance,
        expansions=expansions,
        seconds=time.perf_counter() - t0,
    )
