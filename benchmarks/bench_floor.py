"""Performance to the floor: each figure of the performance table next to its target and,
for the quantum planners, the exact backend's time for the same plan (the floor for simulating
the same heuristic); then a scaling series of square-obstacle scenes with the fitted exponent
of each stage (graph, references, heuristic, search) in the number of graph nodes.

Everything runs in one process (the reproduction in a child process) with temporary cache
folders that are removed at the end; the user's cache is never read or written.

    python benchmarks/bench_floor.py [--repeat 3] [--sizes 20,30,40,64,100,150]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import Spread, timed  # benchmarks/_timing.py, beside this script
from shapely.geometry import box

from qiskit_astar import Environment, GraphConfig, build_graph, generate_scenario, plan
from qiskit_astar.io import load_movingai_map
from qiskit_astar.result import _KNOWN as _KNOWN_REFERENCES

MAZE = Path(__file__).resolve().parent.parent / "tests" / "data" / "movingai" / "maze512-32-9.map"


def square_scene(size: int, density: float = 0.3, seed: int = 0) -> Environment:
    """A size x size scene of axis-aligned squares (side 1-4, on integer corners) up to
    ``density``, none within 1.5 of start (2, 2) or goal (size - 2, size - 2)."""
    rng = np.random.default_rng([seed, size])
    start, goal = (2.0, 2.0), (size - 2.0, size - 2.0)
    obstacles: list = []
    env = Environment(bounds=(0, 0, size, size), obstacles=[], start=start, goal=goal)
    while env.density < density:
        s = float(rng.integers(1, 5))
        x, y = rng.uniform(0, size - s, 2).round()
        sq = box(x, y, x + s, y + s)
        if sq.distance(box(*start, *start)) < 1.5 or sq.distance(box(*goal, *goal)) < 1.5:
            continue
        obstacles.append(sq)
        env = Environment(bounds=(0, 0, size, size), obstacles=obstacles, start=start, goal=goal)
    return env


def exponent(x, y):
    """Slope of log y against log x (least squares)."""
    return float(np.polyfit(np.log(x), np.log(np.maximum(y, 1e-6)), 1)[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", default="20,30,40,64,100,150")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    rows = []  # (figure, seconds, target, floor)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["QISKIT_ASTAR_CACHE_DIR"] = os.path.join(tmp, "default")  # never the user's cache
        warm, cold = os.path.join(tmp, "warm"), os.path.join(tmp, "cold")
        env3035 = generate_scenario("30-35", seed=0)

        big = square_scene(100)
        t, _ = timed(lambda: plan(big, planner="euclidean"), args.repeat)
        rows.append(("100x100 squares 30 %, whole plan(), euclidean", t, 5.0, None))
        small = square_scene(64)
        t64, _ = timed(lambda: plan(small, planner="euclidean"), args.repeat)
        n64, n100 = build_graph(small).num_nodes, build_graph(big).num_nodes
        rows.append(
            (
                f"growth exponent in nodes, 64 -> 100 ({n64} -> {n100} nodes)",
                exponent([n64, n100], [t64.min, t.min]),
                1.2,
                None,
            )
        )

        plan(env3035, planner="qaoa", backend="aer", cache_dir=warm)  # fills the warm cache
        t_exact, _ = timed(
            lambda: plan(env3035, planner="qaoa", backend="exact", cache_dir=warm), args.repeat
        )
        t, _ = timed(lambda: plan(env3035, planner="qaoa", backend="aer", cache_dir=warm), args.repeat)
        rows.append(("QAOA-A* 30-35 on aer, warm cache", t, 0.3, t_exact))
        t, _ = timed(  # a new, empty cache folder each time: the parameters are optimised again
            lambda: plan(env3035, planner="qaoa", backend="aer", cache_dir=tempfile.mkdtemp(dir=tmp)),
            args.repeat,
        )
        rows.append(("QAOA-A* 30-35 on aer, cold (no cache)", t, 0.6, t_exact))
        t_exact, _ = timed(lambda: plan(env3035, planner="cqrw", backend="exact"), args.repeat)
        t, _ = timed(lambda: plan(env3035, planner="cqrw", backend="aer"), args.repeat)
        rows.append(("CQRW-A* 30-35 on aer", t, 0.7, t_exact))
        rows.append(("CQRW-A* 30-35 on exact", t_exact, 0.15, None))

        maze = load_movingai_map(MAZE)
        t, _ = timed(lambda: build_graph(maze, GraphConfig(kind="grid8")), args.repeat)
        rows.append(("grid8 build of maze512-32-9", t, 0.4, None))

        cmd = [
            sys.executable,
            "-m",
            "qiskit_astar.cli",
            "reproduce",
            "--seeds",
            "1",
            "--backend",
            "aer",
            "--json",
        ]
        child = {**os.environ, "QISKIT_ASTAR_CACHE_DIR": cold}
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, env=child, stdout=subprocess.DEVNULL)
        rows.append(
            (
                "reproduce --seeds 1 --backend aer, cold caches (a new process)",
                time.perf_counter() - t0,
                8.0,
                None,
            )
        )

        print(
            f"| figure | measured (min of {args.repeat}) | min / median / max | target | measured / target "
            "| exact backend (floor, min) |"
        )
        print("|---|---|---|---|---|---|")
        for name, value, target, floor in rows:
            spread = value.text() + " s" if isinstance(value, Spread) else ""
            value, floor = (v.min if isinstance(v, Spread) else v for v in (value, floor))
            unit = "" if name.startswith("growth") else " s"
            print(
                f"| {name} | {value:.3f}{unit} | {spread} | {target:g}{unit} | {value / target:.2f} | "
                f"{'' if floor is None else f'{floor:.3f} s'} |"
            )

        print("\nScaling (square scenes, 30 % density, seed 0; euclidean and QAOA-A* on exact, warm cache):")
        print("| size | nodes | planner | graph s | references s | heuristic s | search s | total s |")
        print("|---|---|---|---|---|---|---|---|")
        series = {"euclidean": [], "qaoa": []}
        nodes = []
        for size in sizes:
            env = square_scene(size)
            g = build_graph(env)
            nodes.append(g.num_nodes)
            for name in series:
                options = {"backend": "exact", "cache_dir": warm} if name == "qaoa" else {}
                plan(env, planner=name, **options)  # warm the parameter cache (and the references)

                def first_plan(env=env, name=name, options=options):
                    _KNOWN_REFERENCES.clear()  # what a plan on a new scene pays: its references too
                    return plan(env, planner=name, **options)

                _, r = timed(first_plan, args.repeat)
                s = r.seconds
                series[name].append((s.graph, s.reference, s.heuristic, s.search, s.total))
                print(
                    f"| {size} | {g.num_nodes} | {name} | {s.graph:.3f} | {s.reference:.3f} | "
                    f"{s.heuristic:.4f} | {s.search:.4f} | {s.total:.3f} |"
                )
        print("\nFitted exponent of each stage in the number of nodes (time ~ nodes^k):")
        print("| planner | graph | references | heuristic | search | total |")
        print("|---|---|---|---|---|---|")
        for name, values in series.items():
            cols = np.array(values).T
            print(f"| {name} | " + " | ".join(f"{exponent(nodes, c):.2f}" for c in cols) + " |")


if __name__ == "__main__":
    main()
