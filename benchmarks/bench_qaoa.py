"""QAOA-A* on 30-35 (seed 0): cold and warm parameter cache, lazy and eager, against the
naive way (build, transpile and run one circuit per heuristic call, as a PennyLane qnode per
node would), all on the same problem in one run. Ratios > 1 mean the batched way is faster.

    python benchmarks/bench_qaoa.py [--backend aer] [--scenario 30-35]
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np
from qiskit import transpile
from qiskit_aer import AerSimulator

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.backends import get_backend
from qiskit_astar.heuristics import HeuristicStats, find_parameters
from qiskit_astar.models import QAOAConfig, QAOAModel
from qiskit_astar.search import astar


class NaiveQAOA:
    """The same heuristic values, one freshly bound, transpiled and run circuit per node."""

    name = "qaoa-naive"
    default_schedule = "lazy"

    def __init__(self, graph, params, config):
        self.graph, self.params = graph, params
        self.model = QAOAModel(graph, config)
        self.sim = AerSimulator(method="statevector")
        self.alpha = config.alpha
        self.jobs = 0

    def evaluate(self, nodes):
        out = []
        for n in nodes:
            if n == self.graph.goal:
                out.append(0.0)
                continue
            row = self.model.rows([n], self.params.gamma, self.params.beta)[0]
            qc = self.model.template.assign_parameters(row)  # a new circuit per call
            qc.save_statevector()
            sv = np.asarray(self.sim.run(transpile(qc, self.sim)).result().get_statevector())
            self.jobs += 1
            probs = np.abs(sv) ** 2
            z = probs @ (1 - 2 * ((np.arange(256)[:, None] >> np.arange(8)) & 1))
            out.append((1 + self.alpha * np.abs(z).sum()) * self.graph.distances_to_goal([n])[0])
        return np.array(out)

    def stats(self):
        return HeuristicStats(jobs=self.jobs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--backend", default="aer")
    ap.add_argument("--scenario", default="30-35")
    args = ap.parse_args()
    env = generate_scenario(args.scenario, seed=0)
    graph = build_graph(env)
    cache = tempfile.TemporaryDirectory()  # never the user's cache; removed at exit
    opts = {"backend": args.backend, "cache_dir": cache.name}
    rows = []
    for label, eager in (
        ("cold cache, lazy", False),
        ("warm cache, lazy", False),
        ("warm cache, eager", True),
    ):
        r = plan(env, planner="qaoa", graph=graph, schedule="eager" if eager else "lazy", **opts)
        rows.append((label, r))
    with tempfile.TemporaryDirectory() as cold:
        cold_eager = plan(
            env, planner="qaoa", graph=graph, schedule="eager", backend=args.backend, cache_dir=cold
        )
    rows.insert(1, ("cold cache, eager", cold_eager))
    model = QAOAModel(graph, QAOAConfig())
    with get_backend(args.backend, reference=model, cache_dir=cache.name) as backend:
        params, _ = find_parameters(model, backend)
    naive = NaiveQAOA(graph, params, model.config)
    t = time.perf_counter()
    res = astar(graph, naive, schedule="lazy")
    naive_s = time.perf_counter() - t
    ref = rows[2][1]
    assert abs(res.cost - ref.length) < 1e-9, (res.cost, ref.length)
    print(f"QAOA-A* on {args.scenario} seed 0, backend {args.backend}; paper: 169.69 s")
    print(
        f"{'run':<22} {'seconds':>8} {'jobs':>6} {'circuits':>9} {'length':>8} {'optimal':>8} {'vs naive':>9}"
    )
    for label, r in rows:
        print(
            f"{label:<22} {r.seconds.total:>8.3f} {r.jobs:>6} {r.circuits:>9} {r.length:>8.3f} "
            f"{r.optimal_length:>8.3f} {naive_s / r.seconds.total:>8.1f}x"
        )
    print(
        f"{'naive, one circuit/node':<22} {naive_s:>8.3f} {naive.jobs:>6} {naive.jobs:>9} "
        f"{res.cost:>8.3f} {ref.optimal_length:>8.3f} {1:>8.1f}x"
    )
    print(
        f"warm-cache search time (heuristic + search, reference optima excluded): "
        f"lazy {rows[2][1].seconds.heuristic + rows[2][1].seconds.search:.3f} s, "
        f"eager {rows[3][1].seconds.heuristic + rows[3][1].seconds.search:.3f} s"
    )


if __name__ == "__main__":
    main()
