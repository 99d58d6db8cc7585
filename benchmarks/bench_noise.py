"""Noisy simulation of a fake device: the runtime's local testing mode against the compacted
fast path (the ISA circuit on its active qubits, the device's noise restricted to them), side
by side in one run on the same rows, with a two-sample chi-square test of their agreement.

    python benchmarks/bench_noise.py [--device FakeFez] [--rows 8] [--shots 256] [--planner qaoa]

Rows: the first nodes of 30-35 (seed 0) with the hardware preset. Each path's time includes
its first job (noise model and simulator set-up), as a plan pays it; the fast path's includes
the transpile too (the runtime's then reads it from the cache).
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from qiskit_aer import AerSimulator
from qiskit_ibm_runtime import fake_provider
from scipy.stats import chi2

from qiskit_astar import build_graph, generate_scenario
from qiskit_astar.backends import Runner, TranspileCache
from qiskit_astar.backends.base import bind_columns
from qiskit_astar.backends.compact import AER_OPTIONS, compact
from qiskit_astar.backends.compile import TargetCompiler
from qiskit_astar.backends.device import device_executor
from qiskit_astar.planner import PLANNERS


def chi_square(a: np.ndarray, b: np.ndarray, shots: int) -> tuple[float, int]:
    """Two-sample chi-square statistic and degrees of freedom over all rows (equal shots)."""
    stat, dof = 0.0, 0
    for p, q in zip(a * shots, b * shots, strict=True):
        keep = (p + q) > 0
        stat += float(np.sum((p[keep] - q[keep]) ** 2 / (p[keep] + q[keep])))
        dof += int(keep.sum()) - 1
    return stat, dof


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="FakeFez")
    ap.add_argument("--rows", type=int, default=8)
    ap.add_argument("--shots", type=int, default=256)
    ap.add_argument("--planner", default="qaoa", choices=["qaoa", "cqrw"])
    args = ap.parse_args()
    warnings.simplefilter("ignore", UserWarning)
    graph = build_graph(generate_scenario("30-35", seed=0))
    spec = PLANNERS[args.planner]
    model = spec.model(graph, spec.make_config("hardware"))
    nodes = np.arange(args.rows)
    rows = model.rows(nodes, [0.4], [0.3]) if args.planner == "qaoa" else model.rows(nodes)
    compiler = TargetCompiler(getattr(fake_provider, args.device)())  # the same ISA circuit for both ...
    runners = {  # ... and other seeds: two independent samples for the chi-square
        kind: Runner(
            device_executor(compiler, name=args.device, kind=kind, shots=args.shots),
            compiler,
            shots=args.shots,
            seed=seed,
            cache=TranspileCache(False),
        )
        for kind, seed in (("fake", 0), ("ibm", 1))  # the compacted sampler, local testing mode
    }
    fast, runtime = runners["fake"], runners["ibm"]
    t = time.perf_counter()  # the fast path's set-up (transpile, compaction, noise model) included
    isa = fast.transpiled(model.template, measured=True)
    a = fast.probabilities(model.template, rows).values
    fast_s = time.perf_counter() - t
    t = time.perf_counter()
    fast.probabilities(model.template, rows)
    again_s = time.perf_counter() - t
    t = time.perf_counter()
    b = runtime.probabilities(model.template, rows).values
    runtime_s = time.perf_counter() - t
    stat, dof = chi_square(a, b, args.shots)
    two = sum(len(i.qubits) == 2 for i in isa.data if i.operation.name != "barrier")
    where = f"{args.planner} hardware preset on {args.device}"
    print(f"{where}: {args.rows} rows x {args.shots} shots, ISA {two} two-qubit gates")
    print(f"local testing mode   {runtime_s:8.2f} s")
    print(
        f"compacted fast path  {fast_s:8.2f} s (transpile and set-up included; the next job {again_s:.2f} s)"
    )
    print(f"ratio                {runtime_s / fast_s:8.2f}x")
    print(f"agreement: chi-square {stat:.1f} on {dof} degrees of freedom, p = {chi2.sf(stat, dof):.3f}")
    # the compacted circuit on each of Aer's methods, with Aer's defaults, with fusion alone (the
    # previous choice) and with the options Compacted uses
    compacted = compact(isa, fast.target, fast.name)
    values = bind_columns(model.template, compacted.circuit, rows)
    binds = [{p: values[:, j] for j, p in enumerate(compacted.circuit.parameters)}]
    for method in ("statevector", "density_matrix"):
        seconds = {}
        for label, options in (
            ("Aer's defaults", {}),
            ("fusion from 1 qubit", {"fusion_threshold": 1}),
            ("Compacted's options", AER_OPTIONS[method]),
        ):
            sim = AerSimulator(noise_model=compacted.noise_model, method=method, **options)
            for shots in sorted({args.shots, 1024}):
                t = time.perf_counter()
                sim.run(compacted.circuit, parameter_binds=binds, shots=shots, seed_simulator=0).result()
                seconds[label, shots] = per_row = (time.perf_counter() - t) / len(rows)
                what = f"{len(compacted.qubits)} qubits, {method}, {label}, {shots} shots"
                print(f"  {what}: {per_row:.4f} s a row")
        for shots in sorted({args.shots, 1024}):
            ratio = seconds["fusion from 1 qubit", shots] / seconds["Compacted's options", shots]
            print(f"  {method}, {shots} shots: Compacted's options {ratio:.2f}x faster than fusion alone")
    print(f"  chosen at {args.shots} shots: {compacted.method(args.shots)}")


if __name__ == "__main__":
    main()
