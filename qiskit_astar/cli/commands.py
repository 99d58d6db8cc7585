"""The subcommands of ``qiskit-astar``: each reads its parsed arguments and returns an exit code."""

from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import backends
from .._io import read_text
from ..backends.available import CURRENT_FAKES
from ..backends.config import BACKEND_PARAMS, BackendConfig
from ..backends.names import parse_backend
from ..environment import Environment
from ..exceptions import InvalidValue
from ..experiments import (
    GRID_START,
    GRID_START_PARAM,
    ReproductionSettings,
    check_scen,
    markdown_report,
    reproduce,
    summarize,
    write_outputs,
)
from ..graph import GraphConfig, build_graph
from ..io import load_geojson, load_movingai_map, save_geojson
from ..planner import PLANNERS, Planner, QuantumPlanner, plan
from ..result import format_table, references
from ..scenarios import generate_scenario
from .options import planner_options
from .parser import Values
from .status import EXIT_MISMATCH

if TYPE_CHECKING:
    from ..backends import JobPlan, LocalTime

__all__ = ["COMMANDS"]


def _dumps(obj: Any, **kwargs: Any) -> str:
    """Strict JSON (no NaN or Infinity)."""
    return json.dumps(obj, allow_nan=False, **kwargs)


def _on_stderr() -> dict[str, Any]:
    """A study's progress bar (on a terminal) and its one-line reports, both on stderr."""
    return {"progress": sys.stderr.isatty(), "report": lambda line: print(line, file=sys.stderr)}


_BACKEND_OPTIONS = (
    "shots",
    "optimization_level",
    "resilience_level",
    "twirling",
    "dd",
    "session",
    "noise_scale",
    "mitigation",
    "resubmit_failed",
)


def _backend_config(args: Values, **extra: Any) -> BackendConfig | None:
    """The backend of the quantum planners, with the options given for it; None when no
    quantum planner was chosen (a closed form runs on no backend). ``--cache-dir`` holds its
    transpiled templates where it runs circuits.
    """
    if not any(p.quantum for p in args.planners):
        return None
    given = {k: args.values[k] for k in _BACKEND_OPTIONS if k in args.given}
    if "cache_dir" in args.given and parse_backend(args.backend).kind != "exact":
        given["cache_dir"] = args.cache_dir
    return BackendConfig(name=args.backend, **given, **extra)


def _environment(args: Values) -> Environment:
    if args.env:
        return load_geojson(args.env, start=args.start, goal=args.goal)
    if args.map:
        return load_movingai_map(args.map, start=args.start, goal=args.goal)
    env = generate_scenario(args.scenario or "30-35", seed=args.seed)
    if args.start or args.goal:
        env = env.replace(start=args.start or env.start, goal=args.goal or env.goal)
    return env


def _number(value: float | None, spec: str) -> str:
    """``value`` formatted, or "unknown" where the Target did not tell."""
    return "unknown" if value is None else format(value, spec)


def _local_time(spec: QuantumPlanner, graph: Any, config: Any, backend_config: Any) -> LocalTime:
    """The measured local time of ``spec``'s jobs on ``backend_config`` (a dry run's)."""
    model = spec.checked_model(graph, config)
    return backends.measured_local_time(model.template, backend_config, reference=model)


def _print_job_plans(
    plans: list[JobPlan], *, repeat: int = 1, timings: list[LocalTime] | None = None
) -> None:
    for k, jp in enumerate(plans):
        times = f"{repeat} plans, each: " if repeat > 1 else ""
        local = ""
        if timings is not None:
            t = timings[k]
            seconds = _local_seconds(jp, t)["estimated_local_seconds"] or 0.0
            local = (
                f"; estimated local time {seconds:.0f} s ({t.per_job * 1e3:.0f} ms a job + "
                f"{t.per_row * 1e3:.1f} ms a row, measured {t.how})"
            )
        print(
            f"job plan on {jp.backend} ({jp.device}): {times}{jp.setup_jobs} set-up jobs "
            f"({jp.setup or 'none'}), {jp.schedule} schedule: {jp.heuristic_jobs} heuristic jobs, "
            f"1 PUB each, {jp.rows} rows (at most {jp.max_rows}) x {jp.shots_per_row} shots"
            + (
                f" x {jp.circuits_per_row} circuits ({jp.mitigation}; {jp.calibration_circuits} "
                f"calibration circuits, {jp.calibration_shots} shots), {jp.total_shots} shots in all"
                if jp.mitigation
                else ""
            )
            + (
                f"; estimated QPU time {_number(jp.estimated_qpu_seconds, '.1f')} s (at most "
                f"{_number(jp.max_qpu_seconds, '.1f')} s; estimated success per shot "
                f"{_number(jp.estimated_success, '.3g')})"
                if jp.on_device
                else ""
            )
            + (f"; {jp.unknown}" if jp.unknown else "")
            + local,
            file=sys.stderr,
        )


def _confirm_submission(plans: list[JobPlan], args: Values, *, repeat: int = 1) -> None:
    """Print the job plan of IBM submissions; go on only with --yes or a yes on a terminal."""
    _print_job_plans(plans, repeat=repeat)
    if args.yes:
        return
    if sys.stdin.isatty():
        answer = input("submit these jobs to IBM Quantum? [y/N] ").strip().lower()
        if answer in ("y", "yes"):
            return
    raise InvalidValue("nothing submitted: pass --yes to submit the jobs above.")


def _quantum_arguments(args: Values) -> dict[str, Any]:
    """``plan()``'s arguments that apply to quantum planners only, as given."""
    out: dict[str, Any] = {}
    if "cache_dir" in args.given:
        out["cache_dir"] = args.cache_dir
    if args.no_cache:
        out["use_cache"] = False
    if sys.stderr.isatty() and not args.json:
        out["progress"] = True
    return out


def _cmd_plan(args: Values) -> int:
    env = _environment(args)
    if args.save_env:
        save_geojson(env, args.save_env)
    jobs_dir = Path(args.run_dir, "jobs") if args.run_dir else None
    if jobs_dir is not None and not args.resume and jobs_dir.exists() and any(jobs_dir.iterdir()):
        raise InvalidValue(
            f"run folder {args.run_dir} holds an earlier run's jobs; pass --resume "
            "to continue it, or choose another folder."
        )
    specs, configs = args.planners, args.configs
    extra: dict[str, Any] = {"checkpoint_dir": str(jobs_dir)} if jobs_dir is not None else {}
    if jobs_dir is not None and parse_backend(args.backend).kind == "ibm" and "cache_dir" not in args.given:
        extra["cache_dir"] = str(args.run_dir)  # the ISA circuits sent stay with the run's jobs
    if args.dry_run:  # a dry run reads and writes nothing on disk: transpiled in memory only
        extra = {"disk_cache": False}
    backend_config = _backend_config(args, **extra)
    graph_config = GraphConfig(kind=args.graph, k=args.k, resolution=args.resolution)
    graph = build_graph(env, graph_config)
    refs = references(graph)
    on_ibm = backend_config is not None and backend_config.parsed.kind == "ibm"
    with contextlib.ExitStack() as stack:  # the CLI made these backends: it closes them
        quantum = {s.name: s for s in specs if isinstance(s, QuantumPlanner)}
        runners = {
            name: stack.enter_context(
                backends.get_backend(backend_config, reference=s.checked_model(graph, configs[name]))
            )
            for name, s in quantum.items()
        }
        if (on_ibm or args.dry_run) and runners and _job_plans(args, graph, quantum, runners, on_ibm):
            return 0  # a dry run: the plan printed, nothing run
        results = [
            plan(
                env,
                planner=s.name,
                graph=graph,
                config=configs[s.name],
                backend=runners.get(s.name),
                bound=args.bound,
                schedule=args.schedule,
                batch_rows=args.batch_rows if _frontier(args, s) else None,
                refs=refs,
                **(_quantum_arguments(args) if s.quantum else {}),
            )
            for s in specs
        ]
    if on_ibm:
        for r in results:
            if r.backend and r.usage is not None:
                reused = (
                    f"; {r.usage.retrieved_jobs} job(s) an earlier run submitted were fetched by id"
                    if r.usage.retrieved_jobs
                    else ""
                )
                print(
                    f"{r.planner}: QPU time used {r.usage.qpu_text()} (the service's job metrics), "
                    f"against the estimate above{reused}",
                    file=sys.stderr,
                )
    _report_plans(args, env, graph, results)
    return 0


def _job_plans(
    args: Values, graph: Any, quantum: dict[str, Any], runners: dict[str, Any], on_ibm: bool
) -> bool:
    """Print the job plan of every quantum planner's backend; True for a dry run (stop there),
    else go on only once an IBM submission is confirmed.
    """
    plans = [
        quantum[n].job_plan(
            graph,
            args.configs[n],
            b,
            schedule=args.schedule.value if args.schedule else quantum[n].default_schedule,
            batch_rows=args.batch_rows,
        )
        for n, b in runners.items()
    ]
    if not args.dry_run:
        _confirm_submission(plans, args)
        return False
    timings = None
    if not on_ibm:
        config = _backend_config(args)
        timings = [_local_time(quantum[n], graph, args.configs[n], config) for n in runners]
    _print_job_plans(plans, timings=timings)
    if args.json:
        dicts = [
            {**jp.to_dict(), **_local_seconds(jp, timings[k] if timings else None)}
            for k, jp in enumerate(plans)
        ]
        print(_dumps(dicts[0] if len(dicts) == 1 else dicts, indent=1))
    return True


def _local_seconds(jp: JobPlan, timing: LocalTime | None) -> dict[str, float | None]:
    """The measured local time of a job plan on a simulator (None on a device)."""
    if timing is None:
        return {"estimated_local_seconds": None}
    jobs = jp.setup_jobs + jp.heuristic_jobs
    return {"estimated_local_seconds": timing.seconds(jobs, jp.rows * jp.circuits_per_row)}


def _report_plans(args: Values, env: Environment, graph: Any, results: list[Any]) -> None:
    """The figure, and the table (or JSON) of ``results``."""
    if args.plot:
        from ..plotting import plot_plan, save_figure  # matplotlib only when a figure is asked for

        save_figure(plot_plan(env, results, graph=graph if args.show_graph else None), args.plot)
    if args.json:
        dicts = [r.to_dict() for r in results]
        print(_dumps(dicts[0] if len(dicts) == 1 else dicts, indent=1))
    else:
        print(
            f"{env.name or 'environment'}: {len(env.obstacles)} obstacles, density "
            f"{env.density:.1%}, {graph.kind.value} graph with {graph.num_nodes} nodes, "
            f"{len(graph.edges)} edges"
        )
        print(format_table(results))
        if args.plot:
            print(f"figure written to {args.plot}")


def _frontier(args: Values, spec: Planner) -> bool:
    """Whether ``spec`` runs on the frontier schedule here (where ``--batch-rows`` applies)."""
    schedule = args.schedule.value if args.schedule is not None else spec.default_schedule
    return schedule == "frontier"


def _cmd_scen(args: Values) -> int:
    report = check_scen(
        args.map,
        args.scen,
        graph=args.graph,
        limit=args.limit,
        planner=args.planner,
        backend=_backend_config(args),
        schedule=args.schedule,
        batch_rows=args.batch_rows,
        cache_dir=args.cache_dir if "cache_dir" in args.given else None,
        jobs=args.jobs,
        out=args.out,
        resume=args.resume,
        overwrite=args.overwrite,
        **_on_stderr(),
    )
    if args.json:
        print(_dumps(report.to_dict(), indent=1))
    elif args.planner is None:
        print(
            f"{report.map}: {report.matched}/{report.problems} problems match the published "
            f"optimal length within {report.tolerance:g} (worst difference "
            f"{report.worst_difference:.2e}) with the {report.graph} graph, "
            f"{report.seconds:.1f} s"
        )
    else:
        ratios = (
            "none solved"
            if report.mean_ratio is None or report.worst_ratio is None
            else f"mean {report.mean_ratio:.4f}, worst {report.worst_ratio:.4f}"
        )
        print(
            f"{report.map}, {report.planner} on {args.backend}: length / published optimum "
            f"{ratios} over {report.problems} problems ({report.matched} optimal); "
            f"{report.heuristic_evaluations} nodes evaluated in {report.jobs} jobs, {report.seconds:.1f} s"
        )
    if report.unsolved and not args.json:
        lines = ", ".join(str(n) for n in report.unsolved[:10]) + (
            " ..." if len(report.unsolved) > 10 else ""
        )
        print(f"no path on our graph for {len(report.unsolved)} problem(s), {args.scen} lines {lines}")
    if args.planner is not None and not report.unsolved:  # an inadmissible heuristic need not match
        return 0
    return 0 if report.matched == report.problems else EXIT_MISMATCH


def _cmd_circuits(args: Values) -> int:
    (spec,) = args.planners
    assert isinstance(spec, QuantumPlanner)  # the --planner choices are the quantum ones
    config = args.configs[spec.name]
    graph = build_graph(generate_scenario(args.scenario, seed=0))
    model = spec.checked_model(graph, config)
    template = model.template
    diagnostics = getattr(model, "circuit_diagnostics", None)  # optional: what the counts leave out
    extra = diagnostics() if callable(diagnostics) else {}
    names = [f"fake:{n}" for n in CURRENT_FAKES] if args.all_fakes else [args.backend]
    reports = []
    for name in names:
        if name is None:  # the logical template alone
            report = backends.template_report(template)
        else:
            settings = {k: args.values[k] for k in ("optimization_level", "cache_dir") if k in args.given}
            with backends.get_backend(name, reference=model, **settings) as backend:
                report = backends.template_report(template, backend)
        reports.append({**report, **extra, "settings": config.to_dict()})
    if args.draw:
        from ..plotting import save_figure  # matplotlib only when a figure is asked for

        save_figure(template.draw(output="mpl", fold=60), args.draw, dpi=80)
    if args.json:
        print(_dumps(reports if args.all_fakes else reports[0], indent=1))
        return 0
    notes = "".join(f", {k.replace('_', ' ')} {v:.4g}" for k, v in extra.items())
    print(f"{args.planner} {config.to_dict()}{notes}" + (f" (on {args.scenario})" if notes else ""))
    for i, report in enumerate(reports):
        parts = ["logical"] if i == 0 else []
        parts += ["transpiled"] if "transpiled" in report else []
        for part in parts:
            c = report[part]
            where = c.get("device", "") if part == "transpiled" else ""
            success = (
                f"  est. success {_number(c['estimated_success'], '.3g')}" if "estimated_success" in c else ""
            )
            print(
                f"{part:<10} {where:<16} qubits {c['qubits']:>3}  depth {c['depth']:>5}  "
                f"2q gates {c['two_qubit_gates']:>5}  2q depth {c['two_qubit_depth']:>5}  "
                f"parameters {c['parameters']}{success}"
            )
    return 0


_GRID_BACKEND_FLAGS = {"shots": "shots", "noise": "noise_scale", "mitigation": "mitigation"}


def _grid(args: Values) -> tuple[tuple[str, tuple[Any, ...]], ...]:
    """``--grid KEY=V1,V2,...`` as (key, typed values): each value parsed by the declaration of
    the setting it sets (a planner's field, or a backend setting's); a key whose flag is also
    given is refused (one would silently override the other).
    """
    chosen = {p.name for p in args.planners}
    by_key: dict[str, Any] = {}  # the first chosen planner's declaration of each key wins
    for users in planner_options().values():
        for o in sorted(users, key=lambda o: o.planner not in chosen):
            by_key.setdefault(o.dest, o)
    out = []
    for text in args.grid or []:
        key, sep, values = text.partition("=")
        key = key.strip().replace("-", "_")
        if not sep or not values.strip():
            raise InvalidValue(f"--grid must be KEY=V1,V2,..., got {text!r}.")
        if key == GRID_START:  # a seeded planner's own seed: no flag of its own to collide with
            start = GRID_START_PARAM
            out.append((key, tuple(start.parse(v.strip(), label=f"--grid {key}") for v in values.split(","))))
            continue
        if key in _GRID_BACKEND_FLAGS:
            param = next(p for p in BACKEND_PARAMS if p.name == _GRID_BACKEND_FLAGS[key])
            flag = param.flag
            name = key
        elif key in by_key:
            option = by_key[key]
            param, flag = option.param, option.flag
            name = key if option.dest == option.param.name else f"{option.planner}.{option.param.name}"
        else:
            known = sorted(k.replace("_", "-") for k in set(by_key) | set(_GRID_BACKEND_FLAGS) | {GRID_START})
            raise InvalidValue(f"--grid {key} is no setting; choose one of {', '.join(known)}.")
        dest = _GRID_BACKEND_FLAGS.get(key) or by_key[key].dest
        if dest in args.given or (key in by_key and args.raw_settings.get(by_key[key].dest) is not None):
            raise InvalidValue(f"--grid {key} and {flag} both set {key}: give its values in one of them.")
        out.append((name, tuple(param.parse(v.strip(), label=f"--grid {key}") for v in values.split(","))))
    return tuple(out)


def _cmd_reproduce(args: Values) -> int:
    settings = ReproductionSettings(
        scenarios=args.scenarios,
        seeds=tuple(range(args.seeds)),
        planners=tuple(p.name for p in args.planners),
        backend=_backend_config(args),
        cache_dir=args.cache_dir if "cache_dir" in args.given else None,
        preset=args.preset,
        schedule=args.schedule,
        batch_rows=args.batch_rows,
        controls=args.controls,
        grid=_grid(args),
    )
    quantum = [s for s in args.planners if isinstance(s, QuantumPlanner)]
    if isinstance(settings.backend, BackendConfig) and settings.backend.parsed.kind == "ibm" and quantum:
        graph = build_graph(generate_scenario(settings.scenarios[-1], seed=0))
        with backends.get_backend(settings.backend) as backend:
            plans = [
                s.job_plan(
                    graph,
                    s.make_config(args.preset),
                    backend,
                    schedule=args.schedule.value if args.schedule else s.default_schedule,
                )
                for s in quantum
            ]
        _confirm_submission(plans, args, repeat=len(settings.cells()))
    cells = reproduce(
        settings,
        out=args.out,
        jobs=args.jobs,
        resume=args.resume,
        overwrite=args.overwrite,
        **_on_stderr(),
        dask=args.dask,
    )
    rows = summarize(cells, settings.labels())
    markdown = None
    if args.out:
        from ..plotting import write_figures  # matplotlib (0.5 s to import) only when files are written

        written = write_outputs(cells, settings, args.out)
        write_figures(cells, settings, args.out)
        markdown = read_text(next(p for p in written if p.name == "reproduction.md"))
    if args.json:
        print(_dumps([r.to_dict() for r in rows], indent=1))
    else:
        print(markdown if markdown is not None else markdown_report(rows, settings, cells), end="")
        if args.out:
            print(f"\nCSV, JSON, Markdown and figures written to {args.out}")
    return 0


def _cmd_backends(args: Values) -> int:
    rows = backends.available_backends()
    if args.json:
        print(_dumps(rows, indent=1))
    else:
        for b in rows:
            print(f"{b['name']:<23} {'yes' if b['available'] else 'no ':<4} {b['detail']}")
    return 0


def _cmd_planners(args: Values) -> int:
    rows = [
        {
            "name": name,
            "kind": "quantum" if spec.quantum else "classical",
            "origin": spec.origin,
            "label": spec.label,
            "summary": spec.summary,
            "controls": [c.name for c in spec.controls],
            "stats": spec.stats_type.__name__,
            "presets": list(spec.presets) if spec.quantum else [],
        }
        for name, spec in PLANNERS.items()
    ]
    if args.json:
        print(_dumps(rows, indent=1))
    else:
        for r in rows:
            controls = f"; controls: {', '.join(r['controls'])}" if r["controls"] else ""
            print(f"{r['name']:<12} {r['kind']:<9} {r['origin']:<24} {r['summary']}{controls}")
    return 0


COMMANDS = {
    "plan": _cmd_plan,
    "planners": _cmd_planners,
    "scen": _cmd_scen,
    "backends": _cmd_backends,
    "reproduce": _cmd_reproduce,
    "circuits": _cmd_circuits,
}
"""Subcommand name -> function(args) -> exit code."""
