"""Every option of ``qiskit-astar``, as the declared parameter it sets, per command.

The parser (:mod:`.parser`), the checks after parsing, the refusals of options that do not
apply, the docs' option tables and the common tests all read :func:`commands`. An option is
an existing declaration (a config field, an argument of :func:`~qiskit_astar.plan`, a
:class:`~qiskit_astar.BackendConfig` field) or a command-line-only one declared here; the
quantum planners' settings (plugins' included) are added from the registry.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..backends.config import BACKEND_PARAMS
from ..backends.names import BACKEND_NAMES, CIRCUIT_KINDS
from ..experiments.conformance import SCEN_PARAMS
from ..experiments.reproduction import REPRODUCE_PARAMS, ReproductionSettings
from ..graph import GraphConfig
from ..params import Param, Scope, declared, owners
from ..planner import PLAN_PARAMS, PLANNERS
from ..scenarios import SCENARIO_PARAMS, SCENARIOS

__all__ = ["Command", "Option", "commands", "planner_options", "reference"]


@dataclass(frozen=True, kw_only=True)
class Option:
    """One command-line option: the parameter it sets and how it is written."""

    param: Param
    """Its declaration: type, range or choices, default, help, where it applies."""
    flags: tuple[str, ...] = ()
    """The flags (default: the parameter's)."""
    dest: str = ""
    """The name it is stored under (default: the parameter's)."""
    const: Any = None
    """For a flag that stores one value of another option (``--eager`` is ``--schedule eager``)."""
    positional: bool = False
    """A positional argument."""
    exclusive: str = ""
    """Options of one exclusive group share this name."""
    repeat: bool = False
    """Given several times (``--grid``), each kept."""
    metavar: str = ""
    """How ``--help`` writes its value."""
    group: str = ""
    """The ``--help`` section."""
    planner: str = ""
    """For a planner's setting: the planner (its declaration is that planner's own)."""

    def __post_init__(self) -> None:
        if not self.flags:
            object.__setattr__(self, "flags", (self.param.flag,))
        if not self.dest:
            object.__setattr__(self, "dest", self.param.name)

    @property
    def flag(self) -> str:
        """How messages name it (a positional argument by its name)."""
        return self.param.name.upper() if self.positional else self.flags[0]


@dataclass(frozen=True, kw_only=True)
class Command:
    """A subcommand: its help and its options, in ``--help`` order."""

    name: str
    help: str
    options: tuple[Option, ...]
    planner_settings: bool = False
    """Whether the quantum planners' settings are offered (plan, circuits, reproduce)."""
    backend_default: str | None = "aer"
    """The backend used when none is given (None: none, e.g. circuits' logical counts)."""


def _by_name(params: tuple[Param, ...]) -> dict[str, Param]:
    return {p.name: p for p in params}


_PLAN = _by_name(PLAN_PARAMS)
_BACKEND = _by_name(BACKEND_PARAMS)
_GRAPH = _by_name(declared(GraphConfig))
_REPRO = _by_name(declared(ReproductionSettings))
_REPRODUCE = _by_name(REPRODUCE_PARAMS)
_SCEN = _by_name(SCEN_PARAMS)
_SCENARIO = _by_name(SCENARIO_PARAMS)
_QUANTUM = Scope(planner="quantum")


def _cli(name: str, kind: str, help: str, **declaration: Any) -> Param:
    """A command-line-only parameter (its owner: the command line)."""
    return Param(name=name, kind=kind, help=help, owner="qiskit-astar", **declaration)


def _quantum(param: Param) -> Param:
    """``param`` where the command line offers it beside planners: it needs a quantum one."""
    return dataclasses.replace(param, applies=param.applies.also(planner="quantum"))


_FIGURE = {"pattern": r"(?i).+\.(png|pdf|svg)", "pattern_help": "a file name ending in .png, .pdf or .svg"}
"""What a figure's file name must end with: the formats matplotlib writes here."""

_JSON = Option(param=_cli("json", "flag", "print JSON", default=False, effect="output"))

_BACKEND_NAME = _cli(
    "backend",
    "text",
    f"{BACKEND_NAMES}",
    default="aer",
    applies=_QUANTUM,
    pattern=r"[a-z][a-z-]*(:[\w.-]+)?",
    pattern_help=f"a backend name ({BACKEND_NAMES})",
)


def _backend_options(
    *, default: str | None, ibm: bool, shots: bool = True, group: str = "backend"
) -> tuple[Option, ...]:
    names = ["shots"] if shots else []
    names += ["optimization_level"]
    names += ["resilience_level", "twirling", "dd", "session"] if ibm else []
    names += ["noise_scale", "mitigation"]
    backend = dataclasses.replace(_BACKEND_NAME, default=default, help=f"{BACKEND_NAMES} (default {default})")
    out = [Option(param=backend, group=group)]
    out += [Option(param=_quantum(_BACKEND[n]), group=group) for n in names]
    cache = (
        "cache folder of QAOA parameters and transpiled templates (default $QISKIT_ASTAR_CACHE_DIR "
        "or the user cache)"
    )
    out.append(Option(param=dataclasses.replace(_PLAN["cache_dir"], help=cache), group=group))
    if ibm:
        yes = _cli(
            "yes",
            "flag",
            "ibm: submit without asking",
            default=False,
            applies=Scope(planner="quantum", backends={"ibm"}, label="IBM Quantum"),
            effect="run",
        )
        out.append(Option(param=yes, group=group))
    return tuple(out)


def _schedule_options(group: str = "schedule: when A* asks for heuristic values") -> tuple[Option, ...]:
    schedule = dataclasses.replace(
        _PLAN["schedule"],
        help="lazy: one batch per expansion (Algorithm 1); eager: every reachable node in one batch; "
        "frontier: missing values plus the next best open nodes' neighbours (default: eager for "
        "classical planners, frontier for quantum ones)",
    )
    return (
        Option(param=schedule, exclusive="schedule", group=group),
        Option(param=schedule, flags=("--eager",), const="eager", exclusive="schedule", group=group),
        Option(param=schedule, flags=("--lazy",), const="lazy", exclusive="schedule", group=group),
        Option(param=_PLAN["batch_rows"], group=group),
    )


PLANNER_GROUP = "quantum planner settings (default: the preset's)"
"""The ``--help`` heading of the preset and every planner's settings."""


def _preset() -> Option:
    presets = tuple(sorted({name for spec in PLANNERS.values() for name in spec.presets}))
    param = dataclasses.replace(
        _PLAN["preset"],
        kind="choice",
        choices=presets,
        help="settings of the quantum planners (hardware: small ISA circuits for current devices)",
    )
    return Option(param=param, group=PLANNER_GROUP)


def _source_options(source: str) -> tuple[Option, ...]:
    """Where ``plan``'s environment comes from, and its start and goal."""
    return (
        Option(
            param=dataclasses.replace(_SCENARIO["name"], name="scenario", flag="--scenario"),
            exclusive="source",
            group=source,
        ),
        Option(
            param=_cli("env", "path", "a GeoJSON environment", optional=True),
            exclusive="source",
            metavar="FILE.geojson",
            group=source,
        ),
        Option(
            param=_cli("map", "path", "a Moving AI map", optional=True),
            exclusive="source",
            metavar="FILE.map",
            group=source,
        ),
        Option(
            param=dataclasses.replace(
                _SCENARIO["seed"],
                applies=Scope(sources={"scenario"}),
                help="the scenario's seed (default 0)",
            ),
            group=source,
        ),
        Option(
            param=_cli("start", "point", "start point (default: the environment's)", optional=True),
            metavar="X,Y",
            group=source,
        ),
        Option(
            param=_cli("goal", "point", "goal point (default: the environment's)", optional=True),
            metavar="X,Y",
            group=source,
        ),
        Option(
            param=_cli(
                "save_env", "path", "write the environment as GeoJSON", optional=True, effect="output"
            ),
            metavar="FILE.geojson",
            group=source,
        ),
    )


def _run_options() -> tuple[Option, ...]:
    """``plan``'s dry run, run folder and cache switches."""
    return (
        Option(
            param=_cli(
                "dry_run",
                "flag",
                "print the job plan (jobs, rows, shots, estimated QPU or local time) and stop",
                default=False,
                applies=Scope(planner="quantum", backends=CIRCUIT_KINDS, label="circuit backends"),
                effect="run",
            ),
            group="backend",
        ),
        Option(
            param=_cli(
                "run_dir",
                "path",
                "write each finished job's results here",
                optional=True,
                applies=_QUANTUM,
                effect="output",
            ),
            metavar="DIR",
            group="runs and caches",
        ),
        Option(
            param=_cli(
                "resume",
                "flag",
                "continue the run in --run-dir",
                default=False,
                applies=Scope(needs=("run_dir",)),
                effect="output",
            ),
            group="runs and caches",
        ),
        Option(
            param=dataclasses.replace(
                _BACKEND["resubmit_failed"],
                applies=_BACKEND["resubmit_failed"].applies.also(needs=("resume",)),
            ),
            group="runs and caches",
        ),
        Option(
            param=_cli(
                "no_cache",
                "flag",
                "do not read or write cached QAOA parameters",
                default=False,
                applies=Scope(planner="cached"),
            ),
            group="runs and caches",
        ),
    )


def _plan() -> Command:
    source = "environment (default: --scenario 30-35)"
    return Command(
        name="plan",
        help="plan a path and report it next to the optima",
        planner_settings=True,
        options=(
            *_source_options(source),
            Option(param=_GRAPH["kind"], dest="graph", flags=("--graph",), group="graph"),
            Option(param=_GRAPH["k"], group="graph"),
            Option(param=_GRAPH["resolution"], group="graph"),
            Option(
                param=_cli(
                    "planner",
                    "seq",
                    "a planner, or several separated by commas",
                    item=Param(name="planner", kind="choice", choices=tuple(PLANNERS)),
                    distinct=True,
                    default=("euclidean",),
                ),
                group="planners",
            ),
            Option(param=_PLAN["bound"], metavar="W", group="planners"),
            *_schedule_options(),
            _preset(),
            *_backend_options(default="aer", ibm=True),
            *_run_options(),
            _JSON,
            Option(
                param=_cli(
                    "plot", "path", "write a figure of the paths", optional=True, effect="output", **_FIGURE
                ),
                metavar="FILE.png",
                group="output",
            ),
            Option(
                param=_cli(
                    "show_graph",
                    "flag",
                    "draw the graph's edges in --plot",
                    default=False,
                    applies=Scope(needs=("plot",)),
                    effect="output",
                ),
                group="output",
            ),
        ),
    )


def _device_options() -> tuple[Option, ...]:
    """``circuits``' choice of devices whose Targets it reports ISA counts for."""
    device = Scope(needs=("backend", "all_fakes"))
    return (
        Option(
            param=dataclasses.replace(
                _BACKEND_NAME,
                default=None,
                optional=True,
                applies=Scope(),
                help=f"{BACKEND_NAMES}: ISA counts for its Target",
            ),
            group="backend",
        ),
        Option(
            param=dataclasses.replace(
                _BACKEND["optimization_level"],
                applies=_BACKEND["optimization_level"].applies.also(needs=device.needs),
            ),
            group="backend",
        ),
        Option(param=dataclasses.replace(_BACKEND["cache_dir"], applies=device), group="backend"),
        Option(
            param=_cli(
                "all_fakes",
                "flag",
                "report for a set of current fake devices (Heron and Eagle)",
                default=False,
                applies=Scope(excludes=("backend",)),
            ),
            group="backend",
        ),
    )


def _circuits() -> Command:
    quantum = [n for n, spec in PLANNERS.items() if spec.quantum]
    return Command(
        name="circuits",
        help="resource counts of a planner's template (logical and ISA)",
        planner_settings=True,
        backend_default=None,
        options=(
            Option(
                param=_cli("planner", "choice", "a quantum planner", choices=tuple(quantum), default="qaoa")
            ),
            Option(
                param=dataclasses.replace(
                    _SCENARIO["name"],
                    name="scenario",
                    flag="--scenario",
                    help="scenario whose graph sizes it (default 30-35)",
                )
            ),
            _preset(),
            *_device_options(),
            _JSON,
            Option(
                param=_cli(
                    "draw",
                    "path",
                    "draw the logical template (matplotlib)",
                    optional=True,
                    effect="output",
                    **_FIGURE,
                ),
                metavar="FILE.png",
            ),
        ),
    )


def _reproduce() -> Command:
    studies = "studies: controls, a grid over settings, a Dask cluster"
    return Command(
        name="reproduce",
        help="the paper's experiment: six scenarios x planners x seeds",
        planner_settings=True,
        options=(
            Option(
                param=_cli("seeds", "int", "seeds per scenario (default 1)", low=1, high=10_000, default=1)
            ),
            Option(
                param=dataclasses.replace(
                    _REPRO["scenarios"],
                    default=tuple(SCENARIOS),
                    help="comma-separated scenario names (default all six)",
                )
            ),
            Option(
                param=dataclasses.replace(
                    _REPRO["planners"],
                    item=Param(name="planner", kind="choice", choices=tuple(PLANNERS)),
                    help="comma-separated planners (default influence,euclidean,qaoa,cqrw)",
                )
            ),
            _preset(),
            *_schedule_options(),
            *_backend_options(default="aer", ibm=True),
            Option(param=_REPRODUCE["jobs"]),
            Option(param=_REPRODUCE["out"], metavar="DIR"),
            Option(param=_REPRODUCE["resume"]),
            Option(param=_REPRODUCE["overwrite"]),
            Option(param=dataclasses.replace(_JSON.param, help="print the summary rows as JSON")),
            Option(param=_REPRO["controls"], group=studies),
            Option(
                param=_cli(
                    "grid",
                    "text",
                    "run every combination of these settings (alpha, p, qubits, "
                    "steps, synthesis, shots, noise (a fake device's noise scale), mitigation, ...) "
                    "as extra rows; repeatable",
                    default=None,
                    optional=True,
                    applies=_QUANTUM,
                ),
                repeat=True,
                metavar="KEY=V1,V2",
                group=studies,
            ),
            Option(param=_REPRODUCE["dask"], metavar="ADDRESS", group=studies),
        ),
    )


def _scen() -> Command:
    return Command(
        name="scen",
        help="check our optimal lengths against a Moving AI .scen file",
        backend_default="exact",
        options=(
            Option(param=_cli("map", "path", "the Moving AI map"), positional=True, metavar="FILE.map"),
            Option(param=_cli("scen", "path", "its .scen problems"), positional=True, metavar="FILE.scen"),
            Option(param=_SCEN["graph"]),
            Option(param=_SCEN["limit"]),
            Option(param=dataclasses.replace(_SCEN["planner"], kind="choice", choices=tuple(PLANNERS))),
            *_schedule_options(),
            *_backend_options(default="exact", ibm=False),
            Option(param=_SCEN["jobs"]),
            Option(param=_SCEN["out"], metavar="FILE.jsonl"),
            Option(param=_SCEN["resume"]),
            Option(param=_SCEN["overwrite"]),
            _JSON,
        ),
    )


def _listing(name: str, help: str) -> Command:
    return Command(name=name, help=help, options=(_JSON,), backend_default=None)


def commands() -> dict[str, Command]:
    """Every subcommand and its options, made from the declarations and the planners installed
    now (the quantum planners' settings are added per planner by :func:`planner_options`).
    """
    return {
        c.name: c
        for c in (
            _plan(),
            _circuits(),
            _reproduce(),
            _listing("backends", "list the backends usable here and why others are not"),
            _listing("planners", "list the planners installed here (built-in and plugins)"),
            _scen(),
        )
    }


_WARNED: set[tuple[str, str]] = set()


def planner_options() -> dict[str, tuple[Option, ...]]:
    """The quantum planners' settings as options, by flag: ``--FIELD`` for each field declared
    for the command line, one flag for the planners that share a setting of one type (``--alpha``).

    A plugin's setting whose flag another option has (``--seed``, ``--k``), or that a planner of
    ours declares with another type, is offered as ``--PLANNER-FIELD`` instead, with a warning
    naming it, so that no plugin can break the command line.
    """
    taken = {f for c in commands().values() for o in c.options for f in o.flags} | {"--help", "--version"}
    by_flag: dict[str, list[Option]] = {}
    ours: dict[str, Param] = {}
    plugins = []
    for name, spec in PLANNERS.items():
        if not spec.quantum:
            continue
        for p in spec.options:
            if not p.cli:
                continue
            if spec.origin == "qiskit-astar":
                ours.setdefault(p.flag, p)
                by_flag.setdefault(p.flag, []).append(Option(param=p, planner=name, group="planner"))
            else:
                plugins.append((name, p))
    for name, p in plugins:
        flag = p.flag
        clash = flag in taken or (flag in ours and not _same_kind(ours[flag], p))
        if clash:
            flag = f"--{name}-{p.name}".replace("_", "-")
            if (name, p.name) not in _WARNED:
                _WARNED.add((name, p.name))
                warnings.warn(
                    f"qiskit-astar: planner plugin {name!r}: its setting {p.name!r} is offered as {flag} "
                    f"({p.flag} is another option's)",
                    stacklevel=2,
                )
        by_flag.setdefault(flag, []).append(
            Option(
                param=dataclasses.replace(p, flag=flag),
                flags=(flag,),
                dest=flag[2:].replace("-", "_"),
                planner=name,
                group="planner",
            )
        )
    return {flag: tuple(options) for flag, options in by_flag.items()}


def _same_kind(a: Param, b: Param) -> bool:
    return a.kind == b.kind and a.choices == b.choices


def source_of(values: Mapping[str, Any]) -> str:
    """Where ``plan``'s environment comes from (:data:`~qiskit_astar.params.SOURCES`)."""
    return next((s for s in ("env", "map") if values.get(s) is not None), "scenario")


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _row(flag: str, p: Param) -> str:
    default = p.default
    if isinstance(default, tuple):
        default = ",".join(str(getattr(v, "value", v)) for v in default)
    shown = "" if default in (None, False) else f"`{getattr(default, 'value', default)}`"
    rule = p.rule() if p.kind != "flag" else "flag"
    where = p.applies.describe() or "everywhere"
    return f"| `{flag}` | {_cell(rule)} | {shown} | {_cell(where)} | {p.effect} | {_cell(p.help)} |"


def reference() -> str:
    """Every command's options and every declared parameter of the Python API, as Markdown
    tables generated from the declarations (the docs' parameter reference).
    """
    head = "| option | value | default | applies to | changes | what |\n|---|---|---|---|---|---|"
    out = ["## Command line", ""]
    for command in commands().values():
        out += [f"### `qiskit-astar {command.name}`", "", command.help + ".", "", head]
        for o in command.options:
            if o.const is None:
                out.append(
                    _row(o.flags[0] if not o.positional else o.metavar or o.param.name.upper(), o.param)
                )
        if command.planner_settings:
            for flag, users in planner_options().items():
                for u in users:
                    out.append(_row(flag, dataclasses.replace(u.param, help=f"{u.planner}: {u.param.help}")))
        out.append("")
    out += ["## Python API", ""]
    for owner, params in sorted(owners().items()):
        out += [f"### `{owner}`", "", head.replace("option", "parameter")]
        out += [_row(p.name, p) for p in params]
        out.append("")
    return "\n".join(out)
