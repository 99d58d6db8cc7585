"""The paper's costs against ours, measured in one run, as ratios.

For QAOA-A* and CQRW-A* on 30-35 (seed 0): the batched template against naive per-node
circuits (build, transpile, run one circuit per heuristic call; timed on a sample of calls
and extrapolated to the lazy search's call count, as labelled), aer against exact, and
aer-shots against aer. Then a whole reproduction (six scenarios, one seed, aer): our total
time of the quantum planners against the paper's tables' times for the same planners and
scenarios.

    python benchmarks/bench_paper.py [--naive-calls 20]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.backends import BackendConfig, ExactBackend
from qiskit_astar.experiments import ReproductionSettings, reproduce
from qiskit_astar.experiments.report import PAPER_RESULTS
from qiskit_astar.heuristics import find_parameters
from qiskit_astar.models import QAOAConfig, QAOAModel

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_cqrw import NaiveCQRW
from bench_qaoa import NaiveQAOA


def timed_plan(env, graph, planner, backend, shots=None):
    with tempfile.TemporaryDirectory() as cache:
        r = plan(
            env,
            planner=planner,
            graph=graph,
            backend=BackendConfig(name=backend, shots=shots, cache_dir=cache),
            cache_dir=cache,
        )
    return r.seconds.total - r.seconds.reference, r


def naive_seconds(env, graph, planner, calls_sample):
    lazy = plan(env, planner=planner, graph=graph, schedule="lazy", backend="exact", use_cache=False)
    if planner == "qaoa":
        model = QAOAModel(graph, QAOAConfig())
        params, _ = find_parameters(model, ExactBackend(model))
        naive = NaiveQAOA(graph, params, model.config)
    else:
        naive = NaiveCQRW(graph)
    sample = [n for n in dict.fromkeys([*lazy.path_nodes, *range(graph.num_nodes)]) if n != graph.goal][
        :calls_sample
    ]
    t = time.perf_counter()
    naive.evaluate(sample)
    return (time.perf_counter() - t) / len(sample) * lazy.heuristic_evaluations, lazy


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--naive-calls", type=int, default=20)
    args = ap.parse_args()
    env = generate_scenario("30-35", seed=0)
    graph = build_graph(env)
    print("30-35 seed 0: seconds per plan (reference optima excluded), cold caches")
    print(
        f"{'planner':<8} {'exact':>8} {'aer':>8} {'aer-shots':>10} {'naive*':>9} "
        f"{'aer/exact':>10} {'shots/aer':>10} {'naive/aer':>10}"
    )
    for planner in ("qaoa", "cqrw"):
        exact_s, _ = timed_plan(env, graph, planner, "exact")
        aer_s, _ = timed_plan(env, graph, planner, "aer")
        shots_s, _ = timed_plan(env, graph, planner, "aer-shots", 1024)
        naive_s, _ = naive_seconds(env, graph, planner, args.naive_calls)
        print(
            f"{planner:<8} {exact_s:>8.3f} {aer_s:>8.3f} {shots_s:>10.3f} {naive_s:>9.1f} "
            f"{aer_s / exact_s:>9.1f}x {shots_s / aer_s:>9.1f}x {naive_s / aer_s:>9.1f}x"
        )
    print(f"* naive: {args.naive_calls} calls timed, extrapolated to the lazy search's calls")
    t = time.perf_counter()
    with tempfile.TemporaryDirectory() as cache:
        cells = reproduce(
            ReproductionSettings(
                scenarios=("20-17", "20-30", "20-35", "30-17", "30-30", "30-35"),
                seeds=(0,),
                backend=BackendConfig(name="aer", cache_dir=cache),
                cache_dir=cache,
            )
        )
    wall = time.perf_counter() - t
    pairs = [(c.scenario, p) for c in cells for p in ("qaoa", "cqrw")]
    quantum = sum(c.planners[p].seconds for c in cells for p in ("qaoa", "cqrw"))
    paper = sum(PAPER_RESULTS[pair][1] for pair in pairs)  # its tables' times for the same work
    print(
        f"reproduction, 6 scenarios x 1 seed on aer: {wall:.1f} s wall; quantum planners "
        f"{quantum:.1f} s against the paper's {paper:.2f} s for the same planners and scenarios: "
        f"{paper / quantum:.0f}x faster"
    )


if __name__ == "__main__":
    main()
