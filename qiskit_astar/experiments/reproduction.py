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
import functools
import itertools
import json
import math
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from .. import backends
from .._io import atomic_write_text, read_text
from .._schema import POINT, AnyJSON, MapOf, Number, Record, Seq, Text, parse_json
from .._version import __version__
from ..backends.config import BackendConfig
from ..backends.names import kind_of
from ..exceptions import FileFormatError, InputError, InvalidType, InvalidValue, MissingDependency
from ..graph import build_graph
from ..heuristics import CQRWStats, EuclideanHeuristic, QAOAStats, QuantumStats
from ..io.geojson import environment_to_geojson
from ..params import (
    Context,
    Param,
    Scope,
    check_fields,
    declared,
    given_arguments,
    refuse_inapplicable,
    register_owner,
    setting,
)
from ..planner import (
    PAPER_PLANNERS,
    PLAN_PARAMS,
    PLANNERS,
    Control,
    QuantumPlanner,
    find_control,
    get_planner,
    plan,
)
from ..result import PlanResult, references
from ..scenarios import SCENARIOS, generate_scenario
from ..search import Schedule, astar
from ._pool import stop_workers, worker_pool
from .progress import StudyProgress, within_study
from .run_folder import RunFolder, store_params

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

GRID_START = "start"
"""The grid key of a seeded planner's own seed (QAOA-A*'s optimiser start, ``plan(seed=...)``):
``--grid start=0,1,2,3`` puts the spread over optimiser starts beside the spread over scenes."""

GRID_START_PARAM = dataclasses.replace(
    {p.name: p for p in PLAN_PARAMS}["seed"], name=GRID_START, help="the planner's seed: its optimiser start"
)
"""The declaration of the ``start`` grid key."""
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
    start: int | None = None
    """The planner's seed (its optimiser start) when ``--grid start=...`` sets it; None: 0."""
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


def _constant(text: str) -> Callable[[Param], str]:
    """A label function that names every parameter ``text``."""
    return lambda _: text


_QUANTUM = Scope(planner="quantum")


@dataclass(frozen=True, kw_only=True)
class ReproductionSettings:
    """What a reproduction runs. Every field is declared (:mod:`qiskit_astar.params`): checked
    when the settings are made, and refused where it does not apply (a backend, a preset, a
    grid key or controls for classical planners only, ``batch_rows`` off the frontier schedule).
    """

    scenarios: tuple[str, ...] = setting(
        kind="seq",
        item=Param(name="scenario", kind="choice", choices=tuple(SCENARIOS)),
        distinct=True,
        help="scenario names",
    )
    """Scenario names."""
    seeds: tuple[int, ...] = setting(
        kind="seq",
        item=Param(name="seed", kind="int", low=0, high=2**32 - 1),
        distinct=True,
        help="scenario seeds",
    )
    """Scenario seeds."""
    planners: tuple[str, ...] = setting(
        PAPER_PLANNERS,
        kind="seq",
        item=Param(name="planner", kind="text"),
        distinct=True,
        help="planner names",
    )
    """Planner names."""
    backend: Any = setting(
        None,
        kind="object",
        optional=True,
        applies=_QUANTUM,
        help="runner of the quantum planners: a name, a BackendConfig or a Qiskit object (default aer)",
    )
    """Runner of the quantum planners (a name is turned into a BackendConfig; None: ``aer``)."""
    cache_dir: str | None = setting(
        None,
        effect="output",
        kind="path",
        optional=True,
        applies=_QUANTUM,
        help="cache folder (transpiled templates, QAOA parameters)",
    )
    """Cache folder (transpiled templates, QAOA parameters)."""
    preset: str = setting("default", kind="text", applies=_QUANTUM, help="settings of the quantum planners")
    """Settings of the quantum planners (``hardware``: small ISA circuits)."""
    schedule: str | None = setting(
        None,
        kind="choice",
        enum=Schedule,
        optional=True,
        help="the search's schedule (default: each planner's)",
    )
    """The search's schedule (None: each planner's default)."""
    batch_rows: int | None = setting(
        None,
        kind="int",
        low=1,
        high=1_000_000,
        optional=True,
        applies=Scope(schedules={"frontier"}),
        help="rows of a frontier batch (default: the backend's frontier_rows)",
    )
    """Rows of a frontier batch (None: the backend's ``frontier_rows``)."""
    controls: bool = setting(False, applies=_QUANTUM, help="add each quantum planner's classical controls")
    """Add each quantum planner's classical controls (its ``Planner.controls``) to every cell."""
    grid: Sequence[tuple[str, Sequence[Any]]] = setting(
        (), kind="object", applies=_QUANTUM, help="(setting, values) pairs swept as extra rows"
    )
    """``(setting, values)`` pairs: every combination runs as extra rows of the planners it
    applies to: a config field of theirs (``alpha``, ``p``, ``qubits``; ``coin.alpha`` for one
    planner's only), or a backend setting (``shots``, ``noise``, ``mitigation``)."""

    def __post_init__(self) -> None:
        backend_given = self.backend is not None
        if self.backend is None:
            object.__setattr__(self, "backend", BackendConfig())
        elif isinstance(self.backend, str):
            object.__setattr__(self, "backend", BackendConfig(name=self.backend, cache_dir=self.cache_dir))
        if not isinstance(self.backend, BackendConfig) and not backends.is_backend_object(self.backend):
            raise InvalidType(
                "ReproductionSettings.backend must be a name, a BackendConfig, a BackendV2, a "
                f"BaseSamplerV2 or a BaseEstimatorV2, got {type(self.backend).__name__}."
            )
        params = {p.name: p for p in declared(ReproductionSettings)}
        planners = params["planners"].check(self.planners)
        specs = [get_planner(n, "ReproductionSettings.planners") for n in planners]
        mode = None if self.schedule is None else params["schedule"].check(self.schedule)
        kind = self.backend.parsed.kind if isinstance(self.backend, BackendConfig) else kind_of(self.backend)
        given = {"backend"} if backend_given else set()
        context = Context(
            planners={p.name: p.properties for p in specs},
            schedules=frozenset({mode.value} if mode is not None else {p.default_schedule for p in specs}),
            schedule_text=mode.value if mode is not None else "each planner's default",
            backend=kind,
            backend_text=(
                f"backend {self.backend.name!r}"
                if isinstance(self.backend, BackendConfig)
                else f"a {type(self.backend).__name__}"
            ),
            given=frozenset(given | ({"grid"} if self.grid else set())),
        )
        check_fields(self, context)
        object.__setattr__(self, "grid", self._checked_grid(specs, context))
        for spec in specs:
            if spec.quantum and self.preset not in spec.presets:
                raise InvalidValue(
                    f"ReproductionSettings.preset must be one of {', '.join(spec.presets)} for {spec.name}, "
                    f"got {self.preset!r}."
                )
        variants = self._expand()  # every combination's config is checked here, before any run
        object.__setattr__(self, "_variants", variants)
        if self.controls and not any(v.control for v in variants):
            raise InvalidValue(
                f"controls=True needs a quantum planner with controls "
                f"({', '.join(n for n, p in PLANNERS.items() if p.controls)}) among "
                f"the planners, got {', '.join(self.planners)}."
            )

    def _checked_grid(self, specs: list[Any], context: Context) -> tuple[tuple[str, tuple[Any, ...]], ...]:
        """The grid, each key known and applicable, each value checked by its declaration
        (so ``-0.0`` is ``0.0``, and two values that are one are refused).
        """
        grid = list(self.grid.items()) if isinstance(self.grid, Mapping) else self.grid
        if isinstance(grid, str | bytes) or not isinstance(grid, Sequence | tuple):
            raise InvalidType(f"ReproductionSettings.grid must be (setting, values) pairs, got {grid!r}.")
        out: list[tuple[str, tuple[Any, ...]]] = []
        for pair in grid:
            if isinstance(pair, str) or not isinstance(pair, Sequence) or len(pair) != 2:
                raise InvalidType(
                    f"ReproductionSettings.grid must hold (setting, values) pairs, got {pair!r}."
                )
            key, values = pair
            if not isinstance(key, str):
                raise InvalidType(f"ReproductionSettings.grid keys must be str, got {key!r}.")
            if key in (k for k, _ in out):
                raise InvalidValue(f"ReproductionSettings.grid names {key} twice; give all its values once.")
            if isinstance(values, str | bytes) or not isinstance(values, Iterable):
                raise InvalidType(
                    f"ReproductionSettings.grid {key} needs a sequence of values, got "
                    f"{type(values).__name__} {values!r} (a string is not read one character at a time)."
                )
            values = tuple(values)
            params = self.grid_params(key, specs)
            label = f"ReproductionSettings.grid {key}"
            if not params:
                known = sorted({k for spec in specs for k in self.grid_keys(spec)})
                raise InvalidValue(
                    f"{label} is no setting of {', '.join(p.name for p in specs)}"
                    + (f"; theirs are {', '.join(known)}." if known else " (no quantum planner).")
                )
            checked: tuple[Any, ...] = ()
            for param in params:
                checked = tuple(param.check(v, label=label) for v in values)
                if key in GRID_BACKEND_KEYS:  # where a backend setting applies: the backend's kind
                    refuse_inapplicable(
                        [param],
                        dataclasses.replace(context, given=frozenset({param.name})),
                        label=_constant(label),
                    )
                    field_name = GRID_BACKEND_KEYS[key]
                    current = getattr(self.backend, field_name, None)
                    if isinstance(self.backend, BackendConfig) and current != param.default:
                        raise InvalidValue(
                            f"{label} and the backend's {field_name} ({current!r}) both set it; give one."
                        )
            plain = [getattr(v, "value", v) for v in checked]
            if not checked or len(set(map(repr, plain))) != len(plain):
                raise InvalidValue(f"{label} needs distinct values, got {list(values)!r}.")
            out.append((key, tuple(plain)))
        return tuple(out)

    @staticmethod
    def grid_params(key: str, specs: list[Any]) -> list[Param]:
        """The declarations a grid key sets: a backend setting's, or the field of every chosen
        quantum planner that has it (``PLANNER.FIELD``: that planner's only).
        """
        if key in GRID_BACKEND_KEYS:
            name = GRID_BACKEND_KEYS[key]
            return [p for p in declared(BackendConfig) if p.name == name]
        if key == GRID_START:
            return [GRID_START_PARAM] if any(get_planner(s.name).seeded for s in specs) else []
        owner, dot, name = key.rpartition(".")
        found = []
        for spec in specs:
            if isinstance(spec, QuantumPlanner) and (not dot or spec.name == owner):
                found += [p for p in declared(spec.config) if p.name == name]
        return found

    @staticmethod
    def grid_keys(spec: Any) -> set[str]:
        """The ``grid`` settings that apply to planner ``spec`` (each declared by :meth:`grid_params`)."""
        if not isinstance(spec, QuantumPlanner):
            return set()
        start = {GRID_START} if spec.seeded else set()
        return {f.name for f in fields(spec.config)} | set(GRID_BACKEND_KEYS) | start

    def variants(self) -> tuple[Variant, ...]:
        """Every row of a cell, in report order: each planner (once per ``grid`` combination
        of the settings that apply to it), each followed by its controls when ``controls``.
        """
        return self._variants  # type: ignore[attr-defined]

    def _expand(self) -> tuple[Variant, ...]:
        """:meth:`variants`, made and checked once, at construction.

        Raises:
            InvalidValue: a value is invalid for a planner it applies to.

        """
        out: list[Variant] = []
        for name in self.planners:
            spec = get_planner(name)
            keys = [(k, vs) for k, vs in self.grid if self.grid_params(k, [spec]) or k in GRID_BACKEND_KEYS]
            keys = keys if spec.quantum else []
            for combo in itertools.product(*(vs for _, vs in keys)) if keys else [()]:
                swept = {k.rpartition(".")[2]: v for (k, _), v in zip(keys, combo, strict=True)}
                out.extend(self._rows(name, swept))
        return tuple(out)

    def _rows(self, name: str, swept: dict[str, Any]) -> Iterator[Variant]:
        settings = {k: v for k, v in swept.items() if k not in GRID_BACKEND_KEYS and k != GRID_START}
        backend = {GRID_BACKEND_KEYS[k]: v for k, v in swept.items() if k in GRID_BACKEND_KEYS}
        start = swept.get(GRID_START)
        spec = get_planner(name)
        if spec.quantum:
            where = f" (ReproductionSettings.grid {_suffix(swept)[1:-1]})" if swept else ""
            try:
                spec.make_config(self.preset, **settings)
                if backend:
                    made = self.backend_for(**backend)
                    if isinstance(made, backends.Runner):
                        made.close()
            except InputError as exc:
                raise InvalidValue(f"{name}{where}: {exc}") from None
        label = name + _suffix(swept)
        yield Variant(label=label, planner=name, settings=settings, backend=backend, start=start, swept=swept)
        if self.controls:
            for control in spec.controls:
                yield Variant(
                    label=control.name + _suffix(swept),
                    planner=name,
                    settings={**settings, **control.settings},
                    backend=backend,
                    start=start,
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
        return backends.get_backend(self.backend, **overrides, cache_dir=self.cache_dir)

    def backend_summary(self) -> tuple[str, int | None, bool]:
        """The run's backend for reports: its name, shots per row (None: exact values) and
        whether it has a device Target (an ISA section in the report).
        """
        if isinstance(self.backend, BackendConfig):
            b = self.backend
            return b.name, b.sampled_shots, b.is_device
        with backends.get_backend(self.backend, disk_cache=False) as runner:
            shots = runner.shots_per_row()
            return runner.name, shots, runner.target is not None

    def labels(self) -> tuple[str, ...]:
        """The rows of every cell (planners, grid combinations and controls), in report order."""
        return tuple(v.label for v in self.variants())

    def cells(self) -> list[tuple[str, int]]:
        """(scenario, seed) pairs, in the order of the report."""
        return [(s, seed) for s in self.scenarios for seed in self.seeds]

    @functools.cached_property
    def _backend_record(self) -> dict[str, Any]:
        """The backend's record, described once (an object's options do not change)."""
        return backends.backend_record(self.backend)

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
                "start": v.start,
            }
        uses_backend = any(get_planner(n).quantum for n in self.planners)
        return {
            "scenario": scenario,
            "seed": seed,
            "schedule": self.schedule,
            "batch_rows": self.batch_rows,
            "planners": planners,
            "backend": self._backend_record if uses_backend else None,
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

    @classmethod
    def of(cls, r: PlanResult, control_value: float | None = None) -> PlannerCell:
        """The numbers of the plan ``r`` that a cell keeps."""
        stats = r.stats
        error = (stats.device_error if isinstance(stats, QuantumStats) else None) or {}
        return cls(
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
            trotter_error=stats.trotter_error if isinstance(stats, CQRWStats) else None,
            device_error=error.get("max"),
            exact_spread=error.get("spread"),
            cache=stats.cache if isinstance(stats, QAOAStats) else None,
            control_value=control_value,
        )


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
    def from_dict(cls, data: Any, where: str = "cell:") -> Cell:
        """A per-cell file's JSON, checked against :data:`CELL_SCHEMA` (every key, type and
        range) and its rows against themselves (a length and its path, a ratio and its two
        lengths, one graph's optima in every row).

        Raises:
            FileFormatError: naming the field and what is wrong.

        """
        cell = CELL_SCHEMA.check(data, where)
        cell["planners"] = {k: PlannerCell(**v) for k, v in cell["planners"].items()}
        made = cls(**cell)
        made._check_rows(where)
        return made

    def _check_rows(self, where: str) -> None:
        first = next(iter(self.planners.values()))
        for name, row in self.planners.items():
            at = f"{where} planners.{name}"
            steps = np.diff(np.asarray(row.path, dtype=float), axis=0)
            walked = float(np.hypot(steps[:, 0], steps[:, 1]).sum()) if len(steps) else 0.0
            if not math.isclose(walked, row.length, rel_tol=1e-9, abs_tol=1e-9):
                raise FileFormatError(f"{at}.length is {row.length}, but its path is {walked} long.")
            ratio = row.length / row.optimal_length if row.optimal_length > 0 else 1.0
            if not math.isclose(ratio, row.ratio, rel_tol=1e-9, abs_tol=1e-12):
                raise FileFormatError(f"{at}.ratio is {row.ratio}, but length / optimal_length is {ratio}.")
            if row.length < row.optimal_length * (1 - 1e-9) - 1e-9:
                raise FileFormatError(f"{at}.length {row.length} is below the optimum {row.optimal_length}.")
            if (row.optimal_length, row.exact_length) != (first.optimal_length, first.exact_length):
                raise FileFormatError(
                    f"{at} holds other optima than the cell's first row (one graph, one optimum)."
                )


_LENGTH = Number(low=0, high=1e300)
_COUNT = Number(low=0, high=2**63 - 1, integer=True)

PLANNER_CELL_SCHEMA = Record(
    {
        "length": _LENGTH,
        "optimal_length": _LENGTH,
        "exact_length": Number(low=0, high=1e300, optional=True),
        "ratio": Number(low=0, high=1e300),
        "expansions": _COUNT,
        "heuristic_evaluations": _COUNT,
        "heuristic_batches": _COUNT,
        "jobs": _COUNT,
        "circuits": _COUNT,
        "shots": _COUNT,
        "seconds": Number(low=0, high=1e9),
        "path": Seq(POINT, min_len=1),
        "trotter_error": Number(low=0, high=1, optional=True),
        "device_error": Number(low=0, high=1e300, optional=True),
        "exact_spread": Number(low=0, high=1e300, optional=True),
        "cache": Text(choices=("hit", "miss", "off", "given"), optional=True),
        "control_value": Number(low=-1e300, high=1e300, optional=True),
    },
    optional_keys=frozenset({"trotter_error", "device_error", "exact_spread", "cache", "control_value"}),
)
"""One planner's row of a cell file (:class:`PlannerCell`)."""

CELL_SCHEMA = Record(
    {
        "scenario": Text(choices=tuple(SCENARIOS)),
        "seed": Number(low=0, high=2**32 - 1, integer=True),
        "density": Number(low=0, high=1),
        "obstacles": _COUNT,
        "straight_line": _LENGTH,
        "perfect_expansions": _COUNT,
        "graph_nodes": _COUNT,
        "graph_seconds": Number(low=0, high=1e9),
        "environment": AnyJSON(),
        "planners": MapOf(PLANNER_CELL_SCHEMA, min_len=1),
        "produced_by": AnyJSON(),
    }
)
"""A reproduction's cell file (:class:`Cell`): ``cells/SCENARIO_seedSEED.json``."""


def run_cell(scenario: str, seed: int, settings: ReproductionSettings) -> Cell:
    """All planners (grid combinations and controls included) on one generated scene and one
    graph, as a study's plans (:func:`~.progress.within_study`: the study reports progress).
    """
    with within_study():
        return _cell(scenario, seed, settings)


def _cell(scenario: str, seed: int, settings: ReproductionSettings) -> Cell:
    env = generate_scenario(scenario, seed=seed)
    t = time.perf_counter()
    graph = build_graph(env)
    graph_seconds = time.perf_counter() - t
    refs = references(graph)
    runs: dict[str, Any] = {}
    results = {}
    for v in settings.variants():
        spec = get_planner(v.planner)
        schedule = settings.schedule if settings.schedule is not None else spec.default_schedule
        common: dict[str, Any] = {"graph": graph, "refs": refs, "schedule": settings.schedule}
        if str(schedule) == "frontier":
            common["batch_rows"] = settings.batch_rows
        value = None
        control = v.closed_form()
        if control is not None:
            h, value = control.closed_form(graph, runs[v.base])  # type: ignore[index, misc]
            frontier = str(settings.schedule or h.default_schedule) == "frontier"
            r = plan(env, planner=h, **{**common, "batch_rows": settings.batch_rows if frontier else None})
        elif not spec.quantum:
            r = plan(env, planner=v.planner, **common)
        else:
            config = spec.make_config(settings.preset, **v.settings)
            with contextlib.ExitStack() as stack:
                backend = settings.backend_for(**v.backend)
                if isinstance(backend, backends.Runner):  # made for this row's settings: closed here
                    stack.enter_context(backend)
                r = plan(
                    env,
                    planner=v.planner,
                    config=config,
                    backend=backend,
                    cache_dir=settings.cache_dir,
                    seed=v.start,
                    **common,
                )
        runs[v.label] = r
        results[v.label] = PlannerCell.of(r, value)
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
    """A stored cell usable for this run, or None and why not: it must parse into a cell
    (:meth:`Cell.from_dict`), sit where its scenario and seed say, record exactly what this
    run would record, and hold the scene it names (regenerated: milliseconds).
    """
    try:
        cell = Cell.from_dict(parse_json(read_text(path), AnyJSON(), str(path)), f"{path}:")
    except InputError as exc:
        return None, f"unreadable ({exc})"
    if path.name != _cell_path(path.parent.parent, cell.scenario, cell.seed).name:
        return None, f"inconsistent (it holds {cell.scenario} seed {cell.seed}, stored as {path.name})"
    if cell.produced_by != json.loads(json.dumps(expected)):
        return None, "made with other settings"
    for name, row in cell.planners.items():  # a closed form's row holds no quantum numbers
        record = expected["planners"].get(name) or {}
        if record.get("config") is None and record.get("control") is None:
            quantum = (row.device_error, row.exact_spread, row.trotter_error, row.cache)
            counts = (row.jobs, row.circuits, row.shots)
            if any(v is not None for v in quantum) or any(counts):
                return None, f"inconsistent ({name} is a closed form, yet its row holds circuit numbers)"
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
    graph = build_graph(env)
    derived = {
        "environment": json.loads(json.dumps(environment_to_geojson(env))),
        "density": env.density,
        "obstacles": len(env.obstacles),
        "graph_nodes": graph.num_nodes,
        "straight_line": float(np.hypot(*np.subtract(env.goal, env.start))),
        "perfect_expansions": len(astar(graph, EuclideanHeuristic(graph)).path) - 1,
    }
    stored = {k: getattr(cell, k) for k in derived}
    differ = [k for k in derived if not _same(stored[k], derived[k])]
    ends = {(tuple(r.path[0]), tuple(r.path[-1])) for r in cell.planners.values()}
    if ends != {(env.start, env.goal)}:
        differ.append("path ends")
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


TABLES = ("reproduction.json", "reproduction.csv", "reproduction.md")
"""The tables a reproduction writes (:func:`~qiskit_astar.experiments.write_outputs`)."""


def planned_files(settings: ReproductionSettings, out: Path) -> list[Path]:
    """Every file a reproduction of ``settings`` writes into ``out``: its cells, tables and figures."""
    files = [_cell_path(out, scenario, seed) for scenario, seed in settings.cells()]
    files += [out / name for name in TABLES]
    files += [out / f"scenario-{scenario}.png" for scenario in settings.scenarios]
    files += [out / "summary.png"] + [out / f"grid-{key}.png" for key, _ in settings.grid]
    return files


REPRODUCE_PARAMS = register_owner(
    "reproduce()",
    (
        Param(
            name="out",
            effect="output",
            kind="path",
            optional=True,
            help="folder of the cells, tables and figures",
        ),
        Param(
            name="jobs",
            effect="run",
            kind="int",
            low=1,
            high=256,
            default=1,
            help="parallel processes (or Dask workers)",
        ),
        *store_params("cells, tables and figures"),
        Param(name="progress", effect="run", kind="flag", default=False, help="a progress bar on stderr"),
        Param(
            pattern=r"local|[a-z]+://\S+|[^\s:/]+:\d+",
            pattern_help="local, or a scheduler address such as tcp://HOST:8786",
            name="dask",
            effect="run",
            kind="text",
            optional=True,
            help="a Dask scheduler address, or local (a LocalCluster of jobs processes)",
        ),
    ),
)
"""The declared parameters of :func:`reproduce` (besides its settings)."""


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
    ``resume`` (continue it) or ``overwrite`` (the files earlier runs recorded in its
    ``run.json`` are removed first; nothing else is); a file a run would write that no run of
    ours recorded is never replaced (:class:`~qiskit_astar.experiments.run_folder.RunFolder`). ``report``
    receives one line saying how many stored cells were recomputed and why. Returns the
    cells in report order.
    """
    if not isinstance(settings, ReproductionSettings):
        raise InvalidType(
            f"reproduce() settings must be ReproductionSettings, got {type(settings).__name__}."
        )
    arguments = {
        "out": out,
        "jobs": jobs,
        "resume": resume,
        "overwrite": overwrite,
        "progress": progress,
        "dask": dask,
    }
    given = given_arguments(REPRODUCE_PARAMS, arguments)
    refuse_inapplicable(REPRODUCE_PARAMS, Context(given=frozenset(given)))
    jobs = given.get("jobs", 1)
    if (jobs > 1 or dask is not None) and not isinstance(settings.backend, BackendConfig):
        raise InvalidValue(
            f"ReproductionSettings.backend is a {type(settings.backend).__name__} object: run it with "
            "jobs=1 and no dask (an object is not shared between processes)."
        )
    out_dir = Path(out) if out is not None else None
    folder = RunFolder(out_dir) if out_dir is not None else None
    if folder is not None and out_dir is not None:
        cells = [_cell_path(out_dir, scenario, seed) for scenario, seed in settings.cells()]
        folder.prepare(planned_files(settings, out_dir), resume=resume, overwrite=overwrite, ours=cells)
    done, todo = _resumed(settings, out_dir if resume else None, report)

    def finish(cell: Cell) -> None:
        key = (cell.scenario, cell.seed)
        done[key] = cell
        if out_dir is not None and folder is not None:
            path = _cell_path(out_dir, *key)
            atomic_write_text(path, json.dumps(cell.to_dict(), allow_nan=False))
            folder.record([path])
        bar.update()

    with StudyProgress(len(todo), "cell", bar=progress, report=report) as bar:
        _compute(todo, settings, jobs, dask, finish)
    return [done[c] for c in settings.cells() if c in done]


def _resumed(
    settings: ReproductionSettings, resume_from: Path | None, report: Callable[[str], None] | None
) -> tuple[dict[tuple[str, int], Cell], list[tuple[str, int]]]:
    """The stored cells of ``resume_from`` that match this run, and the cells still to compute."""
    done: dict[tuple[str, int], Cell] = {}
    todo = []
    stale: dict[str, int] = {}
    for scenario, seed in settings.cells():
        path = _cell_path(resume_from, scenario, seed) if resume_from is not None else None
        if path is not None and path.exists():
            cell, why = _stored_cell(path, settings.produced_by(scenario, seed))
            if cell is not None:
                done[(scenario, seed)] = cell
                continue
            stale[why.split(" (")[0]] = stale.get(why.split(" (")[0], 0) + 1
        todo.append((scenario, seed))
    if stale and report is not None:
        reasons = ", ".join(f"{n} {why}" for why, n in stale.items())
        report(f"resume: recomputing {sum(stale.values())} stored cell(s): {reasons}")
    return done, todo


def _compute(
    todo: list[tuple[str, int]],
    settings: ReproductionSettings,
    jobs: int,
    dask: str | None,
    finish: Callable[[Cell], Any],
) -> None:
    """``finish`` each cell of ``todo`` as it completes: on Dask, serially, or in a process pool
    whose finished cells are all finished when the run is interrupted (its workers then stop at
    once, not after their cells).
    """
    if dask is not None:
        for cell in _on_dask(dask, jobs, todo, settings):
            finish(cell)
        return
    if jobs == 1:
        for scenario, seed in todo:
            finish(run_cell(scenario, seed, settings))
        return
    pool = worker_pool(jobs)
    futures = []
    given: set[tuple[str, int]] = set()
    try:
        futures = [pool.submit(run_cell, sc, sd, settings) for sc, sd in todo]
        for fut in as_completed(futures):
            cell = fut.result()
            finish(cell)
            given.add((cell.scenario, cell.seed))
    except BaseException:
        for fut in futures:
            if fut.done() and not fut.cancelled() and fut.exception() is None:
                cell = fut.result()
                if (cell.scenario, cell.seed) not in given:
                    finish(cell)
        stop_workers(pool)
        raise
    pool.shutdown(wait=True)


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
        raise InvalidValue(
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
        raise MissingDependency(
            "dask needs Dask's distributed scheduler: pip install 'qiskit-astar[cluster]'."
        ) from None
    if not isinstance(address, str) or not address:
        raise InvalidValue(f"dask must be a scheduler address or 'local', got {address!r}.")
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
            raise InvalidValue(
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
