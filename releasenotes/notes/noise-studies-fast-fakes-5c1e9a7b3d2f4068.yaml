---
features:
  - |
    Fake devices (``fake:NAME``) without twirling or DD simulate each ISA circuit on its
    active qubits only, with a noise model built from the device's Target restricted to them
    (gate and readout errors, durations, T1/T2), in one Aer run with the parameter rows bound:
    the same distribution as qiskit-ibm-runtime's local testing mode (a chi-square test in the
    suite), 6-9x faster on 8 rows of QAOA-A*'s FakeFez circuit, and CQRW-A*'s plans on its
    2-qubit walk take about 1 s instead of 34-84 s (density matrix for up to 6 qubits, fused
    statevector trajectories above).
    The README's one-seed noisy reproduction takes 513 s instead of 61 min.
    ``benchmarks/bench_noise.py`` measures both paths side by side.
  - |
    ``BackendConfig.noise_scale`` / ``--noise-scale`` / ``reproduce --grid noise=0,0.5,1,2``
    multiply every error rate of a fake device's noise model (and divide T1, T2) by a factor,
    to study how good a device must be for a heuristic's signal to survive.
  - |
    Where a device's Target has error rates, each template is transpiled with 4 seeds and the
    ISA circuit with the highest estimated success is kept and cached; the ISA report gives
    ``transpile_seed``. On FakeFez the m = 4 scenes' QAOA-A* circuit drops from 110 to 98
    two-qubit gates (estimated success 0.591 to 0.649). Targets with ``rzz`` are accepted.
