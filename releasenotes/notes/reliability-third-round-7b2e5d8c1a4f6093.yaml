---
fixes:
  - |
    The QAOA parameter cache key holds the whole config (every field, so a field added later is
    in it too), the optimiser's settings (``maxiter``, tolerance, initial step) and the
    description of the runner the parameters were optimised on (seed, shots, transpiler level,
    mitigation). A ``gray`` plan no longer reuses parameters a ``flag`` plan optimised:
    ``reproduce --grid synthesis=flag,gray`` and ``synthesis=gray,flag`` give the same rows.
  - |
    ``plan()`` refuses a graph built for another environment and ``refs`` computed on another
    graph, naming what differs, instead of labelling one problem's path with another's optimum.
  - |
    ``reproduce --out DIR`` over an earlier run is refused unless ``--resume`` or the new
    ``--overwrite`` (which removes that run's cells, tables and figures, and nothing else).
    Figures are written atomically, like every other file.
  - |
    One-line errors instead of tracebacks for a lattice or a domain too large for a float, a
    resumed cell whose rows disagree with its record (it is recomputed), and ``--dask`` pointed
    at something that is not a Dask scheduler: a silent or refusing peer or an HTTP server gives
    up within 5 s, naming the address. Ctrl-C with ``--jobs`` keeps every finished cell and
    stops the workers at once.
  - |
    Options that change nothing are refused, naming them: ``--optimization-level``,
    ``--twirling`` and ``--dd`` off devices, ``--resilience-level`` and ``--session`` off IBM,
    ``--yes`` off IBM, ``--show-graph`` without ``--plot``, ``--backend`` with ``--all-fakes``.
  - |
    ``scen --cache-dir`` reaches the QAOA parameter cache; a problem's bad start or goal is
    named as ``FILE:LINE``; a problem our graph finds no path for is reported (``unsolved``,
    exit 1) and the run goes on.
  - |
    Exit statuses are documented (0, 1 ``scen`` mismatch, 2 bad input, 3 no path, 70 internal
    error, 130 interrupted); an unexpected exception exits 70 with its traceback, never with a
    documented status; a closed standard output is an error.
upgrade:
  - |
    ``BackendConfig.optimization_level`` defaults to ``None`` (level 2 on devices) and must be
    ``None`` for ``exact``, ``aer`` and ``aer-shots``; ``twirling`` and ``dd`` must be off
    there. Library errors name Python parameters (``BackendConfig.twirling``); the CLI prints
    the flag (``--twirling``).
