"""Our A* against networkx's astar_path on the same graphs, measured side by side in one run.

Prints, per problem: graph build time, our search time (default eager evaluation of the
closed-form heuristic, and lazy per-expansion batches), networkx's time with the same
heuristic, and the ratio networkx / ours (> 1 means ours is faster). Each time is the best
of several rounds in which the three take turns; fast searches are looped within a round.

    python benchmarks/bench_search.py [--maze-problems N]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import networkx as nx

from qiskit_astar import SCENARIOS, astar, build_graph, generate_scenario, load_movingai_map
from qiskit_astar.graph import GraphConfig
from qiskit_astar.heuristics import EuclideanHeuristic, OctileHeuristic
from qiskit_astar.io import load_movingai_scen

MOVINGAI = Path(__file__).resolve().parents[1] / "tests" / "data" / "movingai"


def side_by_side(fns, rounds=7, budget=0.03):
    """Per function, the best over ``rounds`` of the mean time per call. The functions take
    turns within each round, so machine noise hits them alike; fast calls are looped."""
    number = []
    for fn in fns:
        t = time.perf_counter()
        fn()
        number.append(max(1, int(budget / max(time.perf_counter() - t, 1e-9))))
    best = [float("inf")] * len(fns)
    for _ in range(rounds):
        for i, fn in enumerate(fns):
            t = time.perf_counter()
            for _ in range(number[i]):
                fn()
            best[i] = min(best[i], (time.perf_counter() - t) / number[i])
    return best


def compare(label, env, config, heuristic_cls, rounds):
    t = time.perf_counter()
    g = build_graph(env, config)
    build_s = time.perf_counter() - t
    G = g.to_networkx()
    pts = [tuple(p) for p in g.points.tolist()]
    if heuristic_cls is OctileHeuristic:

        def h(a, b):
            dx, dy = abs(pts[a][0] - pts[b][0]), abs(pts[a][1] - pts[b][1])
            return max(dx, dy) + (math.sqrt(2) - 1) * min(dx, dy)
    else:

        def h(a, b):
            return math.dist(pts[a], pts[b])

    ours = astar(g, heuristic_cls(g))
    path = nx.astar_path(G, g.start, g.goal, heuristic=h, weight="weight")
    assert abs(nx.path_weight(G, path, "weight") - ours.cost) < 1e-6, label
    ours_s, lazy_s, nx_s = side_by_side(
        [
            lambda: astar(g, heuristic_cls(g)),
            lambda: astar(g, heuristic_cls(g), schedule="lazy"),
            lambda: nx.astar_path(G, g.start, g.goal, heuristic=h, weight="weight"),
        ],
        rounds=rounds,
    )
    print(
        f"{label:<18} {g.num_nodes:>8} {build_s:>9.3f} {ours_s:>9.5f} {lazy_s:>9.5f} "
        f"{nx_s:>9.5f} {nx_s / ours_s:>8.2f}x {nx_s / lazy_s:>8.2f}x"
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--maze-problems", type=int, default=3)
    args = ap.parse_args()
    print(
        f"{'problem':<18} {'nodes':>8} {'build s':>9} {'ours s':>9} {'lazy s':>9} "
        f"{'nx s':>9} {'nx/ours':>9} {'nx/lazy':>9}"
    )
    for name in SCENARIOS:
        compare(name, generate_scenario(name, seed=0), GraphConfig(), EuclideanHeuristic, 9)
    maze = MOVINGAI / "maze512-32-9.map"
    if maze.exists():
        problems = load_movingai_scen(f"{maze}.scen")
        env = load_movingai_map(maze)
        for prob in problems[-args.maze_problems :]:
            e = env.replace(start=prob.start, goal=prob.goal)
            compare(f"maze512 b{prob.bucket}", e, GraphConfig(kind="grid8"), OctileHeuristic, 2)


if __name__ == "__main__":
    main()
