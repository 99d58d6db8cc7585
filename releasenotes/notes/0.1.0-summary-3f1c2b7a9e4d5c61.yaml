---
prelude: >
    First release of ``qiskit_astar``: QAOA-A* and CQRW-A* of "Hybrid Quantum-Classical
    Algorithms for Path Planning" as software that reports honest numbers. Every plan reports
    its path length next to the optimum on the same graph (Dijkstra) and the exact continuous
    optimum (the visibility graph over obstacle corners), with expansions, heuristic batches,
    jobs, circuits, shots and time.
features:
  - |
    Planners ``zero``, ``euclidean``, ``octile``, ``influence`` (the paper's Classical-A*),
    ``qaoa`` (QAOA-A*) and ``cqrw`` (CQRW-A*) through one entry point,
    :func:`qiskit_astar.plan`, and the ``qiskit-astar`` command (``plan``, ``scen``,
    ``circuits``, ``reproduce``, ``backends``). ``--bound W`` clips any heuristic to
    ``W * d(n, g)`` and guarantees a path within ``W`` times the optimum.
  - |
    Environments from the paper's six scenarios (seeded generator), GeoJSON and Moving AI
    ``.map``/``.scen`` files; graphs ``knn``, ``grid8`` (Moving AI's rule; all 160 ``arena``
    problems match the published optima) and ``vertices`` (the exact Euclidean shortest path).
  - |
    Each quantum heuristic is one parametric Qiskit template, transpiled once per target; a
    batch of nodes is one job. Backends ``exact`` (numpy, the test oracle), ``aer``,
    ``aer-shots``, ``fake:NAME`` (qiskit-ibm-runtime fake devices, local testing mode) and
    ``ibm[:NAME]`` (Batch or Session mode, credentials from the environment or a saved
    account, never printed or stored), with on-disk job checkpoints for resumed runs.
  - |
    Schedules ``lazy`` (the paper's Algorithm 1, one job per expansion), ``eager`` (one job)
    and ``frontier`` (the default for quantum planners: lazy's path with 7-40x fewer jobs).
  - |
    QAOA-A*'s flag synthesis of eq 15 (``--synthesis flag``): the same unitary as the Walsh/Gray
    synthesis with 162 instead of 608 two-qubit gates on FakeFez (estimated success 0.53
    instead of 0.126). Its parameters are optimised on the exact model by default
    (``--optimize-on exact``: no set-up jobs on a device) and cached on disk, validated on read.
  - |
    CQRW-A*'s Pauli rotations as ``PauliProductRotationGate`` (``--rotations ppr``: 1,774
    instead of 3,258 two-qubit gates for the default walk on FakeFez); every plan reports its
    Trotter error and, on circuit backends, its device error ``|h_backend - h_exact| / d``.
  - |
    ``qiskit-astar reproduce`` runs the paper's experiment over seeds (``--jobs N`` processes,
    ``--resume``), writes CSV, JSON, Markdown tables with an audit, and figures.
upgrade:
  - |
    qiskit-ibm-runtime is pinned to 0.50-0.51: the runtime backends use the client-side
    primitives (``executor_sampler.Sampler``, ``executor_estimator.Estimator``) that replace
    the deprecated ``SamplerV2``/``EstimatorV2``.
