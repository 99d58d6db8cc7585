"""Cold start of the command line, side by side with the import of what any planner needs.

    python benchmarks/bench_cold_start.py [--repeats 5] [--against DIR]

Each command runs in a fresh process, interleaved with the baseline (``import numpy, scipy,
shapely``) so that both see the same machine; prints min / median / max seconds and the ratio
of the medians, and whether the command imported Qiskit. ``--against DIR`` times another
checkout's commands in the same rounds (a before/after of a change).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

from _timing import Spread  # benchmarks/_timing.py, beside this script

BASELINE = [sys.executable, "-c", "import numpy, scipy.sparse, scipy.optimize, shapely"]
CLI = [sys.executable, "-m", "qiskit_astar.cli"]
COMMANDS = {
    "--version": [*CLI, "--version"],
    "--help": [*CLI, "--help"],
    "backends": [*CLI, "backends"],
    "plan 20-17 euclidean": [*CLI, "plan", "--scenario", "20-17", "--planner", "euclidean"],
}
TARGETS = {"--version": 1.5, "plan 20-17 euclidean": 3.0}
"""The ratios the command line aims at (the others: no Qiskit)."""
PROBE = """import runpy, sys
sys.argv = {argv!r}
try:
    runpy.run_module("qiskit_astar.cli", run_name="__main__")
except SystemExit:
    pass
print("QISKIT" if "qiskit" in sys.modules else "NOQISKIT", file=sys.stderr)
"""


def _seconds(cmd: list[str], tree: str | None = None) -> float:
    """Wall time of ``cmd`` in a fresh process; with ``tree``, run from that checkout (its
    package first on the path) instead of this one."""
    env = None if tree is None else {**os.environ, "PYTHONPATH": tree}
    t = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tree, env=env, check=False)
    return time.perf_counter() - t


def _imports_qiskit(argv: list[str]) -> bool:
    code = PROBE.format(argv=["qiskit-astar", *argv[len(CLI) :]])
    err = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False).stderr
    return "NOQISKIT" not in err


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument(
        "--against", metavar="DIR", help="another checkout (e.g. a git worktree of main), timed beside"
    )
    args = ap.parse_args()
    trees = {"": None, **({"against": args.against} if args.against else {})}
    if args.against:
        print(f"against: {args.against}")
    for cmd in COMMANDS.values():  # numba's cache, the OS's file cache: warm, as on a second run
        for tree in trees.values():
            _seconds(cmd, tree)
    for name, cmd in COMMANDS.items():
        base, runs = [], {k: [] for k in trees}
        for _ in range(args.repeats):
            base.append(_seconds(BASELINE))
            for k, tree in trees.items():
                runs[k].append(_seconds(cmd, tree))
        baseline = Spread(tuple(base)).median
        for k, seconds in runs.items():
            mine = Spread(tuple(seconds))
            print(
                f"{name + (f' ({k})' if k else ''):32} {mine.text('.2f')} s (min / median / max); "
                f"baseline median {baseline:.2f} s; ratio {mine.median / baseline:.1f}x"
                + (f" (target {TARGETS[name]:.1f}x)" if name in TARGETS and not k else "")
                + (f"; imports Qiskit: {'yes' if _imports_qiskit(cmd) else 'no'}" if not k else "")
            )


if __name__ == "__main__":
    main()
