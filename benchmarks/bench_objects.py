"""QAOA-A* and CQRW-A* on 30-35 (seed 0) through each kind of Qiskit object, beside the exact
backend: the path, its length, expansions, rows, jobs, shots, time and device error.

    python benchmarks/bench_objects.py [--scenario 30-35] [--quick]

``--quick`` leaves out the slow objects (StatevectorEstimator on QAOA, GenericBackendV2's
noisy simulation). StatevectorEstimator on CQRW-A*'s default walk is never run: it simulates
each (row, observable) pair apart, and the walk's probabilities take 16 Z-string observables of
a 3,387-gate circuit (the last line prints the cost of a row); Aer's EstimatorV2 is the estimator
to use there.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings

from qiskit.primitives import StatevectorEstimator, StatevectorSampler
from qiskit.providers.fake_provider import GenericBackendV2
from qiskit_aer import AerSimulator
from qiskit_aer.primitives import EstimatorV2, SamplerV2

from qiskit_astar import build_graph, generate_scenario, get_backend, plan
from qiskit_astar.models import CQRWConfig, CQRWModel


def objects(quick: bool, planner: str, preset: str):
    yield "StatevectorSampler(seed=1)", StatevectorSampler(seed=1)
    if not (planner == "cqrw" and preset == "default") and not (quick and planner == "qaoa"):
        yield "StatevectorEstimator()", StatevectorEstimator()
    yield "qiskit_aer EstimatorV2()", EstimatorV2()
    yield "qiskit_aer SamplerV2(seed=1)", SamplerV2(seed=1)
    yield "AerSimulator()", AerSimulator()
    if not quick or preset == "hardware":
        yield "GenericBackendV2(16, seed=3)", GenericBackendV2(num_qubits=16, seed=3)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="30-35")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    warnings.simplefilter("ignore", UserWarning)  # Aer: GenericBackendV2 has no T1/T2
    env = generate_scenario(args.scenario, seed=0)
    graph = build_graph(env)
    print(f"{args.scenario} seed 0, knn graph, {graph.num_nodes} nodes")
    head = ["planner", "preset", "backend", "length", "same path as exact", "expanded", "rows", "jobs"]
    head += ["shots", "s", "device error max"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    with tempfile.TemporaryDirectory() as cache:
        for planner, preset in (("qaoa", "default"), ("cqrw", "default"), ("cqrw", "hardware")):
            exact = plan(env, planner=planner, preset=preset, graph=graph, backend="exact", cache_dir=cache)
            print(
                f"| {planner} | {preset} | exact | {exact.length:.4f} | - | {exact.expansions} | "
                f"{exact.heuristic_evaluations} | 0 | 0 | {exact.seconds.total:.2f} | - |"
            )
            for label, obj in objects(args.quick, planner, preset):
                t = time.perf_counter()
                r = plan(env, planner=planner, preset=preset, graph=graph, backend=obj, cache_dir=cache)
                err = r.stats.device_error["max"]
                same = r.path_nodes == exact.path_nodes
                print(
                    f"| {planner} | {preset} | {label} | {r.length:.4f} | {same} | "
                    f"{r.expansions} | {r.circuits} | {r.jobs} | {r.shots} | {time.perf_counter() - t:.2f} | "
                    f"{err:.2g} |",
                    flush=True,
                )
    # why StatevectorEstimator is left out of CQRW-A*'s default walk: its cost per row
    model = CQRWModel(graph, CQRWConfig())
    rows = model.rows(graph.reachable[:2])
    runner = get_backend(StatevectorEstimator(), disk_cache=False)
    runner.transpiled(model.template)
    t = time.perf_counter()
    runner.probabilities(model.template, rows)
    print(f"StatevectorEstimator, CQRW-A* default walk: {(time.perf_counter() - t) / len(rows):.2f} s a row")


if __name__ == "__main__":
    main()
