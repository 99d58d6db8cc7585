"""CQRW-A* on 30-35 (seed 0): exact, aer (one batched job) and aer-shots, against the naive way
(build a PauliEvolutionGate circuit for each heuristic call, transpile it and run it), on
the same problem in one run. Ratios > 1 mean the batched way is faster. Paper: 515.52 s.

    python benchmarks/bench_cqrw.py [--scenario 30-35] [--naive-calls 40 | --naive-full]

The naive A* run takes about 10 minutes on 30-35 (1.1 s per call); by default the naive way
is timed on the first 40 heuristic calls of that run and its total is extrapolated (and
labelled so). ``--naive-full`` runs the whole naive search.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np
from qiskit import QuantumCircuit, transpile
from qiskit.circuit.library import PauliEvolutionGate
from qiskit.quantum_info import SparsePauliOp
from qiskit.synthesis import SuzukiTrotter
from qiskit_aer import AerSimulator

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.backends import ExactBackend
from qiskit_astar.heuristics import CQRWHeuristic, HeuristicStats
from qiskit_astar.models import CQRWConfig, CQRWModel
from qiskit_astar.search import astar


class NaiveCQRW(CQRWHeuristic):
    """The same heuristic, one circuit built, transpiled and run per node and call."""

    name = "cqrw-naive"
    default_schedule = "lazy"

    def __init__(self, graph):
        model = CQRWModel(graph, CQRWConfig())
        super().__init__(model, ExactBackend(model))
        self.sim = AerSimulator(method="statevector")
        self.jobs = 0
        cfg = self.config
        self._synth = SuzukiTrotter(order=2, reps=cfg.steps)

    def evaluate(self, nodes):
        g, cfg, model = self.graph, self.config, self.model
        dgoal = g.distances_to_goal()
        out = []
        for n in nodes:
            if n == g.goal:
                out.append(0.0)
                continue
            (ham,), (loc,) = model.hamiltonians([n])
            op = SparsePauliOp.from_operator(ham)
            qc = QuantumCircuit(cfg.qubits)
            qc.append(PauliEvolutionGate(op, time=cfg.time, synthesis=self._synth), range(cfg.qubits))
            qc.save_probabilities(label="p")
            probs = self.sim.run(transpile(qc, self.sim)).result().data(0)["p"]
            self.jobs += 1
            p = probs[: len(loc)]
            hit = np.flatnonzero(loc == g.goal)
            p_goal = p[hit[0]] if len(hit) else float(np.sum(p / (1 + dgoal[loc])))
            out.append(cfg.alpha / max(p_goal, 1e-12) + (1 - cfg.alpha) * dgoal[n])
        return np.array(out)

    def stats(self):
        return HeuristicStats(jobs=self.jobs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="30-35")
    ap.add_argument("--naive-calls", type=int, default=40)
    ap.add_argument("--naive-full", action="store_true")
    args = ap.parse_args()
    cache = tempfile.TemporaryDirectory()  # the transpile cache: never the user's; removed at exit
    os.environ["QISKIT_ASTAR_CACHE_DIR"] = cache.name
    env = generate_scenario(args.scenario, seed=0)
    graph = build_graph(env)
    runs = []
    for label, backend, eager in (
        ("exact (ideal walk)", "exact", True),
        ("aer, eager", "aer", True),
        ("aer-shots 1024, eager", "aer-shots", True),
    ):
        r = plan(env, planner="cqrw", graph=graph, schedule="eager" if eager else "lazy", backend=backend)
        runs.append((label, r, r.seconds.heuristic + r.seconds.search))
    naive = NaiveCQRW(graph)
    lazy = plan(env, planner="cqrw", graph=graph, schedule="lazy", backend="exact")
    calls = lazy.heuristic_evaluations
    if args.naive_full:
        t = time.perf_counter()
        res_cost = astar(graph, naive, schedule="lazy").cost
        naive_s = time.perf_counter() - t
        naive_label = "naive, 1 circuit per call"
    else:
        sample = list(lazy.path_nodes) + list(range(graph.num_nodes))
        sample = list(dict.fromkeys(n for n in sample if n != graph.goal))[: args.naive_calls]
        t = time.perf_counter()
        naive.evaluate(sample)
        naive_s = (time.perf_counter() - t) / len(sample) * calls
        res_cost = lazy.length
        naive_label = f"naive (extrap. {len(sample)}->{calls})"
    aer_s = runs[1][2]
    print(
        f"CQRW-A* on {args.scenario} seed 0; paper: 515.52 s. Seconds are heuristic + search "
        "(graph and reference optima excluded)."
    )
    print(
        f"{'run':<26} {'seconds':>8} {'jobs':>5} {'circuits':>8} {'length':>8} {'optimal':>8} "
        f"{'trotter':>8} {'naive/this':>10}"
    )
    for label, r, s in runs:
        print(
            f"{label:<26} {s:>8.3f} {r.jobs:>5} {r.circuits:>8} {r.length:>8.3f} "
            f"{r.optimal_length:>8.3f} {r.stats.trotter_error:>8.4f} {naive_s / s:>9.1f}x"
        )
    print(
        f"{naive_label:<26} {naive_s:>8.3f} {calls:>5} {calls:>8} "
        f"{res_cost:>8.3f} {runs[0][1].optimal_length:>8.3f} {'':>8} {1:>9.1f}x"
    )
    print(
        f"aer / exact: {aer_s / runs[0][2]:.1f}x slower; per heuristic call: batched aer "
        f"{aer_s / max(runs[1][1].circuits, 1) * 1e3:.2f} ms, naive {naive_s / calls * 1e3:.1f} ms "
        f"({naive_s / calls / (aer_s / max(runs[1][1].circuits, 1)):.0f}x)"
    )


if __name__ == "__main__":
    main()
