"""The paper's experiment: the six scenarios x planners x seeds, as typed cells.

One *cell* is one generated scene (scenario, seed) with every planner on one graph. A cell
records what produced it (planner settings, backend settings, package version); ``--resume``
reuses a stored cell only when that record matches the run and the file parses into the
right shape, and recomputes it otherwise.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import itertools
import json
import math
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import as_completed
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_text
from .._validate import check_flag, check_int
from .._version import __version__
from ..backends import BackendConfig, Runner, backend_record, get_backend, is_backend_object
from ..graph import build_graph
from ..heuristics import EuclideanHeuristic
from ..io.geojson import environment_to_geojson
from ..planner import PAPER_PLANNERS, PLANNERS, Control, QuantumPlanner, find_control, get_planner, plan
from ..result import references
from ..scenarios import SCENARIOS, generate_scenario
from ..search import Schedule, astar
from ._pool import stop_workers, worker_pool

__all__ = [
    "PAPER_PLANNERS",
    "Cell",
    "PlannerCell",
    "ReproductionSettings",
    "Variant",
    "reproduce",
    "run_cell",
]

DASK_CONNECT_SECONDS = 5
"""How long ``dask=ADDRESS`` waits for the scheduler before giving up."""

GRID_BACKEND_KEYS = {"shots": "shots", "noise": "noise_scale", "mitigation": "mitigation"}
"""``--grid`` keys that are backend settings rather than planner settings, and the
:class:`~qiskit_astar.backends.BackendConfig` field each sets (``noise``: scale every error
rate of a fake device's noise model; ``mitigation``: none, readout, zne or both)."""


@dataclass(frozen=True, kw_only=True)
class Variant:
    """One row of a cell: a planner with settings over the preset's, or a control of one."""

    label: str
    """Key in :attr:`Cell.planners` and the report's planner column."""
    planner: str
    """The registry name of the planner (of a control: the planner it controls)."""
    settings: Mapping[str, Any] = field(default_factory=dict)
    """Settings over the preset's (a ``--grid`` combination, and a quantum control's own)."""
    backend: Mapping[str, Any] = field(default_factory=dict)
    """Backend settings over the run's (``shots``, ``noise_scale``), when a ``--grid`` sets them."""
    control: str | None = None
    """The name of the control this row is (one of its planner's ``controls``), or None."""
    base: str | None = None
    """The label of the quantum row a control is derived from."""
    swept: Mapping[str, Any] = field(default_factory=dict)
    """The ``--grid`` values of this row (empty off the grid)."""

    def closed_form(self) -> Control | None:
        """The control this row is, when it runs a closed form made from its base row's run."""
        found = None if self.control is None else find_control(self.control)
        return found[1] if found is not None and found[1].closed_form is not None else None


def _suffix(swept: Mapping[str, Any]) -> str:
    return "[" + ",".join(f"{k}={v}" for k, v in swept.items()) + "]" if swept else ""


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
    """Runner of the quantum planners (a name is turned into a BackendConfig)."""
    cache_dir: str | None = None
    """Cache folder (transpiled templates, QAOA parameters)."""
    preset: str = "default"
    """Settings of the quantum planners (``hardware``: small ISA circuits)."""
    schedule: str | None = None
    """The search's schedule (None: each planner's default)."""
    batch_rows: int | None = None
    """Rows of a frontier batch (None: the backend's ``frontier_rows``)."""
    controls: bool = False
    """Add each quantum planner's classical controls (its ``Planner.controls``) to every cell."""
    grid: Sequence[tuple[str, Sequence[Any]]] = ()
    """``(setting, values)`` pairs: every combination runs as extra rows of the planners it
    applies to (planner settings such as ``alpha``, ``p``, ``qubits``, or ``shots``)."""

    def __post_init__(self) -> None:
        if isinstance(self.backend, str):
            object.__setattr__(self, "backend", BackendConfig(name=self.backend, cache_dir=self.cache_dir))
        if not isinstance(self.backend, BackendConfig) and not is_backend_object(self.backend):
            raise TypeError(
                "ReproductionSettings.backend must be a name, a BackendConfig, a BackendV2, a "
                f"BaseSamplerV2 or a BaseEstimatorV2, got {type(self.backend).__name__}."
            )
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
        grid = tuple((str(k), tuple(v)) for k, v in dict(self.grid).items())
        if len(grid) != len(self.grid):
            raise ValueError("ReproductionSettings.grid names a setting twice.")
        for key, values in grid:
            if not values or len(set(map(repr, values))) != len(values):
                raise ValueError(
                    f"ReproductionSettings.grid {key} needs distinct values, got {list(values)!r}."
                )
        object.__setattr__(self, "grid", grid)
        check_flag(self.controls, "ReproductionSettings.controls")
        variants = self._expand()  # every combination's config is checked here, before any run
        object.__setattr__(self, "_variants", variants)
        if self.controls and not any(v.control for v in variants):
            raise ValueError(
                f"controls=True needs a quantum planner with controls "
                f"({', '.join(n for n, p in PLANNERS.items() if p.controls)}) among "
                f"the planners, got {', '.join(self.planners)}."
            )

    def _keys(self, name: str) -> set[str]:
        """The ``grid`` settings that apply to planner ``name``."""
        spec = get_planner(name)
        if not isinstance(spec, QuantumPlanner):
            return set()
        return {f.name for f in fields(spec.config)} | set(GRID_BACKEND_KEYS)

    def variants(self) -> tuple[Variant, ...]:
        """Every row of a cell, in report order: each planner (once per ``grid`` combination
        of the settings that apply to it), each followed by its controls when ``controls``.
        """
        return self._variants  # type: ignore[attr-defined, no-any-return]

    def _expand(self) -> tuple[Variant, ...]:
        """:meth:`variants`, made and checked once, at construction.

        Raises:
            ValueError: a grid setting applies to none of the planners, or a value is invalid
                for a planner it applies to.

        """
        for key, _ in self.grid:
            if not any(key in self._keys(n) for n in self.planners):
                known = {k for n in self.planners for k in self._keys(n)}
                raise ValueError(
                    f"ReproductionSettings.grid {key} is no setting of {', '.join(self.planners)}"
                    + (f"; theirs are {', '.join(sorted(known))}." if known else " (no quantum planner).")
                )
        out: list[Variant] = []
        for name in self.planners:
            keys = [(k, vs) for k, vs in self.grid if k in self._keys(name)]
            for combo in itertools.product(*(vs for _, vs in keys)) if keys else [()]:
                swept = dict(zip((k for k, _ in keys), combo, strict=True))
                out.extend(self._rows(name, swept))
        return tuple(out)

    def _rows(self, name: str, swept: dict[str, Any]) -> Iterator[Variant]:
        settings = {k: v for k, v in swept.items() if k not in GRID_BACKEND_KEYS}
        backend = {GRID_BACKEND_KEYS[k]: v for k, v in swept.items() if k in GRID_BACKEND_KEYS}
        spec = get_planner(name)
        if spec.quantum:
            where = f" (ReproductionSettings.grid {_suffix(swept)[1:-1]})" if swept else ""
            try:
                spec.make_config(self.preset, **settings)
                if backend:
                    made = self.backend_for(**backend)
                    if isinstance(made, Runner):
                        made.close()
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name}{where}: {exc}") from None
        label = name + _suffix(swept)
        yield Variant(label=label, planner=name, settings=settings, backend=backend, swept=swept)
        if self.controls:
            for control in spec.controls:
                yield Variant(
                    label=control.name + _suffix(swept),
                    planner=name,
                    settings={**settings, **control.settings},
                    backend=backend,
                    control=control.name,
                    base=label,
                    swept=swept,
                )

    def backend_for(self, **overrides: Any) -> Any:
        """What ``plan(backend=...)`` gets for a row with these backend settings over the run's
        (``shots``, ``noise_scale``; none: the run's own): a BackendConfig, the caller's object,
        or a runner over it with those settings (closed by whoever asked).
        """
        if isinstance(self.backend, BackendConfig):
            return dataclasses.replace(self.backend, **overrides) if overrides else self.backend
        if not overrides:
            return self.backend
        return get_backend(self.backend, **overrides, cache_dir=self.cache_dir)

    def backend_summary(self) -> tuple[str, int | None, bool]:
        """The run's backend for reports: its name, shots per row (None: exact values) and
        whether it has a device Target (an ISA section in the report).
        """
        if isinstance(self.backend, BackendConfig):
            b = self.backend
            return b.name, b.sampled_shots, b.is_device
        with get_backend(self.backend, disk_cache=False) as runner:
            shots = runner.shots_per_row()
            return runner.name, shots, runner.target is not None

    def labels(self) -> tuple[str, ...]:
        """The rows of every cell (planners, grid combinations and controls), in report order."""
        return tuple(v.label for v in self.variants())

    def cells(self) -> list[tuple[str, int]]:
        """(scenario, seed) pairs, in the order of the report."""
        return [(s, seed) for s in self.scenarios for seed in self.seeds]

    def produced_by(self, scenario: str, seed: int) -> dict[str, Any]:
        """What a cell of this run records about how it was made (compared on resume)."""
        planners: dict[str, Any] = {}
        for v in self.variants():
            spec = get_planner(v.planner)
            planners[v.label] = {
                "planner": v.planner,
                "control": v.control,
                "config": spec.make_config(self.preset, **v.settings).to_dict() if spec.quantum else None,
                "backend_settings": dict(v.backend),
            }
        if not hasattr(self, "_backend_record"):  # described once: an object's options do not change
            object.__setattr__(self, "_backend_record", backend_record(self.backend))
        backend = self._backend_record  # type: ignore[attr-defined]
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
    exact_spread: float | None = None
    """Standard deviation of h_exact / d(n, g) over the same nodes (the variation the device
    error is measured against)."""
    cache: str | None = None
    """QAOA: where the parameters came from (a cached optimum skips the optimisation time)."""
    control_value: float | None = None
    """A control's constant: ``w`` of ``weighted``, the mean ``p_goal`` of ``cqrw-flat``."""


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
    """All planners (grid combinations and controls included) on one generated scene and one graph."""
    env = generate_scenario(scenario, seed=seed)
    t = time.perf_counter()
    graph = build_graph(env)
    graph_seconds = time.perf_counter() - t
    refs = references(graph)
    runs: dict[str, Any] = {}
    results = {}
    common = dict(graph=graph, refs=refs, schedule=settings.schedule, batch_rows=settings.batch_rows)
    for v in settings.variants():
        value = None
        control = v.closed_form()
        if control is not None:
            h, value = control.closed_form(graph, runs[v.base])  # type: ignore[index, misc]
            r = plan(env, planner=h, **common)  # type: ignore[arg-type]
        else:
            config = get_planner(v.planner).make_config(settings.preset, **v.settings)
            with contextlib.ExitStack() as stack:
                backend = settings.backend_for(**v.backend)
                if isinstance(backend, Runner):  # made for this row's settings: closed here
                    stack.enter_context(backend)
                r = plan(
                    env,
                    planner=v.planner,
                    config=config,
                    backend=backend,
                    cache_dir=settings.cache_dir,
                    **common,  # type: ignore[arg-type]
                )
        runs[v.label] = r
        results[v.label] = PlannerCell(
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
            exact_spread=(r.extra.get("device_error") or {}).get("spread"),
            cache=r.extra.get("cache"),
            control_value=value,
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
    rows, wanted = set(cell.planners), set(expected["planners"])
    if rows != wanted:  # the record and the rows it describes disagree: a damaged or edited file
        missing = ", ".join(sorted(wanted - rows)) or "none"
        return (
            None,
            f"inconsistent (rows missing: {missing}; extra: {', '.join(sorted(rows - wanted)) or 'none'})",
        )
    if (cell.scenario, cell.seed) != (expected["scenario"], expected["seed"]):
        return None, f"inconsistent (it holds {cell.scenario} seed {cell.seed})"
    env = generate_scenario(cell.scenario, seed=cell.seed)  # the scene the cell claims: milliseconds
    derived = {
        "environment": json.loads(json.dumps(environment_to_geojson(env))),
        "density": env.density,
        "obstacles": len(env.obstacles),
        "graph_nodes": build_graph(env).num_nodes,
    }
    stored = {k: getattr(cell, k) for k in derived}
    differ = [k for k in derived if not _same(stored[k], derived[k])]
    if differ:
        return None, f"inconsistent ({', '.join(differ)} disagree with the scene)"
    return cell, ""


def _same(a: Any, b: Any) -> bool:
    """Equal, floats to 1e-12 (a stored float is the same number read back)."""
    if isinstance(a, float) or isinstance(b, float):
        return (
            isinstance(a, (int, float)) and isinstance(b, (int, float)) and math.isclose(a, b, abs_tol=1e-12)
        )
    return bool(a == b)


def _run_files(out: Path) -> list[Path]:
    """The files a reproduction writes in ``out`` that are there now: cells, tables, figures."""
    if not out.is_dir():
        return []
    names = ("reproduction.json", "reproduction.csv", "reproduction.md", "summary.png")
    found = sorted((out / "cells").glob("*.json")) if (out / "cells").is_dir() else []
    found += [out / n for n in names if (out / n).is_file()]
    found += sorted(out.glob("scenario-*.png")) + sorted(out.glob("grid-*.png"))
    return found


def reproduce(
    settings: ReproductionSettings,
    *,
    out: str | Path | None = None,
    jobs: int = 1,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool = False,
    report: Callable[[str], None] | None = None,
    dask: str | None = None,
) -> list[Cell]:
    """Run every (scenario, seed) cell; with ``out``, each finished cell is written there
    atomically as it completes, and ``resume`` reuses stored cells that match this run.

    ``jobs > 1`` runs cells in parallel processes that end with this one; ``dask`` runs them
    on a Dask cluster instead: a scheduler address, or ``local`` for a LocalCluster of
    ``jobs`` worker processes (the ``cluster`` extra). This process writes each cell as it
    completes, either way. The cells are seeded, so the results (paths, lengths, counts)
    equal a serial run's. An ``out`` folder that holds an earlier run is refused unless
    ``resume`` (continue it) or ``overwrite`` (its cells, tables and figures are removed
    first; other files are left alone). ``report``
    receives one line saying how many stored cells were recomputed and why. Returns the
    cells in report order.
    """
    if not isinstance(settings, ReproductionSettings):
        raise TypeError(f"reproduce() settings must be ReproductionSettings, got {type(settings).__name__}.")
    jobs = check_int(jobs, "jobs", low=1, high=256)
    if (jobs > 1 or dask is not None) and not isinstance(settings.backend, BackendConfig):
        raise ValueError(
            f"ReproductionSettings.backend is a {type(settings.backend).__name__} object: run it with "
            "jobs=1 and no dask (an object is not shared between processes)."
        )
    out_dir = Path(out) if out is not None else None
    check_flag(resume, "resume")
    check_flag(overwrite, "overwrite")
    if resume and overwrite:
        raise ValueError("resume=True and overwrite=True contradict each other: choose one.")
    if out_dir is not None and not resume:
        earlier = _run_files(out_dir)
        if earlier and not overwrite:
            raise ValueError(
                f"{out_dir} holds an earlier run ({len(earlier)} files such as {earlier[0].name}); pass "
                "resume=True to continue it, overwrite=True to replace it, or choose another folder."
            )
        for old in earlier:
            old.unlink()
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
        if dask is not None:
            for cell in _on_dask(dask, jobs, todo, settings):
                finish(cell)
                if bar is not None:
                    bar.update()
        elif jobs == 1:
            for scenario, seed in todo:
                finish(run_cell(scenario, seed, settings))
                if bar is not None:
                    bar.update()
        else:
            pool = worker_pool(jobs)
            futures = []
            try:
                futures = [pool.submit(run_cell, sc, sd, settings) for sc, sd in todo]
                for fut in as_completed(futures):
                    finish(fut.result())
                    if bar is not None:
                        bar.update()
            except BaseException:
                # keep every cell that finished, then stop the workers now (not after their cells)
                for fut in futures:
                    if fut.done() and not fut.cancelled() and fut.exception() is None:
                        cell = fut.result()
                        if (cell.scenario, cell.seed) not in done:
                            finish(cell)
                stop_workers(pool)
                raise
            pool.shutdown(wait=True)
    finally:
        if bar is not None:
            bar.close()
    return [done[c] for c in settings.cells() if c in done]


def _probe_scheduler(address: str) -> None:
    """Ask ``address`` for its identity within :data:`DASK_CONNECT_SECONDS`; raise if it does not
    answer as a Dask scheduler (refused, silent, or another protocol).
    """
    from distributed.core import rpc

    async def identity() -> Any:
        async with rpc(address, timeout=DASK_CONNECT_SECONDS) as scheduler:
            return await scheduler.identity()

    found = asyncio.run(asyncio.wait_for(identity(), DASK_CONNECT_SECONDS))
    if not isinstance(found, dict) or found.get("type") != "Scheduler":
        raise ValueError(
            f"it answers as {found.get('type') if isinstance(found, dict) else type(found).__name__}"
        )


def _on_dask(
    address: str, jobs: int, todo: list[tuple[str, int]], settings: ReproductionSettings
) -> Iterator[Cell]:
    """Run ``todo`` on a Dask cluster; yield each cell as it completes."""
    try:
        from distributed import Client, LocalCluster
        from distributed import as_completed as dask_completed
    except ImportError:
        raise ImportError(
            "dask needs Dask's distributed scheduler: pip install 'qiskit-astar[cluster]'."
        ) from None
    if not isinstance(address, str) or not address:
        raise ValueError(f"dask must be a scheduler address or 'local', got {address!r}.")
    if address == "local":
        cluster: Any = LocalCluster(
            n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        cluster = None
        try:
            _probe_scheduler(address)  # Client() itself waits forever on a silent peer
            client = Client(address, timeout=DASK_CONNECT_SECONDS)
        except (OSError, TimeoutError, MemoryError, ValueError, TypeError) as exc:
            # refused, silent, or not a Dask scheduler at all (an HTTP server's reply read as a
            # frame length asks for exabytes): one line naming the address
            why = f"{type(exc).__name__}: {str(exc).splitlines()[0][:200]}" if str(exc) else "no answer"
            raise ValueError(
                f"dask: no Dask scheduler answers at {address!r} within {DASK_CONNECT_SECONDS} s ({why})."
            ) from None
    try:
        futures = [client.submit(run_cell, sc, sd, settings, pure=False) for sc, sd in todo]
        for fut in dask_completed(futures):
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
