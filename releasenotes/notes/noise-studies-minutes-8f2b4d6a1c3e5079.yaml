---
features:
  - |
    Fake devices simulate faster: Aer runs the rows of a job in parallel (each row's shots on
    one thread) and fuses gates with their noise into Kraus channels of up to 3 qubits, 1.67x
    faster per row than gate fusion alone at 256 shots on QAOA-A*'s 10-qubit FakeFez circuit
    and 1.44x at 1,024 (``benchmarks/bench_noise.py``, which prints both side by side); the
    density matrix is used from 2,000 shots (was 1,500) for 7-12 qubits. The README's noisy
    one-seed reproduction (six scenes, both planners, 256 shots) takes 382 s from an empty
    cache, against 616 s before on the same machine.
  - |
    The device error comes with the exact heuristic's spread: ``device_error`` in
    ``plan --json`` and the statistics gains ``spread``, the standard deviation of
    ``h_exact / d(n, g)`` over the nodes the error is measured on (the variation that guides
    the search; a larger device error washes it out). Reproduction cells record it
    (``exact_spread``), the report's device table shows it beside the device error, with each
    plan's shots, and a ``--grid`` figure on a circuit backend gains a third panel: the device
    error against the grid setting, the spread dashed.
  - |
    Where a device's Target has error rates, 16 transpiler seeds are tried (was 4) for the ISA
    circuit with the highest estimated success: on FakeFez, QAOA-A*'s hardware circuit on 20-17
    and 30-35 has 160 two-qubit gates and success 0.547 instead of 166 and 0.534. Cached
    transpiled circuits of earlier releases are not reused (the cache key holds the seeds tried).
