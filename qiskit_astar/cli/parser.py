"""The argument parser of ``qiskit-astar``, built from the planner registry.

Every numeric option has a checked range; a bad value ends the command with one line naming
the option (exit 2), not a usage block.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import NoReturn

from .._version import __version__
from ..backends import BACKEND_NAMES
from ..planner import PLANNERS, Option
from ..scenarios import SCENARIOS
from ..search import DEFAULT_BATCH_ROWS

__all__ = ["EXIT_ERROR", "build_parser"]

EXIT_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``qiskit-astar plan: error: ... (see --help)``."""

    def error(self, message: str) -> NoReturn:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_ERROR)


def _pair(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {text!r}") from None
    return (x, y)


def _int(low: int, high: int | None = None) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low or (high is not None and value > high):
            rule = f"in [{low}, {high}]" if high is not None else f">= {low}"
            raise argparse.ArgumentTypeError(f"must be {rule}, got {value}")
        return value

    parse.__name__ = "integer"
    return parse


def _real(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


_TYPES: dict[type, Callable[[str], object]] = {int: _int(1), float: _real, str: str}


def grid_kinds() -> dict[str, type]:
    """The settings ``reproduce --grid`` sweeps, with their value types (the installed planners'
    options, plugins included, and the backend's).
    """
    return {
        **{opt.field: opt.kind for spec in PLANNERS.values() for opt in spec.options},
        "shots": int,
        "noise": float,
        "mitigation": str,
    }


def _grid(text: str) -> tuple[str, tuple[object, ...]]:
    """``KEY=V1,V2,...`` -> (key, typed values)."""
    key, sep, values = text.partition("=")
    key = key.strip().replace("-", "_")
    if not sep or not values.strip():
        raise argparse.ArgumentTypeError(f"expected KEY=V1,V2,..., got {text!r}")
    kinds = grid_kinds()
    if key not in kinds:
        raise argparse.ArgumentTypeError(f"unknown setting {key!r}; choose one of {', '.join(sorted(kinds))}")
    convert = _TYPES[kinds[key]]
    return key, tuple(convert(v.strip()) for v in values.split(","))


def _add_planner_options(parser: argparse.ArgumentParser) -> None:
    """The quantum planners' settings, each flag once (shared flags such as --alpha merged)."""
    group = parser.add_argument_group("quantum planner settings (default: the preset's)")
    flags: dict[str, list[tuple[str, Option]]] = {}
    for name, spec in PLANNERS.items():
        for opt in spec.options:
            flags.setdefault(opt.flag, []).append((name, opt))
    for flag, users in flags.items():  # one flag per setting; its help names each planner's default
        opt = users[0][1]
        defaults = ", ".join(f"{name} {o.default}" for name, o in users)
        help_text = f"{opt.help} (default: {defaults})"
        group.add_argument(flag, dest=opt.field, type=_TYPES[opt.kind], default=None, help=help_text)
    presets = sorted({name for spec in PLANNERS.values() for name in spec.presets})
    group.add_argument(
        "--preset",
        choices=presets,
        default="default",
        help="hardware: small circuits for current devices (qiskit_astar.planner.PLANNERS presets)",
    )


def _add_schedule_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("schedule: when A* asks for heuristic values")
    mode = group.add_mutually_exclusive_group()
    mode.add_argument(
        "--schedule",
        choices=("lazy", "eager", "frontier"),
        default=None,
        help="lazy: one batch per expansion (Algorithm 1); eager: every reachable node in one batch; "
        "frontier: missing values plus the next best open nodes' neighbours (default: eager for "
        "classical planners, frontier for quantum ones)",
    )
    mode.add_argument(
        "--eager", dest="schedule", action="store_const", const="eager", help="--schedule eager"
    )
    mode.add_argument("--lazy", dest="schedule", action="store_const", const="lazy", help="--schedule lazy")
    group.add_argument(
        "--batch-rows",
        type=_int(1, 1_000_000),
        default=None,
        help=f"most nodes in one frontier batch (default 256 on simulators, {DEFAULT_BATCH_ROWS} on devices)",
    )


def _add_backend_options(
    parser: argparse.ArgumentParser, *, default: str | None = "aer", shots: bool = True, ibm: bool = True
) -> None:
    group = parser.add_argument_group("backend")
    group.add_argument("--backend", default=default, help=f"{BACKEND_NAMES} (default {default})")
    if shots:
        group.add_argument(
            "--shots", type=_int(1, 1_000_000), help="shots per circuit on sampling backends (1024)"
        )
    group.add_argument(
        "--optimization-level", type=_int(0, 3), help="transpiler level for devices (default 2)"
    )
    if ibm:
        group.add_argument("--resilience-level", type=_int(0, 2), help="ibm: Estimator resilience level 0-2")
        group.add_argument("--twirling", action="store_true", help="ibm: gate and measurement twirling")
        group.add_argument("--dd", metavar="SEQUENCE", help="ibm: dynamical decoupling (XX, XpXm, XY4)")
        group.add_argument("--session", action="store_true", help="ibm: one Session instead of a Batch")
        group.add_argument("--yes", action="store_true", help="ibm: submit without asking")
    group.add_argument(
        "--noise-scale",
        type=_real,
        help="fake:NAME: every error rate of the device's noise model times this, 0-10 (default 1)",
    )
    group.add_argument(
        "--mitigation",
        choices=["none", "readout", "zne", "both"],
        help="devices: readout (M3), zne (two-qubit gate folding at 1, 3, 5 and Richardson "
        "extrapolation) or both, on the sampled estimates; their circuits and shots are reported",
    )
    group.add_argument("--cache-dir", help="cache folder (default $QISKIT_ASTAR_CACHE_DIR or the user cache)")


def build_parser() -> argparse.ArgumentParser:
    """The ``qiskit-astar`` parser with its subcommands."""
    p = _Parser(prog="qiskit-astar", description="Quantum-heuristic A* path planning (QAOA-A*, CQRW-A*).")
    p.add_argument("--version", action="version", version=f"qiskit-astar {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    pl = sub.add_parser("plan", help="plan a path and report it next to the optima")
    src = pl.add_mutually_exclusive_group()
    src.add_argument(
        "--scenario", choices=list(SCENARIOS), help="one of the paper's scenarios (default 30-35)"
    )
    src.add_argument("--env", metavar="FILE.geojson", help="a GeoJSON environment")
    src.add_argument("--map", metavar="FILE.map", help="a Moving AI map")
    pl.add_argument("--seed", type=_int(0), default=0, help="scenario seed (default 0)")
    pl.add_argument("--start", type=_pair, metavar="X,Y")
    pl.add_argument("--goal", type=_pair, metavar="X,Y")
    pl.add_argument("--graph", default="knn", help="knn (default), grid8 or vertices")
    pl.add_argument("--k", type=_int(1, 256), default=8, help="neighbours for knn (default 8)")
    pl.add_argument("--resolution", type=_real, default=1.0, help="lattice spacing (default 1)")
    pl.add_argument(
        "--planner",
        default="euclidean",
        help=f"heuristic, or several separated by commas: {', '.join(PLANNERS)}",
    )
    pl.add_argument("--bound", type=_real, metavar="W", help="clip h to W * d(n, g), W >= 1")
    _add_schedule_options(pl)
    _add_planner_options(pl)
    _add_backend_options(pl)
    pl.add_argument("--run-dir", metavar="DIR", help="write each finished job's results here")
    pl.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    pl.add_argument("--no-cache", action="store_true", help="do not read or write cached QAOA parameters")
    pl.add_argument("--json", action="store_true", help="print JSON (a list for several planners)")
    pl.add_argument("--plot", metavar="FILE.png", help="write a figure of the paths")
    pl.add_argument("--show-graph", action="store_true", help="draw the graph's edges in --plot")
    pl.add_argument("--save-env", metavar="FILE.geojson", help="write the environment as GeoJSON")

    ci = sub.add_parser("circuits", help="resource counts of a planner's template (logical and ISA)")
    quantum = [n for n, spec in PLANNERS.items() if spec.quantum]
    ci.add_argument("--planner", default="qaoa", help=f"a quantum planner: {', '.join(quantum)}")
    ci.add_argument(
        "--scenario", choices=list(SCENARIOS), default="30-35", help="scenario whose graph sizes it"
    )
    _add_planner_options(ci)
    _add_backend_options(ci, default=None, shots=False, ibm=False)
    ci.add_argument(
        "--all-fakes",
        action="store_true",
        help="report for a set of current fake devices (Heron and Eagle)",
    )
    ci.add_argument("--json", action="store_true")
    ci.add_argument("--draw", metavar="FILE.png", help="draw the logical template (matplotlib)")

    rp = sub.add_parser("reproduce", help="the paper's experiment: six scenarios x planners x seeds")
    rp.add_argument("--seeds", type=_int(1, 10_000), default=1, help="seeds per scenario (default 1)")
    rp.add_argument("--scenarios", default=",".join(SCENARIOS), help="comma-separated names")
    rp.add_argument("--planners", default="influence,euclidean,qaoa,cqrw")
    rp.add_argument(
        "--preset",
        choices=sorted({name for spec in PLANNERS.values() for name in spec.presets}),
        default="default",
        help="settings of the quantum planners (hardware: small ISA circuits)",
    )
    _add_schedule_options(rp)
    _add_backend_options(rp)
    rp.add_argument("--jobs", type=_int(1, 256), default=1, help="parallel processes (default 1)")
    rp.add_argument("--out", metavar="DIR", help="write cells, CSV, JSON, Markdown and figures")
    rp.add_argument("--resume", action="store_true", help="reuse the cells in --out that match this run")
    rp.add_argument(
        "--overwrite", action="store_true", help="replace an earlier run's cells, tables and figures in --out"
    )
    rp.add_argument("--json", action="store_true", help="print the summary rows as JSON")
    st = rp.add_argument_group("studies: controls, a grid over settings, a Dask cluster")
    st.add_argument(
        "--controls",
        action="store_true",
        help="add each quantum planner's classical controls: "
        + ", ".join(f"{c.name} ({n})" for n, spec in PLANNERS.items() for c in spec.controls),
    )
    st.add_argument(
        "--grid",
        action="append",
        type=_grid,
        default=[],
        metavar="KEY=V1,V2",
        help="run every combination of these planner settings (alpha, p, qubits, steps, synthesis, "
        "shots, noise (a fake device's noise scale), ...) as extra rows; repeatable",
    )
    st.add_argument(
        "--dask",
        metavar="ADDRESS",
        help="run the cells on a Dask cluster: a scheduler address, or local (a LocalCluster of "
        "--jobs processes); needs the cluster extra",
    )

    bk = sub.add_parser("backends", help="list the backends usable here and why others are not")
    bk.add_argument("--json", action="store_true")

    pn = sub.add_parser("planners", help="list the planners installed here (built-in and plugins)")
    pn.add_argument("--json", action="store_true")

    sc = sub.add_parser("scen", help="check our optimal lengths against a Moving AI .scen file")
    sc.add_argument("map", metavar="FILE.map")
    sc.add_argument("scen", metavar="FILE.scen")
    sc.add_argument("--graph", default="grid8", help="grid8 (default) or knn")
    sc.add_argument("--limit", type=_int(1), help="check N problems spread over the file")
    sc.add_argument("--planner", help="plan each problem with this planner (default: octile A*, admissible)")
    _add_schedule_options(sc)
    _add_backend_options(sc, default="exact", ibm=False)
    sc.add_argument("--jobs", type=_int(1, 256), default=1, help="parallel processes (default 1)")
    sc.add_argument(
        "--out", metavar="FILE.jsonl", help="append each problem's row to this file as it completes"
    )
    sc.add_argument("--resume", action="store_true", help="reuse the rows in --out that match this run")
    sc.add_argument("--overwrite", action="store_true", help="replace an earlier run's rows in --out")
    sc.add_argument("--json", action="store_true")
    return p
