---
features:
  - |
    ``reproduce --controls`` adds each quantum planner's classical controls to every cell, on
    the same graph: ``weighted`` (A* with ``h = w d(n, g)``, ``w`` the QAOA-A* run's mean
    ``h / d``), ``qaoa-gamma0`` (QAOA-A* without its cost layer, beta still optimised:
    ``QAOAConfig(cost_layer=False)``) and ``cqrw-flat`` (CQRW-A* with ``p_goal`` replaced by its
    mean). The report compares each planner with its controls per scene (paired differences,
    wins / ties / losses, a sign test) on length ratio and expansions.
  - |
    ``reproduce --grid KEY=V1,V2`` (repeatable) runs every combination of planner settings
    (``alpha``, ``p``, ``qubits``, ``steps``, ``synthesis``, ``shots``, ...) as extra rows and
    draws ``grid-KEY.png``; a setting that applies to none of the planners, or a value a
    planner refuses, is an error naming it.
  - |
    ``reproduce --dask ADDRESS|local`` runs the cells on a Dask distributed cluster (``local``:
    a LocalCluster of ``--jobs`` processes), with the cells written by the client as they
    complete, so ``--resume`` works as before. Install the ``cluster`` extra.
  - |
    :func:`qiskit_astar.plan` takes a heuristic object built for the given graph as
    ``planner``, e.g. the new :class:`qiskit_astar.heuristics.AffineHeuristic`.
