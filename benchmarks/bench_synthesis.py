"""QAOA-A*'s two syntheses of eq 15 side by side in one run: the whole plan on Aer (30-35 seed 0,
warm caches, 3 rounds, frontier and eager: min / median / max), the template's logical size, and the ratio
gray / flag. On Aer the two take about as long; the flag synthesis is the default for its
smaller circuits on devices (``qiskit-astar circuits``).
"""

from __future__ import annotations

import tempfile
import time

from _timing import Spread  # benchmarks/_timing.py, beside this script

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.models import QAOAConfig, QAOAModel
from qiskit_astar.result import references


def main() -> None:
    env = generate_scenario("30-35", seed=0)
    graph = build_graph(env)
    refs = references(graph)
    for synthesis in ("gray", "flag"):
        t = QAOAModel(graph, QAOAConfig(synthesis=synthesis)).template
        size = f"{t.num_qubits} qubits, {t.size()} instructions, {t.num_parameters} parameters"
        print(f"{synthesis:<5} template: {size}")
    with tempfile.TemporaryDirectory() as cache:
        for schedule in ("frontier", "eager"):
            times: dict[str, list[float]] = {"gray": [], "flag": []}
            for round_ in range(4):  # the first round transpiles and optimises: not timed
                for synthesis in ("gray", "flag"):
                    t0 = time.perf_counter()
                    r = plan(
                        env, planner="qaoa", graph=graph, refs=refs, backend="aer", schedule=schedule,
                        config={"synthesis": synthesis}, cache_dir=cache,
                    )  # fmt: skip
                    if round_:
                        times[synthesis].append(time.perf_counter() - t0)
            gray, flag = Spread(tuple(times["gray"])), Spread(tuple(times["flag"]))
            print(
                f"{schedule:<8} gray {gray.text()} s, flag {flag.text()} s (min / median / max), "
                f"gray / flag {gray.min / flag.min:.2f}x of the mins, {gray.median / flag.median:.2f}x "
                f"of the medians (path length {r.length:.3f})"
            )


if __name__ == "__main__":
    main()
