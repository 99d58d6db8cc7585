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
import math
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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


_THREE = ["--scenarios", "20-17,20-30,30-35"]
"""The mitigation grid's scenes (each of its cells on FakeFez takes minutes)."""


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
        "noise-mitigation": [*CLI, "reproduce", "--seeds", "1", *(one if quick else [*one, *_THREE]), *_NOISY]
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


@dataclass(frozen=True)
class Sample:
    """How a published benchmark is checked at ``HEAD`` (``--check``): its command with
    ``args`` added (a cheaper run whose rows are some of the published ones), and the lines of
    its output that one of ``patterns`` matches: a pattern's groups named ``key_...`` name the
    row, its other groups are results (printed rounded, so equal at ``HEAD`` or different);
    what no group takes (a time) no rerun repeats.
    """

    args: tuple[str, ...]
    patterns: tuple[str, ...]


_N = r"[-+\d.e]+"
SAMPLES: dict[str, Sample | None] = {
    "schedules": Sample(
        ("--quick",),
        (rf"^(?P<key_p>30-35)\s+(?P<key_q>\w+)\s+(?P<key_b>\w+)\s+(?P<key_s>\w+)\s+(?P<jobs>\d+)\s+"
         rf"(?P<rows>\d+)\s+{_N}\s+(?P<ratio>{_N})$",),
    ),
    "synthesis": Sample(
        (),
        (r"^(?P<key_s>\w+)\s+template: (?P<qubits>\d+) qubits, (?P<ops>\d+) instructions, (?P<params>\d+)",
         rf"^(?P<key_s>frontier|eager)\s.*\(path length (?P<length>{_N})\)"),
    ),
    "search": Sample(
        ("--maze-problems", "1"),
        (r"^(?P<key_p>\d\d-\d\d|maze512 b\d+)\s+(?P<nodes>\d+)\s+(?P<expanded>\d+)\s",
         rf"^(?P<key_pyastar2d>maze512 b\d+)\s+(?P<expanded>\d+)\s+{_N}\s+{_N}\s+{_N}\s+{_N}\s+{_N}x$"),
    ),
    "objects": Sample(
        ("--quick",),
        (r"^\| (?P<key_q>qaoa|cqrw) \| (?P<key_p>\w+) \| (?P<key_b>[^|]+?) \| (?P<length>[^|]+?) \| "
         r"(?P<same>[^|]+?) \| (?P<expanded>\d+) \| (?P<rows>\d+) \| (?P<jobs>\d+) \| (?P<shots>\d+) \| "
         r"[^|]+ \| (?P<error>[^|]+?) \|",),
    ),
    "floor": Sample(
        ("--repeat", "1", "--sizes", "20,30"),
        (r"^\| (?P<key_size>\d+) \| (?P<nodes>\d+) \| (?P<key_q>\w+) \|",),
    ),
    "mitigation-bias": Sample(
        (),
        (rf"^(?P<key_m>none|readout|zne|both)\s+(?P<key_shots>\d+)\s+(?P<circuits>\d+)\s+(?P<shots>\d+)\s+"
         rf"{_N}\s+(?P<max>{_N})\s+(?P<mean>{_N})$",),
    ),
    "noise-sampler": None,  # one sampler's time against another's; its agreement: fresh seeds' p-value
    "cold-start": None,  # times of new processes alone
}  # fmt: skip
"""The check of each benchmark's published output (None: a study of times alone, the reason
beside it); a study that ``reproduce`` makes is checked on its cheapest published cell instead
(:func:`check_cells`)."""

_CELL_RESULTS = (
    "length", "optimal_length", "exact_length", "expansions", "heuristic_evaluations", "jobs",
    "circuits", "shots", "device_error", "path",
)  # fmt: skip
"""What a reproduction cell's planner entry holds that a rerun must give again (not its time)."""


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


def _in_checkout(argv: list[str]) -> subprocess.CompletedProcess[str]:
    """Run ``argv`` from the repository root with this checkout's package (not another on the
    path), its output captured."""
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
    }
    return subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, check=False)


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
    done = _in_checkout(argv)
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


def _command(record: dict[str, Any], out: Path, **options: str | None) -> list[str]:
    """The recorded command, run by this interpreter into ``out``, with each ``--option``
    given its value (None: the flag dropped)."""
    argv = shlex.split(record["command"])
    argv = [sys.executable if a == "python" else a for a in argv]
    for name, value in {**options, "out": str(out)}.items():
        flag = "--" + name.replace("_", "-")
        if flag in argv:
            i = argv.index(flag)
            takes = i + 1 < len(argv) and not argv[i + 1].startswith("--")
            del argv[i : i + 1 + takes]
        if value is not None and (flag != "--out" or "reproduce" in argv):
            argv += [flag, value]
    return argv


def _run_sample(argv: list[str]) -> str:
    done = _in_checkout(argv)
    if done.returncode != 0:
        raise RuntimeError(f"{recorded_command(argv)}: exit {done.returncode}\n{done.stderr[-2000:]}")
    return done.stdout


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return a is not None and b is not None and math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def check_cells(name: str, folder: Path, record: dict[str, Any]) -> list[str]:
    """Rerun a reproduction's cheapest published quantum entry (seed 0, its scenario, planner
    and grid value, the recorded settings) and list where any entry of that cell that both
    runs hold (the classical baselines and controls beside it) differs."""
    from qiskit_astar.planner import PLANNERS

    entries = []
    for path in sorted((folder / "cells").glob("*_seed0.json")):
        cell = json.loads(path.read_text())
        for entry, made in cell["produced_by"]["planners"].items():
            if made.get("control") is None and PLANNERS[made["planner"]].quantum:
                entries.append((cell["planners"][entry]["seconds"], cell["scenario"], entry, cell))
    if not entries:
        return [f"{name}: no published quantum entry of seed 0 to check"]
    _, scenario, entry, published = min(entries, key=lambda e: e[0])
    planner, _, grid = entry.partition("[")
    with tempfile.TemporaryDirectory() as tmp:
        argv = _command(
            record, Path(tmp), scenarios=scenario, seeds="1", planners=planner, grid=grid.rstrip("]") or None
        )
        _run_sample(argv)
        fresh = json.loads((Path(tmp) / "cells" / f"{scenario}_seed0.json").read_text())
    both = sorted(set(published["planners"]) & set(fresh["planners"]))
    print(f"{name}: {scenario} seed 0, {', '.join(both)} rerun")
    return [
        f"{name}: {scenario} {e} {field}: published {published['planners'][e].get(field)!r}, "
        f"HEAD {fresh['planners'][e].get(field)!r}"
        for e in both
        for field in _CELL_RESULTS
        if not _same(published["planners"][e].get(field), fresh["planners"][e].get(field))
    ]


def _rows(text: str, sample: Sample) -> dict[tuple[str, ...], dict[str, str]]:
    rows = {}
    for line in text.splitlines():
        for pattern in sample.patterns:
            if m := re.search(pattern, line):
                groups = m.groupdict()
                key = tuple(v for k, v in groups.items() if k.startswith("key_"))
                rows[(pattern, *key)] = {k: v for k, v in groups.items() if not k.startswith("key_")}
    return rows


def check_output(name: str, folder: Path, record: dict[str, Any], sample: Sample) -> list[str]:
    """Rerun a benchmark's sample and list the published rows whose results differ."""
    published = _rows((folder / "output.txt").read_text(), sample)
    argv = [*_command(record, folder), *sample.args]
    fresh = _rows(_run_sample(argv), sample)
    common = sorted(set(published) & set(fresh))
    if not common:
        return [f"{name}: the sample ({recorded_command(argv)}) gave none of the published rows"]
    print(f"{name}: {len(common)} of its {len(published)} published rows rerun")
    return [
        f"{name}: {' '.join(k[1:])} {field}: published {value}, HEAD {fresh[k][field]}"
        for k in common
        for field, value in published[k].items()
        if fresh[k][field] != value
    ]


def check(names: list[str], base: Path) -> int:
    """Rerun a cheap sample of each published study at this checkout; 1 where one differs."""
    differ = []
    for name in names:
        folder = base / name
        record = json.loads((folder / "RECORD.json").read_text())
        t = time.perf_counter()
        if (folder / "cells").is_dir():
            found = check_cells(name, folder, record)
        elif SAMPLES[name] is None:
            print(f"{name}: times alone, nothing a rerun repeats")
            continue
        else:
            found = check_output(name, folder, record, SAMPLES[name])
        state = "differs" if found else "as published"
        print(f"{name}: {state} (commit {record['commit'][:7]}, {time.perf_counter() - t:.0f} s)")
        for line in found:
            print("  " + line)
        differ += found
    return 1 if differ else 0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one seed, one scenario, into build/results-quick")
    ap.add_argument("--only", default="", help="comma-separated study names (default: all)")
    ap.add_argument("--out", default=None, help="folder of the studies (default docs/results)")
    ap.add_argument(
        "--check",
        action="store_true",
        help="rerun a cheap sample of each published study; exit 1 where one differs",
    )
    args = ap.parse_args()
    base = Path(args.out or (ROOT / "build" / "results-quick" if args.quick else ROOT / "docs" / "results"))
    todo = studies(args.quick)
    names = [n for n in args.only.split(",") if n] or list(todo)
    unknown = sorted(set(names) - set(todo))
    if unknown:
        sys.exit(f"unknown studies {', '.join(unknown)}; choose from {', '.join(todo)}")
    if args.check:
        sys.exit(check(names, base))
    commit, changed = _git("rev-parse", "HEAD"), _code_changed()  # before the first study runs
    for name in names:
        seconds = run(name, todo[name], base / name, commit, changed)
        print(f"{name}: {seconds:.0f} s -> {base / name}")


if __name__ == "__main__":
    main()
