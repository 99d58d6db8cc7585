---
features:
  - |
    Every parameter is declared once (``qiskit_astar.params``): type, range or choices, default,
    help, where it applies and what it changes. The command line's parser, the checks of the
    Python API, the grid's keys, the docs' parameter tables (the new *Parameters* page) and the
    common tests are generated from the declarations; a plugin's config fields get all of it
    (a field may be declared with ``qiskit_astar.params.setting``, or with the older
    ``metadata={"cli": help}``). ``--help`` says where each option applies.
  - |
    One strict reader per format: cells, ``scen --out`` rows, QAOA cache entries, job
    checkpoints, GeoJSON, ``.map`` and ``.scen`` files each follow a declared schema (every key,
    type and range), and what is redundant is cross-checked: a cell's lengths against its
    paths and its file name, a ``.scen`` line against the map it names and its size.
  - |
    ``reproduce --out DIR`` records the files it writes in ``DIR/run.json``; ``--overwrite``
    removes exactly those, and a file a run would write that no run of ours wrote is never
    replaced (the run is refused, naming it).
  - |
    ``scen`` takes ``--batch-rows`` (passed to the frontier schedule; it was accepted and
    ignored).
upgrade:
  - |
    An option or argument given where it changes nothing is refused, with one message
    template: ``"--X applies to ..., not to ..."``: ``--shots``, ``--mitigation``,
    ``--noise-scale``, ``--run-dir``, ``--preset``, ``--cache-dir`` and ``--no-cache`` with a
    classical planner; ``--batch-rows`` off the frontier schedule; ``--noise-scale 1`` or
    ``--grid noise=...`` on a backend other than a fake device; ``--session`` and
    ``--resilience-level`` off IBM Quantum; a ``--grid`` key beside the option that sets the
    same value; ``circuits --optimization-level`` without a device. In the Python API,
    ``plan(backend=...)``, ``plan(seed=...)`` and ``plan(use_cache=...)`` are refused for a
    planner they do not apply to, and ``plan()``'s ``backend`` and ``seed`` default to None
    (meaning ``aer`` and 0).
  - |
    Exit status 2 means a declared check refused the input, naming it, and a plugin's failure
    names the plugin; every other exception is ours and exits 70 with its traceback. Errors
    derive from :class:`~qiskit_astar.exceptions.InputError` (``InvalidValue``,
    ``InvalidType``, ``FileFormatError``, ``FileAccessError``, ``MissingDependency``), which keep
    deriving from ``ValueError``, ``TypeError``, ``OSError`` and ``ImportError``.
  - |
    Heuristic values must be numbers in [0, 1e100], or ``inf`` for a node cut off from the goal;
    NaN, negative values and larger ones are refused naming the heuristic.
fixes:
  - |
    The exact continuous optimum of a scene far from the origin (projected coordinates of
    1e7) was the straight line through the obstacles: geometry is now computed relative to the
    domain's lower-left corner; a domain too small for a float at its distance from the origin
    (30 units at 1e16) is refused.
  - |
    A plugin config field named like one of our options (``seed``, ``k``), or ours with another
    type (an int ``alpha``), is offered as ``--PLANNER-FIELD`` with a warning instead of
    breaking every command; bool fields are ``--FIELD/--no-FIELD``; an int field takes any
    integer unless declared otherwise; planner names that cannot be written on a command line
    are refused; a plugin that calls ``sys.exit`` while loading is one warning.
  - |
    ``circuits --draw`` writes its figure atomically, like every other file.
