"""Common tests generated from the declarations (scikit-learn's ``check_param_validation``).

Nothing here lists a parameter, a bad value or a context: every declared parameter of every
owner (configs, plugins' included, ``plan()``, ``BackendConfig``, the studies) and every
command-line option is fed the invalid values its declaration implies and every context its
scope excludes, and each must be refused naming it; a parameter that applies and whose effect
is on the result must change what the result records, or be refused. A parameter, an option
or a plugin field declared later is covered the day it is declared.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from shapely.geometry import box

import qiskit_astar.cli.options as cli_options
from qiskit_astar import BackendConfig, Environment, GraphConfig, build_graph, get_backend, plan
from qiskit_astar.backends.ibm import ibm_runner
from qiskit_astar.cli import main
from qiskit_astar.exceptions import InputError, InvalidType, InvalidValue, NoPathError
from qiskit_astar.experiments import ReproductionSettings, check_scen, reproduce
from qiskit_astar.heuristics import AffineHeuristic, EuclideanHeuristic
from qiskit_astar.io import save_geojson
from qiskit_astar.models import CQRWConfig, QAOAConfig
from qiskit_astar.params import BACKEND_KINDS, Context, Param, Scope, check_fields, declared, owners
from qiskit_astar.planner import _BUILTIN, PLANNERS, QuantumPlanner
from qiskit_astar.scenarios import generate_scenario
from qiskit_astar.search import astar

PLUGINS = Path(__file__).resolve().parent / "plugins"


_BEFORE = (dict(PLANNERS._planners), PLANNERS._loaded)  # the registry as the other modules see it


def _restore() -> None:
    PLANNERS._planners, PLANNERS._loaded = dict(_BEFORE[0]), _BEFORE[1]
    sys.path.remove(str(PLUGINS))


def _with_plugins() -> None:
    """Two plugin planners in the registry: ``coin`` and ``collide`` (settings named like ours)."""
    sys.path.insert(0, str(PLUGINS))
    import qiskit_astar_coin
    import qiskit_astar_collide

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        PLANNERS.reload()
        PLANNERS.register(
            dataclasses.replace(qiskit_astar_coin.planner(), origin="qiskit-astar-coin"), replace=True
        )
        PLANNERS.register(qiskit_astar_collide.planner(), replace=True)


_with_plugins()  # while the cases are generated: the plugins' fields get them too


@pytest.fixture(autouse=True, scope="module")
def _plugins() -> Iterator[None]:
    _with_plugins()
    yield
    _restore()


ENV = Environment(bounds=(0, 0, 8, 8), obstacles=[box(3, 0, 4, 5)], start=(1, 1), goal=(7, 1), name="wall")
GRAPH = build_graph(ENV)
MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"

NAMED = {"exact": "exact", "aer": "aer", "aer-shots": "aer-shots", "fake": "fake:FakeManilaV2", "ibm": "ibm"}
"""A backend name of each kind a name can be (the object kinds are tested through get_backend)."""

TIMING = ("seconds", "transpile_seconds", "run_seconds", "qpu_seconds", "graph_seconds")


def _without_timings(d: Any) -> Any:
    if isinstance(d, dict):
        return {k: _without_timings(v) for k, v in d.items() if k not in TIMING}
    if isinstance(d, list):
        return [_without_timings(v) for v in d]
    return d


def _planner_for(scope: Scope, default: str = "euclidean") -> str:
    """A built-in planner with the property ``scope`` asks for (its declaration says which)."""
    if scope.planner is None:
        return default
    return next(name for name, spec in _BUILTIN.items() if scope.planner in spec.properties)


def _backend_for(scope: Scope) -> str | None:
    if scope.backends is None:
        return None
    return next((NAMED[k] for k in NAMED if k in scope.backends), None)


def _violations(scope: Scope) -> list[dict[str, Any]]:
    """One context per requirement of ``scope``, breaking that requirement only."""
    out: list[dict[str, Any]] = []
    if scope.planner is not None:
        out.append({"planner": "euclidean"})
    if scope.backends is not None:
        outside = [NAMED[k] for k in NAMED if k not in scope.backends]
        if outside:
            out.append({"backend": outside[0]})
    if scope.schedules is not None:
        out.append({"schedule": next(s for s in ("eager", "lazy", "frontier") if s not in scope.schedules)})
    if scope.graphs is not None:
        out.append({"graph": next(g for g in ("knn", "grid8", "vertices") if g not in scope.graphs)})
    if scope.needs:
        out.append({"needs": False})
    for other in scope.excludes:
        out.append({"excludes": other})
    return out


# ---------------------------------------------------------------------- the Python API's owners
def _valid(p: Param, tmp: Path) -> Any:
    """A valid value of ``p`` other than its default where one can be derived."""
    if p.kind == "path":
        return str(tmp / "out")
    if p.kind == "object":
        return OBJECT_SAMPLES.get(p.name, "exact")
    other = p.other_value()
    if other is not None:
        return other
    if p.kind == "text":
        return p.choices[0] if p.choices else "zero"
    if p.kind == "seq":
        return p.default
    if p.kind == "point":
        return (1.0, 1.0)
    return p.default


OBJECT_SAMPLES = {"backend": "exact", "config": {"alpha": 0.5}, "grid": (("alpha", (0.1, 0.2)),)}
"""Valid values of the parameters that are objects (the other kinds derive theirs)."""


class Harness:
    """How to call an owner with some of its parameters, in a context: returns a record of
    what the call produced (what its result records), for the changed-value test."""

    def __init__(self, call: Callable[[dict[str, Any], dict[str, Any], Path], Any]) -> None:
        self.call = call


def _plan(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    planner = ctx.get("planner", "euclidean")
    args: dict[str, Any] = {"graph": GRAPH}
    if ctx.get("schedule"):
        args["schedule"] = ctx["schedule"]
    if PLANNERS[planner].quantum and "backend" not in kw:
        args["backend"] = "aer-shots"
    if PLANNERS[planner].quantum and "cache_dir" not in kw:
        args["cache_dir"] = str(tmp / "cache")
    return _without_timings(plan(ENV, planner=planner, **{**args, **kw}).to_dict())


def _config(cls: type) -> Callable[[dict[str, Any], dict[str, Any], Path], Any]:
    planner = next(n for n, p in PLANNERS.items() if isinstance(p, QuantumPlanner) and p.config is cls)

    def call(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
        r = plan(ENV, planner=planner, graph=GRAPH, config=kw, backend="exact", cache_dir=str(tmp / "c"))
        return _without_timings(r.to_dict())

    return call


def _graph_config(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    config = GraphConfig(**({"kind": ctx["graph"]} if "graph" in ctx and "kind" not in kw else {}), **kw)
    try:
        return _without_timings(plan(ENV, graph=config).to_dict())
    except NoPathError as exc:  # a result too: the graph has no path
        return f"no path: {exc}"


def _backend_config(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    kw = {"name": ctx.get("backend") or "aer", **kw}
    config = BackendConfig(**kw)
    spec = PLANNERS[ctx.get("planner") or "cqrw"]  # what plan() checks the settings against
    check_fields(
        config, Context(backend=config.parsed.kind, planners={spec.name: spec.properties}), write=False
    )
    model = PLANNERS["cqrw"].model(GRAPH, PLANNERS["cqrw"].make_config())
    if config.parsed.kind == "ibm":  # no account here: the IBM runner over a fake device
        skip = ("name", "cache_dir", "disk_cache", "checkpoint_dir")
        settings = {k: v for k, v in kw.items() if k not in skip}
        settings.setdefault("shots", 1024)
        with ibm_runner(device=_fake(), **settings) as runner:
            return runner.describe()
    with get_backend(config, reference=model) as runner:
        return runner.describe()


def _fake() -> Any:
    from qiskit_ibm_runtime.fake_provider import FakeManilaV2

    return FakeManilaV2()


def _reproduction(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    planner = ctx.get("planner") or ("qaoa" if kw.get("grid") else "euclidean")
    base: dict[str, Any] = {"scenarios": ("20-17",), "seeds": (0,)}
    if "planners" not in kw:
        base["planners"] = (planner,)
    if ctx.get("schedule"):
        base["schedule"] = ctx["schedule"]
    if ctx.get("backend") and "backend" not in kw:
        base["backend"] = ctx["backend"]
    s = ReproductionSettings(**{**base, **kw})
    return (s.cells(), s.labels(), s.produced_by(*s.cells()[0]))


def _reproduce(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("zero",))
    if ctx.get("needs", True) and ("resume" in kw or "overwrite" in kw) and "out" not in kw:
        kw = {**kw, "out": str(tmp / "run")}
    return [c.planners["zero"].length for c in reproduce(settings, **kw)]


def _check_scen(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    arena = MOVINGAI / "arena.map"
    args: dict[str, Any] = {"limit": 3}
    if ctx.get("planner") and "planner" not in kw:
        args["planner"] = ctx["planner"]
        args["backend"] = "aer" if PLANNERS[ctx["planner"]].quantum and "backend" not in kw else None
    if ctx.get("needs", True) and ("resume" in kw or "overwrite" in kw) and "out" not in kw:
        args["out"] = str(tmp / "rows.jsonl")
    report = check_scen(arena, f"{arena}.scen", **{**args, **kw})
    return _without_timings(report.to_dict())


def _scenario(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    return (
        generate_scenario(**kw).fingerprint()
        if "name" in kw
        else generate_scenario("30-35", **kw).fingerprint()
    )


def _astar(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    r = astar(GRAPH, EuclideanHeuristic(GRAPH), schedule="frontier", **kw)
    return (r.path, r.stats.heuristic_batches, r.stats.heuristic_evaluations)


def _affine(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    return AffineHeuristic(GRAPH, **{"weight": 1.0, **kw}).evaluate(np.arange(GRAPH.num_nodes)).tolist()


def _runner(kw: dict[str, Any], ctx: dict[str, Any], tmp: Path) -> Any:
    from qiskit import QuantumCircuit
    from qiskit.circuit import Parameter

    from qiskit_astar.backends import Runner

    qc = QuantumCircuit(2)
    qc.ry(Parameter("a"), 0)
    qc.cx(0, 1)
    with get_backend("aer-shots", shots=64, seed=1) as parts:
        runner = Runner(parts.executor, parts.compiler, shots=64, **{"seed": 7, **kw})
        return runner.probabilities(qc, np.array([[0.7]])).values.tolist(), runner.frontier_rows


HARNESS: dict[str, Callable[[dict[str, Any], dict[str, Any], Path], Any]] = {
    "Runner": _runner,
    "plan()": _plan,
    "BackendConfig": _backend_config,
    "GraphConfig": _graph_config,
    "ReproductionSettings": _reproduction,
    "reproduce()": _reproduce,
    "check_scen()": _check_scen,
    "generate_scenario()": _scenario,
    "astar()": _astar,
    "AffineHeuristic": _affine,
}


def _all_owners() -> dict[str, tuple[Param, ...]]:
    for cls in (QAOAConfig, CQRWConfig, GraphConfig, BackendConfig, ReproductionSettings):
        declared(cls)
    for spec in PLANNERS.values():
        if isinstance(spec, QuantumPlanner):
            declared(spec.config)
            HARNESS.setdefault(spec.config.__name__, _config(spec.config))
    return owners()


OWNERS = _all_owners()
CASES = [(owner, p) for owner, params in sorted(OWNERS.items()) for p in params]


def test_every_owner_has_a_harness():
    assert set(OWNERS) <= set(HARNESS), f"declare how to call {sorted(set(OWNERS) - set(HARNESS))} here"


def _id(x: Any) -> str:
    if isinstance(x, Param):
        return x.name
    if isinstance(x, cli_options.Option):
        return x.flags[0]
    return repr(x)[:40]


def _refused(exc: BaseException, p: Param) -> bool:
    return isinstance(exc, InvalidType | InvalidValue) and (p.label in str(exc) or p.name in str(exc))


INVALID = [(o, p, v) for o, p in CASES if p.kind != "object" for v in p.invalid_values()]


@pytest.mark.parametrize(("owner", "param", "value"), INVALID, ids=_id)
def test_an_invalid_value_is_refused_naming_the_parameter(owner, param, value, tmp_path):
    ctx = {"planner": _planner_for(param.applies), "backend": _backend_for(param.applies)}
    if param.applies.schedules:
        ctx["schedule"] = sorted(param.applies.schedules)[0]
    with pytest.raises((InvalidType, InvalidValue)) as err:
        HARNESS[owner]({param.name: value}, ctx, tmp_path)
    assert param.label in str(err.value) or f"{owner} {param.name}" in str(err.value), str(err.value)


VIOLATIONS = [(o, p, v) for o, p in CASES for v in _violations(p.applies)]


@pytest.mark.parametrize(("owner", "param", "context"), VIOLATIONS, ids=_id)
def test_a_parameter_where_it_does_not_apply_is_refused_naming_it(owner, param, context, tmp_path):
    ctx = {"planner": _planner_for(param.applies), "backend": _backend_for(param.applies), **context}
    if param.applies.schedules and "schedule" not in context:
        ctx["schedule"] = sorted(param.applies.schedules)[0]
    if context.get("backend") == "ibm" and owner != "BackendConfig":
        pytest.skip("an IBM backend needs an account to be made")
    kw = {param.name: _valid(param, tmp_path)}
    if "excludes" in context:  # the other one given too, at a value of its own declaration
        other = next(p for o, p in CASES if o == owner and p.name == context["excludes"])
        kw[other.name] = _valid(other, tmp_path)
    with pytest.raises(InvalidValue, match="applies") as err:
        HARNESS[owner](kw, ctx, tmp_path)
    assert param.label in str(err.value) or param.name in str(err.value), str(err.value)


CHANGED = [
    (o, p) for o, p in CASES if p.effect == "result" and (p.kind == "object" or p.other_value() is not None)
]


@pytest.mark.parametrize(("owner", "param"), CHANGED, ids=_id)
def test_a_changed_value_changes_what_the_result_records_or_is_refused(owner, param, tmp_path):
    ctx = {"planner": _planner_for(param.applies), "backend": _backend_for(param.applies)}
    if param.applies.schedules:
        ctx["schedule"] = sorted(param.applies.schedules)[0]
    if param.kind == "object" and param.name not in OBJECT_SAMPLES:
        pytest.skip("an object parameter without a sample")
    if param.applies.planner == "cached":  # what it changes is whether a warm cache is read
        HARNESS[owner]({}, ctx, tmp_path)
    base = HARNESS[owner]({}, ctx, tmp_path)
    try:
        changed = HARNESS[owner]({param.name: _valid(param, tmp_path)}, ctx, tmp_path)
    except InputError as exc:  # refused, naming it: the other way to hold the rule
        assert param.name in str(exc) or param.label in str(exc)
        return
    assert changed != base, f"{owner} {param.name}={_valid(param, tmp_path)!r} changed nothing it records"


def test_the_generated_cases_cover_every_declaration():
    """Counts, for the record: how many cases the declarations generate."""
    assert len(OWNERS) >= 9 and len(CASES) >= 60
    assert len(INVALID) >= 300 and len(VIOLATIONS) >= 30 and len(CHANGED) >= 30


def test_every_real_parameter_declares_a_finite_range():
    for owner, p in CASES:
        if p.kind == "real":
            assert p.high is not None and p.high < 1e300, f"{owner}.{p.name}"
            assert p.low is not None, f"{owner}.{p.name}"


# ---------------------------------------------------------------------- the command line
def _geojson(tmp: Path) -> str:
    path = tmp / "wall.geojson"
    if not path.exists():
        save_geojson(ENV, path)
    return str(path)


def _planner_flag(command: str) -> str:
    return "--planners" if command == "reproduce" else "--planner"


def _argv(
    command: str, option: cli_options.Option, tmp: Path, violate: dict[str, Any] | None = None
) -> list[str]:
    """The command line of ``command`` in a context where ``option`` applies (or, with
    ``violate``, where one of its requirements is broken)."""
    violate = violate or {}
    scope = option.param.applies
    argv = [command]
    if command == "scen":
        argv += [str(MOVINGAI / "arena.map"), str(MOVINGAI / "arena.map.scen")]
    planner = violate.get("planner") or option.planner or _planner_for(scope, "")
    if planner and command in ("plan", "reproduce", "scen") and option.dest not in ("planner", "planners"):
        argv += [_planner_flag(command), planner]
    backend = violate.get("backend") or _backend_for(scope)
    if violate.get("needs") is False and "backend" in scope.needs:
        backend = None  # the backend is what is missing
    if backend and option.dest != "backend":
        argv += ["--backend", backend]
    elif option.dest != "backend" and command == "circuits" and scope.needs == ("backend", "all_fakes"):
        argv += ["--backend", "fake:FakeFez"] if violate.get("needs", True) else []
    if (violate.get("schedule") or scope.schedules) and option.param.name != "schedule":
        argv += ["--schedule", violate.get("schedule") or sorted(scope.schedules)[0]]  # type: ignore[arg-type]
    if (violate.get("graph") or scope.graphs) and option.dest != "graph":
        argv += ["--graph", violate.get("graph") or sorted(scope.graphs)[0]]  # type: ignore[arg-type]
    if "source" in violate:
        argv += ["--env", _geojson(tmp)]
    if (
        scope.needs
        and violate.get("needs", True)
        and not (command == "circuits" and "backend" in scope.needs)
    ):
        need = scope.needs[0]
        argv += {
            "out": ["--out", str(tmp / ("rows.jsonl" if command == "scen" else "run"))],
            "plot": ["--plot", str(tmp / "p.png")],
            "run_dir": ["--run-dir", str(tmp / "jobs")],
            "resume": ["--run-dir", str(tmp / "jobs"), "--resume"],
            "backend": ["--backend", "fake:FakeManilaV2"],
        }[need]
    if "excludes" in violate:
        other = next(
            o for o in cli_options.commands()[command].options if o.param.name == violate["excludes"]
        )
        argv += [other.flag] + ([] if other.param.kind == "flag" else [_text(other.param, tmp)])
    return argv


def _text(p: Param, tmp: Path) -> str:
    """A valid command-line value of ``p``."""
    if p.name == "backend":
        return "fake:FakeManilaV2"
    if p.kind == "path":
        return str(tmp / ("x.png" if p.pattern else "out"))
    if p.kind == "point":
        return "1,1"
    if p.kind == "seq":
        return ",".join(str(getattr(v, "value", v)) for v in p.default)
    if p.name == "grid":
        return "alpha=0.1,0.2"
    value = _valid(p, tmp)
    return str(getattr(value, "value", value))


def _invalid_texts(p: Param) -> list[str]:
    """Command-line values the declaration of ``p`` refuses."""
    if p.kind == "flag":
        return []
    out = [""]
    if p.kind in ("int", "real"):
        out += ["x", "nan", "1e308"] + (["2.5"] if p.kind == "int" else ["inf", "-inf", "1e-320"])
        for edge, side, opened in ((p.low, -1, p.low_open), (p.high, 1, p.high_open)):
            if edge is not None:
                if p.kind == "int":
                    out.append(str(int(edge) + side * (0 if opened else 1)))
                else:
                    out.append(repr(float(edge) if opened else math.nextafter(edge, side * math.inf)))
    elif p.kind in ("choice", "seq"):
        out += ["no-such-choice", " , "]
    elif p.kind == "point":
        out += ["1", "x,y", "nan,0", "1,2,3"]
    elif p.name == "grid":
        out += ["alpha", "alpha=", "colour=1", "alpha=x"]
    elif p.pattern:
        out += ["not a name!"]
    return out


def _cli_options() -> list[tuple[str, cli_options.Option]]:
    out = []
    for command in cli_options.commands().values():
        options = [o for o in command.options if o.const is None and not o.positional]
        if command.planner_settings:
            options += [users[0] for users in cli_options.planner_options().values()]
        out += [(command.name, o) for o in options]
    return out


CLI = _cli_options()
CLI_INVALID = [(c, o, t) for c, o in CLI for t in _invalid_texts(o.param)]


def _one_line_refusal(capsys, argv: list[str], flag: str) -> str:
    code = main(argv)
    out, err = capsys.readouterr()
    err = "".join(
        line for line in err.splitlines(keepends=True) if not line.startswith("qiskit-astar: warning:")
    )
    assert code == 2, (argv, code, out[-300:], err[-600:])
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert flag in err, (argv, err)
    return err


@pytest.mark.parametrize(("command", "option", "text"), CLI_INVALID, ids=_id)
def test_an_invalid_option_value_exits_2_naming_the_flag(capsys, tmp_path, command, option, text):
    argv = _argv(command, option, tmp_path)
    flag = option.flags[0]
    _one_line_refusal(capsys, [*argv, flag, text], flag)


CLI_VIOLATIONS = [
    (c, o, v)
    for c, o in CLI
    for v in (_violations(o.param.applies) + ([{"source": "env"}] if o.param.applies.sources else []))
    if not (c == "circuits" and "planner" in v)  # circuits takes quantum planners only
    and not (c in ("circuits", "scen") and v.get("backend") == "ibm")  # no ibm options offered there
    and not (  # an option that excludes another the command does not offer: nothing to violate
        "excludes" in v and all(x.param.name != v["excludes"] for x in cli_options.commands()[c].options)
    )
]


@pytest.mark.parametrize(("command", "option", "violate"), CLI_VIOLATIONS, ids=_id)
def test_an_option_where_it_does_not_apply_exits_2_naming_the_flag(
    capsys, tmp_path, command, option, violate
):
    if option.planner and "planner" in violate:  # a planner's setting: offered to another planner
        violate = {"planner": "euclidean"}
    argv = _argv(command, option, tmp_path, violate)
    flag = option.flags[0]
    value = [] if option.param.kind == "flag" else [_text(option.param, tmp_path)]
    if option.planner and option.param.kind == "flag":
        value = []
    err = _one_line_refusal(capsys, [*argv, flag, *value], flag)
    assert "applies" in err


_restore()  # the cases are made: the registry as it was, for the other modules


def test_the_generated_cli_cases(capsys):
    """Counts, for the record."""
    assert len(CLI) >= 60 and len(CLI_INVALID) >= 250 and len(CLI_VIOLATIONS) >= 40


BACKEND_KIND_NAMES = set(BACKEND_KINDS)


def test_the_backend_kinds_of_the_scopes_are_known():
    for _, p in CASES:
        assert (p.applies.backends or set()) <= BACKEND_KIND_NAMES


def test_declarations_are_frozen_and_named():
    for owner, p in CASES:
        assert dataclasses.is_dataclass(p) and p.owner == owner and p.name.isidentifier(), (owner, p.name)


@pytest.mark.parametrize("command", sorted(cli_options.commands()))
def test_every_command_s_help_lists_every_option_with_where_it_applies(capsys, command):
    assert main([command, "--help"]) == 0
    out = capsys.readouterr().out
    options = cli_options.commands()[command].options
    for option in options:
        assert (
            (option.metavar or option.param.name.upper()) if option.positional else option.flags[0]
        ) in out
        where = option.param.applies.describe()
        assert not where or f"[{where}" in " ".join(out.split()), (option.flags, where)
