"""QAOA-A*'s device error on a fake device with each mitigation, side by side on the same nodes.

Device error is |h_device - h_exact| / d(n, g) (the heuristic's error in units of the distance to
the goal, as plans report it), over the first ``--nodes`` nodes the exact frontier search
evaluates, with the hardware preset (p = 1, flag synthesis) and the QAOA parameters found on
the exact model. Each line: the mitigation, shots per circuit, the circuits and shots it ran
(calibration included), the wall time, and the device error's max and mean, next to the h/d
spread of the exact heuristic over the same nodes (what the device error must stay below for
the heuristic's ordering to survive).

    python benchmarks/bench_mitigation.py [--scene 30-35] [--nodes 8] [--device FakeFez]
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from qiskit_astar import astar, build_graph, generate_scenario
from qiskit_astar.backends import ExactBackend, get_backend
from qiskit_astar.planner import get_planner

RUNS = [("none", 256), ("readout", 256), ("zne", 256), ("both", 256), ("both", 4096), ("both", 16384)]


class _Recording:
    def __init__(self, h):
        self.h, self.name, self.default_schedule, self.seen = h, h.name, h.default_schedule, []

    def evaluate(self, nodes):
        self.seen.extend(int(v) for v in nodes)
        return self.h.evaluate(nodes)

    def stats(self):
        return self.h.stats()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="30-35")
    ap.add_argument("--nodes", type=int, default=8)
    ap.add_argument("--device", default="FakeFez")
    args = ap.parse_args()
    warnings.simplefilter("ignore", UserWarning)
    graph = build_graph(generate_scenario(args.scene, seed=0))
    spec = get_planner("qaoa")
    config = spec.make_config("hardware")
    model = spec.model(graph, config)
    exact = _Recording(spec.build(model, ExactBackend(model), seed=0, cache=None))
    astar(graph, exact, schedule="frontier", batch_rows=48)
    nodes = np.array([v for v in exact.seen if v != graph.goal][: args.nodes])
    d = graph.distances_to_goal(nodes)
    ideal = exact.h.evaluate(nodes)
    ratio = ideal / d
    print(
        f"{args.scene}, QAOA-A* hardware preset on fake:{args.device}, {len(nodes)} nodes; "
        f"h/d of the exact heuristic: spread (std) {ratio.std():.4f}, "
        f"range {ratio.min():.3f}-{ratio.max():.3f}"
    )
    head = ("mitigation", "shots", "circuits", "all shots", "s", "max err", "mean err")
    print(f"{head[0]:<10} " + " ".join(f"{h:>9}" for h in head[1:]))
    for kind, shots in RUNS:
        with get_backend(f"fake:{args.device}", shots=shots, mitigation=kind) as be:
            h = spec.build(model, be, seed=0, cache=None)
            t = time.perf_counter()
            values = h.evaluate(nodes)
            seconds = time.perf_counter() - t
            used = be.usage
        err = np.abs(values - ideal) / d
        print(
            f"{kind:<10} {shots:>9} {used.circuits:>9} {used.shots:>9} {seconds:>9.1f} "
            f"{err.max():>9.4f} {err.mean():>9.4f}"
        )


if __name__ == "__main__":
    main()
