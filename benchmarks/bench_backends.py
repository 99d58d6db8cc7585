"""The batched backend path against one job per row and against qiskit's StatevectorEstimator.

Random parametric template: 8 qubits, 40 parameters, 8 Z_j observables. Times are per row,
measured in one run; ratios > 1 mean the batched path is faster.

    python benchmarks/bench_backends.py [--rows 1000] [--single-rows 100]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from qiskit.primitives import StatevectorEstimator
from qiskit.quantum_info import SparsePauliOp

from qiskit_astar.backends import get_backend

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_backends import random_template

Z8 = [SparsePauliOp("I" * (7 - j) + "Z" + "I" * j) for j in range(8)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1000)
    ap.add_argument("--single-rows", type=int, default=100)
    ap.add_argument("--device", default="CPU")
    args = ap.parse_args()
    qc = random_template()
    rows = np.random.default_rng(1).uniform(-np.pi, np.pi, (args.rows, 40))
    aer = get_backend("aer", disk_cache=False, device=args.device)
    aer.expectation_values(qc, rows[:2], Z8)  # transpile once, outside the timing
    t = time.perf_counter()
    batched = aer.expectation_values(qc, rows, Z8).values
    batched_s = (time.perf_counter() - t) / len(rows)
    jobs_before = aer.usage.jobs
    t = time.perf_counter()
    single = np.concatenate(
        [aer.expectation_values(qc, rows[i : i + 1], Z8).values for i in range(args.single_rows)]
    )
    single_s = (time.perf_counter() - t) / args.single_rows
    assert aer.usage.jobs - jobs_before == args.single_rows
    np.testing.assert_allclose(single, batched[: args.single_rows], atol=1e-10)
    est = StatevectorEstimator()
    t = time.perf_counter()
    sv = est.run([(qc, Z8, rows[: args.single_rows, None, :])]).result()[0].data.evs
    sv_s = (time.perf_counter() - t) / args.single_rows
    np.testing.assert_allclose(sv, batched[: args.single_rows], atol=1e-10)
    sh = get_backend("aer-shots", shots=1024, disk_cache=False, device=args.device)
    sh.expectation_values(qc, rows[:2], Z8)
    t = time.perf_counter()
    sh.expectation_values(qc, rows, Z8)
    shots_s = (time.perf_counter() - t) / len(rows)
    print(f"{'path':<42} {'ms/row':>9} {'ratio':>8}")
    print(f"{'aer batched (1 job, ' + str(len(rows)) + ' rows)':<42} {batched_s * 1e3:>9.3f} {1:>7.1f}x")
    print(f"{'aer one job per row':<42} {single_s * 1e3:>9.3f} {single_s / batched_s:>7.1f}x")
    print(f"{'qiskit StatevectorEstimator':<42} {sv_s * 1e3:>9.3f} {sv_s / batched_s:>7.1f}x")
    print(f"{'aer-shots batched, 1024 shots':<42} {shots_s * 1e3:>9.3f} {shots_s / batched_s:>7.1f}x")


if __name__ == "__main__":
    main()
