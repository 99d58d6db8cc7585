"""Runs over many problems: the Moving AI conformance check and the paper's experiment."""

from __future__ import annotations

import io
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .environment import load_movingai_map, load_movingai_scen
from .graph import GraphConfig, GraphKind, build_graph
from .heuristics import EuclideanHeuristic, OctileHeuristic
from .search import astar

__all__ = [
    "PAPER_PLANNERS",
    "PAPER_RESULTS",
    "ReproductionSettings",
    "ScenReport",
    "check_scen",
    "markdown_report",
    "reproduce",
    "run_cell",
    "summarize",
    "write_outputs",
]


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
        return dict(self.__dict__)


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
        if limit < 1:
            raise ValueError(f"--limit must be >= 1, got {limit}.")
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


# ---------------------------------------------------------------------- the paper's experiment
PAPER_PLANNERS = ("influence", "euclidean", "qaoa", "cqrw")
"""The planners of the reproduction: the paper's three, and A* with the admissible Euclidean
heuristic, which gives the optimum on the same graph."""

PLANNER_LABELS = {
    "influence": "Classical-A* (influence)",
    "euclidean": "A* euclidean (optimal)",
    "qaoa": "QAOA-A*",
    "cqrw": "CQRW-A*",
}

PAPER_RESULTS: dict[tuple[str, str], tuple[float, float]] = {
    ("20-17", "influence"): (32.57, 0.073),
    ("20-17", "qaoa"): (28.67, 121.66),
    ("20-17", "cqrw"): (26.09, 65.74),
    ("20-30", "influence"): (27.73, 0.64),
    ("20-30", "qaoa"): (21.71, 90.09),
    ("20-30", "cqrw"): (26.37, 66.26),
    ("20-35", "influence"): (34.30, 0.24),
    ("20-35", "qaoa"): (27.45, 96.89),
    ("20-35", "cqrw"): (28.72, 83.69),
    ("30-17", "influence"): (43.66, 0.28),
    ("30-17", "qaoa"): (41.78, 178.02),
    ("30-17", "cqrw"): (40.70, 197.60),
    ("30-30", "influence"): (50.00, 1.91),
    ("30-30", "qaoa"): (48.17, 186.86),
    ("30-30", "cqrw"): (46.29, 211.80),
    ("30-35", "influence"): (48.18, 0.92),
    ("30-35", "qaoa"): (42.10, 169.69),
    ("30-35", "cqrw"): (39.30, 515.52),
}
"""The paper's tables 1-6 (SPEC 8): (path length, seconds) per scenario and planner."""

PAPER_QUANTUM_SECONDS = 1983.8
"""Sum of the paper's QAOA-A* and CQRW-A* times over the six scenarios."""

_CELL_FIELDS = (
    "length",
    "optimal_length",
    "exact_length",
    "ratio",
    "expansions",
    "heuristic_evaluations",
    "heuristic_batches",
    "jobs",
    "circuits",
    "shots",
)


@dataclass(frozen=True, kw_only=True)
class ReproductionSettings:
    """What a reproduction runs."""

    scenarios: tuple[str, ...]
    """Scenario names."""
    seeds: tuple[int, ...]
    """Scenario seeds."""
    planners: tuple[str, ...] = PAPER_PLANNERS
    """Planner names."""
    backend: str = "aer"
    """Backend of the quantum planners."""
    shots: int | None = None
    """Shots for sampling backends."""
    cache_dir: str | None = None
    """Cache folder (transpiled templates, QAOA parameters)."""

    def cells(self) -> list[tuple[str, int]]:
        """(scenario, seed) pairs, in the order of the report."""
        return [(s, seed) for s in self.scenarios for seed in self.seeds]


def run_cell(scenario: str, seed: int, settings: ReproductionSettings) -> dict[str, Any]:
    """All planners on one generated scene and one graph: JSON-ready results."""
    from .environment import generate_scenario
    from .planner import plan, references

    env = generate_scenario(scenario, seed=seed)
    t = time.perf_counter()
    graph = build_graph(env)
    graph_seconds = time.perf_counter() - t
    refs = references(graph)
    quantum = {
        "backend": settings.backend,
        "shots": settings.shots,
        "cache_dir": settings.cache_dir,
    }
    results = {}
    for name in settings.planners:
        r = plan(
            env,
            planner=name,
            graph=graph,
            refs=refs,
            options=quantum if name in ("qaoa", "cqrw") else None,
        )
        d = r.to_dict()
        results[name] = {
            **{k: d[k] for k in _CELL_FIELDS},
            "seconds": d["seconds"]["total"],
            "path": d["path"],
            "trotter_error": d.get("trotter_error"),
            "cache": d.get("cache"),  # qaoa: a cached optimum skips the optimisation time
        }
    return {
        "scenario": scenario,
        "seed": seed,
        "density": env.density,
        "obstacles": len(env.obstacles),
        "straight_line": float(np.hypot(*np.subtract(env.goal, env.start))),
        "perfect_expansions": len(astar(graph, EuclideanHeuristic(graph)).path) - 1,
        "graph_nodes": graph.num_nodes,
        "graph_seconds": graph_seconds,
        "environment": env.to_geojson(),
        "planners": results,
    }


def _cell_path(out: Path, scenario: str, seed: int) -> Path:
    return out / "cells" / f"{scenario}_seed{seed}.json"


def reproduce(
    settings: ReproductionSettings,
    *,
    out: str | Path | None = None,
    jobs: int = 1,
    resume: bool = False,
    progress: bool = False,
) -> list[dict[str, Any]]:
    """Run every (scenario, seed) cell; with ``out``, each finished cell is written there
    atomically as it completes, and ``resume`` skips cells already on disk.

    ``jobs > 1`` runs cells in parallel processes; the cells are seeded, so the results
    (paths, lengths, counts) equal a serial run's. Returns the cells in report order.
    """
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from ._io import atomic_write_text

    if jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {jobs}.")
    out_dir = Path(out) if out is not None else None
    done: dict[tuple[str, int], dict[str, Any]] = {}
    todo = []
    for scenario, seed in settings.cells():
        path = _cell_path(out_dir, scenario, seed) if out_dir else None
        if resume and path is not None and path.exists():
            try:
                cell = json.loads(path.read_text())
                if set(cell["planners"]) >= set(settings.planners):
                    done[(scenario, seed)] = cell
                    continue
            except (ValueError, KeyError):
                pass  # an unreadable cell is simply computed again
        todo.append((scenario, seed))

    def finish(cell: dict[str, Any]) -> None:
        key = (str(cell["scenario"]), int(cell["seed"]))
        done[key] = cell
        if out_dir is not None:
            atomic_write_text(_cell_path(out_dir, *key), json.dumps(cell))

    bar = None
    if progress and todo:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc="cells", unit="cell", file=sys.stderr)
    try:
        if jobs == 1:
            for scenario, seed in todo:
                finish(run_cell(scenario, seed, settings))
                if bar is not None:
                    bar.update()
        else:
            with ProcessPoolExecutor(max_workers=jobs) as pool:
                futures = [pool.submit(run_cell, sc, sd, settings) for sc, sd in todo]
                for fut in as_completed(futures):
                    finish(fut.result())
                    if bar is not None:
                        bar.update()
    finally:
        if bar is not None:
            bar.close()
    return [done[c] for c in settings.cells() if c in done]


def summarize(cells: list[dict[str, Any]], planners: tuple[str, ...]) -> list[dict[str, Any]]:
    """One row per (scenario, planner): statistics over seeds."""
    rows = []
    for scenario in dict.fromkeys(str(c["scenario"]) for c in cells):
        group = [c for c in cells if c["scenario"] == scenario]
        for name in planners:
            rs = [c["planners"][name] for c in group]
            lengths = np.array([r["length"] for r in rs])
            row: dict[str, Any] = {
                "scenario": scenario,
                "planner": name,
                "seeds": len(rs),
                "density": float(np.mean([c["density"] for c in group])),
                "length_mean": float(lengths.mean()),
                "length_std": float(lengths.std(ddof=1)) if len(rs) > 1 else 0.0,
                "length_min": float(lengths.min()),
                "length_max": float(lengths.max()),
            }
            for key in (
                "optimal_length",
                "exact_length",
                "ratio",
                "expansions",
                "heuristic_evaluations",
                "jobs",
                "circuits",
                "shots",
                "seconds",
            ):
                row[key] = float(np.mean([r[key] for r in rs]))
            row["perfect_expansions"] = float(np.mean([c["perfect_expansions"] for c in group]))
            row["straight_line"] = float(np.mean([c["straight_line"] for c in group]))
            paper = PAPER_RESULTS.get((scenario, name))
            row["paper_length"], row["paper_seconds"] = paper if paper else (None, None)
            rows.append(row)
    return rows


def markdown_report(rows: list[dict[str, Any]], settings: ReproductionSettings) -> str:
    """The results table with the paper's numbers beside ours, then the audit."""
    seeds = len(settings.seeds)
    lines = [
        f"## Reproduction: {len(settings.scenarios)} scenarios x {seeds} seed(s), "
        f"backend `{settings.backend}`" + (f", {settings.shots} shots" if settings.shots else ""),
        "",
        "| scenario | density | planner | length mean ± sd [min, max] | optimum (graph) | exact "
        "optimum | ratio | expanded | h evals | jobs | circuits | shots | time s | paper length "
        "/ s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        paper = "" if r["paper_length"] is None else f"{r['paper_length']:.2f} / {r['paper_seconds']:g}"
        lines.append(
            f"| {r['scenario']} | {r['density']:.1%} | {PLANNER_LABELS.get(str(r['planner']), r['planner'])} "
            f"| {r['length_mean']:.2f} ± {r['length_std']:.2f} [{r['length_min']:.2f}, "
            f"{r['length_max']:.2f}] | {r['optimal_length']:.2f} | {r['exact_length']:.2f} | "
            f"{r['ratio']:.3f} | {r['expansions']:.0f} | {r['heuristic_evaluations']:.0f} | "
            f"{r['jobs']:.0f} | {r['circuits']:.0f} | {r['shots']:.0f} | {r['seconds']:.3f} | {paper} |"
        )
    lines += [
        "",
        "### Audit (computed from the runs above)",
        "",
        "The paper's obstacles are not published, so its numbers are set against our "
        "optima on scenes generated by the same protocol (means over seeds); a paper "
        "length below the straight line from start to goal is impossible on any scene.",
        "",
    ]
    lines += [
        "| scenario | straight line | paper planner | paper length | below straight line? | "
        "paper / our optimum | paper / our exact optimum |",
        "|---|---|---|---|---|---|---|",
    ]
    by = {(r["scenario"], r["planner"]): r for r in rows}
    for (scenario, name), (length, _) in PAPER_RESULTS.items():
        ref = by.get((scenario, "euclidean")) or by.get((scenario, name))
        if ref is None:
            continue
        straight = float(ref["straight_line"])
        lines.append(
            f"| {scenario} | {straight:.2f} | {PLANNER_LABELS[name]} | {length:.2f} | "
            f"{'**yes: no path is that short**' if length < straight - 1e-9 else 'no'} | "
            f"{length / float(ref['optimal_length']):.3f} | {length / float(ref['exact_length']):.3f} |"
        )
    lines += [
        "",
        "| scenario | planner | expanded | / euclidean | / perfect heuristic |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        base = by.get((r["scenario"], "euclidean"))
        vs_e = f"{r['expansions'] / base['expansions']:.2f}" if base else "-"
        lines.append(
            f"| {r['scenario']} | {PLANNER_LABELS.get(str(r['planner']), r['planner'])} | "
            f"{r['expansions']:.0f} | {vs_e} | "
            f"{r['expansions'] / r['perfect_expansions']:.2f} |"
        )
    quantum = sum(float(r["seconds"]) for r in rows if r["planner"] in ("qaoa", "cqrw"))
    lines += [
        "",
        f"Quantum planners' total time, averaged over seeds: {quantum:.1f} s against "
        f"the paper's {PAPER_QUANTUM_SECONDS} s ({PAPER_QUANTUM_SECONDS / max(quantum, 1e-9):.0f}x).",
    ]
    return "\n".join(lines) + "\n"


def write_outputs(cells: list[dict[str, Any]], settings: ReproductionSettings, out: str | Path) -> list[Path]:
    """CSV and JSON of the summary, the per-cell JSON, the Markdown report and the figures."""
    import csv

    from ._io import atomic_write_text
    from .plotting import plot_reproduction_scene, plot_summary, save_figure

    out = Path(out)
    rows = summarize(cells, settings.planners)
    written = []
    summary = {
        "settings": {**settings.__dict__},
        "rows": rows,
        "cells": [{k: v for k, v in c.items() if k != "environment"} for c in cells],
    }
    atomic_write_text(out / "reproduction.json", json.dumps(summary, indent=1, default=str))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(out / "reproduction.csv", buf.getvalue())
    atomic_write_text(out / "reproduction.md", markdown_report(rows, settings))
    written += [out / "reproduction.json", out / "reproduction.csv", out / "reproduction.md"]
    for scenario in settings.scenarios:
        first = next((c for c in cells if c["scenario"] == scenario), None)
        if first is not None:
            path = out / f"scenario-{scenario}.png"
            save_figure(plot_reproduction_scene(first), path)
            written.append(path)
    save_figure(plot_summary(rows), out / "summary.png")
    written.append(out / "summary.png")
    return written
