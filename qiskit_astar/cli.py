"""The ``qiskit-astar`` command."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

import numpy as np

from .environment import SCENARIOS, Environment, generate_scenario, load_movingai_map
from .exceptions import NoPathError, QiskitAStarError
from .graph import GraphConfig, GraphKind, build_graph

__all__ = ["main"]

EXIT_ERROR = 2
EXIT_NO_PATH = 3


def _pair(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {text!r}") from None
    return (x, y)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    return value


def _parser() -> argparse.ArgumentParser:
    from .planner import PLANNERS

    p = argparse.ArgumentParser(
        prog="qiskit-astar", description="Quantum-heuristic A* path planning (QAOA-A*, CQRW-A*)."
    )
    sub = p.add_subparsers(dest="command", required=True)

    pl = sub.add_parser("plan", help="plan a path and report it next to the optima")
    src = pl.add_mutually_exclusive_group()
    src.add_argument("--scenario", help=f"one of the paper's scenarios: {', '.join(SCENARIOS)}")
    src.add_argument("--env", metavar="FILE.geojson", help="a GeoJSON environment")
    src.add_argument("--map", metavar="FILE.map", help="a Moving AI map")
    pl.add_argument("--seed", type=_positive_int, default=0, help="scenario seed (default 0)")
    pl.add_argument("--start", type=_pair, metavar="X,Y")
    pl.add_argument("--goal", type=_pair, metavar="X,Y")
    pl.add_argument("--graph", default="knn", help="knn (default), grid8 or vertices")
    pl.add_argument("--k", type=_positive_int, default=8, help="neighbours for knn (default 8)")
    pl.add_argument("--resolution", type=float, default=1.0, help="lattice spacing (default 1)")
    pl.add_argument(
        "--planner",
        default="euclidean",
        help=f"heuristic, or several separated by commas: {', '.join(PLANNERS)}",
    )
    pl.add_argument("--bound", type=float, metavar="W", help="clip h to W * d(n, g)")
    mode = pl.add_mutually_exclusive_group()
    mode.add_argument(
        "--eager",
        dest="eager",
        action="store_true",
        default=None,
        help="evaluate the heuristic for every reachable node in one batch",
    )
    mode.add_argument(
        "--lazy",
        dest="eager",
        action="store_false",
        help="evaluate the new neighbours of each expanded node in one batch",
    )
    q = pl.add_argument_group("quantum planners (qaoa, cqrw)")
    q.add_argument("--backend", default="aer", help="exact, aer (default), aer-shots, fake:NAME, ibm[:NAME]")
    q.add_argument("--shots", type=_positive_int, help="shots per circuit on sampling backends")
    q.add_argument("--p", type=_positive_int, default=1, help="QAOA layers (default 1)")
    q.add_argument("--alpha", type=float, help="weight of the quantum term (qaoa 0.1, cqrw 0.2)")
    q.add_argument("--qubits", type=_positive_int, default=4, help="cqrw: 2**Q local nodes (4)")
    q.add_argument("--time", type=float, default=1.0, help="cqrw: walk time T (default 1)")
    q.add_argument("--steps", type=_positive_int, default=3, help="cqrw: Trotter steps N (3)")
    q.add_argument("--formula", default="suzuki2", help="cqrw: lie or suzuki2 (default)")
    q.add_argument(
        "--preset",
        choices=("default", "hardware"),
        default="default",
        help="hardware: small circuits for current devices (qiskit_astar.planner.PRESETS)",
    )
    q.add_argument("--optimization-level", type=int, default=2, help="transpiler level for devices")
    q.add_argument("--resilience-level", type=int, help="ibm: Estimator resilience level 0-2")
    q.add_argument("--twirling", action="store_true", help="ibm: gate and measurement twirling")
    q.add_argument("--dd", metavar="SEQUENCE", help="ibm: dynamical decoupling (XX, XpXm, XY4)")
    q.add_argument("--session", action="store_true", help="ibm: one Session instead of a Batch")
    q.add_argument("--run-dir", metavar="DIR", help="write each finished job's results here")
    q.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    q.add_argument("--yes", action="store_true", help="ibm: submit without asking")
    q.add_argument("--no-cache", action="store_true", help="do not read or write cached parameters")
    q.add_argument("--cache-dir", help="cache folder (default $QISKIT_ASTAR_CACHE_DIR or the user cache)")
    pl.add_argument("--json", action="store_true", help="print JSON (a list for several planners)")
    pl.add_argument("--plot", metavar="FILE.png", help="write a figure of the paths")
    pl.add_argument("--show-graph", action="store_true", help="draw the graph's edges in --plot")
    pl.add_argument("--save-env", metavar="FILE.geojson", help="write the environment as GeoJSON")

    ci = sub.add_parser("circuits", help="resource counts of a planner's template (logical and ISA)")
    ci.add_argument("--planner", default="qaoa", help="qaoa or cqrw")
    ci.add_argument("--scenario", default="30-35", help="scenario whose graph sizes the template")
    ci.add_argument("--backend", help="also transpile for this backend (e.g. fake:FakeFez)")
    ci.add_argument("--p", type=_positive_int, default=1, help="QAOA layers (default 1)")
    ci.add_argument("--qubits", type=_positive_int, default=4, help="cqrw qubits (default 4)")
    ci.add_argument("--steps", type=_positive_int, default=3, help="cqrw Trotter steps (3)")
    ci.add_argument("--formula", default="suzuki2", help="cqrw: lie or suzuki2 (default)")
    ci.add_argument("--optimization-level", type=int, default=2, help="transpiler level (default 2)")
    ci.add_argument(
        "--preset",
        choices=("default", "hardware"),
        default="default",
        help="hardware: the small settings of qiskit_astar.planner.PRESETS",
    )
    ci.add_argument(
        "--all-fakes",
        action="store_true",
        help="report for a set of current fake devices (Heron and Eagle)",
    )
    ci.add_argument("--json", action="store_true")
    ci.add_argument("--draw", metavar="FILE.png", help="draw the logical template (matplotlib)")

    rp = sub.add_parser("reproduce", help="the paper's experiment: six scenarios x planners x seeds")
    rp.add_argument("--seeds", type=_positive_int, default=1, help="seeds per scenario (default 1)")
    rp.add_argument("--scenarios", default=",".join(SCENARIOS), help="comma-separated names")
    rp.add_argument("--planners", default="influence,euclidean,qaoa,cqrw")
    rp.add_argument("--backend", default="aer")
    rp.add_argument("--shots", type=_positive_int)
    rp.add_argument("--jobs", type=_positive_int, default=1, help="parallel processes (default 1)")
    rp.add_argument("--out", metavar="DIR", help="write cells, CSV, JSON, Markdown and figures")
    rp.add_argument("--resume", action="store_true", help="skip cells already in --out")
    rp.add_argument("--cache-dir", help="cache folder")
    rp.add_argument("--json", action="store_true", help="print the summary rows as JSON")
    rp.add_argument("--yes", action="store_true", help="ibm: submit without asking")

    bk = sub.add_parser("backends", help="list the backends usable here and why others are not")
    bk.add_argument("--json", action="store_true")

    sc = sub.add_parser("scen", help="check our optimal lengths against a Moving AI .scen file")
    sc.add_argument("map", metavar="FILE.map")
    sc.add_argument("scen", metavar="FILE.scen")
    sc.add_argument("--graph", default="grid8", help="grid8 (default) or knn")
    sc.add_argument("--limit", type=_positive_int, help="check N problems spread over the file")
    sc.add_argument("--json", action="store_true")
    return p


def _environment(args: argparse.Namespace) -> Environment:
    if args.env:
        return Environment.load_geojson(args.env, start=args.start, goal=args.goal)
    if args.map:
        return load_movingai_map(args.map, start=args.start, goal=args.goal)
    env = generate_scenario(args.scenario or "30-35", seed=args.seed)
    if args.start or args.goal:
        env = env.replace(start=args.start or env.start, goal=args.goal or env.goal)
    return env


def _quantum_options(planner: str, args: argparse.Namespace) -> dict[str, object]:
    from pathlib import Path

    from .backends import get_backend
    from .planner import PRESETS

    if planner not in ("qaoa", "cqrw"):
        return {}
    backend = get_backend(
        args.backend,
        shots=args.shots,
        cache_dir=args.cache_dir,
        optimization_level=args.optimization_level,
        resilience_level=args.resilience_level,
        twirling=args.twirling,
        dd=args.dd,
        session=args.session,
    )
    if args.run_dir:
        backend.checkpoint_dir = Path(args.run_dir) / "jobs"
    opts: dict[str, object] = {"backend": backend, "cache_dir": args.cache_dir}
    if planner == "qaoa":
        opts.update(p=args.p, cache=not args.no_cache)
    else:
        opts.update(qubits=args.qubits, time=args.time, steps=args.steps, formula=args.formula)
    if args.alpha is not None:
        opts["alpha"] = args.alpha
    opts.update(PRESETS[args.preset][planner])
    return opts


def _confirm_submission(plans: list[dict[str, object]], args: argparse.Namespace, *, repeat: int = 1) -> None:
    """Print the job plan of IBM submissions; go on only with --yes or a yes on a terminal."""
    for jp in plans:
        times = f"{repeat} plans, each: " if repeat > 1 else ""
        print(
            f"job plan on {jp['backend']} ({jp['device']}): {times}{jp['setup_jobs']} set-up jobs "
            f"({jp['setup'] or 'none'}), heuristic jobs: {jp['heuristic_jobs']}, 1 PUB each, "
            f"{jp['rows']} rows x {jp['shots_per_row']} shots; estimated QPU time "
            f"{jp['estimated_qpu_seconds']:.1f} s (estimated success per shot "
            f"{jp['estimated_success']:.3g})",
            file=sys.stderr,
        )
    if args.yes:
        return
    if sys.stdin.isatty():
        answer = input("submit these jobs to IBM Quantum? [y/N] ").strip().lower()
        if answer in ("y", "yes"):
            return
    raise ValueError("nothing submitted: pass --yes to submit the jobs above.")


def _cmd_plan(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .planner import job_plan, plan, references
    from .result import format_table

    env = _environment(args)
    if args.save_env:
        env.save_geojson(args.save_env)
    jobs_dir = Path(args.run_dir, "jobs") if args.run_dir else None
    if jobs_dir is not None and not args.resume and jobs_dir.exists() and any(jobs_dir.iterdir()):
        raise ValueError(
            f"run folder {args.run_dir} holds an earlier run's jobs; pass --resume "
            "to continue it, or choose another folder."
        )
    if args.resume and not args.run_dir:
        raise ValueError("--resume needs --run-dir DIR (the folder of the run to continue).")
    config = GraphConfig(kind=GraphKind.parse(args.graph, "--graph"), k=args.k, resolution=args.resolution)
    graph = build_graph(env, config)
    refs = references(graph)
    names = [name.strip() for name in args.planner.split(",")]
    options = {name: _quantum_options(name, args) for name in names}
    if args.backend.startswith("ibm") and any(options.values()):
        _confirm_submission(
            [job_plan(graph, n, o, eager=args.eager is not False) for n, o in options.items() if o],
            args,
        )
    try:
        results = [
            plan(
                env,
                planner=name,
                graph=graph,
                bound=args.bound,
                eager=args.eager,
                refs=refs,
                options=options[name],
            )
            for name in names
        ]
    finally:  # the CLI made these backends: close any IBM Batch or Session they opened
        for opts in options.values():
            if opts:
                opts["backend"].close()  # type: ignore[attr-defined]
    if args.backend.startswith("ibm"):
        for r in results:
            if r.backend:
                print(
                    f"{r.planner}: QPU time used {r.extra['qpu_seconds']:.1f} s (the service's "
                    "job.usage()), against the estimate above",
                    file=sys.stderr,
                )
    if args.plot:
        from .plotting import plot_plan, save_figure

        save_figure(plot_plan(env, results, graph=graph if args.show_graph else None), args.plot)
    if args.json:
        dicts = [r.to_dict() for r in results]
        print(json.dumps(dicts[0] if len(dicts) == 1 else dicts, indent=1))
    else:
        print(
            f"{env.name or 'environment'}: {len(env.obstacles)} obstacles, density "
            f"{env.density:.1%}, {config.kind.value} graph with {graph.num_nodes} nodes, "
            f"{len(graph.edges)} edges"
        )
        print(format_table(results))
        if args.plot:
            print(f"figure written to {args.plot}")
    return 0


def _cmd_scen(args: argparse.Namespace) -> int:
    from .experiments import check_scen

    report = check_scen(args.map, args.scen, graph=args.graph, limit=args.limit)
    if args.json:
        print(json.dumps(report.to_dict(), indent=1))
    else:
        print(
            f"{report.map}: {report.matched}/{report.problems} problems match the published "
            f"optimal length within {report.tolerance:g} (worst difference "
            f"{report.worst_difference:.2e}) with the {report.graph} graph, "
            f"{report.seconds:.1f} s"
        )
    return 0 if report.matched == report.problems else 1


ALL_FAKES = (
    "FakeFez",
    "FakeTorino",
    "FakeMarrakesh",
    "FakeKingston",
    "FakeSherbrooke",
    "FakeBrisbane",
    "FakeKyiv",
)
"""Current Heron (first four) and Eagle devices for ``circuits --all-fakes``."""


def _cmd_circuits(args: argparse.Namespace) -> int:
    from .backends import get_backend
    from .backends.resources import template_report
    from .planner import PRESETS

    graph = build_graph(generate_scenario(args.scenario, seed=0))
    extra: dict[str, object] = {}
    if args.planner == "qaoa":
        from .circuits.qaoa import QAOAConfig, QAOAModel

        opts = {"p": args.p, **PRESETS[args.preset]["qaoa"]}
        template = QAOAModel(graph, QAOAConfig(**opts)).template
    elif args.planner == "cqrw":
        from .circuits.cqrw import CQRWConfig, CQRWModel

        opts = {
            "qubits": args.qubits,
            "steps": args.steps,
            "formula": args.formula,
            **PRESETS[args.preset]["cqrw"],
        }
        model = CQRWModel(graph, CQRWConfig(**opts))
        template = model.template
        rows = model.rows(np.arange(graph.num_nodes))
        extra["trotter_error"] = float(model.trotter_errors(rows).max())
    else:
        raise ValueError(f"circuits knows the planners qaoa and cqrw, got {args.planner!r}.")
    names = [f"fake:{n}" for n in ALL_FAKES] if args.all_fakes else [args.backend]
    reports = []
    for name in names:
        backend = get_backend(name, optimization_level=args.optimization_level) if name else None
        reports.append({**template_report(template, backend), **extra, "settings": opts})
    if args.draw:
        fig = template.draw(output="mpl", fold=60)
        fig.savefig(args.draw, dpi=80, bbox_inches="tight")
    if args.json:
        print(json.dumps(reports if args.all_fakes else reports[0], indent=1))
        return 0
    print(
        f"{args.planner} {opts}"
        + (f", Trotter error {extra['trotter_error']:.4f} (max TVD on {args.scenario})" if extra else "")
    )
    for i, report in enumerate(reports):
        parts = ["logical"] if i == 0 else []
        parts += ["transpiled"] if "transpiled" in report else []
        for part in parts:
            c = report[part]
            where = c.get("device", "") if part == "transpiled" else ""
            success = f"  est. success {c['estimated_success']:.3g}" if "estimated_success" in c else ""
            print(
                f"{part:<10} {where:<16} qubits {c['qubits']:>3}  depth {c['depth']:>5}  "
                f"2q gates {c['two_qubit_gates']:>5}  2q depth {c['two_qubit_depth']:>5}  "
                f"parameters {c['parameters']}{success}"
            )
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .experiments import (
        ReproductionSettings,
        markdown_report,
        reproduce,
        summarize,
        write_outputs,
    )

    scenarios = tuple(s.strip() for s in args.scenarios.split(",") if s.strip())
    for name in scenarios:
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; choose one of {', '.join(SCENARIOS)}.")
    settings = ReproductionSettings(
        scenarios=scenarios,
        seeds=tuple(range(args.seeds)),
        planners=tuple(p.strip() for p in args.planners.split(",")),
        backend=args.backend,
        shots=args.shots,
        cache_dir=args.cache_dir,
    )
    if args.resume and not args.out:
        raise ValueError("--resume needs --out DIR (the folder of an earlier run).")
    quantum = [p for p in settings.planners if p in ("qaoa", "cqrw")]
    if args.backend.startswith("ibm") and quantum:
        from .backends import get_backend
        from .planner import job_plan

        graph = build_graph(generate_scenario(scenarios[-1], seed=0))
        backend = get_backend(args.backend, shots=args.shots, cache_dir=args.cache_dir)
        plans = [job_plan(graph, p, {"backend": backend}) for p in quantum]
        _confirm_submission(plans, args, repeat=len(settings.cells()))
    cells = reproduce(
        settings, out=args.out, jobs=args.jobs, resume=args.resume, progress=sys.stderr.isatty()
    )
    rows = summarize(cells, settings.planners)
    if args.out:
        write_outputs(cells, settings, args.out)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(markdown_report(rows, settings), end="")
        if args.out:
            print(f"\nCSV, JSON, Markdown and figures written to {args.out}")
    return 0


def _cmd_backends(args: argparse.Namespace) -> int:
    from .backends import available_backends

    rows = available_backends()
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        for b in rows:
            print(f"{b['name']:<12} {'yes' if b['available'] else 'no ':<4} {b['detail']}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; return its exit status (0 ok, 2 bad input, 3 no path)."""
    args = _parser().parse_args(argv)
    commands = {
        "plan": _cmd_plan,
        "scen": _cmd_scen,
        "backends": _cmd_backends,
        "reproduce": _cmd_reproduce,
        "circuits": _cmd_circuits,
    }
    try:
        return commands[args.command](args)
    except NoPathError as exc:
        print(f"qiskit-astar: no path: {exc}", file=sys.stderr)
        return EXIT_NO_PATH
    except (QiskitAStarError, ValueError, TypeError, OSError) as exc:
        print(f"qiskit-astar: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("qiskit-astar: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
