---
features:
  - |
    A planner's model contract is a type: :class:`~qiskit_astar.Model` (graph, config, template)
    and :class:`~qiskit_astar.ExactModel` (with the numpy reference the exact backend runs). A
    model whose template has several parameters declares ``parameters``, the column order of its
    rows, and every runner binds by it. ``QuantumPlanner`` (generic in its config and model)
    checks its builders' signatures, builds a plugin's model on a probe environment when it is
    registered and checks every model built for a plan; a plugin that breaks the contract, or
    fails during a plan, is refused naming the plugin (exit 2). ``QuantumPlanner``,
    ``QuantumHeuristic``, ``Planner``, ``Model`` and ``ExactModel`` are exported from
    ``qiskit_astar``.
  - |
    ``plan --dry-run`` prints the job plan of any circuit backend (the estimated QPU time on a
    device, a measured local time on a simulator) and stops; ``plan(progress=True)``, and the
    command line on a terminal, shows a progress bar of the rows evaluated.
  - |
    ``reproduce --grid start=0,1,2`` runs a seeded planner's optimiser starts as rows (with their
    controls), and the report puts their spread beside the spread over scenes.
  - |
    ``find_parameters`` and ``optimize_qaoa`` take a ``minimizer`` (``fun, x0 -> result``);
    what a caller's minimizer finds is not cached. ``plan --json`` reports
    ``optimizer_converged``.
  - |
    ``make results`` regenerates every table and figure under ``docs/results``, each folder with
    a ``RECORD.json`` of its command, version, commit and machine; ``make results QUICK=1`` runs a
    one-seed version in minutes.
upgrade:
  - |
    ``PlanResult.extra`` is gone: the planner's numbers are typed attributes of
    ``PlanResult.stats`` (``r.stats.device_error``, ``r.stats.cache``); the search's counts are
    ``PlanResult.search`` (``r.expansions`` and the other counts remain as properties).
    ``to_dict()`` and ``plan --json`` keep their keys. ``QAOAStats.cache`` is a
    ``ParameterSource`` and ``optimized_on`` an ``OptimizeOn`` (both string enums).
  - |
    QAOA-A*'s optimiser sees ``<H_P>`` rounded to 1e-9, so its parameters no longer depend on
    floating-point rounding (the flag and gray syntheses give the same plan); its published
    numbers changed with it, and earlier parameter-cache entries are not reused.
  - |
    ``import qiskit_astar`` imports its public names on first use; ``qiskit-astar --version``
    imports no Qiskit.
fixes:
  - |
    A plugin's rows were bound in the order Qiskit sorts a template's parameters (by name), so a
    template using ``theta`` then ``phi`` was bound swapped without an error.
  - |
    A plugin's model that failed while the command line built it was reported as our internal
    error (exit 70); it is the plugin's (exit 2).
  - |
    The job plan of lazy and frontier schedules counted the goal as a row; it is never sent.
  - |
    The Dijkstra and exact optima are computed once per graph content in a process, not on
    every plan.
