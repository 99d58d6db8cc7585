"""The reproduction's report: the paper's numbers beside ours, the computed audit,
and the CSV, JSON, Markdown and figures written to ``--out``.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import backends
from .._io import atomic_write_text
from ..graph import build_graph
from ..io.geojson import environment_from_geojson
from ..planner import PLANNERS, REFERENCE_PLANNER, QuantumPlanner, find_control, get_planner, label_of
from .reproduction import GRID_START, Cell, ReproductionSettings
from .run_folder import RunFolder

__all__ = [
    "PAPER_RESULTS",
    "ControlComparison",
    "DeviceRow",
    "SummaryRow",
    "compare_controls",
    "device_rows",
    "markdown_report",
    "summarize",
    "write_outputs",
]


def _table_head(*columns: str) -> list[str]:
    """A Markdown table's header and rule."""
    return ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]


def display_label(label: str) -> str:
    """A row's name in the report: ``qaoa[alpha=0.05]`` -> ``QAOA-A* [alpha=0.05]``."""
    return label_of(label)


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
"""The paper's tables 1-6: (path length, seconds) per scenario and planner."""


def paper_comparison(rows: Sequence[SummaryRow]) -> tuple[float, float] | None:
    """``(ours, the paper's)`` seconds over the same work: the rows of a quantum planner as the
    paper ran it (no grid variant) on a scenario for which its tables give a time; None when
    no row is such (a plugin, a grid variant, a scene of our own).
    """
    same = [
        r
        for r in rows
        if r.planner in PLANNERS and PLANNERS[r.planner].quantum and (r.scenario, r.planner) in PAPER_RESULTS
    ]
    if not same:
        return None
    return sum(r.seconds for r in same), sum(PAPER_RESULTS[(r.scenario, r.planner)][1] for r in same)


@dataclass(frozen=True, kw_only=True)
class SummaryRow:
    """One (scenario, planner) of the report: statistics over seeds (means unless said)."""

    scenario: str
    """Scenario name."""
    planner: str
    """Planner name."""
    seeds: int
    """Seeds (cells) summarised."""
    density: float
    """Obstacle density reached."""
    length_mean: float
    """Mean path length."""
    length_std: float
    """Sample standard deviation of the length (0 for one seed)."""
    length_min: float
    """Shortest path length."""
    length_max: float
    """Longest path length."""
    optimal_length: float
    """Optimum on the graph."""
    exact_length: float
    """Exact continuous optimum."""
    ratio: float
    """length / optimum."""
    expansions: float
    """A* expansions."""
    heuristic_evaluations: float
    """Nodes evaluated."""
    jobs: float
    """Primitive jobs."""
    circuits: float
    """Circuit executions."""
    shots: float
    """Shots."""
    seconds: float
    """Seconds per plan."""
    perfect_expansions: float
    """Expansions of a perfect heuristic."""
    straight_line: float
    """Start-goal distance."""
    device_error: float | None
    """Mean over seeds of the largest |h_backend - h_exact| / d (None: exact or classical)."""
    exact_spread: float | None
    """Mean over seeds of the standard deviation of h_exact / d over the same nodes."""
    paper_length: float | None
    """The paper's length for this scenario and planner."""
    paper_seconds: float | None
    """The paper's time."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (a row of reproduction.csv)."""
        return asdict(self)


_MEANS = (
    "optimal_length",
    "exact_length",
    "ratio",
    "expansions",
    "heuristic_evaluations",
    "jobs",
    "circuits",
    "shots",
    "seconds",
)


def mean_of_known(values: Sequence[float | None]) -> float | None:
    """The mean of the values that are not None (None: none is)."""
    known = [v for v in values if v is not None]
    return float(np.mean(known)) if known else None


def summarize(cells: Sequence[Cell], planners: tuple[str, ...]) -> list[SummaryRow]:
    """One row per (scenario, planner): statistics over seeds. ``planners`` are the cells'
    row labels (:meth:`ReproductionSettings.labels`: planners, grid combinations, controls).
    """
    rows = []
    for scenario in dict.fromkeys(c.scenario for c in cells):
        group = [c for c in cells if c.scenario == scenario]
        for name in planners:
            rs = [c.planners[name] for c in group]
            lengths = np.array([r.length for r in rs])
            paper = PAPER_RESULTS.get((scenario, name))
            rows.append(
                SummaryRow(
                    scenario=scenario,
                    planner=name,
                    seeds=len(rs),
                    density=float(np.mean([c.density for c in group])),
                    length_mean=float(lengths.mean()),
                    length_std=float(lengths.std(ddof=1)) if len(rs) > 1 else 0.0,
                    length_min=float(lengths.min()),
                    length_max=float(lengths.max()),
                    **{key: float(np.mean([getattr(r, key) for r in rs])) for key in _MEANS},
                    perfect_expansions=float(np.mean([c.perfect_expansions for c in group])),
                    straight_line=float(np.mean([c.straight_line for c in group])),
                    device_error=mean_of_known([r.device_error for r in rs]),
                    exact_spread=mean_of_known([r.exact_spread for r in rs]),
                    paper_length=paper[0] if paper else None,
                    paper_seconds=paper[1] if paper else None,
                )
            )
    return rows


def starts_markdown(cells: Sequence[Cell], settings: ReproductionSettings) -> list[str]:
    """A seeded planner's spread over optimiser starts (``--grid start=...``) beside its spread
    over scenes: per start, the mean length ratio and expansions over every cell; and the
    standard deviation over scenes of the ratio, within one start.
    """
    starts = dict(settings.grid)[GRID_START]
    lines = [
        "### Optimiser starts against scenes",
        "",
        f"Each start (`--grid start={','.join(map(str, starts))}`) is one optimiser start of every "
        "scene; the spread over starts is what one start's result carries on top of the spread "
        "over scenes.",
        "",
        *_table_head(
            "planner",
            "ratio per start (mean over scenes)",
            "spread over starts (sd)",
            "spread over scenes (sd, mean over starts)",
            "expansions per start",
        ),
    ]
    rows = [v for v in settings.variants() if v.control is None and v.start is not None]
    for base in dict.fromkeys(v.planner for v in rows):
        mine = [v for v in rows if v.planner == base]
        ratios = [np.array([c.planners[v.label].ratio for c in cells]) for v in mine]
        expansions = [np.mean([c.planners[v.label].expansions for c in cells]) for v in mine]
        means = [float(r.mean()) for r in ratios]
        over_scenes = float(np.mean([r.std(ddof=1) if len(r) > 1 else 0.0 for r in ratios]))
        lines.append(
            f"| {label_of(base)} | {', '.join(f'{m:.4f}' for m in means)} | "
            f"{np.std(means, ddof=1) if len(means) > 1 else 0.0:.4f} | {over_scenes:.4f} | "
            f"{', '.join(f'{e:.1f}' for e in expansions)} |"
        )
    return lines


def markdown_report(  # long: the report's sections in reading order, each a few lines of text
    rows: Sequence[SummaryRow], settings: ReproductionSettings, cells: Sequence[Cell] = ()
) -> str:
    """The results table with the paper's numbers beside ours, then the audit (and, with
    ``settings.controls``, each quantum planner against its controls, paired over ``cells``).
    """
    seeds = len(settings.seeds)
    name, shots, _ = settings.backend_summary()
    lines = [
        f"## Reproduction: {len(settings.scenarios)} scenarios x {seeds} seed(s), "
        f"backend `{name}`" + (f", {shots} shots" if shots else ""),
        "",
        *_table_head(
            "scenario",
            "density",
            "planner",
            "length mean ± sd [min, max]",
            "optimum (graph)",
            "exact optimum",
            "ratio",
            "expanded",
            "h evals",
            "jobs",
            "circuits",
            "shots",
            "device error",
            "time s",
            "paper length / s",
        ),
    ]
    for r in rows:
        paper = "" if r.paper_length is None else f"{r.paper_length:.2f} / {r.paper_seconds:g}"
        lines.append(
            f"| {r.scenario} | {r.density:.1%} | {display_label(r.planner)} "
            f"| {r.length_mean:.2f} ± {r.length_std:.2f} [{r.length_min:.2f}, "
            f"{r.length_max:.2f}] | {r.optimal_length:.2f} | {r.exact_length:.2f} | "
            f"{r.ratio:.3f} | {r.expansions:.0f} | {r.heuristic_evaluations:.0f} | "
            f"{r.jobs:.0f} | {r.circuits:.0f} | {r.shots:.0f} | "
            f"{'-' if r.device_error is None else f'{r.device_error:.3g}'} | {r.seconds:.3f} | {paper} |"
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
    lines += _table_head(
        "scenario",
        "straight line",
        "paper planner",
        "paper length",
        "below straight line?",
        "paper / our optimum",
        "paper / our exact optimum",
    )
    by = {(r.scenario, r.planner): r for r in rows}
    for (scenario, name), (length, _) in PAPER_RESULTS.items():
        ref = next((r for r in rows if r.scenario == scenario), None)  # one graph per scenario
        if ref is None:
            continue
        straight = ref.straight_line
        lines.append(
            f"| {scenario} | {straight:.2f} | {label_of(name)} | {length:.2f} | "
            f"{'**yes: no path is that short**' if length < straight - 1e-9 else 'no'} | "
            f"{length / ref.optimal_length:.3f} | {length / ref.exact_length:.3f} |"
        )
    lines += [
        "",
        *_table_head("scenario", "planner", "expanded", f"/ {REFERENCE_PLANNER}", "/ perfect heuristic"),
    ]
    for r in rows:
        base = by.get((r.scenario, REFERENCE_PLANNER))
        vs_e = f"{r.expansions / base.expansions:.2f}" if base else "-"
        lines.append(
            f"| {r.scenario} | {display_label(r.planner)} | "
            f"{r.expansions:.0f} | {vs_e} | "
            f"{r.expansions / r.perfect_expansions:.2f} |"
        )
    compared = paper_comparison(rows)
    if settings.controls and cells:
        lines += ["", *controls_markdown(compare_controls(cells, settings))]
    if cells and any(key == GRID_START for key, _ in settings.grid):
        lines += ["", *starts_markdown(cells, settings)]
    devices = device_rows(cells, settings) if cells else []
    if devices:
        lines += ["", *devices_markdown(devices, settings.backend_summary()[0])]
    if compared is not None:
        ours, theirs = compared
        ratio = f" ({theirs / ours:.0f}x)" if ours > 0 else ""
        lines += [
            "",
            f"Quantum planners' time on the paper's work (the planners and scenarios its tables "
            f"time), averaged over seeds: {ours:.1f} s against the paper's {theirs:.2f} s{ratio}.",
        ]
    elif any(
        r.planner.partition("[")[0] in PLANNERS and PLANNERS[r.planner.partition("[")[0]].quantum
        for r in rows
    ):
        lines += ["", "Quantum planners' time: none of these rows is work the paper timed, so no ratio."]
    return "\n".join(lines) + "\n"


def write_outputs(cells: Sequence[Cell], settings: ReproductionSettings, out: str | Path) -> list[Path]:
    """The summary as CSV and JSON (with every cell but its scene) and the Markdown report.

    The figures are :func:`qiskit_astar.plotting.write_figures`'s.
    """
    out = Path(out)
    rows = summarize(cells, settings.labels())
    summary = {
        "settings": asdict(settings),
        "rows": [r.to_dict() for r in rows],
        "controls": [c.to_dict() for c in compare_controls(cells, settings)],
        "cells": [{k: v for k, v in c.to_dict().items() if k != "environment"} for c in cells],
    }
    atomic_write_text(out / "reproduction.json", json.dumps(summary, indent=1, allow_nan=False))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0].to_dict()))
    w.writeheader()
    w.writerows(r.to_dict() for r in rows)
    atomic_write_text(out / "reproduction.csv", buf.getvalue())
    atomic_write_text(out / "reproduction.md", markdown_report(rows, settings, cells))
    written = [out / "reproduction.json", out / "reproduction.csv", out / "reproduction.md"]
    RunFolder(out).record(written)
    return written


@dataclass(frozen=True, kw_only=True)
class ControlComparison:
    """A quantum planner against one of its controls on one measure, paired cell by cell."""

    planner: str
    """The quantum row's label."""
    control: str
    """The control row's label."""
    measure: str
    """``ratio`` (length / optimum on the graph) or ``expansions``."""
    scenario: str
    """A scenario, or ``all``."""
    cells: int
    """Pairs compared (one per scene)."""
    planner_mean: float
    """The planner's mean."""
    planner_sd: float
    """Its standard deviation over the cells."""
    control_mean: float
    """The control's mean."""
    control_sd: float
    """Its standard deviation."""
    difference_mean: float
    """Mean of planner - control per cell (negative: the planner is better)."""
    difference_sd: float
    """Standard deviation of that difference."""
    wins: int
    """Cells where the planner is better (shorter, or fewer expansions)."""
    ties: int
    """Cells where both are equal (1e-9)."""
    losses: int
    """Cells where the control is better."""
    p_value: float
    """Two-sided sign test over the cells that are not ties (1 when all are)."""
    control_values: tuple[float, float] | None = None
    """Smallest and largest constant of the control over the cells (``w`` of ``weighted``, the
    mean ``p_goal`` of ``cqrw-flat``; None for ``qaoa-gamma0``)."""

    @property
    def verdict(self) -> str:
        """``beats``, ``loses to`` or ``no significant difference from`` (sign test at 5 %)."""
        if self.p_value < 0.05:
            return "beats" if self.wins > self.losses else "loses to"
        return "no significant difference from"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, the verdict included."""
        return {**asdict(self), "verdict": self.verdict}


def _sd(x: np.ndarray) -> float:
    return float(x.std(ddof=1)) if len(x) > 1 else 0.0


def compare_controls(cells: Sequence[Cell], settings: ReproductionSettings) -> list[ControlComparison]:
    """Each quantum row against each of its controls (``settings.controls``), on length ratio and
    on expansions, per scenario and over all cells: paired, since both ran on the same graph.
    """
    from scipy.stats import binomtest

    out = []
    for v in settings.variants():
        if v.control is None or v.base is None:
            continue
        for measure in ("ratio", "expansions"):
            for scenario in [*dict.fromkeys(c.scenario for c in cells), "all"]:
                group = [c for c in cells if scenario in ("all", c.scenario)]
                a = np.array([float(getattr(c.planners[v.base], measure)) for c in group])
                b = np.array([float(getattr(c.planners[v.label], measure)) for c in group])
                values = [c.planners[v.label].control_value for c in group]
                known = [x for x in values if x is not None]
                diff = a - b
                wins, losses = int(np.sum(diff < -1e-9)), int(np.sum(diff > 1e-9))
                decided = wins + losses
                out.append(
                    ControlComparison(
                        planner=v.base,
                        control=v.label,
                        measure=measure,
                        scenario=scenario,
                        cells=len(group),
                        planner_mean=float(a.mean()),
                        planner_sd=_sd(a),
                        control_mean=float(b.mean()),
                        control_sd=_sd(b),
                        difference_mean=float(diff.mean()),
                        difference_sd=_sd(diff),
                        wins=wins,
                        ties=len(group) - decided,
                        losses=losses,
                        p_value=float(binomtest(wins, decided).pvalue) if decided else 1.0,
                        control_values=(min(known), max(known)) if known else None,
                    )
                )
    return out


def controls_markdown(comparisons: Sequence[ControlComparison]) -> list[str]:
    """The controls section of the report: per scenario, then one verdict line per pair."""
    lines = [
        "### Quantum planners against their controls (same graph, paired per scene)",
        "",
        *_table_head(
            "planner",
            "control",
            "measure",
            "scenario",
            "planner mean ± sd",
            "control mean ± sd",
            "difference mean ± sd",
            "wins / ties / losses",
            "sign test p",
        ),
    ]
    fmt = {"ratio": "{:.4f}", "expansions": "{:.1f}"}
    for c in comparisons:
        f = fmt[c.measure]
        lines.append(
            f"| {display_label(c.planner)} | {display_label(c.control)} | {c.measure} | {c.scenario} | "
            f"{f.format(c.planner_mean)} ± {f.format(c.planner_sd)} | "
            f"{f.format(c.control_mean)} ± {f.format(c.control_sd)} | "
            f"{f.format(c.difference_mean)} ± {f.format(c.difference_sd)} | "
            f"{c.wins} / {c.ties} / {c.losses} | {c.p_value:.3g} |"
        )
    lines.append("")
    for c in comparisons:
        if c.scenario == "all":
            what = "length ratio" if c.measure == "ratio" else "expansions"
            found = find_control(c.control.partition("[")[0])
            name = found[1].constant if found is not None else "constant"
            value = (
                ""
                if c.control_values is None
                else f", {name} {c.control_values[0]:.3g}-{c.control_values[1]:.3g}"
            )
            lines.append(
                f"- {display_label(c.planner)} {c.verdict} {display_label(c.control)} on {what}: "
                f"mean difference {c.difference_mean:+.4g} ± {c.difference_sd:.3g} over {c.cells} scenes, "
                f"{c.wins} better, {c.ties} equal, {c.losses} worse (sign test p = {c.p_value:.3g}{value})."
            )
    return lines


@dataclass(frozen=True, kw_only=True)
class DeviceRow:
    """What one quantum planner's circuits cost on the run's device, in one scene."""

    scenario: str
    """Scenario name."""
    seed: int
    """Scenario seed."""
    planner: str
    """The row's label."""
    ratio: float
    """Length / optimum on the graph."""
    expansions: int
    """A* expansions."""
    device_error: float | None
    """Largest ``|h_device - h_exact| / d`` over the evaluated nodes."""
    exact_spread: float | None
    """Standard deviation of ``h_exact / d`` over the same nodes: the heuristic's variation,
    which a larger device error washes out."""
    two_qubit_gates: int
    """Two-qubit gates of the ISA circuit."""
    estimated_success: float | None
    """Product of (1 - error) over the ISA circuit's gates and measurements, from the device's
    data (None: its Target has no error rates)."""
    rows: int
    """Circuits run (one per evaluated node)."""
    shots: int
    """Shots in all (mitigation's extra circuits and calibration included)."""
    qpu_seconds: float | None
    """Estimated QPU time: rows x shots x (the ISA circuit's duration + repetition delay)
    (None: its Target has no durations)."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def device_rows(cells: Sequence[Cell], settings: ReproductionSettings) -> list[DeviceRow]:
    """For a device backend (``fake:NAME``, ``ibm``), each quantum row's ISA cost in each cell:
    the templates are rebuilt from the cells' scenes and transpiled for the device (cached).
    Empty for simulators.
    """
    if not settings.backend_summary()[2]:
        return []
    out = []
    with backends.get_backend(settings.backend) as backend:
        for cell in cells:
            graph = build_graph(environment_from_geojson(cell.environment))
            for v in settings.variants():
                spec = get_planner(v.planner)
                if not isinstance(spec, QuantumPlanner) or v.closed_form() is not None:
                    continue
                model = spec.checked_model(graph, spec.make_config(settings.preset, **v.settings))
                report = backends.device_report(model.template, backend)
                r = cell.planners[v.label]
                out.append(
                    DeviceRow(
                        scenario=cell.scenario,
                        seed=cell.seed,
                        planner=v.label,
                        ratio=r.ratio,
                        expansions=r.expansions,
                        device_error=r.device_error,
                        exact_spread=r.exact_spread,
                        two_qubit_gates=int(report["two_qubit_gates"]),
                        estimated_success=report["estimated_success"],
                        rows=r.circuits,
                        shots=r.shots,
                        qpu_seconds=None
                        if report["shot_seconds"] is None
                        else r.shots * report["shot_seconds"],
                    )
                )
    return out


def devices_markdown(rows: Sequence[DeviceRow], device: str) -> list[str]:
    """The device section of the report."""
    lines = [
        f"### On the device: `{device}` (ISA circuits, estimated from the device's own data)",
        "",
        *_table_head(
            "scenario",
            "seed",
            "planner",
            "ratio",
            "expanded",
            "device error (max)",
            "h/d spread (exact)",
            "two-qubit gates",
            "estimated success",
            "circuits",
            "shots",
            "estimated QPU s",
        ),
    ]
    for d in rows:
        err = "-" if d.device_error is None else f"{d.device_error:.3f}"
        spread = "-" if d.exact_spread is None else f"{d.exact_spread:.3f}"
        success = "unknown" if d.estimated_success is None else f"{d.estimated_success:.3f}"
        qpu = "unknown" if d.qpu_seconds is None else f"{d.qpu_seconds:.1f}"
        lines.append(
            f"| {d.scenario} | {d.seed} | {display_label(d.planner)} | {d.ratio:.3f} | {d.expansions} | "
            f"{err} | {spread} | {d.two_qubit_gates} | {success} | {d.rows} | {d.shots:,} | {qpu} |"
        )
    return lines
