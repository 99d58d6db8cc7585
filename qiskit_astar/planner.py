"""``plan``: one call from an environment to a :class:`PlanResult`, and the ONE
registry of planners that the CLI, the job plan, the reproduction and the reports read.

Each :class:`Planner` declares its heuristic, its report label, and for the quantum planners
its config class, its model, its CLI options, its presets, what its job plan needs and its
classical controls, so nothing else in the package branches on a planner's name. Planners
from other packages join the registry through the ``qiskit_astar.planners`` entry-point group
(each entry point names a :class:`Planner`, or a function returning one): they appear in
``plan``, the CLI, the reproduction, the job plan and ``qiskit-astar planners``.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import inspect
import re
import sys
import time
import traceback
import warnings
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any, Generic, TypeVar, cast

from shapely.geometry import box
from tqdm import tqdm

from . import backends
from .backends.config import BackendConfig
from .backends.names import parse_backend
from .environment import Environment
from .exceptions import HeuristicError, InputError, InvalidType, InvalidValue, NoPathError, PluginError
from .graph import Graph, GraphConfig, GraphKind, build_graph
from .heuristics import (
    AffineHeuristic,
    CQRWHeuristic,
    CQRWStats,
    EuclideanHeuristic,
    Heuristic,
    HeuristicStats,
    InfluenceHeuristic,
    OctileHeuristic,
    ParameterCache,
    QAOAHeuristic,
    QuantumHeuristic,
    ZeroHeuristic,
    bounded,
    find_parameters,
)
from .heuristics.qaoa_parameters import DEFAULT_MAXITER
from .models import CQRWConfig, CQRWModel, QAOAConfig, QAOAModel
from .models.model import Model, ModelError, check_model
from .models.qaoa import OptimizeOn
from .params import (
    Context,
    Param,
    ParamError,
    Scope,
    check_fields,
    declared,
    fields_dict,
    given_arguments,
    refuse_inapplicable,
    register_owner,
)
from .result import PlanResult, References
from .search import DEFAULT_BATCH_ROWS, Schedule, astar, load_compiled

if TYPE_CHECKING:
    from .backends import JobPlan, Runner

__all__ = [
    "PAPER_PLANNERS",
    "PLANNERS",
    "PLUGIN_GROUP",
    "REFERENCE_PLANNER",
    "PLAN_PARAMS",
    "Control",
    "Planner",
    "QuantumPlanner",
    "admissible_planner",
    "find_control",
    "get_planner",
    "label_of",
    "plan",
    "weighted_control",
]

PLUGIN_GROUP = "qiskit_astar.planners"
"""The entry-point group through which other packages add planners."""

_NAME = r"[A-Za-z][A-Za-z0-9_.-]*"
"""What a planner or control name may be: it sits in ``--planner a,b`` lists, grid labels
(``qaoa[alpha=0.1]``) and file names."""


def _check_name(name: Any, what: str) -> None:
    if not isinstance(name, str):
        raise InvalidType(f"{what} must be a str, got {type(name).__name__} {name!r}.")
    if re.fullmatch(_NAME, name) is None:
        raise InvalidValue(
            f"{what} must be a letter then letters, digits, '_', '-' or '.', got {name!r} (it is "
            "written in --planner lists, grid labels and file names)."
        )


def _plugin_packages(planner: Planner) -> frozenset[str]:
    """The top-level packages a plugin planner's code lives in (never ours)."""
    parts = [
        planner.build,
        planner.heuristic,
        getattr(planner, "config", None),
        getattr(planner, "model", None),
    ]
    found = {getattr(p, "__module__", None) or "" for p in parts}
    return frozenset(m.split(".")[0] for m in found if m) - {"qiskit_astar", "builtins"}


def _raised_in(exc: BaseException, packages: frozenset[str]) -> bool:
    for frame, _ in traceback.walk_tb(exc.__traceback__):
        if str(frame.f_globals.get("__name__", "")).split(".")[0] in packages:
            return True
    return False


@contextlib.contextmanager
def blame(planner: Planner | None) -> Iterator[None]:
    """Report what a plugin planner's own code raises as :class:`PluginError`, naming the plugin
    and its distribution: its failure is not our internal error, and not the user's input.

    A declared check refusing the user's value, no path, or an interruption pass as they are;
    so does anything that did not pass through the plugin's code. Our own planners pass
    everything through.
    """
    if planner is None or planner.origin == "qiskit-astar":
        yield
        return
    try:
        yield
    except (NoPathError, KeyboardInterrupt, ParamError, PluginError):
        raise
    except (Exception, SystemExit) as exc:
        if isinstance(exc, HeuristicError) or _raised_in(exc, _plugin_packages(planner)):
            raise PluginError(
                f"planner plugin {planner.name!r} (from {planner.origin}) failed: "
                f"{type(exc).__name__}: {str(exc) or 'no message'}"
            ) from exc
        raise


Build = Callable[..., Heuristic]


@dataclass(frozen=True, kw_only=True)
class Control:
    """A classical control of a quantum planner: a row run beside it on the same graph
    (``reproduce --controls``), to tell guidance from the heuristic's mere shape.

    Either ``settings`` (a variant of the planner itself, e.g. its cost layer off) or
    ``closed_form`` (a closed-form heuristic made from the planner's run on the same graph).
    """

    name: str
    """The row's name in cells and reports (unique in the registry)."""
    label: str
    """The row's label in reports."""
    settings: Mapping[str, Any] = field(default_factory=dict)
    """Config settings over the planner's (a quantum control)."""
    closed_form: Callable[[Graph, PlanResult], tuple[Heuristic, float | None]] | None = None
    """``closed_form(graph, run)``: the heuristic and its constant, from the planner's ``run``."""
    constant: str = ""
    """What the closed form's constant is, for reports (``w``, ``mean p_goal``)."""


def weighted_control(name: str, of: str) -> Control:
    """The generic control of any quantum planner: weighted A*, ``h = w d(n, g)`` with ``w``
    the planner's mean ``h / d`` over the nodes its run evaluated (the same average strength).
    """

    def build(graph: Graph, run: PlanResult) -> tuple[Heuristic, float | None]:
        w = run.mean_h_over_d
        if w is None:
            raise InvalidValue(f"the {name} control needs the mean h/d of a run that evaluated nodes.")
        return AffineHeuristic(graph, weight=w, name=name), w

    return Control(
        name=name, label=f"control: weighted A* (w = {of}'s mean h/d)", closed_form=build, constant="w"
    )


@dataclass(frozen=True, kw_only=True)
class Planner:
    """A classical planner: a closed-form heuristic built from the graph alone."""

    name: str
    """The name ``plan(planner=...)`` and ``--planner`` take."""
    summary: str
    """One line for listings."""
    heuristic: type
    """The heuristic's class (its ``default_schedule`` is the planner's)."""
    build: Build
    """``build(graph)``: the heuristic."""
    label: str = ""
    """The planner's name in reports ("": its name)."""
    origin: str = "qiskit-astar"
    """The distribution that provides it (a plugin's own)."""
    options: tuple[Param, ...] = ()
    """Its settings, declared (its config's fields; none for a closed form)."""
    presets: Mapping[str, Mapping[str, Any]] = field(default_factory=lambda: {"default": {}})
    """Named settings (a closed form has only its one)."""
    controls: tuple[Control, ...] = ()
    """Classical controls run beside it (``reproduce --controls``)."""

    seeded: bool = False
    """Whether its build draws random numbers of its own (``plan(seed=...)`` applies)."""

    def __post_init__(self) -> None:
        _check_name(self.name, "Planner.name")
        for control in self.controls:
            if not isinstance(control, Control):
                raise InvalidType(
                    f"planner {self.name!r}: controls must be Control objects, got {control!r}."
                )
            _check_name(control.name, f"planner {self.name!r}: Control.name")
        if not self.label:
            object.__setattr__(self, "label", self.name)

    @property
    def properties(self) -> frozenset[str]:
        """What scopes may ask of it: ``quantum``, ``seeded``."""
        props = (
            ("quantum", self.quantum),
            ("seeded", self.seeded),
            ("cached", getattr(self, "cached", False)),
            ("estimates", getattr(self, "estimates", False)),
        )
        return frozenset(n for n, v in props if v)

    @property
    def default_schedule(self) -> str:
        """When A* asks this planner's heuristic for values unless told otherwise."""
        return str(getattr(self.heuristic, "default_schedule", "eager"))

    @property
    def quantum(self) -> bool:
        """Whether the planner runs circuits on a backend."""
        return False

    @property
    def stats_type(self) -> type:
        """The class of the statistics its heuristic reports (``PlanResult.stats``)."""
        return getattr(self.heuristic, "stats_type", HeuristicStats)

    def make_config(self, preset: str = "default", **settings: Any) -> Any:
        """None: a closed form takes no settings.

        Raises:
            ValueError: settings were given.

        """
        if settings:
            raise InvalidValue(f"planner {self.name!r} takes no settings, got {', '.join(settings)}.")
        return None


ConfigT = TypeVar("ConfigT")
ModelT = TypeVar("ModelT", bound=Model)


def _check_signature(planner: str, what: str, func: Any, *args: Any, **kwargs: Any) -> None:
    """Refuse ``func`` unless it can be called with ``args`` and ``kwargs`` (by name)."""
    try:
        signature = inspect.signature(func)
    except (TypeError, ValueError):  # a builtin without a signature: it is called as it is
        return
    try:
        signature.bind(*args, **kwargs)
    except TypeError as exc:
        shown = ", ".join([*args, *(f"{k}=..." for k in kwargs)])
        raise InvalidType(f"planner {planner!r}: {what} must take ({shown}): {exc}.") from None


@dataclass(frozen=True, kw_only=True)
class QuantumPlanner(Planner, Generic[ConfigT, ModelT]):
    """A quantum planner: a config, a model that maps nodes to parameter rows of a template
    (:class:`~qiskit_astar.models.Model`), and a heuristic that runs the rows on a backend.

    What is declared is checked where it is declared: the builders' signatures when the
    planner is made, and a model built on a small probe environment when a plugin registers
    (its template, ``rows``, the column order of a template of several parameters, and the
    exact reference unless ``exact=False``); every model built for a plan is checked again.
    """

    build: Callable[..., Heuristic]
    """``build(model, backend, *, seed, cache)``: the heuristic, from the model, the
    :class:`~qiskit_astar.backends.Runner`, the plan's seed (an ``int``) and the
    :class:`~qiskit_astar.heuristics.ParameterCache` (None: caching off). It may run set-up
    jobs on the backend (QAOA's parameter optimisation) before returning the heuristic."""
    config: type[ConfigT]
    """The frozen config dataclass (its fields with ``metadata["cli"]`` become CLI options)."""
    model: Callable[[Graph, ConfigT], ModelT]
    """``model(graph, config)``: the planner's :class:`~qiskit_astar.models.Model` (with the
    numpy reference of :class:`~qiskit_astar.models.ExactModel` unless ``exact=False``)."""
    exact: bool = True
    """Whether its model has the numpy reference the ``exact`` backend runs (and the device
    error is measured against)."""
    setup: Callable[[Any], tuple[int, str]] = lambda config: (0, "")
    """``setup(config)``: the jobs the build step may submit before the heuristic's first (at
    most), and what they are for."""
    seeded: bool = True
    """Whether its build draws random numbers (QAOA's optimiser start): ``plan(seed=...)``."""
    cached: bool = True
    """Whether its build reads and writes the parameter cache it is given (QAOA's optimum):
    ``plan(use_cache=...)``."""
    estimates: bool = True
    """Whether its heuristic asks the backend for expectation values (where an IBM Estimator's
    ``resilience_level`` acts); False: probabilities only, so that setting is refused."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (isinstance(self.config, type) and dataclasses.is_dataclass(self.config)):
            raise InvalidType(f"planner {self.name!r}: config must be a dataclass, got {self.config!r}.")
        _check_signature(self.name, "build", self.build, "model", "backend", seed=0, cache=None)
        _check_signature(self.name, "model", self.model, "graph", "config")
        _check_signature(self.name, "setup", self.setup, "config")
        if not self.options:  # the config's declared fields
            object.__setattr__(self, "options", declared(self.config))
        if not self.controls:  # the generic one
            object.__setattr__(self, "controls", (weighted_control(f"{self.name}-weighted", self.label),))

    @property
    def quantum(self) -> bool:
        """Whether the planner runs circuits on a backend."""
        return True

    def make_config(self, preset: str = "default", **settings: Any) -> Any:
        """The config of ``preset`` with ``settings`` on top.

        Raises:
            ValueError: the preset is unknown, or a setting is not one of this planner's.

        """
        if not isinstance(preset, str) or preset not in self.presets:
            raise InvalidValue(
                f"preset must be one of {', '.join(self.presets)} for {self.name}, got {preset!r}."
            )
        known = {f.name for f in dataclasses.fields(cast(Any, self.config))}
        unknown = sorted(set(settings) - known)
        if unknown:
            raise InvalidValue(
                f"{', '.join(unknown)} {'is' if len(unknown) == 1 else 'are'} no setting of {self.name}; "
                f"its settings are {', '.join(sorted(known))}."
            )
        given = {**self.presets[preset], **settings}
        missing = [p.name for p in self.options if p.required and p.name not in given]
        if missing:
            raise InvalidValue(
                f"{self.name} needs {', '.join(missing)} ({self.config.__name__} has no default for "
                f"{'it' if len(missing) == 1 else 'them'}); give {'it' if len(missing) == 1 else 'them'}."
            )
        declared_ = {p.name: p for p in self.options}
        checked = {k: declared_[k].check(v) if k in declared_ else v for k, v in given.items()}
        try:
            config = self.config(**checked)
        except (ValueError, TypeError) as exc:  # the config's own checks refused a setting
            if isinstance(exc, InputError):
                raise
            raise InvalidValue(f"{self.name}: {exc}") from exc
        except Exception as exc:
            with blame(self):
                raise exc from None
        self.check_config(config)
        return config

    def check_config(self, config: Any) -> None:
        """Refuse ``config`` (this planner's config object) unless every declared field of it
        holds a value its declaration takes: a plugin's config gets the checks of ours.

        Raises:
            InvalidType: it is not an instance of :attr:`config`, or a field has the wrong type.
            InvalidValue: a field is out of its declared range or choices.

        """
        if not isinstance(config, self.config):
            raise InvalidType(
                f"the config of {self.name} must be a {self.config.__name__}, got {type(config).__name__}."
            )
        check_fields(config, write=False)

    def checked_model(self, graph: Graph, config: Any) -> Any:
        """``model(graph, config)``, refused unless it keeps the model contract.

        Raises:
            PluginError: naming this planner and what its model lacks.

        """
        with blame(self):
            model = self.model(graph, config)
        try:
            check_model(model, exact=self.exact)
        except ModelError as exc:
            raise PluginError(f"planner plugin {self.name!r} (from {self.origin}): {exc}") from None
        return model

    def probe(self) -> None:
        """Build a model on a small environment with obstacles and check it: what registration
        can check of a plugin before any plan.

        Raises:
            PluginError: the model breaks its contract, or building it failed (naming this planner).

        """
        try:
            config = self.make_config("default")
        except InputError:  # it needs settings only a user gives: checked at its first plan
            return
        env = Environment(bounds=(0, 0, 6, 6), obstacles=(box(2.5, 1, 3.5, 5),), start=(1, 3), goal=(5, 3))
        self.checked_model(build_graph(env), config)

    def job_plan(
        self,
        graph: Graph,
        config: Any,
        backend: Runner,
        *,
        schedule: str = "eager",
        batch_rows: int | None = None,
    ) -> JobPlan:
        """What a plan with this planner will submit to ``backend`` (a device), before it runs.

        ``eager`` submits every reachable node: its rows and jobs are exact. For ``lazy`` and
        ``frontier`` the search decides, so the plan runs the same search on the exact model
        first (numpy, no circuits) and reports its batches and rows: exact when the device's
        values order the nodes as the ideal ones do. The upper bound is every reachable node.
        """
        model = self.checked_model(graph, config)
        reachable = max(len(graph.reachable) - 1, 0)
        mode = Schedule.parse(schedule, "schedule")
        if mode is Schedule.EAGER or not self.exact:  # without a reference: the upper bound
            rows = reachable
            jobs: int = -(-rows // backend.max_rows) if backend.max_rows else 1
        else:
            h = self.build(model, backends.ExactBackend(model), seed=0, cache=None)
            rows = backend.frontier_rows if batch_rows is None else batch_rows
            dry = astar(graph, h, schedule=mode, batch_rows=rows)
            if isinstance(h, QuantumHeuristic):  # the goal is evaluated, never sent
                jobs, rows = h.submitted
            else:
                jobs, rows = dry.stats.heuristic_batches, dry.stats.heuristic_evaluations
        return backends.job_plan(
            model.template,
            backend,
            rows=rows,
            max_rows=reachable,
            heuristic_jobs=jobs,
            schedule=mode.value,
            setup_jobs=self.setup(config)[0],
            setup=self.setup(config)[1],
        )


def _qaoa_setup(config: QAOAConfig) -> tuple[int, str]:
    if config.optimize_on is OptimizeOn.BACKEND:
        return DEFAULT_MAXITER, "COBYLA on the start node through the backend (at most)"
    return 0, ""


def _build_qaoa(model: QAOAModel, backend: Runner, *, seed: int, cache: ParameterCache | None) -> Heuristic:
    parameters, status = find_parameters(model, backend, seed=seed, cache=cache)
    return QAOAHeuristic(model, backend, parameters, provenance=status)


def _build_cqrw(model: CQRWModel, backend: Runner, *, seed: int, cache: ParameterCache | None) -> Heuristic:
    return CQRWHeuristic(model, backend)


def _cqrw_flat(graph: Graph, run: PlanResult) -> tuple[Heuristic, float | None]:
    """CQRW-A* with every node's ``p_goal`` replaced by its mean over the run's nodes."""
    stats = run.stats
    if not isinstance(stats, CQRWStats):
        raise InvalidType(f"the cqrw-flat control needs a CQRW-A* run, got {type(stats).__name__}.")
    alpha, p_goal = stats.cqrw["alpha"], stats.mean_p_goal
    offset = alpha / p_goal if p_goal is not None else 0.0
    return AffineHeuristic(graph, weight=1 - alpha, offset=offset, name="cqrw-flat"), p_goal


_BUILTIN: dict[str, Planner] = {
    p.name: p
    for p in (
        Planner(name="zero", summary="h = 0: Dijkstra", heuristic=ZeroHeuristic, build=ZeroHeuristic),
        Planner(
            name="euclidean",
            summary="straight-line distance (eq 11): optimal",
            heuristic=EuclideanHeuristic,
            build=EuclideanHeuristic,
            label="A* euclidean (optimal)",
        ),
        Planner(
            name="octile",
            summary="octile distance, grid8 only: optimal",
            heuristic=OctileHeuristic,
            build=OctileHeuristic,
        ),
        Planner(
            name="influence",
            summary="the paper's Classical-A* (eq 12-13): not admissible",
            heuristic=InfluenceHeuristic,
            build=InfluenceHeuristic,
            label="Classical-A* (influence)",
        ),
        QuantumPlanner(
            name="qaoa",
            summary="QAOA-A* (eq 25): 8-qubit QAOA state per node",
            heuristic=QAOAHeuristic,
            build=_build_qaoa,
            config=QAOAConfig,
            model=QAOAModel,
            # p = 1 and the flag synthesis of eq 15: 162 two-qubit gates on FakeFez (30-35, m = 5)
            # against 608 for the gray synthesis; estimated success 0.53 (qiskit-astar circuits).
            presets={"default": {}, "hardware": {"p": 1, "synthesis": "flag"}},
            setup=_qaoa_setup,
            label="QAOA-A*",
            controls=(
                weighted_control("weighted", "QAOA-A*"),
                Control(
                    name="qaoa-gamma0",
                    label="control: QAOA-A* with gamma = 0",
                    settings={"cost_layer": False},
                ),
            ),
        ),
        QuantumPlanner(
            name="cqrw",
            summary="CQRW-A* (Alg. 2): Trotterised walk on the 2^q-node local subgraph",
            heuristic=CQRWHeuristic,
            build=_build_cqrw,
            config=CQRWConfig,
            model=CQRWModel,
            # Four local nodes, one Lie-Trotter step: 7 two-qubit gates on FakeFez, estimated
            # success about 0.97, at a Trotter error (max TVD) of 0.014 on 30-35 seed 0.
            # Ladders beat PauliProductRotationGate there (7 against 8); ppr wins for the default.
            presets={
                "default": {},
                "hardware": {"qubits": 2, "steps": 1, "formula": "lie", "rotations": "ladder"},
            },
            label="CQRW-A*",
            seeded=False,  # the walk draws no random numbers (a sampling backend has its own seed)
            cached=False,  # and optimises nothing
            estimates=False,  # its heuristic reads probabilities only
            controls=(
                Control(
                    name="cqrw-flat",
                    label="control: CQRW-A* with mean p_goal",
                    closed_form=_cqrw_flat,
                    constant="mean p_goal",
                ),
            ),
        ),
    )
}


def _check_free(planner: Planner, planners: Mapping[str, Planner]) -> None:
    """Refuse ``planner`` if its name or a control's name is another planner's or control's."""
    taken = {n for n, p in planners.items() if n != planner.name}
    taken |= {c.name for p in planners.values() if p.name != planner.name for c in p.controls}
    for name in (planner.name, *(c.name for c in planner.controls)):
        if name in taken:
            raise InvalidValue(f"the planner or control name {name!r} is taken; choose another.")


def _definition(planner: Planner) -> tuple[str, ...]:
    """What a planner is made of, by name: equal for the same code run twice (a notebook cell
    re-run makes new classes of the same names).
    """
    parts = [
        planner.heuristic,
        planner.build,
        getattr(planner, "config", None),
        getattr(planner, "model", None),
    ]
    names = [f"{getattr(x, '__module__', '')}.{getattr(x, '__qualname__', repr(x))}" for x in parts]
    return (type(planner).__name__, planner.name, planner.origin, *names)


class _Registry(Mapping[str, Planner]):
    """The planners by name: the built-ins, then the plugins of :data:`PLUGIN_GROUP`, loaded
    on first use. A plugin that fails to load gives one warning naming it and its error, and
    the rest keeps working.
    """

    def __init__(self, builtins: dict[str, Planner]) -> None:
        self._planners = dict(builtins)
        self._builtins = dict(builtins)
        self._loaded = False

    def _load(self) -> dict[str, Planner]:
        if not self._loaded:
            self._loaded = True
            for ep in entry_points(group=PLUGIN_GROUP):
                try:
                    found = ep.load()
                    planner = found if isinstance(found, Planner) else found()
                    if not isinstance(planner, Planner):
                        raise InvalidType(f"it gives a {type(planner).__name__}, not a qiskit_astar Planner")
                    origin = ep.dist.name if ep.dist is not None else ep.value
                    planner = dataclasses.replace(planner, origin=origin)
                    if planner.name in self._planners:
                        raise InvalidValue(f"the planner name {planner.name!r} is taken")
                    _check_free(planner, self._planners)
                    if isinstance(planner, QuantumPlanner):
                        planner.probe()
                except (Exception, SystemExit) as exc:  # a broken plugin must not break the package
                    what = f"it exited with status {exc.code}" if isinstance(exc, SystemExit) else str(exc)
                    warnings.warn(
                        f"qiskit-astar: planner plugin {ep.name!r} ({ep.value}) was not loaded: "
                        f"{type(exc).__name__}: {what}",
                        stacklevel=3,
                    )
                    continue
                self._planners[planner.name] = planner
        return self._planners

    def register(self, planner: Planner, *, replace: bool = False) -> None:
        """Add ``planner`` in this process (what an installed plugin's entry point does for every
        process): for a notebook or a script. Registering the same planner again (a notebook
        cell run twice) replaces it with the newer definition; another planner of a taken name
        is refused unless ``replace=True``. Built-in planners are never replaced. Worker
        processes (``jobs > 1``, Dask) started afresh do not see it; install the plugin for them.

        A quantum planner's model is built on a probe environment and checked first
        (:meth:`QuantumPlanner.probe`).

        Raises:
            InvalidType: it is not a :class:`Planner`.
            InvalidValue: its name, or one of its controls' names, is taken.
            PluginError: its model breaks the model contract (naming what it lacks).

        """
        if not isinstance(planner, Planner):
            raise InvalidType(f"register() takes a Planner or QuantumPlanner, got {type(planner).__name__}.")
        if planner.origin == "qiskit-astar" and planner.name not in self._builtins:  # a notebook's own
            origin = ", ".join(sorted(_plugin_packages(planner))) or "__main__"
            planner = dataclasses.replace(planner, origin=f"module {origin}")
        planners = self._load()
        old = planners.get(planner.name)
        if old is not None:
            if planner.name in self._builtins:
                raise InvalidValue(f"{planner.name!r} is a built-in planner; choose another name.")
            if not (replace or _definition(old) == _definition(planner)):
                raise InvalidValue(
                    f"the planner name {planner.name!r} is taken (by {old.origin}); choose another, "
                    "or pass replace=True."
                )
        _check_free(planner, planners)
        if isinstance(planner, QuantumPlanner) and planner.name not in self._builtins:
            planner.probe()
        planners[planner.name] = planner

    def reload(self) -> None:
        """Forget the plugins and registered planners and look for the plugins again (after
        installing one in this process).
        """
        self._planners, self._loaded = dict(self._builtins), False

    def __getitem__(self, name: str) -> Planner:
        return self._load()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._load())

    def __len__(self) -> int:
        return len(self._load())


PLANNERS: _Registry = _Registry(_BUILTIN)
"""Every planner by name: the built-ins and the installed plugins."""

REFERENCE_PLANNER = "euclidean"
"""The admissible planner the reports measure expansions against (its path is the optimum)."""

PAPER_PLANNERS = ("influence", "euclidean", "qaoa", "cqrw")
"""The planners of the reproduction: the paper's three, and A* with the admissible Euclidean
heuristic, which gives the optimum on the same graph."""


def admissible_planner(kind: GraphKind | str) -> str:
    """The closed-form planner whose paths are optimal on graphs of ``kind`` (the Moving AI
    check's default): octile on ``grid8``, euclidean elsewhere.
    """
    return "octile" if GraphKind.parse(kind, "graph") is GraphKind.GRID8 else "euclidean"


def get_planner(name: str, what: str = "planner") -> Planner:
    """The planner called ``name``; the error names ``what`` asked for it and lists the known names."""
    if not isinstance(name, str):
        raise InvalidType(f"{what} must be a planner's name, got {type(name).__name__} {name!r}.")
    if name not in PLANNERS:
        raise InvalidValue(f"{what}: unknown planner {name!r}; choose one of {', '.join(PLANNERS)}.")
    return PLANNERS[name]


def find_control(name: str) -> tuple[Planner, Control] | None:
    """The planner that declares the control ``name``, and the control; None if none does."""
    for planner in PLANNERS.values():
        for control in planner.controls:
            if control.name == name:
                return planner, control
    return None


def label_of(row: str) -> str:
    """A report row's label: ``qaoa[alpha=0.05]`` -> ``QAOA-A* [alpha=0.05]``; a control's
    name -> its label; anything else as it is.
    """
    base, sep, rest = row.partition("[")
    if base in PLANNERS:
        text = PLANNERS[base].label
    else:
        found = find_control(base)
        text = found[1].label if found is not None else base
    return text + (f" [{rest}" if sep else "")


def _backend_context(
    backend: Any, model: Any, cache_dir: str | None
) -> contextlib.AbstractContextManager[Runner]:
    """The runner to use: a given runner stays open (its creator closes it); one made here from
    a name, a config or a Qiskit object is closed here (an IBM Batch it opened must not stay
    open; the Qiskit object itself is the caller's and is never closed).
    """
    if isinstance(backend, backends.Runner):
        return contextlib.nullcontext(backend)
    if backends.is_backend_object(backend):
        return backends.get_backend(backend, cache_dir=cache_dir)
    if isinstance(backend, str):
        runs_circuits = parse_backend(backend, "plan() backend").kind != "exact"
        backend = BackendConfig(name=backend, cache_dir=cache_dir if runs_circuits else None)
    if not isinstance(backend, BackendConfig):
        raise InvalidType(
            "plan() backend must be a name, a BackendConfig, a Runner, a BackendV2, a BaseSamplerV2 "
            f"or a BaseEstimatorV2, got {type(backend).__name__}."
        )
    return backends.get_backend(backend, reference=model)


_QUANTUM = Scope(planner="quantum")

PLAN_PARAMS = register_owner(
    "plan()",
    (
        Param(
            name="preset",
            kind="text",
            default="default",
            applies=_QUANTUM,
            help="named settings of a quantum planner (hardware: small circuits for current devices)",
        ),
        Param(name="config", kind="object", applies=_QUANTUM, help="a quantum planner's settings"),
        Param(name="backend", kind="object", applies=_QUANTUM, help="where a quantum planner's circuits run"),
        Param(
            name="bound",
            kind="real",
            low=1,
            high=1e12,
            optional=True,
            help="clip the heuristic to W * d(n, g): a path within W times the optimum",
        ),
        Param(
            name="schedule",
            kind="choice",
            enum=Schedule,
            optional=True,
            help="when A* asks for heuristic values: lazy, eager or frontier",
        ),
        Param(
            name="batch_rows",
            kind="int",
            low=1,
            high=1_000_000,
            optional=True,
            applies=Scope(schedules={"frontier"}),
            help="the most nodes in one frontier batch",
        ),
        Param(
            name="seed",
            kind="int",
            low=0,
            high=2**32 - 1,
            optional=True,
            applies=Scope(planner="seeded"),
            help="seed of the planner's own random numbers (QAOA's optimiser start; default 0)",
        ),
        Param(
            name="cache_dir",
            effect="output",
            kind="path",
            optional=True,
            applies=_QUANTUM,
            help="cache folder of QAOA parameters and transpiled templates",
        ),
        Param(
            name="progress",
            kind="flag",
            default=False,
            effect="run",
            applies=_QUANTUM,
            help="a progress bar of the rows evaluated on stderr",
        ),
        Param(
            applies=Scope(planner="cached"),
            name="use_cache",
            kind="flag",
            default=True,
            help="read and write the QAOA parameter cache",
        ),
    ),
)
"""The declared parameters of :func:`plan` (its other arguments are objects: the environment,
the planner, a graph, references)."""

_PLAN = {p.name: p for p in PLAN_PARAMS}


def plan(
    env: Environment,
    *,
    planner: str | Heuristic = "euclidean",
    graph: Graph | GraphConfig | None = None,
    config: Any = None,
    preset: str = "default",
    backend: Any = None,
    bound: float | None = None,
    schedule: str | None = None,
    batch_rows: int | None = None,
    refs: References | None = None,
    seed: int | None = None,
    cache_dir: str | None = None,
    use_cache: bool = True,
    progress: bool = False,
) -> PlanResult:
    """Plan a path from ``env.start`` to ``env.goal`` with A* and the named heuristic.

    Every argument is checked against its declaration (:data:`PLAN_PARAMS`), and one that does
    not apply to the planner (a backend for a closed-form heuristic, ``batch_rows`` off the
    frontier schedule, ``seed`` for a planner that draws no random numbers) is refused.

    Args:
        env: the environment.
        planner: one of :data:`PLANNERS`, or a heuristic object built for ``graph`` (a
            :class:`~qiskit_astar.graph.Graph`, then required), e.g. a control of
            :class:`~qiskit_astar.heuristics.AffineHeuristic`.
        graph: a prebuilt graph of ``env`` (to compare planners on one graph) or the settings
            to build one; default ``GraphConfig()`` (knn, k = 8, resolution 1).
        config: a quantum planner's settings: its config object (``QAOAConfig``,
            ``CQRWConfig``), or a mapping of settings put over ``preset``; None: the preset.
        preset: named settings of a quantum planner (``default``, ``hardware``).
        backend: where a quantum planner's circuits run (None: ``aer``): a name or a
            :class:`BackendConfig` (made and closed here), a
            :class:`~qiskit_astar.backends.Runner` (left open for its creator), or a Qiskit
            object: any ``BackendV2`` (ISA circuits for its Target), a ``BaseSamplerV2`` or a
            ``BaseEstimatorV2`` you configured (wrapped here; never closed, its options never
            changed).
        bound: if given, clip the heuristic to ``bound * d(n, g)`` (path cost <= bound * optimum).
        schedule: when A* asks for heuristic values: ``lazy`` (one batch per expansion,
            Algorithm 1), ``eager`` (every reachable node in one batch) or ``frontier`` (missing
            values plus the next best open nodes' neighbours, up to ``batch_rows``); None: the
            heuristic's default (eager for the closed-form ones, frontier for the quantum ones).
        batch_rows: the most nodes in one frontier batch; None: the backend's
            ``frontier_rows`` (48 on devices, 256 on simulators), 48 for closed forms.
        refs: precomputed :class:`References` for this graph (computed when None).
        seed: seed of a seeded planner's own random numbers (QAOA's optimiser start); None: 0.
        cache_dir: cache folder (QAOA parameters; transpiled templates of a backend made from
            a name); None: ``$QISKIT_ASTAR_CACHE_DIR`` or the user cache.
        use_cache: read and write the QAOA parameter cache.
        progress: show a progress bar of the rows a quantum planner's heuristic evaluated, on
            stderr, its total every reachable node (tqdm).

    Raises:
        NoPathError: start and goal are not connected.
        InvalidValue: an unknown planner, preset or setting, or one that does not apply.
        PluginError: a plugin planner's code failed (its name in the message).

    Example:
        >>> from qiskit_astar.scenarios import generate_scenario
        >>> r = plan(generate_scenario("20-30", seed=0), planner="euclidean")
        >>> r.length == r.optimal_length, r.exact_length <= r.length
        (True, True)

    """
    if not isinstance(env, Environment):
        raise InvalidType(f"plan() env must be an Environment, got {type(env).__name__}.")
    spec = get_planner(planner, "plan() planner") if isinstance(planner, str) else None  # None: an object
    if spec is None:
        if not callable(getattr(planner, "evaluate", None)):
            raise InvalidType(f"plan() planner must be a str, got {type(planner).__name__}.")
        if getattr(planner, "graph", None) is not graph:
            raise InvalidType(
                f"plan() planner {type(planner).__name__} must be a heuristic built for the Graph "
                "passed as graph=."
            )
    arguments = {
        "preset": preset,
        "config": config,
        "backend": backend,
        "bound": bound,
        "schedule": schedule,
        "batch_rows": batch_rows,
        "seed": seed,
        "cache_dir": cache_dir,
        "use_cache": use_cache,
        "progress": progress,
    }
    checked = given = given_arguments(PLAN_PARAMS, arguments)
    default_schedule = spec.default_schedule if spec is not None else str(planner.default_schedule)  # type: ignore[union-attr]
    mode = Schedule.parse(checked.get("schedule", default_schedule), "plan() schedule")
    name = spec.name if spec is not None else str(getattr(planner, "name", type(planner).__name__))
    whose = "given" if schedule is not None else f"{name}'s default"
    refuse_inapplicable(
        PLAN_PARAMS,
        Context(
            planners={name: spec.properties if spec is not None else frozenset()},
            schedules=frozenset({mode.value}),
            schedule_text=f"{mode.value} ({whose})",
            given=frozenset(given),
        ),
    )
    if isinstance(backend, BackendConfig) and spec is not None:  # its settings that act on this planner
        check_fields(
            backend,
            Context(
                backend=backend.parsed.kind,
                backend_text=f"backend {backend.name!r}",
                planners={name: spec.properties},
            ),
            write=False,
        )
    if isinstance(spec, QuantumPlanner) and preset not in spec.presets:
        raise InvalidValue(
            f"plan() preset must be one of {', '.join(spec.presets)} for {spec.name}, got {preset!r}."
        )
    with blame(spec):
        return _plan(
            env,
            spec,
            planner,
            graph,
            config,
            preset,
            backend,
            checked.get("bound"),
            mode,
            batch_rows,
            refs,
            0 if seed is None else checked["seed"],
            cache_dir,
            use_cache,
            progress,
        )


def _plan(
    env: Environment,
    spec: Planner | None,
    planner: Any,
    graph: Graph | GraphConfig | None,
    config: Any,
    preset: str,
    backend: Any,
    bound: float | None,
    mode: Schedule,
    batch_rows: int | None,
    refs: References | None,
    seed: int,
    cache_dir: str | None,
    use_cache: bool,
    progress: bool,
) -> PlanResult:
    """:func:`plan` once its arguments are checked: resolve the graph and the heuristic, search."""
    setup = load_compiled()  # the process's one-time set-up, reported apart from the plan's time
    t0 = time.perf_counter()
    g = _resolve_graph(env, graph)
    graph_seconds = time.perf_counter() - t0
    _check_references(refs, g)
    if isinstance(spec, QuantumPlanner):
        config = _resolve_config(spec, config, preset)
        if not spec.exact and _runs_no_circuits(backend):
            raise InvalidValue(
                f"planner {spec.name!r} has no exact reference (it is declared with exact=False): "
                "choose a backend that runs circuits."
            )
        model = spec.checked_model(g, config)
        cache = ParameterCache(cache_dir) if use_cache else None
        with _backend_context("aer" if backend is None else backend, model, cache_dir) as be:
            before = be.usage.copy()  # a runner used before reports only this plan's share
            h = _maybe_bounded(spec.build(model, be, seed=seed, cache=cache), bound, g)
            rows = be.frontier_rows if batch_rows is None else batch_rows
            with _watched(h, len(g.reachable) - 1, progress) as shown:
                result = astar(g, shown, schedule=mode, batch_rows=rows)
            stats = h.stats()
            if isinstance(stats, HeuristicStats):  # this plan's share of the runner's totals
                stats = dataclasses.replace(stats, usage=be.usage.since(before))
    else:
        h = _maybe_bounded(planner if spec is None else spec.build(g), bound, g)
        rows = DEFAULT_BATCH_ROWS if batch_rows is None else batch_rows
        result = astar(g, h, schedule=mode, batch_rows=rows)
        stats = h.stats()
    return PlanResult.assemble(
        env,
        g,
        result,
        planner=h.name,
        stats=stats,
        schedule=mode.value,
        batch_rows=rows if mode is Schedule.FRONTIER else None,
        refs=refs,
        started=t0,
        graph_seconds=graph_seconds,
        settings=fields_dict(config) if isinstance(spec, QuantumPlanner) else None,
        seed=seed if spec is not None and spec.seeded else None,
        setup_seconds=setup,
    )


LONG_RUN_SECONDS = 60.0
"""A plan whose remaining rows would take longer than this, at the rate of its batches so far,
says so once (a warning naming the rate and the remedies)."""


_IN_STUDY: contextvars.ContextVar[bool] = contextvars.ContextVar("qiskit_astar_in_study", default=False)


@contextlib.contextmanager
def within_study() -> Iterator[None]:
    """Plans made inside are a study's, which reports its own progress (the cells or problems
    done, the time left): none warns of its own long run.
    """
    token = _IN_STUDY.set(True)
    try:
        yield
    finally:
        _IN_STUDY.reset(token)


class _Watched:
    """A quantum heuristic whose evaluations advance a progress bar (if shown) and are timed:
    after each batch, if the rows that may still come (every reachable node not evaluated yet)
    would take longer than :data:`LONG_RUN_SECONDS` at the rate so far, one warning says so:
    never beside a bar (which shows the time left, and which a warning's line would splice),
    nor within a study (:func:`within_study`).
    """

    def __init__(self, heuristic: Heuristic, total: int, bar: Any) -> None:
        self._heuristic, self._total, self._bar = heuristic, total, bar
        self.name, self.default_schedule = heuristic.name, heuristic.default_schedule
        self._rows, self._seconds, self._warned = 0, 0.0, False

    def __getattr__(self, name: str) -> Any:
        return getattr(self._heuristic, name)

    def evaluate(self, nodes: Any) -> Any:
        t = time.perf_counter()
        values = self._heuristic.evaluate(nodes)
        self._seconds += time.perf_counter() - t
        self._rows += len(nodes)
        if self._bar is not None:
            self._bar.update(len(nodes))
        left = max(self._total - self._rows, 0)
        more = self._seconds / max(self._rows, 1) * left
        if not self._warned and self._bar is None and not _IN_STUDY.get() and more > LONG_RUN_SECONDS:
            self._warned = True
            warnings.warn(
                f"qiskit-astar: {self.name} took {self._seconds:.0f} s for its first {self._rows} rows; "
                f"the {left} rows that may follow would take up to {more:.0f} s more at that rate "
                "(progress=True or a terminal shows a bar; --dry-run estimates a plan before it runs).",
                stacklevel=2,
            )
        return values

    def stats(self) -> HeuristicStats:
        return self._heuristic.stats()


@contextlib.contextmanager
def _watched(h: Heuristic, total: int, show: bool) -> Iterator[Heuristic]:
    if not show:
        yield _Watched(h, total, None)
        return
    with tqdm(total=max(total, 1), desc=h.name, unit="row", file=sys.stderr, leave=False) as bar:
        yield _Watched(h, total, bar)


def _resolve_graph(env: Environment, graph: Graph | GraphConfig | None) -> Graph:
    """The graph to plan on: ``graph`` itself (built for ``env``), or built from its settings."""
    if isinstance(graph, Graph):
        _check_same_environment(graph.env, env)
        return graph
    if graph is None or isinstance(graph, GraphConfig):
        return build_graph(env, graph)
    raise InvalidType(f"plan() graph must be a Graph or GraphConfig, got {type(graph).__name__}.")


def _check_references(refs: References | None, g: Graph) -> None:
    if refs is not None and not isinstance(refs, References):
        raise InvalidType(f"plan() refs must be References, got {type(refs).__name__}.")
    if refs is not None and refs.graph is not None and refs.graph != g.fingerprint:
        raise InvalidValue(
            "plan() refs were computed on another graph (another environment or graph settings): "
            "pass refs=references(graph) of the graph planned on, or leave refs out."
        )


def _resolve_config(spec: QuantumPlanner, config: Any, preset: str) -> Any:
    """A quantum planner's config: the preset with a mapping's settings on top, or the object."""
    if config is None or isinstance(config, Mapping):
        return spec.make_config(preset, **dict(config or {}))
    if not isinstance(config, spec.config):
        raise InvalidType(
            f"plan() config of {spec.name} must be a {spec.config.__name__} or a mapping, "
            f"got {type(config).__name__}."
        )
    spec.check_config(config)
    return config


def _runs_no_circuits(backend: Any) -> bool:
    """Whether ``backend`` (a name, a config or a runner) is the exact model's."""
    if isinstance(backend, backends.Runner):
        return not backend.runs_circuits
    name = backend.name if isinstance(backend, BackendConfig) else backend
    return isinstance(name, str) and parse_backend(name, "plan() backend").kind == "exact"


def _check_same_environment(built_for: Environment, env: Environment) -> None:
    """Refuse a graph built for another environment, naming what differs."""
    if built_for is env or built_for.fingerprint() == env.fingerprint():
        return
    parts = {
        "start": built_for.start != env.start,
        "goal": built_for.goal != env.goal,
        "bounds": built_for.bounds != env.bounds,
        "obstacles": [o.wkb for o in built_for.obstacles] != [o.wkb for o in env.obstacles],
        "lattice origin": built_for.origin != env.origin,
    }
    differ = ", ".join(k for k, v in parts.items() if v) or "geometry"
    raise InvalidValue(
        f"plan() graph was built for another environment (its {differ} differ from env's): build it "
        "from env with build_graph(env), or pass graph=GraphConfig(...)."
    )


def _maybe_bounded(h: Heuristic, bound: float | None, g: Graph) -> Heuristic:
    return h if bound is None else bounded(h, bound, g)
