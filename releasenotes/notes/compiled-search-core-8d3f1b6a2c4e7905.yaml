---
features:
  - |
    :func:`qiskit_astar.astar` runs its loop compiled (numba, cached on disk): a binary heap
    over the graph's CSR arrays with the same tie-breaking (equal ``f`` goes to the earlier
    insertion), re-opening rule and statistics as before. The loop stops whenever it needs
    heuristic values it does not have, the heuristic is asked for them in one batch in Python
    (every schedule, heuristic and backend works as before), and the search resumes. The
    ``frontier`` schedule's lookahead is compiled too. Paths, expansions, batches and their
    contents are those of the former pure-Python engine, which the tests keep as the reference
    (a property test compares every batch on random graphs with ties, inconsistent and
    inadmissible values). On maze512 (253,792 nodes, 200,000-250,000 expansions) a search takes
    0.05-0.06 s: 22-24x faster than networkx's ``astar_path`` and 2.1-2.2x pyastar2d's time per
    expansion (``benchmarks/bench_search.py``, which also runs rustworkx).
  - |
    ``qiskit-astar scen`` takes ``--jobs N`` (worker processes that share the map's
    graph), ``--out FILE.jsonl`` (each problem's row appended as it completes, after a first
    line that records the map and ``.scen`` contents, graph, planner, backend, schedule and
    package version) and ``--resume`` / ``--overwrite``; :func:`~qiskit_astar.experiments.check_scen`
    takes ``jobs``, ``out``, ``resume``, ``overwrite``, ``progress`` and ``report``. A resumed
    run reuses the rows of its own run and plans again a row that does not parse or disagrees
    with its problem. All 8,010 problems of ``maze512-32-9`` match in 4 minutes with
    ``--jobs 2`` (about 2 hours before); ``--limit 500`` takes 33 s instead of 7 minutes.
  - |
    Graphs of the same map with other endpoints (:meth:`~qiskit_astar.graph.Graph.with_endpoints`)
    share the CSR arrays, connected components and point index, and
    :meth:`~qiskit_astar.Environment.replace` with new endpoints shares the obstacles' union,
    STR-tree and serialised geometry instead of validating every obstacle again. Distances to
    axis-aligned rectangles (every Moving AI obstacle) are a compiled loop, and QAOA-A*'s
    neighbour costs are computed for a whole batch at once: QAOA-A* on the maze problem
    (417, 203) -> (452, 413) on the exact backend takes 4.4 s instead of 28.9 s.
upgrade:
  - |
    qiskit-astar depends on numba (wheels for Linux, macOS and Windows, Python 3.10-3.14):
    63.5 MB to download and 208 MB installed with llvmlite, 0.35 s to import. The compiled
    code is built on first use after installing (5-7 s once here) and loaded from numba's cache
    after that: the first plan of a new process pays about 0.3 s for it (0.6 s in all, with
    the import, over the previous release).
  - |
    :attr:`~qiskit_astar.graph.Graph.reachable` lists the reachable vertices in increasing
    index order (it was breadth-first order), so the ``eager`` schedule's one batch lists its
    nodes in that order; ``Graph.adjacency_lists`` is replaced by :attr:`~qiskit_astar.graph.Graph.csr`
    (numpy arrays).
