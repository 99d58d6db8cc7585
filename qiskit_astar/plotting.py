"""Matplotlib figures of plans, in the style of the paper's Fig. 1 and 5-10 (imported lazily)."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._io import atomic_write_bytes
from .environment import Environment
from .exceptions import GraphError
from .experiments import Cell, SummaryRow, summarize
from .experiments.report import mean_of_known
from .experiments.reproduction import ReproductionSettings
from .experiments.run_folder import RunFolder
from .io.geojson import environment_from_geojson
from .result import PlanResult
from .visibility import exact_shortest_path

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .graph import Graph

__all__ = [
    "plot_grid",
    "plot_plan",
    "plot_reproduction_scene",
    "plot_summary",
    "save_figure",
    "write_figures",
]

_COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:red",
    "tab:gray",
)
# Coinciding paths stay visible: each later path is drawn narrower, in its own dash pattern,
# over the earlier ones.
_STYLES = ("-", (0, (5, 2)), (0, (1, 1.5)), (0, (6, 2, 1, 2)), (0, (3, 1)), (0, (1, 3)))


def _polygons(geom: Any) -> list[Any]:
    return list(getattr(geom, "geoms", [geom]))


def plot_plan(
    env: Environment,
    results: Sequence[PlanResult] = (),
    *,
    graph: Graph | None = None,
    ax: Axes | None = None,
    title: str | None = None,
) -> Figure:
    """Draw obstacles, optionally the graph's edges, each result's path, start and goal."""
    if ax is None:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8.8, 6.4))
    else:
        fig = ax.figure  # type: ignore[assignment]
    if graph is not None:
        from matplotlib.collections import LineCollection

        segs = graph.points[graph.edges]
        ax.add_collection(LineCollection(segs, colors="0.8", linewidths=0.4, zorder=1))
        ax.plot(*graph.points.T, ".", color="0.6", markersize=2, zorder=1)
    paths = [(f"{r.planner}: {r.length:.2f} (graph optimum {r.optimal_length:.2f})", r.path) for r in results]
    _draw_scene(ax, env, paths, title if title is not None else (env.name or "plan"))
    return fig


def _draw_scene(ax: Axes, env: Environment, paths: Sequence[tuple[str, Any]], title: str) -> None:
    """Obstacles, labelled paths, start and goal, on the domain's extent."""
    for ob in env.obstacles:
        for poly in _polygons(ob):
            ax.fill(*poly.exterior.xy, color="0.35", alpha=0.8, zorder=2, linewidth=0)
            for hole in poly.interiors:
                ax.fill(*hole.xy, color="white", zorder=2, linewidth=0)
    free = [np.asarray(path) for _, path in paths]  # planners' paths are free: they bound the search
    shortest = min(free, key=lambda xy: float(np.hypot(*np.diff(xy, axis=0).T).sum()), default=None)
    try:
        exact = exact_shortest_path(env, through=shortest)
    except GraphError:  # no path, or more corners than the exact search takes: no dashed line
        exact = None
    if exact is not None:
        length = float(np.sum(np.hypot(*np.diff(exact, axis=0).T)))
        ax.plot(*exact.T, "--", color="black", linewidth=1.2, zorder=5, label=f"exact optimum: {length:.2f}")
    for i, (label, path) in enumerate(paths):
        xy = np.asarray(path)
        ax.plot(
            xy[:, 0],
            xy[:, 1],
            linestyle=_STYLES[i % len(_STYLES)],
            color=_COLOURS[i % len(_COLOURS)],
            linewidth=max(4.5 - 0.9 * i, 1.0),
            zorder=3 + i / 100,
            label=label,
        )
    ax.plot(*env.start, "^", color="green", markersize=10, zorder=6, label="start")
    ax.plot(*env.goal, "X", color="red", markersize=10, zorder=6, label="goal")
    xmin, ymin, xmax, ymax = env.bounds
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_title(title)
    # Outside the axes, so that it hides no obstacle and no path.
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120) -> None:
    """Save ``fig`` (PNG, PDF or SVG by suffix) and close it. The file is replaced whole or not
    at all: a full disk or an interrupt leaves the old figure, never a truncated one.
    """
    import matplotlib.pyplot as plt

    path = Path(path)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=path.suffix.lstrip(".").lower() or "png", dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


def plot_reproduction_scene(cell: Cell) -> Figure:
    """One scene of a reproduction (paper Fig. 5-10): the planners' paths over the obstacles."""
    import matplotlib.pyplot as plt

    env = environment_from_geojson(cell.environment)
    fig, ax = plt.subplots(figsize=(8.8, 6.4))
    paths = [(f"{name}: {r.length:.2f}", r.path) for name, r in cell.planners.items()]
    optimum = next(iter(cell.planners.values())).optimal_length
    title = f"{cell.scenario} seed {cell.seed} (density {cell.density:.1%}); optimum {optimum:.2f}"
    _draw_scene(ax, env, paths, title)
    return fig


def plot_summary(rows: Sequence[SummaryRow]) -> Figure:
    """Length ratio to the optimum and time (log scale) per planner and scenario, with the
    paper's numbers as black marks where it has them.
    """
    import matplotlib.pyplot as plt

    scenarios = list(dict.fromkeys(r.scenario for r in rows))
    planners = list(dict.fromkeys(r.planner for r in rows))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 4.5))
    width = 0.8 / len(planners)
    x = np.arange(len(scenarios))
    any_paper = False
    for i, name in enumerate(planners):
        sel = {r.scenario: r for r in rows if r.planner == name}
        ratio = [sel[s].length_mean / sel[s].optimal_length for s in scenarios]
        err = [sel[s].length_std / sel[s].optimal_length for s in scenarios]
        secs = [max(sel[s].seconds, 1e-5) for s in scenarios]
        a1.bar(x + i * width, ratio, width, yerr=err, label=name, color=_COLOURS[i % len(_COLOURS)])
        a2.bar(x + i * width, secs, width, label=name, color=_COLOURS[i % len(_COLOURS)])
        # The paper's numbers beside ours: its length over our mean graph optimum (its scenes
        # are not published, so this compares distributions), and its seconds.
        paper = [
            (x[j] + i * width, p_len / sel[s].optimal_length, p_secs)
            for j, s in enumerate(scenarios)
            if (p_len := sel[s].paper_length) is not None and (p_secs := sel[s].paper_seconds) is not None
        ]
        if paper:
            px, pratio, psecs = zip(*paper, strict=True)
            label = None if any_paper else "paper (tables 1-6)"
            a1.plot(px, pratio, "k_", markersize=14, markeredgewidth=2, label=label)
            a2.plot(px, psecs, "k_", markersize=14, markeredgewidth=2, label=label)
            any_paper = True
    for ax in (a1, a2):
        ax.set_xticks(x + width * (len(planners) - 1) / 2, scenarios)
    a1.axhline(1, color="k", linewidth=0.8)
    a1.set_ylabel("path length / optimum on the graph")
    a1.set_ylim(0.95, None)
    a2.set_yscale("log")
    a2.set_ylabel("seconds per plan (log)")
    a1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig


def plot_grid(rows: Sequence[SummaryRow], settings: ReproductionSettings, key: str) -> Figure:
    """Length ratio and expansions against the ``--grid`` setting ``key``, one line per planner
    (means over scenarios, seeds and the other grid settings); on a circuit backend also the
    device error (max over the evaluated nodes) beside the exact heuristic's h/d spread (dashed),
    the variation it must stay below.
    """
    import matplotlib.pyplot as plt

    values = dict(settings.grid)[key]
    by_label = {v.label: v for v in settings.variants()}
    planners = dict.fromkeys(v.planner for v in by_label.values() if key in v.swept and v.control is None)
    series: dict[str, dict[str, list[float | None]]] = {}
    keys = ("ratio", "expansions", "device_error", "spread")
    for name in planners:
        cols: dict[str, list[float | None]] = {k: [] for k in keys}
        for value in values:
            sel = [
                r
                for r in rows
                if (v := by_label[r.planner]).planner == name
                and v.control is None
                and v.swept.get(key) == value
            ]
            cols["ratio"].append(float(np.mean([r.ratio for r in sel])))
            cols["expansions"].append(float(np.mean([r.expansions for r in sel])))
            cols["device_error"].append(mean_of_known([r.device_error for r in sel]))
            cols["spread"].append(mean_of_known([r.exact_spread for r in sel]))
        series[name] = cols
    noisy = any(e is not None for cols in series.values() for e in cols["device_error"])
    fig, axes = plt.subplots(1, 3 if noisy else 2, figsize=(16 if noisy else 11, 4))
    x = np.arange(len(values))
    for i, (name, cols) in enumerate(series.items()):
        colour = _COLOURS[i % len(_COLOURS)]
        style = dict(marker="o", color=colour, label=name)
        axes[0].plot(x, cols["ratio"], **style)
        axes[1].plot(x, cols["expansions"], **style)
        if noisy:
            errors = [np.nan if e is None else e for e in cols["device_error"]]
            spread = [np.nan if e is None else e for e in cols["spread"]]
            axes[2].plot(x, errors, **style)
            axes[2].plot(x, spread, linestyle="--", color=colour, label=f"{name}: exact h/d spread")
    for ax in axes:
        ax.set_xticks(x, [str(v) for v in values])
        ax.set_xlabel(key)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("path length / optimum on the graph (mean)")
    axes[1].set_ylabel("expansions (mean)")
    if noisy:
        axes[2].set_ylabel("device error, max |h - h_exact| / d (mean)")
    fig.tight_layout()
    return fig


def write_figures(cells: Sequence[Cell], settings: ReproductionSettings, out: str | Path) -> list[Path]:
    """One figure per scenario (its first seed), the summary figure and, for each ``--grid``
    setting, ``grid-KEY.png``, as PNG in ``out``.
    """
    out = Path(out)
    written = []
    for scenario in settings.scenarios:
        first = next((c for c in cells if c.scenario == scenario), None)
        if first is not None:
            path = out / f"scenario-{scenario}.png"
            save_figure(plot_reproduction_scene(first), path)
            written.append(path)
    rows = summarize(cells, settings.labels())
    save_figure(plot_summary(rows), out / "summary.png")
    written.append(out / "summary.png")
    for key, _ in settings.grid:
        save_figure(plot_grid(rows, settings, key), out / f"grid-{key}.png")
        written.append(out / f"grid-{key}.png")
    RunFolder(out).record(written)
    return written
