"""The cost of keying reuse by content: the canonical-QPY circuit key against the name-based key it
replaced (restated here as the baseline), on QAOA-A*'s 30-35 template and its FakeFez ISA circuit,
medians of 7, side by side in one run.

    python benchmarks/bench_keys.py
"""

from __future__ import annotations

import hashlib
import json
import statistics
import time

from qiskit_astar import build_graph, generate_scenario
from qiskit_astar.backends import get_backend
from qiskit_astar.backends.identity import digest
from qiskit_astar.planner import PLANNERS


def old_key(circuit):  # the removed template_structure + sha256
    out = [circuit.num_qubits, circuit.num_clbits]
    for inst in circuit.data:
        out.append(
            [
                inst.operation.name,
                [circuit.find_bit(q).index for q in inst.qubits],
                [circuit.find_bit(c).index for c in inst.clbits],
                [str(p) for p in inst.operation.params],
            ]
        )
    return hashlib.sha256(json.dumps(out, default=str).encode()).hexdigest()


g = build_graph(generate_scenario("30-35", seed=0))
spec = PLANNERS["qaoa"]
template = spec.checked_model(g, spec.make_config()).template
with get_backend("fake:FakeFez", disk_cache=False) as fez:
    isa = fez.transpiled(template, measured=True)
for name, c in (("QAOA 30-35 template", template), ("its FakeFez ISA circuit", isa)):
    res = {}
    for label, f in (("old", old_key), ("new", lambda c: digest("circuit", c))):
        ts = []
        for _ in range(7):
            t = time.perf_counter()
            f(c)
            ts.append(time.perf_counter() - t)
        res[label] = statistics.median(ts)
    old, new = res["old"] * 1e3, res["new"] * 1e3
    print(f"{name}: {len(c.data)} instructions; name-based key {old:.2f} ms, content key {new:.2f} ms")
    print(f"  content / name-based: {new / old:.1f}x")
