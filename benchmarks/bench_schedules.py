"""The three schedules side by side: jobs, rows, seconds and length ratio of
QAOA-A* and CQRW-A* with lazy, eager and frontier, on exact and aer, on 30-35 seed 0 and on
three maze512-32-9 problems of increasing length.

Cells that would take minutes (lazy A* on a long maze problem: one job per expansion; eager
on maze512: every one of its 253,792 reachable nodes) are skipped by default and printed with
the rows they would evaluate; ``--full`` runs them. Caches go to a temporary folder.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from qiskit_astar import GraphConfig, build_graph, generate_scenario, load_movingai_map, plan
from qiskit_astar.result import References, references

MAZE = Path(__file__).resolve().parents[1] / "tests" / "data" / "movingai" / "maze512-32-9.map"
PROBLEMS = {  # (start, goal, published optimum) from maze512-32-9.map.scen; the last: the README maze problem
    "maze 95": ((469, 19), (487, 91), 95.11269836),
    "maze 300": ((454, 327), (303, 393), 299.73506470),
    "maze 700": ((417, 203), (452, 413), 700.28636329),
}


def _problems(quick: bool = False):
    env = generate_scenario("30-35", seed=0)
    g = build_graph(env)
    yield "30-35", env, g, references(g)
    if quick:
        return
    maze = load_movingai_map(MAZE)
    base = build_graph(maze, GraphConfig(kind="grid8"))
    for label, (start, goal, best) in PROBLEMS.items():
        g = base.with_endpoints(start, goal)
        yield label, g.env, g, References(optimal_length=best, exact_length=None, seconds=0.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="also run the cells that take minutes")
    ap.add_argument("--quick", action="store_true", help="30-35 only (no maze problems)")
    ap.add_argument(
        "--batch-rows", type=int, default=None, help="frontier batch size (default: the package's)"
    )
    args = ap.parse_args()
    extra = {} if args.batch_rows is None else {"batch_rows": args.batch_rows}
    head = ("problem", "planner", "backend", "schedule", "jobs", "rows", "seconds", "ratio")
    print("{:<9} {:<5} {:<6} {:<9} {:>6} {:>7} {:>8} {:>7}".format(*head))
    with tempfile.TemporaryDirectory() as cache:
        for label, env, g, refs in _problems(args.quick):
            maze = label.startswith("maze")
            for planner in ("qaoa", "cqrw"):
                for backend in ("exact", "aer"):
                    for schedule in ("lazy", "eager", "frontier"):
                        slow = maze and (schedule == "eager" or (schedule == "lazy" and label != "maze 95"))
                        if slow and not args.full:
                            eager_rows = f"{len(g.reachable) - 1} rows"
                            rows = eager_rows if schedule == "eager" else "one job per expansion"
                            where = f"{label:<9} {planner:<5} {backend:<6} {schedule:<9}"
                            print(f"{where} skipped ({rows}; --full)")
                            continue
                        r = plan(
                            env, planner=planner, graph=g, refs=refs, backend=backend, schedule=schedule,
                            cache_dir=cache, **extra,
                        )  # fmt: skip
                        seconds = r.seconds.heuristic + r.seconds.search
                        print(
                            f"{label:<9} {planner:<5} {backend:<6} {schedule:<9} {r.heuristic_batches:>6} "
                            f"{r.heuristic_evaluations:>7} {seconds:>8.2f} {r.ratio:>7.4f}",
                            flush=True,
                        )
    print(
        "jobs: heuristic batches (one job each on aer; exact runs no circuit); rows: evaluated nodes; "
        "seconds: heuristic + search (QAOA's one-off optimisation and the reference optima excluded); "
        "ratio: length / optimum"
    )


if __name__ == "__main__":
    main()
