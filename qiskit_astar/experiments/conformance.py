"""The Moving AI conformance check: our optimal lengths against the published ones."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .._validate import check_int
from ..backends import BackendConfig
from ..exceptions import EnvironmentError_, GraphError, NoPathError
from ..graph import GraphConfig, GraphKind, build_graph
from ..io.movingai import load_movingai_map, load_movingai_scen
from ..planner import get_planner, plan
from ..result import References

__all__ = ["ScenReport", "check_scen"]


@dataclass(frozen=True, kw_only=True)
class ScenReport:
    """Our optimal lengths against the published ones of a Moving AI ``.scen`` file."""

    map: str
    """Map file name."""
    graph: str
    """Graph kind used."""
    planner: str
    """The planner (octile or euclidean A* by default: admissible, so it must match)."""
    problems: int
    """Problems checked."""
    matched: int
    """Problems whose length is within ``tolerance`` of the published optimum."""
    worst_difference: float
    """Largest absolute difference between our length and the published one."""
    mean_ratio: float | None
    """Mean of length / published optimum (1 for an admissible planner; None: none solved)."""
    worst_ratio: float | None
    """Largest length / published optimum: an inadmissible planner's worst case."""
    tolerance: float
    """Agreement tolerance."""
    expansions: int
    """A* expansions over all problems."""
    heuristic_evaluations: int
    """Nodes evaluated over all problems (the rows of a quantum planner)."""
    jobs: int
    """Primitive jobs over all problems."""
    seconds: float
    """Wall time, graph build included."""
    unsolved: tuple[int, ...] = ()
    """Lines of the problems our graph finds no path for (published as solvable: mismatches)."""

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
    planner: str | None = None,
    backend: str | BackendConfig = "exact",
    schedule: str | None = None,
    cache_dir: str | None = None,
) -> ScenReport:
    """Solve the problems of a ``.scen`` file with A* and compare with the published optima.

    The graph is built once; each problem searches it between its own cells. ``limit`` takes
    that many problems evenly spread over the file (all buckets), not the first ones. With
    ``planner`` (e.g. ``qaoa``, on ``backend``) each problem is planned with it: an
    inadmissible heuristic need not match, so read ``mean_ratio`` and ``worst_ratio``.
    ``cache_dir`` holds the QAOA parameters (and a named backend's transpiled templates).

    A problem whose start or goal is no vertex of the graph is refused as ``FILE:LINE``; one our
    graph finds no path for is reported in ``unsolved`` (a mismatch), and the run goes on.
    """
    t0 = time.perf_counter()
    kind = GraphKind.parse(graph, "--graph")
    if kind is GraphKind.VERTICES:
        raise ValueError("scen compares grid paths; use --graph grid8 or knn.")
    problems = load_movingai_scen(scen_path)
    if not problems:
        raise ValueError(f"{scen_path} holds no problems.")
    if limit is not None:
        limit = check_int(limit, "--limit", low=1)
        if limit < len(problems):
            pick = np.unique(np.linspace(0, len(problems) - 1, limit).round().astype(int))
            problems = [problems[i] for i in pick]
    env = load_movingai_map(map_path)
    base = build_graph(env, GraphConfig(kind=kind))
    name = planner if planner is not None else ("octile" if kind is GraphKind.GRID8 else "euclidean")
    get_planner(name)
    worst, matched, expansions, evaluations, jobs = 0.0, 0, 0, 0, 0
    ratios: list[float] = []
    unsolved: list[int] = []
    for prob in problems:
        where = f"{scen_path}:{prob.line}"
        try:
            g = base.with_endpoints(prob.start, prob.goal)
        except (GraphError, EnvironmentError_) as exc:
            raise ValueError(f"{where}: {exc}") from None
        published = References(optimal_length=prob.optimal_length, exact_length=None, seconds=0.0)
        try:
            r = plan(
                g.env,
                planner=name,
                graph=g,
                refs=published,
                backend=backend,
                schedule=schedule,
                cache_dir=cache_dir,
            )
        except NoPathError:
            unsolved.append(prob.line)
            continue
        diff = abs(r.length - prob.optimal_length)
        worst = max(worst, diff)
        matched += diff <= tolerance
        ratios.append(r.ratio)
        expansions += r.expansions
        evaluations += r.heuristic_evaluations
        jobs += r.jobs
    return ScenReport(
        map=Path(map_path).name,
        graph=kind.value,
        planner=name,
        problems=len(problems),
        matched=matched,
        worst_difference=worst,
        mean_ratio=float(np.mean(ratios)) if ratios else None,
        worst_ratio=float(np.max(ratios)) if ratios else None,
        tolerance=tolerance,
        expansions=expansions,
        heuristic_evaluations=evaluations,
        jobs=jobs,
        seconds=time.perf_counter() - t0,
        unsolved=tuple(unsolved),
    )
