"""QAOA-A*'s two syntheses of eq 15 side by side in one run: the whole plan on Aer (30-35 seed 0,
warm caches, min of 3, frontier and eager), the template's logical size, and the ratio
gray / flag. The flag synthesis is the simulators' default because this ratio is above 1.
"""

from __future__ import annotations

import tempfile
import time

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
            best: dict[str, float] = {}
            for round_ in range(4):  # the first round transpiles and optimises: not timed
                for synthesis in ("gray", "flag"):
                    t0 = time.perf_counter()
                    r = plan(
                        env, planner="qaoa", graph=graph, refs=refs, backend="aer", schedule=schedule,
                        config={"synthesis": synthesis}, cache_dir=cache,
                    )  # fmt: skip
                    if round_:
                        best[synthesis] = min(best.get(synthesis, float("inf")), time.perf_counter() - t0)
            print(
                f"{schedule:<8} gray {best['gray']:.3f} s, flag {best['flag']:.3f} s, "
                f"gray / flag {best['gray'] / best['flag']:.2f}x (path length {r.length:.3f})"
            )


if __name__ == "__main__":
    main()
