---
features:
  - |
    The command line starts without Qiskit: ``--help``, ``backends``, ``planners`` and every
    classical plan, ``scen`` check and reproduction import no Qiskit, Aer or qiskit-ibm-runtime
    module (only ``qiskit_astar.backends`` and ``qiskit_astar.circuits`` do, when a template is
    built or a circuit runs). ``benchmarks/bench_cold_start.py`` times them against importing
    numpy, scipy and shapely.
  - |
    A quantum plan whose remaining rows would take more than a minute at the rate of its first
    batches says so once (a ``UserWarning``; one line on the command line).
  - |
    ``bench_floor``, ``bench_synthesis`` and ``bench_search`` print min / median / max.
upgrade:
  - |
    ``QuantumStats.transpiles``, ``transpile_cache_hits``, ``transpile_seconds``,
    ``run_seconds``, ``resumed_jobs`` and ``qpu_seconds`` are read from its ``usage`` (a
    :class:`~qiskit_astar.backends.usage.Usage`), e.g. ``result.stats.usage.resumed_jobs``;
    ``jobs``, ``circuits`` and ``shots`` stay as properties. ``plan --json`` and ``to_dict()``
    keep their keys.
  - |
    ``qiskit-astar backends`` names the installed Aer builds instead of probing for a GPU, and
    finds saved IBM accounts in the runtime's default account file
    (``~/.qiskit/qiskit-ibm.json``) without importing the runtime. ``credentials_source`` moved
    to ``qiskit_astar.backends.available``, and the templates' choices (``Synthesis``,
    ``Formula``, ``Rotations``) to ``qiskit_astar.circuits.shape`` (also exported from
    ``qiskit_astar.circuits``).
