"""The paper's experiment (SPEC 8): the six scenarios x planners x seeds, as typed cells.

One *cell* is one generated scene (scenario, seed) with every planner on one graph. A cell
records what produced it (planner settings, backend settings, package version); ``--resume``
reuses a stored cell only when that record matches the run and the file parses into the
right shape, and recomputes it otherwise.
"""

from __future__ import annotations

import json
import math
import os
import signal
import sys
import time
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_text
from .._validate import check_int
from .._version import __version__
from ..backends import BackendConfig
from ..graph import build_graph
from ..heuristics import EuclideanHeuristic
from ..io.geojson import environment_to_geojson
from ..planner import get_planner, plan
from ..result import references
from ..scenarios import SCENARIOS, generate_scenario
from ..search import DEFAULT_BATCH_ROWS, Schedule, astar

__all__ = [
    "PAPER_PLANNERS",
    "Cell",
    "PlannerCell",
    "ReproductionSettings",
    "reproduce",
    "run_cell",
]

PAPER_PLANNERS = ("influence", "euclidean", "qaoa", "cqrw")
"""The planners of the reproduction: the paper's three, and A* with the admissible Euclidean
heuristic, which gives the optimum on the same graph."""


@dataclass(frozen=True, kw_only=True)
class ReproductionSettings:
    """What a reproduction runs."""

    scenarios: tuple[str, ...]
    """Scenario names."""
    seeds: tuple[int, ...]
    """Scenario seeds."""
    planners: tuple[str, ...] = PAPER_PLANNERS
    """Planner names."""
    backend: BackendConfig = field(default_factory=BackendConfig)
    """Backend of the quantum planners (a name is turned into a BackendConfig)."""
    cache_dir: str | None = None
    """Cache folder (transpiled templates, QAOA parameters)."""
    preset: str = "default"
    """Settings of the quantum planners (``hardware``: small ISA circuits)."""
    schedule: str | None = None
    """The search's schedule (None: each planner's default)."""
    batch_rows: int = DEFAULT_BATCH_ROWS
    """Rows of a frontier batch."""

    def __post_init__(self) -> None:
        if isinstance(self.backend, str):
            object.__setattr__(self, "backend", BackendConfig(name=self.backend, cache_dir=self.cache_dir))
        object.__setattr__(self, "scenarios", tuple(self.scenarios))
        object.__setattr__(self, "seeds", tuple(check_int(s, "seed", low=0) for s in self.seeds))
        object.__setattr__(self, "planners", tuple(self.planners))
        for what in ("scenarios", "seeds", "planners"):
            values = getattr(self, what)
            if not values:
                raise ValueError(f"ReproductionSettings.{what} is empty: nothing to run.")
            if len(set(values)) != len(values):
                raise ValueError(f"ReproductionSettings.{what} names one twice: {values!r}.")
        for name in self.scenarios:
            if name not in SCENARIOS:
                raise ValueError(f"unknown scenario {name!r}; choose one of {', '.join(SCENARIOS)}.")
        for name in self.planners:
            get_planner(name).make_config(self.preset) if get_planner(name).quantum else None
        if self.schedule is not None:
            Schedule.parse(self.schedule, "ReproductionSettings.schedule")

    def cells(self) -> list[tuple[str, int]]:
        """(scenario, seed) pairs, in the order of the report."""
        return [(s, seed) for s in self.scenarios for seed in self.seeds]

    def produced_by(self, scenario: str, seed: int) -> dict[str, Any]:
        """What a cell of this run records about how it was made (compared on resume)."""
        planners = {}
        for name in self.planners:
            spec = get_planner(name)
            planners[name] = spec.make_config(self.preset).to_dict() if spec.quantum else None
        backend = {
            k: v for k, v in self.backend.to_dict().items() if k not in ("cache_dir", "checkpoint_dir")
        }
        uses_backend = any(get_planner(n).quantum for n in self.planners)
        return {
            "scenario": scenario,
            "seed": seed,
            "schedule": self.schedule,
            "batch_rows": self.batch_rows,
            "planners": planners,
            "backend": backend if uses_backend else None,
            "version": __version__,
        }


@dataclass(frozen=True, kw_only=True)
class PlannerCell:
    """One planner's numbers in one cell (the keys of the per-cell JSON)."""

    length: float
    """Path length."""
    optimal_length: float
    """Optimum on the graph."""
    exact_length: float | None
    """Exact continuous optimum."""
    ratio: float
    """length / optimal_length."""
    expansions: int
    """A* expansions."""
    heuristic_evaluations: int
    """Nodes evaluated."""
    heuristic_batches: int
    """Heuristic calls."""
    jobs: int
    """Primitive jobs."""
    circuits: int
    """Circuit executions."""
    shots: int
    """Shots in all."""
    seconds: float
    """Whole plan, seconds."""
    path: list[list[float]]
    """The path's vertices."""
    trotter_error: float | None = None
    """CQRW's Trotter error (None for other planners)."""
    device_error: float | None = None
    """Largest |h_backend - h_exact| / d(n, g) of a quantum planner on a circuit backend."""
    cache: str | None = None
    """QAOA: where the parameters came from (a cached optimum skips the optimisation time)."""


@dataclass(frozen=True, kw_only=True)
class Cell:
    """All planners on one generated scene and one graph."""

    scenario: str
    """Scenario name."""
    seed: int
    """Scenario seed."""
    density: float
    """Obstacle density reached."""
    obstacles: int
    """Number of obstacles."""
    straight_line: float
    """Start-goal distance."""
    perfect_expansions: int
    """Expansions a perfect heuristic would make (edges on the optimal path)."""
    graph_nodes: int
    """Nodes of the graph."""
    graph_seconds: float
    """Time to build it."""
    environment: dict[str, Any]
    """The scene as GeoJSON."""
    planners: dict[str, PlannerCell]
    """Each planner's numbers."""
    produced_by: dict[str, Any]
    """What made this cell (settings, backend, version): :meth:`ReproductionSettings.produced_by`."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the per-cell file)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Any) -> Cell:
        """Parse a per-cell file's JSON.

        Raises:
            ValueError: a key is missing or extra, or a value has the wrong type or is not finite.

        """
        cell = _parse(cls, data, "cell")
        planners = _check(cell["planners"], dict, "cell.planners")
        cell["planners"] = {str(k): cls._planner(v, f"cell.planners.{k}") for k, v in planners.items()}
        return cls(**cell)

    @staticmethod
    def _planner(data: Any, where: str) -> PlannerCell:
        return PlannerCell(**_parse(PlannerCell, data, where))


_TYPES: dict[str, tuple[type, ...]] = {
    "float": (int, float),
    "float | None": (int, float, type(None)),
    "int": (int,),
    "str": (str,),
    "str | None": (str, type(None)),
}


def _check(value: Any, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(value, kind) or isinstance(value, bool):
        raise ValueError(f"{where} has the wrong type ({type(value).__name__}).")
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{where} is not finite.")
    return value


def _parse(cls: type, data: Any, where: str) -> dict[str, Any]:
    """The fields of ``cls`` from ``data``, each of the declared type; nothing else."""
    _check(data, dict, where)
    names = {f.name: str(f.type) for f in fields(cls)}
    required = {f.name for f in fields(cls) if f.default is MISSING and f.default_factory is MISSING}
    missing = sorted(required - set(data))
    extra = sorted(set(data) - set(names))
    if missing or extra:
        raise ValueError(f"{where} lacks {missing} or has unknown keys {extra}.")
    out = {}
    for name, typ in names.items():
        if name not in data:
            continue
        value = data[name]
        if typ in _TYPES:
            _check(value, _TYPES[typ], f"{where}.{name}")
        elif typ.startswith("list"):
            _check(value, list, f"{where}.{name}")
            for i, xy in enumerate(value):
                if not (isinstance(xy, list) and len(xy) == 2):
                    raise ValueError(f"{where}.{name}[{i}] is not a point.")
                for v in xy:
                    _check(v, (int, float), f"{where}.{name}[{i}]")
        elif typ.startswith("dict"):
            _check(value, dict, f"{where}.{name}")
        out[name] = value
    return out


def run_cell(scenario: str, seed: int, settings: ReproductionSettings) -> Cell:
    """All planners on one generated scene and one graph."""
    env = generate_scenario(scenario, seed=seed)
    t = time.perf_counter()
    graph = build_graph(env)
    graph_seconds = time.perf_counter() - t
    refs = references(graph)
    results = {}
    for name in settings.planners:
        r = plan(
            env,
            planner=name,
            graph=graph,
            refs=refs,
            backend=settings.backend,
            cache_dir=settings.cache_dir,
            preset=settings.preset,
            schedule=settings.schedule,
            batch_rows=settings.batch_rows,
        )
        results[name] = PlannerCell(
            length=r.length,
            optimal_length=r.optimal_length,
            exact_length=r.exact_length,
            ratio=r.ratio,
            expansions=r.expansions,
            heuristic_evaluations=r.heuristic_evaluations,
            heuristic_batches=r.heuristic_batches,
            jobs=r.jobs,
            circuits=r.circuits,
            shots=r.shots,
            seconds=r.seconds.total,
            path=[list(p) for p in r.path],
            trotter_error=r.extra.get("trotter_error"),
            device_error=(r.extra.get("device_error") or {}).get("max"),
            cache=r.extra.get("cache"),
        )
    return Cell(
        scenario=scenario,
        seed=seed,
        density=env.density,
        obstacles=len(env.obstacles),
        straight_line=float(np.hypot(*np.subtract(env.goal, env.start))),
        perfect_expansions=len(astar(graph, EuclideanHeuristic(graph)).path) - 1,
        graph_nodes=graph.num_nodes,
        graph_seconds=graph_seconds,
        environment=environment_to_geojson(env),
        planners=results,
        produced_by=settings.produced_by(scenario, seed),
    )


def _cell_path(out: Path, scenario: str, seed: int) -> Path:
    return out / "cells" / f"{scenario}_seed{seed}.json"


def _stored_cell(path: Path, expected: Mapping[str, Any]) -> tuple[Cell | None, str]:
    """A stored cell usable for this run, or None and why not."""
    try:
        cell = Cell.from_dict(json.loads(path.read_text(encoding="utf-8")))
    except (OSError, ValueError, TypeError, RecursionError) as exc:
        return None, f"unreadable ({exc})"
    if cell.produced_by != json.loads(json.dumps(expected)):
        return None, "made with other settings"
    return cell, ""


def _worker_init() -> None:
    """Workers die with the parent: on Linux the kernel signals them when it goes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C and shuts the pool down
    if sys.platform.startswith("linux"):
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
        if os.getppid() == 1:  # the parent died before prctl took effect
            os._exit(1)


def reproduce(
    settings: ReproductionSettings,
    *,
    out: str | Path | None = None,
    jobs: int = 1,
    resume: bool = False,
    progress: bool = False,
    report: Callable[[str], None] | None = None,
) -> list[Cell]:
    """Run every (scenario, seed) cell; with ``out``, each finished cell is written there
    atomically as it completes, and ``resume`` reuses stored cells that match this run.

    ``jobs > 1`` runs cells in parallel processes that end with this one; the cells are
    seeded, so the results (paths, lengths, counts) equal a serial run's. ``report``
    receives one line saying how many stored cells were recomputed and why. Returns the
    cells in report order.
    """
    if not isinstance(settings, ReproductionSettings):
        raise TypeError(f"reproduce() settings must be ReproductionSettings, got {type(settings).__name__}.")
    jobs = check_int(jobs, "--jobs", low=1, high=256)
    out_dir = Path(out) if out is not None else None
    done: dict[tuple[str, int], Cell] = {}
    todo = []
    stale: dict[str, int] = {}
    for scenario, seed in settings.cells():
        path = _cell_path(out_dir, scenario, seed) if out_dir else None
        if resume and path is not None and path.exists():
            cell, why = _stored_cell(path, settings.produced_by(scenario, seed))
            if cell is not None:
                done[(scenario, seed)] = cell
                continue
            stale[why.split(" (")[0]] = stale.get(why.split(" (")[0], 0) + 1
        todo.append((scenario, seed))
    if stale and report is not None:
        reasons = ", ".join(f"{n} {why}" for why, n in stale.items())
        report(f"resume: recomputing {sum(stale.values())} stored cell(s): {reasons}")

    def finish(cell: Cell) -> None:
        key = (cell.scenario, cell.seed)
        done[key] = cell
        if out_dir is not None:
            atomic_write_text(_cell_path(out_dir, *key), json.dumps(cell.to_dict(), allow_nan=False))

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
            pool = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init)
            try:
                futures = [pool.submit(run_cell, sc, sd, settings) for sc, sd in todo]
                for fut in as_completed(futures):
                    finish(fut.result())
                    if bar is not None:
                        bar.update()
            except BaseException:
                pool.shutdown(wait=False, cancel_futures=True)  # workers end with this process
                raise
            pool.shutdown(wait=True)
    finally:
        if bar is not None:
            bar.close()
    return [done[c] for c in settings.cells() if c in done]
