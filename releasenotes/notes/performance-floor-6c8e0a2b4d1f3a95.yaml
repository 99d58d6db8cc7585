---
features:
  - |
    The exact continuous optimum of every plan comes from
    :func:`qiskit_astar.visibility.exact_shortest_path`: A* over the obstacle corners that
    tests visibility only from the corners it expands, only towards corners where a path can
    bend (supporting lines) and inside the ellipse the search graph's optimal path bounds, with a
    raster of the obstacles' interior before the exact shapely test. Same optimum as the
    all-pairs ``vertices`` graph (tested against an all-pairs ``covered_by`` oracle); a whole
    euclidean plan of a 100x100 scene (30 % squares) takes 0.22 s instead of about 100 s.
  - |
    ``grid8`` and ``knn`` graphs build segments only for the lattice pairs whose two ends lie
    near an obstacle (one ``dwithin`` query): the maze512 grid8 graph builds in 0.47 s instead
    of 1.49 s, with the same edges.
  - |
    QAOA and CQRW templates are built once per process and settings, and transpiled once per
    process and target before the disk cache is consulted; the CQRW product-formula
    diagnostic is vectorised over rows.
upgrade:
  - |
    The ``frontier`` schedule's batch size now defaults to the backend's ``frontier_rows``:
    256 rows on simulators (``aer``, ``aer-shots``, ``exact``), where a job's fixed cost is
    worth tens of rows, and 48 on devices (``fake:NAME``, ``ibm``), where each row costs QPU
    time. Paths and expansions are unchanged; jobs and rows differ. Pass ``--batch-rows 48``
    (``batch_rows=48``) for the former behaviour. :class:`~qiskit_astar.PlanResult` reports
    ``batch_rows``.
