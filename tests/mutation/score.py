"""The mutation score of each module ``make mutate`` covers, from mutmut's results.

    python tests/mutation/score.py   (after ``mutmut run``; make mutate runs both)

Score = killed / (all - equivalent), per module; the equivalent mutants and their reasons are
``equivalents.txt`` beside this script. Exits 1 where a module scores under :data:`TARGET`, a
surviving mutant is neither killed nor listed, or a listed one no longer survives (the list
would go stale).
"""

from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

TARGET = 0.90
HERE = Path(__file__).resolve().parent


def equivalents() -> dict[str, str]:
    """Each listed mutant's name and reason."""
    listed = {}
    for line in (HERE / "equivalents.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, why = line.partition(" | ")
            if not why.strip():
                raise SystemExit(f"equivalents.txt: {name.strip()} has no reason")
            listed[name.strip()] = why.strip()
    return listed


def main() -> int:
    out = subprocess.run(
        [Path(sys.executable).with_name("mutmut"), "results", "--all", "true"],
        capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    status = dict(re.findall(r"^\s*(\S+): (.+)$", out, flags=re.M))
    listed = equivalents()
    problems = [f"{n}: survived, neither killed nor in equivalents.txt" for n, s in status.items()
                if s != "killed" and n not in listed]  # fmt: skip
    problems += [f"{n}: in equivalents.txt but {status.get(n, 'no longer a mutant')}" for n in listed
                 if status.get(n) != "survived"]  # fmt: skip
    per: dict[str, Counter[str]] = {}
    for name, s in status.items():
        module = re.split(r"\.x[_ǁ]", name, maxsplit=1)[0]
        per.setdefault(module, Counter())[
            "equivalent" if name in listed else "killed" if s == "killed" else "other"
        ] += 1
    print(f"{'module':<32} {'mutants':>8} {'killed':>7} {'equivalent':>10} {'score':>7}")
    for module, c in sorted(per.items()):
        scored = c["killed"] + c["other"]
        score = c["killed"] / scored if scored else 1.0
        print(f"{module:<32} {c.total():>8} {c['killed']:>7} {c['equivalent']:>10} {score:>7.1%}")
        if score < TARGET:
            problems.append(f"{module}: {score:.1%} < {TARGET:.0%}")
    print("\n".join(problems) or f"every module at least {TARGET:.0%}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
