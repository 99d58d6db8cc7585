"""Regenerate every published table and figure under ``docs/results/`` (``make results``).

    python benchmarks/results.py [--quick] [--only NAME[,NAME]] [--out DIR]

Each study runs its command and writes, beside what the command wrote, ``RECORD.json``: the
command as run from the repository root (``python`` for this interpreter, paths relative: no
machine path), the package version, the commit read before the first study (and whether
the tree had changes then), the machine, the start time and the wall time. A study runs into
a staging folder that replaces the published one only when it succeeds: a failed study
leaves the previous run's files and record as they were. The docs include the tables from
these folders, never retyped. ``--quick`` runs a one-seed, one-scenario version of every
study (CQRW-A* alone on the fake device) into ``build/results-quick`` (minutes; CI runs it so
that the pipeline cannot rot); the full run is made for a release and takes about an hour and
a half on 2 cores, most of it the two noisy studies.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

from qiskit_astar import __version__

ROOT = Path(__file__).resolve().parent.parent
CLI = [sys.executable, "-m", "qiskit_astar.cli"]
BENCH = ROOT / "benchmarks"

_NOISY = [
    "--backend",
    "fake:FakeFez",
    "--preset",
    "hardware",
    "--shots",
    "256",
    "--batch-rows",
    "48",
    "--jobs",
    "2",
]


def studies(quick: bool) -> dict[str, list[str]]:
    """Each published folder and the command that makes it (``{out}``: the folder)."""
    seeds = ["--seeds", "1"] if quick else ["--seeds", "10"]
    one = ["--scenarios", "20-17", "--planners", "cqrw"] if quick else ["--planners", "qaoa,cqrw"]
    return {
        "reproduction": [*CLI, "reproduce", *seeds, "--backend", "aer", "--jobs", "2", "--controls"]
        + ["--out", "{out}", "--overwrite"],
        "optimiser-starts": [
            *CLI,
            "reproduce",
            *seeds,
            "--planners",
            "qaoa",
            "--backend",
            "aer",
            "--jobs",
            "2",
        ]
        + [
            "--controls",
            "--grid",
            "start=0,1" if quick else "start=0,1,2,3,4",
            "--out",
            "{out}",
            "--overwrite",
        ],
        "noise-scale": [*CLI, "reproduce", "--seeds", "1", *one, *_NOISY]
        + ["--grid", "noise=0,1" if quick else "noise=0,0.25,0.5,1,2", "--out", "{out}", "--overwrite"],
        "noise-mitigation": [*CLI, "reproduce", "--seeds", "1", *one, *_NOISY]
        + ["--grid", "mitigation=none,zne" if quick else "mitigation=none,readout,zne,both"]
        + ["--out", "{out}", "--overwrite"],
        "schedules": [sys.executable, str(BENCH / "bench_schedules.py"), *(["--quick"] if quick else [])],
        "synthesis": [sys.executable, str(BENCH / "bench_synthesis.py")],
        "search": [
            sys.executable,
            str(BENCH / "bench_search.py"),
            *(["--maze-problems", "1"] if quick else []),
        ],
        "objects": [sys.executable, str(BENCH / "bench_objects.py")]
        + (["--quick", "--scenario", "20-17"] if quick else []),
        "noise-sampler": [sys.executable, str(BENCH / "bench_noise.py"), *(["--rows", "2"] if quick else [])],
        "floor": [sys.executable, str(BENCH / "bench_floor.py")]
        + (["--repeat", "1", "--sizes", "20,30"] if quick else []),
        "mitigation-bias": [sys.executable, str(BENCH / "bench_mitigation.py")]
        + (["--scene", "20-17", "--nodes", "4"] if quick else []),
        "cold-start": [
            sys.executable,
            str(BENCH / "bench_cold_start.py"),
            "--repeats",
            "2" if quick else "7",
        ],
    }


def _git(*args: str) -> str:
    try:
        return subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _code_changed() -> bool:
    """Whether this checkout's tracked files differ from its commit, outside the published
    results (which the studies themselves rewrite)."""
    return bool(_git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs/results"))


def recorded_command(argv: list[str]) -> str:
    """``argv`` as a person runs it from the repository root: this interpreter as ``python``,
    paths inside the repository relative to it."""

    def shown(a: str) -> str:
        if a == sys.executable:
            return "python"
        return os.path.relpath(a, ROOT) if a.startswith(str(ROOT) + os.sep) else a

    return shlex.join(shown(a) for a in argv)


def run(name: str, command: list[str], folder: Path, commit: str, changed: bool) -> float:
    """Run one study into ``folder`` (a benchmark's output to ``output.txt``) with this
    checkout's package (not another on the path); write its record (``commit`` and
    ``changed``: the commit and whether the code differed from it when the run began). The
    study runs in a staging folder that replaces ``folder`` only once it succeeded."""
    staging = folder.with_name(f".{folder.name}.running")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    argv = [a.replace("{out}", str(staging)) for a in command]
    started = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    load = [round(x, 2) for x in os.getloadavg()] if hasattr(os, "getloadavg") else None  # a shared machine?
    t = time.perf_counter()
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
    }
    done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - t
    if done.returncode != 0:
        shutil.rmtree(staging, ignore_errors=True)  # nothing of a failed study is published
        sys.exit(f"{name}: exit {done.returncode}\n{done.stderr[-4000:]}")
    if "{out}" not in " ".join(command):
        (staging / "output.txt").write_text(done.stdout)
    record = {
        "study": name,
        "command": recorded_command([a.replace("{out}", str(folder)) for a in command]),
        "version": __version__,
        "commit": commit,
        "tree_changed": changed,
        "machine": {
            "platform": platform.platform(),
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "load_average_at_start": load,
        },
        "started": started,
        "wall_seconds": round(seconds, 1),
    }
    (staging / "RECORD.json").write_text(json.dumps(record, indent=1) + "\n")
    shutil.rmtree(folder, ignore_errors=True)
    staging.rename(folder)
    return seconds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one seed, one scenario, into build/results-quick")
    ap.add_argument("--only", default="", help="comma-separated study names (default: all)")
    ap.add_argument("--out", default=None, help="folder of the studies (default docs/results)")
    args = ap.parse_args()
    base = Path(args.out or (ROOT / "build" / "results-quick" if args.quick else ROOT / "docs" / "results"))
    todo = studies(args.quick)
    names = [n for n in args.only.split(",") if n] or list(todo)
    unknown = sorted(set(names) - set(todo))
    if unknown:
        sys.exit(f"unknown studies {', '.join(unknown)}; choose from {', '.join(todo)}")
    commit, changed = _git("rev-parse", "HEAD"), _code_changed()  # before the first study runs
    for name in names:
        seconds = run(name, todo[name], base / name, commit, changed)
        print(f"{name}: {seconds:.0f} s -> {base / name}")


if __name__ == "__main__":
    main()
