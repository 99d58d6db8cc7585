"""Our A* against networkx, rustworkx and pyastar2d on the same problems, side by side in one run.

Per problem: our search (eager values of the closed-form heuristic: the default for classical
planners), networkx's ``astar_path`` and rustworkx's ``astar_shortest_path`` on the same graph
with the same heuristic (both call Python for every heuristic value and edge cost), and the
ratios theirs / ours (> 1: ours is faster). Each time is the best of several rounds in which
the searches take turns, so machine noise hits them alike; fast calls are looped.

pyastar2d (a C++ grid A*, ``pip install pyastar2d``; optional) has another cost model than
Moving AI's: every move into a cell costs that cell's weight (a diagonal costs 1, not sqrt 2)
and diagonals may cut corners. So it is compared on its own model: the same grid as a graph
of ours with those moves and costs, and the Chebyshev heuristic both use, which gives the
same search; the table prints both times, our expansions, and the time per expansion.

Then the first plan of a new process (python started, qiskit_astar imported, the compiled
search loaded from numba's cache, one 30-35 plan), against the same plan warm.

    python benchmarks/bench_search.py [--maze-problems N]
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import time
from pathlib import Path

import networkx as nx
import numpy as np
import rustworkx as rx
from _timing import side_by_side  # benchmarks/_timing.py, beside this script

from qiskit_astar import SCENARIOS, astar, build_graph, generate_scenario, load_movingai_map
from qiskit_astar.graph import Graph, GraphConfig
from qiskit_astar.heuristics import EuclideanHeuristic, HeuristicStats, OctileHeuristic
from qiskit_astar.io import load_movingai_scen

try:
    import pyastar2d
except ImportError:  # optional: the pyastar2d columns are left out
    pyastar2d = None

MOVINGAI = Path(__file__).resolve().parents[1] / "tests" / "data" / "movingai"


def _closed_form(g, octile):
    pts = g.points
    gx, gy = pts[g.goal]
    if octile:

        def h(a):
            dx, dy = abs(pts[a, 0] - gx), abs(pts[a, 1] - gy)
            return max(dx, dy) + (math.sqrt(2) - 1) * min(dx, dy)
    else:

        def h(a):
            return math.hypot(pts[a, 0] - gx, pts[a, 1] - gy)

    return h


def compare(label, g, heuristic_cls, rounds):
    G = g.to_networkx()
    R = rx.PyGraph()
    R.add_nodes_from(range(g.num_nodes))
    R.add_edges_from([(int(u), int(v), float(w)) for (u, v), w in zip(g.edges, g.weights, strict=True)])
    h = _closed_form(g, heuristic_cls is OctileHeuristic)
    goal = g.goal

    def ours():
        return astar(g, heuristic_cls(g))

    def networkx():
        return nx.astar_path(G, g.start, goal, heuristic=lambda a, _b: h(a), weight="weight")

    def rustworkx():
        return rx.astar_shortest_path(R, g.start, lambda n: n == goal, float, h)

    r = ours()
    for other in (networkx(), list(rustworkx())):
        assert abs(g.path_length(other) - r.cost) < 1e-6, label
    ours_t, nx_t, rx_t = side_by_side([ours, networkx, rustworkx], rounds=rounds)
    ours_s, nx_s, rx_s = ours_t.min, nx_t.min, rx_t.min
    print(
        f"{label:<16} {g.num_nodes:>8} {r.stats.expansions:>8} {ours_s:>9.5f} {ours_t.max / ours_s:>9.2f} "
        f"{nx_s:>9.4f} {rx_s:>9.4f} {nx_s / ours_s:>8.1f}x {rx_s / ours_s:>8.1f}x "
        f"{nx_t.median / ours_t.median:>9.1f}x"
    )
    return nx_s / ours_s


class _Chebyshev:
    """max(|dx|, |dy|): pyastar2d's heuristic for diagonal moves of cost 1."""

    name = "chebyshev"
    default_schedule = "eager"

    def __init__(self, g):
        self.g = g

    def evaluate(self, nodes):  # as the octile heuristic reads the graph: contiguous columns
        (x, y), goal, nodes = self.g.columns, self.g.goal, np.asarray(nodes)
        return np.maximum(np.abs(x[nodes] - x[goal]), np.abs(y[nodes] - y[goal]))

    def stats(self):
        return HeuristicStats()


def _pyastar_graph(env, free):
    """pyastar2d's model as one of our graphs: 8 moves between free cells, corners cut, cost 1."""
    ids = np.full(free.shape, -1, dtype=np.int64)
    ids[free] = np.arange(int(free.sum()))
    rows, cols = np.nonzero(free)
    points = np.column_stack((cols, rows)).astype(float)  # (x, y) = (column, row)
    pairs = []
    h, w = free.shape
    for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
        i0, i1, j0, j1 = max(0, -di), h - max(0, di), max(0, -dj), w - max(0, dj)
        a, b = ids[i0:i1, j0:j1], ids[i0 + di : i1 + di, j0 + dj : j1 + dj]
        ok = (a >= 0) & (b >= 0)
        pairs.append(np.column_stack((a[ok], b[ok])))
    edges = np.sort(np.concatenate(pairs), axis=1)
    start = int(ids[int(env.start[1]), int(env.start[0])])
    goal = int(ids[int(env.goal[1]), int(env.goal[0])])
    g = Graph(env=env, config=GraphConfig(kind="grid8"), points=points, edges=edges, start=start, goal=goal)
    g.__dict__["weights"] = np.ones(len(edges))  # every move costs 1, as in pyastar2d
    return g


def compare_pyastar(label, env, free, rounds):
    g = _pyastar_graph(env, free)
    weights = np.where(free, 1.0, np.inf).astype(np.float32)
    start, goal = (int(env.start[1]), int(env.start[0])), (int(env.goal[1]), int(env.goal[0]))

    def ours():
        return astar(g, _Chebyshev(g))

    def theirs():
        return pyastar2d.astar_path(weights, start, goal, allow_diagonal=True)

    r = ours()
    assert abs(r.cost - (len(theirs()) - 1)) < 1e-9, label  # both optimal: the same number of moves
    ours_s, pa_s = (t.min for t in side_by_side([ours, theirs], rounds=rounds))
    n = r.stats.expansions
    print(
        f"{label:<16} {n:>8} {ours_s:>9.4f} {pa_s:>9.4f} {1e6 * ours_s / n:>9.3f} "
        f"{1e6 * pa_s / n:>9.3f} {ours_s / pa_s:>8.2f}x"
    )
    return ours_s / pa_s


FIRST_PLAN = """
import time
t0 = time.perf_counter()
from qiskit_astar import generate_scenario, plan
t1 = time.perf_counter()
env = generate_scenario("30-35", seed=0)
plan(env, planner="euclidean")
t2 = time.perf_counter()
plan(env, planner="euclidean")
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def first_plan(runs=3):
    """Import, first plan and warm plan of a new process (best of ``runs`` processes)."""
    best = None
    for _ in range(runs):
        wall = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", FIRST_PLAN], capture_output=True, text=True, check=True)
        wall = time.perf_counter() - wall
        times = (wall, *map(float, out.stdout.split()))
        best = times if best is None or times[0] < best[0] else best
    wall, imp, first, warm = best
    print(
        f"new process, 30-35 euclidean: {wall:.2f} s in all; import qiskit_astar {imp:.2f} s, first plan "
        f"{first:.3f} s, the same plan warm {warm:.3f} s: the first plan pays {first - warm:.3f} s "
        "(numba's cache loaded)"
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--maze-problems", type=int, default=4)
    args = ap.parse_args()
    print(
        f"{'problem':<16} {'nodes':>8} {'expanded':>8} {'ours s':>9} {'max/min':>9} {'nx s':>9} {'rx s':>9} "
        f"{'nx/ours':>9} {'rx/ours':>9} {'nx/ours md':>10}"
    )
    print("(the min over rounds of the mean per call; max/min: our spread over rounds; md: of the medians)")
    for name in SCENARIOS:
        g = build_graph(generate_scenario(name, seed=0), GraphConfig())
        compare(name, g, EuclideanHeuristic, 9)
    maze = MOVINGAI / "maze512-32-9.map"
    problems = load_movingai_scen(f"{maze}.scen")
    env = load_movingai_map(maze)
    base = build_graph(env, GraphConfig(kind="grid8"))
    picks = [
        problems[i]
        for i in np.linspace(len(problems) // 2, len(problems) - 1, args.maze_problems).astype(int)
    ]
    ratios = []
    for prob in picks:
        g = base.with_endpoints(prob.start, prob.goal)
        ratios.append(compare(f"maze512 b{prob.bucket}", g, OctileHeuristic, 2))
    print(f"maze512: networkx / ours {min(ratios):.1f}-{max(ratios):.1f}x (target >= 20x)")
    if pyastar2d is not None:
        print("\npyastar2d's cost model (moves cost 1, corners cut, Chebyshev heuristic), same problems:")
        print(
            f"{'problem':<16} {'expanded':>8} {'ours s':>9} {'pyastar s':>9} {'ours us/e':>9} "
            f"{'pa us/e':>9} {'ours/pa':>9}"
        )
        cells = base.points.astype(int)  # our grid8 vertices: the free cells, (x, y) = (column, row)
        grid = np.zeros((cells[:, 1].max() + 1, cells[:, 0].max() + 1), dtype=bool)
        grid[cells[:, 1], cells[:, 0]] = True
        slow = [
            compare_pyastar(f"maze512 b{p.bucket}", env.replace(start=p.start, goal=p.goal), grid, 3)
            for p in picks
        ]
        print(f"maze512: ours / pyastar2d {min(slow):.2f}-{max(slow):.2f}x per expansion (target <= 1.5x)")
    else:
        print("\npyastar2d is not installed: pip install pyastar2d for its columns")
    print()
    first_plan()


if __name__ == "__main__":
    main()
