"""Cold start of the command line, side by side with the import of what any planner needs.

    python benchmarks/bench_cold_start.py [--repeats 5]

Each command runs in a fresh process, interleaved with the baseline (``import numpy, scipy,
shapely``) so that both see the same machine; prints min / median / max seconds and the ratio
of the medians, and whether the command imported Qiskit.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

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


def _seconds(cmd: list[str]) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t


def _imports_qiskit(argv: list[str]) -> bool:
    code = PROBE.format(argv=["qiskit-astar", *argv[len(CLI) :]])
    err = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False).stderr
    return "NOQISKIT" not in err


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    for cmd in COMMANDS.values():  # numba's cache, the OS's file cache: warm, as on a second run
        _seconds(cmd)
    for name, cmd in COMMANDS.items():
        base, mine = [], []
        for _ in range(args.repeats):
            base.append(_seconds(BASELINE))
            mine.append(_seconds(cmd))
        ratio = statistics.median(mine) / statistics.median(base)
        spread = f"{min(mine):.2f} / {statistics.median(mine):.2f} / {max(mine):.2f}"
        print(
            f"{name:22} {spread} s (min / median / max); baseline median {statistics.median(base):.2f} s; "
            f"ratio {ratio:.1f}x"
            + (f" (target {TARGETS[name]:.1f}x)" if name in TARGETS else "")
            + f"; imports Qiskit: {'yes' if _imports_qiskit(cmd) else 'no'}"
        )


if __name__ == "__main__":
    main()
