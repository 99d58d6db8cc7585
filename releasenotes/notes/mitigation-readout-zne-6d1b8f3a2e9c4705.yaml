---
features:
  - |
    Mitigation of sampled estimates on devices: ``BackendConfig(mitigation=...)``,
    ``--mitigation {none,readout,zne,both}`` in ``plan``, ``reproduce`` and ``scen``, and
    ``--grid mitigation=none,readout,zne,both``. ``readout`` calibrates each ISA circuit's
    measured qubits with two circuits (8,192 shots each, once per runner) and corrects every
    row's counts with mthree's M3 (the ``mitigation`` extra). ``zne`` also runs each row with
    every two-qubit gate folded to noise scales 3 and 5 (the circuit stays ISA and its unitary
    unchanged) and extrapolates to zero noise (Richardson), standard errors propagated; written
    on Qiskit, since mitiq 1.1 pins numpy < 2.3 and older Qiskit Aer and runtime releases.
    The job plan reports ``circuits_per_row``, ``calibration_circuits``, ``calibration_shots``,
    ``total_shots`` and the folded circuits' QPU time; ``plan --json`` counts every circuit and
    shot. QAOA-A* hardware preset on 30-35, fake:FakeFez, 8 nodes (``benchmarks/bench_mitigation.py``):
    device error max 0.073 unmitigated at 256 shots, 0.062 with both at 256 shots, 0.022 at
    4,096 and 0.007 at 16,384 shots per circuit, against an h/d spread of 0.016 over those nodes.
