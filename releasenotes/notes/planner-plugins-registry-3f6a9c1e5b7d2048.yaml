---
features:
  - |
    Planners from other packages: the entry-point group ``qiskit_astar.planners`` (each entry
    point names a :class:`~qiskit_astar.planner.Planner` or a function returning one). An
    installed plugin works in ``plan(planner=...)``, ``--planner``, ``reproduce --planners``,
    ``--controls``, ``--grid``, ``circuits``, the job plan and ``scen --planner``; a plugin that
    fails to import gives one warning naming it and its error. ``qiskit-astar planners`` lists
    the installed planners (name, kind, origin, controls); ``PLANNERS.register(planner)`` adds
    one in a notebook. ``examples/05_your_own_heuristic.ipynb`` writes one.
  - |
    One registry holds everything about a planner: its report label, and for a
    :class:`~qiskit_astar.planner.QuantumPlanner` its config, model, presets, set-up jobs and
    :class:`~qiskit_astar.planner.Control` s. Every quantum planner gets a generic control, a
    weighted A* with its own mean ``h / d`` (``NAME-weighted``; QAOA-A*'s keeps its name
    ``weighted``), besides those it declares. CLI options come from the config fields'
    ``metadata={"cli": ...}``, their help naming each planner's default read from the field.
  - |
    :class:`~qiskit_astar.heuristics.QuantumHeuristic` is the base of QAOA-A*'s, CQRW-A*'s and a
    plugin's heuristic: type checks, the goal, one backend call per batch, the record of
    evaluations, the device error against the model's exact values and the statistics.
  - |
    :class:`~qiskit_astar.PlanResult` has ``stats`` (the heuristic's statistics as their typed
    object), ``usage`` (the backend's counts for this plan) and ``mean_h_over_d`` (computed by
    the search for every planner, also a new key of ``to_dict()`` / ``plan --json``).
  - |
    A "Design" page in the documentation: how we read the paper, where it is wrong, the
    schedules, the syntheses, what the controls show.
upgrade:
  - |
    ``Planner`` is now the classical kind (name, heuristic, build(graph)) and ``QuantumPlanner``
    the quantum one; ``Planner(config=...)`` becomes ``QuantumPlanner(config=..., model=...)``.
    ``qiskit_astar.experiments.PLANNER_LABELS`` and ``reproduction.CONTROLS`` are gone: read
    ``Planner.label``, ``Planner.controls`` and :func:`~qiskit_astar.planner.label_of`.
    ``QAOAStats.mean_h_over_d`` moved to ``PlanResult.mean_h_over_d`` (the same key in
    ``to_dict()``); ``device_error`` is a field of ``QuantumStats``.
  - |
    Library errors name Python parameters (``ReproductionSettings.grid``, ``controls=True``,
    ``check_scen(limit=...)``); the CLI writes them as its flags.
